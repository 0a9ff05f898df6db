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

fn two_instance_ssd(name: &str, fmu: &str) -> String {
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription version="1.0" name="{name}"
    xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon">
<ssd:System name="sys"><ssd:Elements>
<ssd:Component name="osc1" source="{fmu}" type="application/x-fmu-sharedlibrary"/>
</ssd:Elements></ssd:System>
<ssd:DefaultExperiment startTime="0" stopTime="0.1"/>
</ssd:SystemStructureDescription>
"#
    )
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
