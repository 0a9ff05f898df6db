//! `cosim sweep`: a matrix of runs of one system (design-load cases), run in parallel on the
//! local machine, resumable, summarized in one table.
//!
//! - [`spec`]: the sweep file (TOML), validated whole before any run, expanded into cases,
//!   each with a content hash.
//! - [`expr`]: the expressions of derived settings.
//! - [`run`]: a pool of worker threads, each reusing its unpacked and loaded FMUs
//!   ([`crate::import::cache`]); one folder per case (`cases/<id>/run.json`); `summary.csv`,
//!   `operability.csv` and `sweep.json`.
//! - [`cli`]: the `cosim sweep` command.

pub mod cli;
pub mod expr;
pub mod plot;
pub mod run;
pub mod spec;

pub use spec::{Case, SValue, Setting, Sweep, Target};

use crate::execution::RunOptions;

/// The run options of a case: its master settings, and its variables as `--set` overrides.
pub fn run_options(settings: &[Setting]) -> RunOptions {
    let mut o = RunOptions { quiet: true, allow_unstable: true, ..RunOptions::default() };
    for s in settings {
        match (&s.target, &s.value) {
            (Target::Master("start"), v) => o.start = v.as_f64(),
            (Target::Master("stop"), v) => o.stop = v.as_f64(),
            (Target::Master("step"), v) => o.step = v.as_f64(),
            (Target::Master("scheme"), SValue::Text(t)) => o.scheme = Some(t.clone()),
            (Target::Master("extrapolation"), SValue::Int(i)) => o.extrapolation = Some(*i as u32),
            (Target::Master(m), v) => unreachable!("master setting {m} = {v:?} passed validation"),
            (Target::Variable(_), v) => o.set.push(format!("{}={}", s.name, v.text())),
        }
    }
    o
}
