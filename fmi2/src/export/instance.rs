//! The instance behind each `fmi2Component`: the Co-Simulation state machine with one
//! allowed-state mask per function, checked by [`guard`] together with the panic barrier; the
//! registry of variables built once per process from the model description ([`model_info`]);
//! logging through the host's logger; and the pointer helpers of the other modules.

use super::Model;
use crate::abi::*;
use crate::description::{BaseType, Causality, ModelDescription, Variability};
use std::any::TypeId;
use std::collections::{HashMap, HashSet};
use std::ffi::{CStr, CString};
use std::os::raw::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::{Mutex, OnceLock};

/// The state machine of FMI 2.0 Co-Simulation (section 4.2.4, figure and table of allowed calls).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum State {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
}

/// One bit per state, for the allowed-state masks.
pub(super) const fn bit(s: State) -> u8 {
    1 << (s as u8)
}
pub mod mask {
    use super::{bit, State::*};
    pub const INST: u8 = bit(Instantiated);
    pub const INIT: u8 = bit(InitializationMode);
    pub const STEP: u8 = bit(StepComplete);
    pub const FAIL: u8 = bit(StepFailed);
    pub const TERM: u8 = bit(Terminated);
    pub const ERR: u8 = bit(Error);
    /// fmi2SetDebugLogging, fmi2FreeInstance, fmi2Reset, FMU state functions.
    pub const ANY: u8 = INST | INIT | STEP | FAIL | TERM | ERR;
    /// fmi2GetXXX, fmi2GetDirectionalDerivative.
    pub const GET: u8 = INIT | STEP | FAIL | TERM | ERR;
    /// fmi2SetXXX (further restricted by causality/variability), fmi2SetRealInputDerivatives.
    pub const SET: u8 = INST | INIT | STEP;
    /// fmi2GetRealOutputDerivatives.
    pub const OUT_DER: u8 = STEP | FAIL | TERM | ERR;
    /// fmi2GetStatus and friends.
    pub const STATUS: u8 = STEP | FAIL | TERM;
}

#[derive(Clone, Copy)]
pub(super) struct VarInfo {
    pub(super) causality: Causality,
    pub(super) variability: Variability,
    pub(super) name_idx: usize,
}

/// The registry of variables, derived from the model description: (base type, value reference)
/// → causality, variability and name. It is the one lookup of every value of every fmi2Get/Set
/// call, and the one place that decides whether a variable may be set; the model is then called
/// with a reference known to exist. Value references are small and dense in practice (ours are
/// indices), so each base type has a directly indexed vector; a reference beyond `DENSE_LIMIT`
/// falls back to a hash map.
pub(super) struct VarTable {
    dense: [Vec<Option<VarInfo>>; 4],
    sparse: HashMap<(BaseType, u32), VarInfo>,
    pub(super) names: Vec<String>,
}

const DENSE_LIMIT: u32 = 1 << 16;

fn type_index(bt: BaseType) -> usize {
    match bt {
        BaseType::Real => 0,
        BaseType::Integer => 1,
        BaseType::Boolean => 2,
        BaseType::String => 3,
    }
}

impl VarTable {
    fn new(md: &ModelDescription) -> Self {
        let mut dense: [Vec<Option<VarInfo>>; 4] = Default::default();
        let mut sparse = HashMap::new();
        let mut names = Vec::new();
        for v in &md.model_variables {
            names.push(v.name.clone());
            let info = VarInfo { causality: v.causality, variability: v.variability, name_idx: names.len() - 1 };
            let bt = v.kind.base_type();
            if v.value_reference < DENSE_LIMIT {
                let d = &mut dense[type_index(bt)];
                let k = v.value_reference as usize;
                if d.len() <= k {
                    d.resize(k + 1, None);
                }
                d[k] = Some(info);
            } else {
                sparse.insert((bt, v.value_reference), info);
            }
        }
        VarTable { dense, sparse, names }
    }

    #[inline]
    pub(super) fn get(&self, bt: BaseType, vr: u32) -> Option<VarInfo> {
        if vr < DENSE_LIMIT {
            self.dense[type_index(bt)].get(vr as usize).copied().flatten()
        } else {
            self.sparse.get(&(bt, vr)).copied()
        }
    }
}

/// What the export layer derives from a model's description, once per process and model type:
/// the description, its XML and the registry of variables.
pub struct ModelInfo {
    pub description: ModelDescription,
    /// `modelDescription.xml` as written into the FMU.
    pub xml: CString,
    pub(super) vars: VarTable,
}

/// The [`ModelInfo`] of `M`, built on the first call ([`Model::model_description`] runs once per
/// process, not on every fmi2Instantiate: for the tensioner that built the model twice and wrote
/// the XML twice, to hash the GUID).
pub fn model_info<M: Model>() -> &'static ModelInfo {
    static INFOS: OnceLock<Mutex<HashMap<TypeId, &'static ModelInfo>>> = OnceLock::new();
    let infos = INFOS.get_or_init(Default::default);
    let mut map = infos.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    map.entry(TypeId::of::<M>()).or_insert_with(|| {
        let description = M::model_description();
        let xml = CString::new(description.to_xml()).unwrap_or_default();
        let vars = VarTable::new(&description);
        Box::leak(Box::new(ModelInfo { description, xml, vars }))
    })
}

/// Everything that a snapshot (fmi2GetFMUstate) captures besides the model.
#[derive(Clone, serde::Serialize, serde::Deserialize)]
pub(super) struct Snapshot<M> {
    pub(super) model: M,
    pub(super) state: State,
    pub(super) time: f64,
    pub(super) start_time: f64,
    pub(super) stop_time: Option<f64>,
    pub(super) steps: u64,
}

/// One FMU instance, the `fmi2Component` handed to the host.
pub struct Instance<M: Model> {
    pub(super) name: String,
    pub(super) name_c: CString,
    pub(super) callbacks: fmi2CallbackFunctions,
    pub(super) logging_on: bool,
    pub(super) info: &'static ModelInfo,
    pub(super) snap: Snapshot<M>,
    /// FMU states handed out by fmi2GetFMUstate and not yet freed (pointer values), so that a bad
    /// pointer from the host gets a message instead of undefined behaviour.
    pub(super) states: HashSet<usize>,
    pub(super) string_buf: Vec<CString>,
    pub(super) resource_location: String,
    /// The last warning/error message logged (also kept when the host gave no logger).
    pub(super) last_message: std::cell::RefCell<String>,
}

impl<M: Model> Instance<M> {
    pub(super) fn log(&self, status: fmi2Status, category: &str, msg: &str) {
        if status != fmi2OK {
            *self.last_message.borrow_mut() = msg.to_string();
        }
        let Some(logger) = self.callbacks.logger else { return };
        let is_debug = status == fmi2OK;
        if is_debug && !self.logging_on {
            return;
        }
        let cat = CString::new(category).unwrap_or_default();
        let m = CString::new(msg.replace('\0', " ")).unwrap_or_default();
        // SAFETY: the logger was supplied by the host in fmi2CallbackFunctions; we pass valid,
        // NUL-terminated strings that live for the duration of the call, and the format "%s" with
        // exactly one string argument.
        unsafe {
            logger(self.callbacks.componentEnvironment, self.name_c.as_ptr(), status, cat.as_ptr(), c"%s".as_ptr(), m.as_ptr());
        }
    }

    /// Log an error and move to the Error state (FMI 2.0: after fmi2Error only Get*, Reset, FMU
    /// state functions and FreeInstance are allowed).
    pub(super) fn fail(&mut self, func: &str, msg: &str) -> fmi2Status {
        self.log(fmi2Error, "logStatusError", &format!("{}: {}", func, msg));
        self.snap.state = State::Error;
        fmi2Error
    }

    /// Log an error without changing state (call-order and argument errors that leave the instance usable).
    pub(super) fn reject(&self, func: &str, msg: &str) -> fmi2Status {
        self.log(fmi2Error, "logStatusError", &format!("{}: {}", func, msg));
        fmi2Error
    }

    pub(super) fn check_state(&self, func: &str, allowed: u8) -> Result<(), fmi2Status> {
        if bit(self.snap.state) & allowed != 0 {
            Ok(())
        } else {
            Err(self.reject(func, &format!("not allowed in state {:?} (see the FMI 2.0 Co-Simulation state machine, section 4.2.4)", self.snap.state)))
        }
    }

    pub(super) fn var(&self, func: &str, bt: BaseType, vr: u32) -> Result<VarInfo, fmi2Status> {
        match self.info.vars.get(bt, vr) {
            Some(v) => Ok(v),
            None => Err(self.reject(func, &format!("there is no {} variable with value reference {}", bt, vr))),
        }
    }

    /// FMI 2.0 section 2.2.7: which variables may be set in which state.
    pub(super) fn check_settable(&self, func: &str, v: VarInfo) -> Result<(), fmi2Status> {
        let name = &self.info.vars.names[v.name_idx];
        let state = self.snap.state;
        let ok = match v.causality {
            Causality::Input => true,
            Causality::Parameter => match v.variability {
                Variability::Fixed => matches!(state, State::Instantiated | State::InitializationMode),
                Variability::Tunable => true,
                _ => false,
            },
            _ => false,
        } && v.variability != Variability::Constant;
        if ok {
            Ok(())
        } else {
            let why = match (v.causality, v.variability) {
                (Causality::Parameter, Variability::Fixed) => "it is a fixed parameter and can only be set before fmi2ExitInitializationMode".to_string(),
                (c, _) => format!("its causality is {} and only inputs and parameters can be set", c),
            };
            Err(self.reject(func, &format!("cannot set '{}' in state {:?}: {}", name, state, why)))
        }
    }
}

/// The instance behind a handle from the host; None for null.
///
/// # Safety
/// `c` must be null or a live instance of this FMU: created by [`super::instantiate`]`::<M>`
/// (Box<Instance<M>>::into_raw) and not freed (the host must not use it after
/// fmi2FreeInstance, FMI 2.0 section 2.1.5), and not in use by another call (FMI 2.0 section
/// 2.1.5: the functions of one instance are not called concurrently).
pub unsafe fn instance<'a, M: Model>(c: fmi2Component) -> Option<&'a mut Instance<M>> {
    // SAFETY: guaranteed by the caller; null gives None.
    unsafe { (c as *mut Instance<M>).as_mut() }
}

/// The one entry of every function on an instance: a call in a state outside `allowed` (an OR
/// of [`mask`] bits, the function's row of the FMI 2.0 Co-Simulation state table) is refused
/// with a message naming `func` and the state, leaving the instance as it was; otherwise `f`
/// runs behind a panic barrier: a panic never unwinds into the host; it is reported as
/// fmi2Fatal (through the instance's logger when there is one) and the instance is in the
/// Error state.
pub fn guard<M: Model>(inst: &mut Instance<M>, func: &str, allowed: u8, f: impl FnOnce(&mut Instance<M>) -> fmi2Status) -> fmi2Status {
    match barrier(|| match inst.check_state(func, allowed) {
        Ok(()) => f(inst),
        Err(s) => s,
    }) {
        Ok(s) => s,
        Err(msg) => {
            // The instance may be inconsistent after a panic: report it and refuse further steps.
            let _ = barrier(|| {
                inst.log(fmi2Fatal, "logStatusFatal", &format!("{}: internal error (panic): {}", func, msg));
                inst.snap.state = State::Error;
            });
            fmi2Fatal
        }
    }
}

thread_local! {
    /// Depth of [`barrier`] calls on this thread, and where the last panic inside one happened.
    static IN_BARRIER: std::cell::Cell<u32> = const { std::cell::Cell::new(0) };
    static PANIC_AT: std::cell::RefCell<Option<String>> = const { std::cell::RefCell::new(None) };
}

/// Runs `f`; a panic inside it is caught and returned as one line, "message (at file:line)".
///
/// The default panic hook would also print "thread panicked at …" and, with RUST_BACKTRACE, a
/// backtrace to the host's stderr, once per panic and outside the host's logger. The hook
/// installed here (once, chained to the previous one) stays silent for panics inside a barrier
/// and only records their location; every other panic goes to the previous hook unchanged, so a
/// test harness or a Rust host that links this crate keeps its own reporting.
pub fn barrier<R>(f: impl FnOnce() -> R) -> Result<R, String> {
    static HOOK: std::sync::Once = std::sync::Once::new();
    HOOK.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if IN_BARRIER.with(|d| d.get()) > 0 {
                let at = info.location().map(|l| format!("{}:{}", l.file(), l.line()));
                PANIC_AT.with(|p| *p.borrow_mut() = at);
            } else {
                previous(info)
            }
        }));
    });
    IN_BARRIER.with(|d| d.set(d.get() + 1));
    let r = catch_unwind(AssertUnwindSafe(f));
    IN_BARRIER.with(|d| d.set(d.get() - 1));
    r.map_err(|payload| {
        let msg = panic_message(&payload);
        match PANIC_AT.with(|p| p.borrow_mut().take()) {
            Some(at) => format!("{msg} (at {at})"),
            None => msg,
        }
    })
}

fn panic_message(p: &Box<dyn std::any::Any + Send>) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic".into()
    }
}

/// Borrow a C string; None for null.
///
/// # Safety
/// `s` must be null or point to a NUL-terminated string valid for the returned lifetime.
pub(super) unsafe fn cstr<'a>(s: fmi2String) -> Option<&'a str> {
    if s.is_null() {
        None
    } else {
        // SAFETY: guaranteed by the caller.
        Some(unsafe { CStr::from_ptr(s) }.to_str().unwrap_or("<invalid UTF-8>"))
    }
}

/// A slice from a C array; empty for n = 0 even if the pointer is null.
///
/// # Safety
/// For n > 0, `p` must be null (then `None`) or point to `n` valid elements.
pub(super) unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: guaranteed by the caller.
        Some(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

/// # Safety
/// Same as [`slice`], mutable.
pub(super) unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: guaranteed by the caller.
        Some(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

/// The last warning or error message of an instance (a Rust-side convenience for in-process tests
/// and drivers; hosts get the same text through their logger).
///
/// # Safety
/// `c` must be null or a live instance created by [`instantiate::<M>`].
pub unsafe fn last_message<M: Model>(c: fmi2Component) -> String {
    if c.is_null() {
        return String::new();
    }
    // SAFETY: guaranteed by the caller.
    let inst = unsafe { &*(c as *const Instance<M>) };
    inst.last_message.borrow().clone()
}

/// Helper for string constants returned by fmi2GetTypesPlatform / fmi2GetVersion.
pub fn c_ptr(s: &'static CStr) -> *const c_char {
    s.as_ptr()
}
