//! PNG plots laid out like the paper's Figs. 6–9: (a) platform and riser, (b) tensioner,
//! (c) flex-joint angles; a vertical line marks the disconnect (first time
//! `riser.disconnected` is true). Variables that are absent are skipped; when none of the
//! known variables exist, every column is plotted in `all.png`.

use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// Where the font is loaded from at run time.
pub const FONT_PATH: &str = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

/// One panel: title, y-axis label, series (column header, legend label, scale).
struct Panel {
    title: &'static str,
    ylabel: &'static str,
    series: Vec<(&'static str, &'static str, f64)>,
}

fn figures() -> Vec<(&'static str, Vec<Panel>)> {
    let deg = 180.0 / std::f64::consts::PI;
    vec![
        (
            "fig_a_platform_riser.png",
            vec![
                Panel { title: "Platform heave", ylabel: "m", series: vec![("riser.platform.heave", "heave", 1.0)] },
                Panel { title: "LMRP height", ylabel: "m", series: vec![("riser.lmrp.z", "LMRP z", 1.0)] },
                Panel { title: "LMRP clearance above the BOP", ylabel: "m", series: vec![("riser.lmrp.clearance", "clearance", 1.0)] },
                Panel {
                    title: "Tension",
                    ylabel: "kN",
                    series: vec![("riser.riser.top_tension", "riser top tension", 1e-3), ("riser.winch.tension", "wire tension", 1e-3)],
                },
            ],
        ),
        (
            "fig_b_tensioner.png",
            vec![
                Panel { title: "Stroke", ylabel: "m", series: vec![("tensioner.piston.stroke", "stroke", 1.0)] },
                Panel { title: "Cylinder force", ylabel: "kN", series: vec![("tensioner.cylinder.force", "F_cyl", 1e-3)] },
                Panel {
                    title: "Pressures",
                    ylabel: "bar",
                    series: vec![("tensioner.lpv.p", "LPV", 1e-5), ("tensioner.hpv.p", "HPV", 1e-5)],
                },
                Panel {
                    title: "Gas temperatures",
                    ylabel: "°C",
                    series: vec![("tensioner.lpv.T", "LPV", 1.0), ("tensioner.hpv.T", "HPV", 1.0)],
                },
            ],
        ),
        (
            "fig_c_flex_joints.png",
            vec![
                Panel { title: "UFJ angle", ylabel: "deg", series: vec![("riser.ufj.angle", "UFJ", deg)] },
                Panel { title: "LFJ angle", ylabel: "deg", series: vec![("riser.lfj.angle", "LFJ", deg)] },
            ],
        ),
    ]
}

/// Registers the TTF font once; false when it is not available (plots are then drawn
/// without text).
fn ensure_font() -> bool {
    static OK: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *OK.get_or_init(|| match std::fs::read(FONT_PATH) {
        Ok(bytes) => {
            let leaked: &'static [u8] = Box::leak(bytes.into_boxed_slice());
            plotters::style::register_font("sans-serif", FontStyle::Normal, leaked).is_ok()
        }
        Err(_) => {
            eprintln!("cosim plot: font {FONT_PATH} not found; drawing plots without text (install fonts-dejavu-core for labels)");
            false
        }
    })
}

const COLORS: [RGBColor; 4] = [RGBColor(31, 119, 180), RGBColor(214, 39, 40), RGBColor(44, 160, 44), RGBColor(148, 103, 189)];

/// Writes the figures for the results in `dir/results.csv`; returns the files written.
pub fn plot_dir(dir: &Path) -> Result<Vec<PathBuf>, String> {
    let csv = dir.join("results.csv");
    let (headers, cols) = super::read_csv(&csv)?;
    if headers.first().map(String::as_str) != Some("time") {
        return Err(format!("{}: the first column must be 'time'; is this a cosim results file?", csv.display()));
    }
    let col = |name: &str| headers.iter().position(|h| h == name).map(|i| &cols[i]);
    let time = &cols[0];
    let disconnect = col("riser.disconnected").and_then(|d| d.iter().position(|&x| x > 0.5).map(|i| time[i]));
    let font = ensure_font();
    let mut written = Vec::new();
    for (file, panels) in figures() {
        let panels: Vec<(Panel, Vec<(Vec<f64>, &str)>)> = panels
            .into_iter()
            .filter_map(|p| {
                let temps = p.title == "Gas temperatures";
                let data: Vec<(Vec<f64>, &str)> = p
                    .series
                    .iter()
                    .filter_map(|(h, label, scale)| {
                        col(h).map(|c| (c.iter().map(|x| if temps { x - 273.15 } else { x * scale }).collect(), *label))
                    })
                    .collect();
                if data.is_empty() {
                    None
                } else {
                    Some((p, data))
                }
            })
            .collect();
        if panels.is_empty() {
            continue;
        }
        let out = dir.join(file);
        draw(&out, time, &panels, disconnect, font).map_err(|e| format!("{}: {e}", out.display()))?;
        written.push(out);
    }
    if written.is_empty() {
        // generic: every column (at most 8) in its own panel
        let mut panels = Vec::new();
        for (k, h) in headers.iter().enumerate().skip(1).take(8) {
            let title: &'static str = Box::leak(h.clone().into_boxed_str());
            panels.push((Panel { title, ylabel: "", series: vec![] }, vec![(cols[k].clone(), title)]));
        }
        if !panels.is_empty() {
            let out = dir.join("all.png");
            draw(&out, time, &panels, disconnect, font).map_err(|e| format!("{}: {e}", out.display()))?;
            written.push(out);
        }
    }
    Ok(written)
}

fn draw(out: &Path, time: &[f64], panels: &[(Panel, Vec<(Vec<f64>, &str)>)], disconnect: Option<f64>, font: bool) -> Result<(), Box<dyn std::error::Error>> {
    let h = 260 * panels.len() as u32;
    let root = BitMapBackend::new(out, (1100, h)).into_drawing_area();
    root.fill(&WHITE)?;
    let areas = root.split_evenly((panels.len(), 1));
    let (t0, t1) = (time.first().copied().unwrap_or(0.0), time.last().copied().unwrap_or(1.0));
    let t1 = if t1 > t0 { t1 } else { t0 + 1.0 };
    for (area, (panel, data)) in areas.iter().zip(panels) {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for (d, _) in data {
            for &x in d.iter().filter(|x| x.is_finite()) {
                lo = lo.min(x);
                hi = hi.max(x);
            }
        }
        if !lo.is_finite() {
            lo = 0.0;
            hi = 1.0;
        }
        let pad = ((hi - lo) * 0.05).max(1e-12 * hi.abs().max(1.0));
        let (lo, hi) = (lo - pad, hi + pad);
        let mut builder = ChartBuilder::on(area);
        builder.margin(8);
        if font {
            builder.caption(panel.title, ("sans-serif", 18)).x_label_area_size(30).y_label_area_size(70);
        }
        let mut chart = builder.build_cartesian_2d(t0..t1, lo..hi)?;
        if font {
            chart.configure_mesh().x_desc("time [s]").y_desc(panel.ylabel).label_style(("sans-serif", 13)).draw()?;
        } else {
            chart.configure_mesh().x_labels(0).y_labels(0).draw()?;
        }
        for (k, (d, label)) in data.iter().enumerate() {
            let c = COLORS[k % COLORS.len()];
            let s = chart.draw_series(LineSeries::new(time.iter().copied().zip(d.iter().copied()).filter(|p| p.1.is_finite()), c.stroke_width(1)))?;
            if font {
                let label = label.to_string();
                s.label(label).legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c));
            }
        }
        if let Some(td) = disconnect {
            chart.draw_series(LineSeries::new(vec![(td, lo), (td, hi)], BLACK.stroke_width(1)))?;
        }
        if font {
            chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).label_font(("sans-serif", 13)).draw()?;
        }
    }
    root.present()?;
    Ok(())
}
