//! Issue 8: `cosim check` is at least as strict as FMPy's `validate_fmu`. Each case is the test
//! oscillator FMU with one deliberate defect in its modelDescription.xml (or archive); `cosim
//! check` must fail with an error that names the defect, before it loads any code, and where the
//! venv of `cargo xtask venv` exists FMPy's validate_fmu must refuse the same FMU (so the case is a
//! defect by FMPy's measure, not only by ours). The good FMU passes both.

mod common;
use common::*;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

fn cosim_check(p: &Path) -> (bool, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_cosim")).args(["check", p.to_str().unwrap()]).output().unwrap();
    (out.status.success(), format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr)))
}

/// FMPy's verdict (its list of problems), or None without the venv.
fn fmpy_problems(p: &Path) -> Option<String> {
    let py = workspace_root().join("target/venv/bin/python");
    if !py.is_file() {
        return None;
    }
    let out = Command::new(py)
        .args(["-c", "import sys; from fmpy.validation import validate_fmu; print(validate_fmu(sys.argv[1]))", p.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    Some(String::from_utf8_lossy(&out.stdout).trim().to_string())
}

/// `xml` with the text from `from` up to and including `to` cut out.
fn cut(xml: &str, from: &str, to: &str) -> String {
    let a = xml.find(from).unwrap_or_else(|| panic!("{from} not in the description"));
    let b = a + xml[a..].find(to).unwrap() + to.len();
    format!("{}{}", &xml[..a], &xml[b..])
}

fn replace_once(xml: &str, from: &str, to: &str) -> String {
    assert_eq!(xml.matches(from).count(), 1, "{from}");
    xml.replacen(from, to, 1)
}

/// A ScalarVariable appended to ModelVariables (its index is one past the others, so no index
/// of the ModelStructure moves).
fn append_variable(xml: &str, var: &str) -> String {
    replace_once(xml, "</ModelVariables>", &format!("{var}\n  </ModelVariables>"))
}

fn defective(dir: &Path, name: &str, edit: impl Fn(String) -> String) -> PathBuf {
    oscillator_fmu(dir, &format!("{name}.fmu"), edit)
}

fn assert_refused(fmu: &Path, needles: &[&str]) {
    let (ok, out) = cosim_check(fmu);
    assert!(!ok, "{}: cosim check accepted it: {out}", fmu.display());
    assert!(out.contains("does not conform to FMI 2.0"), "{}: {out}", fmu.display());
    for n in needles {
        assert!(out.contains(n), "{}: the error does not say '{n}': {out}", fmu.display());
    }
    // refused before any code ran: no instantiation
    assert!(!out.contains("instantiation succeeded"), "{out}");
    if let Some(p) = fmpy_problems(fmu) {
        assert!(p != "[]", "{}: FMPy's validate_fmu accepts it, so it is no defect by FMPy's measure", fmu.display());
    }
}

#[test]
fn the_good_fmu_passes_both() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = oscillator_fmu(dir.path(), "good.fmu", |s| s);
    let (ok, out) = cosim_check(&fmu);
    assert!(ok && !out.contains("warning"), "{out}");
    if let Some(p) = fmpy_problems(&fmu) {
        assert_eq!(p, "[]");
    }
    for name in ["dat_tensioner", "riser_platform"] {
        let shipped = workspace_root().join("target/fmu").join(format!("{name}.fmu"));
        if shipped.is_file() {
            let (ok, out) = cosim_check(&shipped);
            assert!(ok && !out.contains("warning"), "{name}: {out}");
        }
    }
}

#[test]
fn missing_initial_unknowns_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    // the oscillator's outputs and its calculated parameter x_start must be initial unknowns
    let fmu = defective(dir.path(), "no-initial-unknowns", |s| cut(&s, "<InitialUnknowns>", "</InitialUnknowns>"));
    assert_refused(&fmu, &["no <InitialUnknowns>", "'x_start'", "'x'"]);
    // one left out
    let fmu = defective(dir.path(), "initial-unknown-left-out", |s| {
        let a = s.find("<InitialUnknowns>").unwrap();
        let u = a + s[a..].find("<Unknown").unwrap();
        let e = u + s[u..].find("/>").unwrap() + 2;
        format!("{}{}", &s[..u], &s[e..])
    });
    assert_refused(&fmu, &["InitialUnknowns does not list 'x'"]);
}

#[test]
fn boolean_declared_continuous_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let n = FREE_VR;
    let fmu = defective(dir.path(), "boolean-continuous", |s| {
        append_variable(&s, &format!(r#"    <ScalarVariable name="flag" valueReference="{n}" causality="local" variability="continuous"><Boolean/></ScalarVariable>"#))
    });
    assert_refused(&fmu, &["'flag' is of type Boolean", "variability=\"continuous\"", "only Real variables can be continuous"]);
    // no variability attribute means continuous (FMI 2.0 default)
    let fmu = defective(dir.path(), "integer-default-continuous", |s| {
        append_variable(&s, &format!(r#"    <ScalarVariable name="count" valueReference="{n}" causality="local"><Integer/></ScalarVariable>"#))
    });
    assert_refused(&fmu, &["'count' is of type Integer", "the default when the attribute is absent"]);
}

/// A value reference no variable of the oscillator uses.
const FREE_VR: u32 = 1000;

#[test]
fn the_other_fmpy_rules_are_enforced() {
    let dir = tempfile::tempdir().unwrap();
    let n = FREE_VR;
    type Defect<'a> = (&'a str, Box<dyn Fn(String) -> String>, Vec<&'a str>);
    let cases: Vec<Defect> = vec![
        (
            "calculated-parameter-exact",
            Box::new(|s| replace_once(&s, r#"name="x_start" valueReference"#, r#"name="x_start" initial="exact" valueReference"#)),
            vec!["'x_start'", "causality=\"calculatedParameter\" and variability=\"fixed\" and initial=\"exact\" is not allowed"],
        ),
        (
            "local-fixed-exact",
            Box::new(move |s| {
                append_variable(&s, &format!(r#"    <ScalarVariable name="y" valueReference="{n}" causality="local" variability="fixed" initial="exact"><Real start="1"/></ScalarVariable>"#))
            }),
            vec!["'y'", "causality=\"local\" and variability=\"fixed\" and initial=\"exact\" is not allowed"],
        ),
        (
            "bad-structured-name",
            Box::new(|s| replace_once(&s, r#"name="energy""#, r#"name="2energy""#)),
            vec!["'2energy' is not a legal name for variableNamingConvention=\"structured\""],
        ),
        (
            "dependencies-kind-count",
            Box::new(|s| {
                let a = s.find("<Outputs>").unwrap();
                let u = a + s[a..].find("<Unknown index=\"").unwrap() + "<Unknown ".len();
                format!("{}dependencies=\"1\" dependenciesKind=\"dependent fixed\" {}", &s[..u], &s[u..])
            }),
            vec!["lists 1 dependencies but 2 dependenciesKind"],
        ),
        ("unit-undefined", Box::new(|s| replace_once(&s, r#"<Real unit="J""#, r#"<Real unit="kWh""#)), vec!["'energy' uses unit 'kWh' which is not in <UnitDefinitions>"]),
        (
            "display-unit-undefined",
            Box::new(|s| replace_once(&s, r#"<Real unit="J""#, r#"<Real unit="J" displayUnit="cal""#)),
            vec!["'energy' has displayUnit 'cal', which <UnitDefinitions> does not define for its unit 'J'"],
        ),
    ];
    for (name, edit, needles) in cases {
        let fmu = defective(dir.path(), name, edit);
        assert_refused(&fmu, &needles);
    }
}

/// FMPy refuses an archive path with a backslash; so does `cosim check`.
#[test]
fn a_backslash_in_an_archive_path_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let good = oscillator_fmu(dir.path(), "good.fmu", |s| s);
    let bad = dir.path().join("backslash.fmu");
    let mut src = zip::ZipArchive::new(std::fs::File::open(&good).unwrap()).unwrap();
    let mut z = zip::ZipWriter::new(std::fs::File::create(&bad).unwrap());
    for i in 0..src.len() {
        z.raw_copy_file(src.by_index(i).unwrap()).unwrap();
    }
    z.start_file("documentation\\notes.txt", zip::write::SimpleFileOptions::default()).unwrap();
    z.write_all(b"notes").unwrap();
    z.finish().unwrap();
    assert_refused(&bad, &["\"documentation\\notes.txt\" has a backslash"]);
}

/// A system whose FMU does not conform is refused by `check` too, naming the component; `run`
/// keeps running it with the problems as warnings.
#[test]
fn check_of_a_system_refuses_a_nonconforming_fmu() {
    let dir = tempfile::tempdir().unwrap();
    oscillator_fmu(dir.path(), "oscillator.fmu", |s| cut(&s, "<InitialUnknowns>", "</InitialUnknowns>"));
    let ssd = dir.path().join("sys.ssd");
    std::fs::write(&ssd, two_oscillator_ssd("oscillator.fmu", &[], &[])).unwrap();
    let (ok, out) = cosim_check(&ssd);
    assert!(!ok && out.contains("component 'osc1'") && out.contains("no <InitialUnknowns>"), "{out}");
    let run = Command::new(env!("CARGO_BIN_EXE_cosim"))
        .args(["run", ssd.to_str().unwrap(), "--stop", "0.02", "--quiet", "--output", dir.path().join("o").to_str().unwrap()])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success() && err.contains("warning") && err.contains("no <InitialUnknowns>"), "{err}");
}

