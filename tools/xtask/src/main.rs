//! `cargo xtask <task>`: the project's build, packaging, demo and test tasks.
//!
//! - `fmu`   build the release cdylibs (linux64, and win64 where a Windows toolchain is installed:
//!   `win64.rs`), write `target/fmu/<id>.fmu` and `modelDescription/<id>.xml`,
//!   write the resolved parameter-link values into the systems of `examples/`, pack `target/ssp/`
//! - `ssp`   pack `target/ssp/` again from `examples/` with the FMUs already in `target/fmu/` (no build)
//! - `test`  `fmu`, every Rust test (release), then the FMPy cross-check in a venv under target/
//!   (with `cosim.exe` built first where a Windows toolchain is installed, for the Wine tests)
//!   (and tests/rust-fmi, the `fmi`-crate importer, built where libclang is installed: `rust_fmi.rs`)
//! - `windows` `fmu` and `cosim.exe` (target/win64/x86_64-pc-windows-gnu/release/), or an error
//!   without a Windows toolchain
//! - `demo`  `fmu`, build the master, run examples/waves-2m.ssd into out/waves-2m/, plot it
//! - `study` the coupling study → docs/coupling-study.md (tools/study/study.py)
//! - `kk`    the kinematic-kinetic system files examples/study/*-kk.ssd from examples/ (`kk.rs`)
//! - `bench` the benchmarks → docs/benchmarks.md (tools/study/bench.py)
//! - `interop` the FMUs and archives in the other tools that are installed, against cosim (`interop.rs`)

use anyhow::{bail, Context, Result};
use fmi2::description::{ModelDescription, VarKind};
use std::path::{Path, PathBuf};
use std::process::Command;

mod bench;
mod fmus;
mod interop;
mod kk;
mod rust_fmi;
mod study;
mod win64;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).ancestors().nth(2).expect("tools/xtask is two levels below the root").to_path_buf()
}

fn say(msg: &str) {
    eprintln!("xtask: {}", msg);
}

fn run(cmd: &mut Command) -> Result<()> {
    say(&format!("running {:?}", cmd));
    let st = cmd.status().with_context(|| format!("cannot start {:?}", cmd))?;
    if !st.success() {
        bail!("{:?} failed with {}", cmd, st);
    }
    Ok(())
}

fn cargo() -> Command {
    let mut c = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()));
    c.current_dir(root());
    c
}

/// HTML documentation of an FMU's variables, packed as documentation/index.html.
fn documentation(md: &ModelDescription) -> String {
    let esc = |s: &str| s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;");
    let mut rows = String::new();
    for v in &md.model_variables {
        let (ty, unit, start) = match &v.kind {
            VarKind::Real(a) => ("Real", a.unit.clone().unwrap_or_default(), a.start.map(|x| x.to_string()).unwrap_or_default()),
            VarKind::Integer(a) => ("Integer", String::new(), a.start.map(|x| x.to_string()).unwrap_or_default()),
            VarKind::Boolean(a) => ("Boolean", String::new(), a.start.map(|x| x.to_string()).unwrap_or_default()),
            VarKind::String(a) => ("String", String::new(), a.start.clone().unwrap_or_default()),
            VarKind::Enumeration(a) => ("Enumeration", String::new(), a.start.map(|x| x.to_string()).unwrap_or_default()),
        };
        rows.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            esc(&v.name),
            v.causality,
            ty,
            esc(&unit),
            esc(&start),
            esc(v.description.as_deref().unwrap_or(""))
        ));
    }
    let id = md.co_simulation.as_ref().map(|c| c.model_identifier.clone()).unwrap_or_default();
    format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{name}</title></head><body>\n<h1>{name}</h1>\n<p>{desc}</p>\n\
<p>FMI 2.0 Co-Simulation, model identifier <code>{id}</code>, GUID <code>{guid}</code>. Part of riser-cosim; \
units are SI. Can get/set and serialize its state; variable communication step sizes are allowed.</p>\n\
<h2>Use from FMPy</h2>\n<pre>from fmpy import simulate_fmu\nres = simulate_fmu('{id}.fmu', fmi_type='CoSimulation', start_time=0, stop_time=18, output_interval=1e-3)\n</pre>\n\
<h2>Variables</h2>\n<table border=\"1\" cellspacing=\"0\" cellpadding=\"3\">\n<tr><th>name</th><th>causality</th><th>type</th><th>unit</th><th>start</th><th>description</th></tr>\n{rows}</table>\n</body></html>\n",
        name = esc(&md.model_name),
        desc = esc(md.description.as_deref().unwrap_or("")),
        guid = esc(&md.guid),
    )
}

/// Build the release cdylibs and package every FMU.
fn fmu() -> Result<()> {
    let sources = win64::source_fingerprint(&root())?;
    let mut build = cargo();
    build.args(["build", "--release", "--lib"]);
    for f in fmus::all() {
        build.args(["-p", &f.package]);
    }
    run(&mut build)?;
    let root = root();
    let target = std::env::var("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|_| root.join("target"));
    let win64 = win64_dlls(&target);
    if !win64.is_empty() && win64::source_fingerprint(&root)? != sources {
        bail!("the FMU sources changed while the linux64 and win64 binaries were built, so they may differ; run `cargo xtask fmu` again");
    }
    for f in fmus::all() {
        let lib = target.join("release").join(format!("lib{}.{}", f.id, fmi2::package::library_extension()));
        let xml_text = fmus::description_of(&lib)?;
        let md = ModelDescription::from_xml(&xml_text).with_context(|| format!("reading the generated description of {}", f.id))?;
        let problems = md.check();
        if !problems.is_empty() {
            bail!("the modelDescription of {} has problems:\n  {}", f.id, problems.join("\n  "));
        }
        let xml = xml_text;
        let committed = root.join("modelDescription").join(format!("{}.xml", f.id));
        std::fs::create_dir_all(committed.parent().unwrap())?;
        std::fs::write(&committed, &xml).with_context(|| format!("writing {}", committed.display()))?;
        let out = target.join("fmu").join(format!("{}.fmu", f.id));
        let extra: Vec<(String, Vec<u8>)> = match win64.iter().find(|(id, _)| *id == f.id) {
            Some((_, dll)) => vec![(format!("binaries/win64/{}.dll", f.id), dll.clone())],
            None => vec![],
        };
        fmi2::package::write_fmu(&out, &xml, &lib, &f.id, &documentation(&md), &extra)?;
        let platforms = if extra.is_empty() { "linux64" } else { "linux64 + win64" };
        say(&format!("wrote {} ({platforms}) and {}", out.display(), committed.display()));
    }
    link_values(&root)?;
    ssp_archives(&root, &target)
}

/// The win64 DLL of each FMU, built by [`win64::build`] from the same working tree right after the
/// linux64 build (`fmu` checks that the sources did not change in between; the Wine test
/// instantiates the DLL with the modelDescription's GUID, which the binary computes from its own
/// variable table). Empty,
/// after one line saying why, when there is no Windows toolchain, `XTASK_WIN64=0` is set, or the
/// build fails: the FMUs then carry linux64 only and `cargo xtask fmu` still succeeds.
fn win64_dlls(target: &Path) -> Vec<(String, Vec<u8>)> {
    if std::env::var("XTASK_WIN64").is_ok_and(|v| v == "0") {
        say("win64: skipped (XTASK_WIN64=0); the FMUs carry linux64 only");
        return vec![];
    }
    let toolchain = match win64::detect() {
        Ok(t) => t,
        Err(why) => {
            say(&format!("win64: no Windows toolchain ({why}); the FMUs carry linux64 only"));
            return vec![];
        }
    };
    let built = win64::build(&toolchain, target).and_then(|dlls| {
        dlls.into_iter()
            .map(|(id, path)| {
                let bytes = std::fs::read(&path).with_context(|| format!("reading {}", path.display()))?;
                let foreign: Vec<String> = win64::imported_dlls(&bytes)
                    .with_context(|| format!("reading the imports of {}", path.display()))?
                    .into_iter()
                    .filter(|d| !win64::is_system_dll(d))
                    .collect();
                if !foreign.is_empty() {
                    bail!("{} imports non-system DLLs ({}), which the FMU would have to ship", path.display(), foreign.join(", "));
                }
                Ok((id, bytes))
            })
            .collect::<Result<Vec<_>>>()
    });
    match built {
        Ok(dlls) => {
            say(&format!("win64: built with {}", toolchain.describe()));
            dlls
        }
        Err(e) => {
            say(&format!("win64: {e:#}; the FMUs carry linux64 only"));
            vec![]
        }
    }
}

/// Resolve the parameter links (`<cosim:ParameterLink>`, the static tension) of the shipped
/// systems with the FMUs just built and write each resolved value into its system file's
/// parameter set, where tools that ignore cosim's annotation read it (issue 8).
fn link_values(root: &Path) -> Result<()> {
    let mut files = Vec::new();
    for dir in ["examples", "examples/study"] {
        for e in std::fs::read_dir(root.join(dir))? {
            let p = e?.path();
            if p.extension().is_some_and(|x| x == "ssd") && std::fs::read_to_string(&p)?.contains("<cosim:ParameterLink") {
                files.push(p);
            }
        }
    }
    files.sort();
    if files.is_empty() {
        return Ok(());
    }
    let mut c = cargo();
    c.args(["run", "--quiet", "--release", "-p", "cosim", "--example", "link_values", "--", "--write"]).args(&files);
    run(&mut c)
}

/// Pack each scenario of examples/ as an SSP 1.0 archive target/ssp/<name>.ssp: SystemStructure.ssd
/// at the root with the component sources pointing into resources/, and the FMUs in resources/.
fn ssp_archives(root: &Path, target: &Path) -> Result<()> {
    use std::io::Write;
    let dir = target.join("ssp");
    std::fs::create_dir_all(&dir)?;
    for e in std::fs::read_dir(root.join("examples"))? {
        let p = e?.path();
        if p.extension().map(|x| x != "ssd").unwrap_or(true) {
            continue;
        }
        let text = std::fs::read_to_string(&p)?;
        let mut ssd = text.clone();
        let mut fmus = Vec::new();
        for f in fmus::all() {
            let from = format!("source=\"../target/fmu/{}.fmu\"", f.id);
            if ssd.contains(&from) {
                ssd = ssd.replace(&from, &format!("source=\"resources/{}.fmu\"", f.id));
                fmus.push(f.id);
            }
        }
        // files the master annotation refers to (the plot description) travel in resources/
        let mut extra = Vec::new();
        for src in ["plots/riser-figures.xml", "plots/mud-figures.xml"] {
            let from = format!("source=\"{src}\"");
            if ssd.contains(&from) {
                ssd = ssd.replace(&from, &format!("source=\"resources/{src}\""));
                extra.push((format!("resources/{src}"), std::fs::read(root.join("examples").join(src))?));
            }
        }
        // the model name as an identifier (OMSimulator accepts no other); the file keeps the scenario's name
        let ssd = interop::identifier_model_name(&ssd).with_context(|| format!("{}", p.display()))?;
        let name = p.file_stem().unwrap().to_string_lossy().to_string();
        let out = dir.join(format!("{}.ssp", name));
        // written aside and renamed when complete: a concurrent reader never sees half an archive
        let tmp = fmi2::package::temporary_sibling(&out);
        let file = std::fs::File::create(&tmp).with_context(|| format!("creating {}", tmp.display()))?;
        let mut zip = zip::ZipWriter::new(file);
        let opts = zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated).unix_permissions(0o644);
        zip.start_file("SystemStructure.ssd", opts)?;
        zip.write_all(ssd.as_bytes())?;
        for id in fmus {
            zip.start_file(format!("resources/{}.fmu", id), opts)?;
            zip.write_all(&std::fs::read(target.join("fmu").join(format!("{}.fmu", id)))?)?;
        }
        for (entry, bytes) in extra {
            zip.start_file(entry, opts)?;
            zip.write_all(&bytes)?;
        }
        zip.finish()?;
        std::fs::rename(&tmp, &out).with_context(|| format!("renaming {} to {}", tmp.display(), out.display()))?;
    }
    say(&format!("wrote the scenario archives to {}", dir.display()));
    Ok(())
}

fn venv() -> Result<PathBuf> {
    let root = root();
    let venv = root.join("target").join("venv");
    let py = venv.join("bin").join("python");
    let req = root.join("tests").join("python").join("requirements.txt");
    let stamp = venv.join(".requirements");
    // the pinned requirements, and the repository's own package (python/, installed editable:
    // the sweeps on Dask) by the version of its pyproject.toml
    let pyproject = root.join("python").join("pyproject.toml");
    let mut wanted = std::fs::read_to_string(&req).with_context(|| format!("reading {}", req.display()))?;
    wanted.push_str(&std::fs::read_to_string(&pyproject).with_context(|| format!("reading {}", pyproject.display()))?);
    if py.exists() && std::fs::read_to_string(&stamp).ok().as_deref() == Some(wanted.as_str()) {
        return Ok(py);
    }
    say("creating the Python venv target/venv with the pinned FMPy (tests/python/requirements.txt)");
    let python = std::env::var("PYTHON").unwrap_or_else(|_| "python3".into());
    run(Command::new(&python).args(["-m", "venv"]).arg(&venv))
        .context("creating the venv failed: install Python 3 with the venv module (Debian: apt-get install python3-venv)")?;
    run(Command::new(&py).args(["-m", "pip", "install", "--quiet", "--disable-pip-version-check", "-r"]).arg(&req))?;
    say("installing the package python/riser_cosim into the venv (pip install -e python)");
    run(Command::new(&py).args(["-m", "pip", "install", "--quiet", "--disable-pip-version-check", "--no-deps", "-e"]).arg(root.join("python")))?;
    std::fs::write(&stamp, wanted)?;
    Ok(py)
}

/// `cargo xtask windows`: the FMUs (with win64 binaries) and `cosim.exe`; unlike `fmu`, without a
/// Windows toolchain this is an error.
fn windows() -> Result<()> {
    let root = root();
    let target = std::env::var("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|_| root.join("target"));
    let toolchain = win64::detect().map_err(|why| anyhow::anyhow!("no Windows toolchain: {why}"))?;
    fmu()?;
    let exe = win64::build_cosim(&toolchain, &target)?;
    say(&format!("wrote {} (built with {})", exe.display(), toolchain.describe()));
    Ok(())
}

fn test() -> Result<()> {
    fmu()?;
    run(cargo().args(["build", "--release", "--workspace", "--bins"]))?;
    // cosim.exe for the Wine tests where a Windows toolchain is installed (nothing otherwise).
    let target = std::env::var("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|_| root().join("target"));
    match win64::detect() {
        Ok(t) if std::env::var("XTASK_WIN64").map_or(true, |v| v != "0") => match win64::build_cosim(&t, &target) {
            Ok(exe) => say(&format!("wrote {}", exe.display())),
            Err(e) => say(&format!("win64: {e:#}; the Wine tests of cosim.exe will not run")),
        },
        _ => {}
    }
    run(cargo().args(["test", "--release", "--workspace", "--no-fail-fast"]))?;
    // the lints stay clean (clippy from rustup's component; CI requires it)
    if cargo().args(["clippy", "--version"]).output().map(|o| o.status.success()).unwrap_or(false) {
        say("cargo clippy --workspace --all-targets (warnings are errors)");
        run(cargo().args(["clippy", "--release", "--workspace", "--all-targets", "--", "-D", "warnings"]))?;
    } else if std::env::var("RISER_COSIM_REQUIRE_CLIPPY").is_ok_and(|v| v == "1") {
        anyhow::bail!("cargo clippy is not installed (rustup component add clippy) and RISER_COSIM_REQUIRE_CLIPPY=1");
    } else {
        say("cargo clippy is not installed (rustup component add clippy): the lint check is skipped");
    }
    let rust_fmi = rust_fmi::build(&root(), &target)?;
    let py = venv()?;
    let root = root();
    say("running the FMPy cross-check (tests/python)");
    run(Command::new(&py)
        .args(["-m", "pytest", "-q", "-rs", "tests/python"])
        .current_dir(&root)
        .env("FMU_DIR", root.join("target").join("fmu"))
        .env("COSIM_BIN", root.join("target").join("release").join("cosim"))
        .env("REPO_ROOT", &root)
        .envs(rust_fmi.map(|bin| ("RUST_FMI_BIN", bin))))?;
    say("all tests passed");
    Ok(())
}

fn demo() -> Result<()> {
    fmu()?;
    run(cargo().args(["build", "--release", "-p", "cosim"]))?;
    let root = root();
    let cosim = root.join("target").join("release").join("cosim");
    let out = root.join("out").join("waves-2m");
    run(Command::new(&cosim).arg("run").arg(root.join("examples").join("waves-2m.ssd")).arg("--output").arg(&out).current_dir(&root))?;
    run(Command::new(&cosim).arg("plot").arg(&out).current_dir(&root))?;
    say(&format!("demo results: {}/results.csv, {}/run.json and the figures {}/*.png", out.display(), out.display(), out.display()));
    Ok(())
}

/// Run the six scenarios and copy their figures to docs/img/ (the validation report's plots).
fn figures() -> Result<()> {
    fmu()?;
    run(cargo().args(["build", "--release", "-p", "cosim"]))?;
    let root = root();
    let cosim = root.join("target").join("release").join("cosim");
    let img = root.join("docs").join("img");
    std::fs::create_dir_all(&img)?;
    for s in ["calm-disconnect", "waves-2m", "waves-2m-current", "waves-3.5m", "calm-disconnect-arv", "calm-disconnect-mud"] {
        let out = root.join("out").join(s);
        run(Command::new(&cosim).arg("run").arg(root.join("examples").join(format!("{}.ssd", s))).arg("--output").arg(&out).arg("--quiet").current_dir(&root))?;
        run(Command::new(&cosim).arg("plot").arg(&out).current_dir(&root))?;
        for e in std::fs::read_dir(&out)? {
            let p = e?.path();
            if p.extension().map(|x| x == "png").unwrap_or(false) {
                let name = format!("{}-{}", s, p.file_name().unwrap().to_string_lossy());
                std::fs::copy(&p, img.join(&name))?;
            }
        }
    }
    // the operability diagrams of the example sweep (150 cases: a few minutes on two cores)
    let out = root.join("out").join("operability");
    run(Command::new(&cosim).arg("sweep").arg(root.join("examples").join("sweeps").join("operability.toml")).arg("--output").arg(&out).arg("--quiet").current_dir(&root))?;
    for name in ["operability.png", "envelope.png"] {
        std::fs::copy(out.join(name), img.join(format!("sweep-{name}")))?;
    }
    say(&format!("figures copied to {}", img.display()));
    Ok(())
}

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("fmu") => fmu(),
        Some("ssp") => {
            let root = root();
            let target = std::env::var("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|_| root.join("target"));
            ssp_archives(&root, &target)
        }
        Some("test") => test(),
        Some("windows") => windows(),
        Some("demo") => demo(),
        Some("figures") => figures(),
        Some("study") => study::run(),
        Some("kk") => kk::run(),
        Some("bench") => bench::run(),
        Some("interop") => interop::run(),
        Some("venv") => venv().map(|p| println!("{}", p.display())),
        other => {
            if let Some(t) = other {
                eprintln!("xtask: unknown task '{t}'");
            }
            eprintln!("usage: cargo xtask <fmu|ssp|test|windows|demo|figures|venv|study|kk|bench|interop>\n  fmu   build and package the FMUs into target/fmu/ (linux64, and win64 where a Windows toolchain is installed)\n  windows  fmu + cosim.exe for Windows (target/win64/x86_64-pc-windows-gnu/release/)\n  ssp   pack target/ssp/*.ssp from examples/*.ssd with the FMUs already in target/fmu/ (no build)\n  test  fmu + all Rust tests + the FMPy cross-check\n  demo  fmu + run examples/waves-2m.ssd into out/waves-2m/ with plots\n  figures  run the six scenarios and copy their plots to docs/img/\n  venv  create the Python venv with the pinned FMPy and print its python\n  study coupling study (docs/model.md §6) → docs/coupling-study.md, docs/img/study-*.png (--reuse: keep unchanged runs)\n  kk    write the kinematic-kinetic system files examples/study/*-kk.ssd from examples/*.ssd\n  bench benchmarks of the five scenarios and the FMPy master → docs/benchmarks.md\n  interop  the FMUs and archives in libcosim, ecos, FMPy and OMSimulator (those found; OMSIMULATOR_PYTHON_PATH) against cosim");
            std::process::exit(2)
        }
    }
}
