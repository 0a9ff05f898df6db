//! End-to-end tests through real FMUs (the oscillator cdylib packaged into temporary .fmu
//! archives), SSP system files and the `cosim` binary.

mod common;
use common::*;
use cosim::algorithm::*;
use cosim::import::{Fmu, ImportError};
use cosim::system::{LoadedSystem, SystemFile};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

struct Fixture {
    dir: tempfile::TempDir,
    ssd: PathBuf,
}

fn fixture_with(ssd_text: impl Fn(&str) -> String) -> Fixture {
    let dir = tempfile::tempdir().unwrap();
    oscillator_fmu(dir.path(), "oscillator.fmu", |s| s);
    let ssd = dir.path().join("system.ssd");
    std::fs::write(&ssd, ssd_text("oscillator.fmu")).unwrap();
    Fixture { dir, ssd }
}

fn fixture() -> Fixture {
    fixture_with(|f| two_oscillator_ssd(f, &[], &[]))
}

fn cosim(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_cosim")).args(args).output().unwrap();
    (out.status.success(), String::from_utf8_lossy(&out.stdout).into_owned(), String::from_utf8_lossy(&out.stderr).into_owned())
}

/// Through the FMU the master computes bit-for-bit what it computes in-process (same model
/// code, same calls): the import layer adds nothing and loses nothing.
#[test]
fn fmu_run_equals_in_process_run() {
    let fx = fixture();
    let sys = LoadedSystem::load(SystemFile::load(&fx.ssd).unwrap(), &[], true, true).unwrap();
    // only the two inputs unused in their modes are reported
    assert_eq!(sys.warnings.len(), 2, "{:?}", sys.warnings);
    let values = sys.values.clone();
    let links = sys.links.clone();
    let mut sys = sys;
    let slaves: Vec<Box<dyn Slave>> = std::mem::take(&mut sys.instances).into_iter().map(|i| Box::new(i) as Box<dyn Slave>).collect();
    let mut c = Coupling { slaves, links: links.clone(), parameter_links: vec![] };
    c.initialize(0.0, Some(2.0), &values).unwrap();
    let cfg = RunConfig { scheme: Scheme::GaussSeidel { order: vec![] }, extrapolation: 1, start: 0.0, stop: 2.0, step: 0.01 };
    let mut fmu_x = Vec::new();
    let (_, r) = c.run(&cfg, &mut |_, s| {
        let mut v = [0.0, 0.0];
        s[1].get_real(&[oscillator::fmu::vr::X, oscillator::fmu::vr::V], &mut v).map_err(|e| e.to_string())?;
        fmu_x.push(v);
        Ok(())
    });
    r.unwrap();

    let slaves: Vec<Box<dyn Slave>> = vec![Box::new(InProc::new("osc1", true)), Box::new(InProc::new("osc2", true))];
    let mut c2 = Coupling { slaves, links: system_links(), parameter_links: vec![] };
    c2.initialize(0.0, Some(2.0), &system_values()).unwrap();
    let mut ip_x = Vec::new();
    let (_, r) = c2.run(&cfg, &mut |_, s| {
        let mut v = [0.0, 0.0];
        s[1].get_real(&[oscillator::fmu::vr::X, oscillator::fmu::vr::V], &mut v).map_err(|e| e.to_string())?;
        ip_x.push(v);
        Ok(())
    });
    r.unwrap();
    assert_eq!(fmu_x.len(), 201);
    assert_eq!(fmu_x, ip_x);
}

/// The iterated scheme works through real FMU state save/restore and reaches the in-process
/// result exactly.
#[test]
fn iterated_scheme_through_fmu_state() {
    let fx = fixture();
    let out = fx.dir.path().join("it");
    let (ok, _, err) = cosim(&["run", fx.ssd.to_str().unwrap(), "--output", out.to_str().unwrap(), "--scheme", "iterated", "--extrapolation", "1", "--tolerance", "1e-12", "--quiet"]);
    assert!(ok, "{err}");
    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    assert_eq!(json["statistics"]["steps_not_converged"], 0);
    assert!(json["statistics"]["iterations_mean"].as_f64().unwrap() >= 2.0);
    let (headers, cols) = cosim::output::read_csv(&out.join("results.csv")).unwrap();
    let ix = headers.iter().position(|h| h == "osc1.x").unwrap();
    let t_last = *cols[0].last().unwrap();
    let (e1, _) = exact(t_last);
    // iterated p = 1 is second order; at h = 0.01 over 2 s its error is ~1e-5 (see schemes.rs)
    assert!((cols[ix].last().unwrap() - e1).abs() < 1e-4);
}

#[test]
fn cli_run_writes_results_and_run_record() {
    let fx = fixture();
    let out = fx.dir.path().join("out");
    let (ok, _, err) = cosim(&["run", fx.ssd.to_str().unwrap(), "--output", out.to_str().unwrap(), "--quiet", "--every", "10"]);
    assert!(ok, "{err}");
    let (headers, cols) = cosim::output::read_csv(&out.join("results.csv")).unwrap();
    assert_eq!(headers[0], "time");
    assert!(headers.contains(&"osc1.x".to_string()) && headers.contains(&"osc2.port.force".to_string()));
    // 200 steps, every 10th point plus t = 0: 21 rows, last at t = 2 exactly
    assert_eq!(cols[0].len(), 21);
    assert_eq!(*cols[0].last().unwrap(), 2.0);
    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    assert_eq!(json["status"], "ok");
    assert_eq!(json["statistics"]["slaves"][0]["do_step_calls"], 200);
    assert_eq!(json["scheme"], "gauss-seidel");
    assert_eq!(json["consistency_checks"][0]["ok"], true);
    assert!(json["power_bonds"][0]["residual"].is_number());

    // --vars selection
    let out2 = fx.dir.path().join("out2");
    let (ok, _, err) = cosim(&["run", fx.ssd.to_str().unwrap(), "--output", out2.to_str().unwrap(), "--quiet", "--vars", "osc2.*,*.v"]);
    assert!(ok, "{err}");
    let (headers, _) = cosim::output::read_csv(&out2.join("results.csv")).unwrap();
    assert!(headers.iter().skip(1).all(|h| h.starts_with("osc2.") || h.ends_with(".v")), "{headers:?}");
    assert!(headers.contains(&"osc1.v".to_string()));

    // plot: no riser/tensioner variables → generic all.png
    let (ok, stdout, err) = cosim(&["plot", out.to_str().unwrap()]);
    assert!(ok, "{err}");
    assert!(stdout.contains("all.png") && out.join("all.png").is_file());
}

/// The power-bond residual Σ h·(F·v_in − F_in·v) of Gauss–Seidel with zero-order hold is
/// h·Σ h·F_n+1·(v_n − v_n+1) ≈ h·∫F·v̇ dt/… : first order in h, so halving h halves it
/// (ratio 2 within ±20 % for the pre-asymptotic part).
#[test]
fn power_bond_residual_is_first_order() {
    let fx = fixture();
    let mut res = Vec::new();
    for h in ["0.01", "0.005"] {
        let out = fx.dir.path().join(format!("b{h}"));
        let (ok, _, err) = cosim(&["run", fx.ssd.to_str().unwrap(), "--output", out.to_str().unwrap(), "--quiet", "--step", h, "--vars", "osc1.x"]);
        assert!(ok, "{err}");
        let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
        res.push(json["power_bonds"][0]["residual"].as_f64().unwrap());
    }
    let ratio = res[0] / res[1];
    assert!((ratio - 2.0).abs() < 0.4, "residuals {res:?}");
}

/// A failing doStep keeps the results so far and names the instance, the call and the time.
#[test]
fn failure_mid_run_keeps_partial_results() {
    let fx = fixture();
    let out = fx.dir.path().join("fail");
    let (ok, _, err) = cosim(&["run", fx.ssd.to_str().unwrap(), "--output", out.to_str().unwrap(), "--quiet", "--set", "osc2.fail_time=0.5"]);
    assert!(!ok);
    assert!(err.contains("osc2") && err.contains("fmi2DoStep") && err.contains("t = 0.5"), "{err}");
    let (_, cols) = cosim::output::read_csv(&out.join("results.csv")).unwrap();
    // points 0, 0.01, …, 0.5 were completed: 51 rows
    assert_eq!(cols[0].len(), 51);
    assert!((cols[0].last().unwrap() - 0.5).abs() < 1e-12);
    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    assert_eq!(json["status"], "failed");
    assert_eq!(json["failed_at_time"], 0.5);
}

/// A calculated parameter linked to a parameter (`<cosim:ParameterLink>`) is resolved in
/// initialization mode: the target takes the source's value, not the one its parameter set
/// gives it (which is what tools without the annotation use), and follows a `--set` of what the
/// source is computed from.
#[test]
fn parameter_link_is_resolved_in_initialization() {
    let fx = fixture_with(|f| with_master(&two_oscillator_ssd(f, &[], &[]), &parameter_link("osc1.x_start", "osc2.x0")));
    let out = fx.dir.path().join("pl");
    let (ok, _, err) = cosim(&["run", fx.ssd.to_str().unwrap(), "--output", out.to_str().unwrap(), "--quiet", "--set", "osc1.x0=1.25", "--stop", "0.01"]);
    assert!(ok, "{err}");
    assert!(!err.contains("goes into a parameter"), "{err}");
    let (headers, cols) = cosim::output::read_csv(&out.join("results.csv")).unwrap();
    let ix = headers.iter().position(|h| h == "osc2.x").unwrap();
    assert_ne!(X20, 1.25);
    assert_eq!(cols[ix][0], 1.25);
}

/// Issue 8: a parameter link written as an ssd:Connection (libcosim refuses it, OMSimulator and
/// ecos set the parameter at every step) still resolves, with a warning naming the annotation
/// that replaces it.
#[test]
fn a_connection_into_a_parameter_is_resolved_with_a_warning() {
    let fx = fixture_with(|f| two_oscillator_ssd(f, &[connection("osc1.x_start", "osc2.x0")], &[]));
    let out = fx.dir.path().join("pc");
    let (ok, _, err) = cosim(&["run", fx.ssd.to_str().unwrap(), "--output", out.to_str().unwrap(), "--quiet", "--set", "osc1.x0=1.25", "--stop", "0.01"]);
    assert!(ok, "{err}");
    assert!(err.contains("osc1.x_start → osc2.x0 goes into a parameter") && err.contains(r#"<cosim:ParameterLink from="osc1.x_start" to="osc2.x0"/>"#), "{err}");
    let (headers, cols) = cosim::output::read_csv(&out.join("results.csv")).unwrap();
    assert_eq!(cols[headers.iter().position(|h| h == "osc2.x").unwrap()][0], 1.25);
}

/// A `<cosim:ParameterLink>` is checked like a connection: known variables, a (calculated)
/// parameter into a parameter, one link per target.
#[test]
fn a_bad_parameter_link_is_an_error() {
    for (link, needle) in [
        (parameter_link("osc1.x_start", "osc2.nothing"), "has no variable 'nothing'"),
        (parameter_link("osc1.v", "osc2.x0"), "a parameter link starts at a calculated parameter or a parameter"),
        (parameter_link("osc1.x_start", "osc2.force"), "a parameter link ends at a parameter"),
        (parameter_link("osc1x_start", "osc2.x0"), "must be named instance.variable"),
        (format!("{}{}", parameter_link("osc1.x_start", "osc2.x0"), parameter_link("osc1.x0", "osc2.x0")), "a parameter takes at most one link"),
    ] {
        let fx = fixture_with(|f| with_master(&two_oscillator_ssd(f, &[], &[]), &link));
        let (ok, _, err) = cosim(&["check", fx.ssd.to_str().unwrap()]);
        assert!(!ok, "{link} accepted");
        assert!(err.contains(needle), "{link}: {err}");
    }
}

#[test]
fn unconnected_input_is_a_warning() {
    let fx = fixture_with(|f| two_oscillator_ssd(f, &[], &[]));
    let (ok, stdout, _) = cosim(&["check", fx.ssd.to_str().unwrap()]);
    assert!(ok);
    // osc1.port.velocity and osc2.force are unused inputs in their modes
    assert!(stdout.contains("input 'osc1.port.velocity' is not connected"), "{stdout}");
}

#[test]
fn ssp_archive_runs() {
    let fx = fixture();
    let ssp = fx.dir.path().join("system.ssp");
    let f = std::fs::File::create(&ssp).unwrap();
    let mut z = zip::ZipWriter::new(f);
    let opts = zip::write::SimpleFileOptions::default();
    z.start_file("SystemStructure.ssd", opts).unwrap();
    z.write_all(two_oscillator_ssd("resources/oscillator.fmu", &[], &[]).as_bytes()).unwrap();
    z.start_file("resources/oscillator.fmu", opts).unwrap();
    z.write_all(&std::fs::read(fx.dir.path().join("oscillator.fmu")).unwrap()).unwrap();
    z.finish().unwrap();
    let out = fx.dir.path().join("ssp-out");
    let (ok, _, err) = cosim(&["run", ssp.to_str().unwrap(), "--output", out.to_str().unwrap(), "--quiet", "--stop", "0.1"]);
    assert!(ok, "{err}");
}

#[test]
fn info_lists_variables_and_capabilities() {
    let fx = fixture();
    let (ok, stdout, err) = cosim(&["info", fx.dir.path().join("oscillator.fmu").to_str().unwrap()]);
    assert!(ok, "{err}");
    assert!(stdout.contains("port.force") && stdout.contains("canGetAndSetFMUstate=true") && stdout.contains("Default experiment"), "{stdout}");
    let (ok, stdout, err) = cosim(&["check", fx.dir.path().join("oscillator.fmu").to_str().unwrap()]);
    assert!(ok && stdout.contains("OK"), "{stdout}{err}");
}

// ---------------------------------------------------------------------------------------
// Bad inputs: one clear error naming the file / variable / fix
// ---------------------------------------------------------------------------------------

fn check_fails(ssd: &Path, needles: &[&str]) {
    let (ok, stdout, err) = cosim(&["check", ssd.to_str().unwrap()]);
    assert!(!ok, "check succeeded: {stdout}");
    for n in needles {
        assert!(err.contains(n), "error lacks '{n}': {err}");
    }
    assert_eq!(err.trim().lines().count(), 1, "one sentence expected: {err}");
}

#[test]
fn corrupt_zip_is_rejected() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("broken.fmu");
    std::fs::write(&p, b"PK\x03\x04 this is not a zip").unwrap();
    let e = Fmu::load(&p).err().unwrap();
    assert!(matches!(e, ImportError::CorruptArchive { .. }));
    assert!(e.to_string().contains("broken.fmu") && e.to_string().contains("re-export"), "{e}");
}

#[test]
fn escaping_entry_is_rejected() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("evil.fmu");
    let mut z = zip::ZipWriter::new(std::fs::File::create(&p).unwrap());
    z.start_file("../../escape.txt", zip::write::SimpleFileOptions::default()).unwrap();
    z.write_all(b"x").unwrap();
    z.finish().unwrap();
    let e = Fmu::load(&p).err().unwrap();
    assert!(matches!(e, ImportError::UnsafeEntry { .. }), "{e}");
    assert!(e.to_string().contains("../../escape.txt"));
    assert!(!dir.path().parent().unwrap().join("escape.txt").exists());
}

#[test]
fn wrong_fmi_version_is_rejected() {
    let dir = tempfile::tempdir().unwrap();
    let p = oscillator_fmu(dir.path(), "v3.fmu", |s| s.replacen("fmiVersion=\"2.0\"", "fmiVersion=\"3.0\"", 1));
    let e = Fmu::load(&p).err().unwrap();
    assert!(matches!(e, ImportError::WrongVersion { .. }), "{e}");
    assert!(e.to_string().contains("v3.fmu") && e.to_string().contains("3.0"));
}

#[test]
fn missing_binary_is_rejected() {
    let dir = tempfile::tempdir().unwrap();
    let p = oscillator_fmu(dir.path(), "nobin.fmu", |s| s.replace("modelIdentifier=\"oscillator\"", "modelIdentifier=\"other\""));
    let e = Fmu::load(&p).err().unwrap();
    assert!(matches!(e, ImportError::MissingBinary { .. }), "{e}");
    assert!(e.to_string().contains("binaries/linux64/other.so"), "{e}");
}

#[test]
fn wrong_guid_is_rejected_with_the_fmus_message() {
    let dir = tempfile::tempdir().unwrap();
    let p = oscillator_fmu(dir.path(), "osc.fmu", |s| s);
    let fmu = Fmu::load(&p).unwrap();
    let e = fmu.instantiate_with_guid("x", true, false, Some("{not-the-guid}")).err().unwrap();
    assert!(matches!(e, ImportError::Instantiate { .. }));
    let m = e.to_string();
    assert!(m.contains("osc.fmu") && m.contains("GUID"), "{m}");
}

#[test]
fn unknown_variable_is_rejected() {
    let fx = fixture_with(|f| two_oscillator_ssd(f, &[connection("osc1.nonexistent", "osc2.force")], &[]));
    check_fails(&fx.ssd, &["system.ssd", "osc1", "nonexistent", "cosim info"]);
}

#[test]
fn type_mismatch_is_rejected() {
    let fx = fixture_with(|f| two_oscillator_ssd(f, &[], &[param("mode", "Real", "1.0")]));
    check_fails(&fx.ssd, &["system.ssd", "osc1.mode", "Integer"]);
}

#[test]
fn unit_mismatch_is_rejected() {
    // x [m] → force [N]
    let fx = fixture_with(|f| two_oscillator_ssd(f, &[connection("osc1.x", "osc2.force")], &[]));
    check_fails(&fx.ssd, &["system.ssd", "unit mismatch", "osc1.x", "osc2.force", "'m'", "'N'"]);
}

#[test]
fn input_fed_twice_is_rejected() {
    // a velocity output (same type and unit) isolates the "fed twice" check
    let fx = fixture_with(|f| two_oscillator_ssd(f, &[connection("osc2.v", "osc2.port.velocity")], &[]));
    check_fails(&fx.ssd, &["system.ssd", "osc2.port.velocity", "fed twice", "osc1.v", "osc2.v"]);
}

#[test]
fn bad_set_override_is_rejected() {
    let fx = fixture();
    let (ok, _, err) = cosim(&["check", fx.ssd.to_str().unwrap(), "--set", "osc1.mass=heavy"]);
    assert!(!ok && err.contains("osc1.mass") && err.contains("heavy"), "{err}");
}

#[test]
fn consistency_check_failure_names_the_fix() {
    let fx = fixture_with(|f| two_oscillator_ssd(f, &[], &[]).replace(r#"b="osc1.x0""#, r#"b="osc2.x0""#));
    let out = fx.dir.path().join("cc");
    let (ok, _, err) = cosim(&["run", fx.ssd.to_str().unwrap(), "--output", out.to_str().unwrap(), "--quiet"]);
    assert!(!ok);
    assert!(err.contains("osc1.x_start") && err.contains("osc2.x0") && err.contains("set osc1.x0"), "{err}");
}

/// The figures come from the system's plot description (copied into run.json by `run`), so the
/// master knows no model's variables; without one, `plot` draws every column in all.png.
#[test]
fn plot_follows_the_systems_plot_description() {
    let fx = fixture_with(|f| {
        two_oscillator_ssd(f, &[], &[]).replace(
            "</cosim:Master>",
            r#"<cosim:Plots><cosim:Marker variable="osc1.x" label="x above 0.5"/>
                 <cosim:Figure file="positions.png"><cosim:Panel title="Positions" unit="m">
                   <cosim:Series variable="osc1.x" label="x1"/><cosim:Series variable="osc2.x" label="x2" scale="100" offset="-1"/>
                 </cosim:Panel><cosim:Panel title="absent"><cosim:Series variable="osc9.nothing"/></cosim:Panel></cosim:Figure>
               </cosim:Plots></cosim:Master>"#,
        )
    });
    let out = fx.dir.path().join("o");
    let (ok, _, err) = cosim(&["run", fx.ssd.to_str().unwrap(), "--output", out.to_str().unwrap(), "--quiet"]);
    assert!(ok, "{err}");
    let rj: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    assert_eq!(rj["plots"]["figures"][0]["panels"][0]["series"][1]["scale"], 100.0);
    let (ok, stdout, err) = cosim(&["plot", out.to_str().unwrap()]);
    assert!(ok, "{err}");
    assert!(out.join("positions.png").is_file() && stdout.contains("positions.png"), "{stdout}");
    assert!(!out.join("all.png").exists());
    // without a description: every column
    let fx2 = fixture();
    let out2 = fx2.dir.path().join("o");
    assert!(cosim(&["run", fx2.ssd.to_str().unwrap(), "--output", out2.to_str().unwrap(), "--quiet"]).0);
    let (ok, stdout, _) = cosim(&["plot", out2.to_str().unwrap()]);
    assert!(ok && stdout.contains("all.png"), "{stdout}");
}

/// `cosim check` is `run` without the stepping (it used to say OK for systems that `run` then
/// rejected: a parameter the FMU refuses at initialization, a broken consistency check, bad
/// settings): for each defect both refuse, with the same message.
#[test]
fn check_refuses_what_run_refuses() {
    let fx = fixture();
    let broken_check = fixture_with(|f| two_oscillator_ssd(f, &[], &[]).replace(r#"b="osc1.x0""#, r#"b="osc2.x0""#));
    let ssd = fx.ssd.to_str().unwrap().to_string();
    let cases: Vec<(&str, Vec<String>)> = vec![
        ("parameter refused at initialization", vec![ssd.clone(), "--set".into(), "osc1.mass=-1".into()]),
        ("broken consistency", vec![broken_check.ssd.to_str().unwrap().into()]),
        ("zero step", vec![ssd.clone(), "--step".into(), "0".into()]),
        ("negative step", vec![ssd.clone(), "--step".into(), "-0.001".into()]),
        ("extrapolation order", vec![ssd.clone(), "--extrapolation".into(), "3".into()]),
        ("unknown order", vec![ssd.clone(), "--order".into(), "ghost".into()]),
        ("tolerance", vec![ssd.clone(), "--scheme".into(), "iterated".into(), "--tolerance".into(), "-1".into()]),
        ("iterations", vec![ssd.clone(), "--scheme".into(), "iterated".into(), "--max-iterations".into(), "0".into()]),
        ("stop before start", vec![ssd.clone(), "--stop".into(), "-8".into()]),
        ("every", vec![ssd.clone(), "--every".into(), "0".into()]),
        ("no variable", vec![ssd.clone(), "--vars".into(), "nothing.*".into()]),
    ];
    for (what, args) in cases {
        let mut run_args: Vec<&str> = vec!["run"];
        run_args.extend(args.iter().map(String::as_str));
        let out = fx.dir.path().join("never");
        run_args.extend(["--quiet", "--output", out.to_str().unwrap()]);
        let (run_ok, _, run_err) = cosim(&run_args);
        let mut check_args: Vec<&str> = vec!["check"];
        check_args.extend(args.iter().map(String::as_str));
        let (check_ok, stdout, check_err) = cosim(&check_args);
        assert!(!run_ok, "{what}: run accepted it");
        assert!(!check_ok, "{what}: check said OK: {stdout}");
        let last = |e: &str| e.trim().lines().last().unwrap_or("").to_string();
        assert_eq!(last(&check_err), last(&run_err), "{what}");
        assert!(!out.exists(), "{what}: a refused run wrote its output folder");
    }
    // and a good system is OK for both
    let (ok, stdout, err) = cosim(&["check", &ssd]);
    assert!(ok && stdout.contains("OK") && stdout.contains("initialized"), "{stdout} {err}");
}

/// The execution layer is the CLI's: a program that runs a system through
/// `cosim::execution` gets the CLI's results byte for byte.
#[test]
fn library_run_equals_cli_run() {
    use cosim::execution::{Execution, RunOptions};
    let fx = fixture();
    let lib_out = fx.dir.path().join("lib");
    let opts = RunOptions { output: Some(lib_out.clone()), quiet: true, ..RunOptions::default() };
    let report = Execution::load(&fx.ssd, opts).unwrap().initialize().unwrap().run(&mut |_| {}).unwrap();
    assert_eq!(report.stats.steps, report.settings.n_steps);
    let cli_out = fx.dir.path().join("cli");
    let (ok, _, err) = cosim(&["run", fx.ssd.to_str().unwrap(), "--output", cli_out.to_str().unwrap(), "--quiet"]);
    assert!(ok, "{err}");
    assert_eq!(std::fs::read(lib_out.join("results.csv")).unwrap(), std::fs::read(cli_out.join("results.csv")).unwrap());
}

/// Issue "runs an engineer can leave unattended": a diverged run was reported as a success.
/// The monitors: a bound declared in the system file, and the power-bond residual.
#[test]
fn diverged_run_is_reported_unstable_not_ok() {
    // a bound the start state already violates (osc1 starts at x = 1)
    let fx = fixture_with(|f| two_oscillator_ssd(f, &[], &[]).replace("</cosim:Master>", r#"<cosim:Bound variable="osc1.x" min="-0.5" max="0.5"/></cosim:Master>"#));
    let out = fx.dir.path().join("o");
    let r = Command::new(env!("CARGO_BIN_EXE_cosim")).args(["run", fx.ssd.to_str().unwrap(), "--output", out.to_str().unwrap(), "--quiet"]).output().unwrap();
    let err = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(2), "{err}");
    assert!(err.contains("unstable run") && err.contains("osc1.x"), "{err}");
    let rj: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    assert_eq!(rj["status"], "unstable");
    assert_eq!(rj["monitors"][0]["monitor"], "bound");
    assert_eq!(rj["monitors"][0]["time"], 0.0);
    assert!(out.join("results.csv").is_file(), "results are kept");
    // --allow-unstable: exit 0, run.json still says so
    let r = Command::new(env!("CARGO_BIN_EXE_cosim")).args(["run", fx.ssd.to_str().unwrap(), "--output", out.to_str().unwrap(), "--quiet", "--allow-unstable"]).output().unwrap();
    assert_eq!(r.status.code(), Some(0));
    let rj: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    assert_eq!(rj["status"], "unstable");
    // the sound run: no monitor trips
    let fx = fixture();
    let (ok, _, err) = cosim(&["run", fx.ssd.to_str().unwrap(), "--output", out.to_str().unwrap(), "--quiet"]);
    assert!(ok, "{err}");
    let rj: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    assert_eq!(rj["status"], "ok");
}

/// The large-step runs of the issue on the shipped scenario (needs `cargo xtask fmu`, which
/// `cargo xtask test` runs first): waves-2m at 50 ms and at 1 s diverges, and the power-bond
/// monitor says so; at the shipped 1 ms it does not.
#[test]
fn large_step_waves_2m_is_unstable() {
    let root = workspace_root();
    if !root.join("target/fmu/riser_platform.fmu").is_file() || !root.join("target/fmu/dat_tensioner.fmu").is_file() {
        eprintln!("the FMUs are not built (cargo xtask fmu): skipped");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let ssd = root.join("examples/waves-2m.ssd");
    for (step, stop, unstable) in [("0.05", "80", true), ("1", "80", true), ("0.001", "10", false)] {
        let out = dir.path().join(step);
        let r = Command::new(env!("CARGO_BIN_EXE_cosim"))
            .args(["run", ssd.to_str().unwrap(), "--step", step, "--stop", stop, "--vars", "riser.winch.*", "--output", out.to_str().unwrap(), "--quiet"])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&r.stderr);
        let rj: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
        if unstable {
            assert_eq!(r.status.code(), Some(2), "step {step}: {err}");
            assert_eq!(rj["status"], "unstable", "step {step}");
            assert!(rj["monitors"].as_array().unwrap().iter().any(|m| m["monitor"] == "power-bond"), "step {step}: {}", rj["monitors"]);
        } else {
            assert_eq!(r.status.code(), Some(0), "step {step}: {err}");
            assert_eq!(rj["status"], "ok");
        }
    }
}

/// Issue "runs an engineer can leave unattended": `--set` on a parameter-linked variable was
/// silently ignored (the link overwrote it) and listed as applied. Now it is an error that
/// names the link, and so is `--set` on a connected input.
#[test]
fn set_on_a_linked_target_is_an_error_not_ignored() {
    let fx = fixture_with(|f| with_master(&two_oscillator_ssd(f, &[], &[]), &parameter_link("osc1.x_start", "osc2.x0")));
    for (set, needle) in [("osc2.x0=3", "parameter link from osc1.x_start"), ("osc2.port.velocity=1", "connection from osc1.v")] {
        for cmd in ["run", "check"] {
            let (ok, _, err) = cosim(&[cmd, fx.ssd.to_str().unwrap(), "--set", set, "--output", fx.dir.path().join("o").to_str().unwrap()]);
            assert!(!ok, "{cmd} --set {set} accepted");
            assert!(err.contains(needle) && err.contains("ignored"), "{cmd} --set {set}: {err}");
        }
    }
}

/// Inputs left open on purpose are declared (<cosim:OpenInput>) and reported once, in run.json,
/// instead of a warning on every run; a declared input that is connected is an error; the
/// warning for an undeclared one shows the start value of any type.
#[test]
fn open_inputs_are_declared_not_warned() {
    // osc1.force and osc2.port.velocity are connected; the oscillator has no other input, so
    // cut the force connection to leave one open
    let open = |decl: &'static str| {
        move |f: &str| {
            two_oscillator_ssd(f, &[], &[])
                .replace(r#"<ssd:Connection startElement="osc2" startConnector="port.force" endElement="osc1" endConnector="force"/>"#, "")
                .replace(r#"<cosim:PowerBond name="spring" forceOutput="osc2.port.force" forceInput="osc1.force" velocityOutput="osc1.v" velocityInput="osc2.port.velocity"/>"#, "")
                // each oscillator has both inputs; the unused one of each mode is open anyway
                .replace("</cosim:Master>", &format!(r#"<cosim:OpenInput variable="osc1.port.velocity"/><cosim:OpenInput variable="osc2.force"/>{decl}</cosim:Master>"#))
        }
    };
    let fx = fixture_with(open(""));
    let out = fx.dir.path().join("o");
    let (ok, _, err) = cosim(&["run", fx.ssd.to_str().unwrap(), "--output", out.to_str().unwrap(), "--quiet"]);
    assert!(ok, "{err}");
    assert!(err.contains("input 'osc1.force' is not connected; it keeps its start value 0"), "{err}");
    let fx = fixture_with(open(r#"<cosim:OpenInput variable="osc1.force" reason="driven by nothing in this test"/>"#));
    let (ok, _, err) = cosim(&["run", fx.ssd.to_str().unwrap(), "--output", out.to_str().unwrap(), "--quiet"]);
    assert!(ok, "{err}");
    assert!(!err.contains("warning"), "{err}");
    let rj: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    let declared: Vec<_> = rj["open_inputs"].as_array().unwrap().iter().map(|o| (o["input"].as_str().unwrap().to_string(), o["reason"].as_str().unwrap().to_string())).collect();
    assert!(declared.contains(&("osc1.force".to_string(), "driven by nothing in this test".to_string())), "{declared:?}");
    let fx = fixture_with(open(r#"<cosim:OpenInput variable="osc2.port.velocity"/>"#));
    let (ok, _, err) = cosim(&["check", fx.ssd.to_str().unwrap()]);
    assert!(!ok && err.contains("the input is connected"), "{err}");
}

/// A shipped example prints no warning (`cosim check` on each; needs `cargo xtask fmu`).
#[test]
fn shipped_examples_print_no_warning() {
    let root = workspace_root();
    if !root.join("target/fmu/riser_platform.fmu").is_file() {
        eprintln!("the FMUs are not built (cargo xtask fmu): skipped");
        return;
    }
    let mut files: Vec<_> = std::fs::read_dir(root.join("examples")).unwrap().flatten().map(|e| e.path()).collect();
    files.extend(std::fs::read_dir(root.join("examples/study")).unwrap().flatten().map(|e| e.path()));
    let mut checked = 0;
    for f in files.iter().filter(|p| p.extension().is_some_and(|e| e == "ssd")) {
        // the oscillator benchmark needs the benchmark's own FMU (cargo xtask bench)
        if f.file_name().unwrap() == "bench-oscillators.ssd" {
            continue;
        }
        // the Reference-FMU benchmark needs the Reference FMUs, which a user builds (docs/benchmarks.md)
        if f.file_name().unwrap() == "bench-reference-fmus.ssd" && !root.join("target/reference-fmus/Feedthrough.fmu").is_file() {
            eprintln!("{}: the Reference FMUs are not in target/reference-fmus: skipped", f.display());
            continue;
        }
        let (ok, stdout, err) = cosim(&["check", f.to_str().unwrap(), "--stop", "1"]);
        assert!(ok, "{}: {err}", f.display());
        assert!(!stdout.contains("warning") && !err.contains("warning"), "{}: {stdout}{err}", f.display());
        checked += 1;
    }
    assert!(checked >= 9, "only {checked} examples");
}

/// Issue "runs an engineer can leave unattended": `--acceleration iqn-ils`, which the README
/// advertised, failed on every scenario within the first steps. It is withdrawn from the CLI and
/// the system file, with a message that says what to use.
#[test]
fn iqn_ils_is_withdrawn_with_a_message() {
    let fx = fixture();
    let (ok, _, err) = cosim(&["run", fx.ssd.to_str().unwrap(), "--scheme", "iterated", "--acceleration", "iqn-ils"]);
    assert!(!ok && err.contains("invalid value 'iqn-ils'"), "{err}");
    let fx = fixture_with(|f| two_oscillator_ssd(f, &[], &[]).replace(r#"scheme="gauss-seidel""#, r#"scheme="iterated" acceleration="iqn-ils""#));
    let (ok, _, err) = cosim(&["check", fx.ssd.to_str().unwrap()]);
    assert!(!ok && err.contains("withdrawn") && err.contains("aitken"), "{err}");
}

/// Several `<cosim:Plots>` add up (the mud scenario adds its figure to the riser figures): their
/// figures in document order, one marker each; two defining the same figure file are refused.
#[test]
fn several_plot_descriptions_add_up_and_may_not_clash() {
    let plots = |file: &str, var: &str| {
        format!(
            r#"<cosim:Plots><cosim:Marker variable="osc1.x" label="m"/><cosim:Figure file="{file}"><cosim:Panel title="p" unit="m"><cosim:Series variable="{var}" label="s"/></cosim:Panel></cosim:Figure></cosim:Plots>"#
        )
    };
    let two = format!("{}{}</cosim:Master>", plots("a.png", "osc1.x"), plots("b.png", "osc2.x"));
    let fx = fixture_with(|f| two_oscillator_ssd(f, &[], &[]).replace("</cosim:Master>", &two));
    let out = fx.dir.path().join("o");
    let (ok, _, err) = cosim(&["run", fx.ssd.to_str().unwrap(), "--output", out.to_str().unwrap(), "--quiet"]);
    assert!(ok, "{err}");
    let rj: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    let files: Vec<&str> = rj["plots"]["figures"].as_array().unwrap().iter().map(|f| f["file"].as_str().unwrap()).collect();
    assert_eq!(files, ["a.png", "b.png"]);
    assert_eq!(rj["plots"]["markers"].as_array().unwrap().len(), 1);
    let clash = format!("{}{}</cosim:Master>", plots("a.png", "osc1.x"), plots("a.png", "osc2.x"));
    let fx = fixture_with(|f| two_oscillator_ssd(f, &[], &[]).replace("</cosim:Master>", &clash));
    let (ok, _, err) = cosim(&["check", fx.ssd.to_str().unwrap()]);
    assert!(!ok && err.contains("two <cosim:Plots> define the figure 'a.png'"), "{err}");
}

/// Parallel Jacobi (issue "the master as a library", deliverable 4): the instances step at the
/// same time, each on a thread of its own, and the results are bit-identical to sequential
/// Jacobi (each instance computes the same step from the same inputs); run.json names the
/// scheme and counts every instance's steps.
#[test]
fn parallel_jacobi_equals_sequential_jacobi_bit_for_bit() {
    let fx = fixture();
    let mut csv = Vec::new();
    for scheme in ["jacobi", "jacobi-parallel"] {
        let out = fx.dir.path().join(scheme);
        let (ok, _, err) = cosim(&["run", fx.ssd.to_str().unwrap(), "--scheme", scheme, "--output", out.to_str().unwrap(), "--quiet"]);
        assert!(ok, "{scheme}: {err}");
        let rj: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
        assert_eq!(rj["scheme"], scheme);
        let steps = rj["statistics"]["steps"].as_u64().unwrap();
        for s in rj["statistics"]["slaves"].as_array().unwrap() {
            assert_eq!(s["do_step_calls"].as_u64(), Some(steps), "{scheme}: {s}");
        }
        csv.push(std::fs::read(out.join("results.csv")).unwrap());
    }
    assert!(csv[0] == csv[1], "parallel Jacobi differs from sequential Jacobi");
}

/// `--format parquet` writes results.parquet with the CSV's numbers exactly (read back
/// through `read_results`), run.json names it, `cosim plot` draws from it, and a complete run in
/// one format replaces the other format's file of an earlier run in the same folder.
#[test]
fn parquet_results_equal_the_csv_and_replace_an_earlier_csv() {
    let fx = fixture();
    let out = fx.dir.path().join("o");
    let (ok, _, err) = cosim(&["run", fx.ssd.to_str().unwrap(), "--output", out.to_str().unwrap(), "--quiet"]);
    assert!(ok, "{err}");
    let (h_csv, c_csv) = cosim::output::read_results(&out.join("results.csv")).unwrap();
    let (ok, _, err) = cosim(&["run", fx.ssd.to_str().unwrap(), "--format", "parquet", "--output", out.to_str().unwrap(), "--quiet"]);
    assert!(ok, "{err}");
    assert!(!out.join("results.csv").exists(), "the earlier run's CSV belongs to replaced results");
    let (h_pq, c_pq) = cosim::output::read_results(&out.join("results.parquet")).unwrap();
    assert_eq!(h_csv, h_pq);
    for (a, b) in c_csv.iter().zip(&c_pq) {
        assert_eq!(a.len(), b.len());
        // equal as numbers (the CSV writes -0.0 as "0"; every other value round-trips exactly)
        assert!(a.iter().zip(b).all(|(x, y)| x == y), "a column differs");
    }
    let rj: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    assert_eq!(rj["results"], "results.parquet");
    let (ok, stdout, err) = cosim(&["plot", out.to_str().unwrap()]);
    assert!(ok && stdout.contains(".png"), "{stdout}{err}");
}

/// `cosim info system.ssd` describes the system from the file alone (issue 8, front door): its
/// instances, connections, parameter links, run settings and criteria; no FMU is loaded (an
/// archive that is not an FMU at all does not matter).
#[test]
fn info_describes_a_system_file_without_loading_fmus() {
    let fx = fixture_with(|f| two_oscillator_ssd(f, &[], &[]));
    std::fs::write(fx.dir.path().join("oscillator.fmu"), b"not an FMU").unwrap();
    let (ok, stdout, err) = cosim(&["info", fx.ssd.to_str().unwrap()]);
    assert!(ok, "{err}");
    for needle in ["Instances (2):", "osc1", "osc2", "Connections (", "-> osc2.", "scheme=gauss-seidel", "step=0.01"] {
        assert!(stdout.contains(needle), "missing '{needle}' in:\n{stdout}");
    }
}

/// `cosim run some.fmu` runs one FMU alone, as `fmpy simulate` does (issue 8, front door): the
/// span and step from the command line or the FMU's default experiment, its inputs at their start
/// values (declared open: no warning), the columns named after its model identifier, the output
/// folder after its model name; the temporary system file it runs is gone afterwards.
#[test]
fn run_of_one_fmu_runs_it_alone() {
    let dir = tempfile::tempdir().unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let fmu = oscillator_fmu(dir.path(), "oscillator.fmu", |s| s);
    let out = dir.path().join("o");
    let r = std::process::Command::new(env!("CARGO_BIN_EXE_cosim"))
        .args(["run", fmu.to_str().unwrap(), "--stop", "0.1", "--step", "0.01", "--output", out.to_str().unwrap(), "--quiet"])
        .env("TMPDIR", tmp.path())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(r.status.success(), "{err}");
    assert!(!err.contains("warning"), "{err}");
    let rj: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    assert_eq!(rj["status"], "ok");
    assert_eq!(rj["rows"].as_u64(), Some(11), "t = 0, 0.01, …, 0.1");
    let (headers, _) = cosim::output::read_results(&out.join("results.csv")).unwrap();
    assert!(headers.len() > 1 && headers[1..].iter().all(|h| h.starts_with("oscillator.")), "{headers:?}");
    assert_eq!(std::fs::read_dir(tmp.path()).unwrap().count(), 0, "temporary files left");
}
