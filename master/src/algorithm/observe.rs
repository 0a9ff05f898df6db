//! Read-only observation: after each communication step the master reads every variable some
//! observer watches once, in one grouped call per slave and type, into an [`Observation`];
//! recorders, energy monitors and progress read only that. A watched real output that the
//! exchange has just read is copied from it instead of being read again, so no variable is
//! read twice in a step, and no observer can set an input or step a slave.

use super::{StepContext, VarRef};
use crate::slave::{SlaveError, Value, VarType};

/// The decimation rule of a run, in one place: with `every` = N the recorded points are every N-th
/// communication point and the last one (`n_steps`).
pub fn is_recorded_point(n: u64, every: u64, n_steps: u64) -> bool {
    every <= 1 || n % every == 0 || n == n_steps
}

/// A watched variable's place in the [`Observation`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Handle {
    ty: VarType,
    idx: usize,
}

impl Handle {
    pub fn var_type(&self) -> VarType {
        self.ty
    }
}

/// The set of variables the observers of a run watch (each once, whoever asks).
#[derive(Clone, Debug, Default)]
pub struct Watch {
    vars: Vec<(VarRef, VarType)>,
    handles: Vec<Handle>,
    counts: [usize; 4],
    /// Per variable: needed on sampled steps only (see [`Watch::add_sampled`]).
    sampled: Vec<bool>,
    /// Sampled steps: every `every`-th, and the last.
    every: u64,
}

fn type_index(ty: VarType) -> usize {
    match ty {
        VarType::Real => 0,
        VarType::Integer => 1,
        VarType::Boolean => 2,
        VarType::String => 3,
    }
}

impl Watch {
    pub fn new() -> Self {
        Self::default()
    }

    /// Watches `var` of type `ty` at every communication point; the same variable asked for
    /// twice gets the same handle.
    pub fn add(&mut self, var: VarRef, ty: VarType) -> Handle {
        self.insert(var, ty, false)
    }

    /// Watches `var` on the sampled communication points only (every `every`-th and the last,
    /// [`Watch::sample_every`]): a recorder that keeps every N-th row needs no read in between.
    /// Asked for at every point by another observer, it is read at every point.
    pub fn add_sampled(&mut self, var: VarRef, ty: VarType) -> Handle {
        self.insert(var, ty, true)
    }

    /// The sampling period of [`Watch::add_sampled`] variables (default 1: every point).
    pub fn sample_every(&mut self, every: u64) {
        self.every = every.max(1);
    }

    /// Whether step `n` of `n_steps` is a sampled point.
    pub fn is_sampled(&self, n: u64, n_steps: u64) -> bool {
        is_recorded_point(n, self.every, n_steps)
    }

    fn insert(&mut self, var: VarRef, ty: VarType, sampled: bool) -> Handle {
        if let Some(k) = self.vars.iter().position(|(v, t)| *v == var && *t == ty) {
            self.sampled[k] &= sampled;
            return self.handles[k];
        }
        let t = type_index(ty);
        let h = Handle { ty, idx: self.counts[t] };
        self.counts[t] += 1;
        self.vars.push((var, ty));
        self.handles.push(h);
        self.sampled.push(sampled);
        h
    }

    /// Number of watched variables.
    pub fn len(&self) -> usize {
        self.vars.len()
    }

    pub fn is_empty(&self) -> bool {
        self.vars.is_empty()
    }
}

/// The watched values at one communication point. Observers get it by shared reference only.
#[derive(Clone, Debug, Default)]
pub struct Observation {
    real: Vec<f64>,
    integer: Vec<i32>,
    boolean: Vec<bool>,
    string: Vec<String>,
}

impl Observation {
    /// An observation holding only these reals (for tests of observers: the first watched
    /// Real gets the first value, and so on).
    pub fn with_reals(real: Vec<f64>) -> Observation {
        Observation { real, ..Observation::default() }
    }

    pub fn real(&self, h: Handle) -> f64 {
        self.real[h.idx]
    }
    pub fn integer(&self, h: Handle) -> i32 {
        self.integer[h.idx]
    }
    pub fn boolean(&self, h: Handle) -> bool {
        self.boolean[h.idx]
    }
    pub fn string(&self, h: Handle) -> &str {
        &self.string[h.idx]
    }
    /// The value as a [`Value`] of its own type.
    pub fn value(&self, h: Handle) -> Value {
        match h.ty {
            VarType::Real => Value::Real(self.real(h)),
            VarType::Integer => Value::Integer(self.integer(h)),
            VarType::Boolean => Value::Boolean(self.boolean(h)),
            VarType::String => Value::String(self.string(h).to_string()),
        }
    }
    /// The value as a real number (Integer and Boolean converted; a String is NaN).
    pub fn as_f64(&self, h: Handle) -> f64 {
        match h.ty {
            VarType::Real => self.real(h),
            VarType::Integer => self.integer(h) as f64,
            VarType::Boolean => self.boolean(h) as i32 as f64,
            VarType::String => f64::NAN,
        }
    }
}

/// One grouped read: the value references of one slave and type, and where the values go.
#[derive(Clone, Debug)]
struct ReadGroup {
    slave: usize,
    ty: VarType,
    vrs: Vec<u32>,
    idx: Vec<usize>,
}

/// How the observation is filled each step, built once before the loop.
#[derive(Clone, Debug, Default)]
pub(super) struct ObservePlan {
    /// (exchange output index, real index): copied from what the exchange read.
    from_exchange: Vec<(usize, usize)>,
    /// Grouped reads at every point, and those of the sampled points only.
    reads: Vec<ReadGroup>,
    reads_sampled: Vec<ReadGroup>,
    buf_f: Vec<f64>,
    buf_i: Vec<i32>,
    buf_b: Vec<bool>,
}

impl ObservePlan {
    pub(super) fn new(watch: &Watch, exchanged: &[VarRef]) -> (ObservePlan, Observation) {
        let mut plan = ObservePlan::default();
        for (((var, ty), h), &sampled) in watch.vars.iter().zip(&watch.handles).zip(&watch.sampled) {
            if *ty == VarType::Real {
                if let Some(k) = exchanged.iter().position(|e| e == var) {
                    plan.from_exchange.push((k, h.idx));
                    continue;
                }
            }
            let reads = if sampled { &mut plan.reads_sampled } else { &mut plan.reads };
            match reads.iter_mut().find(|g| g.slave == var.slave && g.ty == *ty) {
                Some(g) => {
                    g.vrs.push(var.vr);
                    g.idx.push(h.idx);
                }
                None => reads.push(ReadGroup { slave: var.slave, ty: *ty, vrs: vec![var.vr], idx: vec![h.idx] }),
            }
        }
        let max = plan.reads.iter().chain(&plan.reads_sampled).map(|g| g.vrs.len()).max().unwrap_or(0);
        plan.buf_f = vec![0.0; max];
        plan.buf_i = vec![0; max];
        plan.buf_b = vec![false; max];
        let obs = Observation {
            real: vec![0.0; watch.counts[0]],
            integer: vec![0; watch.counts[1]],
            boolean: vec![false; watch.counts[2]],
            string: vec![String::new(); watch.counts[3]],
        };
        (plan, obs)
    }

    /// Fills `obs` at the current communication point (the sampled-only variables too when
    /// `sampled`).
    pub(super) fn refresh(&mut self, cx: &mut StepContext<'_, '_>, obs: &mut Observation, sampled: bool) -> Result<(), SlaveError> {
        for &(k, i) in &self.from_exchange {
            obs.real[i] = cx.y[k];
        }
        let groups = if sampled { self.reads.len() + self.reads_sampled.len() } else { self.reads.len() };
        for gi in 0..groups {
            let g = if gi < self.reads.len() { &self.reads[gi] } else { &self.reads_sampled[gi - self.reads.len()] };
            let n = g.vrs.len();
            match g.ty {
                VarType::Real => {
                    let buf = &mut self.buf_f[..n];
                    cx.timed.call(g.slave, |s| s.get_real(&g.vrs, buf))?;
                    for (&i, &x) in g.idx.iter().zip(buf.iter()) {
                        obs.real[i] = x;
                    }
                }
                VarType::Integer => {
                    let buf = &mut self.buf_i[..n];
                    cx.timed.call(g.slave, |s| s.get_integer(&g.vrs, buf))?;
                    for (&i, &x) in g.idx.iter().zip(buf.iter()) {
                        obs.integer[i] = x;
                    }
                }
                VarType::Boolean => {
                    let buf = &mut self.buf_b[..n];
                    cx.timed.call(g.slave, |s| s.get_boolean(&g.vrs, buf))?;
                    for (&i, &x) in g.idx.iter().zip(buf.iter()) {
                        obs.boolean[i] = x;
                    }
                }
                VarType::String => {
                    let v = cx.timed.call(g.slave, |s| s.get_string(&g.vrs))?;
                    for (&i, x) in g.idx.iter().zip(v) {
                        obs.string[i] = x;
                    }
                }
            }
        }
        Ok(())
    }
}
