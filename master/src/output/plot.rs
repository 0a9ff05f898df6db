//! PNG figures of a results directory, as the system's plot description says
//! ([`super::plotspec`], copied into run.json by `cosim run`); without one, every column in its
//! own panel of `all.png`. The master knows nothing of any model's variables.
//!
//! Text is drawn with a sans-serif TrueType font found on the system (`COSIM_FONT` names one
//! explicitly; otherwise `fc-match`, then the usual font folders); without any font the plots
//! are drawn without text and a note says so.

use super::plotspec::{Panel, PlotSpec};
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// Fonts preferred when several are installed (file names).
const PREFERRED_FONTS: &[&str] = &["DejaVuSans.ttf", "LiberationSans-Regular.ttf", "NotoSans-Regular.ttf", "FreeSans.ttf", "Arial.ttf"];

/// A sans-serif TrueType font on this system, or None.
pub fn find_font() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("COSIM_FONT").map(PathBuf::from) {
        return p.is_file().then_some(p);
    }
    if let Ok(out) = std::process::Command::new("fc-match").args(["--format=%{file}", "sans-serif:style=Regular"]).output() {
        let p = PathBuf::from(String::from_utf8_lossy(&out.stdout).trim());
        if out.status.success() && p.is_file() && p.extension().is_some_and(|e| e.eq_ignore_ascii_case("ttf")) {
            return Some(p);
        }
    }
    let mut dirs: Vec<PathBuf> = vec!["/usr/share/fonts".into(), "/usr/local/share/fonts".into()];
    if let Some(h) = std::env::var_os("HOME").map(PathBuf::from) {
        dirs.push(h.join(".local/share/fonts"));
        dirs.push(h.join(".fonts"));
    }
    let mut found: Vec<PathBuf> = Vec::new();
    let mut stack: Vec<(PathBuf, u32)> = dirs.into_iter().map(|d| (d, 0)).collect();
    while let Some((d, depth)) = stack.pop() {
        let Ok(rd) = std::fs::read_dir(&d) else { continue };
        for e in rd.flatten() {
            let p = e.path();
            if p.is_dir() && depth < 4 {
                stack.push((p, depth + 1));
            } else if p.extension().is_some_and(|e| e.eq_ignore_ascii_case("ttf")) {
                found.push(p);
            }
        }
    }
    for name in PREFERRED_FONTS {
        if let Some(p) = found.iter().find(|p| p.file_name().is_some_and(|f| f == *name)) {
            return Some(p.clone());
        }
    }
    found.sort();
    found.into_iter().next()
}

/// Registers a font once; false when none is available (plots are then drawn without text).
/// `cosim plot` and the sweep's diagrams share it.
pub fn ensure_font() -> bool {
    static OK: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *OK.get_or_init(|| match find_font().and_then(|p| std::fs::read(p).ok()) {
        Some(bytes) => {
            let leaked: &'static [u8] = Box::leak(bytes.into_boxed_slice());
            plotters::style::register_font("sans-serif", FontStyle::Normal, leaked).is_ok()
        }
        None => {
            eprintln!("cosim: no TrueType font found (set COSIM_FONT, or install one, e.g. fonts-dejavu-core); drawing plots without text");
            false
        }
    })
}

const COLORS: [RGBColor; 4] = [RGBColor(31, 119, 180), RGBColor(214, 39, 40), RGBColor(44, 160, 44), RGBColor(148, 103, 189)];

/// The plot description of a results directory: from its run.json, else every column.
fn spec_for(dir: &Path, headers: &[String]) -> Result<PlotSpec, String> {
    let rj = dir.join("run.json");
    if let Ok(text) = std::fs::read_to_string(&rj) {
        let v: serde_json::Value = serde_json::from_str(&text).map_err(|e| format!("{}: {e}", rj.display()))?;
        if let Some(p) = v.get("plots").filter(|p| !p.is_null()) {
            return serde_json::from_value(p.clone()).map_err(|e| format!("{}: the plot description is invalid: {e}", rj.display()));
        }
    }
    Ok(PlotSpec::every_column(headers, 8))
}

/// A panel ready to draw: its description, the data of the series present, and the axis.
struct Ready<'a> {
    panel: &'a Panel,
    data: Vec<(Vec<f64>, String)>,
    lo: f64,
    hi: f64,
    clipped: Option<(f64, f64)>,
}

/// Writes the figures for the results in `dir` (the file run.json names, else results.csv or
/// results.parquet, whichever is there); returns the files written.
pub fn plot_dir(dir: &Path) -> Result<Vec<PathBuf>, String> {
    let named = std::fs::read_to_string(dir.join("run.json"))
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
        .and_then(|v| v["results"].as_str().map(str::to_string))
        .filter(|n| n == "results.csv" || n == "results.parquet");
    let csv = match named {
        Some(n) => dir.join(n),
        None if !dir.join("results.csv").exists() && dir.join("results.parquet").exists() => dir.join("results.parquet"),
        None => dir.join("results.csv"),
    };
    let (headers, cols) = super::read_results(&csv)?;
    if headers.first().map(String::as_str) != Some("time") {
        return Err(format!("{}: the first column must be 'time'; is this a cosim results file?", csv.display()));
    }
    let spec = spec_for(dir, &headers)?;
    let col = |name: &str| headers.iter().position(|h| h == name).map(|i| &cols[i]);
    let time = &cols[0];
    let markers: Vec<(f64, String)> = spec
        .markers
        .iter()
        .filter_map(|m| col(&m.variable).and_then(|d| d.iter().position(|&x| x > 0.5)).map(|i| (time[i], m.label.clone())))
        .collect();
    let font = ensure_font();
    let mut written = Vec::new();
    for fig in &spec.figures {
        let ready: Vec<Ready> = fig
            .panels
            .iter()
            .filter_map(|p| {
                let data: Vec<(Vec<f64>, String)> = p
                    .series
                    .iter()
                    .filter_map(|s| col(&s.variable).map(|c| (c.iter().map(|x| x * s.scale + s.offset).collect(), s.label.clone())))
                    .collect();
                if data.is_empty() {
                    return None;
                }
                let (lo, hi, clipped) = axis(&data, p.robust);
                Some(Ready { panel: p, data, lo, hi, clipped })
            })
            .collect();
        if ready.is_empty() {
            continue;
        }
        let out = dir.join(&fig.file);
        draw(&out, time, &ready, &markers, font).map_err(|e| format!("{}: {e}", out.display()))?;
        written.push(out);
    }
    Ok(written)
}

/// The y-axis range of a panel (5 % padding); robust: from the 0.5 and 99.5 percentiles, with
/// the true extremes returned when they lie outside.
fn axis(data: &[(Vec<f64>, String)], robust: bool) -> (f64, f64, Option<(f64, f64)>) {
    let mut all: Vec<f64> = data.iter().flat_map(|(d, _)| d.iter().copied()).filter(|x| x.is_finite()).collect();
    if all.is_empty() {
        return (0.0, 1.0, None);
    }
    all.sort_by(|a, b| a.total_cmp(b));
    let (min, max) = (all[0], all[all.len() - 1]);
    let (mut lo, mut hi) = (min, max);
    if robust && all.len() >= 200 {
        let q = |f: f64| all[((all.len() - 1) as f64 * f).round() as usize];
        lo = q(0.005);
        hi = q(0.995);
    }
    // a flat series (all zero, or constant to rounding) gets an axis it can be read on: ±10 % of
    // its value, or ±1 around zero; otherwise the ticks would all print the same number
    let flat = hi - lo <= 1e-9 * hi.abs().max(lo.abs());
    let pad = if flat { (0.1 * hi.abs().max(lo.abs())).max(if hi.abs().max(lo.abs()) == 0.0 { 1.0 } else { 0.0 }) } else { (hi - lo) * 0.05 };
    let (lo, hi) = (lo - pad, hi + pad);
    let clipped = (min < lo || max > hi).then_some((min, max));
    (lo, hi, clipped)
}

/// A tick label without needless decimals ("10", not "10.0"; "0.25").
fn tick(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    let s = format!("{:.4}", x);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.to_string()
    }
}

/// A number with about four significant digits.
fn readable(x: f64) -> String {
    let a = x.abs();
    if a >= 1e6 || (a != 0.0 && a < 1e-3) {
        format!("{x:.3e}")
    } else if a >= 100.0 {
        format!("{x:.0}")
    } else {
        format!("{x:.3}").trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

fn draw(out: &Path, time: &[f64], panels: &[Ready], markers: &[(f64, String)], font: bool) -> Result<(), Box<dyn std::error::Error>> {
    let h = 260 * panels.len() as u32;
    let root = BitMapBackend::new(out, (1100, h)).into_drawing_area();
    root.fill(&WHITE)?;
    let areas = root.split_evenly((panels.len(), 1));
    let (t0, t1) = (time.first().copied().unwrap_or(0.0), time.last().copied().unwrap_or(1.0));
    let t1 = if t1 > t0 { t1 } else { t0 + 1.0 };
    for (area, r) in areas.iter().zip(panels) {
        let (lo, hi) = (r.lo, r.hi);
        let mut builder = ChartBuilder::on(area);
        // room on the right so that the last time tick is not cut off
        builder.margin(8).margin_right(28);
        if font {
            let mut title = r.panel.title.clone();
            if let Some((min, max)) = r.clipped {
                title.push_str(&format!("  (axis clipped; range {} to {} {})", readable(min), readable(max), r.panel.unit));
            }
            builder.caption(title, ("sans-serif", 18)).x_label_area_size(30).y_label_area_size(70);
        }
        let mut chart = builder.build_cartesian_2d(t0..t1, lo..hi)?;
        if font {
            chart
                .configure_mesh()
                .x_desc("time [s]")
                .y_desc(if r.panel.unit.is_empty() { String::new() } else { format!("[{}]", r.panel.unit) })
                .x_label_formatter(&|x| tick(*x))
                .y_label_formatter(&|y| tick(*y))
                .label_style(("sans-serif", 13))
                .draw()?;
        } else {
            chart.configure_mesh().x_labels(0).y_labels(0).draw()?;
        }
        for (k, (d, label)) in r.data.iter().enumerate() {
            let c = COLORS[k % COLORS.len()];
            let pts = time.iter().copied().zip(d.iter().copied()).filter(|p| p.1.is_finite()).map(|(t, y)| (t, y.clamp(lo, hi)));
            let s = chart.draw_series(LineSeries::new(pts, c.stroke_width(1)))?;
            if font {
                let label = label.clone();
                s.label(label).legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
            }
        }
        for (tm, label) in markers {
            chart.draw_series(LineSeries::new(vec![(*tm, lo), (*tm, hi)], BLACK.mix(0.6).stroke_width(1)))?;
            if font && !label.is_empty() {
                chart.draw_series(std::iter::once(Text::new(format!(" {label}"), (*tm, hi), ("sans-serif", 12).into_font().color(&BLACK))))?;
            }
        }
        if font {
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .background_style(WHITE.mix(0.55))
                .border_style(BLACK.mix(0.3))
                .label_font(("sans-serif", 13))
                .draw()?;
        }
    }
    root.present()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flat_series_gets_an_axis_whose_ticks_differ() {
        // regression: an all-zero panel (the BOP contact force in calm water) had the axis
        // ±1e-12 and every tick printed "0"
        for value in [0.0, 289_305.7, -3.5e-7] {
            let (lo, hi, clipped) = axis(&[(vec![value; 1000], "s".into())], false);
            assert!(clipped.is_none());
            assert!(lo < value && value < hi, "{value}: [{lo}, {hi}]");
            let labels: Vec<String> = (0..=10).map(|k| tick(lo + (hi - lo) * k as f64 / 10.0)).collect();
            let distinct: std::collections::BTreeSet<&String> = labels.iter().collect();
            assert!(distinct.len() >= 6 || value.abs() < 1e-4, "{value}: {labels:?}");
        }
        let (lo, hi, _) = axis(&[(vec![0.0; 10], "s".into())], false);
        assert_eq!((lo, hi), (-1.0, 1.0));
    }

    #[test]
    fn ticks_have_no_needless_decimals() {
        assert_eq!(tick(10.0), "10");
        assert_eq!(tick(0.25), "0.25");
        assert_eq!(tick(-80.0), "-80");
        assert_eq!(tick(1e-9), "0");
    }

    #[test]
    fn robust_axis_ignores_a_short_spike_and_reports_it() {
        let mut d: Vec<f64> = (0..1000).map(|i| 374.0 + (i as f64 * 0.01).sin()).collect();
        d[500] = 5000.0;
        let (lo, hi, clipped) = axis(&[(d.clone(), "T".into())], true);
        assert!(lo > 370.0 && hi < 380.0, "{lo} {hi}");
        let min = d.iter().cloned().fold(f64::INFINITY, f64::min);
        assert_eq!(clipped, Some((min, 5000.0)));
        let (_, hi, clipped) = axis(&[(d, "T".into())], false);
        assert!(hi > 5000.0 && clipped.is_none());
    }
}
