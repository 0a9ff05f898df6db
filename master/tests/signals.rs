//! Runs that lose nothing (issue "runs an engineer can leave unattended"): Ctrl-C and SIGTERM
//! stop at the end of a step with whole rows and a run.json that says "interrupted"; a second
//! signal quits at once; SIGKILL leaves whole rows that `cosim plot` reads; a failed or
//! interrupted run never replaces an earlier complete one; temp dirs are removed.

mod common;
use common::*;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn ssd(dir: &Path) -> std::path::PathBuf {
    oscillator_fmu(dir, "oscillator.fmu", |s| s);
    let p = dir.join("long.ssd");
    std::fs::write(&p, one_oscillator_ssd("long", "oscillator.fmu", 100000.0, 0.0001, "")).unwrap();
    p
}

fn signal(pid: u32, sig: &str) {
    assert!(Command::new("kill").args([&format!("-{sig}"), &pid.to_string()]).status().unwrap().success());
}

/// Starts a long run, waits until it has written rows, sends `sigs` (0.05 s apart) and returns
/// its exit code and stderr.
fn interrupted_run(dir: &Path, out: &Path, tmp: &Path, sigs: &[&str]) -> (Option<i32>, String, Duration) {
    let ssd = ssd(dir);
    let child = Command::new(env!("CARGO_BIN_EXE_cosim"))
        .args(["run", ssd.to_str().unwrap(), "--quiet", "--every", "1000", "--output", out.to_str().unwrap()])
        .env("TMPDIR", tmp)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    // rows appear once the first batch has been written
    while t0.elapsed() < Duration::from_secs(20) {
        let written = std::fs::read_dir(out).ok().into_iter().flatten().flatten().any(|e| {
            e.file_name().to_string_lossy().starts_with("run-in-progress") && std::fs::metadata(e.path().join("results.csv")).map(|m| m.len() > 5000).unwrap_or(false)
        });
        if written {
            break;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let ts = Instant::now();
    for s in sigs {
        signal(child.id(), s);
        std::thread::sleep(Duration::from_millis(50));
    }
    let out = child.wait_with_output().unwrap();
    (out.status.code(), String::from_utf8_lossy(&out.stderr).into_owned(), ts.elapsed())
}

fn whole_rows(csv: &Path) -> usize {
    let text = std::fs::read_to_string(csv).unwrap();
    assert!(text.ends_with('\n'), "the file ends in a cut row");
    let mut lines = text.lines();
    let n = lines.next().unwrap().split(',').count();
    let mut rows = 0;
    for l in lines {
        assert_eq!(l.split(',').count(), n, "a cut row: {l}");
        rows += 1;
    }
    rows
}

#[test]
fn sigint_and_sigterm_stop_at_a_step_and_keep_whole_rows() {
    for (sig, code) in [("INT", 130), ("TERM", 143)] {
        let dir = tempfile::tempdir().unwrap();
        let tmp = tempfile::tempdir().unwrap();
        let out = dir.path().join("o");
        let (rc, err, _) = interrupted_run(dir.path(), &out, tmp.path(), &[sig]);
        assert_eq!(rc, Some(code), "SIG{sig}: {err}");
        assert!(err.contains("interrupted at t ="), "SIG{sig}: {err}");
        let rj: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
        assert_eq!(rj["status"], "interrupted");
        assert!(whole_rows(&out.join("results.csv")) > 0);
        assert_eq!(rj["rows"].as_u64().unwrap() as usize, whole_rows(&out.join("results.csv")));
        assert_eq!(std::fs::read_dir(tmp.path()).unwrap().count(), 0, "SIG{sig}: temp dirs left");
        let plot = Command::new(env!("CARGO_BIN_EXE_cosim")).args(["plot", out.to_str().unwrap()]).output().unwrap();
        assert!(plot.status.success(), "{}", String::from_utf8_lossy(&plot.stderr));
    }
}

#[test]
fn second_ctrl_c_quits_at_once() {
    let dir = tempfile::tempdir().unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let (rc, _, took) = interrupted_run(dir.path(), &out, tmp.path(), &["INT", "INT"]);
    assert_eq!(rc, Some(130));
    assert!(took < Duration::from_secs(5), "took {took:?}");
    let left: Vec<_> = std::fs::read_dir(tmp.path()).unwrap().flatten().map(|e| e.file_name()).collect();
    assert!(left.is_empty(), "the second Ctrl-C left temp dirs: {left:?}");
}

/// A killed run cannot clean up; the next run removes what it left (and nothing else).
#[test]
fn temp_dirs_of_a_killed_run_are_removed_by_the_next_run() {
    let dir = tempfile::tempdir().unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let (rc, _, _) = interrupted_run(dir.path(), &out, tmp.path(), &["KILL"]);
    assert_eq!(rc, None);
    let left = std::fs::read_dir(tmp.path()).unwrap().count();
    assert!(left > 0, "a SIGKILL leaves the unpacked FMU behind");
    std::fs::create_dir(tmp.path().join("someone-elses")).unwrap();
    let r = Command::new(env!("CARGO_BIN_EXE_cosim")).args(["check", ssd(dir.path()).to_str().unwrap(), "--every", "1000"]).env("TMPDIR", tmp.path()).output().unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let left: Vec<_> = std::fs::read_dir(tmp.path()).unwrap().flatten().map(|e| e.file_name().to_string_lossy().into_owned()).collect();
    assert_eq!(left, ["someone-elses"]);
}

#[test]
fn sigkill_leaves_whole_rows_that_plot_reads() {
    let dir = tempfile::tempdir().unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let (rc, _, _) = interrupted_run(dir.path(), &out, tmp.path(), &["KILL"]);
    assert_eq!(rc, None, "killed by a signal");
    let staged = std::fs::read_dir(&out).unwrap().flatten().find(|e| e.file_name().to_string_lossy().starts_with("run-in-progress")).unwrap().path();
    assert!(whole_rows(&staged.join("results.csv")) > 0);
    let r = Command::new(env!("CARGO_BIN_EXE_cosim")).args(["plot", staged.to_str().unwrap()]).output().unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
}

/// The staging folder a killed run leaves is reported by the next run into the same folder
/// (where the rows are), and kept (walk-through finding: it was never removed or reported).
#[test]
fn next_run_reports_the_partial_results_a_killed_run_left() {
    let dir = tempfile::tempdir().unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let (rc, _, _) = interrupted_run(dir.path(), &out, tmp.path(), &["KILL"]);
    assert_eq!(rc, None);
    let staged = std::fs::read_dir(&out).unwrap().flatten().find(|e| e.file_name().to_string_lossy().starts_with("run-in-progress")).unwrap().path();
    let ssd = dir.path().join("short.ssd");
    std::fs::write(&ssd, one_oscillator_ssd("short", "oscillator.fmu", 0.01, 0.001, "")).unwrap();
    let r = Command::new(env!("CARGO_BIN_EXE_cosim")).args(["run", ssd.to_str().unwrap(), "--quiet", "--output", out.to_str().unwrap()]).env("TMPDIR", tmp.path()).output().unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(err.contains("ended without finishing") && err.contains(&staged.display().to_string()), "{err}");
    assert!(staged.join("results.csv").is_file(), "the killed run's rows are kept");
}

/// `cosim plot` reads a file whose last row was cut (a full disk can cut a write).
#[test]
fn plot_reads_a_file_whose_last_row_is_cut() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("results.csv"), "time,a,b\n0,1,2\n0.1,1.5,2.5\n0.2,1.").unwrap();
    let r = Command::new(env!("CARGO_BIN_EXE_cosim")).args(["plot", dir.path().to_str().unwrap()]).output().unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    assert!(String::from_utf8_lossy(&r.stderr).contains("last row is cut"));
}

/// A failed or interrupted run into a folder that holds a complete run leaves that run as it
/// was (it used to overwrite its results.csv and leave the old run.json beside it).
#[test]
fn interrupted_run_never_replaces_an_earlier_complete_run() {
    let dir = tempfile::tempdir().unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let ssd = ssd(dir.path());
    let r = Command::new(env!("CARGO_BIN_EXE_cosim")).args(["run", ssd.to_str().unwrap(), "--quiet", "--stop", "1", "--output", out.to_str().unwrap()]).output().unwrap();
    assert!(r.status.success());
    let before = std::fs::read(out.join("results.csv")).unwrap();
    std::fs::write(out.join("fig.png"), b"old figure").unwrap();
    let (rc, err, _) = interrupted_run(dir.path(), &out, tmp.path(), &["INT"]);
    assert_eq!(rc, Some(130), "{err}");
    assert!(err.contains("earlier complete run") && err.contains("incomplete"), "{err}");
    assert_eq!(std::fs::read(out.join("results.csv")).unwrap(), before, "the complete run was changed");
    let rj: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    assert_eq!(rj["status"], "ok");
    assert!(out.join("fig.png").exists(), "the complete run's figure was removed");
    let inc: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("incomplete/run.json")).unwrap()).unwrap();
    assert_eq!(inc["status"], "interrupted");
    // a new complete run replaces all of it, stale figures included
    let r = Command::new(env!("CARGO_BIN_EXE_cosim")).args(["run", ssd.to_str().unwrap(), "--quiet", "--stop", "0.5", "--output", out.to_str().unwrap()]).output().unwrap();
    assert!(r.status.success());
    assert!(!out.join("fig.png").exists() && !out.join("incomplete").exists());
    assert_ne!(std::fs::read(out.join("results.csv")).unwrap(), before);
}

/// run.json is written atomically: a reader never sees a partial file, and no temp file stays.
#[test]
fn run_json_is_written_atomically() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("run.json");
    cosim::output::write_json(&p, &serde_json::json!({"status": "ok"})).unwrap();
    let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().flatten().map(|e| e.file_name()).collect();
    assert_eq!(left.len(), 1, "{left:?}");
    // a folder where the file should be: the write fails and says so
    let d = dir.path().join("dir.json");
    std::fs::create_dir(&d).unwrap();
    assert!(cosim::output::write_json(&d, &serde_json::json!({})).is_err());
}

/// A full disk stops the run with a message (it used to carry on to the end writing nothing):
/// the recorder writing to /dev/full (every write fails with ENOSPC) refuses the next rows.
#[test]
fn full_disk_stops_the_recording_with_a_message() {
    if !Path::new("/dev/full").exists() {
        eprintln!("no /dev/full: skipped");
        return;
    }
    use cosim::algorithm::{StepInfo, VarType, Watch};
    use cosim::output::{Column, Recorder};
    let mut watch = Watch::new();
    let columns = vec![Column { header: "a.x".into(), slave: 0, vr: 0, ty: VarType::Real }];
    let mut rec = Recorder::create(Path::new("/dev/full"), columns, 1, false, 1_000_000, &mut watch).unwrap();
    let row = |rec: &mut Recorder, n: u64| rec.record(StepInfo { time: n as f64, step_index: n, iterations: 1 }, &observation_with_one_real());
    // The writer thread finds the full disk on its first write; when that is depends on how the
    // machine schedules it, so rows may be accepted until then (it used to be a count of rows,
    // which failed on a loaded machine). Once the writer has been waited for (a flush, as at the
    // end of a run), the error is reported and the next row refused.
    for n in 0..2_000u64 {
        if let Err(e) = row(&mut rec, n) {
            assert!(e.contains("disk full"), "{e}");
            return;
        }
    }
    let flushed = rec.flush();
    assert!(flushed.is_err(), "a flush to /dev/full succeeded");
    let e = row(&mut rec, 2_000).expect_err("a row was accepted after the failed flush");
    assert!(e.contains("disk full"), "{e}");
}

fn observation_with_one_real() -> cosim::algorithm::Observation {
    cosim::algorithm::Observation::with_reals(vec![1.5])
}

/// The small things: `--order` with Jacobi was silently ignored; `cargo xtask demoo` printed the
/// usage without saying the task is unknown; run.json's energies and columns had no units.
#[test]
fn order_with_jacobi_is_an_error_and_run_json_has_units() {
    let dir = tempfile::tempdir().unwrap();
    let ssd = ssd(dir.path());
    let r = Command::new(env!("CARGO_BIN_EXE_cosim")).args(["run", ssd.to_str().unwrap(), "--scheme", "jacobi", "--order", "osc1", "--stop", "0.01"]).output().unwrap();
    assert!(!r.status.success() && String::from_utf8_lossy(&r.stderr).contains("--order sets the Gauss–Seidel order"));
    let out = dir.path().join("o");
    let r = Command::new(env!("CARGO_BIN_EXE_cosim")).args(["run", ssd.to_str().unwrap(), "--stop", "0.01", "--quiet", "--output", out.to_str().unwrap()]).output().unwrap();
    assert!(r.status.success());
    let rj: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    let cols = rj["columns"].as_array().unwrap();
    assert_eq!(cols[0]["name"], "time");
    assert_eq!(cols[0]["unit"], "s");
    assert!(cols.iter().any(|c| c["name"] == "osc1.x" && c["unit"] == "m"), "{cols:?}");
    assert!(rj["units"]["power_bonds"].as_str().unwrap().contains('J'));
    let xtask = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into())).args(["xtask", "demoo"]).current_dir(workspace_root()).output();
    if let Ok(x) = xtask {
        assert!(String::from_utf8_lossy(&x.stderr).contains("unknown task 'demoo'"), "{}", String::from_utf8_lossy(&x.stderr));
    }
}
