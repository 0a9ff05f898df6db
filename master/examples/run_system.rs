//! A system run from a Rust program with the same result as `cosim run`: the execution layer
//! validates the settings, loads the FMUs, initializes, steps and writes results.csv and
//! run.json.
//!
//! ```sh
//! cargo xtask fmu      # builds the FMUs the scenarios use
//! cargo run --release -p cosim --example run_system -- examples/calm-disconnect.ssd out/lib-run
//! ```

use cosim::execution::{Execution, RunOptions};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let system = args.next().unwrap_or_else(|| "examples/calm-disconnect.ssd".into());
    let output = args.next().unwrap_or_else(|| "out/lib-run".into());
    let options = RunOptions { output: Some(output.into()), quiet: true, ..RunOptions::default() };
    let report = Execution::load(system.as_ref(), options)?.initialize()?.run(&mut |_| {})?;
    println!(
        "{}: {} steps, {} rows in {} ({:.2} s wall)",
        report.system_name,
        report.stats.steps,
        report.rows,
        report.csv_path.display(),
        report.stats.wall_seconds
    );
    Ok(())
}
