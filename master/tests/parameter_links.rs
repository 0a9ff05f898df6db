//! Issue 8: the static tension reaches the riser through `<cosim:ParameterLink>` in the master
//! annotation, not through an ssd:Connection into a parameter, and each shipped system file gives
//! the link's target the value the FMUs compute, so that other SSP tools start from the same
//! static state as `cosim`. Needs the FMUs (`cargo xtask fmu`).

mod common;
use common::workspace_root;
use cosim::algorithm::Value;
use cosim::system::links;
use std::path::PathBuf;
use std::process::Command;

fn shipped_systems() -> Option<Vec<PathBuf>> {
    let root = workspace_root();
    if !root.join("target/fmu/riser_platform.fmu").is_file() || !root.join("target/fmu/dat_tensioner.fmu").is_file() {
        eprintln!("the FMUs are not built (cargo xtask fmu): skipped");
        return None;
    }
    let mut files = Vec::new();
    for dir in ["examples", "examples/study"] {
        for e in std::fs::read_dir(root.join(dir)).unwrap().flatten() {
            let p = e.path();
            if p.extension().is_some_and(|x| x == "ssd") && std::fs::read_to_string(&p).unwrap().contains("cylinder.force_start") {
                files.push(p);
            }
        }
    }
    files.sort();
    Some(files)
}

/// Every shipped system that couples the two FMUs links the static tension in the annotation,
/// has no ssd:Connection into a parameter, and its parameter set holds the linked value to the bit.
#[test]
fn shipped_systems_hold_the_linked_static_tension() {
    let Some(files) = shipped_systems() else { return };
    let mut checked = 0;
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        if !text.contains("<cosim:ParameterLink") {
            continue; // a single-FMU benchmark system
        }
        assert!(!text.contains(r#"startConnector="cylinder.force_start""#), "{}: the link is still an ssd:Connection", f.display());
        let resolved = links::resolve(f).unwrap();
        assert_eq!(resolved.len(), 1, "{}: {resolved:?}", f.display());
        let l = &resolved[0];
        assert_eq!((l.from.as_str(), l.to.as_str()), ("tensioner.cylinder.force_start", "riser.winch.tension_start"));
        let Value::Real(x) = l.value else { panic!("{l:?}") };
        // the reference case's static tension (docs/reference-case.md), computed by the tensioner,
        // unless the system sets the tensioner's pressure itself (calm-disconnect-mud: the
        // tensioner set for the mud-filled stack)
        if !text.contains(r#"<ssv:Parameter name="hpv.p0">"#) {
            assert!((x - 374e3).abs() < 1.0, "{}: {x}", f.display());
        } else {
            assert!(x > 374e3, "{}: {x}", f.display());
        }
        assert!(
            l.file_is_current(),
            "{}: the parameter set gives riser.winch.tension_start = {:?}, the FMUs compute {x:?}: run cargo xtask fmu",
            f.display(),
            l.file_value
        );
        checked += 1;
    }
    assert!(checked >= 7, "only {checked} systems with the link");
}

/// The link is recomputed when `--set` changes what the source is computed from: with a 4 %
/// larger annulus area the riser starts at the new holding force (the consistency check passes
/// and the wire tension at the start follows), not at the value written in the file.
#[test]
fn the_link_follows_a_set_tensioner_parameter() {
    let Some(_) = shipped_systems() else { return };
    let root = workspace_root();
    let dir = tempfile::tempdir().unwrap();
    let tension_at_start = |extra: &[&str]| -> f64 {
        let out = dir.path().join(format!("o{}", extra.len()));
        let mut args = vec!["run", "examples/calm-disconnect.ssd", "--stop", "0.01", "--vars", "riser.winch.tension", "--quiet", "--output", out.to_str().unwrap()];
        args.extend_from_slice(extra);
        let r = Command::new(env!("CARGO_BIN_EXE_cosim")).current_dir(&root).args(&args).output().unwrap();
        let err = String::from_utf8_lossy(&r.stderr);
        assert!(r.status.success() && !err.contains("warning"), "{args:?}: {err}");
        let (h, cols) = cosim::output::read_csv(&out.join("results.csv")).unwrap();
        cols[h.iter().position(|c| c == "riser.winch.tension").unwrap()][0]
    };
    let base = tension_at_start(&[]);
    let larger = tension_at_start(&["--set", "tensioner.cylinder.A_ann=0.135"]);
    assert!((base - 374e3).abs() < 100.0, "{base}");
    assert!(larger > base * 1.03, "the riser kept its file value: {base} → {larger}");
    // the target itself cannot be set: the link would overwrite it
    let r = Command::new(env!("CARGO_BIN_EXE_cosim")).current_dir(&root).args(["check", "examples/calm-disconnect.ssd", "--set", "riser.winch.tension_start=3e5"]).output().unwrap();
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(!r.status.success() && err.contains("parameter link from tensioner.cylinder.force_start") && err.contains("ignored"), "{err}");
}

/// `cosim check` re-checks the value a system file writes for a link's target: a stale one (here
/// the riser's static tension left at 300 kN) is a warning naming both values; `cosim run` uses
/// the linked value all the same.
#[test]
fn check_warns_of_a_stale_link_value() {
    let Some(_) = shipped_systems() else { return };
    let root = workspace_root();
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(root.join("examples/calm-disconnect.ssd")).unwrap();
    let fmus = root.join("target/fmu");
    let stale = text
        .replace("source=\"../target/fmu/", &format!("source=\"{}/", fmus.display()))
        .replace("source=\"plots/", &format!("source=\"{}/", root.join("examples/plots").display()))
        .replace(r#"name="winch.tension_start"><ssv:Real value="373999.99999999994""#, r#"name="winch.tension_start"><ssv:Real value="300000""#);
    assert!(stale.contains(r#"value="300000""#));
    let ssd = dir.path().join("stale.ssd");
    std::fs::write(&ssd, stale).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_cosim")).args(["check", ssd.to_str().unwrap(), "--stop", "1"]).output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(text.contains("warning: the parameter set gives riser.winch.tension_start = 300000, but the parameter link from tensioner.cylinder.force_start computes 373999.99999999994"), "{text}");
    let fresh = Command::new(env!("CARGO_BIN_EXE_cosim")).current_dir(&root).args(["check", "examples/calm-disconnect.ssd", "--stop", "1"]).output().unwrap();
    assert!(!String::from_utf8_lossy(&fresh.stdout).contains("warning"), "{}", String::from_utf8_lossy(&fresh.stdout));
}
