//! Coupling schemes over an abstract [`Slave`], so that they run and are tested in-process
//! without FMUs.
//!
//! Every scheme uses a fixed communication step h; communication points are t_n = start + n·h
//! (never accumulated). The last step is shortened to end exactly at `stop`.
//!
//! Input approximation ("extrapolation order p"): for each connection the master keeps the
//! source output at the last communication points. When a target steps over [t_n, t_n+1] the
//! master fits the polynomial of degree p through the newest p+1 known points (for Gauss–Seidel
//! the source may already be at t_n+1, then this is interpolation; for the iterated scheme the
//! newest point is the current guess at t_n+1). If the target declares `canInterpolateInputs`
//! and `maxOutputDerivativeOrder > 0`, the master sets the value at t_n and the derivatives
//! (fmi2SetRealInputDerivatives) up to min(p, that order); otherwise it sets the constant equal
//! to the polynomial's mean over the step, which is what a zero-order hold can do best. With
//! p = 0 the newest known value is held (the paper's Gauss–Seidel scheme: the tensioner steps
//! with F_n+1).

mod accel;
mod gauss_seidel;
mod iterated;
mod jacobi;
mod observe;

pub use accel::{Aitken, IqnIls};
pub use gauss_seidel::GaussSeidel;
pub use iterated::Iterated;
pub use jacobi::Jacobi;
pub use observe::{is_recorded_point, Handle, Observation, Watch};

use serde::Serialize;
use std::time::{Duration, Instant};

pub use crate::slave::{Capabilities, Failure, Slave, SlaveError, Value, VarType};

/// A reference to a variable of one slave.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub struct VarRef {
    pub slave: usize,
    pub vr: u32,
}

/// A connection from an output (or calculated parameter) to an input (or parameter).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Link {
    pub from: VarRef,
    pub to: VarRef,
    pub ty: VarType,
}

/// Convergence acceleration for the iterated scheme.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub enum Acceleration {
    /// Plain fixed-point (Picard) iteration.
    None,
    /// Aitken's dynamic relaxation (Irons–Tuck form).
    Aitken,
    /// Interface quasi-Newton with inverse Jacobian from a least-squares model (IQN-ILS,
    /// Degroote et al. 2009).
    IqnIls,
}

/// A coupling scheme.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum Scheme {
    /// Every slave steps from the previous communication point's values (one after another on
    /// this thread).
    Jacobi,
    /// Jacobi with the slaves stepping at the same time, each on a thread of its own (where every
    /// slave allows it, [`Slave::may_step_on_another_thread`]; otherwise as `Jacobi`); the results
    /// are bit-identical to `Jacobi`.
    JacobiParallel,
    /// Slaves step one after another in `order` (indices); later slaves see the earlier
    /// slaves' new outputs.
    GaussSeidel { order: Vec<usize> },
    /// Every step is repeated with FMU-state rollback until the exchanged values converge.
    Iterated { rel_tol: f64, max_iter: u32, acceleration: Acceleration },
}

impl Scheme {
    /// Short name for reports.
    pub fn label(&self) -> String {
        self.algorithm().label()
    }

    /// The [`Algorithm`] that implements this scheme.
    pub fn algorithm(&self) -> Box<dyn Algorithm> {
        match self {
            Scheme::Jacobi => Box::new(Jacobi::default()),
            Scheme::JacobiParallel => Box::new(Jacobi::parallel()),
            Scheme::GaussSeidel { order } => Box::new(GaussSeidel::new(order.clone())),
            Scheme::Iterated { rel_tol, max_iter, acceleration } => Box::new(Iterated::new(*rel_tol, *max_iter, *acceleration)),
        }
    }
}

/// What one communication step of an [`Algorithm`] took.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StepOutcome {
    /// How often the slaves stepped over [t_n, t_n+1] (1 for an explicit scheme).
    pub iterations: u32,
    /// Whether the exchanged values converged (always true for an explicit scheme).
    pub converged: bool,
}

impl StepOutcome {
    /// One pass, nothing to converge.
    pub fn explicit() -> Self {
        StepOutcome { iterations: 1, converged: true }
    }
}

/// A co-simulation algorithm: how the slaves are stepped and fed over one communication step.
///
/// The master owns everything else: the time grid, the exchange history, reading the outputs
/// the algorithm asks for, the observers, the statistics. An algorithm sees the run through a
/// [`StepContext`]: it builds its input plans once in [`Algorithm::prepare`], then for each
/// step sets inputs, steps slaves and reads their outputs through the context. Jacobi,
/// Gauss–Seidel and the iterated scheme are the three implementations here.
pub trait Algorithm {
    /// Short name for reports.
    fn label(&self) -> String;
    /// Whether steps may iterate (their iteration counts are then recorded).
    fn iterates(&self) -> bool {
        false
    }
    /// Checks the system against the algorithm's needs and builds its plans, before the first
    /// step and before any output is read.
    fn prepare(&mut self, cx: &mut StepContext<'_, '_>) -> Result<(), RunError>;
    /// Advances every slave from `t_n` to `t_next = t_n + h`. When it returns, the context's
    /// outputs must hold every slave's outputs at `t_next`.
    fn step(&mut self, cx: &mut StepContext<'_, '_>, t_n: f64, h: f64, t_next: f64) -> Result<StepOutcome, SlaveError>;
}

/// A built input phase (which inputs are set from which outputs, grouped per slave and call);
/// see [`StepContext::input_plan`].
#[derive(Clone, Debug, Default)]
pub struct InputPlan(Vec<InputOp>);

/// The run as an [`Algorithm`] sees it: the slaves (through timed calls), the connections, the
/// exchanged real outputs (`outputs()`, one entry per distinct source) and their history.
pub struct StepContext<'r, 's> {
    timed: &'r mut Timed<'s>,
    links: &'r [Link],
    caps: Vec<Capabilities>,
    src_of_link: Vec<Option<usize>>,
    groups: Vec<SourceGroup>,
    hist: Vec<History>,
    y: Vec<f64>,
    extrapolation: u32,
}

impl<'r, 's> StepContext<'r, 's> {
    pub fn n_slaves(&self) -> usize {
        self.timed.slaves.len()
    }
    pub fn slave_name(&self, i: usize) -> &str {
        self.timed.slaves[i].name()
    }
    pub fn capabilities(&self, i: usize) -> Capabilities {
        self.caps[i]
    }
    pub fn links(&self) -> &'r [Link] {
        self.links
    }
    /// The input approximation order of the run (0, 1 or 2).
    pub fn extrapolation(&self) -> u32 {
        self.extrapolation
    }
    /// Number of exchanged real outputs.
    pub fn n_outputs(&self) -> usize {
        self.y.len()
    }
    /// The exchanged real outputs as last read.
    pub fn outputs(&self) -> &[f64] {
        &self.y
    }
    /// Largest magnitude output `k` has had: its scale for relative tests.
    pub fn nominal(&self, k: usize) -> f64 {
        self.hist[k].nominal
    }
    /// Polynomial (c0 + c1·s + c2·s², s = t − t_n) of degree ≤ `order` through the history of
    /// output `k` up to t_n.
    pub fn polynomial(&self, k: usize, order: u32, t_n: f64) -> [f64; 3] {
        self.hist[k].polynomial(order, t_n, None)
    }
    /// Builds the input phase for the links `which`, in that order, with approximation order
    /// `order`; `newest(link)` says whether the link's source value at t_n+1 is known when the
    /// phase runs (it then enters the polynomial).
    pub fn input_plan(&self, which: impl Iterator<Item = usize>, order: u32, newest: impl Fn(&Link) -> bool) -> InputPlan {
        InputPlan(input_plan(self.links, which, &self.src_of_link, &self.caps, order, newest))
    }
    /// Runs an input phase over [t_n, t_n + h]; with `t_next`, the current outputs are the values
    /// at t_next for the links whose source is newest.
    pub fn apply_inputs(&mut self, plan: &mut InputPlan, order: u32, t_n: f64, h: f64, t_next: Option<f64>) -> Result<(), SlaveError> {
        let newest = t_next.map(|t| (t, &self.y[..]));
        apply_inputs(self.timed, &mut plan.0, self.links, &self.hist, order, t_n, h, newest)
    }
    /// As [`StepContext::apply_inputs`], with `guess` as the values at t_next.
    pub fn apply_inputs_guess(&mut self, plan: &mut InputPlan, order: u32, t_n: f64, h: f64, t_next: f64, guess: &[f64]) -> Result<(), SlaveError> {
        apply_inputs(self.timed, &mut plan.0, self.links, &self.hist, order, t_n, h, Some((t_next, guess)))
    }
    /// fmi2DoStep of slave `i`.
    pub fn do_step(&mut self, i: usize, t: f64, h: f64, no_rollback: bool) -> Result<(), SlaveError> {
        self.timed.do_step(i, t, h, no_rollback)
    }
    /// Whether every slave may be stepped on a thread other than the run's.
    pub fn all_may_step_on_another_thread(&self) -> bool {
        self.timed.slaves.iter().all(|s| s.may_step_on_another_thread())
    }
    /// fmi2DoStep of every slave at the same time: slave 0 on this thread, slave i ≥ 1 on worker
    /// i − 1 of `pool` (which has n − 1 workers). Returns when all have stepped; the error of the
    /// lowest-numbered slave that failed, if any (all slaves step, also when one fails).
    pub fn do_steps_parallel(&mut self, pool: &StepPool, t: f64, h: f64, no_rollback: bool) -> Result<(), SlaveError> {
        let n = self.n_slaves();
        debug_assert_eq!(pool.workers.len() + 1, n);
        let timing = self.timed.timing;
        let mut started = 1;
        for i in 1..n {
            self.timed.stats[i].do_step_calls += 1;
            let slave = SlavePtr(self.timed.slaves[i].as_mut() as *mut dyn Slave);
            if !pool.start(i - 1, slave, t, h, no_rollback, timing) {
                break;
            }
            started += 1;
        }
        let mut first = self.timed.do_step(0, t, h, no_rollback).err();
        if started < n && first.is_none() {
            first = Some(SlaveError::new(self.timed.slaves[started].name().to_string(), "fmi2DoStep", "its stepping thread ended in a panic"));
        }
        for i in 1..started {
            // every job is waited for before the slaves are touched again (SlavePtr's contract)
            match pool.finish(i - 1) {
                Some((r, seconds)) => {
                    self.timed.stats[i].do_step_seconds += self.timed.weight * seconds;
                    if first.is_none() {
                        first = r.err();
                    }
                }
                None => {
                    if first.is_none() {
                        first = Some(SlaveError::new(self.timed.slaves[i].name().to_string(), "fmi2DoStep", "its stepping thread ended in a panic"));
                    }
                }
            }
        }
        first.map_or(Ok(()), Err)
    }
    /// Reads the exchanged outputs of every slave, or of slave `only`, into `outputs()`.
    pub fn read_outputs(&mut self, only: Option<usize>) -> Result<(), SlaveError> {
        read_sources(self.timed, &mut self.groups, &mut self.y, only)
    }
    /// fmi2GetFMUstate of slave `i` into its snapshot slot.
    pub fn save_state(&mut self, i: usize) -> Result<(), SlaveError> {
        self.timed.call(i, |s| s.save_state())
    }
    /// fmi2SetFMUstate of slave `i` from its snapshot (counted as a rollback).
    pub fn restore_state(&mut self, i: usize) -> Result<(), SlaveError> {
        self.timed.call(i, |s| s.restore_state())?;
        self.timed.stats[i].rollbacks += 1;
        Ok(())
    }
}

/// Settings of one run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RunConfig {
    pub scheme: Scheme,
    /// Polynomial order of the input approximation (0, 1 or 2).
    pub extrapolation: u32,
    pub start: f64,
    pub stop: f64,
    pub step: f64,
}

/// The most communication steps one run may take. At the master's own cost (well under a
/// microsecond a step) this is minutes of overhead alone; every real FMU costs far more, so a
/// larger count is a mistake in the settings (a step of 1e-12 s, a stop of 1e300), not a run.
pub const MAX_STEPS: u64 = 1_000_000_000;

impl RunConfig {
    /// Checks the time settings and returns the number of communication steps: the one count
    /// that both the stepping and the recorder use. The last step is shortened to land on
    /// `stop` unless the span is a whole number of steps (to 1e-9 relative).
    pub fn validate(&self) -> Result<u64, String> {
        if let Scheme::Iterated { rel_tol, max_iter, .. } = &self.scheme {
            check_iterated(*rel_tol, *max_iter)?;
        }
        step_count(self.start, self.stop, self.step, self.extrapolation)
    }
}

/// The most iterations per step the iterated scheme may be given.
pub const MAX_ITERATIONS: u32 = 1000;

/// Checks the settings of the iterated scheme: a positive, finite relative tolerance and an
/// iteration limit in [1, [`MAX_ITERATIONS`]].
pub fn check_iterated(rel_tol: f64, max_iter: u32) -> Result<(), String> {
    if !(rel_tol > 0.0 && rel_tol.is_finite()) {
        return Err(format!("the iterated scheme's tolerance must be a positive number, got {rel_tol}"));
    }
    if !(1..=MAX_ITERATIONS).contains(&max_iter) {
        return Err(format!("the iterated scheme's iteration limit must lie in [1, {MAX_ITERATIONS}], got {max_iter}"));
    }
    Ok(())
}

/// See [`RunConfig::validate`].
pub fn step_count(start: f64, stop: f64, step: f64, extrapolation: u32) -> Result<u64, String> {
    if !start.is_finite() || !stop.is_finite() {
        return Err(format!("start and stop times must be finite numbers, got start {start} and stop {stop}"));
    }
    if !(step > 0.0 && step.is_finite()) {
        return Err(format!("the communication step must be a positive number, got {step}"));
    }
    if !(stop > start) {
        return Err(format!("stop time {stop} must be after start time {start}"));
    }
    if extrapolation > 2 {
        return Err(format!("extrapolation order {extrapolation} is not supported; use 0, 1 or 2"));
    }
    let span = stop - start;
    if !span.is_finite() {
        return Err(format!("the span from {start} to {stop} s is not a finite number of seconds"));
    }
    let ratio = span / step;
    if !(ratio <= MAX_STEPS as f64) {
        return Err(format!(
            "{} s in steps of {} s is {ratio:.3e} steps, more than the limit of {MAX_STEPS}; use a larger --step or a shorter span",
            readable(span),
            readable(step)
        ));
    }
    let n = ratio.round();
    let n = if (n * step - span).abs() <= 1e-9 * span.abs().max(step) { n as u64 } else { ratio.ceil() as u64 };
    Ok(n.max(1))
}

/// A number as a person reads it: plain in [1e-4, 1e7), in scientific notation otherwise.
pub fn readable(x: f64) -> String {
    if x == 0.0 || (1e-4..1e7).contains(&x.abs()) { format!("{x}") } else { format!("{x:e}") }
}

/// A simulated time as messages print it: rounded to the nanosecond, far below any communication
/// step, and written in the shortest form that reads back as that value, so a grid point
/// `start + n·step` prints as -2.45, not -2.4499999999999993. Only for text: results.csv and the
/// numbers of run.json keep the exact value.
pub fn time_text(t: f64) -> String {
    // beyond 2^53 ns (about 104 days) the nanosecond grid is coarser than an f64: print as is
    if !t.is_finite() || t.abs() >= 9.0e6 {
        return format!("{t}");
    }
    let r = (t * 1e9).round() / 1e9;
    format!("{}", if r == 0.0 { 0.0 } else { r })
}

/// Where and why a run stopped early.
#[derive(Clone, Debug, thiserror::Error)]
pub enum RunError {
    #[error("at t = {} s: {source}", time_text(*time))]
    Slave { time: f64, source: SlaveError },
    #[error("at t = {} s: writing results failed: {message}", time_text(*time))]
    Observer { time: f64, message: String },
    #[error("invalid run settings: {0}")]
    Config(String),
}

impl RunError {
    /// Simulated time at which the run failed, if it is known.
    pub fn time(&self) -> Option<f64> {
        match self {
            RunError::Slave { time, .. } | RunError::Observer { time, .. } => Some(*time),
            RunError::Config(_) => None,
        }
    }
}

/// Per-slave call statistics.
#[derive(Clone, Debug, Default, Serialize)]
pub struct SlaveStats {
    pub name: String,
    pub do_step_calls: u64,
    pub do_step_seconds: f64,
    /// Time spent in all other calls (get/set, state save/restore).
    pub other_call_seconds: f64,
    pub rollbacks: u64,
}

/// Statistics of a run.
#[derive(Clone, Debug, Default, Serialize)]
pub struct RunStats {
    pub steps: u64,
    pub slaves: Vec<SlaveStats>,
    /// Iterated scheme: total, maximum and mean iterations per step, and steps that hit the
    /// iteration limit without converging.
    pub iterations_total: u64,
    pub iterations_max: u32,
    pub iterations_mean: f64,
    pub steps_not_converged: u64,
    pub wall_seconds: f64,
    /// CPU time of the thread that ran the loop, over the same span as `wall_seconds` (Linux; None
    /// elsewhere): unlike the wall time it leaves out the time the thread waited for a core, so
    /// it measures the loop's cost on a machine shared with other work (docs/benchmarks.md).
    pub loop_cpu_seconds: Option<f64>,
    /// Time spent in observers (result recording).
    pub observer_seconds: f64,
    /// Wall time minus time inside slave calls and observers: the master's own overhead.
    pub master_overhead_seconds: f64,
}

/// Step-level information handed to the observer.
#[derive(Clone, Copy, Debug)]
pub struct StepInfo {
    pub time: f64,
    pub step_index: u64,
    /// Iterations of the iterated scheme in the step that ended here (1 for explicit schemes,
    /// 0 at the initial point).
    pub iterations: u32,
}

/// Timing wrapper around the slaves.
/// Every FMU call goes through here for the per-instance statistics. Reading the clock costs about
/// as much as a whole get/set call into our FMUs, so in the step loop the calls are timed on every
/// `TIMING_SAMPLE`-th communication step only and weighted by it (a systematic sample of a
/// periodic load; initialisation and the first steps are always timed). With 64 the timers cost
/// ≈ 0.04 µs per step less than with 8 (two coupled oscillator FMUs, docs/benchmarks.md), and an
/// 88 000-step run still times 1375 steps. On a timed step the clock reads partly fall inside
/// the timed intervals, so for very short calls the call times are slightly overestimated and the
/// overhead (a difference) underestimated: the oscillator benchmark measures it without timers.
struct Timed<'s> {
    slaves: &'s mut [Box<dyn Slave>],
    stats: Vec<SlaveStats>,
    /// Whether the current step is timed, and the weight of its timings.
    timing: bool,
    weight: f64,
}

const TIMING_SAMPLE: u64 = 64;

impl<'s> Timed<'s> {
    fn new(slaves: &'s mut [Box<dyn Slave>]) -> Self {
        let stats = slaves.iter().map(|s| SlaveStats { name: s.name().to_string(), ..Default::default() }).collect();
        Timed { slaves, stats, timing: true, weight: 1.0 }
    }

    /// Select whether step `n` of the loop is timed.
    fn sample_step(&mut self, n: u64, n_steps: u64) {
        if n_steps < 16 * TIMING_SAMPLE {
            self.timing = true;
            self.weight = 1.0;
        } else {
            self.timing = n % TIMING_SAMPLE == 0;
            self.weight = TIMING_SAMPLE as f64;
        }
    }

    fn call<T>(
        &mut self,
        i: usize,
        f: impl FnOnce(&mut dyn Slave) -> Result<T, SlaveError>,
    ) -> Result<T, SlaveError> {
        if !self.timing {
            return f(self.slaves[i].as_mut());
        }
        let t0 = Instant::now();
        let r = f(self.slaves[i].as_mut());
        self.stats[i].other_call_seconds += self.weight * t0.elapsed().as_secs_f64();
        r
    }

    fn do_step(&mut self, i: usize, t: f64, h: f64, no_rollback: bool) -> Result<(), SlaveError> {
        self.stats[i].do_step_calls += 1;
        if !self.timing {
            return self.slaves[i].do_step(t, h, no_rollback);
        }
        let t0 = Instant::now();
        let r = self.slaves[i].do_step(t, h, no_rollback);
        self.stats[i].do_step_seconds += self.weight * t0.elapsed().as_secs_f64();
        r
    }

    fn total_call_seconds(&self) -> f64 {
        self.stats.iter().map(|s| s.do_step_seconds + s.other_call_seconds).sum()
    }
}

/// A slave handed to a worker thread for one fmi2DoStep.
struct SlavePtr(*mut dyn Slave);

// SAFETY: a SlavePtr goes to one worker with one job, and `StepContext::do_steps_parallel`, which
// holds the `&mut` borrow of every slave for the whole call, waits for that job's answer before it
// returns: no other thread touches the slave meanwhile, and the worker does not keep the pointer.
// Only slaves that allow it are handed over (`Slave::may_step_on_another_thread`): FMI 2.0 lets
// different instances be called from different threads, one call per instance at a time.
unsafe impl Send for SlavePtr {}

struct PoolJob {
    slave: SlavePtr,
    t: f64,
    h: f64,
    no_rollback: bool,
    timing: bool,
}

struct PoolWorker {
    jobs: Option<std::sync::mpsc::SyncSender<PoolJob>>,
    done: std::sync::mpsc::Receiver<(Result<(), SlaveError>, f64)>,
    handle: Option<std::thread::JoinHandle<()>>,
}

/// Worker threads for parallel Jacobi, one per slave after the first, alive for one run. The
/// hand-off is a channel, polled briefly before it blocks ([`recv_soon`]): a pure spin starves
/// the thread it waits for on a machine whose cores are all busy, a pure block pays a wake-up
/// on every step (docs/benchmarks.md).
pub struct StepPool {
    workers: Vec<PoolWorker>,
}

impl StepPool {
    /// `n` worker threads.
    pub fn new(n: usize) -> std::io::Result<StepPool> {
        let mut workers = Vec::with_capacity(n);
        for k in 0..n {
            let (jobs, job_rx) = std::sync::mpsc::sync_channel::<PoolJob>(1);
            let (done_tx, done) = std::sync::mpsc::sync_channel(1);
            let handle = std::thread::Builder::new().name(format!("cosim-step-{}", k + 1)).spawn(move || {
                while let Some(job) = recv_soon(&job_rx) {
                    let t0 = job.timing.then(Instant::now);
                    // SAFETY: see SlavePtr: the run's thread waits for this answer and does not
                    // touch the slave meanwhile.
                    let r = unsafe { (*job.slave.0).do_step(job.t, job.h, job.no_rollback) };
                    let seconds = t0.map_or(0.0, |t| t.elapsed().as_secs_f64());
                    if done_tx.send((r, seconds)).is_err() {
                        break;
                    }
                }
            })?;
            workers.push(PoolWorker { jobs: Some(jobs), done, handle: Some(handle) });
        }
        Ok(StepPool { workers })
    }

    /// Hands `slave` to worker `k` for one fmi2DoStep; false when the worker is gone.
    fn start(&self, k: usize, slave: SlavePtr, t: f64, h: f64, no_rollback: bool, timing: bool) -> bool {
        self.workers[k].jobs.as_ref().is_some_and(|j| j.send(PoolJob { slave, t, h, no_rollback, timing }).is_ok())
    }

    /// Waits for worker `k`'s answer; None when the worker is gone (it panicked).
    fn finish(&self, k: usize) -> Option<(Result<(), SlaveError>, f64)> {
        recv_soon(&self.workers[k].done)
    }
}

/// Polls before it sleeps: a wake-up from a blocking receive costs tens of microseconds on an
/// idle machine (the core has gone to sleep), more than a step of a small FMU; the polls (about
/// 10 µs in all) catch an answer that comes soon, the blocking receive one that does not, so
/// that a waiting thread does not take a core from the others on a loaded machine.
fn recv_soon<T>(rx: &std::sync::mpsc::Receiver<T>) -> Option<T> {
    for _ in 0..POLLS {
        match rx.try_recv() {
            Ok(v) => return Some(v),
            Err(std::sync::mpsc::TryRecvError::Empty) => std::hint::spin_loop(),
            Err(std::sync::mpsc::TryRecvError::Disconnected) => return None,
        }
    }
    rx.recv().ok()
}

/// Polls of [`recv_soon`] before it blocks.
const POLLS: u32 = 4000;

impl Drop for StepPool {
    fn drop(&mut self) {
        for w in &mut self.workers {
            // closing the job channel ends the worker's loop
            w.jobs = None;
            if let Some(h) = w.handle.take() {
                let _ = h.join();
            }
        }
    }
}

/// Polynomial (degree ≤ 2) in s = t − t_n through the given points, as coefficients
/// c0 + c1·s + c2·s² (Newton divided differences, expanded).
pub fn fit_polynomial(points: &[(f64, f64)], t_n: f64) -> [f64; 3] {
    match points.len() {
        0 => [0.0; 3],
        1 => [points[0].1, 0.0, 0.0],
        2 => {
            let (s0, y0) = (points[0].0 - t_n, points[0].1);
            let (s1, y1) = (points[1].0 - t_n, points[1].1);
            let d1 = (y1 - y0) / (s1 - s0);
            [y0 - d1 * s0, d1, 0.0]
        }
        _ => {
            let p = &points[points.len() - 3..];
            let (s0, y0) = (p[0].0 - t_n, p[0].1);
            let (s1, y1) = (p[1].0 - t_n, p[1].1);
            let (s2, y2) = (p[2].0 - t_n, p[2].1);
            let d01 = (y1 - y0) / (s1 - s0);
            let d12 = (y2 - y1) / (s2 - s1);
            let d012 = (d12 - d01) / (s2 - s0);
            // y = y0 + d01 (s − s0) + d012 (s − s0)(s − s1)
            let c2 = d012;
            let c1 = d01 - d012 * (s0 + s1);
            let c0 = y0 - d01 * s0 + d012 * s0 * s1;
            [c0, c1, c2]
        }
    }
}

/// History of one exchanged real output at the last three communication points (a fixed
/// array: nothing is allocated in the step loop).
#[derive(Clone, Copy, Debug, Default)]
struct History {
    points: [(f64, f64); 3],
    len: usize,
    /// Largest magnitude seen: the scale for relative convergence tests.
    nominal: f64,
}

impl History {
    fn push(&mut self, t: f64, y: f64) {
        if self.len == 3 {
            self.points.copy_within(1.., 0);
            self.points[2] = (t, y);
        } else {
            self.points[self.len] = (t, y);
            self.len += 1;
        }
        if y.is_finite() {
            self.nominal = self.nominal.max(y.abs());
        }
    }

    /// The newest known value (0 before the first point, as the fit of no points).
    fn newest(&self) -> f64 {
        if self.len == 0 { 0.0 } else { self.points[self.len - 1].1 }
    }

    /// Polynomial of degree ≤ `order` through the newest known points, optionally with an extra
    /// newest point (t_n+1 value known or guessed).
    fn polynomial(&self, order: u32, t_n: f64, extra: Option<(f64, f64)>) -> [f64; 3] {
        let mut pts = [(0.0, 0.0); 4];
        pts[..self.len].copy_from_slice(&self.points[..self.len]);
        let mut n = self.len;
        if let Some(e) = extra {
            pts[n] = e;
            n += 1;
        }
        let k = (order as usize + 1).min(n);
        fit_polynomial(&pts[n - k..n], t_n)
    }
}

/// The coupled system: slaves, connections, and the exchange state of a run.
pub struct Coupling {
    pub slaves: Vec<Box<dyn Slave>>,
    pub links: Vec<Link>,
    /// Connections from calculated parameters to parameters, resolved in initialization.
    pub parameter_links: Vec<Link>,
}

/// Indices of the unique real sources among the links, and for each link its source index.
fn real_sources(links: &[Link]) -> (Vec<VarRef>, Vec<Option<usize>>) {
    let mut sources: Vec<VarRef> = Vec::new();
    let mut map = Vec::with_capacity(links.len());
    for l in links {
        if l.ty == VarType::Real {
            let idx = match sources.iter().position(|s| *s == l.from) {
                Some(i) => i,
                None => {
                    sources.push(l.from);
                    sources.len() - 1
                }
            };
            map.push(Some(idx));
        } else {
            map.push(None);
        }
    }
    (sources, map)
}

/// Order in which Gauss–Seidel steps the slaves when none is given: a topological order of the
/// connection graph; within a cycle the slave listed first in the system goes first (the
/// scenario files list the riser first, as in the paper).
pub fn dependency_order(n_slaves: usize, links: &[Link]) -> Vec<usize> {
    let mut remaining: Vec<usize> = (0..n_slaves).collect();
    let mut order = Vec::with_capacity(n_slaves);
    while !remaining.is_empty() {
        // a slave none of whose inputs comes from a remaining other slave
        let free = remaining.iter().copied().find(|&s| {
            !links.iter().any(|l| l.to.slave == s && l.from.slave != s && remaining.contains(&l.from.slave))
        });
        let pick = free.unwrap_or(remaining[0]);
        order.push(pick);
        remaining.retain(|&s| s != pick);
    }
    order
}

impl Coupling {
    /// Initialization as the standard prescribes: setup experiment, set the given start and
    /// parameter values, enter initialization mode on all, propagate parameter links and
    /// connections until the values no longer change (at most 50 sweeps), exit initialization.
    pub fn initialize(
        &mut self,
        start: f64,
        stop: Option<f64>,
        values: &[(VarRef, Value)],
    ) -> Result<(), RunError> {
        let err = |source| RunError::Slave { time: start, source };
        for s in self.slaves.iter_mut() {
            s.setup_experiment(start, stop).map_err(err)?;
        }
        for (r, v) in values {
            self.slaves[r.slave].set_value(r.vr, v).map_err(err)?;
        }
        for s in self.slaves.iter_mut() {
            s.enter_initialization_mode().map_err(err)?;
        }
        let all: Vec<Link> = self.parameter_links.iter().chain(self.links.iter()).copied().collect();
        let mut last: Vec<Option<Value>> = vec![None; all.len()];
        for _sweep in 0..50 {
            let mut changed = false;
            for (i, l) in all.iter().enumerate() {
                let v = self.slaves[l.from.slave].get_value(l.from.vr, l.ty).map_err(err)?;
                if last[i].as_ref() != Some(&v) {
                    changed = true;
                    self.slaves[l.to.slave].set_value(l.to.vr, &v).map_err(err)?;
                    last[i] = Some(v);
                }
            }
            if !changed {
                break;
            }
        }
        for s in self.slaves.iter_mut() {
            s.exit_initialization_mode().map_err(err)?;
        }
        Ok(())
    }

    /// Runs from `cfg.start` to `cfg.stop`. The observer is called after initialization (at
    /// `start`) and after every communication step; a failure keeps what the observer has
    /// already received and returns the failing call with its time.
    pub fn run(
        &mut self,
        cfg: &RunConfig,
        observer: &mut SlavesObserver<'_>,
    ) -> (RunStats, Result<(), RunError>) {
        self.run_any(cfg, &Watch::new(), ObserverFn::Slaves(observer))
    }

    /// As [`Coupling::run`], with read-only observers: after initialization and after every
    /// step the variables in `watch` are read once (grouped, and copied from the exchange where
    /// it has just read them) and `observer` sees only that [`Observation`].
    pub fn run_observed(
        &mut self,
        cfg: &RunConfig,
        watch: &Watch,
        observer: &mut dyn FnMut(StepInfo, &Observation) -> Result<(), String>,
    ) -> (RunStats, Result<(), RunError>) {
        self.run_any(cfg, watch, ObserverFn::Cached(observer))
    }

    fn run_any(&mut self, cfg: &RunConfig, watch: &Watch, mut observer: ObserverFn<'_>) -> (RunStats, Result<(), RunError>) {
        let wall0 = Instant::now();
        let cpu0 = thread_cpu_seconds();
        let mut observer_time = Duration::ZERO;
        let links = self.links.clone();
        let mut timed = Timed::new(&mut self.slaves);
        let mut stats = RunStats::default();
        let mut iterations: Vec<u32> = Vec::new();
        let result = run_inner(cfg, &links, &mut timed, watch, &mut observer, &mut observer_time, &mut stats, &mut iterations);
        stats.slaves = timed.stats.clone();
        stats.wall_seconds = wall0.elapsed().as_secs_f64();
        stats.loop_cpu_seconds = cpu0.zip(thread_cpu_seconds()).map(|(a, b)| b - a);
        stats.observer_seconds = observer_time.as_secs_f64();
        stats.master_overhead_seconds =
            (stats.wall_seconds - timed.total_call_seconds() - stats.observer_seconds).max(0.0);
        stats.iterations_total = iterations.iter().map(|&i| i as u64).sum();
        stats.iterations_max = iterations.iter().copied().max().unwrap_or(0);
        stats.iterations_mean =
            if iterations.is_empty() { 0.0 } else { stats.iterations_total as f64 / iterations.len() as f64 };
        (stats, result)
    }
}

/// CPU time consumed so far by the calling thread (CLOCK_THREAD_CPUTIME_ID), in seconds.
#[cfg(target_os = "linux")]
pub fn thread_cpu_seconds() -> Option<f64> {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: clock_gettime writes one timespec into a valid, exclusively borrowed struct.
    let r = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    (r == 0).then_some(ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9)
}

/// CPU time of the calling thread: not measured on this platform.
#[cfg(not(target_os = "linux"))]
pub fn thread_cpu_seconds() -> Option<f64> {
    None
}

/// One entry of an [`InputGroup`]: the source whose polynomial feeds the input, and whether
/// the point at t_n+1 is known (Gauss–Seidel: the source has already stepped; iterated: the
/// current guess).
#[derive(Clone, Copy, Debug)]
struct GroupEntry {
    source: usize,
    newest: bool,
}

/// Real inputs of one target slave set together: one fmi2SetReal call and, when the target
/// takes input derivatives, one fmi2SetRealInputDerivatives call. The buffers are allocated
/// once, before the loop.
#[derive(Clone, Debug)]
struct InputGroup {
    target: usize,
    entries: Vec<GroupEntry>,
    vrs: Vec<u32>,
    values: Vec<f64>,
    /// Highest derivative set (0: zero-order hold of the polynomial's mean); the derivative
    /// arrays hold `deriv_order` entries per input: orders 1 (and 2).
    deriv_order: usize,
    der_vrs: Vec<u32>,
    der_orders: Vec<i32>,
    der_values: Vec<f64>,
}

/// One operation of the input phase of a step.
#[derive(Clone, Debug)]
enum InputOp {
    Real(InputGroup),
    /// A non-real link (index into the links): zero-order hold of the newest source value.
    Discrete(usize),
}

/// The input phase for the links `which` (in that order), built once before the loop.
///
/// The real inputs of one target are merged into one group. A discrete link reads an output
/// of its source slave, which may depend on that slave's inputs (direct feedthrough), so the
/// pending group of that slave is emitted before the read: every read sees exactly the inputs
/// that precede it in link order, as when each link is set with its own call. The other groups
/// follow at the end, in order of first appearance. Only the order in which *distinct* inputs
/// of one FMU are set changes, which has no effect on an FMI 2.0 slave (a set only stores the
/// value until the next doStep or get); the values are computed by the same expressions, so
/// the results are bit-identical to setting link by link.
fn input_plan(
    links: &[Link],
    which: impl Iterator<Item = usize>,
    src_of_link: &[Option<usize>],
    caps: &[Capabilities],
    order: u32,
    newest: impl Fn(&Link) -> bool,
) -> Vec<InputOp> {
    let mut ops = Vec::new();
    let mut pending: Vec<InputGroup> = Vec::new();
    for li in which {
        let l = &links[li];
        match src_of_link[li] {
            Some(k) => {
                let gi = match pending.iter().position(|g| g.target == l.to.slave) {
                    Some(gi) => gi,
                    None => {
                        // FMI 2.0 §4.2.1: canInterpolateInputs alone says that
                        // fmi2SetRealInputDerivatives has an effect (maxOutputDerivativeOrder is
                        // about fmi2GetRealOutputDerivatives and does not limit inputs).
                        let cap = caps[l.to.slave];
                        let deriv_order = if order == 0 || !cap.can_interpolate_inputs { 0 } else { order.min(2) as usize };
                        pending.push(InputGroup {
                            target: l.to.slave,
                            entries: Vec::new(),
                            vrs: Vec::new(),
                            values: Vec::new(),
                            deriv_order,
                            der_vrs: Vec::new(),
                            der_orders: Vec::new(),
                            der_values: Vec::new(),
                        });
                        pending.len() - 1
                    }
                };
                let g = &mut pending[gi];
                g.entries.push(GroupEntry { source: k, newest: newest(l) });
                g.vrs.push(l.to.vr);
                g.values.push(0.0);
                for d in 1..=g.deriv_order {
                    g.der_vrs.push(l.to.vr);
                    g.der_orders.push(d as i32);
                    g.der_values.push(0.0);
                }
            }
            None => {
                if let Some(gi) = pending.iter().position(|g| g.target == l.from.slave) {
                    ops.push(InputOp::Real(pending.remove(gi)));
                }
                ops.push(InputOp::Discrete(li));
            }
        }
    }
    ops.extend(pending.into_iter().map(InputOp::Real));
    ops
}

/// Runs an input phase: each real input from its source polynomial of degree ≤ `order` over a
/// step [t_n, t_n + h] (with the point at t_n+1 from `newest` for the entries that have one),
/// each discrete input from its source's current value.
#[allow(clippy::too_many_arguments)]
fn apply_inputs(
    timed: &mut Timed<'_>,
    ops: &mut [InputOp],
    links: &[Link],
    hist: &[History],
    order: u32,
    t_n: f64,
    h: f64,
    newest: Option<(f64, &[f64])>,
) -> Result<(), SlaveError> {
    for op in ops.iter_mut() {
        match op {
            InputOp::Real(g) => {
                let d = g.deriv_order;
                if order == 0 {
                    // zero-order hold of the newest known value: the general path below fits the
                    // polynomial [y, 0, 0] and takes its mean y + 0·h/2 + 0·h²/3, which is y + 0.0
                    // in floating point (h > 0); written out here for the cost (a profile of
                    // the Reference-FMU benchmark had this loop at an eighth of the master's
                    // samples), with the same result bit for bit (-0.0 becomes +0.0 both ways)
                    for (j, e) in g.entries.iter().enumerate() {
                        let y = match newest {
                            Some((_, v)) if e.newest => v[e.source],
                            _ => hist[e.source].newest(),
                        };
                        g.values[j] = y + 0.0;
                    }
                } else {
                    for (j, e) in g.entries.iter().enumerate() {
                        let extra = match newest {
                            Some((t, v)) if e.newest => Some((t, v[e.source])),
                            _ => None,
                        };
                        let c = hist[e.source].polynomial(order, t_n, extra);
                        if d == 0 {
                            // zero-order hold: the polynomial's mean over [t_n, t_n + h]
                            g.values[j] = c[0] + c[1] * h / 2.0 + c[2] * h * h / 3.0;
                        } else {
                            g.values[j] = c[0];
                            g.der_values[j * d] = c[1];
                            if d >= 2 {
                                g.der_values[j * d + 1] = 2.0 * c[2];
                            }
                        }
                    }
                }
                let g = &*g;
                timed.call(g.target, |s| s.set_real(&g.vrs, &g.values))?;
                if d > 0 {
                    timed.call(g.target, |s| s.set_real_input_derivatives(&g.der_vrs, &g.der_orders, &g.der_values))?;
                }
            }
            InputOp::Discrete(li) => {
                let l = &links[*li];
                let v = timed.call(l.from.slave, |s| s.get_value(l.from.vr, l.ty))?;
                timed.call(l.to.slave, |s| s.set_value(l.to.vr, &v))?;
            }
        }
    }
    Ok(())
}

/// The real sources of one slave, read with one fmi2GetReal call into `buf` and scattered to
/// their indices in the exchange vector.
#[derive(Clone, Debug)]
struct SourceGroup {
    slave: usize,
    vrs: Vec<u32>,
    idx: Vec<usize>,
    buf: Vec<f64>,
}

fn source_groups(sources: &[VarRef]) -> Vec<SourceGroup> {
    let mut groups: Vec<SourceGroup> = Vec::new();
    for (k, s) in sources.iter().enumerate() {
        let gi = match groups.iter().position(|g| g.slave == s.slave) {
            Some(gi) => gi,
            None => {
                groups.push(SourceGroup { slave: s.slave, vrs: Vec::new(), idx: Vec::new(), buf: Vec::new() });
                groups.len() - 1
            }
        };
        groups[gi].vrs.push(s.vr);
        groups[gi].idx.push(k);
        groups[gi].buf.push(0.0);
    }
    groups
}

/// Reads the sources of every slave (or of `only_slave`) into `y`.
fn read_sources(timed: &mut Timed<'_>, groups: &mut [SourceGroup], y: &mut [f64], only_slave: Option<usize>) -> Result<(), SlaveError> {
    for g in groups.iter_mut() {
        if only_slave.map_or(true, |s| s == g.slave) {
            let (vrs, buf) = (&g.vrs, &mut g.buf);
            timed.call(g.slave, |s| s.get_real(vrs, buf))?;
            for (&k, &v) in g.idx.iter().zip(&g.buf) {
                y[k] = v;
            }
        }
    }
    Ok(())
}

/// What the step loop calls after initialization and after each communication step.
/// An observer that reads the slaves itself.
pub type SlavesObserver<'o> = dyn FnMut(StepInfo, &mut [Box<dyn Slave>]) -> Result<(), String> + 'o;

enum ObserverFn<'o> {
    /// The observer reads the slaves itself ([`Coupling::run`]).
    Slaves(&'o mut SlavesObserver<'o>),
    /// The observer reads the watched values only ([`Coupling::run_observed`]).
    Cached(&'o mut dyn FnMut(StepInfo, &Observation) -> Result<(), String>),
}

#[allow(clippy::too_many_arguments)]
fn run_inner(
    cfg: &RunConfig,
    links: &[Link],
    timed: &mut Timed<'_>,
    watch: &Watch,
    observer: &mut ObserverFn<'_>,
    observer_time: &mut Duration,
    stats: &mut RunStats,
    iterations: &mut Vec<u32>,
) -> Result<(), RunError> {
    let h = cfg.step;
    let n_steps = cfg.validate().map_err(RunError::Config)?;
    let caps: Vec<Capabilities> = timed.slaves.iter().map(|s| s.capabilities()).collect();
    let (sources, src_of_link) = real_sources(links);
    let groups = source_groups(&sources);
    let (mut observe_plan, mut observation) = observe::ObservePlan::new(watch, &sources);
    let mut algorithm = cfg.scheme.algorithm();
    let mut cx = StepContext {
        timed,
        links,
        caps,
        src_of_link,
        groups,
        hist: vec![History::default(); sources.len()],
        y: vec![0.0; sources.len()],
        extrapolation: cfg.extrapolation,
    };
    algorithm.prepare(&mut cx)?;

    let t0 = cfg.start;
    cx.read_outputs(None).map_err(|source| RunError::Slave { time: t0, source })?;
    for (k, v) in cx.y.iter().enumerate() {
        cx.hist[k].push(t0, *v);
    }
    let mut call_observer = |info: StepInfo, cx: &mut StepContext<'_, '_>, observer_time: &mut Duration| -> Result<(), RunError> {
        if !watch.is_empty() {
            let sampled = watch.is_sampled(info.step_index, n_steps);
            observe_plan.refresh(cx, &mut observation, sampled).map_err(|source| RunError::Slave { time: info.time, source })?;
        }
        let o0 = cx.timed.timing.then(Instant::now);
        let r = match observer {
            ObserverFn::Slaves(f) => f(info, cx.timed.slaves),
            ObserverFn::Cached(f) => f(info, &observation),
        }
        .map_err(|message| RunError::Observer { time: info.time, message });
        if let Some(o0) = o0 {
            *observer_time += o0.elapsed().mul_f64(cx.timed.weight);
        }
        r
    };
    call_observer(StepInfo { time: t0, step_index: 0, iterations: 0 }, &mut cx, observer_time)?;

    if algorithm.iterates() {
        // grows as needed beyond the first 2^20 steps (no up-front allocation of the limit)
        iterations.reserve(n_steps.min(1 << 20) as usize);
    }

    for n in 0..n_steps {
        cx.timed.sample_step(n, n_steps);
        let t_n = t0 + n as f64 * h;
        let t_next_regular = t0 + (n + 1) as f64 * h;
        // The step size passed is h itself (not a difference of rounded times), so every FMU
        // sees the same h; only a last partial step is shortened to end at `stop`.
        let (t_next, hn) = if n + 1 == n_steps && (t_next_regular - cfg.stop).abs() > 1e-9 * h {
            (cfg.stop, cfg.stop - t_n)
        } else {
            (t_next_regular, h)
        };
        let outcome = match algorithm.step(&mut cx, t_n, hn, t_next) {
            Ok(o) => o,
            Err(source) => {
                // An FMU alone that ends the simulation at the end of this step (the Reference
                // FMU Stair: fmi2Discard with fmi2Terminated, its last successful time t_next)
                // made the step: its state there is observed, as FMPy records it. With several
                // FMUs the others may not have made the step, so the last row stays at t_n.
                if let Failure::Terminated { last_successful_time: Some(t_last) } = source.kind {
                    if cx.n_slaves() == 1 && (t_last - t_next).abs() <= 1e-9 * hn {
                        cx.read_outputs(None).map_err(|source| RunError::Slave { time: t_next, source })?;
                        stats.steps = n + 1;
                        call_observer(StepInfo { time: t_next, step_index: n + 1, iterations: 1 }, &mut cx, observer_time)?;
                    }
                }
                return Err(RunError::Slave { time: t_n, source });
            }
        };
        if algorithm.iterates() {
            if !outcome.converged {
                stats.steps_not_converged += 1;
            }
            iterations.push(outcome.iterations);
        }
        for (k, v) in cx.y.iter().enumerate() {
            cx.hist[k].push(t_next, *v);
        }
        stats.steps = n + 1;
        call_observer(StepInfo { time: t_next, step_index: n + 1, iterations: outcome.iterations }, &mut cx, observer_time)?;
    }
    for i in 0..cx.n_slaves() {
        cx.timed.call(i, |s| s.terminate()).map_err(|source| RunError::Slave { time: cfg.stop, source })?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Grid times print without float noise (they printed as -2.4499999999999993 and
    /// 6.6080000000000005), and nothing a step could resolve is rounded away.
    #[test]
    fn times_in_messages_are_printed_without_float_noise() {
        assert_eq!(time_text(-8.0 + 5555.0 * 0.001), "-2.445");
        assert_eq!(time_text(-8.0 + 555.0 * 0.01), "-2.45");
        assert_eq!(time_text(0.1 * 3.0), "0.3");
        assert_eq!(time_text(6.6080000000000005), "6.608");
        assert_eq!(time_text(-2.4499999999999993), "-2.45");
        assert_eq!(time_text(0.0), "0");
        assert_eq!(time_text(-1e-12), "0");
        assert_eq!(time_text(80.0), "80");
        assert_eq!(time_text(1.5e-9), "0.000000002");
        assert_eq!(time_text(12.000000001), "12.000000001");
        assert_eq!(time_text(f64::NAN), "NaN");
        assert_eq!(time_text(1e300), format!("{}", 1e300));
        // every point of a 1 ms grid from -8 s prints as the decimal it stands for
        for n in 0..100_000u32 {
            let t = -8.0 + n as f64 * 0.001;
            let want = (-8000 + n as i64) as f64 / 1000.0;
            assert_eq!(time_text(t), format!("{want}"), "n = {n}");
        }
    }

    /// A quadratic through three points is reproduced exactly (up to round-off) by the fit,
    /// and a line through two.
    #[test]
    fn polynomial_fit_reproduces_polynomials() {
        let f = |t: f64| 1.5 - 2.0 * (t - 3.0) + 0.25 * (t - 3.0).powi(2);
        let pts = [(2.8, f(2.8)), (2.9, f(2.9)), (3.0, f(3.0))];
        let c = fit_polynomial(&pts, 3.0);
        assert!((c[0] - 1.5).abs() < 1e-12 && (c[1] + 2.0).abs() < 1e-10 && (c[2] - 0.25).abs() < 1e-8);
        let c = fit_polynomial(&[(0.0, 1.0), (1.0, 3.0)], 1.0);
        assert!((c[0] - 3.0).abs() < 1e-15 && (c[1] - 2.0).abs() < 1e-15 && c[2] == 0.0);
    }

    /// Dependency order: an acyclic chain comes out sorted; in a 2-cycle the first-listed slave
    /// goes first.
    #[test]
    fn dependency_order_rules() {
        let l = |a: usize, b: usize| Link { from: VarRef { slave: a, vr: 0 }, to: VarRef { slave: b, vr: 0 }, ty: VarType::Real };
        assert_eq!(dependency_order(3, &[l(2, 1), l(1, 0)]), vec![2, 1, 0]);
        assert_eq!(dependency_order(2, &[l(0, 1), l(1, 0)]), vec![0, 1]);
    }
}
