//! Results: the CSV recorder (time first, `instance.variable` headers), power-bond energy
//! residuals, and plots ([`plot`]).

pub mod parquet;
pub mod plot;
pub mod plotspec;

use crate::algorithm::{Handle, Observation, StepInfo, VarRef, VarType, Watch};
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

/// A system name from a file (`name` of an .ssd) made safe as one directory name under
/// `out/`: characters other than ASCII letters, digits, `-`, `_` and `.` become `_`, and a
/// result that is empty or made only of dots becomes `_` + the rest, so that content can
/// never choose an absolute path, a drive, a separator or a parent directory.
pub fn safe_dir_name(name: &str) -> String {
    let mut s: String = name
        .chars()
        .take(128)
        .map(|c| if c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.') { c } else { '_' })
        .collect();
    if s.chars().all(|c| c == '.') {
        s.insert(0, '_');
    }
    s
}

/// The default output directory of a run of the system named `name`: `out/<safe name>`.
pub fn default_output_dir(name: &str) -> std::path::PathBuf {
    Path::new("out").join(safe_dir_name(name))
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

/// Rows are handed over in batches: one channel message (and at most one wake-up of the writer)
/// per `BATCH` rows instead of per row.
const BATCH: usize = 512;

/// Emptied batches the writer hands back for reuse (more in flight are allocated and dropped).
const SPARE_BATCHES: usize = 4;

/// Which of [`Rows`]' buffers a column's values are in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Kind {
    /// `f` (Real)
    F,
    /// `i` (Integer; Boolean as 0/1)
    I,
    /// `s` (String)
    S,
}

impl Kind {
    pub(crate) fn of(ty: VarType) -> Kind {
        match ty {
            VarType::Real => Kind::F,
            VarType::Integer | VarType::Boolean => Kind::I,
            VarType::String => Kind::S,
        }
    }
}

/// Whole rows in typed buffers: each row's reals in `f`, its integers and Booleans in `i`, its
/// texts in `s`, in column order, row after row (the columns' [`Kind`]s say which buffer each
/// column takes its value from). The writer thread hands the emptied buffers back
/// ([`Recorder`]'s spares): a profile of full recording had the stepping thread in malloc for a
/// Vec per row and the writer in free for it, the two threads contending for the allocator's
/// lock (futex wake-ups), and later the row's 24-byte cells in the stores of the stepping
/// thread; a real now takes its 8 bytes.
#[derive(Default)]
pub(crate) struct Rows {
    pub(crate) f: Vec<f64>,
    pub(crate) i: Vec<i32>,
    pub(crate) s: Vec<std::sync::Arc<str>>,
    /// number of rows
    pub(crate) n: usize,
}

impl Rows {
    /// Empties the buffers, keeping their capacity.
    pub(crate) fn clear(&mut self) {
        self.f.clear();
        self.i.clear();
        self.s.clear();
        self.n = 0;
    }

    /// Whether the buffers hold `n` rows of columns of the kinds `kinds`.
    pub(crate) fn fits(&self, kinds: &[Kind]) -> bool {
        let count = |k: Kind| kinds.iter().filter(|&&x| x == k).count() * self.n;
        self.f.len() == count(Kind::F) && self.i.len() == count(Kind::I) && self.s.len() == count(Kind::S)
    }
}

enum Msg {
    Rows(Rows),
    Flush(std::sync::mpsc::SyncSender<std::io::Result<()>>),
}

/// Writes `results.csv` rows as the run goes (every `every`-th communication point and the
/// last one). Booleans are written as 0/1 so that every column is numeric.
///
/// Writes results.csv. The simulation thread only reads the values (grouped fmi2Get calls) and hands
/// each row to a writer thread that formats and writes it, so on a machine with two cores the text
/// formatting (most of the cost of a full-resolution CSV) runs beside the co-simulation instead of
/// after each step.
pub struct Recorder {
    tx: Option<std::sync::mpsc::SyncSender<Msg>>,
    writer: Option<std::thread::JoinHandle<std::io::Result<()>>>,
    columns: Vec<Column>,
    every: u64,
    iterations_column: bool,
    rows: u64,
    /// each column's place in the run's observation
    handles: Vec<Handle>,
    /// set by the writer thread when a write failed (a full disk): the run stops
    failed: std::sync::Arc<std::sync::atomic::AtomicBool>,
    last_written: Option<u64>,
    n_steps: u64,
    /// rows not yet sent
    pending: Rows,
    spares: std::sync::mpsc::Receiver<Rows>,
    /// per column: the text last recorded (String columns)
    texts: Vec<Option<std::sync::Arc<str>>>,
    /// values per row in each of [`Rows`]' buffers (f, i, s)
    per_row: (usize, usize, usize),
}

fn write_f64(w: &mut impl std::io::Write, x: f64) -> std::io::Result<()> {
    if x == 0.0 {
        w.write_all(b"0")
    } else if x.is_finite() {
        // the shortest text that reads back to the same f64 (Ryū: several times faster than
        // the standard formatter, which was a quarter of a full-output run's CPU time);
        // "1.0" is written "1" as before
        let mut buf = ryu::Buffer::new();
        let t = buf.format_finite(x);
        w.write_all(t.strip_suffix(".0").unwrap_or(t).as_bytes())
    } else {
        write!(w, "{}", x)
    }
}

fn write_text(w: &mut impl std::io::Write, s: &str) -> std::io::Result<()> {
    if s.contains([',', '"', '\n', '\r']) {
        write!(w, "\"{}\"", s.replace('"', "\"\""))
    } else {
        w.write_all(s.as_bytes())
    }
}

/// The format of the results file.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Format {
    /// results.csv: text, a header row, whole rows appended as the run goes (readable even
    /// after the process is killed)
    #[default]
    Csv,
    /// results.parquet: typed columns, compressed, units in the metadata ([`parquet`])
    Parquet,
}

impl Format {
    /// The results file's name in a run folder.
    pub fn file_name(self) -> &'static str {
        match self {
            Format::Csv => "results.csv",
            Format::Parquet => "results.parquet",
        }
    }
}

/// Where the writer thread puts the rows: the CSV file, or a Parquet file ([`parquet::Sink`]).
trait RowSink: Send + 'static {
    /// Writes what comes before the rows (the CSV header line).
    fn start(&mut self) -> std::io::Result<()> {
        Ok(())
    }
    /// Takes the rows' cells, leaving `rows.cells` empty (its capacity is reused).
    fn push(&mut self, rows: &mut Rows) -> std::io::Result<()>;
    /// Makes what was pushed durable (a CSV flush; a Parquet row group).
    fn flush(&mut self) -> std::io::Result<()>;
    /// Ends the file (a Parquet file writes its footer).
    fn close(&mut self) -> std::io::Result<()>;
}

/// Formats each batch of rows into a buffer and writes it with one `write_all`, so that the file
/// grows by whole rows only: a run killed (even by SIGKILL) leaves a file that ends on a row
/// boundary, except when the kernel itself cuts a write short (a full disk), which
/// [`read_csv`] tolerates.
struct CsvSink {
    file: std::fs::File,
    buf: Vec<u8>,
    kinds: Vec<Kind>,
}

impl RowSink for CsvSink {
    /// `buf` holds the header line when the sink is made.
    fn start(&mut self) -> std::io::Result<()> {
        self.file.write_all(&self.buf)?;
        self.buf.clear();
        self.buf.reserve(1 << 20);
        Ok(())
    }
    fn push(&mut self, rows: &mut Rows) -> std::io::Result<()> {
        if !rows.fits(&self.kinds) {
            return Err(std::io::Error::other("rows that do not fit the columns"));
        }
        self.buf.clear();
        let (mut f, mut i, mut s) = (rows.f.iter(), rows.i.iter(), rows.s.iter());
        for _ in 0..rows.n {
            for (k, kind) in self.kinds.iter().enumerate() {
                if k > 0 {
                    self.buf.push(b',');
                }
                // writing into a Vec cannot fail; `fits` holds enough values of each kind
                let _ = match kind {
                    Kind::F => write_f64(&mut self.buf, f.next().copied().unwrap_or_default()),
                    Kind::I => write!(self.buf, "{}", i.next().copied().unwrap_or_default()),
                    Kind::S => write_text(&mut self.buf, s.next().map_or("", |t| t)),
                };
            }
            self.buf.push(b'\n');
        }
        rows.clear();
        self.file.write_all(&self.buf)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.file.flush()
    }
    fn close(&mut self) -> std::io::Result<()> {
        self.file.flush()
    }
}

impl RowSink for parquet::Sink {
    fn push(&mut self, rows: &mut Rows) -> std::io::Result<()> {
        parquet::Sink::push(self, rows)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.write_group()
    }
    fn close(&mut self) -> std::io::Result<()> {
        parquet::Sink::close(self)
    }
}

/// The writer thread: hands each batch of rows to `sink` (and the emptied buffer back to the
/// recorder through `spares`) and answers flushes; a failed write is remembered in `failed` so
/// that the stepping stops, and later rows are dropped.
fn writer_thread(
    mut sink: impl RowSink,
    rx: std::sync::mpsc::Receiver<Msg>,
    spares: std::sync::mpsc::SyncSender<Rows>,
    failed: std::sync::Arc<std::sync::atomic::AtomicBool>,
) -> std::io::Result<()> {
    let mut result = sink.start();
    if result.is_err() {
        failed.store(true, std::sync::atomic::Ordering::Release);
    }
    for msg in rx {
        match msg {
            Msg::Rows(mut rows) => {
                if result.is_ok() {
                    result = sink.push(&mut rows);
                    if result.is_err() {
                        failed.store(true, std::sync::atomic::Ordering::Release);
                    }
                }
                rows.clear();
                // a full spare queue drops the buffers (here, on the writer's side)
                let _ = spares.try_send(rows);
            }
            Msg::Flush(ack) => {
                let r = match &result {
                    Ok(()) => sink.flush(),
                    Err(e) => Err(std::io::Error::new(e.kind(), e.to_string())),
                };
                let _ = ack.send(r);
            }
        }
    }
    result.and_then(|_| sink.close())
}

impl Recorder {
    /// Creates the file and writes the header; every column is added to `watch`, the run's
    /// set of observed variables.
    pub fn create(path: &Path, columns: Vec<Column>, every: u64, iterations_column: bool, n_steps: u64, watch: &mut Watch) -> std::io::Result<Recorder> {
        Recorder::create_as(path, Format::Csv, &[], columns, every, iterations_column, n_steps, watch)
    }

    /// As [`Recorder::create`], in `format`, with each column's unit (`units[k]` for
    /// `columns[k]`; Parquet writes them into its metadata).
    #[allow(clippy::too_many_arguments)]
    pub fn create_as(path: &Path, format: Format, units: &[String], columns: Vec<Column>, every: u64, iterations_column: bool, n_steps: u64, watch: &mut Watch) -> std::io::Result<Recorder> {
        let f = std::fs::File::create(path)?;
        let (tx, rx) = std::sync::mpsc::sync_channel::<Msg>(4096);
        let (spares_tx, spares) = std::sync::mpsc::sync_channel::<Rows>(SPARE_BATCHES);
        let failed = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
        let failed2 = failed.clone();
        let writer = match format {
            Format::Csv => {
                let mut kinds = vec![Kind::F];
                kinds.extend(columns.iter().map(|c| Kind::of(c.ty)));
                if iterations_column {
                    kinds.push(Kind::I);
                }
                // the header line, the writer thread's first write
                let mut header = vec!["time"];
                header.extend(columns.iter().map(|c| c.header.as_str()));
                if iterations_column {
                    header.push("cosim.iterations");
                }
                let mut line = Vec::new();
                for (k, c) in header.iter().enumerate() {
                    if k > 0 {
                        line.push(b',');
                    }
                    write_text(&mut line, c)?;
                }
                line.push(b'\n');
                let sink = CsvSink { file: f, buf: line, kinds };
                std::thread::Builder::new().name("results.csv".into()).spawn(move || writer_thread(sink, rx, spares_tx, failed2))?
            }
            Format::Parquet => {
                let sink = parquet::Sink::create(f, &parquet::Layout::new(&columns, units, iterations_column))?;
                std::thread::Builder::new().name("results.parquet".into()).spawn(move || writer_thread(sink, rx, spares_tx, failed2))?
            }
        };
        // read on the recorded points only
        watch.sample_every(every);
        let handles = columns.iter().map(|c| watch.add_sampled(VarRef { slave: c.slave, vr: c.vr }, c.ty)).collect();
        let n_columns = columns.len();
        let count = |k: Kind| columns.iter().filter(|c| Kind::of(c.ty) == k).count();
        let per_row = (1 + count(Kind::F), count(Kind::I) + iterations_column as usize, count(Kind::S));
        Ok(Recorder {
            tx: Some(tx),
            writer: Some(writer),
            columns,
            every: every.max(1),
            iterations_column,
            rows: 0,
            handles,
            failed,
            last_written: None,
            n_steps,
            pending: Rows::default(),
            spares,
            texts: vec![None; n_columns],
            per_row,
        })
    }

    pub fn columns(&self) -> &[Column] {
        &self.columns
    }

    pub fn rows(&self) -> u64 {
        self.rows
    }

    /// Records one communication point if it is selected by the decimation.
    pub fn record(&mut self, info: StepInfo, obs: &Observation) -> Result<(), String> {
        if self.failed.load(std::sync::atomic::Ordering::Acquire) {
            return Err("writing the results failed (is the disk full?); the rows written before were kept".into());
        }
        if !crate::algorithm::is_recorded_point(info.step_index, self.every, self.n_steps) {
            return Ok(());
        }
        if self.last_written == Some(info.step_index) {
            return Ok(());
        }
        if self.pending.n == 0 && self.pending.f.capacity() == 0 {
            match self.spares.try_recv() {
                Ok(spare) => self.pending = spare,
                Err(_) => {
                    let (f, i, s) = self.per_row;
                    self.pending.f.reserve(BATCH * f);
                    self.pending.i.reserve(BATCH * i);
                    self.pending.s.reserve(BATCH * s);
                }
            }
        }
        let row = &mut self.pending;
        row.f.push(info.time);
        for (k, &h) in self.handles.iter().enumerate() {
            match h.var_type() {
                VarType::Real => row.f.push(obs.real(h)),
                VarType::Integer => row.i.push(obs.integer(h)),
                VarType::Boolean => row.i.push(obs.boolean(h) as i32),
                VarType::String => {
                    let v = obs.string(h);
                    let t = &mut self.texts[k];
                    if t.as_deref() != Some(v) {
                        *t = Some(v.into());
                    }
                    row.s.push(t.clone().unwrap_or_default());
                }
            }
        }
        if self.iterations_column {
            row.i.push(info.iterations as i32);
        }
        row.n += 1;
        if row.n >= BATCH {
            self.send_pending()?;
        }
        self.rows += 1;
        self.last_written = Some(info.step_index);
        Ok(())
    }

    fn send_pending(&mut self) -> Result<(), String> {
        if self.pending.n == 0 {
            return Ok(());
        }
        let tx = self.tx.as_ref().ok_or("the results file is already closed")?;
        // the next row takes a spare buffer (or new ones)
        let rows = std::mem::take(&mut self.pending);
        tx.send(Msg::Rows(rows)).map_err(|_| "the results writer stopped (disk full or file removed?)".to_string())
    }

    /// Writes everything recorded so far to disk (waits for the writer thread).
    pub fn flush(&mut self) -> std::io::Result<()> {
        if let Err(e) = self.send_pending() {
            return Err(std::io::Error::other(e));
        }
        let Some(tx) = &self.tx else { return Ok(()) };
        let (ack_tx, ack_rx) = std::sync::mpsc::sync_channel(1);
        if tx.send(Msg::Flush(ack_tx)).is_err() {
            return self.finish();
        }
        match ack_rx.recv() {
            Ok(r) => r,
            Err(_) => self.finish(),
        }
    }

    /// Closes the file: waits for the writer thread and reports its first error.
    pub fn finish(&mut self) -> std::io::Result<()> {
        let sent = self.send_pending();
        self.tx = None;
        let joined = match self.writer.take() {
            Some(h) => h.join().unwrap_or_else(|_| Err(std::io::Error::other("the results writer panicked"))),
            None => Ok(()),
        };
        joined.and(sent.map_err(std::io::Error::other))
    }
}

impl Drop for Recorder {
    fn drop(&mut self) {
        let _ = self.finish();
    }
}

/// A power bond resolved to variable references, accumulating Σ h·(F_out·v_in − F_in·v_out).
#[derive(Clone, Debug, Serialize)]
pub struct BondAccumulator {
    pub name: String,
    #[serde(skip)]
    handles: [Handle; 4],
    /// Σ h·F_out·v_in: energy through the bond as seen by the force side.
    pub energy_force_side: f64,
    /// Σ h·F_in·v_out: as seen by the velocity side.
    pub energy_velocity_side: f64,
    /// Difference of the two: energy created or destroyed by the exchange.
    pub residual: f64,
    /// Σ h·|F_out·v_in|: the energy that passed through the bond either way, the scale of the
    /// residual ([`BondAccumulator::residual_ratio`]).
    pub energy_gross: f64,
    #[serde(skip)]
    last_time: Option<f64>,
}

impl BondAccumulator {
    /// `refs`: force output, force input, velocity output, velocity input (slave, vr).
    /// The four variables are added to `watch`, the run's set of observed variables.
    pub fn new(name: &str, refs: [(usize, u32); 4], watch: &mut Watch) -> Self {
        let handles = refs.map(|(slave, vr)| watch.add(VarRef { slave, vr }, VarType::Real));
        BondAccumulator { name: name.into(), handles, energy_force_side: 0.0, energy_velocity_side: 0.0, residual: 0.0, energy_gross: 0.0, last_time: None }
    }

    /// |residual| relative to the energy through the bond (0 when nothing passed).
    pub fn residual_ratio(&self) -> f64 {
        if self.energy_gross > 0.0 { self.residual.abs() / self.energy_gross } else { 0.0 }
    }

    /// Adds the step that ended at `info.time`, with the input values held during it.
    pub fn accumulate(&mut self, info: StepInfo, obs: &Observation) -> Result<(), String> {
        let v = self.handles.map(|h| obs.real(h));
        if let Some(t0) = self.last_time {
            let h = info.time - t0;
            let a = h * v[0] * v[3];
            let b = h * v[1] * v[2];
            self.energy_force_side += a;
            self.energy_velocity_side += b;
            self.energy_gross += a.abs();
            self.residual = self.energy_force_side - self.energy_velocity_side;
        }
        self.last_time = Some(info.time);
        Ok(())
    }
}

/// Reads a results file (results.csv or results.parquet, by its extension) into headers and
/// numeric columns.
pub fn read_results(path: &Path) -> Result<(Vec<String>, Vec<Vec<f64>>), String> {
    if path.extension().is_some_and(|e| e == "parquet") {
        parquet::read(path).map(|(h, c, _)| (h, c))
    } else {
        read_csv(path)
    }
}

/// Reads a results CSV into headers and numeric columns (non-numeric cells become NaN).
/// A last row with fewer fields than the header (a run killed or a disk full in the middle of a
/// write) is left out; a short row anywhere else is an error.
pub fn read_csv(path: &Path) -> Result<(Vec<String>, Vec<Vec<f64>>), String> {
    let mut r = csv::ReaderBuilder::new().flexible(true).from_path(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let headers: Vec<String> = r.headers().map_err(|e| format!("{}: {e}", path.display()))?.iter().map(str::to_string).collect();
    let mut cols = vec![Vec::new(); headers.len()];
    let mut records = r.records().peekable();
    while let Some(rec) = records.next() {
        let rec = rec.map_err(|e| format!("{}: {e}", path.display()))?;
        if rec.len() != headers.len() {
            if records.peek().is_none() {
                eprintln!("{}: the last row is cut ({} of {} fields; the run was interrupted); it is left out", path.display(), rec.len(), headers.len());
                break;
            }
            return Err(format!("{}: row {} has {} fields, the header {}", path.display(), rec.position().map(|p| p.line()).unwrap_or(0), rec.len(), headers.len()));
        }
        for (k, f) in rec.iter().enumerate() {
            if k < cols.len() {
                cols[k].push(f.parse::<f64>().unwrap_or(f64::NAN));
            }
        }
    }
    Ok((headers, cols))
}

/// Writes pretty JSON.
/// Writes pretty JSON atomically: into a temporary file beside `path`, synced, then renamed, so
/// that `path` holds either the old or the whole new record, never a part (a full disk leaves the
/// old file and returns the error).
pub fn write_json(path: &Path, v: &serde_json::Value) -> std::io::Result<()> {
    let mut text = serde_json::to_string_pretty(v).map_err(std::io::Error::other)?;
    text.push('\n');
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| "run.json".into());
    let tmp = path.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
    let r = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(text.as_bytes())?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if r.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    r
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
    fn csv_cells_read_back_to_the_same_f64() {
        let values = [1.0, -1.0, 0.1, 1e-7, 1.5e-5, 374000.0, 373999.99999999994, 1e21, 1e300, -2.2250738585072014e-308, 5e-324, 123456789.125, -0.0, 0.0];
        for x in values {
            let mut out = Vec::new();
            write_f64(&mut out, x).unwrap();
            let t = String::from_utf8(out).unwrap();
            let back: f64 = t.parse().unwrap();
            assert!(back == x, "{x:e} written as {t} reads {back:e}");
            if x != 0.0 {
                assert_eq!(back.to_bits(), x.to_bits(), "{t}");
            }
        }
        let text = |x: f64| {
            let mut out = Vec::new();
            write_f64(&mut out, x).unwrap();
            String::from_utf8(out).unwrap()
        };
        assert_eq!(text(1.0), "1");
        assert_eq!(text(-0.0), "0");
        assert_eq!(text(374000.0), "374000");
        assert_eq!(text(f64::NAN), "NaN");
    }

    /// The hand-written quoting of text cells (RFC 4180) reads back through the csv crate.
    #[test]
    fn text_cells_read_back_through_the_csv_crate() {
        let cells = ["plain", "a,b", "say \"hi\"", "two\nlines", "cr\rhere", "", "\"", ",", "ünïcode, too"];
        let mut out = Vec::new();
        for (k, c) in cells.iter().enumerate() {
            if k > 0 {
                out.push(b',');
            }
            write_text(&mut out, c).unwrap();
        }
        out.push(b'\n');
        let mut rd = csv::ReaderBuilder::new().has_headers(false).from_reader(out.as_slice());
        let rec = rd.records().next().unwrap().unwrap();
        assert_eq!(rec.iter().collect::<Vec<_>>(), cells);
    }
}
