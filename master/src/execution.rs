//! The execution layer: one run of a system, as the CLI, a sweep or any Rust program asks for it.
//!
//! ```no_run
//! use cosim::execution::{Execution, RunOptions};
//! let opts = RunOptions { stop: Some(30.0), output: Some("out/calm".into()), ..RunOptions::default() };
//! let report = Execution::load("examples/calm-disconnect.ssd".as_ref(), opts)?.initialize()?.run(&mut |_| {})?;
//! println!("{} rows in {}", report.rows, report.csv_path.display());
//! # Ok::<(), cosim::execution::ExecError>(())
//! ```
//!
//! The stages are the ones a user sees:
//!
//! 1. [`Execution::load`] reads the system file and **validates every setting before any FMU is
//!    touched** ([`resolve`]: times, step count, scheme, acceleration, tolerance, iteration limit,
//!    extrapolation, decimation, the Gauss–Seidel order against the instance names), then
//!    unpacks, loads and instantiates the FMUs, applies the values and `--set` overrides, and
//!    resolves everything that names a variable (recorded columns, power bonds, consistency
//!    checks).
//! 2. [`Execution::initialize`] runs the FMI initialization and the static consistency checks.
//!    `cosim check` stops here: it is `run` without the stepping.
//! 3. [`Initialized::run`] creates the output folder, steps to the stop time with the recorder,
//!    the power bonds, the monitors and the acceptance criteria ([`crate::criteria`]) observing,
//!    and writes `run.json`, also when the run fails part-way.
//!
//! There is one step count ([`crate::algorithm::step_count`]), computed in stage 1 and used by the
//! stepping and the recorder alike.

use crate::algorithm::{step_count, Acceleration, Coupling, Failure, RunConfig, RunError, RunStats, Scheme, StepInfo, VarType, Watch};
use crate::import::ImportError;
use crate::isolate;
use crate::output::{self, BondAccumulator, Column, Recorder};
use crate::system::{var_type, ConsistencyCheck, LoadedSystem, ResolvedVar, SystemError, SystemFile};
use fmi2::description::Causality;
use std::path::{Path, PathBuf};

/// The largest results file a run may set out to write (estimated before the run).
pub const MAX_RESULT_BYTES: f64 = 100e9;

/// What a run is asked to do; every field left at its default takes the system file's setting,
/// then the master's default.
#[derive(Clone, Debug)]
pub struct RunOptions {
    pub start: Option<f64>,
    pub stop: Option<f64>,
    pub step: Option<f64>,
    /// "jacobi", "jacobi-parallel", "gauss-seidel" or "iterated".
    pub scheme: Option<String>,
    /// Gauss–Seidel order (instance names).
    pub order: Vec<String>,
    pub extrapolation: Option<u32>,
    pub tolerance: Option<f64>,
    pub max_iterations: Option<u32>,
    /// "none" or "aitken" ("iqn-ils" is withdrawn, see [`resolve`]).
    pub acceleration: Option<String>,
    /// `instance.variable=value` overrides.
    pub set: Vec<String>,
    /// Globs of the recorded columns (empty: every input and output).
    pub vars: Vec<String>,
    /// Record every N-th communication point (and the last).
    pub every: u64,
    pub quiet: bool,
    /// Run even when a consistency check fails.
    pub skip_checks: bool,
    pub isolate: isolate::Options,
    /// Results folder; default `out/<system name>`.
    pub output: Option<PathBuf>,
    /// An unstable run (a tripped monitor) is still a success (for studies that map where a
    /// scheme breaks down); its run.json says "unstable" all the same.
    pub allow_unstable: bool,
    /// Set (e.g. by a SIGINT handler) to stop the run at the end of the current step: the rows so
    /// far are kept and run.json says "interrupted".
    pub interrupt: Option<std::sync::Arc<std::sync::atomic::AtomicBool>>,
    /// The results file's format (results.csv or results.parquet).
    pub format: output::Format,
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            start: None,
            stop: None,
            step: None,
            scheme: None,
            order: vec![],
            extrapolation: None,
            tolerance: None,
            max_iterations: None,
            acceleration: None,
            set: vec![],
            vars: vec![],
            every: 1,
            quiet: false,
            skip_checks: false,
            isolate: isolate::Options::none(),
            output: None,
            allow_unstable: false,
            interrupt: None,
            format: output::Format::Csv,
        }
    }
}

/// Why a run could not be set up or did not complete. Each message names the file or setting
/// and what to do.
#[derive(Debug, thiserror::Error)]
pub enum ExecError {
    #[error(transparent)]
    System(#[from] SystemError),
    #[error(transparent)]
    Import(#[from] ImportError),
    /// A setting that cannot work (checked before any FMU is touched where it can be).
    #[error("{0}")]
    Settings(String),
    /// Static consistency checks failed after initialization (each message names the fix).
    #[error("{} consistency check(s) failed (use --skip-checks to run anyway): {}", .0.len(), .0.join("; "))]
    Consistency(Vec<String>),
    #[error("initialization failed {0}")]
    Initialization(RunError),
    #[error("{0}")]
    Io(String),
    /// Stopped by [`RunOptions::interrupt`] before the first step.
    #[error("interrupted before the run started; nothing was written")]
    InterruptedBeforeRun,
    /// Stopped by [`RunOptions::interrupt`] during the run; what was computed is kept.
    #[error("interrupted at t = {} s; results up to it were kept in {} and {}", crate::algorithm::time_text(*last_time), csv.display(), json.display())]
    Interrupted {
        last_time: f64,
        csv: PathBuf,
        json: PathBuf,
        /// The criteria's verdict up to where the run stopped ([`crate::criteria::summary`]).
        criteria: String,
    },
    /// The run failed part-way; what was computed is kept.
    #[error("run failed {error}; results up to t = {} s were kept in {} and {}", crate::algorithm::time_text(*last_time), csv.display(), json.display())]
    Run {
        error: RunError,
        last_time: f64,
        csv: PathBuf,
        json: PathBuf,
        /// The criteria's verdict up to where the run stopped ([`crate::criteria::summary`]).
        criteria: String,
    },
}

/// A monitor that tripped: the run's result is not one an engineer should use.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Trip {
    /// "non-finite", "bound", "power-bond" or "iterations".
    pub monitor: String,
    /// What it watched (a variable, a bond).
    pub subject: String,
    /// When it first tripped (None for whole-run measures).
    pub time: Option<f64>,
    pub value: f64,
    pub limit: String,
    /// One sentence for the user.
    pub message: String,
}

/// The failed criteria the verdict line spells out (run.json's `criteria_summary` has them all).
pub const CRITERIA_IN_VERDICT: usize = 3;

/// Of the iterated scheme's steps, more than this fraction at the iteration limit marks the
/// run unstable (the strongly coupled reference of the coupling study hits it in 11 of 480 000).
pub const MAX_NOT_CONVERGED_FRACTION: f64 = 0.01;

/// The settings of a run, resolved from the options, the system file and the defaults, and
/// checked: nothing here can make the stepping fail or run away.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    pub start: f64,
    pub stop: f64,
    pub step: f64,
    /// The number of communication steps (the last one may be shorter).
    pub n_steps: u64,
    pub scheme: String,
    pub order: Vec<String>,
    pub extrapolation: u32,
    pub tolerance: f64,
    pub max_iterations: u32,
    pub acceleration: Acceleration,
    pub every: u64,
}

/// Resolves and validates the settings of a run of `file` (no FMU is touched).
pub fn resolve(file: &SystemFile, o: &RunOptions) -> Result<Settings, ExecError> {
    let f = file.path.display();
    let ms = &file.settings;
    let start = o.start.or(file.start_time).unwrap_or(0.0);
    let stop = o
        .stop
        .or(file.stop_time)
        .ok_or_else(|| ExecError::Settings(format!("{f}: no stop time; give --stop or a <ssd:DefaultExperiment stopTime=…/>")))?;
    let step = o
        .step
        .or(ms.step)
        .ok_or_else(|| ExecError::Settings(format!("{f}: no communication step; give --step or step=… in the master annotation")))?;
    let extrapolation = o.extrapolation.or(ms.extrapolation).unwrap_or(0);
    let invalid = |e: String| ExecError::Settings(format!("{f}: invalid run settings: {e}"));
    let n_steps = step_count(start, stop, step, extrapolation).map_err(invalid)?;
    let scheme = o.scheme.clone().or_else(|| ms.scheme.clone()).unwrap_or_else(|| "gauss-seidel".into());
    let from_cli = o.scheme.is_some();
    if !matches!(scheme.as_str(), "jacobi" | "jacobi-parallel" | "gauss-seidel" | "iterated") {
        return Err(ExecError::Settings(if from_cli {
            format!("unknown scheme '{scheme}'; use jacobi, jacobi-parallel, gauss-seidel or iterated")
        } else {
            format!("{f}: unknown scheme '{scheme}' in the master annotation; use jacobi, jacobi-parallel, gauss-seidel or iterated")
        }));
    }
    let acceleration = match o.acceleration.as_deref().or(ms.acceleration.as_deref()) {
        Some("none") => Acceleration::None,
        // Aitken by default: on the riser/tensioner system IQN-ILS diverges at the end-stop hits
        // (docs/coupling-study.md), Aitken converges there.
        Some("aitken") | None => Acceleration::Aitken,
        // Withdrawn: on the shipped scenarios the iterated scheme with IQN-ILS fails within the
        // first 0.41 s of four of the five (calm-disconnect at -7.599 s, waves-2m -7.95 s,
        // waves-3.5m -7.963 s, calm-disconnect-arv and waves-2m-current -7.99 s: the quasi-Newton
        // update drives the tensioner's gas volume negative). The library keeps
        // Acceleration::IqnIls for programs that want to study it.
        Some("iqn-ils") => {
            return Err(ExecError::Settings(format!(
                "{}acceleration 'iqn-ils' is withdrawn: it fails within the first half second of the shipped scenarios; use aitken (the default) or none",
                if o.acceleration.is_some() { String::new() } else { format!("{f}: ") }
            )))
        }
        Some(other) => {
            return Err(ExecError::Settings(if o.acceleration.is_some() {
                format!("unknown acceleration '{other}'; use none or aitken")
            } else {
                format!("{f}: unknown acceleration '{other}' in the master annotation; use none or aitken")
            }))
        }
    };
    let tolerance = o.tolerance.or(ms.tolerance).unwrap_or(1e-6);
    let max_iterations = o.max_iterations.or(ms.max_iterations).unwrap_or(20);
    if scheme == "iterated" {
        crate::algorithm::check_iterated(tolerance, max_iterations).map_err(invalid)?;
    }
    if o.every == 0 {
        return Err(ExecError::Settings("--every must be at least 1 (record every N-th communication point)".into()));
    }
    for b in &ms.bonds {
        if !(b.max_residual_ratio > 0.0) {
            return Err(ExecError::Settings(format!("{f}: power bond '{}': maxResidualRatio = {} must be a positive number", b.name, b.max_residual_ratio)));
        }
    }
    for c in &ms.checks {
        if !(c.relative_tolerance >= 0.0 && c.relative_tolerance.is_finite()) {
            return Err(ExecError::Settings(format!(
                "{f}: consistency check of {} against {}: relativeTolerance = {} must be a finite number ≥ 0",
                c.a, c.b, c.relative_tolerance
            )));
        }
    }
    if !o.order.is_empty() && scheme != "gauss-seidel" {
        return Err(ExecError::Settings(format!("--order sets the Gauss–Seidel order, but the scheme is {scheme}; drop --order or use --scheme gauss-seidel")));
    }
    // the same for the iterated scheme's settings: given on the command line with another
    // scheme they would change nothing (in the system file they wait for --scheme iterated)
    let iterated_flags: Vec<&str> = [("--tolerance", o.tolerance.is_some()), ("--max-iterations", o.max_iterations.is_some()), ("--acceleration", o.acceleration.is_some())]
        .into_iter()
        .filter_map(|(flag, given)| given.then_some(flag))
        .collect();
    if !iterated_flags.is_empty() && scheme != "iterated" {
        let one = iterated_flags.len() == 1;
        return Err(ExecError::Settings(format!(
            "{} set{} the iterated scheme's iteration, but the scheme is {scheme}; drop {} or use --scheme iterated",
            iterated_flags.join(", "),
            if one { "s" } else { "" },
            if one { iterated_flags[0] } else { "them" }
        )));
    }
    let order = if o.order.is_empty() { ms.order.clone() } else { o.order.clone() };
    if scheme == "gauss-seidel" && !order.is_empty() {
        let what = if o.order.is_empty() { format!("{f}: the Gauss–Seidel order (order=\"{}\" in the master annotation)", order.join(" ")) } else { "--order".to_string() };
        check_order(&order, &file.components.iter().map(|c| c.name.as_str()).collect::<Vec<_>>(), &what, !o.order.is_empty())?;
    }
    Ok(Settings { start, stop, step, n_steps, scheme, order, extrapolation, tolerance, max_iterations, acceleration, every: o.every })
}

/// A Gauss–Seidel order (`what` says where it was given) must name every instance of the
/// system once: an unknown name, a repeated one or a left-out instance is refused before any FMU
/// is touched, so `check` and `run` refuse it alike.
fn check_order(order: &[String], instances: &[&str], what: &str, from_cli: bool) -> Result<(), ExecError> {
    let listed = instances.join(", ");
    for (k, n) in order.iter().enumerate() {
        if !instances.contains(&n.as_str()) {
            return Err(ExecError::Settings(format!("{what} names '{n}', which is not an instance (instances: {listed})")));
        }
        if order[..k].contains(n) {
            return Err(ExecError::Settings(format!("{what} names '{n}' twice; name each instance once (instances: {listed})")));
        }
    }
    let missing: Vec<&str> = instances.iter().copied().filter(|i| !order.iter().any(|n| n == i)).collect();
    if !missing.is_empty() {
        let complete: Vec<&str> = order.iter().map(String::as_str).chain(missing.iter().copied()).collect();
        return Err(ExecError::Settings(format!(
            "{what} leaves out {}; name every instance once, e.g. {}",
            missing.iter().map(|m| format!("'{m}'")).collect::<Vec<_>>().join(", "),
            if from_cli { format!("--order {}", complete.join(",")) } else { format!("order=\"{}\"", complete.join(" ")) }
        )));
    }
    Ok(())
}

/// A loaded system with its resolved run: stage 1.
pub struct Execution {
    pub sys: LoadedSystem,
    pub settings: Settings,
    pub scheme: Scheme,
    pub options: RunOptions,
    columns: Vec<Column>,
    bonds: Vec<BondAccumulator>,
    watch: Watch,
    checks: Vec<(ConsistencyCheck, ResolvedVar, ResolvedVar)>,
    /// Every recorded real (checked for non-finite values each step) and the declared bounds.
    finite: Vec<(crate::algorithm::Handle, String)>,
    /// The recorded columns and their units (run.json "columns": the units of results.csv).
    column_units: Vec<(String, String)>,
    bounds: Vec<(crate::algorithm::Handle, crate::system::BoundDef)>,
    /// The acceptance criteria of the system file, evaluated on every communication point.
    criteria: crate::criteria::Evaluator,
}

impl Execution {
    /// Reads `path`, validates the settings, loads and instantiates the FMUs and resolves every
    /// name (see the module documentation).
    pub fn load(path: &Path, options: RunOptions) -> Result<Execution, ExecError> {
        let file = SystemFile::load(path)?;
        let settings = resolve(&file, &options)?;
        let sys = LoadedSystem::load_with(file, &options.set, options.quiet, true, &options.isolate)?;
        let names = sys.names();
        // resolve has checked the order against the instance names (check_order)
        let index_of = |n: &str| -> Result<usize, ExecError> {
            names.iter().position(|x| x == n).ok_or_else(|| {
                ExecError::Settings(format!("Gauss–Seidel order names '{n}', which is not an instance (instances: {})", names.join(", ")))
            })
        };
        let scheme = match settings.scheme.as_str() {
            "jacobi" => Scheme::Jacobi,
            "jacobi-parallel" => Scheme::JacobiParallel,
            "gauss-seidel" => Scheme::GaussSeidel { order: settings.order.iter().map(|n| index_of(n)).collect::<Result<_, _>>()? },
            _ => Scheme::Iterated { rel_tol: settings.tolerance, max_iter: settings.max_iterations, acceleration: settings.acceleration },
        };
        // recorded columns
        let mut columns = Vec::new();
        let mut column_units: Vec<(String, String)> = Vec::new();
        for (i, f) in sys.fmus.iter().enumerate() {
            for v in &f.description.model_variables {
                let header = format!("{}.{}", names[i], v.name);
                let default = matches!(v.causality, Causality::Output | Causality::Input);
                let chosen = if options.vars.is_empty() { default } else { v.causality != Causality::Independent && output::selected(&options.vars, &header) };
                if chosen {
                    let unit = unit_of(&f.description, v);
                    column_units.push((header.clone(), unit));
                    columns.push(Column { header, slave: i, vr: v.value_reference, ty: var_type(v) });
                }
            }
        }
        if columns.is_empty() {
            return Err(ExecError::Settings(format!("--vars {:?} selects no variable; use globs like 'riser.*' or '*.p'", options.vars)));
        }
        let est_bytes = (settings.n_steps / settings.every + 2) as f64 * (columns.len() + 1) as f64 * 24.0;
        if est_bytes > MAX_RESULT_BYTES {
            return Err(ExecError::Settings(format!(
                "the results would take about {:.0} GB ({} rows of {} columns); record fewer rows (--every) or columns (--vars), or use a larger --step",
                est_bytes / 1e9,
                settings.n_steps / settings.every + 1,
                columns.len() + 1
            )));
        }
        // every variable an observer reads, read once per step
        let mut watch = Watch::new();
        let file = sys.file.path.display().to_string();
        let mut bonds = Vec::new();
        for b in &sys.file.settings.bonds {
            let r = |n: &str| -> Result<(usize, u32), ExecError> {
                let v = sys
                    .resolve(n)
                    .ok_or_else(|| ExecError::Settings(format!("{file}: power bond '{}' names '{n}', which does not exist; fix the name", b.name)))?;
                if var_type(&v.var) != VarType::Real {
                    return Err(ExecError::Settings(format!("{file}: power bond '{}': '{n}' is not a Real variable", b.name)));
                }
                Ok((v.slave, v.var.value_reference))
            };
            bonds.push(BondAccumulator::new(&b.name, [r(&b.force_output)?, r(&b.force_input)?, r(&b.velocity_output)?, r(&b.velocity_input)?], &mut watch));
        }
        let mut finite = Vec::new();
        for c in columns.iter().filter(|c| c.ty == VarType::Real) {
            // checked on the recorded points (the values a user will see)
            finite.push((watch.add_sampled(crate::algorithm::VarRef { slave: c.slave, vr: c.vr }, VarType::Real), c.header.clone()));
        }
        let mut bounds = Vec::new();
        for b in &sys.file.settings.bounds {
            let v = sys.resolve(&b.variable).ok_or_else(|| ExecError::Settings(format!("{file}: <Bound> names '{}', which does not exist; fix the name", b.variable)))?;
            let ty = var_type(&v.var);
            if ty == VarType::String {
                return Err(ExecError::Settings(format!("{file}: <Bound> names '{}', a String variable", b.variable)));
            }
            bounds.push((watch.add(crate::algorithm::VarRef { slave: v.slave, vr: v.var.value_reference }, ty), b.clone()));
        }
        // acceptance criteria: every name resolved here, before any FMU is stepped
        let mut criteria = crate::criteria::Evaluator::new();
        for c in &sys.file.settings.criteria {
            let what = format!("{file}: <Criterion name=\"{}\">", c.name);
            let v = sys.resolve(&c.variable).ok_or_else(|| {
                ExecError::Settings(format!("{what} names '{}', which does not exist; fix the name (`cosim info` lists an FMU's variables)", c.variable))
            })?;
            let ty = var_type(&v.var);
            if ty == VarType::String {
                return Err(ExecError::Settings(format!("{what} names '{}', a String variable; a criterion needs a Real, Integer or Boolean", c.variable)));
            }
            let value = watch.add(crate::algorithm::VarRef { slave: v.slave, vr: v.var.value_reference }, ty);
            let condition = match &c.condition {
                None => None,
                Some((name, _)) => {
                    let w = sys.resolve(name).ok_or_else(|| ExecError::Settings(format!("{what}: while names '{name}', which does not exist; fix the name")))?;
                    if var_type(&w.var) != VarType::Boolean {
                        return Err(ExecError::Settings(format!("{what}: while names '{name}', which is {:?}, not Boolean", var_type(&w.var))));
                    }
                    Some(watch.add(crate::algorithm::VarRef { slave: w.slave, vr: w.var.value_reference }, VarType::Boolean))
                }
            };
            let unit = unit_of(&sys.fmus[v.slave].description, &v.var);
            criteria.add(c.clone(), value, condition, &unit);
        }
        let checks = sys
            .file
            .settings
            .checks
            .iter()
            .map(|c| {
                let missing = |n: &str| ExecError::Settings(format!("{file}: consistency check names '{n}', which does not exist"));
                let ra = sys.resolve(&c.a).ok_or_else(|| missing(&c.a))?;
                let rb = sys.resolve(&c.b).ok_or_else(|| missing(&c.b))?;
                Ok((c.clone(), ra, rb))
            })
            .collect::<Result<_, ExecError>>()?;
        Ok(Execution { sys, settings, scheme, options, columns, bonds, watch, checks, finite, column_units, bounds, criteria })
    }

    fn interrupted(&self) -> bool {
        self.options.interrupt.as_ref().is_some_and(|f| f.load(std::sync::atomic::Ordering::Relaxed))
    }

    /// Warnings found while loading (FMU description checks, unconnected inputs).
    pub fn warnings(&self) -> &[String] {
        &self.sys.warnings
    }

    /// The names of the instances, in system order.
    pub fn instance_names(&self) -> Vec<String> {
        self.sys.names()
    }

    /// The number of acceptance criteria the run evaluates.
    pub fn criteria_count(&self) -> usize {
        self.criteria.len()
    }

    /// FMI initialization and the static consistency checks: stage 2. With `skip_checks`, failed
    /// checks are returned as warnings in [`Initialized::failed_checks`] instead of an error.
    pub fn initialize(mut self) -> Result<Initialized, ExecError> {
        if self.interrupted() {
            return Err(ExecError::InterruptedBeforeRun);
        }
        let s = &self.settings;
        let slaves = self.sys.take_slaves();
        let mut coupling = Coupling { slaves, links: self.sys.links.clone(), parameter_links: self.sys.parameter_links.clone() };
        let init_wall = std::time::Instant::now();
        coupling.initialize(s.start, Some(s.stop), &self.sys.values).map_err(ExecError::Initialization)?;
        let init_seconds = init_wall.elapsed().as_secs_f64();
        // static consistency checks (docs/model.md §4)
        let mut check_results = Vec::new();
        let mut failed = Vec::new();
        for (c, ra, rb) in &self.checks {
            let get = |r: &ResolvedVar, coupling: &mut Coupling| {
                coupling.slaves[r.slave].get_value(r.var.value_reference, var_type(&r.var)).map(|v| v.as_f64()).map_err(|e| ExecError::Initialization(RunError::Slave { time: s.start, source: e }))
            };
            let va = get(ra, &mut coupling)?;
            let vb = get(rb, &mut coupling)?;
            let rel = (va - vb).abs() / va.abs().max(vb.abs()).max(1e-300);
            let ok = rel <= c.relative_tolerance;
            check_results.push(serde_json::json!({"a": c.a, "value_a": va, "b": c.b, "value_b": vb, "relative_difference": rel, "tolerance": c.relative_tolerance, "ok": ok}));
            if !ok {
                failed.push(format!(
                    "{}: consistency check failed after initialization: {} = {va} and {} = {vb} differ by {:.3} % (allowed {:.3} %); {}",
                    self.sys.file.path.display(),
                    c.a,
                    c.b,
                    rel * 100.0,
                    c.relative_tolerance * 100.0,
                    if c.fix.is_empty() { format!("change the parameters so that {} equals {}", c.a, c.b) } else { c.fix.clone() }
                ));
            }
        }
        if !failed.is_empty() && !self.options.skip_checks {
            return Err(ExecError::Consistency(failed));
        }
        Ok(Initialized { exec: self, coupling, init_seconds, check_results, failed_checks: failed })
    }
}

/// An initialized system, ready to step: stage 3.
pub struct Initialized {
    exec: Execution,
    coupling: Coupling,
    init_seconds: f64,
    check_results: Vec<serde_json::Value>,
    /// Consistency checks that failed (only with `skip_checks`; otherwise initialization fails).
    pub failed_checks: Vec<String>,
}

/// What a completed run produced.
#[derive(Debug)]
pub struct RunReport {
    pub out_dir: PathBuf,
    /// The results file: results.csv, or results.parquet with `format` Parquet.
    pub csv_path: PathBuf,
    pub json_path: PathBuf,
    pub rows: u64,
    pub stats: RunStats,
    pub settings: Settings,
    pub system_name: String,
    /// The monitors that tripped (empty: the run looks sound).
    pub unstable: Vec<Trip>,
    /// When an FMU ended the simulation itself (fmi2Discard with fmi2Terminated): the instance
    /// and the time; the run then ends there, cleanly, with the rows up to it.
    pub terminated: Option<(String, f64)>,
    /// The acceptance criteria (run.json "criteria") and their one-line verdict.
    pub criteria: Vec<crate::criteria::CriterionResult>,
    pub criteria_summary: String,
    /// The same, with at most [`CRITERIA_IN_VERDICT`] failures spelled out: the line `cosim run`
    /// prints.
    pub criteria_verdict: String,
    /// The record written to run.json.
    pub record: serde_json::Value,
}

impl Initialized {
    pub fn settings(&self) -> &Settings {
        &self.exec.settings
    }

    /// Steps to the stop time, recording into the output folder; `progress` sees every
    /// communication point. A run that fails part-way keeps its rows, writes run.json with
    /// status "failed" and returns [`ExecError::Run`].
    pub fn run(self, progress: &mut dyn FnMut(StepInfo)) -> Result<RunReport, ExecError> {
        let Initialized { mut exec, mut coupling, init_seconds, check_results, failed_checks } = self;
        if exec.interrupted() {
            return Err(ExecError::InterruptedBeforeRun);
        }
        let s = exec.settings.clone();
        let names = exec.sys.names();
        let sys_name = exec.sys.file.name.clone();
        let out_dir = exec.options.output.clone().unwrap_or_else(|| output::default_output_dir(&sys_name));
        std::fs::create_dir_all(&out_dir).map_err(|e| ExecError::Io(format!("cannot create the output directory {}: {e}", out_dir.display())))?;
        // The run writes into a folder of its own inside the output folder and moves its files
        // into place at the end (see `publish`), so that no failure destroys an earlier run.
        for (pid, dir) in abandoned_runs(&out_dir) {
            eprintln!(
                "note: an earlier run (process {pid}) ended without finishing, killed or out of disk space; its partial results are in {} (remove the folder when you no longer need it)",
                dir.display()
            );
        }
        let staging = out_dir.join(format!("run-in-progress-{}", std::process::id()));
        std::fs::create_dir_all(&staging).map_err(|e| ExecError::Io(format!("cannot create {}: {e}", staging.display())))?;
        let format = exec.options.format;
        let csv_path = staging.join(format.file_name());
        let columns = std::mem::take(&mut exec.columns);
        let units: Vec<String> = exec.column_units.iter().map(|(_, u)| u.clone()).collect();
        let mut rec = Recorder::create_as(&csv_path, format, &units, columns, s.every, matches!(exec.scheme, Scheme::Iterated { .. }), s.n_steps, &mut exec.watch)
            .map_err(|e| ExecError::Io(format!("cannot write {}: {e}", csv_path.display())))?;
        let cfg = RunConfig { scheme: exec.scheme.clone(), extrapolation: s.extrapolation, start: s.start, stop: s.stop, step: s.step };
        let mut last_time = s.start;
        let bonds = &mut exec.bonds;
        let (finite, bounds) = (&exec.finite, &exec.bounds);
        let criteria = &mut exec.criteria;
        let mut trips: Vec<Trip> = Vec::new();
        let (mut nonfinite_seen, mut bound_seen) = (false, vec![false; bounds.len()]);
        let interrupt = exec.options.interrupt.clone();
        let mut was_interrupted = false;
        let (stats, result) = coupling.run_observed(&cfg, &exec.watch, &mut |info, obs| {
            if info.step_index > 0 && interrupt.as_ref().is_some_and(|f| f.load(std::sync::atomic::Ordering::Relaxed)) {
                was_interrupted = true;
                return Err("interrupted".into());
            }
            last_time = info.time;
            rec.record(info, obs)?;
            for b in bonds.iter_mut() {
                b.accumulate(info, obs)?;
            }
            if !nonfinite_seen && crate::algorithm::is_recorded_point(info.step_index, s.every, s.n_steps) {
                if let Some((h, name)) = finite.iter().find(|(h, _)| !obs.real(*h).is_finite()) {
                    nonfinite_seen = true;
                    let v = obs.real(*h);
                    trips.push(Trip {
                        monitor: "non-finite".into(),
                        subject: name.clone(),
                        time: Some(info.time),
                        value: v,
                        limit: "finite".into(),
                        message: format!("{name} became {v} at t = {} s", crate::algorithm::time_text(info.time)),
                    });
                }
            }
            for (k, (h, b)) in bounds.iter().enumerate() {
                let v = obs.as_f64(*h);
                if !bound_seen[k] && !(b.min..=b.max).contains(&v) {
                    bound_seen[k] = true;
                    trips.push(Trip {
                        monitor: "bound".into(),
                        subject: b.variable.clone(),
                        time: Some(info.time),
                        value: v,
                        limit: format!("[{}, {}]", b.min, b.max),
                        message: format!("{} = {v} at t = {} s, outside its bound [{}, {}] declared in the system file", b.variable, crate::algorithm::time_text(info.time), b.min, b.max),
                    });
                }
            }
            criteria.observe(info, obs);
            progress(info);
            Ok(())
        });
        for (b, def) in exec.bonds.iter().zip(&exec.sys.file.settings.bonds) {
            let ratio = b.residual_ratio();
            if ratio > def.max_residual_ratio {
                trips.push(Trip {
                    monitor: "power-bond".into(),
                    subject: b.name.clone(),
                    time: None,
                    value: ratio,
                    limit: format!("{}", def.max_residual_ratio),
                    message: format!(
                        "power bond '{}': the exchange created or destroyed {:.3e} J, {:.0} % of the {:.3e} J through the bond (limit {:.0} %): the coupling diverged; use a smaller step or another scheme",
                        b.name,
                        b.residual,
                        ratio * 100.0,
                        b.energy_gross,
                        def.max_residual_ratio * 100.0
                    ),
                });
            }
        }
        if stats.steps > 0 && stats.steps_not_converged as f64 > MAX_NOT_CONVERGED_FRACTION * stats.steps as f64 {
            let frac = stats.steps_not_converged as f64 / stats.steps as f64;
            trips.push(Trip {
                monitor: "iterations".into(),
                subject: "iterated scheme".into(),
                time: None,
                value: frac,
                limit: format!("{MAX_NOT_CONVERGED_FRACTION}"),
                message: format!(
                    "{} of {} steps ({:.1} %) ended at the iteration limit without converging (limit {:.0} %); raise --max-iterations or use a smaller step",
                    stats.steps_not_converged,
                    stats.steps,
                    frac * 100.0,
                    MAX_NOT_CONVERGED_FRACTION * 100.0
                ),
            });
        }
        // closed here, before run.json and the move into place: a Parquet file is whole (and
        // readable) only with its footer
        rec.finish().map_err(|e| ExecError::Io(format!("cannot write {}: {e}", csv_path.display())))?;
        // An FMU that ends the simulation itself ends the run: not a failure (FMI 2.0, 4.2.3).
        let terminated = match &result {
            Err(RunError::Slave { time, source }) => match source.kind {
                Failure::Terminated { last_successful_time } => Some((source.instance.clone(), last_successful_time.unwrap_or(*time))),
                _ => None,
            },
            _ => None,
        };
        let result = if terminated.is_some() { Ok(()) } else { result };
        let complete = result.is_ok();
        let criteria = exec.criteria.results();
        let incomplete = match &result {
            Err(_) if was_interrupted => Some(format!("the run was interrupted, at t = {} s", crate::algorithm::time_text(last_time))),
            Err(e) => Some(format!("the run failed{}", e.time().map(|t| format!(" at t = {} s", crate::algorithm::time_text(t))).unwrap_or_default())),
            Ok(()) => terminated.as_ref().map(|(inst, t)| format!("the FMU of '{inst}' ended the simulation, at t = {} s", crate::algorithm::time_text(*t))),
        };
        let criteria_summary = crate::criteria::summary(&criteria, incomplete.as_deref(), usize::MAX);
        let criteria_verdict = crate::criteria::summary(&criteria, incomplete.as_deref(), CRITERIA_IN_VERDICT);

        let sys = &exec.sys;
        let versions: Vec<_> = sys
            .fmus
            .iter()
            .zip(&names)
            .map(|(f, n)| {
                serde_json::json!({"instance": n, "fmu": f.path.display().to_string(), "model_name": f.description.model_name, "guid": f.description.guid,
                "version": f.description.version, "generation_tool": f.description.generation_tool})
            })
            .collect();
        let params: Vec<_> = sys.value_log.iter().map(|(n, v, o)| serde_json::json!({"name": n, "value": v, "origin": o})).collect();
        let mut warnings = sys.warnings.clone();
        warnings.extend(failed_checks);
        // warnings the FMUs gave while running (statuses and log messages; an isolated instance
        // counts in its host, which does not report them yet)
        let fmu_warnings: Vec<serde_json::Value> = coupling
            .slaves
            .iter()
            .map(|sl| (sl.name().to_string(), sl.warnings()))
            .filter(|(_, w)| w.calls_returning_warning > 0 || w.logged_warnings > 0)
            .map(|(n, w)| {
                if w.calls_returning_warning > 0 {
                    eprintln!(
                        "warning: '{n}': {} call(s) returned fmi2Warning, {} warning message(s) logged; the first: {}",
                        w.calls_returning_warning,
                        w.logged_warnings,
                        w.first.as_deref().unwrap_or("(none)")
                    );
                }
                serde_json::json!({"instance": n, "calls_returning_warning": w.calls_returning_warning, "logged_warnings": w.logged_warnings, "first": w.first})
            })
            .collect();
        let mut record = serde_json::json!({
            "system": sys.file.path.display().to_string(),
            "system_name": sys_name,
            "status": match (&result, &terminated) {
                (Err(_), None) if was_interrupted => "interrupted".to_string(),
                (Err(_), None) => "failed".to_string(),
                _ if !trips.is_empty() => "unstable".to_string(),
                (_, Some((inst, t))) => format!("terminated by FMU '{inst}' at t = {} s", crate::algorithm::time_text(*t)),
                (Ok(()), None) => "ok".to_string(),
            },
            "verdict": if trips.is_empty() { serde_json::Value::String("no monitor tripped".into()) } else { serde_json::Value::String(trips[0].message.clone()) },
            "monitors": trips,
            "criteria_summary": criteria_summary,
            "criteria_complete": incomplete.is_none(),
            "criteria": criteria,
            "terminated": terminated.as_ref().map(|(inst, t)| serde_json::json!({"instance": inst, "time": t})),
            "error": result.as_ref().err().map(|e| e.to_string()),
            "failed_at_time": result.as_ref().err().and_then(|e| e.time()),
            "last_recorded_time": last_time,
            "cosim_version": env!("CARGO_PKG_VERSION"),
            "fmus": versions,
            "parameters": params,
            "scheme": exec.scheme.label(),
            "scheme_details": cfg.scheme,
            "gauss_seidel_order": match &exec.scheme { Scheme::GaussSeidel { order } => order.iter().map(|&i| names[i].clone()).collect::<Vec<_>>(), _ => vec![] },
            "extrapolation": s.extrapolation,
            "start": s.start, "stop": s.stop, "step": s.step,
            "rows": rec.rows(),
            "every": s.every,
            "initialization_seconds": init_seconds,
            "statistics": stats,
            "power_bonds": exec.bonds,
            "plots": sys.file.settings.plots,
            "consistency_checks": check_results,
            "warnings": warnings,
            "columns": std::iter::once(serde_json::json!({"name": "time", "unit": "s"})).chain(exec.column_units.iter().map(|(n, u)| serde_json::json!({"name": n, "unit": u}))).collect::<Vec<_>>(),
            "units": {"start": "s", "stop": "s", "step": "s", "last_recorded_time": "s", "failed_at_time": "s", "initialization_seconds": "s (wall clock)", "criteria": "value, limit and margin in the criterion's unit; time, first_violation_time and violation_duration in s",
                      "statistics": "seconds of wall clock", "power_bonds": "J (energies), 1 (residual ratio)"},
            "open_inputs": sys.open_inputs.iter().map(|(n, v, r)| serde_json::json!({"input": n, "start_value": v, "reason": r})).collect::<Vec<_>>(),
            "isolated": names.iter().filter(|n| exec.options.isolate.covers(n)).collect::<Vec<_>>(),
        });
        record["fmu_warnings"] = serde_json::Value::Array(fmu_warnings);
        record["results"] = serde_json::Value::String(format.file_name().to_string());
        record["format"] = serde_json::to_value(format).unwrap_or_default();
        output::write_json(&staging.join("run.json"), &record).map_err(|e| ExecError::Io(format!("cannot write {}: {e}", staging.join("run.json").display())))?;
        let (dir, kept_earlier) = publish(&staging, &out_dir, complete).map_err(|e| ExecError::Io(format!("cannot move the results into {}: {e}", out_dir.display())))?;
        let (csv_path, json_path) = (dir.join(format.file_name()), dir.join("run.json"));
        if kept_earlier {
            eprintln!("note: the earlier complete run in {} was kept; this run's results are in {}", out_dir.display(), dir.display());
        }
        if was_interrupted {
            return Err(ExecError::Interrupted { last_time, csv: csv_path, json: json_path, criteria: criteria_verdict });
        }
        match result {
            Ok(()) => Ok(RunReport { out_dir, csv_path, json_path, rows: rec.rows(), stats, settings: s, system_name: sys_name, unstable: trips, terminated, criteria, criteria_summary, criteria_verdict, record }),
            Err(error) => Err(ExecError::Run { error, last_time, csv: csv_path, json: json_path, criteria: criteria_verdict }),
        }
    }
}

/// Whether `dir` holds a complete earlier run (its run.json says ok, unstable or terminated).
/// The staging folders `run-in-progress-<pid>` in `dir` whose process no longer exists: runs
/// killed outright (SIGKILL, power loss) or stopped by a full disk. They are reported, not
/// removed: they hold that run's rows.
fn abandoned_runs(dir: &Path) -> Vec<(u32, PathBuf)> {
    let Ok(rd) = std::fs::read_dir(dir) else { return Vec::new() };
    let mut found: Vec<(u32, PathBuf)> = rd
        .flatten()
        .filter_map(|e| {
            let pid: u32 = e.file_name().to_str()?.strip_prefix("run-in-progress-")?.parse().ok()?;
            (!crate::import::tempdir::process_exists(pid) && e.path().is_dir()).then(|| (pid, e.path()))
        })
        .collect();
    found.sort();
    found
}

fn holds_complete_run(dir: &Path) -> bool {
    let Ok(text) = std::fs::read_to_string(dir.join("run.json")) else { return false };
    let Ok(v) = serde_json::from_str::<serde_json::Value>(&text) else { return false };
    matches!(v["status"].as_str(), Some(s) if s == "ok" || s == "unstable" || s.starts_with("terminated"))
}

/// Moves a run's files from `staging` to where they belong; returns that folder, and whether an
/// earlier complete run was kept instead of being replaced.
///
/// - A complete run (ok, unstable, terminated) replaces what `out_dir` held: results.csv, then
///   run.json (each by rename, so each file is always whole), and the figures of the earlier run
///   (`*.png`, made from results that are gone) are removed.
/// - A run that failed or was interrupted replaces an earlier failed run the same way, but never a
///   complete one: it then goes to `out_dir/incomplete/`, and the complete run stays.
fn publish(staging: &Path, out_dir: &Path, complete: bool) -> std::io::Result<(PathBuf, bool)> {
    let keep_earlier = !complete && holds_complete_run(out_dir);
    let target = if keep_earlier { out_dir.join("incomplete") } else { out_dir.to_path_buf() };
    if keep_earlier {
        if target.exists() {
            std::fs::remove_dir_all(&target)?;
        }
        std::fs::rename(staging, &target)?;
        return Ok((target, true));
    }
    // the results (in whichever format the run wrote; the other format's file of an earlier run
    // goes, as it belongs to results that are replaced), then run.json
    for f in [output::Format::Csv.file_name(), output::Format::Parquet.file_name()] {
        if staging.join(f).exists() {
            std::fs::rename(staging.join(f), target.join(f))?;
        } else if target.join(f).is_file() {
            std::fs::remove_file(target.join(f))?;
        }
    }
    std::fs::rename(staging.join("run.json"), target.join("run.json"))?;
    if let Ok(rd) = std::fs::read_dir(&target) {
        for e in rd.flatten() {
            let p = e.path();
            if p.extension().is_some_and(|x| x == "png") && p.is_file() {
                let _ = std::fs::remove_file(&p);
            }
        }
    }
    let _ = std::fs::remove_dir_all(target.join("incomplete"));
    std::fs::remove_dir_all(staging)?;
    Ok((target, false))
}

/// The unit of a variable: its own, else its declared type's; empty when it has none.
pub(crate) fn unit_of(md: &fmi2::description::ModelDescription, v: &fmi2::description::ScalarVariable) -> String {
    v.unit().map(str::to_string).or_else(|| declared_type_unit(md, v)).unwrap_or_default()
}

/// The unit of a Real variable declared through its type definition (`declaredType`), if any.
fn declared_type_unit(md: &fmi2::description::ModelDescription, v: &fmi2::description::ScalarVariable) -> Option<String> {
    let fmi2::description::VarKind::Real(a) = &v.kind else { return None };
    let name = a.declared_type.as_deref()?;
    let t = md.type_definitions.iter().find(|t| t.name == name)?;
    match &t.kind {
        fmi2::description::VarKind::Real(r) => r.unit.clone(),
        _ => None,
    }
}
