//! `cosim`: run, check and inspect FMI 2.0 co-simulations (see `cosim --help`).

use anyhow::{anyhow, bail, Context, Result};
use clap::{Parser, Subcommand, ValueEnum};
use cosim::algorithm::{Acceleration, Coupling, RunConfig, Scheme, VarType};
use cosim::import::Fmu;
use cosim::output::{self, BondAccumulator, Column, Recorder};
use cosim::system::{var_type, LoadedSystem, SystemFile};
use fmi2::description::{Causality, VarKind};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

#[derive(Parser)]
#[command(name = "cosim", version, about = "FMI 2.0 Co-Simulation master (SSP 1.0 system files)")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum SchemeArg {
    Jacobi,
    GaussSeidel,
    Iterated,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum AccelArg {
    None,
    Aitken,
    IqnIls,
}

#[derive(clap::Args)]
struct RunArgs {
    /// System file (.ssd or .ssp)
    system: PathBuf,
    /// Output directory (results.csv, run.json); default out/<system name>
    #[arg(long, short)]
    output: Option<PathBuf>,
    #[arg(long, allow_negative_numbers = true)]
    start: Option<f64>,
    #[arg(long, allow_negative_numbers = true)]
    stop: Option<f64>,
    /// Communication step [s]
    #[arg(long, allow_negative_numbers = true)]
    step: Option<f64>,
    #[arg(long, value_enum)]
    scheme: Option<SchemeArg>,
    /// Gauss–Seidel order: comma-separated instance names (default: dependency order)
    #[arg(long, value_delimiter = ',')]
    order: Vec<String>,
    /// Input extrapolation order 0, 1 or 2
    #[arg(long)]
    extrapolation: Option<u32>,
    /// Iterated scheme: relative tolerance of the exchanged values (default 1e-6)
    #[arg(long, allow_negative_numbers = true)]
    tolerance: Option<f64>,
    /// Iterated scheme: iteration limit per step (default 20)
    #[arg(long)]
    max_iterations: Option<u32>,
    /// Iterated scheme: relaxation of the fixed-point iteration (default aitken)
    #[arg(long, value_enum)]
    acceleration: Option<AccelArg>,
    /// Override a value: instance.variable=value (repeatable)
    #[arg(long = "set")]
    set: Vec<String>,
    /// Record only variables matching these globs (comma-separated), e.g. 'riser.*,*.p'
    #[arg(long, value_delimiter = ',')]
    vars: Vec<String>,
    /// Record every N-th communication point (and the last)
    #[arg(long, default_value_t = 1)]
    every: u64,
    /// Hide informational FMU log messages
    #[arg(long)]
    quiet: bool,
    /// Run even when a consistency check of the system file fails
    #[arg(long)]
    skip_checks: bool,
    #[command(flatten)]
    isolation: IsolationArgs,
}

#[derive(clap::Args)]
struct IsolationArgs {
    /// Run FMU instances in child processes: all, or those named (--isolate=riser,tensioner);
    /// a crash or hang in an FMU then ends the run with an error and keeps the results
    #[arg(long, num_args = 0..=1, value_delimiter = ',', value_name = "NAMES")]
    isolate: Option<Vec<String>>,
    /// With --isolate: abandon (kill) an isolated FMU whose call does not return within SECONDS
    #[arg(long, value_name = "SECONDS")]
    step_timeout: Option<f64>,
    /// Confine the processes that run FMU code (Linux Landlock and seccomp): they may write only
    /// their own unpack folder and open no network socket; implies --isolate for every instance
    /// unless --isolate names some
    #[arg(long)]
    sandbox: bool,
}

impl IsolationArgs {
    fn options(&self) -> Result<cosim::isolate::Options> {
        cosim::isolate::Options::from_cli_sandboxed(self.isolate.as_deref(), self.step_timeout, self.sandbox).map_err(|e| anyhow!(e))
    }
}

#[derive(Subcommand)]
enum Command {
    /// Run a system and write results.csv and run.json
    Run(RunArgs),
    /// Write PNG plots for a results directory
    Plot { dir: PathBuf },
    /// Show an FMU's variables, capabilities and default experiment
    Info { fmu: PathBuf },
    /// Check an FMU or a system file (all checks, no run)
    Check {
        path: PathBuf,
        #[arg(long = "set")]
        set: Vec<String>,
        #[command(flatten)]
        isolation: IsolationArgs,
    },
}

fn main() {
    // Like every Unix command-line tool: a closed pipe (`cosim info x.fmu | head`) ends the
    // program quietly instead of making println! panic.
    #[cfg(target_os = "linux")]
    // SAFETY: resetting a signal disposition to its default, before any thread exists.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = Cli::parse();
    let r = match cli.command {
        Command::Run(a) => cmd_run(a),
        Command::Plot { dir } => cmd_plot(&dir),
        Command::Info { fmu } => cmd_info(&fmu),
        Command::Check { path, set, isolation } => isolation.options().and_then(|iso| cmd_check(&path, &set, &iso)),
    };
    if let Err(e) = r {
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
}

/// The largest results file a run may set out to write (estimated before the run).
const MAX_RESULT_BYTES: f64 = 100e9;

fn is_fmu(p: &Path) -> bool {
    p.extension().map(|e| e.eq_ignore_ascii_case("fmu")).unwrap_or(false)
}

fn cmd_plot(dir: &Path) -> Result<()> {
    let files = output::plot::plot_dir(dir).map_err(|e| anyhow!(e))?;
    if files.is_empty() {
        bail!("{}: nothing to plot (results.csv has no data columns)", dir.display());
    }
    for f in files {
        println!("{}", f.display());
    }
    Ok(())
}

fn cmd_info(path: &Path) -> Result<()> {
    // The model description alone: `info` unpacks nothing and loads no code.
    let md = &cosim::import::read_description(path)?;
    let warnings = md.check();
    let platform = fmi2::package::platform_folder();
    let entries = cosim::import::unpack::entry_names(path)?;
    let mut platforms: Vec<String> = entries
        .iter()
        .filter_map(|e| e.strip_prefix("binaries/")?.split_once('/').filter(|(_, f)| !f.is_empty()).map(|(p, _)| p.to_string()))
        .collect();
    platforms.sort();
    platforms.dedup();
    println!("{}  (FMI {}, GUID {})", md.model_name, md.fmi_version, md.guid);
    if let Some(d) = &md.description {
        println!("  {d}");
    }
    if let Some(g) = &md.generation_tool {
        println!("  generated by {g}");
    }
    if let Some(cs) = &md.co_simulation {
        println!(
            "Co-Simulation: modelIdentifier={} canHandleVariableCommunicationStepSize={} canInterpolateInputs={} maxOutputDerivativeOrder={} canGetAndSetFMUstate={} canSerializeFMUstate={}",
            cs.model_identifier,
            cs.can_handle_variable_communication_step_size,
            cs.can_interpolate_inputs,
            cs.max_output_derivative_order,
            cs.can_get_and_set_fmu_state,
            cs.can_serialize_fmu_state
        );
    }
    if let Some(de) = &md.default_experiment {
        let f = |x: Option<f64>| x.map(|v| v.to_string()).unwrap_or_else(|| "-".into());
        println!("Default experiment: start={} stop={} step={} tolerance={}", f(de.start_time), f(de.stop_time), f(de.step_size), f(de.tolerance));
    }
    println!("{:<36} {:>5} {:<20} {:<10} {:<8} {:<8} {:>14}  description", "variable", "vr", "causality", "variab.", "type", "unit", "start");
    for v in &md.model_variables {
        let (ty, start) = match &v.kind {
            VarKind::Real(a) => ("Real", a.start.map(|s| s.to_string())),
            VarKind::Integer(a) => ("Integer", a.start.map(|s| s.to_string())),
            VarKind::Boolean(a) => ("Boolean", a.start.map(|s| s.to_string())),
            VarKind::String(a) => ("String", a.start.clone()),
            VarKind::Enumeration(a) => ("Enum", a.start.map(|s| s.to_string())),
        };
        println!(
            "{:<36} {:>5} {:<20} {:<10} {:<8} {:<8} {:>14}  {}",
            v.name,
            v.value_reference,
            v.causality.to_string(),
            v.variability.to_string(),
            ty,
            v.unit().unwrap_or(""),
            start.unwrap_or_default(),
            v.description.clone().unwrap_or_default()
        );
    }
    println!(
        "binaries: {}{}",
        if platforms.is_empty() { "none".to_string() } else { platforms.join(", ") },
        if platforms.iter().any(|p| p == platform) { String::new() } else { format!(" (none for this platform, {platform}: it cannot run here)") }
    );
    for w in &warnings {
        println!("warning: {w}");
    }
    Ok(())
}

fn cmd_check(path: &Path, set: &[String], iso: &cosim::isolate::Options) -> Result<()> {
    if is_fmu(path) {
        if iso.any() {
            let fmu = Fmu::unpack(path)?;
            drop(cosim::isolate::IsolatedSlave::spawn_with(&fmu, "check", true, false, iso.call_timeout, iso.sandbox)?);
            println!("{}: OK (FMI 2.0 Co-Simulation, all functions present, instantiation succeeded in a child process)", path.display());
            return Ok(());
        }
        let fmu = Fmu::load(path)?;
        let inst = fmu.instantiate("check", true, false)?;
        drop(inst);
        for w in &fmu.warnings {
            println!("warning: {w}");
        }
        println!("{}: OK (FMI 2.0 Co-Simulation, all functions present, instantiation succeeded)", path.display());
        return Ok(());
    }
    let file = SystemFile::load(path)?;
    let sys = LoadedSystem::load_with(file, set, true, true, iso)?;
    for w in &sys.warnings {
        println!("warning: {w}");
    }
    println!(
        "{}: OK ({} instances, {} connections, {} parameter links, {} values)",
        path.display(),
        sys.names().len(),
        sys.links.len(),
        sys.parameter_links.len(),
        sys.values.len()
    );
    Ok(())
}

fn cmd_run(a: RunArgs) -> Result<()> {
    let file = SystemFile::load(&a.system)?;
    let settings = file.settings.clone();
    let sys_name = file.name.clone();
    let start = a.start.or(file.start_time).unwrap_or(0.0);
    let stop = a
        .stop
        .or(file.stop_time)
        .ok_or_else(|| anyhow!("{}: no stop time; give --stop or a <ssd:DefaultExperiment stopTime=…/>", a.system.display()))?;
    let step = a
        .step
        .or(settings.step)
        .ok_or_else(|| anyhow!("{}: no communication step; give --step or step=… in the master annotation", a.system.display()))?;
    // The time settings are checked before any FMU is touched.
    let n_steps = cosim::algorithm::step_count(start, stop, step, a.extrapolation.or(settings.extrapolation).unwrap_or(0))
        .map_err(|e| anyhow!("{}: invalid run settings: {e}", a.system.display()))?;
    let iterated = matches!(a.scheme, Some(SchemeArg::Iterated)) || (a.scheme.is_none() && settings.scheme.as_deref() == Some("iterated"));
    if iterated {
        cosim::algorithm::check_iterated(a.tolerance.or(settings.tolerance).unwrap_or(1e-6), a.max_iterations.or(settings.max_iterations).unwrap_or(20))
            .map_err(|e| anyhow!("{}: invalid run settings: {e}", a.system.display()))?;
    }
    if a.every == 0 {
        bail!("--every must be at least 1 (record every N-th communication point)");
    }
    let iso = a.isolation.options()?;
    let mut sys = LoadedSystem::load_with(file, &a.set, a.quiet, true, &iso)?;
    for w in &sys.warnings {
        eprintln!("warning: {w}");
    }
    let names = sys.names();
    let index_of = |n: &str| -> Result<usize> {
        names.iter().position(|x| x == n).ok_or_else(|| anyhow!("Gauss–Seidel order names '{n}', which is not an instance (instances: {})", names.join(", ")))
    };
    let scheme_name = match a.scheme {
        Some(SchemeArg::Jacobi) => "jacobi".to_string(),
        Some(SchemeArg::GaussSeidel) => "gauss-seidel".to_string(),
        Some(SchemeArg::Iterated) => "iterated".to_string(),
        None => settings.scheme.clone().unwrap_or_else(|| "gauss-seidel".into()),
    };
    let accel = match (a.acceleration, settings.acceleration.as_deref()) {
        (Some(AccelArg::None), _) | (None, Some("none")) => Acceleration::None,
        // Aitken by default: on the riser/tensioner system IQN-ILS diverges at the end-stop hits
        // (docs/coupling-study.md), Aitken converges there.
        (Some(AccelArg::Aitken), _) | (None, Some("aitken")) | (None, None) => Acceleration::Aitken,
        (Some(AccelArg::IqnIls), _) | (None, Some("iqn-ils")) => Acceleration::IqnIls,
        (None, Some(o)) => bail!("{}: unknown acceleration '{o}' in the master annotation; use none, aitken or iqn-ils", a.system.display()),
    };
    let scheme = match scheme_name.as_str() {
        "jacobi" => Scheme::Jacobi,
        "gauss-seidel" => {
            let order_names = if a.order.is_empty() { settings.order.clone() } else { a.order.clone() };
            Scheme::GaussSeidel { order: order_names.iter().map(|n| index_of(n)).collect::<Result<_>>()? }
        }
        "iterated" => Scheme::Iterated {
            rel_tol: a.tolerance.or(settings.tolerance).unwrap_or(1e-6),
            max_iter: a.max_iterations.or(settings.max_iterations).unwrap_or(20),
            acceleration: accel,
        },
        o => bail!("{}: unknown scheme '{o}' in the master annotation; use jacobi, gauss-seidel or iterated", a.system.display()),
    };
    let extrapolation = a.extrapolation.or(settings.extrapolation).unwrap_or(0);

    // columns
    let mut columns = Vec::new();
    for (i, f) in sys.fmus.iter().enumerate() {
        for v in &f.description.model_variables {
            let header = format!("{}.{}", names[i], v.name);
            let default = matches!(v.causality, Causality::Output | Causality::Input);
            let chosen = if a.vars.is_empty() { default } else { v.causality != Causality::Independent && output::selected(&a.vars, &header) };
            if chosen {
                columns.push(Column { header, slave: i, vr: v.value_reference, ty: var_type(v) });
            }
        }
    }
    if columns.is_empty() {
        bail!("--vars {:?} selects no variable; use globs like 'riser.*' or '*.p'", a.vars);
    }
    // bonds
    // Every variable an observer reads, read once per step (cosim::algorithm::Watch).
    let mut watch = cosim::algorithm::Watch::new();
    let mut bonds = Vec::new();
    for b in &settings.bonds {
        let r = |n: &str| -> Result<(usize, u32)> {
            let v = sys.resolve(n).ok_or_else(|| anyhow!("{}: power bond '{}' names '{n}', which does not exist; fix the name", sys.file.path.display(), b.name))?;
            if var_type(&v.var) != VarType::Real {
                bail!("{}: power bond '{}': '{n}' is not a Real variable", sys.file.path.display(), b.name);
            }
            Ok((v.slave, v.var.value_reference))
        };
        bonds.push(BondAccumulator::new(&b.name, [r(&b.force_output)?, r(&b.force_input)?, r(&b.velocity_output)?, r(&b.velocity_input)?], &mut watch));
    }
    let checks: Vec<_> = settings
        .checks
        .iter()
        .map(|c| {
            let ra = sys.resolve(&c.a).ok_or_else(|| anyhow!("{}: consistency check names '{}', which does not exist", sys.file.path.display(), c.a))?;
            let rb = sys.resolve(&c.b).ok_or_else(|| anyhow!("{}: consistency check names '{}', which does not exist", sys.file.path.display(), c.b))?;
            Ok((c.clone(), ra, rb))
        })
        .collect::<Result<_>>()?;

    let out_dir = a.output.clone().unwrap_or_else(|| output::default_output_dir(&sys_name));
    std::fs::create_dir_all(&out_dir).with_context(|| format!("cannot create the output directory {}", out_dir.display()))?;

    let slaves = sys.take_slaves();
    let mut coupling = Coupling { slaves, links: sys.links.clone(), parameter_links: sys.parameter_links.clone() };
    let init_wall = std::time::Instant::now();
    coupling.initialize(start, Some(stop), &sys.values).map_err(|e| anyhow!("initialization failed {e}"))?;
    let init_seconds = init_wall.elapsed().as_secs_f64();

    // static consistency checks (docs/model.md §4)
    let mut check_results = Vec::new();
    let mut failed_checks = Vec::new();
    for (c, ra, rb) in &checks {
        let va = coupling.slaves[ra.slave].get_value(ra.var.value_reference, var_type(&ra.var)).map_err(|e| anyhow!("{e}"))?.as_f64();
        let vb = coupling.slaves[rb.slave].get_value(rb.var.value_reference, var_type(&rb.var)).map_err(|e| anyhow!("{e}"))?.as_f64();
        let rel = (va - vb).abs() / va.abs().max(vb.abs()).max(1e-300);
        let ok = rel <= c.relative_tolerance;
        check_results.push(serde_json::json!({"a": c.a, "value_a": va, "b": c.b, "value_b": vb, "relative_difference": rel, "tolerance": c.relative_tolerance, "ok": ok}));
        if !ok {
            failed_checks.push(format!(
                "{}: consistency check failed after initialization: {} = {va} and {} = {vb} differ by {:.3} % (allowed {:.3} %); {}",
                sys.file.path.display(),
                c.a,
                c.b,
                rel * 100.0,
                c.relative_tolerance * 100.0,
                if c.fix.is_empty() { format!("change the parameters so that {} equals {}", c.a, c.b) } else { c.fix.clone() }
            ));
        }
    }
    for f in &failed_checks {
        eprintln!("{}{f}", if a.skip_checks { "warning: " } else { "error: " });
    }
    if !failed_checks.is_empty() && !a.skip_checks {
        bail!("{} consistency check(s) failed (use --skip-checks to run anyway)", failed_checks.len());
    }

    // What the CSV would take, at about 24 bytes a cell: refuse what no disk holds.
    let est_bytes = (n_steps / a.every + 2) as f64 * (columns.len() + 1) as f64 * 24.0;
    if est_bytes > MAX_RESULT_BYTES {
        bail!(
            "the results would take about {:.0} GB ({} rows of {} columns); record fewer rows (--every) or columns (--vars), or use a larger --step",
            est_bytes / 1e9,
            n_steps / a.every + 1,
            columns.len() + 1
        );
    }
    let csv_path = out_dir.join("results.csv");
    let mut rec = Recorder::create(&csv_path, columns, a.every, matches!(scheme, Scheme::Iterated { .. }), n_steps, &mut watch)
        .with_context(|| format!("cannot write {}", csv_path.display()))?;
    let cfg = RunConfig { scheme: scheme.clone(), extrapolation, start, stop, step };
    let bar = if std::io::stderr().is_terminal() {
        let pb = indicatif::ProgressBar::new(n_steps);
        pb.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {msg} [{elapsed_precise}, eta {eta}]")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        Some(pb)
    } else {
        None
    };
    let wall = std::time::Instant::now();
    let mut last_time = start;
    let (stats, result) = coupling.run_observed(&cfg, &watch, &mut |info, obs| {
        last_time = info.time;
        rec.record(info, obs)?;
        for b in bonds.iter_mut() {
            b.accumulate(info, obs)?;
        }
        if let Some(pb) = &bar {
            if info.step_index % 200 == 0 || info.step_index == n_steps {
                pb.set_position(info.step_index);
                let el = wall.elapsed().as_secs_f64().max(1e-9);
                pb.set_message(format!("t = {:.3} s, {:.1}× real time", info.time, (info.time - start) / el));
            }
        }
        Ok(())
    });
    if let Some(pb) = bar {
        pb.finish_and_clear();
    }
    rec.flush().with_context(|| format!("cannot write {}", csv_path.display()))?;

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
    let run_json = serde_json::json!({
        "system": sys.file.path.display().to_string(),
        "system_name": sys_name,
        "status": if result.is_ok() { "ok" } else { "failed" },
        "error": result.as_ref().err().map(|e| e.to_string()),
        "failed_at_time": result.as_ref().err().and_then(|e| e.time()),
        "last_recorded_time": last_time,
        "cosim_version": env!("CARGO_PKG_VERSION"),
        "fmus": versions,
        "parameters": params,
        "scheme": scheme.label(),
        "scheme_details": cfg.scheme,
        "gauss_seidel_order": match &scheme { Scheme::GaussSeidel { order } => order.iter().map(|&i| names[i].clone()).collect::<Vec<_>>(), _ => vec![] },
        "extrapolation": extrapolation,
        "start": start, "stop": stop, "step": step,
        "rows": rec.rows(),
        "every": a.every,
        "initialization_seconds": init_seconds,
        "statistics": stats,
        "power_bonds": bonds,
        "plots": sys.file.settings.plots,
        "consistency_checks": check_results,
        "warnings": sys.warnings,
        "isolated": names.iter().filter(|n| iso.covers(n)).collect::<Vec<_>>(),
    });
    let json_path = out_dir.join("run.json");
    output::write_json(&json_path, &run_json).with_context(|| format!("cannot write {}", json_path.display()))?;
    match result {
        Ok(()) => {
            eprintln!(
                "{}: {} steps of {} s in {:.2} s wall ({:.1}× real time); results in {}",
                sys_name,
                stats.steps,
                step,
                stats.wall_seconds,
                (stop - start) / stats.wall_seconds.max(1e-9),
                out_dir.display()
            );
            Ok(())
        }
        Err(e) => Err(anyhow!(
            "run failed {e}; results up to t = {last_time} s were kept in {} and {}",
            csv_path.display(),
            json_path.display()
        )),
    }
}
