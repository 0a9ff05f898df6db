//! `cosim sweep`: the case matrix (factorial, zip, seeds, derived settings), validation before
//! any run, failing cases recorded, resume after Ctrl-C, the summary against the cases' own
//! run.json, the per-worker FMU reuse, and the summary independent of the number of workers.
//!
//! The system is the oscillator test FMU as a free, undamped oscillator (m = 1 kg, k = π² N/m
//! unless a case changes them): x(t) = x0 cos(π t) exactly, so x0 is the largest |x|, reached at
//! t = 0; every expected number below follows from that.

mod common;
use common::*;
use cosim::sweep::{SValue, Sweep};
use std::path::{Path, PathBuf};
use std::process::Command;

fn cosim(args: &[&str]) -> (Option<i32>, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_cosim")).args(args).output().unwrap();
    (out.status.code(), String::from_utf8_lossy(&out.stdout).into_owned(), String::from_utf8_lossy(&out.stderr).into_owned())
}

/// The oscillator FMU and `osc.ssd` (stop 1 s, step `step`) with two criteria: "amplitude"
/// (max |x| ≤ 10) and "late" (min x ≥ −10 from t = 1.5 s, so it opens only if the run goes past
/// 1.5 s).
fn system(dir: &Path, stop: f64, step: f64) -> PathBuf {
    oscillator_fmu(dir, "oscillator.fmu", |s| s);
    let master = r#"<cosim:OpenInput variable="osc1.force" reason="free oscillation"/><cosim:OpenInput variable="osc1.port.velocity" reason="mode 0"/>
        <cosim:Criterion name="amplitude" variable="osc1.x" statistic="maxAbs" sense="atMost" limit="10" reference="test"/>
        <cosim:Criterion name="late" variable="osc1.x" statistic="min" sense="atLeast" limit="-10" from="1.5" reference="test"/>"#;
    let ssd = dir.join("osc.ssd");
    std::fs::write(&ssd, one_oscillator_ssd("osc", "oscillator.fmu", stop, step, master)).unwrap();
    ssd
}

/// The free oscillation x = x0 cos(π t).
const FREE: &str = r#"
[fixed]
"osc1.mass" = 1.0
"osc1.damping" = 0.0
"osc1.v0" = 0.0
"#;

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn summary(out: &Path) -> Vec<std::collections::HashMap<String, String>> {
    let mut rd = csv::Reader::from_path(out.join("summary.csv")).unwrap();
    let h = rd.headers().unwrap().clone();
    rd.records().map(|r| h.iter().zip(r.unwrap().iter()).map(|(a, b)| (a.to_string(), b.to_string())).collect()).collect()
}

fn run_json(out: &Path, id: &str) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(out.join("cases").join(id).join("run.json")).unwrap()).unwrap()
}

fn sweep_json(out: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(out.join("sweep.json")).unwrap()).unwrap()
}

#[test]
fn factorial_zip_seeds_and_case_table_expand_to_the_right_cases() {
    let dir = tempfile::tempdir().unwrap();
    system(dir.path(), 1.0, 0.01);
    let base = format!("system = \"osc.ssd\"\n{FREE}");
    // 3 × 2 factorial × 2 seeds = 12, the first factor varying slowest, the seeds fastest
    let f = write(
        dir.path(),
        "fact.toml",
        &format!("{base}\n[factors]\n\"osc1.x0\" = [1.0, 2.0, 3.0]\n\"osc1.stiffness\" = [4, 9]\n[seeds]\nvariable = \"osc1.mode\"\ncount = 2\nstart = 0\n"),
    );
    let s = Sweep::load(&f).unwrap();
    assert_eq!(s.cases.len(), 12);
    assert_eq!(s.columns, ["osc1.x0", "osc1.stiffness", "osc1.mode"]);
    let key = |k: usize| (s.cases[k].get("osc1.x0").cloned(), s.cases[k].get("osc1.stiffness").cloned(), s.cases[k].get("osc1.mode").cloned());
    assert_eq!(key(0), (Some(SValue::Real(1.0)), Some(SValue::Real(4.0)), Some(SValue::Int(0))));
    assert_eq!(key(1), (Some(SValue::Real(1.0)), Some(SValue::Real(4.0)), Some(SValue::Int(1))));
    assert_eq!(key(2), (Some(SValue::Real(1.0)), Some(SValue::Real(9.0)), Some(SValue::Int(0))));
    assert_eq!(key(11), (Some(SValue::Real(3.0)), Some(SValue::Real(9.0)), Some(SValue::Int(1))));
    assert_eq!(s.cases[0].id, "0001");
    assert_eq!(s.cases[11].id, "0012");
    // every case applies the fixed settings, and every case has its own hash
    assert!(s.cases.iter().all(|c| c.get("osc1.mass") == Some(&SValue::Real(1.0))));
    let mut hashes: Vec<&str> = s.cases.iter().map(|c| c.hash.as_str()).collect();
    hashes.sort();
    hashes.dedup();
    assert_eq!(hashes.len(), 12);
    // a list of seeds
    let f = write(dir.path(), "list.toml", &format!("{base}\n[factors]\n\"osc1.x0\" = [1.0, 2.0]\n[seeds]\nvariable = \"osc1.mode\"\nlist = [0, 1, 5]\n"));
    assert_eq!(Sweep::load(&f).unwrap().cases.len(), 6);
    // zip pairs the values in order: 3 cases
    let f = write(
        dir.path(),
        "zip.toml",
        &format!("combine = \"zip\"\n{base}\n[factors]\n\"osc1.x0\" = [1.0, 2.0, 3.0]\n\"osc1.stiffness\" = [4, 9, 16]\n\"stop\" = [0.5, 1, 2]\n"),
    );
    let s = Sweep::load(&f).unwrap();
    assert_eq!(s.cases.len(), 3);
    assert_eq!(s.cases[2].get("osc1.stiffness"), Some(&SValue::Real(16.0)));
    assert_eq!(s.cases[2].get("stop"), Some(&SValue::Real(2.0)));
    // a case table
    write(dir.path(), "cases.csv", "osc1.x0,osc1.mode,scheme\n1.5,0,jacobi\n2.5,1,gauss-seidel\n");
    let f = write(dir.path(), "table.toml", &format!("cases = \"cases.csv\"\n{base}"));
    let s = Sweep::load(&f).unwrap();
    assert_eq!(s.cases.len(), 2);
    assert_eq!(s.cases[1].get("osc1.x0"), Some(&SValue::Real(2.5)));
    assert_eq!(s.cases[1].get("osc1.mode"), Some(&SValue::Int(1)));
    assert_eq!(s.cases[0].get("scheme"), Some(&SValue::Text("jacobi".into())));
    // the same sweep loaded twice gives the same hashes; another FMU binary gives others
    let again = Sweep::load(&f).unwrap();
    assert_eq!(s.cases.iter().map(|c| &c.hash).collect::<Vec<_>>(), again.cases.iter().map(|c| &c.hash).collect::<Vec<_>>());
    oscillator_fmu(dir.path(), "oscillator.fmu", |m| format!("{m}<!-- edited -->"));
    let edited = Sweep::load(&f).unwrap();
    assert_ne!(s.cases[0].hash, edited.cases[0].hash, "the FMU's bytes are part of the hash");
}

/// Derived settings against values computed by hand.
#[test]
fn derived_settings_are_computed_per_case_and_reach_the_fmu() {
    let dir = tempfile::tempdir().unwrap();
    system(dir.path(), 1.0, 0.01);
    let f = write(
        dir.path(),
        "d.toml",
        &format!(
            "system = \"osc.ssd\"\n{FREE}\n[factors]\n\"osc1.x0\" = [0.25, 4]\n\n[derived]\n\"osc1.stiffness\" = \"pi^2\"\n\"osc1.coupling_stiffness\" = \"(sqrt(osc1.x0) + 1) * 2^3 / -(1 - 3)\"\n\"step\" = \"osc1.x0 / 100\"\n"
        ),
    );
    let s = Sweep::load(&f).unwrap();
    assert_eq!(s.columns, ["osc1.x0", "osc1.stiffness", "osc1.coupling_stiffness", "step"]);
    // x0 = 0.25: (0.5 + 1) * 8 / 2 = 6; x0 = 4: (2 + 1) * 8 / 2 = 12
    assert_eq!(s.cases[0].get("osc1.coupling_stiffness"), Some(&SValue::Real(6.0)));
    assert_eq!(s.cases[1].get("osc1.coupling_stiffness"), Some(&SValue::Real(12.0)));
    assert_eq!(s.cases[0].get("step"), Some(&SValue::Real(0.0025)));
    assert_eq!(s.cases[1].get("step"), Some(&SValue::Real(0.04)));
    match s.cases[0].get("osc1.stiffness") {
        Some(SValue::Real(k)) => assert!((k - std::f64::consts::PI * std::f64::consts::PI).abs() < 1e-14, "{k}"),
        other => panic!("{other:?}"),
    }
    // run: the amplitude is x0 (at t = 0), the step is the derived one
    let out = dir.path().join("out");
    let (code, _, err) = cosim(&["sweep", f.to_str().unwrap(), "--output", out.to_str().unwrap(), "--quiet"]);
    // "late" never opens (stop 1 s < 1.5 s): not-evaluated, exit 2
    assert_eq!(code, Some(2), "{err}");
    for (id, x0, step) in [("0001", 0.25, 0.0025), ("0002", 4.0, 0.04)] {
        let j = run_json(&out, id);
        assert_eq!(j["step"].as_f64(), Some(step), "{id}");
        let amp = j["criteria"].as_array().unwrap().iter().find(|c| c["name"] == "amplitude").unwrap();
        assert!((amp["value"].as_f64().unwrap() - x0).abs() < 1e-12, "{id}: {amp}");
        assert_eq!(j["sweep_case"]["status"], "not-evaluated", "{id}");
    }
}

/// A case that fails (the FMU's configured failure), one whose criterion cannot be evaluated, and
/// one that passes: each recorded with its status and message, the sweep runs them all, exit 2.
#[test]
fn a_failing_case_is_recorded_and_the_sweep_goes_on() {
    let dir = tempfile::tempdir().unwrap();
    system(dir.path(), 1.0, 0.01);
    let f = write(
        dir.path(),
        "fail.toml",
        &format!("system = \"osc.ssd\"\ncombine = \"zip\"\n{FREE}\"osc1.stiffness\" = 9.8696\n\"osc1.x0\" = 1.0\n\n[factors]\n\"osc1.fail_time\" = [0.5, 1e300, 1e299]\n\"stop\" = [2.0, 1.0, 2.0]\n"),
    );
    let out = dir.path().join("out");
    let (code, _, err) = cosim(&["sweep", f.to_str().unwrap(), "--output", out.to_str().unwrap(), "--jobs", "1"]);
    assert_eq!(code, Some(2), "{err}");
    let rows = summary(&out);
    assert_eq!(rows.len(), 3);
    assert_eq!(rows[0]["status"], "failed");
    assert!(rows[0]["message"].contains("configured failure at t = 0.5 s"), "{:?}", rows[0]);
    assert_eq!(rows[0]["all pass"], "false");
    assert_eq!(rows[1]["status"], "not-evaluated");
    assert!(rows[1]["message"].contains("'late'"), "{:?}", rows[1]);
    assert_eq!(rows[1]["late pass"], "");
    assert_eq!(rows[2]["status"], "ok");
    assert_eq!(rows[2]["all pass"], "true");
    // the failed case's run.json is the run's own (failed part-way, rows up to there)
    let j = run_json(&out, "0001");
    assert_eq!(j["status"], "failed");
    assert!(j["last_recorded_time"].as_f64().unwrap() <= 0.5 + 1e-12);
    assert_eq!(sweep_json(&out)["statuses"], serde_json::json!({"failed": 1, "not-evaluated": 1, "ok": 1}));
    // a rerun skips all three (the failed one too); --retry-failed runs the failed one only
    let (code, _, err) = cosim(&["sweep", f.to_str().unwrap(), "--output", out.to_str().unwrap(), "--retry-failed", "--quiet"]);
    assert_eq!(code, Some(2), "{err}");
    assert_eq!(sweep_json(&out)["run_now"], 1);
    let (code, _, err) = cosim(&["sweep", f.to_str().unwrap(), "--output", out.to_str().unwrap(), "--quiet"]);
    assert_eq!(code, Some(2), "{err}");
    assert_eq!(sweep_json(&out)["run_now"], 0);
    assert_eq!(summary(&out).len(), 3);
}

/// summary.csv holds, for every case, the settings and the criteria of its own run.json, with
/// the sweep file's limit where it overrides the system file's, and the rows do not depend on
/// the number of workers (but for the wall time).
#[test]
fn the_summary_is_the_cases_run_json_and_independent_of_the_workers() {
    let dir = tempfile::tempdir().unwrap();
    system(dir.path(), 2.0, 0.01);
    let f = write(
        dir.path(),
        "s.toml",
        &format!(
            "system = \"osc.ssd\"\n{FREE}\n[factors]\n\"osc1.x0\" = [0.5, 2.0, 1.5]\n\"scheme\" = [\"jacobi\", \"gauss-seidel\"]\n[derived]\n\"osc1.stiffness\" = \"pi^2\"\n[criteria.limits]\namplitude = 1\n"
        ),
    );
    let mut tables = Vec::new();
    for jobs in ["1", "2"] {
        let out = dir.path().join(format!("out{jobs}"));
        let (code, _, err) = cosim(&["sweep", f.to_str().unwrap(), "--output", out.to_str().unwrap(), "--jobs", jobs, "--quiet"]);
        assert_eq!(code, Some(0), "{err}");
        let rows = summary(&out);
        assert_eq!(rows.len(), 6);
        // the same table in Parquet, typed: the criteria's values as numbers
        let (heads, cols, _) = cosim::output::parquet::read(&out.join("summary.parquet")).unwrap();
        let csv_heads: Vec<String> = std::fs::read_to_string(out.join("summary.csv")).unwrap().lines().next().unwrap().split(',').map(str::to_string).collect();
        assert_eq!(heads, csv_heads);
        let k = heads.iter().position(|h| h == "amplitude value").unwrap();
        let mut from_csv: Vec<f64> = rows.iter().map(|r| r["amplitude value"].parse().unwrap()).collect();
        let mut from_pq = cols[k].clone();
        from_csv.sort_by(f64::total_cmp);
        from_pq.sort_by(f64::total_cmp);
        assert_eq!(from_csv, from_pq);
        for r in &rows {
            let j = run_json(&out, &r["case"]);
            let sc = &j["sweep_case"];
            assert_eq!(sc["id"].as_str().unwrap(), r["case"]);
            assert_eq!(sc["hash"].as_str().unwrap(), r["hash"]);
            assert_eq!(sc["status"].as_str().unwrap(), r["status"]);
            assert_eq!(sc["settings"]["scheme"].as_str().unwrap(), r["scheme"]);
            let x0: f64 = r["osc1.x0"].parse().unwrap();
            assert_eq!(sc["settings"]["osc1.x0"].as_f64().unwrap(), x0);
            for c in j["criteria"].as_array().unwrap() {
                let name = c["name"].as_str().unwrap();
                let value: f64 = r[&format!("{name} value")].parse().unwrap();
                assert_eq!(value, c["value"].as_f64().unwrap(), "{name}");
                if name == "amplitude" {
                    // the override: limit 1 instead of 10; the value is x0 (at t = 0)
                    assert!((value - x0).abs() < 1e-12);
                    assert_eq!(r["amplitude margin"].parse::<f64>().unwrap(), 1.0 - value);
                    assert_eq!(r["amplitude pass"], (x0 <= 1.0).to_string());
                    assert_eq!(c["pass"], true, "run.json keeps the system file's limit (10)");
                } else {
                    assert_eq!(r[&format!("{name} margin")].parse::<f64>().unwrap(), c["margin"].as_f64().unwrap());
                    assert_eq!(r[&format!("{name} pass")], c["pass"].as_bool().unwrap().to_string());
                }
            }
            assert_eq!(r["all pass"], (x0 <= 1.0).to_string());
        }
        // the operability table over x0 × scheme: passes exactly where x0 ≤ 1
        let op = std::fs::read_to_string(out.join("operability.csv")).unwrap();
        let lines: Vec<&str> = op.lines().collect();
        assert_eq!(lines[0], "osc1.x0,scheme,completed,passed,fraction passing,not ok,worst margin (fraction of scale),governing criterion,governing margin,governing unit");
        assert_eq!(lines.len(), 7);
        for l in &lines[1..] {
            let f: Vec<&str> = l.split(',').collect();
            let x0: f64 = f[0].parse().unwrap();
            assert_eq!(f[2..6], if x0 <= 1.0 { ["1", "1", "1", "0"] } else { ["1", "0", "0", "0"] }, "{l}");
            // amplitude (margin 1 − x0, scale |limit| = 1) governs: "late" (min x ≥ −10 on
            // [1.5, 2] s, where x = x0 cos(π t) ≥ 0) has the margin 10 + min x ≥ 10, scale 10
            assert_eq!(f[6].parse::<f64>().unwrap(), 1.0 - x0, "{l}");
            assert_eq!(f[7], "amplitude");
            assert_eq!(f[8].parse::<f64>().unwrap(), 1.0 - x0);
        }
        // each worker unpacked each FMU at most once and reused it for its other cases
        let sj = sweep_json(&out);
        let unpacked = sj["fmu_archives_unpacked"].as_u64().unwrap();
        assert!(unpacked >= 1 && unpacked <= jobs.parse::<u64>().unwrap(), "{sj}");
        assert_eq!(unpacked + sj["fmu_archives_reused"].as_u64().unwrap(), 6, "{sj}");
        // the wall time differs from run to run; everything else must not
        let text = std::fs::read_to_string(out.join("summary.csv")).unwrap();
        let wall = text.lines().next().unwrap().split(',').position(|h| h == "wall_s").unwrap();
        tables.push(text.lines().map(|l| l.split(',').enumerate().filter(|(k, _)| *k != wall).map(|(_, c)| c).collect::<Vec<_>>().join(",")).collect::<Vec<_>>());
    }
    assert_eq!(tables[0], tables[1]);
}

/// Ctrl-C stops the sweep after the running case; the rerun runs only the rest (the completed
/// cases' run.json untouched) and the summary has each case once.
#[test]
fn an_interrupted_sweep_resumes_without_rerunning_or_duplicating_cases() {
    use std::process::Stdio;
    use std::time::{Duration, Instant};
    let dir = tempfile::tempdir().unwrap();
    // 20 cases of 100 000 steps each, one worker
    system(dir.path(), 10.0, 0.0001);
    let f = write(
        dir.path(),
        "r.toml",
        &format!("system = \"osc.ssd\"\n{FREE}\"osc1.stiffness\" = 9.8696\n[factors]\n\"osc1.x0\" = [{}]\n[criteria]\nonly = [\"amplitude\"]\n", (1..=20).map(|k| format!("{k}.0")).collect::<Vec<_>>().join(", ")),
    );
    let out = dir.path().join("out");
    let complete = |out: &Path| -> Vec<String> {
        let mut ids: Vec<String> = std::fs::read_dir(out.join("cases"))
            .map(|rd| rd.flatten().filter(|e| std::fs::read_to_string(e.path().join("run.json")).is_ok_and(|t| t.contains("\"sweep_case\""))).map(|e| e.file_name().to_string_lossy().into_owned()).collect())
            .unwrap_or_default();
        ids.sort();
        ids
    };
    let child = Command::new(env!("CARGO_BIN_EXE_cosim"))
        .args(["sweep", f.to_str().unwrap(), "--output", out.to_str().unwrap(), "--jobs", "1", "--quiet"])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    while complete(&out).len() < 2 && t0.elapsed() < Duration::from_secs(60) {
        std::thread::sleep(Duration::from_millis(5));
    }
    assert!(Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap().success());
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(130), "{err}");
    let first = complete(&out);
    assert!(first.len() >= 2 && first.len() < 20, "{first:?} {err}");
    // the summary so far: exactly the completed cases
    let rows = summary(&out);
    assert_eq!(rows.iter().map(|r| r["case"].clone()).collect::<Vec<_>>(), first);
    let sj = sweep_json(&out);
    assert_eq!(sj["interrupted"], true);
    assert_eq!(sj["remaining"].as_u64().unwrap() as usize, 20 - first.len());
    let mtimes: Vec<_> = first.iter().map(|id| std::fs::metadata(out.join("cases").join(id).join("run.json")).unwrap().modified().unwrap()).collect();

    let (code, _, err) = cosim(&["sweep", f.to_str().unwrap(), "--output", out.to_str().unwrap(), "--jobs", "2", "--quiet"]);
    assert_eq!(code, Some(0), "{err}");
    let sj = sweep_json(&out);
    assert_eq!(sj["skipped_as_done_before"].as_u64().unwrap() as usize, first.len());
    assert_eq!(sj["run_now"].as_u64().unwrap() as usize, 20 - first.len());
    for (id, m) in first.iter().zip(&mtimes) {
        assert_eq!(std::fs::metadata(out.join("cases").join(id).join("run.json")).unwrap().modified().unwrap(), *m, "case {id} was run again");
    }
    let rows = summary(&out);
    let ids: Vec<String> = rows.iter().map(|r| r["case"].clone()).collect();
    assert_eq!(ids, (1..=20).map(|k| format!("{k:04}")).collect::<Vec<_>>());
    assert!(rows.iter().all(|r| r["status"] == "ok"), "{rows:?}");
    // nothing of the runs' staging is left in the case folders
    for id in &ids {
        let names: Vec<String> = std::fs::read_dir(out.join("cases").join(id)).unwrap().flatten().map(|e| e.file_name().to_string_lossy().into_owned()).collect();
        assert_eq!(names, ["run.json"], "case {id}");
    }
}

/// `--keep results` keeps each case's time series, in Parquet.
#[test]
fn keep_results_keeps_the_time_series() {
    let dir = tempfile::tempdir().unwrap();
    system(dir.path(), 1.0, 0.01);
    let f = write(dir.path(), "k.toml", &format!("system = \"osc.ssd\"\n{FREE}\"osc1.stiffness\" = 9.8696\n[factors]\n\"osc1.x0\" = [1.0, 2.0]\n[criteria]\nonly = [\"amplitude\"]\n"));
    let out = dir.path().join("out");
    let (code, _, err) = cosim(&["sweep", f.to_str().unwrap(), "--output", out.to_str().unwrap(), "--keep", "results", "--quiet"]);
    assert_eq!(code, Some(0), "{err}");
    for id in ["0001", "0002"] {
        let case = out.join("cases").join(id);
        let (headers, columns, meta) = cosim::output::parquet::read(&case.join("results.parquet")).unwrap();
        // the 101 communication points of [0, 1] s, every variable, the time first
        assert_eq!(headers[0], "time");
        assert!(headers.iter().any(|h| h == "osc1.x"), "{headers:?}");
        assert!(columns.iter().all(|c| c.len() == 101), "{id}");
        assert_eq!(columns[0][100], 1.0);
        assert!(meta.is_some_and(|m| m.contains_key("time")), "units in the metadata");
        assert!(!case.join("results.csv").exists());
        let rj: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(case.join("run.json")).unwrap()).unwrap();
        assert_eq!(rj["sweep_case"]["results_kept"], true);
    }
}

/// The operability diagram: one panel per value of a third factor, the worst margin and the
/// governing criterion per cell, the envelope (the largest y passing, per x and panel), also
/// from `cosim sweep plot DIR` with other axes; a column the sweep lacks is refused.
#[test]
fn sweep_plot_draws_panels_the_governing_criterion_and_the_envelope() {
    let dir = tempfile::tempdir().unwrap();
    system(dir.path(), 1.0, 0.01);
    // x = x0 cos(√k t) whatever the stiffness k: max |x| = x0 at t = 0, so amplitude ≤ 1 passes iff x0 ≤ 1
    let f = write(
        dir.path(),
        "p.toml",
        &format!(
            "system = \"osc.ssd\"\n{FREE}\n[factors]\n\"osc1.x0\" = [0.25, 0.5, 1.5, 2.0]\n\"osc1.stiffness\" = [4.0, 9.0]\n\"scheme\" = [\"jacobi\", \"gauss-seidel\"]\n[criteria]\nonly = [\"amplitude\"]\nlimits = {{ amplitude = 1 }}\n[operability]\nx = \"osc1.stiffness\"\ny = \"osc1.x0\"\npanel = \"scheme\"\nlabels = {{ scheme = {{ jacobi = \"parallel exchange\" }} }}\n"
        ),
    );
    let out = dir.path().join("out");
    let (code, _, err) = cosim(&["sweep", f.to_str().unwrap(), "--output", out.to_str().unwrap(), "--quiet"]);
    assert_eq!(code, Some(0), "{err}");
    let sj = sweep_json(&out);
    assert_eq!(sj["operability"]["panel"], "scheme");
    assert_eq!(sj["criteria"][0]["scale"], 1.0);
    assert_eq!(sj["criteria"][0]["sense"], "≤");
    let op = std::fs::read_to_string(out.join("operability.csv")).unwrap();
    let lines: Vec<&str> = op.lines().collect();
    assert!(lines[0].starts_with("osc1.stiffness,osc1.x0,scheme,completed,passed"), "{}", lines[0]);
    assert_eq!(lines.len(), 1 + 16);
    for l in &lines[1..] {
        let c: Vec<&str> = l.split(',').collect();
        let x0: f64 = c[1].parse().unwrap();
        assert_eq!(c[4], if x0 <= 1.0 { "1" } else { "0" }, "{l}");
        assert_eq!(c[7].parse::<f64>().unwrap(), 1.0 - x0, "{l}");
    }
    // the envelope: at each mass and in each panel the largest passing x0 is 0.5
    let env = std::fs::read_to_string(out.join("envelope.csv")).unwrap();
    let rows: Vec<&str> = env.lines().collect();
    assert_eq!(rows[0], "scheme,osc1.stiffness,largest osc1.x0 passing");
    assert_eq!(rows[1..], ["jacobi,4,0.5", "jacobi,9,0.5", "gauss-seidel,4,0.5", "gauss-seidel,9,0.5", "all,4,0.5", "all,9,0.5"]);
    for png in ["operability.png", "envelope.png"] {
        let b = std::fs::read(out.join(png)).unwrap();
        assert_eq!(&b[1..4], b"PNG", "{png}");
    }
    // the labels name the panels
    let (code, table, err) = cosim(&["sweep", "plot", out.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{err}");
    assert!(table.contains("scheme = jacobi (parallel exchange):\n") && table.contains("scheme = gauss-seidel:\n"), "{table}");
    // again with other axes, into another folder: scheme along x is not a number, so no envelope
    let other = dir.path().join("other");
    let (code, table, err) = cosim(&["sweep", "plot", out.to_str().unwrap(), "--x", "scheme", "--y", "osc1.x0", "--panel", "", "--output", other.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{err}");
    assert!(table.contains("osc1.x0 \\ scheme"), "{table}");
    assert!(other.join("operability.png").is_file() && !other.join("envelope.png").exists());
    let op = std::fs::read_to_string(other.join("operability.csv")).unwrap();
    // over the stiffnesses: two cases a cell
    assert!(op.lines().skip(1).all(|l| l.split(',').nth(2) == Some("2")), "{op}");
    let (code, _, err) = cosim(&["sweep", "plot", out.to_str().unwrap(), "--x", "osc1.nope"]);
    assert_eq!(code, Some(1));
    assert!(err.contains("'osc1.nope' is not a column of this sweep"), "{err}");
    let (code, _, err) = cosim(&["sweep", "plot", dir.path().join("nowhere").to_str().unwrap()]);
    assert_eq!(code, Some(1));
    assert!(err.contains("is not a folder"), "{err}");
}

/// A bad sweep file is refused with one error naming the key, before any case runs: nothing is
/// written.
#[test]
fn a_bad_sweep_file_is_refused_before_any_run() {
    let dir = tempfile::tempdir().unwrap();
    system(dir.path(), 1.0, 0.01);
    let head = "system = \"osc.ssd\"\n";
    for (name, body, want) in [
        ("unknown-var", "[factors]\n\"osc1.nope\" = [1.0]\n", "factors.\"osc1.nope\": 'osc1.nope': the FMU of 'osc1'"),
        ("misspelt-var", "[factors]\n\"osc1.stifness\" = [1.0]\n", "has no variable 'stifness' (did you mean 'osc1.stiffness'?)"),
        ("unknown-instance", "[factors]\n\"oscX.x0\" = [1.0]\n", "no instance 'oscX'"),
        ("output-var", "[factors]\n\"osc1.x\" = [1.0]\n", "not a parameter or input"),
        ("bad-value", "[factors]\n\"osc1.x0\" = [1.0, \"two\"]\n", "factors.\"osc1.x0\"[1]: \"two\" is not a number"),
        ("bad-int", "[factors]\n\"osc1.mode\" = [0.5]\n", "factors.\"osc1.mode\"[0]: 0.5 is not an integer"),
        ("bad-step", "[fixed]\nstep = -1\n", "fixed.\"step\": -1 is not a positive step"),
        ("bad-scheme", "[factors]\nscheme = [\"rk4\"]\n", "not a scheme"),
        ("empty", "[factors]\n\"osc1.x0\" = []\n", "factors.\"osc1.x0\": empty factor"),
        ("twice", "[fixed]\n\"osc1.x0\" = 1.0\n[factors]\n\"osc1.x0\" = [1.0]\n", "also in [fixed]"),
        ("zip", "combine = \"zip\"\n[factors]\n\"osc1.x0\" = [1.0, 2.0]\n\"osc1.v0\" = [1.0]\n", "factors.\"osc1.v0\": combine = \"zip\""),
        ("unknown-key", "[factor]\n\"osc1.x0\" = [1.0]\n", "factor: unknown key"),
        ("expr", "[factors]\n\"osc1.x0\" = [1.0]\n[derived]\n\"osc1.v0\" = \"2 * (osc1.x0\"\n", "derived.\"osc1.v0\": \"2 * (osc1.x0\": missing ')'"),
        ("expr-name", "[factors]\n\"osc1.x0\" = [1.0]\n[derived]\n\"osc1.v0\" = \"osc1.mass * 2\"\n", "refers to 'osc1.mass'"),
        ("expr-nan", "[factors]\n\"osc1.x0\" = [-1.0]\n[derived]\n\"osc1.v0\" = \"sqrt(osc1.x0)\"\n", "case 0001 (osc1.x0 = -1.0): the expression gives NaN"),
        ("criterion", "[criteria]\nonly = [\"amplitud\"]\n", "criteria.only[0]: 'amplitud' is not a criterion"),
        ("limit", "[criteria.limits]\namplitude = \"big\"\n", "criteria.limits.\"amplitude\": \"big\" is not a finite number"),
        ("seeds", "[seeds]\nvariable = \"osc1.x0\"\ncount = 2\n", "seeds.variable: 'osc1.x0' is not an Integer"),
        ("seeds-count", "[seeds]\nvariable = \"osc1.mode\"\ncount = 0\n", "seeds.count: 0 is not a positive integer"),
        ("run-settings", "[factors]\nstop = [1.0, -1.0]\n", "case 0002 (stop = -1.0)"),
        ("operability", "[factors]\n\"osc1.x0\" = [1.0]\n[operability]\nx = \"osc1.v0\"\n", "operability.x"),
        ("label", "[factors]\n\"osc1.x0\" = [1.0]\n[operability]\nx = \"osc1.x0\"\nlabels = { \"osc1.x0\" = { 2 = \"two\" } }\n", "'2' is not a value 'osc1.x0' takes (its values: 1.0)"),
        ("syntax", "[factors\n", "TOML parse error"),
        ("no-system", "", "system: missing"),
    ] {
        let text = if name == "no-system" { body.to_string() } else { format!("{head}{body}") };
        let f = write(dir.path(), &format!("{name}.toml"), &text);
        let out = dir.path().join(format!("out-{name}"));
        let (code, _, err) = cosim(&["sweep", f.to_str().unwrap(), "--output", out.to_str().unwrap()]);
        assert_eq!(code, Some(1), "{name}: {err}");
        assert!(err.contains(want), "{name}: {err}");
        assert!(err.contains(&format!("{name}.toml")), "{name}: the error names the file: {err}");
        // and the line of the key, where the key is in the file
        let line = match name {
            "bad-value" | "bad-int" | "empty" | "misspelt-var" | "unknown-var" | "bad-step" | "criterion" => Some(3),
            "zip" | "expr" | "expr-name" | "expr-nan" => Some(5),
            _ => None,
        };
        if let Some(l) = line {
            assert!(err.contains(&format!("{name}.toml:{l}: ")), "{name}: line {l}: {err}");
        }
        assert_eq!(err.lines().count(), 1, "{name}: one line: {err}");
        assert!(!out.exists(), "{name}: {} was written", out.display());
    }
}

/// The per-thread FMU cache: a second unpack of the same archive is the first one's folder and
/// library; a rewritten archive is unpacked anew; the digests served say which bytes ran. And a
/// sweep whose FMU is rebuilt after its hashes were taken records its cases as failed, not as
/// complete, so the next run of the sweep runs them.
#[test]
fn a_worker_reuses_its_fmus_and_notices_a_rebuilt_one() {
    use cosim::import::{cache, Fmu};
    let dir = tempfile::tempdir().unwrap();
    system(dir.path(), 1.0, 0.01);
    let fmu = dir.path().join("oscillator.fmu");
    let guard = cache::enable();
    let a = Fmu::unpack(&fmu).unwrap();
    let b = Fmu::unpack(&fmu).unwrap();
    assert_eq!(a.dir.path(), b.dir.path());
    assert_eq!(cache::counts(), (1, 1));
    let served = cache::take_served();
    assert_eq!(served.len(), 2);
    assert_eq!(served[0], served[1]);
    // two instances of the shared library, independent
    let mut i1 = a.instantiate("i1", true, false).unwrap();
    let i2 = b.instantiate("i2", true, false).unwrap();
    drop(i2);
    i1.reset().unwrap();
    drop(i1);
    oscillator_fmu(dir.path(), "oscillator.fmu", |m| format!("{m}<!-- rebuilt -->"));
    let c = Fmu::unpack(&fmu).unwrap();
    assert_ne!(c.dir.path(), a.dir.path());
    assert_eq!(cache::counts(), (2, 1));
    let now = cache::take_served();
    assert_eq!(now.len(), 1);
    assert_ne!(now[0], served[0]);
    let kept = a.dir.path().to_path_buf();
    drop((a, b, c));
    assert!(kept.is_dir(), "the views leave the cached copy in place");
    drop(guard);
    assert!(!kept.exists(), "dropping the guard removes the cached copies");

    // a sweep whose FMU changes after its hashes were taken
    let f = write(dir.path(), "c.toml", &format!("system = \"osc.ssd\"\n{FREE}\"osc1.stiffness\" = 9.8696\n[factors]\n\"osc1.x0\" = [1.0, 2.0]\n[criteria]\nonly = [\"amplitude\"]\n"));
    let sweep = Sweep::load(&f).unwrap();
    oscillator_fmu(dir.path(), "oscillator.fmu", |m| format!("{m}<!-- rebuilt again -->"));
    let out = dir.path().join("out");
    let o = cosim::sweep::run::Options { output: out.clone(), jobs: 1, keep_results: false, retry_failed: false, progress: false, interrupt: None, shard: None };
    let r = cosim::sweep::run::run(&sweep, &o).unwrap();
    assert_eq!(r.not_ok, 2);
    for row in summary(&out) {
        assert_eq!(row["status"], "failed");
        assert!(row["message"].contains("changed while the sweep ran"), "{row:?}");
    }
    // the next run (which hashes the new file) runs both again, and they pass
    let r = cosim::sweep::run::run(&Sweep::load(&f).unwrap(), &o).unwrap();
    assert_eq!((r.ran, r.skipped, r.not_ok), (2, 0, 0));
}

/// `--shard K/N` (several processes or machines on one sweep folder, as the Dask runner uses it):
/// the shards run disjoint cases that together are all of them and leave the summary alone; a
/// run without a shard then runs nothing, and its summary equals that of an unsharded sweep
/// but for the wall times.
#[test]
fn shards_split_the_cases_and_a_final_run_collects_them() {
    let dir = tempfile::tempdir().unwrap();
    system(dir.path(), 2.0, 0.01);
    let f = write(dir.path(), "s.toml", &format!("system = \"osc.ssd\"\n{FREE}\n[factors]\n\"osc1.x0\" = [0.5, 2.0, 1.5, 0.25, 3.0]\n"));
    let sharded = dir.path().join("sharded");
    let mut seen = std::collections::BTreeSet::new();
    for k in 0..3 {
        let (code, _, err) = cosim(&["sweep", f.to_str().unwrap(), "--output", sharded.to_str().unwrap(), "--shard", &format!("{k}/3"), "--quiet"]);
        let statuses: Vec<String> = std::fs::read_dir(sharded.join("cases")).unwrap().flatten().map(|e| {
            let j: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(e.path().join("run.json")).unwrap_or_default()).unwrap_or_default();
            format!("{}: {} {}", e.file_name().to_string_lossy(), j["sweep_case"]["status"], j["sweep_case"]["message"])
        }).collect();
        assert_eq!(code, Some(0), "{err} {statuses:?}");
        assert!(!sharded.join("summary.csv").exists(), "a shard leaves the summary to the collecting run");
        let now: std::collections::BTreeSet<String> = std::fs::read_dir(sharded.join("cases")).unwrap().flatten().map(|e| e.file_name().to_string_lossy().into_owned()).collect();
        let new: Vec<_> = now.difference(&seen).cloned().collect();
        assert!(!new.is_empty() && new.len() <= 2, "shard {k}: {new:?}");
        seen = now;
    }
    assert_eq!(seen.len(), 5);
    let (code, _, err) = cosim(&["sweep", f.to_str().unwrap(), "--output", sharded.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{err}");
    assert!(err.contains("0 run now, 5 done before"), "{err}");
    let plain = dir.path().join("plain");
    assert_eq!(cosim(&["sweep", f.to_str().unwrap(), "--output", plain.to_str().unwrap(), "--quiet"]).0, Some(0));
    let strip = |out: &Path| {
        let text = std::fs::read_to_string(out.join("summary.csv")).unwrap();
        let wall = text.lines().next().unwrap().split(',').position(|h| h == "wall_s").unwrap();
        text.lines().map(|l| l.split(',').enumerate().filter(|(k, _)| *k != wall).map(|(_, c)| c).collect::<Vec<_>>().join(",")).collect::<Vec<_>>()
    };
    assert_eq!(strip(&sharded), strip(&plain));
    for bad in ["3/3", "1", "a/2", "0/0"] {
        let (code, _, err) = cosim(&["sweep", f.to_str().unwrap(), "--shard", bad]);
        assert_eq!(code, Some(1), "{bad}: {err}");
    }
}

/// Bug: a case's content hash left out the files the system file references, so editing a
/// parameter set (`.ssv`) that a ParameterBinding reads reran nothing and kept the stale rows.
/// Now the hash covers them, and `--files` lists everything a case reads.
#[test]
fn a_changed_parameter_set_file_changes_the_case_hash() {
    let dir = tempfile::tempdir().unwrap();
    oscillator_fmu(dir.path(), "oscillator.fmu", |s| s);
    let ssv = |x0: f64| {
        format!(
            r#"<?xml version="1.0" encoding="UTF-8"?>
<ssv:ParameterSet version="1.0" name="p" xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues"><ssv:Parameters>
<ssv:Parameter name="x0"><ssv:Real value="{x0}"/></ssv:Parameter></ssv:Parameters></ssv:ParameterSet>
"#
        )
    };
    std::fs::write(dir.path().join("p.ssv"), ssv(1.0)).unwrap();
    let ssd = one_oscillator_ssd("osc", "oscillator.fmu", 1.0, 0.01, r#"<cosim:OpenInput variable="osc1.force" reason="free"/><cosim:OpenInput variable="osc1.port.velocity" reason="mode 0"/>"#)
        .replace(r#"type="application/x-fmu-sharedlibrary"/>"#, r#"type="application/x-fmu-sharedlibrary"><ssd:ParameterBindings><ssd:ParameterBinding source="p.ssv"/></ssd:ParameterBindings></ssd:Component>"#);
    std::fs::write(dir.path().join("osc.ssd"), ssd).unwrap();
    let f = write(dir.path(), "s.toml", "system = \"osc.ssd\"\n[factors]\n\"osc1.damping\" = [0.0, 0.1]\n");
    let before: Vec<String> = Sweep::load(&f).unwrap().cases.iter().map(|c| c.hash.clone()).collect();
    std::fs::write(dir.path().join("p.ssv"), ssv(2.0)).unwrap();
    let after: Vec<String> = Sweep::load(&f).unwrap().cases.iter().map(|c| c.hash.clone()).collect();
    assert!(before.iter().zip(&after).all(|(a, b)| a != b), "{before:?} {after:?}");
    // the files a case reads, for a runner that copies them to another machine
    let (code, out, err) = cosim(&["sweep", f.to_str().unwrap(), "--files"]);
    assert_eq!(code, Some(0), "{err}");
    let names: Vec<String> = out.lines().map(|l| Path::new(l).file_name().unwrap().to_string_lossy().into_owned()).collect();
    assert_eq!(names, ["s.toml", "osc.ssd", "p.ssv", "oscillator.fmu"]);
    assert!(out.lines().all(|l| Path::new(l).is_absolute() && Path::new(l).is_file()), "{out}");
}

/// Bug: a resumed sweep (or the collecting run after Dask) read the cases' run.json from disk
/// with serde_json's default float parser, which is not correctly rounded: 1.7231711524345886e-07
/// came back one ulp off, and summary.csv differed from the one the first run wrote from memory.
/// serde_json's `float_roundtrip` parses every number back to the f64 that was written.
#[test]
fn a_resumed_summary_reads_the_values_back_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    system(dir.path(), 1.0, 0.01);
    // amplitude = max |x| = x0, reached at t = 0: run.json holds x0 exactly
    let f = write(dir.path(), "r.toml", &format!("system = \"osc.ssd\"\n{FREE}\"osc1.stiffness\" = 9.8696\n[factors]\n\"osc1.x0\" = [1.7231711524345886e-07, 0.1]\n[criteria]\nonly = [\"amplitude\"]\n"));
    let out = dir.path().join("out");
    let (code, _, err) = cosim(&["sweep", f.to_str().unwrap(), "--output", out.to_str().unwrap(), "--quiet"]);
    assert_eq!(code, Some(0), "{err}");
    let first = summary(&out);
    assert_eq!(first[0]["amplitude value"], "0.00000017231711524345886");
    let (code, _, err) = cosim(&["sweep", f.to_str().unwrap(), "--output", out.to_str().unwrap(), "--quiet"]);
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(sweep_json(&out)["run_now"], 0);
    let again = summary(&out);
    for (a, b) in first.iter().zip(&again) {
        assert_eq!(a["amplitude value"], b["amplitude value"]);
        assert_eq!(a["amplitude margin"], b["amplitude margin"]);
    }
}

/// `--serve` (the Dask runner's worker process): case indices in, one JSON line out per case;
/// a recorded case is not run again, a bad index is answered, and the records are those of a
/// local sweep.
#[test]
fn serve_runs_the_cases_it_is_given_and_answers_each() {
    use std::io::Write;
    let dir = tempfile::tempdir().unwrap();
    system(dir.path(), 1.0, 0.01);
    let f = write(dir.path(), "s.toml", &format!("system = \"osc.ssd\"\n{FREE}\"osc1.stiffness\" = 9.8696\n[factors]\n\"osc1.x0\" = [0.5, 2.0, 1.5]\n[criteria]\nonly = [\"amplitude\"]\nlimits = {{ amplitude = 1 }}\n"));
    let out = dir.path().join("served");
    let mut child = Command::new(env!("CARGO_BIN_EXE_cosim"))
        .args(["sweep", f.to_str().unwrap(), "--output", out.to_str().unwrap(), "--serve", "--quiet"])
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    child.stdin.take().unwrap().write_all(b"2\n0\n2\n7\n").unwrap();
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(0));
    let replies: Vec<serde_json::Value> = String::from_utf8(o.stdout).unwrap().lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(replies.len(), 4);
    assert_eq!((replies[0]["case"].as_str(), replies[0]["code"].as_i64(), replies[0]["ran"].as_bool()), (Some("0003"), Some(0), Some(true)));
    assert_eq!((replies[1]["case"].as_str(), replies[1]["ran"].as_bool()), (Some("0001"), Some(true)));
    assert_eq!((replies[2]["case"].as_str(), replies[2]["ran"].as_bool()), (Some("0003"), Some(false)), "recorded: not run again");
    assert_eq!(replies[3]["code"], 1);
    assert!(replies[3]["message"].as_str().unwrap().contains("not a case index (0 to 2)"));
    assert!(!out.join("cases").join("0002").exists());
    // --list says which cases the folder holds done (the Dask client starts only the others)
    let (code, listed, err) = cosim(&["sweep", f.to_str().unwrap(), "--list", "--output", out.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{err}");
    let done: Vec<&str> = listed.lines().skip(1).map(|l| l.rsplit(',').next().unwrap()).collect();
    assert_eq!(done, ["true", "false", "true"], "{listed}");
    // the served records are those a local sweep writes: the collecting run runs only case 2
    let (code, _, err) = cosim(&["sweep", f.to_str().unwrap(), "--output", out.to_str().unwrap(), "--quiet"]);
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(sweep_json(&out)["run_now"], 1);
    let local = dir.path().join("local");
    let (code, _, err) = cosim(&["sweep", f.to_str().unwrap(), "--output", local.to_str().unwrap(), "--quiet"]);
    assert_eq!(code, Some(0), "{err}");
    let strip = |rows: Vec<std::collections::HashMap<String, String>>| rows.into_iter().map(|mut r| { r.remove("wall_s"); r }).collect::<Vec<_>>();
    assert_eq!(strip(summary(&out)), strip(summary(&local)));
}
