//! The `cosim sweep` command: its arguments, what it prints, its exit code, and the heat map.

use super::run::Options;
use super::spec::Sweep;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

/// Exit codes of `cosim sweep` (also in its `--help`).
pub const EXIT_OK: i32 = 0;
/// A bad sweep file or command line (nothing was run), or the sweep's own files cannot be written.
pub const EXIT_ERROR: i32 = 1;
/// Every case has a result, but some are not `ok`: failed, unstable or not evaluated.
pub const EXIT_CASES_NOT_OK: i32 = 2;

/// The help of the exit codes.
pub const AFTER_HELP: &str = "Exit codes: 0 every case ran to the end with status ok (or terminated by its FMU), whatever its acceptance criteria found (pass/fail is in summary.csv); 1 a bad sweep file or command line (one error naming the key, before any case runs), or the sweep's files cannot be written; 2 every case has a result but some are not ok: failed (an FMU error, a run that failed part-way), unstable (a monitor tripped) or not-evaluated (a selected criterion could not be evaluated); each is recorded in summary.csv with its status and message, and the sweep went on; 130 or 143 interrupted by SIGINT (Ctrl-C) or SIGTERM: the running cases were finished and recorded, no new one was started; run the same command again to finish the rest (a second Ctrl-C quits at once; the cases it cut off are run again next time).";

/// `cosim sweep` arguments.
#[derive(clap::Args, Debug)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct SweepArgs {
    #[command(subcommand)]
    pub command: Option<SweepCommand>,
    /// The sweep file (TOML): base system, factors or a case table, seeds, derived settings,
    /// criteria (README, "Sweeps")
    #[arg(required = true)]
    pub sweep: Option<PathBuf>,
    /// Output directory: cases/<id>/run.json, summary.csv, operability.csv and .png, sweep.json;
    /// default out/<sweep file name>. Cases already complete there (same content hash) are skipped
    #[arg(long, short)]
    pub output: Option<PathBuf>,
    /// Worker threads, each running one case at a time (default: the number of cores)
    #[arg(long, short)]
    pub jobs: Option<usize>,
    /// What to keep of each case besides its run.json: `results` keeps its time series (results.parquet)
    #[arg(long, value_enum)]
    pub keep: Option<Keep>,
    /// Run again the cases recorded as failed (a rerun otherwise skips every recorded case)
    #[arg(long)]
    pub retry_failed: bool,
    /// Hide the progress bar and the summary lines
    #[arg(long)]
    pub quiet: bool,
    /// Validate the sweep file and list the cases without running them: their settings, content
    /// hash and whether --output already holds them done (with --retry-failed, a failed one is not)
    #[arg(long)]
    pub list: bool,
    /// Validate the sweep file and print every file a case reads, one absolute path a line
    /// (the sweep file, its case table, the system file and what it references, the FMUs):
    /// what a runner copies to a machine that does not share this file system
    #[arg(long, conflicts_with = "list")]
    pub files: bool,
    /// For runners that keep one process per worker: read case indices (from 0), one a line, on
    /// standard input, run each case not recorded yet (the FMUs loaded once for all), and answer
    /// each with one JSON line on standard output; end at the end of the input
    #[arg(long, conflicts_with_all = ["list", "files", "shard"])]
    pub serve: bool,
    /// Run only every N-th case from the K-th (K/N, K from 0): several processes or machines
    /// sharing one output folder split the cases; a run without --shard afterwards finds them
    /// done and writes summary.csv (the Dask runner, python/riser_cosim, gives each task one case).
    /// A shard checks the run settings of its own cases only
    #[arg(long, value_parser = parse_shard)]
    pub shard: Option<(usize, usize)>,
}

/// `cosim sweep plot`.
#[derive(clap::Subcommand, Debug)]
pub enum SweepCommand {
    /// Draw the operability diagram of a sweep folder again (operability.png and .csv, and
    /// envelope.png and .csv when x and y are numbers), from its summary.csv and sweep.json
    Plot(PlotArgs),
}

/// `cosim sweep plot` arguments.
#[derive(clap::Args, Debug)]
pub struct PlotArgs {
    /// The sweep's output folder (with summary.csv and sweep.json)
    pub dir: PathBuf,
    /// The setting along the diagram's columns (default: the sweep file's operability.x)
    #[arg(long)]
    pub x: Option<String>,
    /// The setting along its rows (default: operability.y; "" for none)
    #[arg(long)]
    pub y: Option<String>,
    /// One panel per value of this setting (default: operability.panel; "" for none)
    #[arg(long)]
    pub panel: Option<String>,
    /// Where to write the files (default: the sweep folder)
    #[arg(long, short)]
    pub output: Option<PathBuf>,
}

/// Runs `cosim sweep plot`: prints the table and the files written.
pub fn plot(a: &PlotArgs) -> Result<(), String> {
    if !a.dir.is_dir() {
        return Err(format!("{} is not a folder: give the output folder of a cosim sweep (with summary.csv and sweep.json)", a.dir.display()));
    }
    let l = super::plot::layout(&a.dir, a.x.as_deref(), a.y.as_deref(), a.panel.as_deref())?;
    let into = a.output.clone().unwrap_or_else(|| a.dir.clone());
    std::fs::create_dir_all(&into).map_err(|e| format!("cannot create {}: {e}", into.display()))?;
    let w = super::plot::write_all(&a.dir, &l, &into)?;
    print!("{}", w.text);
    for f in &w.files {
        eprintln!("wrote {}", f.display());
    }
    Ok(())
}

fn parse_shard(s: &str) -> Result<(usize, usize), String> {
    let (k, n) = s.split_once('/').ok_or_else(|| format!("'{s}': give the shard as K/N, e.g. 0/4"))?;
    let (k, n): (usize, usize) = (k.trim().parse().map_err(|_| format!("'{s}': K is not a number"))?, n.trim().parse().map_err(|_| format!("'{s}': N is not a number"))?);
    if n == 0 || k >= n {
        return Err(format!("'{s}': K must lie in 0..N and N be at least 1"));
    }
    Ok((k, n))
}

#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq)]
pub enum Keep {
    /// Each case's time series, results.parquet (every recorded variable, units in its metadata)
    Results,
}

/// How `cosim sweep` ended.
pub enum Ended {
    /// An exit code.
    Code(i32),
    /// Interrupted: exit 128 + the signal.
    Interrupted,
}

/// Runs `cosim sweep`; `interrupt` is the Ctrl-C flag (the running cases finish).
pub fn main(a: &SweepArgs, interrupt: Arc<AtomicBool>) -> Result<Ended, String> {
    if a.jobs == Some(0) {
        return Err("--jobs must be at least 1".into());
    }
    if let Some(SweepCommand::Plot(p)) = &a.command {
        plot(p)?;
        return Ok(Ended::Code(EXIT_OK));
    }
    let file = a.sweep.as_ref().ok_or("give a sweep file (TOML) or `plot DIR`")?;
    let sweep = Sweep::load_shard(file, a.shard)?;
    let out = a.output.clone().unwrap_or_else(|| {
        let stem = file.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "sweep".into());
        crate::output::default_output_dir(&stem)
    });
    if a.serve {
        let stdin = std::io::stdin();
        super::run::serve(&sweep, &out, a.keep == Some(Keep::Results), a.retry_failed, stdin.lock(), std::io::stdout().lock(), &interrupt)
            .map_err(|e| format!("cosim sweep --serve: {e}"))?;
        return Ok(if interrupt.load(std::sync::atomic::Ordering::SeqCst) { Ended::Interrupted } else { Ended::Code(EXIT_OK) });
    }
    if a.files {
        for f in &sweep.inputs {
            let f = std::fs::canonicalize(f).or_else(|_| std::path::absolute(f)).unwrap_or_else(|_| f.clone());
            println!("{}", f.display());
        }
        return Ok(Ended::Code(EXIT_OK));
    }
    if a.list {
        let mut w = csv::Writer::from_writer(std::io::stdout());
        let mut h = vec!["case".to_string()];
        h.extend(sweep.columns.iter().cloned());
        h.extend(["hash".into(), "done".into()]);
        w.write_record(&h).map_err(|e| e.to_string())?;
        for c in &sweep.cases {
            let mut r = vec![c.id.clone()];
            r.extend(sweep.columns.iter().map(|n| c.get(n).map(|v| v.text()).unwrap_or_default()));
            r.push(c.hash.clone());
            // whether the output folder already holds it (a rerun would skip it)
            r.push(super::run::done_record(&out, c, a.retry_failed).is_some().to_string());
            w.write_record(&r).map_err(|e| e.to_string())?;
        }
        w.flush().map_err(|e| e.to_string())?;
        return Ok(Ended::Code(EXIT_OK));
    }
    let jobs = a.jobs.unwrap_or_else(|| std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1));
    let o = Options {
        output: out.clone(),
        jobs,
        keep_results: a.keep == Some(Keep::Results),
        retry_failed: a.retry_failed,
        progress: !a.quiet && std::io::stderr().is_terminal(),
        interrupt: Some(interrupt),
        shard: a.shard,
    };
    let r = super::run::run(&sweep, &o)?;
    if !a.quiet {
        eprintln!(
            "{}: {} cases: {} run now, {} done before, {} not ok{}; summary in {}",
            file.display(),
            r.total,
            r.ran,
            r.skipped,
            r.not_ok,
            if r.remaining > 0 { format!(", {} left (run the same command again to finish them)", r.remaining) } else { String::new() },
            out.join("summary.csv").display()
        );
        if let Some(t) = &r.operability {
            eprintln!("cases passing every criterion (passed/completed):\n{t}");
        }
    }
    Ok(if r.interrupted {
        Ended::Interrupted
    } else if r.not_ok > 0 {
        Ended::Code(EXIT_CASES_NOT_OK)
    } else {
        Ended::Code(EXIT_OK)
    })
}
