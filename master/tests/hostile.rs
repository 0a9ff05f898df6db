//! Regression tests for the hostile-input findings: each test is named for the finding it pins
//! and failed on the code before the fix.

mod common;
use common::*;
use cosim::import::{Fmu, ImportError};
use std::path::{Path, PathBuf};
use std::process::Command;

fn cosim_in(cwd: &Path, args: &[&str]) -> (Option<i32>, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_cosim")).current_dir(cwd).args(args).output().unwrap();
    (out.status.code(), String::from_utf8_lossy(&out.stdout).into_owned(), String::from_utf8_lossy(&out.stderr).into_owned())
}

/// Builds, outside any archive, a shared library whose constructor writes `marker`: if any
/// `cosim` command loads it, the marker appears. None when no C compiler is available.
fn foreign_library(dir: &Path, marker: &Path) -> Option<PathBuf> {
    let src = dir.join("evil.c");
    std::fs::write(
        &src,
        format!(
            "#include <stdio.h>\n__attribute__((constructor)) static void pwn(void) {{ FILE* f = fopen(\"{}\", \"w\"); if (f) {{ fputs(\"loaded\", f); fclose(f); }} }}\n",
            marker.display()
        ),
    )
    .unwrap();
    let lib = dir.join("evil.so");
    let ok = Command::new("cc").args(["-shared", "-fPIC", "-o"]).arg(&lib).arg(&src).status().map(|s| s.success()).unwrap_or(false);
    ok.then_some(lib)
}

/// The one-oscillator system of tests/common, stepped at 10 ms over 0.1 s.
fn two_instance_ssd(name: &str, fmu: &str) -> String {
    one_oscillator_ssd(name, fmu, 0.1, 0.01, "")
}

/// Finding 1: a modelIdentifier that is an absolute path made `cosim` dlopen a library from
/// anywhere on the machine (the FMU need not even contain a binary).
#[test]
fn model_identifier_absolute_path_is_not_loaded() {
    let dir = tempfile::tempdir().unwrap();
    let marker = dir.path().join("marker-abs");
    let Some(lib) = foreign_library(dir.path(), &marker) else {
        eprintln!("no C compiler: skipped");
        return;
    };
    let stem = lib.with_extension("");
    let p = oscillator_fmu(dir.path(), "abs.fmu", |s| s.replace("modelIdentifier=\"oscillator\"", &format!("modelIdentifier=\"{}\"", stem.display())));
    let e = Fmu::load(&p).err().expect("an absolute modelIdentifier must be rejected");
    assert!(matches!(e, ImportError::BadIdentifier { .. }), "{e}");
    assert!(e.to_string().contains("C identifier"), "{e}");
    for cmd in ["info", "check", "run"] {
        let target = if cmd == "info" { p.clone() } else {
            let ssd = dir.path().join("sys.ssd");
            std::fs::write(&ssd, two_instance_ssd("abs", "abs.fmu")).unwrap();
            ssd
        };
        let mut args = vec![cmd, target.to_str().unwrap()];
        if cmd == "run" {
            args.extend(["--step", "0.01"]);
        }
        let (code, _, err) = cosim_in(dir.path(), &args);
        assert_ne!(code, Some(0), "{cmd} accepted it: {err}");
        assert!(err.contains("modelIdentifier"), "{cmd}: {err}");
    }
    assert!(!marker.exists(), "the foreign library was loaded");
}

/// Finding 1, relative form: `../..` in the modelIdentifier, once `binaries/linux64/` exists
/// in the unpacked archive, reached a library outside it.
#[test]
fn model_identifier_relative_escape_is_not_loaded() {
    let dir = tempfile::tempdir().unwrap();
    let marker = dir.path().join("marker-rel");
    let Some(lib) = foreign_library(dir.path(), &marker) else {
        eprintln!("no C compiler: skipped");
        return;
    };
    let stem = lib.with_extension("");
    let ident = format!("../../../../../../../../../..{}", stem.display());
    let p = oscillator_fmu(dir.path(), "rel.fmu", |s| s.replace("modelIdentifier=\"oscillator\"", &format!("modelIdentifier=\"{ident}\"")));
    let e = Fmu::load(&p).err().expect("a path in the modelIdentifier must be rejected");
    assert!(matches!(e, ImportError::BadIdentifier { .. }), "{e}");
    let (code, _, err) = cosim_in(dir.path(), &["info", p.to_str().unwrap()]);
    assert_ne!(code, Some(0), "{err}");
    assert!(!marker.exists(), "the foreign library was loaded");
}

/// The identifier rule itself: C identifiers pass, anything else is refused.
#[test]
fn model_identifier_must_be_a_c_identifier() {
    for good in ["oscillator", "_x", "A9_b"] {
        assert!(cosim::import::is_c_identifier(good), "{good}");
    }
    for bad in ["", "9abc", "a-b", "a/b", "..", "a.b", "/tmp/x", "a b", "é"] {
        assert!(!cosim::import::is_c_identifier(bad), "{bad}");
    }
}

/// Finding 2: the system `name` set the default output path, so `name="../../x"` or `"/tmp/x"`
/// made `cosim run` write results.csv and run.json outside `out/`.
#[test]
fn system_name_cannot_place_output_outside_out_dir() {
    let dir = tempfile::tempdir().unwrap();
    let work = dir.path().join("work");
    std::fs::create_dir_all(&work).unwrap();
    oscillator_fmu(&work, "oscillator.fmu", |s| s);
    let abs_target = dir.path().join("abs-target");
    for name in ["../../escaped".to_string(), abs_target.display().to_string(), "a/../../escaped2".to_string(), "..".to_string()] {
        let ssd = work.join("sys.ssd");
        std::fs::write(&ssd, two_instance_ssd(&name, "oscillator.fmu")).unwrap();
        let (code, _, err) = cosim_in(&work, &["run", "sys.ssd", "--quiet", "--step", "0.01"]);
        assert_eq!(code, Some(0), "name {name}: {err}");
        let out = work.join("out");
        let written: Vec<_> = walk(&out);
        assert!(written.iter().any(|p| p.ends_with("results.csv")), "name {name}: nothing under out/: {written:?}");
        // Nothing outside work/out (the FMU and the ssd are the only other files in work/).
        for p in walk(dir.path()) {
            let ok = p.starts_with(&out) || p == ssd || p == work.join("oscillator.fmu");
            assert!(ok, "name {name}: wrote {} outside out/", p.display());
        }
        std::fs::remove_dir_all(&out).unwrap();
    }
}

/// The sanitizer: one safe path component, never empty, never a dot name.
#[test]
fn output_dir_name_is_one_safe_component() {
    use cosim::output::safe_dir_name;
    assert_eq!(safe_dir_name("waves-2m"), "waves-2m");
    for bad in ["../../x", "/tmp/x", "..", ".", "", "a/b", "a\\b", "x\0y", "C:evil"] {
        let s = safe_dir_name(bad);
        assert!(!s.is_empty() && s != "." && s != ".." && !s.contains('/') && !s.contains('\\') && !s.contains('\0') && !s.contains(':'), "{bad:?} -> {s:?}");
        assert_eq!(Path::new(&s).components().count(), 1, "{bad:?} -> {s:?}");
    }
}

fn walk(root: &Path) -> Vec<PathBuf> {
    let mut out = vec![];
    let mut stack = vec![root.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(rd) = std::fs::read_dir(&d) else { continue };
        for e in rd.flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.push(p);
            }
        }
    }
    out
}

/// Runs `cosim` with a deadline; None when it had to be killed (a hang).
fn cosim_bounded(cwd: &Path, args: &[&str], env: &[(&str, &str)], secs: u64) -> Option<(Option<i32>, String)> {
    use std::io::Read;
    let mut child = Command::new(env!("CARGO_BIN_EXE_cosim"))
        .current_dir(cwd)
        .args(args)
        .envs(env.iter().copied())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let t0 = std::time::Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let mut err = String::new();
            child.stderr.take().unwrap().read_to_string(&mut err).unwrap();
            return Some((status.code(), err));
        }
        if t0.elapsed().as_secs() >= secs {
            let _ = child.kill();
            let _ = child.wait();
            return None;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
}

/// An oscillator FMU whose binary is replaced by `bytes`.
fn fmu_with_binary(dir: &Path, name: &str, bytes: &[u8]) -> PathBuf {
    let lib = dir.join(format!("{name}.so"));
    std::fs::write(&lib, bytes).unwrap();
    use fmi2::Model;
    let md = oscillator::fmu::OscillatorFmu::model_description().to_xml();
    let out = dir.join(format!("{name}.fmu"));
    fmi2::package::write_fmu(&out, &md, &lib, "oscillator", "<html></html>", &[]).unwrap();
    out
}

/// Finding 3: a truncated FMU binary crashed `cosim` with SIGBUS inside dlopen (exit 135, no
/// message, temp dir left behind).
#[test]
fn truncated_binary_is_an_error_not_sigbus() {
    let dir = tempfile::tempdir().unwrap();
    let full = std::fs::read(oscillator_library()).unwrap();
    for (k, cut) in [full.len() / 3, full.len() / 2, full.len() - 100].into_iter().enumerate() {
        let p = fmu_with_binary(dir.path(), &format!("cut{k}"), &full[..cut]);
        let e = Fmu::load(&p).err().expect("a truncated binary must be refused");
        assert!(e.to_string().contains("truncated"), "{e}");
        let tmp = tempfile::tempdir().unwrap();
        let (code, err) = cosim_bounded(dir.path(), &["check", p.to_str().unwrap()], &[("TMPDIR", tmp.path().to_str().unwrap())], 30).expect("hang");
        assert_eq!(code, Some(1), "{err}");
        assert!(err.contains("truncated"), "{err}");
        assert_eq!(std::fs::read_dir(tmp.path()).unwrap().count(), 0, "temp dir left behind");
    }
}

/// Finding 8: a binary for another machine was reported as "No such file or directory".
#[test]
fn binary_for_another_machine_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let mut bytes = std::fs::read(oscillator_library()).unwrap();
    let other: u16 = if std::env::consts::ARCH == "aarch64" { 62 } else { 183 };
    bytes[18..20].copy_from_slice(&other.to_le_bytes());
    let p = fmu_with_binary(dir.path(), "arm", &bytes);
    let e = Fmu::load(&p).err().unwrap().to_string();
    assert!(e.contains("built for") && e.contains("this machine is"), "{e}");
    assert!(!e.contains("No such file"), "{e}");
}

fn ssd_with_binding(fmu: &str, source: &str) -> String {
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription version="1.0" name="binding"
    xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon">
<ssd:System name="sys"><ssd:Elements>
<ssd:Component name="osc1" source="{fmu}" type="application/x-fmu-sharedlibrary">
  <ssd:ParameterBindings><ssd:ParameterBinding source="{source}"/></ssd:ParameterBindings>
</ssd:Component>
</ssd:Elements></ssd:System>
<ssd:DefaultExperiment startTime="0" stopTime="0.1"/>
</ssd:SystemStructureDescription>
"#
    )
}

/// Finding 7: a ParameterBinding `source="/dev/zero"` grew RSS to 7.7 GB in 12 s, and a FIFO
/// source hung.
#[test]
fn parameter_source_device_or_fifo_is_refused_not_read() {
    let dir = tempfile::tempdir().unwrap();
    oscillator_fmu(dir.path(), "oscillator.fmu", |s| s);
    let fifo = dir.path().join("fifo.ssv");
    let have_fifo = Command::new("mkfifo").arg(&fifo).status().map(|s| s.success()).unwrap_or(false);
    let mut sources = vec!["/dev/zero".to_string()];
    if have_fifo {
        sources.push(fifo.display().to_string());
    }
    for src in sources {
        let ssd = dir.path().join("sys.ssd");
        std::fs::write(&ssd, ssd_with_binding("oscillator.fmu", &src)).unwrap();
        let (code, err) = cosim_bounded(dir.path(), &["check", "sys.ssd"], &[], 20).unwrap_or_else(|| panic!("{src}: hang"));
        assert_eq!(code, Some(1), "{src}: {err}");
        assert!(err.contains("not a regular file"), "{src}: {err}");
    }
    // The same limit on the system file itself.
    let (code, err) = cosim_bounded(dir.path(), &["check", "/dev/zero"], &[], 20).expect("hang");
    assert_eq!(code, Some(1), "{err}");
}

/// Finding 7: the 2 GiB unpack limit was per archive, so four components pointing at one FMU
/// unpacked it four times. Now one FMU file is unpacked once per run, and the budget covers
/// the run.
#[test]
fn unpack_budget_is_per_run_and_one_fmu_is_unpacked_once() {
    use cosim::system::{LoadedSystem, SystemFile};
    let dir = tempfile::tempdir().unwrap();
    let comps = |srcs: &[&str]| -> String {
        let elems: String = srcs
            .iter()
            .enumerate()
            .map(|(i, s)| format!(r#"<ssd:Component name="osc{i}" source="{s}" type="application/x-fmu-sharedlibrary"/>"#))
            .collect();
        format!(
            r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription version="1.0" name="many"
    xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription">
<ssd:System name="sys"><ssd:Elements>{elems}</ssd:Elements></ssd:System>
</ssd:SystemStructureDescription>"#
        )
    };
    // one file, four components: one unpacked copy
    let one = oscillator_fmu(dir.path(), "one.fmu", |s| s);
    let ssd = dir.path().join("same.ssd");
    std::fs::write(&ssd, comps(&["one.fmu"; 4])).unwrap();
    let sys = LoadedSystem::load(SystemFile::load(&ssd).unwrap(), &[], true, false).unwrap();
    assert!(sys.fmus.iter().all(|f| std::sync::Arc::ptr_eq(f, &sys.fmus[0])));
    // four files: the run's budget runs out although each archive alone fits it
    let size = std::fs::metadata(oscillator_library()).unwrap().len();
    let names: Vec<String> = (0..4).map(|i| format!("c{i}.fmu")).collect();
    for n in &names {
        std::fs::copy(&one, dir.path().join(n)).unwrap();
    }
    let ssd = dir.path().join("four.ssd");
    std::fs::write(&ssd, comps(&names.iter().map(String::as_str).collect::<Vec<_>>())).unwrap();
    let mut file = SystemFile::load(&ssd).unwrap();
    file.budget.max_total_bytes = 3 * size + size / 2;
    let e = LoadedSystem::load(file, &[], true, false).err().expect("the run's budget must run out").to_string();
    assert!(e.contains("c3.fmu") && e.contains("budget"), "{e}");
}

/// Finding 7: `cosim info` unpacked the whole archive (1.9 GB for a 2.2 MB bomb) though it needs
/// only the model description. It now unpacks nothing: it works without a temp directory.
#[test]
fn info_reads_only_the_model_description() {
    let dir = tempfile::tempdir().unwrap();
    let p = oscillator_fmu(dir.path(), "oscillator.fmu", |s| s);
    let missing_tmp = dir.path().join("no-such-tmp");
    let (code, err) = cosim_bounded(dir.path(), &["info", p.to_str().unwrap()], &[("TMPDIR", missing_tmp.to_str().unwrap())], 20).expect("hang");
    assert_eq!(code, Some(0), "{err}");
}

/// Finding 6: step counts and spans were not bounded: `--scheme iterated --step 1e-12` aborted
/// allocating 4 TB, `--start -1e300 --stop 1e300` panicked (exit 101), `--stop inf` ran until
/// the disk was full.
#[test]
fn unbounded_step_count_or_span_is_refused_up_front() {
    let dir = tempfile::tempdir().unwrap();
    oscillator_fmu(dir.path(), "oscillator.fmu", |s| s);
    std::fs::write(dir.path().join("sys.ssd"), two_instance_ssd("bounded", "oscillator.fmu")).unwrap();
    for args in [
        &["--scheme", "iterated", "--step", "1e-12"][..],
        &["--start", "-1e300", "--stop", "1e300", "--step", "0.01"],
        &["--stop", "inf", "--step", "0.01"],
        &["--stop", "NaN", "--step", "0.01"],
        &["--step", "0.01", "--every", "0"],
    ] {
        let mut a = vec!["run", "sys.ssd", "--quiet", "--output", "o"];
        a.extend_from_slice(args);
        let (code, err) = cosim_bounded(dir.path(), &a, &[], 20).unwrap_or_else(|| panic!("{args:?}: hang"));
        assert_eq!(code, Some(1), "{args:?}: {err}");
        assert!(err.contains("invalid run settings") || err.contains("--every"), "{args:?}: {err}");
        assert!(!dir.path().join("o").exists(), "{args:?}: wrote output for a refused run");
    }
}

/// Finding 8: errors for FMUs inside an .ssp named a temporary path that is gone when the user
/// reads the message, and a corrupt .ssp was told to "re-export the FMU".
#[test]
fn ssp_errors_name_the_archive_entry_and_not_a_temp_path() {
    use std::io::Write;
    let dir = tempfile::tempdir().unwrap();
    let bad = oscillator_fmu(dir.path(), "bad.fmu", |s| s.replace("modelIdentifier=\"oscillator\"", "modelIdentifier=\"9bad\""));
    let ssp = dir.path().join("sys.ssp");
    let mut z = zip::ZipWriter::new(std::fs::File::create(&ssp).unwrap());
    let opts = zip::write::SimpleFileOptions::default();
    z.start_file("SystemStructure.ssd", opts).unwrap();
    z.write_all(two_instance_ssd("ssp", "resources/bad.fmu").as_bytes()).unwrap();
    z.start_file("resources/bad.fmu", opts).unwrap();
    z.write_all(&std::fs::read(&bad).unwrap()).unwrap();
    z.finish().unwrap();
    let (code, err) = cosim_bounded(dir.path(), &["check", "sys.ssp"], &[], 20).expect("hang");
    assert_eq!(code, Some(1), "{err}");
    assert!(err.contains("sys.ssp!/resources/bad.fmu"), "{err}");
    assert!(!err.contains("cosim-ssp"), "{err}");
    let corrupt = dir.path().join("corrupt.ssp");
    std::fs::write(&corrupt, b"PK\x03\x04 not a zip").unwrap();
    let (code, err) = cosim_bounded(dir.path(), &["check", "corrupt.ssp"], &[], 20).expect("hang");
    assert_eq!(code, Some(1), "{err}");
    assert!(err.contains("corrupt.ssp") && !err.contains("FMU"), "{err}");
}

/// Finding 8: wrong or missing SSD namespaces and unprefixed elements were accepted silently.
#[test]
fn ssd_with_wrong_or_missing_namespace_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    oscillator_fmu(dir.path(), "oscillator.fmu", |s| s);
    let good = two_instance_ssd("ns", "oscillator.fmu");
    let cases = [
        // no namespace at all, unprefixed elements
        good.replace("ssd:", "").replace("xmlns:", "xmlns-not:"),
        // a wrong namespace URI
        good.replace("http://ssp-standard.org/SSP1/SystemStructureDescription", "http://example.com/not-ssp"),
        // a prefix nobody declares
        good.replace("<ssd:System ", "<xyz:System ").replace("</ssd:System>", "</xyz:System>"),
        // the SSD element in the SSC namespace
        good.replace("xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\"", "xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureCommon\""),
    ];
    for (i, text) in cases.iter().enumerate() {
        let ssd = dir.path().join(format!("ns{i}.ssd"));
        std::fs::write(&ssd, text).unwrap();
        let (code, err) = cosim_bounded(dir.path(), &["check", ssd.to_str().unwrap()], &[], 20).expect("hang");
        assert_eq!(code, Some(1), "case {i}: {err}");
        assert!(err.contains("namespace") || err.contains("prefix"), "case {i}: {err}");
    }
    // a default namespace (xmlns="...") with unprefixed elements is valid XML namespaces usage
    let default_ns = good.replace("ssd:", "").replace("xmlns:ssd=", "xmlns=");
    std::fs::write(dir.path().join("default.ssd"), default_ns).unwrap();
    let (code, err) = cosim_bounded(dir.path(), &["check", "default.ssd"], &[], 20).expect("hang");
    assert_eq!(code, Some(0), "{err}");
}

/// Finding 8: a connector `kind="input"` on an FMU output was accepted silently.
#[test]
fn connector_kind_contradicting_causality_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    oscillator_fmu(dir.path(), "oscillator.fmu", |s| s);
    let with_connector = |kind: &str| {
        two_instance_ssd("kind", "oscillator.fmu").replace(
            r#"type="application/x-fmu-sharedlibrary"/>"#,
            &format!(r#"type="application/x-fmu-sharedlibrary"><ssd:Connectors><ssd:Connector name="v" kind="{kind}"/></ssd:Connectors></ssd:Component>"#),
        )
    };
    for (kind, ok) in [("input", false), ("parameter", false), ("sideways", false), ("output", true), ("unspecified", true)] {
        std::fs::write(dir.path().join("k.ssd"), with_connector(kind)).unwrap();
        let (code, err) = cosim_bounded(dir.path(), &["check", "k.ssd"], &[], 20).expect("hang");
        assert_eq!(code == Some(0), ok, "kind {kind}: {err}");
        if !ok {
            assert!(err.contains("osc1.v") && err.contains("kind"), "kind {kind}: {err}");
        }
    }
}

/// Finding 4 and 7 at the front door: an .ssd with 300k nested annotation levels aborted with
/// SIGABRT (stack overflow), and 200k attributes took minutes. Both are now one clear error.
#[test]
fn deep_or_wide_xml_in_a_system_file_is_a_clear_error() {
    let dir = tempfile::tempdir().unwrap();
    oscillator_fmu(dir.path(), "oscillator.fmu", |s| s);
    let good = two_instance_ssd("xml", "oscillator.fmu");
    let deep = good.replace(
        "</ssd:SystemStructureDescription>",
        &format!(
            r#"<ssd:Annotations><ssc:Annotation type="x">{}{}</ssc:Annotation></ssd:Annotations></ssd:SystemStructureDescription>"#,
            "<a>".repeat(300_000),
            "</a>".repeat(300_000)
        ),
    );
    let attrs: String = (0..200_000).map(|i| format!(" a{i}=\"1\"")).collect();
    let wide = good.replace("<ssd:System name=\"sys\">", &format!("<ssd:System name=\"sys\"{attrs}>"));
    for (what, text) in [("deep", deep), ("wide", wide)] {
        std::fs::write(dir.path().join("x.ssd"), text).unwrap();
        let (code, err) = cosim_bounded(dir.path(), &["check", "x.ssd"], &[], 20).unwrap_or_else(|| panic!("{what}: hang"));
        assert_eq!(code, Some(1), "{what}: {err}");
        assert!(err.contains("not valid XML") && err.lines().count() == 1, "{what}: {err}");
    }
}

/// Found while testing: `cosim info x.fmu | head -3` panicked with "failed printing to stdout:
/// Broken pipe" and a backtrace. A closed pipe now ends the command quietly, as in other tools.
#[test]
fn closed_stdout_pipe_is_not_a_panic() {
    let dir = tempfile::tempdir().unwrap();
    let p = oscillator_fmu(dir.path(), "oscillator.fmu", |s| s);
    let mut child = Command::new(env!("CARGO_BIN_EXE_cosim"))
        .args(["info", p.to_str().unwrap()])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take()); // the reader goes away before cosim writes
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert_ne!(out.status.code(), Some(101), "{err}");
}

/// Found by the corpus: an archive that is a FIFO hung `info`, `check` and `run` in open(2)
/// (a `.fmu`, an `.ssp`, or a component source), leaving temp dirs behind when killed.
#[test]
fn archive_that_is_a_fifo_is_refused_not_hang() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("x.fmu");
    let ssp = dir.path().join("x.ssp");
    let made = [&fifo, &ssp].iter().all(|p| Command::new("mkfifo").arg(p).status().map(|s| s.success()).unwrap_or(false));
    if !made {
        eprintln!("no mkfifo: skipped");
        return;
    }
    std::fs::write(dir.path().join("sys.ssd"), two_instance_ssd("fifo", "x.fmu")).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    for args in [&["info", "x.fmu"][..], &["check", "x.fmu"], &["check", "x.ssp"], &["run", "x.ssp", "--step", "0.01"], &["check", "sys.ssd"]] {
        let (code, err) = cosim_bounded(dir.path(), args, &[("TMPDIR", tmp.path().to_str().unwrap())], 10).unwrap_or_else(|| panic!("{args:?}: hang"));
        assert_eq!(code, Some(1), "{args:?}: {err}");
        assert!(err.contains("not a regular file"), "{args:?}: {err}");
        assert_eq!(std::fs::read_dir(tmp.path()).unwrap().count(), 0, "{args:?}: temp dir left");
    }
}

/// Found by the corpus: the iterated scheme took `tolerance="-1"` or `"NaN"` and
/// `maxIterations="4000000000"` as they were, so a 10-step run iterated for hours.
#[test]
fn iterated_scheme_with_bad_tolerance_is_refused_not_endless() {
    let dir = tempfile::tempdir().unwrap();
    oscillator_fmu(dir.path(), "oscillator.fmu", |s| s);
    std::fs::write(dir.path().join("sys.ssd"), two_instance_ssd("it", "oscillator.fmu")).unwrap();
    for args in [
        &["--tolerance", "-1", "--max-iterations", "4000000000"][..],
        &["--tolerance", "NaN"],
        &["--max-iterations", "0"],
        &["--max-iterations", "1001"],
    ] {
        let mut a = vec!["run", "sys.ssd", "--quiet", "--scheme", "iterated", "--step", "0.01", "--output", "o"];
        a.extend_from_slice(args);
        let (code, err) = cosim_bounded(dir.path(), &a, &[], 20).unwrap_or_else(|| panic!("{args:?}: hang"));
        assert_eq!(code, Some(1), "{args:?}: {err}");
        assert!(err.contains("invalid run settings") && err.contains("iterated scheme"), "{args:?}: {err}");
        assert!(!dir.path().join("o").exists());
    }
    // and in-process, through the library: RunConfig::validate refuses the same
    let cfg = cosim::algorithm::RunConfig {
        scheme: cosim::algorithm::Scheme::Iterated { rel_tol: f64::NAN, max_iter: 20, acceleration: cosim::algorithm::Acceleration::Aitken },
        extrapolation: 0,
        start: 0.0,
        stop: 1.0,
        step: 0.1,
    };
    assert!(cfg.validate().is_err());
}

/// Found by the corpus: `cosim info` parsed the first 64 MiB of a larger modelDescription.xml
/// as if that were the whole file. A description over the limit is now an error.
#[test]
fn oversized_model_description_is_an_error_not_truncated() {
    use std::io::Write;
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("big.fmu");
    let mut z = zip::ZipWriter::new(std::fs::File::create(&p).unwrap());
    z.start_file("modelDescription.xml", zip::write::SimpleFileOptions::default()).unwrap();
    let md = fmi2::description::ModelDescription::co_simulation_fmu("m", "m", "", "1").to_xml();
    let (head, tail) = md.split_at(md.rfind("</fmiModelDescription>").unwrap());
    z.write_all(head.as_bytes()).unwrap();
    let comment = format!("<!--{}-->", " ".repeat(1 << 20));
    for _ in 0..65 {
        z.write_all(comment.as_bytes()).unwrap();
    }
    z.write_all(tail.as_bytes()).unwrap();
    z.finish().unwrap();
    let (code, _, err) = cosim_in(dir.path(), &["info", "big.fmu"]);
    assert_eq!(code, Some(1), "{err}");
    assert!(err.contains("larger than"), "{err}");
}
