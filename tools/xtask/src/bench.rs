//! `cargo xtask bench`: wall time, peak memory and per-FMU call times of the five scenarios at the
//! default scheme and step, the master's own overhead, and the FMPy master (tests/python/pymaster.py)
//! on waves-2m for comparison. Runs tools/study/bench.py, which writes docs/benchmarks.md.

use anyhow::Result;
use std::process::Command;

pub fn run() -> Result<()> {
    let extra: Vec<String> = std::env::args().skip(2).collect();
    let (cosim, py) = crate::study::prepare()?;
    let root = crate::root();
    crate::say("running the benchmarks (tools/study/bench.py)");
    crate::run(
        Command::new(&py)
            .arg(root.join("tools").join("study").join("bench.py"))
            .arg("--cosim")
            .arg(&cosim)
            .arg("--work")
            .arg(root.join("target").join("bench"))
            .args(&extra)
            .current_dir(&root),
    )?;
    crate::say("wrote docs/benchmarks.md");
    Ok(())
}
