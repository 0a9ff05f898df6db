//! The operability diagram of a sweep, from its folder alone (`summary.csv` and `sweep.json`):
//! `operability.csv`, `operability.png` (one panel per value of a third setting, each cell
//! coloured by its worst criterion margin, marked pass or fail, the governing criterion named,
//! the limit contour drawn) and `envelope.png`/`envelope.csv` (the largest y that passes
//! against x). `cosim sweep` writes them at its end; `cosim sweep plot DIR` again, with other
//! axes if asked.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// A criterion as the diagram needs it (from `sweep.json`).
#[derive(Clone, Debug, PartialEq)]
pub struct CritMeta {
    pub name: String,
    pub unit: String,
    /// "≥" or "≤".
    pub sense: String,
    /// The limit the summary judged with (the sweep file's override or the system file's).
    pub limit: Option<f64>,
    /// The margin that counts as 100 %: `criteria.scales`, else |limit| when it is not 0.
    pub scale: Option<f64>,
}

impl CritMeta {
    /// The margin as a fraction of the scale; a criterion without a scale counts as −1 when it
    /// fails and not at all when it passes.
    fn normalized(&self, margin: Option<f64>, pass: Option<bool>) -> Option<f64> {
        match (self.scale, margin, pass) {
            (_, _, None) => None,
            (Some(s), Some(m), _) => Some(m / s),
            (_, _, Some(false)) => Some(-1.0),
            _ => None,
        }
    }
}

/// What the diagram shows: the axes and the criteria.
#[derive(Clone, Debug)]
pub struct Layout {
    pub x: String,
    pub y: Option<String>,
    pub panel: Option<String>,
    pub units: BTreeMap<String, String>,
    pub criteria: Vec<CritMeta>,
    /// Names for values: setting → value text → label (`operability.labels`).
    pub labels: BTreeMap<String, BTreeMap<String, String>>,
}

impl Layout {
    /// A value as the diagram shows it: with its label, if it has one.
    fn shown(&self, setting: &str, value: &str) -> String {
        match self.labels.get(setting).and_then(|m| m.get(value)) {
            Some(l) => format!("{value} ({l})"),
            None => value.to_string(),
        }
    }
}

/// One cell: the cases at one (x, y, panel).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Cell {
    pub x: String,
    pub y: Option<String>,
    pub panel: Option<String>,
    /// Rows of the summary in this cell (over the other factors and the seeds).
    pub completed: usize,
    /// Of them, those whose status is ok or terminated and that pass every criterion.
    pub passed: usize,
    /// Of them, those whose status is not ok (failed, unstable, not evaluated).
    pub not_ok: usize,
    /// The worst normalized margin over the cell's cases, and the criterion (index) and its
    /// margin in the criterion's unit where it occurs.
    pub worst: Option<(f64, usize, f64)>,
}

impl Cell {
    pub fn fraction(&self) -> Option<f64> {
        (self.completed > 0).then(|| self.passed as f64 / self.completed as f64)
    }
    fn passes(&self) -> Option<bool> {
        (self.completed > 0).then_some(self.passed == self.completed)
    }
}

/// Reads the layout from `sweep.json`, with the axes overridden where given.
pub fn layout(dir: &Path, x: Option<&str>, y: Option<&str>, panel: Option<&str>) -> Result<Layout, String> {
    let p = dir.join("sweep.json");
    let text = std::fs::read_to_string(&p).map_err(|e| format!("cannot read {}: {e} (is {} the output folder of a cosim sweep?)", p.display(), dir.display()))?;
    let j: serde_json::Value = serde_json::from_str(&text).map_err(|e| format!("{}: {e}", p.display()))?;
    let columns: Vec<String> = j["columns"].as_array().map(|a| a.iter().filter_map(|v| v.as_str().map(String::from)).collect()).unwrap_or_default();
    let op = &j["operability"];
    let pick = |given: Option<&str>, key: &str| -> Result<Option<String>, String> {
        match given {
            Some("") => Ok(None),
            Some(g) if columns.iter().any(|c| c == g) => Ok(Some(g.to_string())),
            Some(g) => Err(format!("'{g}' is not a column of this sweep (columns: {})", columns.join(", "))),
            None => Ok(op[key].as_str().map(String::from)),
        }
    };
    let x = pick(x, "x")?.or_else(|| columns.first().cloned()).ok_or_else(|| format!("{}: the sweep has no factor to plot over", p.display()))?;
    let y = pick(y, "y")?;
    let panel = pick(panel, "panel")?;
    if y.as_ref() == Some(&x) || panel.as_ref().is_some_and(|p| *p == x || Some(p) == y.as_ref()) {
        return Err("x, y and the panel setting must be three different columns".into());
    }
    let units = j["column_units"].as_object().map(|m| m.iter().map(|(k, v)| (k.clone(), v.as_str().unwrap_or("").to_string())).collect()).unwrap_or_default();
    let criteria = j["criteria"]
        .as_array()
        .map(|a| {
            a.iter()
                .map(|c| CritMeta {
                    name: c["name"].as_str().unwrap_or("").to_string(),
                    unit: c["unit"].as_str().unwrap_or("").to_string(),
                    sense: c["sense"].as_str().unwrap_or("").to_string(),
                    limit: c["limit"].as_f64(),
                    scale: c["scale"].as_f64(),
                })
                .collect()
        })
        .unwrap_or_default();
    let labels = op["labels"]
        .as_object()
        .map(|m| m.iter().map(|(k, v)| (k.clone(), v.as_object().map(|o| o.iter().map(|(a, b)| (a.clone(), b.as_str().unwrap_or("").to_string())).collect()).unwrap_or_default())).collect())
        .unwrap_or_default();
    Ok(Layout { x, y, panel, units, criteria, labels })
}

/// The summary's rows, as header → text.
pub fn read_summary(dir: &Path) -> Result<Vec<BTreeMap<String, String>>, String> {
    let p = dir.join("summary.csv");
    let mut r = csv::Reader::from_path(&p).map_err(|e| format!("cannot read {}: {e}", p.display()))?;
    let head: Vec<String> = r.headers().map_err(|e| format!("{}: {e}", p.display()))?.iter().map(String::from).collect();
    let mut rows = Vec::new();
    for rec in r.records() {
        let rec = rec.map_err(|e| format!("{}: {e}", p.display()))?;
        rows.push(head.iter().cloned().zip(rec.iter().map(String::from)).collect());
    }
    Ok(rows)
}

/// The cells, in the order the rows first reach them.
pub fn cells(l: &Layout, rows: &[BTreeMap<String, String>]) -> Vec<Cell> {
    let mut cells: Vec<Cell> = Vec::new();
    let get = |r: &BTreeMap<String, String>, k: &str| r.get(k).cloned().unwrap_or_default();
    for r in rows {
        let (x, y, panel) = (get(r, &l.x), l.y.as_ref().map(|k| get(r, k)), l.panel.as_ref().map(|k| get(r, k)));
        let k = match cells.iter().position(|c| c.x == x && c.y == y && c.panel == panel) {
            Some(k) => k,
            None => {
                cells.push(Cell { x, y, panel, ..Cell::default() });
                cells.len() - 1
            }
        };
        let c = &mut cells[k];
        c.completed += 1;
        let status = get(r, "status");
        if status != "ok" && status != "terminated" {
            c.not_ok += 1;
        }
        if get(r, "all pass") == "true" {
            c.passed += 1;
        }
        for (i, m) in l.criteria.iter().enumerate() {
            let margin = get(r, &format!("{} margin", m.name)).parse::<f64>().ok();
            let pass = match get(r, &format!("{} pass", m.name)).as_str() {
                "true" => Some(true),
                "false" => Some(false),
                _ => None,
            };
            if let Some(n) = m.normalized(margin, pass) {
                if c.worst.map_or(true, |(w, ..)| n < w) {
                    c.worst = Some((n, i, margin.unwrap_or(f64::NAN)));
                }
            }
        }
    }
    cells
}

/// Distinct values of one axis in the order of first appearance.
fn values(cells: &[Cell], f: impl Fn(&Cell) -> Option<String>) -> Vec<String> {
    let mut v: Vec<String> = Vec::new();
    for c in cells {
        if let Some(s) = f(c) {
            if !v.contains(&s) {
                v.push(s);
            }
        }
    }
    v
}

/// The x values, the y values and the panel values of the cells, each in the order of first
/// appearance (`[None]` for a y or panel the layout has not).
fn axes(l: &Layout, cells: &[Cell]) -> (Vec<String>, Vec<Option<String>>, Vec<Option<String>>) {
    let all = |on: bool, f: fn(&Cell) -> Option<String>| if on { values(cells, f).into_iter().map(Some).collect() } else { vec![None] };
    (values(cells, |c| Some(c.x.clone())), all(l.y.is_some(), |c| c.y.clone()), all(l.panel.is_some(), |c| c.panel.clone()))
}

fn axis_name(l: &Layout, name: &str) -> String {
    match l.units.get(name).map(String::as_str) {
        Some("") | None => name.to_string(),
        Some(u) => format!("{name} [{u}]"),
    }
}

fn num(v: Option<f64>) -> String {
    v.map(|x| format!("{x}")).unwrap_or_default()
}

/// A margin with three significant digits and its unit.
fn short(v: f64, unit: &str) -> String {
    let a = v.abs();
    let s = if a == 0.0 || !a.is_finite() {
        format!("{v}")
    } else if !(1e-3..1e4).contains(&a) {
        format!("{v:.2e}")
    } else {
        let d = (2 - a.log10().floor() as i32).clamp(0, 6) as usize;
        format!("{v:.d$}")
    };
    if unit.is_empty() || unit == "1" { s } else { format!("{s} {unit}") }
}

/// operability.csv: one row per cell.
pub fn write_csv(l: &Layout, cells: &[Cell], path: &Path) -> std::io::Result<()> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut h = vec![l.x.clone()];
    h.extend(l.y.iter().cloned());
    h.extend(l.panel.iter().cloned());
    h.extend(["completed", "passed", "fraction passing", "not ok", "worst margin (fraction of scale)", "governing criterion", "governing margin", "governing unit"].map(String::from));
    w.write_record(&h)?;
    for c in cells {
        let mut r = vec![c.x.clone()];
        r.extend(c.y.iter().cloned());
        r.extend(c.panel.iter().cloned());
        let (n, name, m, u) = match c.worst {
            Some((n, i, m)) => (num(Some(n)), l.criteria[i].name.clone(), num(Some(m).filter(|m| m.is_finite())), l.criteria[i].unit.clone()),
            None => Default::default(),
        };
        r.extend([c.completed.to_string(), c.passed.to_string(), num(c.fraction()), c.not_ok.to_string(), n, name, m, u]);
        w.write_record(&r)?;
    }
    let bytes = w.into_inner().map_err(|e| std::io::Error::other(e.to_string()))?;
    super::run::write_atomic(path, &bytes)
}

/// The table as text: per panel, one row per y value, one column per x value, passed/completed.
pub fn text(l: &Layout, cells: &[Cell]) -> String {
    let (xs, ys, panels) = axes(l, cells);
    let mut s = String::new();
    for p in &panels {
        if let (Some(pn), Some(pv)) = (&l.panel, p) {
            s.push_str(&format!("{pn} = {}:\n", l.shown(pn, pv)));
        }
        let corner = format!("{} \\ {}", l.y.as_deref().unwrap_or(""), l.x);
        let w0 = corner.chars().count().max(ys.iter().map(|y| y.as_deref().unwrap_or("").chars().count()).max().unwrap_or(0));
        s.push_str(&format!("{corner:<w0$}"));
        for x in &xs {
            s.push_str(&format!(" {x:>9}"));
        }
        s.push('\n');
        // the largest y on top, as in the diagram
        for y in ys.iter().rev() {
            s.push_str(&format!("{:<w0$}", y.as_deref().unwrap_or("")));
            for x in &xs {
                let cell = cells.iter().find(|c| c.x == *x && c.y == *y && c.panel == *p);
                let t = cell.map(|c| format!("{}/{}", c.passed, c.completed)).unwrap_or_else(|| "-".into());
                s.push_str(&format!(" {t:>9}"));
            }
            s.push('\n');
        }
    }
    s
}

/// One line of the envelope: the panel value (None: over every panel) and, per x, the largest
/// passing y (None: even the smallest fails).
pub type EnvelopeLine = (Option<String>, Vec<(f64, Option<f64>)>);

/// The envelope: per panel value (and over all of them), per x, the largest y such that every
/// cell at that x with a y up to it has completed and passes; None where the lowest fails.
pub fn envelope(l: &Layout, cells: &[Cell]) -> Option<Vec<EnvelopeLine>> {
    l.y.as_ref()?;
    let parse = |s: &str| s.parse::<f64>().ok().filter(|v| v.is_finite());
    let (xs, _, panels) = axes(l, cells);
    let mut ys: Vec<f64> = values(cells, |c| c.y.clone()).iter().map(|s| parse(s)).collect::<Option<Vec<_>>>()?;
    let xv: Vec<f64> = xs.iter().map(|s| parse(s)).collect::<Option<Vec<_>>>()?;
    ys.sort_by(f64::total_cmp);
    let limit = |x: &str, p: Option<&Option<String>>| -> Option<f64> {
        let mut best = None;
        for y in &ys {
            let here: Vec<&Cell> = cells.iter().filter(|c| c.x == x && c.y.as_deref().and_then(parse) == Some(*y) && p.map_or(true, |p| c.panel == *p)).collect();
            if here.is_empty() || !here.iter().all(|c| c.passes() == Some(true)) {
                break;
            }
            best = Some(*y);
        }
        best
    };
    let mut out: Vec<EnvelopeLine> = Vec::new();
    for p in &panels {
        out.push((p.clone(), xs.iter().zip(&xv).map(|(x, v)| (*v, limit(x, Some(p)))).collect()));
    }
    if l.panel.is_some() {
        out.push((None, xs.iter().zip(&xv).map(|(x, v)| (*v, limit(x, None))).collect()));
    }
    Some(out)
}

fn write_envelope_csv(l: &Layout, env: &[EnvelopeLine], path: &Path) -> std::io::Result<()> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let yn = l.y.clone().unwrap_or_default();
    w.write_record([l.panel.clone().unwrap_or_else(|| "panel".into()), l.x.clone(), format!("largest {yn} passing")])?;
    for (p, pts) in env {
        for (x, y) in pts {
            w.write_record([p.clone().unwrap_or_else(|| "all".into()), format!("{x}"), num(*y)])?;
        }
    }
    let bytes = w.into_inner().map_err(|e| std::io::Error::other(e.to_string()))?;
    super::run::write_atomic(path, &bytes)
}

/// The files `cosim sweep plot` (and the end of `cosim sweep`) writes, and the text table.
pub struct Written {
    pub files: Vec<PathBuf>,
    pub text: String,
}

/// Writes operability.csv, operability.png and, with numeric x and y, envelope.csv and
/// envelope.png into `into` (the sweep folder by default), from the sweep folder `dir`.
pub fn write_all(dir: &Path, l: &Layout, into: &Path) -> Result<Written, String> {
    let rows = read_summary(dir)?;
    let cells = cells(l, &rows);
    let mut files = Vec::new();
    let csv_path = into.join("operability.csv");
    write_csv(l, &cells, &csv_path).map_err(|e| format!("cannot write {}: {e}", csv_path.display()))?;
    files.push(csv_path);
    let png = into.join("operability.png");
    if !cells.is_empty() {
        draw_panels(l, &cells, &png).map_err(|e| format!("cannot draw {}: {e}", png.display()))?;
        files.push(png);
    }
    if let Some(env) = envelope(l, &cells) {
        let p = into.join("envelope.csv");
        write_envelope_csv(l, &env, &p).map_err(|e| format!("cannot write {}: {e}", p.display()))?;
        files.push(p);
        let p = into.join("envelope.png");
        let top = values(&cells, |c| c.y.clone()).iter().filter_map(|y| y.parse::<f64>().ok()).fold(0.0, f64::max);
        draw_envelope(l, &env, top, &p).map_err(|e| format!("cannot draw {}: {e}", p.display()))?;
        files.push(p);
    }
    Ok(Written { files, text: text(l, &cells) })
}

/// The colour of a normalized margin: red below 0 (deeper for more), green above.
fn colour(n: Option<f64>) -> plotters::style::RGBColor {
    use plotters::style::RGBColor;
    let Some(n) = n else { return RGBColor(215, 215, 215) };
    let n = n.clamp(-1.0, 1.0);
    let mix = |a: (f64, f64, f64), b: (f64, f64, f64), t: f64| RGBColor((a.0 + (b.0 - a.0) * t) as u8, (a.1 + (b.1 - a.1) * t) as u8, (a.2 + (b.2 - a.2) * t) as u8);
    if n < 0.0 {
        mix((245.0, 190.0, 170.0), (175.0, 25.0, 30.0), -n)
    } else {
        mix((200.0, 235.0, 195.0), (30.0, 130.0, 60.0), n)
    }
}

const CELL_W: u32 = 118;
const CELL_H: u32 = 54;

fn draw_panels(l: &Layout, cells: &[Cell], path: &Path) -> Result<(), Box<dyn std::error::Error>> {
    use plotters::prelude::*;
    let text_ok = crate::output::plot::ensure_font();
    let (xs, ys, panels) = axes(l, cells);
    let per_row = panels.len().min(3) as u32;
    let panel_rows = panels.len().div_ceil(3) as u32;
    let (pw, ph) = (110 + CELL_W * xs.len() as u32, 110 + CELL_H * ys.len() as u32);
    let legend_h = 110 + 18 * l.criteria.len() as u32;
    let (w, h) = ((pw * per_row).max(640), ph * panel_rows + legend_h + 40);
    let root = BitMapBackend::new(path, (w, h)).into_drawing_area();
    root.fill(&WHITE)?;
    let (top, legend) = root.split_vertically(40 + ph * panel_rows);
    let (title, grid) = top.split_vertically(40);
    if text_ok {
        title.draw(&Text::new("Operability: worst criterion margin per cell (green passes, red fails)", (12, 12), ("sans-serif", 19).into_font()))?;
    }
    let areas = grid.split_evenly((panel_rows as usize, per_row as usize));
    let yname = l.y.clone().unwrap_or_default();
    for (k, p) in panels.iter().enumerate() {
        let area = &areas[k];
        let mut b = ChartBuilder::on(area);
        b.margin(8).x_label_area_size(40).y_label_area_size(if l.y.is_some() { 62 } else { 10 });
        if text_ok {
            if let (Some(pn), Some(pv)) = (&l.panel, p) {
                b.caption(format!("{} = {}", axis_name(l, pn), l.shown(pn, pv)), ("sans-serif", 16));
            }
        }
        let mut chart = b.build_cartesian_2d(-0.5f64..xs.len() as f64 - 0.5, -0.5f64..ys.len() as f64 - 0.5)?;
        if text_ok {
            let xs2: Vec<String> = xs.iter().map(|x| l.shown(&l.x, x)).collect();
            let ys2: Vec<String> = ys.iter().map(|y| y.as_ref().map(|y| l.shown(&yname, y)).unwrap_or_default()).collect();
            chart
                .configure_mesh()
                .disable_mesh()
                .x_desc(axis_name(l, &l.x))
                .y_desc(if l.y.is_some() { axis_name(l, &yname) } else { String::new() })
                .x_labels(xs.len() * 4 + 1)
                .y_labels(ys.len() * 4 + 1)
                .x_label_formatter(&move |v| category(&xs2, *v))
                .y_label_formatter(&move |v| category(&ys2, *v))
                .label_style(("sans-serif", 13))
                .draw()?;
        }
        let at = |x: &String, y: &Option<String>| cells.iter().find(|c| c.x == *x && c.y == *y && c.panel == *p);
        for (i, x) in xs.iter().enumerate() {
            for (j, y) in ys.iter().enumerate() {
                let (i, jf) = (i as f64, j as f64);
                let c = at(x, y);
                let n = c.and_then(|c| if c.completed == c.not_ok { None } else { c.worst.map(|w| w.0) });
                chart.draw_series(std::iter::once(Rectangle::new([(i - 0.49, jf - 0.49), (i + 0.49, jf + 0.49)], colour(n).filled())))?;
                if !text_ok {
                    continue;
                }
                let Some(c) = c else { continue };
                let dark = n.is_some_and(|n| n.abs() > 0.55);
                let ink = if dark { WHITE } else { BLACK };
                let head = match c.passes() {
                    _ if c.not_ok == c.completed => "no result".to_string(),
                    Some(true) => "pass".to_string(),
                    _ if c.completed > 1 => format!("FAIL {}/{}", c.completed - c.passed, c.completed),
                    _ => "FAIL".to_string(),
                };
                chart.draw_series(std::iter::once(Text::new(head, (i - 0.44, jf + 0.42), ("sans-serif", 14).into_font().color(&ink))))?;
                if let Some((_, g, m)) = c.worst {
                    let line = if m.is_finite() { format!("#{} {}", g + 1, short(m, &l.criteria[g].unit)) } else { format!("#{}", g + 1) };
                    chart.draw_series(std::iter::once(Text::new(line, (i - 0.44, jf + 0.02), ("sans-serif", 13).into_font().color(&ink))))?;
                }
                if c.not_ok > 0 && c.not_ok < c.completed {
                    chart.draw_series(std::iter::once(Text::new(format!("{} not ok", c.not_ok), (i - 0.44, jf - 0.22), ("sans-serif", 12).into_font().color(&ink))))?;
                }
            }
        }
        // the limit contour: the cell edges between a cell that passes and one that fails
        let pass = |i: usize, j: usize| at(&xs[i], &ys[j]).and_then(|c| if c.not_ok == c.completed { None } else { c.passes() });
        let mut segs: Vec<[(f64, f64); 2]> = Vec::new();
        for i in 0..xs.len() {
            for j in 0..ys.len() {
                let (fi, fj) = (i as f64, j as f64);
                if i + 1 < xs.len() && matches!((pass(i, j), pass(i + 1, j)), (Some(a), Some(b)) if a != b) {
                    segs.push([(fi + 0.5, fj - 0.5), (fi + 0.5, fj + 0.5)]);
                }
                if j + 1 < ys.len() && matches!((pass(i, j), pass(i, j + 1)), (Some(a), Some(b)) if a != b) {
                    segs.push([(fi - 0.5, fj + 0.5), (fi + 0.5, fj + 0.5)]);
                }
            }
        }
        chart.draw_series(segs.into_iter().map(|s| PathElement::new(s.to_vec(), BLACK.stroke_width(4))))?;
    }
    // the legend: the criteria, the colour scale, the contour
    if text_ok {
        let f = ("sans-serif", 13).into_font();
        let mut yy = 8i32;
        legend.draw(&Text::new("Criteria (#: the governing one in a cell, with its margin there):", (12, yy), f.clone()))?;
        yy += 20;
        for (i, c) in l.criteria.iter().enumerate() {
            let lim = c.limit.map(|v| short(v, &c.unit)).unwrap_or_default();
            let scale = match c.scale {
                Some(s) => format!("100 % = {}", short(s, &c.unit)),
                None => "no scale: red at -100 % when it fails".into(),
            };
            legend.draw(&Text::new(format!("#{}  {}  ({} {lim}; {scale})", i + 1, c.name, c.sense), (20, yy), f.clone()))?;
            yy += 18;
        }
        yy += 10;
        legend.draw(&Text::new("margin / scale:", (12, yy), f.clone()))?;
        for k in 0..=40 {
            let n = -1.0 + k as f64 / 20.0;
            let x0 = 130 + k * 9;
            legend.draw(&Rectangle::new([(x0, yy - 2), (x0 + 9, yy + 16)], colour(Some(n)).filled()))?;
        }
        for (lbl, k) in [("-100 %", 0), ("0", 20), ("+100 %", 40)] {
            legend.draw(&Text::new(lbl, (124 + k * 9, yy + 20), f.clone()))?;
        }
        legend.draw(&Rectangle::new([(530, yy - 2), (548, yy + 16)], colour(None).filled()))?;
        legend.draw(&Text::new("no result", (554, yy), f.clone()))?;
        yy += 44;
        legend.draw(&PathElement::new(vec![(14, yy + 7), (60, yy + 7)], BLACK.stroke_width(4)))?;
        legend.draw(&Text::new("limit contour: between cells that pass and cells that fail", (70, yy), f.clone()))?;
    }
    root.present()?;
    Ok(())
}

/// The category name at an integer position of an axis, nothing between.
fn category(names: &[String], v: f64) -> String {
    let k = v.round();
    if (v - k).abs() > 1e-6 || k < 0.0 {
        return String::new();
    }
    names.get(k as usize).cloned().unwrap_or_default()
}

fn draw_envelope(l: &Layout, env: &[EnvelopeLine], top: f64, path: &Path) -> Result<(), Box<dyn std::error::Error>> {
    use plotters::prelude::*;
    let text_ok = crate::output::plot::ensure_font();
    let yname = l.y.clone().unwrap_or_default();
    let all: Vec<f64> = env.iter().flat_map(|(_, p)| p.iter().map(|q| q.0)).collect();
    let (x0, x1) = (all.iter().cloned().fold(f64::INFINITY, f64::min), all.iter().cloned().fold(f64::NEG_INFINITY, f64::max));
    // the axis spans the sweep's y values, with room for the legend
    let y1 = top;
    let pad = ((x1 - x0) * 0.05).max(0.5);
    let root = BitMapBackend::new(path, (820, 520)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut b = ChartBuilder::on(&root);
    b.margin(16).x_label_area_size(45).y_label_area_size(70);
    if text_ok {
        b.caption(format!("Largest {} that passes every criterion (and every smaller one does)", axis_name(l, &yname)), ("sans-serif", 17));
    }
    let mut chart = b.build_cartesian_2d((x0 - pad)..(x1 + pad), 0.0..(y1 * 1.35).max(1.0))?;
    if text_ok {
        chart.configure_mesh().x_desc(axis_name(l, &l.x)).y_desc(format!("largest {} passing", axis_name(l, &yname))).label_style(("sans-serif", 13)).draw()?;
    }
    let palette = [RGBColor(31, 119, 180), RGBColor(255, 127, 14), RGBColor(44, 160, 44), RGBColor(148, 103, 189), RGBColor(140, 86, 75), RGBColor(227, 119, 194)];
    // the line over every panel value first and widest, so that the panels' lines show on it
    let order: Vec<usize> = (0..env.len()).rev().collect();
    for k in order {
        let (p, pts) = &env[k];
        let (col, width, label) = match p {
            Some(v) => (palette[k % palette.len()], 2, format!("{} = {}", l.panel.clone().unwrap_or_default(), l.shown(l.panel.as_deref().unwrap_or(""), v))),
            None if l.panel.is_some() => (RGBColor(120, 120, 120), 7, format!("every {}", l.panel.clone().unwrap_or_default())),
            None => (palette[0], 3, "envelope".to_string()),
        };
        // a line through the x values where some y passes; a cross at 0 where none does
        let line: Vec<(f64, f64)> = pts.iter().filter_map(|(x, y)| y.map(|y| (*x, y))).collect();
        let s = chart.draw_series(LineSeries::new(line.clone(), col.stroke_width(width)))?;
        if text_ok {
            s.label(label).legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(width)));
        }
        chart.draw_series(line.iter().map(|&(x, y)| Circle::new((x, y), 4, col.filled())))?;
        chart.draw_series(pts.iter().filter(|q| q.1.is_none()).map(|&(x, _)| Cross::new((x, 0.0), 6, col.stroke_width(2))))?;
    }
    if text_ok {
        chart.configure_series_labels().background_style(WHITE.mix(0.85)).border_style(BLACK).label_font(("sans-serif", 13)).position(SeriesLabelPosition::UpperRight).draw()?;
        root.draw(&Text::new("x at 0: even the smallest value fails", (90, 500), ("sans-serif", 12).into_font()))?;
    }
    root.present()?;
    Ok(())
}
