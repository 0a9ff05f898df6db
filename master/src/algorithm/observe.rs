//! Read-only observation: after each communication step the master reads every variable some
//! observer watches once, in one grouped call per slave and type, into an [`Observation`];
//! recorders, energy monitors and progress read only that. A watched real output that the
//! exchange has just read is copied from it instead of being read again, so no variable is
//! read twice in a step, and no observer can set an input or step a slave.

use super::{StepContext, VarRef};
use crate::slave::{SlaveError, Value, VarType};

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

    /// Watches `var` of type `ty`; the same variable asked for twice gets the same handle.
    pub fn add(&mut self, var: VarRef, ty: VarType) -> Handle {
        if let Some(k) = self.vars.iter().position(|(v, t)| *v == var && *t == ty) {
            return self.handles[k];
        }
        let t = type_index(ty);
        let h = Handle { ty, idx: self.counts[t] };
        self.counts[t] += 1;
        self.vars.push((var, ty));
        self.handles.push(h);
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
    reads: Vec<ReadGroup>,
    buf_f: Vec<f64>,
    buf_i: Vec<i32>,
    buf_b: Vec<bool>,
}

impl ObservePlan {
    pub(super) fn new(watch: &Watch, exchanged: &[VarRef]) -> (ObservePlan, Observation) {
        let mut plan = ObservePlan::default();
        for ((var, ty), h) in watch.vars.iter().zip(&watch.handles) {
            if *ty == VarType::Real {
                if let Some(k) = exchanged.iter().position(|e| e == var) {
                    plan.from_exchange.push((k, h.idx));
                    continue;
                }
            }
            match plan.reads.iter_mut().find(|g| g.slave == var.slave && g.ty == *ty) {
                Some(g) => {
                    g.vrs.push(var.vr);
                    g.idx.push(h.idx);
                }
                None => plan.reads.push(ReadGroup { slave: var.slave, ty: *ty, vrs: vec![var.vr], idx: vec![h.idx] }),
            }
        }
        let max = plan.reads.iter().map(|g| g.vrs.len()).max().unwrap_or(0);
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

    /// Fills `obs` at the current communication point.
    pub(super) fn refresh(&mut self, cx: &mut StepContext<'_, '_>, obs: &mut Observation) -> Result<(), SlaveError> {
        for &(k, i) in &self.from_exchange {
            obs.real[i] = cx.y[k];
        }
        for g in &self.reads {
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
