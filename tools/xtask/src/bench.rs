//! `cargo xtask bench`: wall time, peak memory and per-FMU call times of the five scenarios at the
//! default scheme and step, the master's own overhead (from run.json and, without timers, with two
//! coupled oscillator test FMUs against a hand-written loop), each physics FMU alone, and the FMPy
//! master (tests/python/pymaster.py) on waves-2m for comparison. Runs tools/study/bench.py, which
//! writes docs/benchmarks.md.

use anyhow::Result;
use std::process::Command;

pub fn run() -> Result<()> {
    let extra: Vec<String> = std::env::args().skip(2).collect();
    let (cosim, py) = crate::study::prepare()?;
    let root = crate::root();
    let release = root.join("target").join("release");
    // The oscillator test FMU (tests/fmu-oscillator) packed by the example that also runs the
    // reference loop without a master (master/examples/oscillator_bench.rs).
    crate::say("building the oscillator test FMU and the oscillator_bench example");
    crate::run(crate::cargo().args(["build", "--release", "-p", "fmu-oscillator"]))?;
    crate::run(crate::cargo().args(["build", "--release", "-p", "cosim", "--example", "oscillator_bench"]))?;
    let osc_bench = release.join("examples").join("oscillator_bench");
    let osc_fmu = root.join("target").join("bench").join("oscillator.fmu");
    crate::run(Command::new(&osc_bench).arg("pack").arg(release.join("liboscillator.so")).arg(&osc_fmu))?;
    crate::say("running the benchmarks (tools/study/bench.py)");
    crate::run(
        Command::new(&py)
            .arg(root.join("tools").join("study").join("bench.py"))
            .arg("--cosim")
            .arg(&cosim)
            .arg("--work")
            .arg(root.join("target").join("bench"))
            .arg("--oscillator-bench")
            .arg(&osc_bench)
            .arg("--oscillator-fmu")
            .arg(&osc_fmu)
            .args(&extra)
            .current_dir(&root),
    )?;
    crate::say("wrote docs/benchmarks.md");
    Ok(())
}
