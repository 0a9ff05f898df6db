//! `cargo xtask study`: the coupling study of docs/model.md §6.
//!
//! Builds and packages the FMUs and the master, makes sure the venv has numpy and matplotlib, then runs
//! tools/study/study.py, which drives `target/release/cosim` over schemes × communication steps ×
//! exchange directions and writes docs/coupling-study.md and docs/img/study-*.png. Raw runs stay in
//! target/study/. `cargo xtask study --reuse` skips runs whose command line is unchanged (analysis only).

use anyhow::{Context, Result};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The plotting package the study and bench scripts need beyond tests/python/requirements.txt.
pub const MATPLOTLIB: &str = "matplotlib==3.11.2";

/// Build everything the study needs and return (cosim binary, venv python).
pub fn prepare() -> Result<(PathBuf, PathBuf)> {
    crate::fmu()?;
    crate::run(crate::cargo().args(["build", "--release", "-p", "cosim"]))?;
    let py = crate::venv()?;
    ensure_matplotlib(&py)?;
    Ok((crate::root().join("target").join("release").join("cosim"), py))
}

fn ensure_matplotlib(py: &Path) -> Result<()> {
    let ok = Command::new(py).args(["-c", "import matplotlib"]).status().map(|s| s.success()).unwrap_or(false);
    if !ok {
        crate::say(&format!("installing {MATPLOTLIB} into the venv (figures of the study and the benchmarks)"));
        crate::run(Command::new(py).args(["-m", "pip", "install", "--quiet", "--disable-pip-version-check", MATPLOTLIB]))
            .context("installing matplotlib failed; the study needs it for docs/img/study-*.png")?;
    }
    Ok(())
}

pub fn run() -> Result<()> {
    let extra: Vec<String> = std::env::args().skip(2).collect();
    let (cosim, py) = prepare()?;
    let root = crate::root();
    crate::say("running the coupling study (tools/study/study.py); this takes a few minutes");
    crate::run(
        Command::new(&py)
            .arg(root.join("tools").join("study").join("study.py"))
            .arg("--cosim")
            .arg(&cosim)
            .arg("--work")
            .arg(root.join("target").join("study"))
            .args(&extra)
            .current_dir(&root),
    )?;
    crate::say("wrote docs/coupling-study.md and docs/img/study-*.png");
    Ok(())
}
