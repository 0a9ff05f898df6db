//! Running a sweep on this machine: worker threads, one folder per case, resume, summary.

use super::spec::{Case, Sweep};
use crate::execution::{ExecError, Execution};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::Instant;

/// How to run a sweep.
#[derive(Clone, Debug)]
pub struct Options {
    /// The sweep's folder: `cases/<id>/`, `summary.csv`, `operability.csv`, `sweep.json`.
    pub output: PathBuf,
    /// Worker threads (at least 1).
    pub jobs: usize,
    /// Keep each case's results.csv (otherwise only its run.json).
    pub keep_results: bool,
    /// Run again the cases recorded as failed (otherwise a rerun skips every recorded case).
    pub retry_failed: bool,
    /// Show a progress bar (on a terminal).
    pub progress: bool,
    /// Set (by Ctrl-C) to start no further case; the running ones end normally.
    pub interrupt: Option<Arc<AtomicBool>>,
    /// Run only the cases k, k + n, k + 2n, … of the case list (`--shard k/n`), for several
    /// processes (or machines, on a shared file system) that share one sweep folder; they leave
    /// summary.csv, operability and sweep.json to one run without a shard afterwards, which finds
    /// every case done and writes them.
    pub shard: Option<(usize, usize)>,
}

/// What a sweep did.
#[derive(Clone, Debug)]
pub struct Outcome {
    pub total: usize,
    /// Cases found complete (same hash) from an earlier run and not run again.
    pub skipped: usize,
    /// Cases run now.
    pub ran: usize,
    /// Cases with a result whose status is not "ok" (failed, unstable, not-evaluated).
    pub not_ok: usize,
    /// Cases left without a result (the sweep was interrupted).
    pub remaining: usize,
    pub interrupted: bool,
    /// The operability table as text (rows y, columns x), if the sweep has a factor.
    pub operability: Option<String>,
    /// Mean seconds per case run now outside the stepping (load, instantiate, initialize,
    /// writing the case's files).
    pub mean_overhead_seconds: Option<f64>,
    /// (archives unpacked, reused from a worker's cache) over all workers.
    pub fmu_cache: (u64, u64),
}

/// The status a case is recorded with (summary.csv "status").
/// - `ok`: the run completed, no monitor tripped and every selected criterion was evaluated;
/// - `terminated`: as ok, but an FMU ended the simulation itself (fmi2Terminated);
/// - `not-evaluated`: completed and sound, but a selected criterion could not be evaluated
///   (its window never opened, or the criterion is missing from run.json);
/// - `unstable`: a monitor tripped (run.json names it);
/// - `failed`: the case could not be set up or failed part-way (FMU error, a panic).
pub const STATUSES: [&str; 5] = ["ok", "terminated", "not-evaluated", "unstable", "failed"];

/// Without `--keep results`, a case records every this many communication points (and the last).
pub const RECORD_EVERY: u64 = 1000;

fn case_dir(out: &Path, c: &Case) -> PathBuf {
    out.join("cases").join(&c.id)
}

/// The case record in `dir/run.json` if it is complete and has `hash`.
fn recorded(dir: &Path, hash: &str) -> Option<serde_json::Value> {
    let text = std::fs::read_to_string(dir.join("run.json")).ok()?;
    let v: serde_json::Value = serde_json::from_str(&text).ok()?;
    (v["sweep_case"]["hash"].as_str() == Some(hash)).then_some(v)
}

/// The record of case `c` in `out` if it counts as done: complete, with the case's hash, and
/// not a failed one that `retry_failed` runs again.
pub fn done_record(out: &Path, c: &Case, retry_failed: bool) -> Option<serde_json::Value> {
    recorded(&case_dir(out, c), &c.hash).filter(|j| !(retry_failed && j["sweep_case"]["status"] == "failed"))
}

/// Runs one case into its folder and returns its run.json (with the `sweep_case` record).
fn run_case(sweep: &Sweep, case: &Case, out: &Path, keep_results: bool) -> serde_json::Value {
    let dir = case_dir(out, case);
    let wall = Instant::now();
    let prepared = (|| -> std::io::Result<()> {
        if dir.exists() {
            std::fs::remove_dir_all(&dir)?;
        }
        std::fs::create_dir_all(&dir)
    })();
    let _ = crate::import::cache::take_served();
    let mut options = super::run_options(&case.settings);
    options.output = Some(dir.clone());
    if keep_results {
        // the kept time series in Parquet: typed, compressed, units in its metadata
        options.format = crate::output::Format::Parquet;
    } else {
        // results.csv is deleted after the run: record only every RECORD_EVERY-th point (and
        // the last) instead of writing the whole series (half the run time of the riser
        // system). The criteria and the declared bounds still see every communication step;
        // the non-finite monitor sees the recorded points.
        options.every = RECORD_EVERY;
    }
    let mut times = (0.0, 0.0, 0.0);
    let result = match prepared {
        Err(e) => Err(format!("cannot prepare {}: {e}", dir.display())),
        Ok(()) => match std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| -> Result<(), String> {
            let text = |e: ExecError| e.to_string();
            let t = Instant::now();
            let exec = Execution::load(&sweep.system, options).map_err(text)?;
            times.0 = t.elapsed().as_secs_f64();
            let t = Instant::now();
            let init = exec.initialize().map_err(text)?;
            times.1 = t.elapsed().as_secs_f64();
            let t = Instant::now();
            let r = init.run(&mut |_| {});
            times.2 = t.elapsed().as_secs_f64();
            r.map(|_| ()).map_err(text)
        })) {
            Err(p) => {
                let what = p.downcast_ref::<String>().cloned().or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string())).unwrap_or_default();
                Err(format!("the case panicked: {what}"))
            }
            Ok(r) => r,
        },
    };
    // run.json: the execution layer's (a run that started), else one of ours
    let mut json = std::fs::read_to_string(dir.join("run.json")).ok().and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok());
    if let (Err(msg), None) = (&result, &json) {
        json = Some(serde_json::json!({"system": sweep.system.display().to_string(), "status": "failed", "error": msg, "criteria": [], "cosim_version": env!("CARGO_PKG_VERSION")}));
    }
    let mut json = json.unwrap_or_else(|| serde_json::json!({"status": "failed", "error": "the run wrote no run.json", "criteria": []}));
    let run_status = json["status"].as_str().unwrap_or("failed").to_string();
    let (status, message) = match (&result, run_status.as_str()) {
        (Err(m), _) => ("failed", m.clone()),
        (Ok(()), "unstable") => ("unstable", json["verdict"].as_str().unwrap_or("a monitor tripped").to_string()),
        (Ok(()), s) => {
            let crits = json["criteria"].as_array().cloned().unwrap_or_default();
            let missing: Vec<String> = sweep
                .criteria
                .iter()
                .filter(|c| !crits.iter().any(|x| x["name"] == c.name.as_str() && x["status"] != "not evaluated"))
                .map(|c| format!("'{}'", c.name))
                .collect();
            if !missing.is_empty() {
                ("not-evaluated", format!("criteria not evaluated (their window never opened): {}", missing.join(", ")))
            } else if s.starts_with("terminated") {
                ("terminated", s.to_string())
            } else {
                ("ok", String::new())
            }
        }
    };
    // the FMUs this case ran must be those its hash names: a file rebuilt while the sweep runs
    // makes the case fail, unrecorded (the next run of the sweep runs it again)
    let changed: Vec<String> = crate::import::cache::take_served()
        .into_iter()
        .filter(|h| !sweep.fmus.iter().any(|(_, f)| f == h))
        .collect();
    let (status, message, hash) = if changed.is_empty() {
        (status, message, case.hash.as_str())
    } else {
        ("failed", format!("an FMU of the system changed while the sweep ran (it ran an archive with SHA-256 {}, not one the sweep started with); run the sweep again", changed.join(", ")), "")
    };
    if !keep_results {
        let _ = std::fs::remove_file(dir.join("results.csv"));
    }
    let stepping = json["statistics"]["wall_seconds"].as_f64();
    let settings: serde_json::Map<String, serde_json::Value> = case.settings.iter().map(|s| (s.name.clone(), s.value.json())).collect();
    let wall_seconds = wall.elapsed().as_secs_f64();
    json["sweep_case"] = serde_json::json!({
        "id": case.id,
        "hash": hash,
        "sweep": sweep.file.display().to_string(),
        "settings": settings,
        "status": status,
        "message": message,
        "wall_seconds": wall_seconds,
        "load_seconds": times.0,
        "initialize_seconds": times.1,
        "run_seconds": times.2,
        "stepping_seconds": stepping,
        "results_kept": keep_results && dir.join("results.parquet").is_file(),
    });
    if let Err(e) = crate::output::write_json(&dir.join("run.json"), &json) {
        // not recorded: the next run does it again
        json["sweep_case"]["status"] = "failed".into();
        json["sweep_case"]["message"] = format!("cannot write {}: {e}", dir.join("run.json").display()).into();
    }
    json
}

/// `cosim sweep --serve`: reads case indices (0-based, one a line) from `input` and runs each
/// case that is not recorded yet into `out`, on this thread with the FMU cache enabled (the FMUs
/// are unpacked and loaded once for all the cases), and writes one JSON line a case to `output`:
/// `{"index", "case", "status", "message", "code", "ran"}` (`code` as `cosim sweep --shard` would
/// exit for that case alone: 0 ok or terminated, 2 recorded but not ok, 1 not recorded). Ends at
/// the end of `input` or when `interrupt` is set. A runner that keeps one process per worker
/// (python/riser_cosim) pays the start of a process and the loading of the FMUs once, not per case.
pub fn serve(sweep: &Sweep, out: &Path, keep_results: bool, retry_failed: bool, input: impl std::io::BufRead, mut output: impl std::io::Write, interrupt: &AtomicBool) -> std::io::Result<()> {
    std::fs::create_dir_all(out.join("cases"))?;
    let _cache = crate::import::cache::enable();
    for line in input.lines() {
        let line = line?;
        let text = line.trim();
        if text.is_empty() {
            continue;
        }
        let reply = match text.parse::<usize>().ok().filter(|&k| k < sweep.cases.len()) {
            None => serde_json::json!({"index": text, "case": null, "status": "", "message": format!("'{text}' is not a case index (0 to {})", sweep.cases.len().saturating_sub(1)), "code": 1, "ran": false}),
            Some(k) => {
                let c = &sweep.cases[k];
                let (j, ran) = match done_record(out, c, retry_failed) {
                    Some(j) => (j, false),
                    None => (run_case(sweep, c, out, keep_results), true),
                };
                let sc = &j["sweep_case"];
                let status = sc["status"].as_str().unwrap_or("failed");
                let written = recorded(&case_dir(out, c), &c.hash).is_some();
                let code = if !written { 1 } else if status == "ok" || status == "terminated" { 0 } else { 2 };
                serde_json::json!({"index": k, "case": c.id, "status": status, "message": sc["message"], "code": code, "ran": ran})
            }
        };
        writeln!(output, "{reply}")?;
        output.flush()?;
        if interrupt.load(Ordering::SeqCst) {
            break;
        }
    }
    Ok(())
}

/// The summary's header.
pub fn header(sweep: &Sweep) -> Vec<String> {
    let mut h = vec!["case".to_string()];
    h.extend(sweep.columns.iter().cloned());
    for c in &sweep.criteria {
        h.push(format!("{} value", c.name));
        h.push(format!("{} margin", c.name));
        h.push(format!("{} pass", c.name));
    }
    h.extend(["all pass", "status", "message", "wall_s", "hash"].map(String::from));
    h
}

fn num(v: Option<f64>) -> String {
    v.map(|x| format!("{x}")).unwrap_or_default()
}

/// The criteria of a case as the sweep selects them: (value, margin, pass) each, with the
/// sweep file's limit where it overrides the system file's.
pub fn criteria_of(sweep: &Sweep, json: &serde_json::Value) -> Vec<(Option<f64>, Option<f64>, Option<bool>)> {
    let empty = vec![];
    let list = json["criteria"].as_array().unwrap_or(&empty);
    sweep
        .criteria
        .iter()
        .map(|sel| {
            let Some(c) = list.iter().find(|x| x["name"] == sel.name.as_str()) else { return (None, None, None) };
            let value = c["value"].as_f64();
            let evaluated = c["status"] != "not evaluated";
            match sel.limit {
                None => (value, c["margin"].as_f64(), c["pass"].as_bool()),
                Some(limit) => {
                    let margin = value.map(|v| if c["sense"] == "≤" { limit - v } else { v - limit });
                    // a non-finite value (null in run.json) fails, as in the run itself
                    let pass = if !evaluated { None } else { Some(margin.is_some_and(|m| m >= 0.0)) };
                    (value, margin, pass)
                }
            }
        })
        .collect()
}

/// Whether a case passes every selected criterion (and its status is ok or terminated).
pub fn passes(sweep: &Sweep, json: &serde_json::Value) -> bool {
    let st = json["sweep_case"]["status"].as_str().unwrap_or("");
    (st == "ok" || st == "terminated") && criteria_of(sweep, json).iter().all(|c| c.2 == Some(true))
}

/// The summary row of a case from its run.json.
pub fn row(sweep: &Sweep, case: &Case, json: &serde_json::Value) -> Vec<String> {
    let mut r = vec![case.id.clone()];
    for col in &sweep.columns {
        r.push(case.get(col).map(|v| v.text()).unwrap_or_default());
    }
    for (v, m, p) in criteria_of(sweep, json) {
        r.push(num(v));
        r.push(num(m));
        r.push(p.map(|b| b.to_string()).unwrap_or_default());
    }
    let sc = &json["sweep_case"];
    r.push(passes(sweep, json).to_string());
    r.push(sc["status"].as_str().unwrap_or("").to_string());
    r.push(sc["message"].as_str().unwrap_or("").to_string());
    r.push(sc["wall_seconds"].as_f64().map(|w| format!("{w:.3}")).unwrap_or_default());
    r.push(case.hash.clone());
    r
}

/// Writes `path` atomically (a temporary file renamed into place).
pub(crate) fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    write_atomic_with(path, |tmp| std::fs::write(tmp, bytes))
}

/// Writes `path` through `write` into a temporary file beside it, then renames it into place.
fn write_atomic_with(path: &Path, write: impl FnOnce(&Path) -> std::io::Result<()>) -> std::io::Result<()> {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
    write(&tmp).and_then(|()| std::fs::rename(&tmp, path)).inspect_err(|_| {
        let _ = std::fs::remove_file(&tmp);
    })
}

/// Writes summary.csv and summary.parquet (the same table, typed columns): the header and one
/// row per case with a result, sorted by case id.
fn write_summary(sweep: &Sweep, out: &Path, done: &BTreeMap<String, serde_json::Value>) -> std::io::Result<()> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let head = header(sweep);
    w.write_record(&head)?;
    let mut rows: Vec<Vec<String>> = Vec::new();
    for c in &sweep.cases {
        if let Some(j) = done.get(&c.id) {
            let r = row(sweep, c, j);
            w.write_record(&r)?;
            rows.push(r);
        }
    }
    let bytes = w.into_inner().map_err(|e| std::io::Error::other(e.to_string()))?;
    write_atomic(&out.join("summary.csv"), &bytes)?;
    write_atomic_with(&out.join("summary.parquet"), |tmp| crate::output::parquet::write_table(tmp, &head, &rows))
}

enum Msg {
    Done(usize, serde_json::Value),
    Worker { unpacked: u64, reused: u64 },
}

/// Runs the cases of `sweep` that `o.output` does not hold complete yet.
pub fn run(sweep: &Sweep, o: &Options) -> Result<Outcome, String> {
    let out = &o.output;
    std::fs::create_dir_all(out.join("cases")).map_err(|e| format!("cannot create {}: {e}", out.join("cases").display()))?;
    let mut done: BTreeMap<String, serde_json::Value> = BTreeMap::new();
    let mut todo: Vec<usize> = Vec::new();
    for (k, c) in sweep.cases.iter().enumerate() {
        match done_record(out, c, o.retry_failed) {
            Some(j) => {
                done.insert(c.id.clone(), j);
            }
            None => todo.push(k),
        }
    }
    if let Some((k, n)) = o.shard {
        todo.retain(|&i| i % n == k);
    }
    let collects = o.shard.is_none();
    let skipped = done.len();
    let started = chrono_now();
    if collects {
        write_summary(sweep, out, &done).map_err(|e| format!("cannot write {}: {e}", out.join("summary.csv").display()))?;
    }
    let bar = if o.progress {
        let pb = indicatif::ProgressBar::new(sweep.cases.len() as u64);
        pb.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} cases {msg} [{elapsed_precise}, eta {eta}]").unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        pb.set_position(skipped as u64);
        // the ETA from the cases run now, not the skipped ones
        pb.reset_eta();
        Some(pb)
    } else {
        None
    };
    let not_ok = |j: &serde_json::Value| j["sweep_case"]["status"] != "ok" && j["sweep_case"]["status"] != "terminated";
    let mut failed = done.values().filter(|j| not_ok(j)).count();
    let message = |failed: usize, ran: usize| format!("({ran} run now, {skipped} done before, {failed} not ok)");
    if let Some(pb) = &bar {
        pb.set_message(message(failed, 0));
    }
    let next = AtomicUsize::new(0);
    let stop = o.interrupt.clone().unwrap_or_else(|| Arc::new(AtomicBool::new(false)));
    let jobs = o.jobs.max(1).min(todo.len().max(1));
    let (tx, rx) = std::sync::mpsc::channel::<Msg>();
    let mut ran = 0;
    let mut overheads = Vec::new();
    let mut cache = (0, 0);
    let mut write_error = None;
    std::thread::scope(|scope| {
        for w in 0..jobs {
            let (tx, next, stop, todo) = (tx.clone(), &next, &stop, &todo);
            let builder = std::thread::Builder::new().name(format!("cosim-sweep-{w}"));
            builder
                .spawn_scoped(scope, move || {
                    let _cache = crate::import::cache::enable();
                    loop {
                        if stop.load(Ordering::SeqCst) {
                            break;
                        }
                        let k = next.fetch_add(1, Ordering::SeqCst);
                        let Some(&ci) = todo.get(k) else { break };
                        let j = run_case(sweep, &sweep.cases[ci], out, o.keep_results);
                        if tx.send(Msg::Done(ci, j)).is_err() {
                            break;
                        }
                    }
                    let (unpacked, reused) = crate::import::cache::counts();
                    let _ = tx.send(Msg::Worker { unpacked, reused });
                })
                .expect("cannot start a sweep worker thread");
        }
        drop(tx);
        let mut last_write = Instant::now();
        let mut told = false;
        loop {
            let m = match rx.recv_timeout(std::time::Duration::from_millis(100)) {
                Ok(m) => m,
                Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {
                    if !told && stop.load(Ordering::SeqCst) {
                        told = true;
                        let msg = "cosim sweep: no new case is started; the running ones finish and are recorded (run the same command again to finish the sweep)";
                        match &bar {
                            Some(pb) => pb.println(msg),
                            None => eprintln!("{msg}"),
                        }
                    }
                    continue;
                }
                Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => break,
            };
            match m {
                Msg::Worker { unpacked, reused } => {
                    cache.0 += unpacked;
                    cache.1 += reused;
                }
                Msg::Done(ci, j) => {
                    ran += 1;
                    if not_ok(&j) {
                        failed += 1;
                    }
                    let sc = &j["sweep_case"];
                    if let (Some(w), Some(s)) = (sc["wall_seconds"].as_f64(), sc["stepping_seconds"].as_f64()) {
                        overheads.push(w - s);
                    }
                    done.insert(sweep.cases[ci].id.clone(), j);
                    if let Some(pb) = &bar {
                        pb.inc(1);
                        pb.set_message(message(failed, ran));
                    }
                    // the summary at most twice a second while cases arrive, and at the end
                    if last_write.elapsed().as_secs_f64() > 0.5 {
                        if let Err(e) = if collects { write_summary(sweep, out, &done) } else { Ok(()) } {
                            write_error.get_or_insert(e);
                        }
                        last_write = Instant::now();
                    }
                }
            }
        }
    });
    if let Some(pb) = bar {
        pb.finish_and_clear();
    }
    let summary_path = out.join("summary.csv");
    let remaining = sweep.cases.len() - done.len();
    if !collects {
        let interrupted = stop.load(Ordering::SeqCst) && todo.iter().any(|&i| !done.contains_key(&sweep.cases[i].id));
        let mean_overhead_seconds = (!overheads.is_empty()).then(|| overheads.iter().sum::<f64>() / overheads.len() as f64);
        let mine = |j: &&serde_json::Value| todo.iter().any(|&i| j["sweep_case"]["id"].as_str() == Some(sweep.cases[i].id.as_str()));
        return Ok(Outcome {
            total: sweep.cases.len(),
            skipped,
            ran,
            not_ok: done.values().filter(mine).filter(|j| not_ok(j)).count(),
            remaining,
            interrupted,
            operability: None,
            mean_overhead_seconds,
            fmu_cache: cache,
        });
    }
    write_summary(sweep, out, &done).map_err(|e| format!("cannot write {}: {e}", summary_path.display()))?;
    if let Some(e) = write_error {
        eprintln!("warning: writing {} failed once during the sweep ({e}); it is complete now", summary_path.display());
    }
    let interrupted = remaining > 0 && stop.load(Ordering::SeqCst);
    let mean_overhead_seconds = (!overheads.is_empty()).then(|| overheads.iter().sum::<f64>() / overheads.len() as f64);
    let status_counts: BTreeMap<String, usize> = done.values().fold(BTreeMap::new(), |mut m, j| {
        *m.entry(j["sweep_case"]["status"].as_str().unwrap_or("").to_string()).or_insert(0) += 1;
        m
    });
    let provenance = serde_json::json!({
        "sweep": sweep.file.display().to_string(),
        "system": sweep.system.display().to_string(),
        "system_sha256": sweep.system_sha256,
        "fmus": sweep.fmus.iter().map(|(p, h)| serde_json::json!({"fmu": p.display().to_string(), "sha256": h})).collect::<Vec<_>>(),
        "cosim_version": env!("CARGO_PKG_VERSION"),
        "columns": sweep.columns,
        "column_units": sweep.units,
        "criteria": criteria_meta(sweep, &done),
        "operability": sweep.operability.as_ref().map(|(x, y)| serde_json::json!({"x": x, "y": y, "panel": sweep.panel, "labels": sweep.labels})),
        "cases": sweep.cases.len(),
        "completed": done.len(),
        "remaining": remaining,
        "skipped_as_done_before": skipped,
        "run_now": ran,
        "statuses": status_counts,
        "interrupted": interrupted,
        "jobs": jobs,
        "keep_results": o.keep_results,
        "started_unix": started,
        "ended_unix": chrono_now(),
        "mean_overhead_seconds_per_case": mean_overhead_seconds,
        "fmu_archives_unpacked": cache.0,
        "fmu_archives_reused": cache.1,
    });
    crate::output::write_json(&out.join("sweep.json"), &provenance).map_err(|e| format!("cannot write {}: {e}", out.join("sweep.json").display()))?;
    // the operability diagram, from the files just written (as `cosim sweep plot` reads them)
    let operability = match &sweep.operability {
        None => None,
        Some((x, y)) => {
            let l = super::plot::layout(out, Some(x), Some(y.as_deref().unwrap_or("")), Some(sweep.panel.as_deref().unwrap_or("")))?;
            match super::plot::write_all(out, &l, out) {
                Ok(w) => Some(w.text),
                Err(e) => {
                    eprintln!("warning: {e}");
                    None
                }
            }
        }
    };
    Ok(Outcome {
        total: sweep.cases.len(),
        skipped,
        ran,
        not_ok: done.values().filter(|j| not_ok(j)).count(),
        remaining,
        interrupted,
        operability,
        mean_overhead_seconds,
        fmu_cache: cache,
    })
}

/// The selected criteria for sweep.json: name, the sweep file's override, and what the
/// operability diagram needs (unit, sense, the limit judged with, the scale of its margin),
/// from the first case record that has the criterion.
fn criteria_meta(sweep: &Sweep, done: &BTreeMap<String, serde_json::Value>) -> Vec<serde_json::Value> {
    sweep
        .criteria
        .iter()
        .map(|c| {
            let rec = done.values().filter_map(|j| j["criteria"].as_array()).flatten().find(|x| x["name"] == c.name.as_str());
            let limit = c.limit.or_else(|| rec.and_then(|r| r["limit"].as_f64()));
            let scale = c.scale.or_else(|| limit.map(f64::abs).filter(|l| *l > 0.0));
            serde_json::json!({
                "name": c.name,
                "limit_override": c.limit,
                "limit": limit,
                "sense": rec.and_then(|r| r["sense"].as_str()),
                "unit": rec.and_then(|r| r["unit"].as_str()),
                "scale": scale,
            })
        })
        .collect()
}

/// Seconds since the Unix epoch.
fn chrono_now() -> f64 {
    std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map(|d| d.as_secs_f64()).unwrap_or(0.0)
}
