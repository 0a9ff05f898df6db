//! Results: the CSV recorder (time first, `instance.variable` headers), power-bond energy
//! residuals, and plots ([`plot`]).

pub mod plot;

use crate::algorithm::{Slave, StepInfo, Value, VarType};
use serde::Serialize;
use std::io::Write;
use std::path::Path;

/// One recorded column.
#[derive(Clone, Debug, Serialize)]
pub struct Column {
    pub header: String,
    pub slave: usize,
    pub vr: u32,
    pub ty: VarType,
}

/// Matches `name` against a glob with `*` (any run) and `?` (one character).
pub fn glob_match(pattern: &str, name: &str) -> bool {
    let p: Vec<char> = pattern.chars().collect();
    let n: Vec<char> = name.chars().collect();
    let (mut pi, mut ni) = (0usize, 0usize);
    let (mut star, mut mark) = (None::<usize>, 0usize);
    while ni < n.len() {
        if pi < p.len() && (p[pi] == '?' || p[pi] == n[ni]) {
            pi += 1;
            ni += 1;
        } else if pi < p.len() && p[pi] == '*' {
            star = Some(pi);
            mark = ni;
            pi += 1;
        } else if let Some(s) = star {
            pi = s + 1;
            mark += 1;
            ni = mark;
        } else {
            return false;
        }
    }
    while pi < p.len() && p[pi] == '*' {
        pi += 1;
    }
    pi == p.len()
}

/// True when `name` matches any of the comma-separated globs (or `globs` is empty).
pub fn selected(globs: &[String], name: &str) -> bool {
    globs.is_empty() || globs.iter().any(|g| glob_match(g.trim(), name))
}

/// Writes `results.csv` rows as the run goes (every `every`-th communication point and the
/// last one). Booleans are written as 0/1 so that every column is numeric.
pub struct Recorder {
    writer: csv::Writer<std::io::BufWriter<std::fs::File>>,
    columns: Vec<Column>,
    every: u64,
    iterations_column: bool,
    rows: u64,
    /// grouped reads: for each slave, (vrs, column indices) per type
    groups: Vec<(usize, VarType, Vec<u32>, Vec<usize>)>,
    row: Vec<String>,
    last_written: Option<u64>,
    n_steps: u64,
}

impl Recorder {
    pub fn create(path: &Path, columns: Vec<Column>, every: u64, iterations_column: bool, n_steps: u64) -> std::io::Result<Recorder> {
        let f = std::fs::File::create(path)?;
        let mut writer = csv::Writer::from_writer(std::io::BufWriter::new(f));
        let mut header = vec!["time".to_string()];
        header.extend(columns.iter().map(|c| c.header.clone()));
        if iterations_column {
            header.push("cosim.iterations".into());
        }
        writer.write_record(&header).map_err(std::io::Error::other)?;
        let mut groups: Vec<(usize, VarType, Vec<u32>, Vec<usize>)> = Vec::new();
        for (k, c) in columns.iter().enumerate() {
            match groups.iter_mut().find(|g| g.0 == c.slave && g.1 == c.ty) {
                Some(g) => {
                    g.2.push(c.vr);
                    g.3.push(k);
                }
                None => groups.push((c.slave, c.ty, vec![c.vr], vec![k])),
            }
        }
        let row = vec![String::new(); columns.len()];
        Ok(Recorder { writer, columns, every: every.max(1), iterations_column, rows: 0, groups, row, last_written: None, n_steps })
    }

    pub fn columns(&self) -> &[Column] {
        &self.columns
    }

    pub fn rows(&self) -> u64 {
        self.rows
    }

    /// Records one communication point if it is selected by the decimation.
    pub fn record(&mut self, info: StepInfo, slaves: &mut [Box<dyn Slave>]) -> Result<(), String> {
        if info.step_index % self.every != 0 && info.step_index != self.n_steps {
            return Ok(());
        }
        if self.last_written == Some(info.step_index) {
            return Ok(());
        }
        for (slave, ty, vrs, idx) in &self.groups {
            let s = &mut slaves[*slave];
            match ty {
                VarType::Real => {
                    let mut v = vec![0.0; vrs.len()];
                    s.get_real(vrs, &mut v).map_err(|e| e.to_string())?;
                    for (k, x) in idx.iter().zip(v) {
                        self.row[*k] = format_f64(x);
                    }
                }
                VarType::Integer => {
                    let mut v = vec![0; vrs.len()];
                    s.get_integer(vrs, &mut v).map_err(|e| e.to_string())?;
                    for (k, x) in idx.iter().zip(v) {
                        self.row[*k] = x.to_string();
                    }
                }
                VarType::Boolean => {
                    let mut v = vec![false; vrs.len()];
                    s.get_boolean(vrs, &mut v).map_err(|e| e.to_string())?;
                    for (k, x) in idx.iter().zip(v) {
                        self.row[*k] = (x as i32).to_string();
                    }
                }
                VarType::String => {
                    let v = s.get_string(vrs).map_err(|e| e.to_string())?;
                    for (k, x) in idx.iter().zip(v) {
                        self.row[*k] = x;
                    }
                }
            }
        }
        let mut rec = Vec::with_capacity(self.row.len() + 2);
        rec.push(format_f64(info.time));
        rec.extend(self.row.iter().cloned());
        if self.iterations_column {
            rec.push(info.iterations.to_string());
        }
        self.writer.write_record(&rec).map_err(|e| e.to_string())?;
        self.rows += 1;
        self.last_written = Some(info.step_index);
        Ok(())
    }

    /// Flushes everything written so far to disk.
    pub fn flush(&mut self) -> std::io::Result<()> {
        self.writer.flush()
    }
}

/// Shortest text that reads back to the same f64.
pub fn format_f64(x: f64) -> String {
    let mut b = ryu_like(x);
    if b == "-0" {
        b = "0".into();
    }
    b
}

fn ryu_like(x: f64) -> String {
    // Rust's Display for f64 prints the shortest round-tripping decimal.
    format!("{x}")
}

/// A power bond resolved to variable references, accumulating Σ h·(F_out·v_in − F_in·v_out).
#[derive(Clone, Debug, Serialize)]
pub struct BondAccumulator {
    pub name: String,
    #[serde(skip)]
    refs: [(usize, u32); 4],
    /// Σ h·F_out·v_in: energy through the bond as seen by the force side.
    pub energy_force_side: f64,
    /// Σ h·F_in·v_out: as seen by the velocity side.
    pub energy_velocity_side: f64,
    /// Difference of the two: energy created or destroyed by the exchange.
    pub residual: f64,
    #[serde(skip)]
    last_time: Option<f64>,
}

impl BondAccumulator {
    /// `refs`: force output, force input, velocity output, velocity input (slave, vr).
    pub fn new(name: &str, refs: [(usize, u32); 4]) -> Self {
        BondAccumulator { name: name.into(), refs, energy_force_side: 0.0, energy_velocity_side: 0.0, residual: 0.0, last_time: None }
    }

    /// Adds the step that ended at `info.time`, with the input values held during it.
    pub fn accumulate(&mut self, info: StepInfo, slaves: &mut [Box<dyn Slave>]) -> Result<(), String> {
        let mut v = [0.0; 4];
        for (k, (s, vr)) in self.refs.iter().enumerate() {
            let mut x = [0.0];
            slaves[*s].get_real(&[*vr], &mut x).map_err(|e| e.to_string())?;
            v[k] = x[0];
        }
        if let Some(t0) = self.last_time {
            let h = info.time - t0;
            let a = h * v[0] * v[3];
            let b = h * v[1] * v[2];
            self.energy_force_side += a;
            self.energy_velocity_side += b;
            self.residual = self.energy_force_side - self.energy_velocity_side;
        }
        self.last_time = Some(info.time);
        Ok(())
    }
}

/// Reads a results CSV into headers and numeric columns (non-numeric cells become NaN).
pub fn read_csv(path: &Path) -> Result<(Vec<String>, Vec<Vec<f64>>), String> {
    let mut r = csv::Reader::from_path(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let headers: Vec<String> = r.headers().map_err(|e| format!("{}: {e}", path.display()))?.iter().map(str::to_string).collect();
    let mut cols = vec![Vec::new(); headers.len()];
    for rec in r.records() {
        let rec = rec.map_err(|e| format!("{}: {e}", path.display()))?;
        for (k, f) in rec.iter().enumerate() {
            if k < cols.len() {
                cols[k].push(f.parse::<f64>().unwrap_or(f64::NAN));
            }
        }
    }
    Ok((headers, cols))
}

/// Writes pretty JSON.
pub fn write_json(path: &Path, v: &serde_json::Value) -> std::io::Result<()> {
    let mut f = std::fs::File::create(path)?;
    f.write_all(serde_json::to_string_pretty(v).map_err(std::io::Error::other)?.as_bytes())?;
    f.write_all(b"\n")
}

/// Value as JSON.
pub fn value_json(v: &Value) -> serde_json::Value {
    match v {
        Value::Real(x) => serde_json::json!(x),
        Value::Integer(i) => serde_json::json!(i),
        Value::Boolean(b) => serde_json::json!(b),
        Value::String(s) => serde_json::json!(s),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn globs() {
        assert!(glob_match("riser.*", "riser.lmrp.z"));
        assert!(glob_match("*.p", "tensioner.lpv.p"));
        assert!(!glob_match("*.p", "tensioner.lpv.T"));
        assert!(glob_match("t?nsioner.*", "tensioner.x"));
        assert!(glob_match("*", ""));
        assert!(!glob_match("a", "ab"));
    }

    #[test]
    fn floats_round_trip() {
        for x in [0.1, -1.0 / 3.0, 1e-300, 12345.678] {
            assert_eq!(format_f64(x).parse::<f64>().unwrap(), x);
        }
    }
}
