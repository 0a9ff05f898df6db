//! The FMI 2.0 Co-Simulation export layer: a [`Model`] trait, the instance with its state machine,
//! the panic barrier, logging through the host's logger, FMU state (get/set/free/serialize), and the
//! [`export_fmu!`](crate::export_fmu) macro that emits every `fmi2*` symbol of the Co-Simulation interface.
//!
//! The model implements physics and variable access only; everything the standard prescribes about
//! call order, pointer checks and messages lives here, once, for every FMU of the project.

use crate::abi::*;
use crate::description::{BaseType, Causality, ModelDescription, Variability};
use serde::{de::DeserializeOwned, Serialize};
use std::collections::{HashMap, HashSet};
use std::ffi::{CStr, CString};
use std::os::raw::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// An error the model reports; the export layer logs it through the host's logger and returns
/// `fmi2Error` (or `fmi2Discard` when [`ModelError::discard`] is set).
#[derive(Debug, Clone)]
pub struct ModelError {
    pub message: String,
    pub discard: bool,
}

impl ModelError {
    pub fn new(m: impl Into<String>) -> Self {
        ModelError { message: m.into(), discard: false }
    }
}

impl<E: std::fmt::Display> From<E> for ModelError {
    fn from(e: E) -> Self {
        ModelError::new(e.to_string())
    }
}

pub type ModelResult<T> = Result<T, ModelError>;

/// What a model implements to become an FMU. Variable access is by value reference; the export layer
/// has already checked that the reference exists with the right type and that the variable may be
/// set in the current state (FMI 2.0 section 2.2.7, causality/variability rules), so a model only maps
/// references to fields.
pub trait Model: Clone + Serialize + DeserializeOwned + 'static {
    /// The complete model description. Called once per instantiation and by the packaging tool;
    /// must be deterministic.
    fn model_description() -> ModelDescription;
    /// A new model with every variable at its start value. `resource_location` is the
    /// `fmuResourceLocation` URI given by the host (may be empty).
    fn instantiate(instance_name: &str, resource_location: &str) -> Self;
    fn get_real(&mut self, vr: u32) -> ModelResult<f64>;
    fn set_real(&mut self, vr: u32, value: f64) -> ModelResult<()>;
    fn get_integer(&mut self, vr: u32) -> ModelResult<i32> {
        Err(ModelError::new(format!("no Integer variable with value reference {}", vr)))
    }
    fn set_integer(&mut self, vr: u32, _value: i32) -> ModelResult<()> {
        Err(ModelError::new(format!("no Integer variable with value reference {}", vr)))
    }
    fn get_boolean(&mut self, vr: u32) -> ModelResult<bool> {
        Err(ModelError::new(format!("no Boolean variable with value reference {}", vr)))
    }
    fn set_boolean(&mut self, vr: u32, _value: bool) -> ModelResult<()> {
        Err(ModelError::new(format!("no Boolean variable with value reference {}", vr)))
    }
    fn get_string(&mut self, vr: u32) -> ModelResult<String> {
        Err(ModelError::new(format!("no String variable with value reference {}", vr)))
    }
    fn set_string(&mut self, vr: u32, _value: &str) -> ModelResult<()> {
        Err(ModelError::new(format!("no String variable with value reference {}", vr)))
    }
    /// fmi2EnterInitializationMode: start and (optional) stop time are known.
    fn enter_initialization(&mut self, _start_time: f64, _stop_time: Option<f64>) -> ModelResult<()> {
        Ok(())
    }
    /// fmi2ExitInitializationMode: validate parameters and build the initial state. An error names
    /// the parameter and why it is rejected.
    fn exit_initialization(&mut self) -> ModelResult<()>;
    /// Advance from communication point `t` to `t + h`. On error the model state must be unchanged.
    fn do_step(&mut self, t: f64, h: f64) -> ModelResult<()>;
    /// fmi2SetRealInputDerivatives for input `vr` (order ≥ 1). Default: unsupported.
    fn set_real_input_derivative(&mut self, vr: u32, _order: i32, _value: f64) -> ModelResult<()> {
        Err(ModelError::new(format!("input derivatives are not supported (value reference {})", vr)))
    }
}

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
const fn bit(s: State) -> u8 {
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
struct VarInfo {
    causality: Causality,
    variability: Variability,
    name_idx: usize,
}

/// The variable table derived from the model description: (base type, value reference) → info.
/// Value references are small and dense in practice (ours are indices), so each base type has a
/// directly indexed vector; a reference beyond `DENSE_LIMIT` falls back to a hash map. This lookup runs
/// for every value of every fmi2Get/Set call.
struct VarTable {
    dense: [Vec<Option<VarInfo>>; 4],
    sparse: HashMap<(BaseType, u32), VarInfo>,
    names: Vec<String>,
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
    fn get(&self, bt: BaseType, vr: u32) -> Option<VarInfo> {
        if vr < DENSE_LIMIT {
            self.dense[type_index(bt)].get(vr as usize).copied().flatten()
        } else {
            self.sparse.get(&(bt, vr)).copied()
        }
    }
}

/// Everything that a snapshot (fmi2GetFMUstate) captures besides the model.
#[derive(Clone, serde::Serialize, serde::Deserialize)]
struct Snapshot<M> {
    model: M,
    state: State,
    time: f64,
    start_time: f64,
    stop_time: Option<f64>,
    steps: u64,
}

/// One FMU instance, the `fmi2Component` handed to the host.
pub struct Instance<M: Model> {
    name: String,
    name_c: CString,
    callbacks: fmi2CallbackFunctions,
    logging_on: bool,
    vars: VarTable,
    guid: String,
    snap: Snapshot<M>,
    /// FMU states handed out by fmi2GetFMUstate and not yet freed (pointer values), so that a bad
    /// pointer from the host gets a message instead of undefined behaviour.
    states: HashSet<usize>,
    string_buf: Vec<CString>,
    resource_location: String,
    /// The last warning/error message logged (also kept when the host gave no logger).
    last_message: std::cell::RefCell<String>,
}

const SERIAL_MAGIC: &[u8; 8] = b"RCFMUST1";

impl<M: Model> Instance<M> {
    fn log(&self, status: fmi2Status, category: &str, msg: &str) {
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
    fn fail(&mut self, func: &str, msg: &str) -> fmi2Status {
        self.log(fmi2Error, "logStatusError", &format!("{}: {}", func, msg));
        self.snap.state = State::Error;
        fmi2Error
    }

    /// Log an error without changing state (call-order and argument errors that leave the instance usable).
    fn reject(&self, func: &str, msg: &str) -> fmi2Status {
        self.log(fmi2Error, "logStatusError", &format!("{}: {}", func, msg));
        fmi2Error
    }

    fn check_state(&self, func: &str, allowed: u8) -> Result<(), fmi2Status> {
        if bit(self.snap.state) & allowed != 0 {
            Ok(())
        } else {
            Err(self.reject(func, &format!("not allowed in state {:?} (see the FMI 2.0 Co-Simulation state machine, section 4.2.4)", self.snap.state)))
        }
    }

    fn var(&self, func: &str, bt: BaseType, vr: u32) -> Result<VarInfo, fmi2Status> {
        match self.vars.get(bt, vr) {
            Some(v) => Ok(v),
            None => Err(self.reject(func, &format!("there is no {} variable with value reference {}", bt, vr))),
        }
    }

    /// FMI 2.0 section 2.2.7: which variables may be set in which state.
    fn check_settable(&self, func: &str, v: VarInfo) -> Result<(), fmi2Status> {
        let name = &self.vars.names[v.name_idx];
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

/// Run `f` behind a panic barrier: a panic never unwinds into the host; it is reported as fmi2Fatal
/// (through the instance's logger when there is one).
/// # Safety
/// `c` must be null or a live instance of this FMU; pointer arguments must be valid as FMI 2.0 requires.
pub unsafe fn guard<M: Model>(c: fmi2Component, func: &str, f: impl FnOnce(&mut Instance<M>) -> fmi2Status) -> fmi2Status {
    if c.is_null() {
        return fmi2Error;
    }
    // SAFETY: a non-null fmi2Component handed to us by the host was created by `instantiate::<M>`
    // (Box<Instance<M>>::into_raw) and has not been freed (the host must not use it after
    // fmi2FreeInstance, FMI 2.0 section 2.1.5).
    let inst = unsafe { &mut *(c as *mut Instance<M>) };
    match barrier(|| f(inst)) {
        Ok(s) => s,
        Err(msg) => {
            // The instance may be inconsistent after a panic: report it and refuse further steps.
            let inst = unsafe { &mut *(c as *mut Instance<M>) };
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
unsafe fn cstr<'a>(s: fmi2String) -> Option<&'a str> {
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
unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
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
unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: guaranteed by the caller.
        Some(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

// -------------------------------------------------------------------------------------------------
// The implementations behind each exported symbol. `export_fmu!` emits thin extern "C" wrappers.
// -------------------------------------------------------------------------------------------------

pub const TYPES_PLATFORM: &CStr = c"default";
pub const VERSION: &CStr = c"2.0";

/// fmi2Instantiate.
///
/// # Safety
/// The pointer arguments must be null or valid as the FMI 2.0 standard requires.
pub unsafe fn instantiate<M: Model>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let r = barrier(|| {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        // SAFETY: non-null and provided by the host as a pointer to fmi2CallbackFunctions; copied so
        // the host need not keep it alive.
        let callbacks = unsafe { *functions };
        // SAFETY: the host passes NUL-terminated strings or null.
        let name = unsafe { cstr(instance_name) }.unwrap_or("").to_string();
        let early_log = |msg: &str| {
            if let Some(logger) = callbacks.logger {
                let n = CString::new(name.clone()).unwrap_or_default();
                let m = CString::new(msg).unwrap_or_default();
                // SAFETY: host-supplied logger, valid strings, format "%s" with one argument.
                unsafe { logger(callbacks.componentEnvironment, n.as_ptr(), fmi2Error, c"logStatusError".as_ptr(), c"%s".as_ptr(), m.as_ptr()) };
            }
        };
        if instance_name.is_null() || name.is_empty() {
            early_log("fmi2Instantiate: instanceName is null or empty");
            return std::ptr::null_mut();
        }
        let md = M::model_description();
        if fmu_type != fmi2CoSimulation {
            early_log(&format!("fmi2Instantiate: fmuType {} requested, but this FMU supports only Co-Simulation (fmi2CoSimulation = 1)", fmu_type));
            return std::ptr::null_mut();
        }
        // SAFETY: as above.
        let given = unsafe { cstr(guid) }.unwrap_or("");
        if given != md.guid {
            early_log(&format!("fmi2Instantiate: GUID '{}' does not match this FMU's GUID '{}'; the modelDescription.xml and the binary come from different builds", given, md.guid));
            return std::ptr::null_mut();
        }
        // SAFETY: as above.
        let res = unsafe { cstr(resource_location) }.unwrap_or("").to_string();
        let model = M::instantiate(&name, &res);
        let inst = Box::new(Instance::<M> {
            name_c: CString::new(name.clone()).unwrap_or_default(),
            name,
            callbacks,
            logging_on: logging_on != fmi2False,
            vars: VarTable::new(&md),
            guid: md.guid.clone(),
            snap: Snapshot { model, state: State::Instantiated, time: 0.0, start_time: 0.0, stop_time: None, steps: 0 },
            states: HashSet::new(),
            string_buf: Vec::new(),
            resource_location: res,
            last_message: Default::default(),
        });
        inst.log(fmi2OK, "logEvents", "fmi2Instantiate: instance created");
        Box::into_raw(inst) as fmi2Component
    });
    r.unwrap_or(std::ptr::null_mut())
}

/// fmi2FreeInstance.
///
/// # Safety
/// `c` must be null or an instance returned by [`instantiate`] and not yet freed.
pub unsafe fn free_instance<M: Model>(c: fmi2Component) {
    if c.is_null() {
        return;
    }
    let _ = barrier(|| {
        // SAFETY: created by Box::into_raw in `instantiate::<M>`; the host frees it once.
        let inst = unsafe { Box::from_raw(c as *mut Instance<M>) };
        for p in &inst.states {
            // SAFETY: every pointer in `states` came from Box::into_raw of a Snapshot<M> and was
            // not freed (it would have been removed).
            drop(unsafe { Box::from_raw(*p as *mut Snapshot<M>) });
        }
        drop(inst);
    });
}

/// # Safety
/// `c` must be null or a live instance of this FMU; pointer arguments must be valid as FMI 2.0 requires.
pub unsafe fn set_debug_logging<M: Model>(c: fmi2Component, on: fmi2Boolean, n: usize, cats: *const fmi2String) -> fmi2Status {
    guard::<M>(c, "fmi2SetDebugLogging", |i| {
        if let Err(s) = i.check_state("fmi2SetDebugLogging", mask::ANY) {
            return s;
        }
        // SAFETY: the host passes n category strings or null with n = 0.
        let Some(cats) = (unsafe { slice(cats, n) }) else {
            return i.reject("fmi2SetDebugLogging", "categories is null but nCategories > 0");
        };
        let known = ["logEvents", "logStatusWarning", "logStatusDiscard", "logStatusError", "logStatusFatal", "logAll"];
        for &cat in cats {
            // SAFETY: each entry is a NUL-terminated string or null.
            let cat = unsafe { cstr(cat) }.unwrap_or("");
            if !known.contains(&cat) {
                return i.reject("fmi2SetDebugLogging", &format!("unknown log category '{}' (known: {})", cat, known.join(", ")));
            }
        }
        i.logging_on = on != fmi2False;
        fmi2OK
    })
}

/// # Safety
/// `c` must be null or a live instance of this FMU; pointer arguments must be valid as FMI 2.0 requires.
pub unsafe fn setup_experiment<M: Model>(c: fmi2Component, _tol_def: fmi2Boolean, _tol: f64, start: f64, stop_def: fmi2Boolean, stop: f64) -> fmi2Status {
    guard::<M>(c, "fmi2SetupExperiment", |i| {
        if let Err(s) = i.check_state("fmi2SetupExperiment", mask::INST) {
            return s;
        }
        if !start.is_finite() {
            return i.reject("fmi2SetupExperiment", &format!("startTime {} is not finite", start));
        }
        if stop_def != fmi2False && !(stop >= start) {
            return i.reject("fmi2SetupExperiment", &format!("stopTime {} is before startTime {}", stop, start));
        }
        i.snap.start_time = start;
        i.snap.time = start;
        i.snap.stop_time = if stop_def != fmi2False { Some(stop) } else { None };
        fmi2OK
    })
}

/// # Safety
/// `c` must be null or a live instance of this FMU; pointer arguments must be valid as FMI 2.0 requires.
pub unsafe fn enter_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    guard::<M>(c, "fmi2EnterInitializationMode", |i| {
        if let Err(s) = i.check_state("fmi2EnterInitializationMode", mask::INST) {
            return s;
        }
        let (st, sp) = (i.snap.start_time, i.snap.stop_time);
        match i.snap.model.enter_initialization(st, sp) {
            Ok(()) => {
                i.snap.state = State::InitializationMode;
                fmi2OK
            }
            Err(e) => i.fail("fmi2EnterInitializationMode", &e.message),
        }
    })
}

/// # Safety
/// `c` must be null or a live instance of this FMU; pointer arguments must be valid as FMI 2.0 requires.
pub unsafe fn exit_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    guard::<M>(c, "fmi2ExitInitializationMode", |i| {
        if let Err(s) = i.check_state("fmi2ExitInitializationMode", mask::INIT) {
            return s;
        }
        match i.snap.model.exit_initialization() {
            Ok(()) => {
                i.snap.state = State::StepComplete;
                i.snap.time = i.snap.start_time;
                i.snap.steps = 0;
                fmi2OK
            }
            Err(e) => i.fail("fmi2ExitInitializationMode", &e.message),
        }
    })
}

/// # Safety
/// `c` must be null or a live instance of this FMU; pointer arguments must be valid as FMI 2.0 requires.
pub unsafe fn terminate<M: Model>(c: fmi2Component) -> fmi2Status {
    guard::<M>(c, "fmi2Terminate", |i| {
        if let Err(s) = i.check_state("fmi2Terminate", mask::STEP | mask::FAIL) {
            return s;
        }
        i.snap.state = State::Terminated;
        fmi2OK
    })
}

/// # Safety
/// `c` must be null or a live instance of this FMU; pointer arguments must be valid as FMI 2.0 requires.
pub unsafe fn reset<M: Model>(c: fmi2Component) -> fmi2Status {
    guard::<M>(c, "fmi2Reset", |i| {
        if let Err(s) = i.check_state("fmi2Reset", mask::ANY) {
            return s;
        }
        i.snap = Snapshot {
            model: M::instantiate(&i.name, &i.resource_location),
            state: State::Instantiated,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            steps: 0,
        };
        fmi2OK
    })
}

macro_rules! getter {
    ($fname:ident, $cname:literal, $bt:expr, $t:ty, $get:ident, $conv:expr) => {
        /// # Safety
        /// `c` must be null or a live instance; `vr` and `value` must hold `nvr` elements.
        pub unsafe fn $fname<M: Model>(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut $t) -> fmi2Status {
            guard::<M>(c, $cname, |i| {
                if let Err(s) = i.check_state($cname, mask::GET) {
                    return s;
                }
                // SAFETY: the host passes arrays of nvr elements (checked for null when nvr > 0).
                let (Some(vr), Some(value)) = (unsafe { slice(vr, nvr) }, unsafe { slice_mut(value, nvr) }) else {
                    return i.reject($cname, "vr or value is null with nvr > 0");
                };
                for (k, &r) in vr.iter().enumerate() {
                    if let Err(s) = i.var($cname, $bt, r) {
                        return s;
                    }
                    match i.snap.model.$get(r) {
                        Ok(v) => value[k] = $conv(v),
                        Err(e) => return i.reject($cname, &e.message),
                    }
                }
                fmi2OK
            })
        }
    };
}
getter!(get_real, "fmi2GetReal", BaseType::Real, fmi2Real, get_real, |v: f64| v);
getter!(get_integer, "fmi2GetInteger", BaseType::Integer, fmi2Integer, get_integer, |v: i32| v);
getter!(get_boolean, "fmi2GetBoolean", BaseType::Boolean, fmi2Boolean, get_boolean, |v: bool| if v { fmi2True } else { fmi2False });

/// # Safety
/// `c` must be null or a live instance of this FMU; pointer arguments must be valid as FMI 2.0 requires.
pub unsafe fn get_string<M: Model>(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2String) -> fmi2Status {
    guard::<M>(c, "fmi2GetString", |i| {
        if let Err(s) = i.check_state("fmi2GetString", mask::GET) {
            return s;
        }
        // SAFETY: arrays of nvr elements from the host.
        let (Some(vr), Some(value)) = (unsafe { slice(vr, nvr) }, unsafe { slice_mut(value, nvr) }) else {
            return i.reject("fmi2GetString", "vr or value is null with nvr > 0");
        };
        // FMI 2.0: returned strings stay valid until the next call of a function of this instance.
        i.string_buf.clear();
        for (k, &r) in vr.iter().enumerate() {
            if let Err(s) = i.var("fmi2GetString", BaseType::String, r) {
                return s;
            }
            match i.snap.model.get_string(r) {
                Ok(v) => {
                    i.string_buf.push(CString::new(v.replace('\0', " ")).unwrap_or_default());
                    value[k] = i.string_buf.last().map(|s| s.as_ptr()).unwrap_or(std::ptr::null());
                }
                Err(e) => return i.reject("fmi2GetString", &e.message),
            }
        }
        fmi2OK
    })
}

macro_rules! setter {
    ($fname:ident, $cname:literal, $bt:expr, $t:ty, $set:ident, $conv:expr) => {
        /// # Safety
        /// `c` must be null or a live instance; `vr` and `value` must hold `nvr` elements.
        pub unsafe fn $fname<M: Model>(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const $t) -> fmi2Status {
            guard::<M>(c, $cname, |i| {
                if let Err(s) = i.check_state($cname, mask::SET) {
                    return s;
                }
                // SAFETY: the host passes arrays of nvr elements (checked for null when nvr > 0).
                let (Some(vr), Some(value)) = (unsafe { slice(vr, nvr) }, unsafe { slice(value, nvr) }) else {
                    return i.reject($cname, "vr or value is null with nvr > 0");
                };
                for (k, &r) in vr.iter().enumerate() {
                    let v = match i.var($cname, $bt, r) {
                        Ok(v) => v,
                        Err(s) => return s,
                    };
                    if let Err(s) = i.check_settable($cname, v) {
                        return s;
                    }
                    let x = value[k];
                    if let Err(e) = i.snap.model.$set(r, $conv(x)) {
                        let name = i.vars.names[v.name_idx].clone();
                        return i.reject($cname, &format!("'{}': {}", name, e.message));
                    }
                }
                fmi2OK
            })
        }
    };
}
setter!(set_real, "fmi2SetReal", BaseType::Real, fmi2Real, set_real, |v: f64| v);
setter!(set_integer, "fmi2SetInteger", BaseType::Integer, fmi2Integer, set_integer, |v: i32| v);
setter!(set_boolean, "fmi2SetBoolean", BaseType::Boolean, fmi2Boolean, set_boolean, |v: i32| v != fmi2False);

/// # Safety
/// `c` must be null or a live instance of this FMU; pointer arguments must be valid as FMI 2.0 requires.
pub unsafe fn set_string<M: Model>(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2String) -> fmi2Status {
    guard::<M>(c, "fmi2SetString", |i| {
        if let Err(s) = i.check_state("fmi2SetString", mask::SET) {
            return s;
        }
        // SAFETY: arrays of nvr elements from the host.
        let (Some(vr), Some(value)) = (unsafe { slice(vr, nvr) }, unsafe { slice(value, nvr) }) else {
            return i.reject("fmi2SetString", "vr or value is null with nvr > 0");
        };
        for (k, &r) in vr.iter().enumerate() {
            let v = match i.var("fmi2SetString", BaseType::String, r) {
                Ok(v) => v,
                Err(s) => return s,
            };
            if let Err(s) = i.check_settable("fmi2SetString", v) {
                return s;
            }
            // SAFETY: each entry is a NUL-terminated string or null.
            let Some(x) = (unsafe { cstr(value[k]) }) else {
                return i.reject("fmi2SetString", "a string value is null");
            };
            if let Err(e) = i.snap.model.set_string(r, x) {
                return i.reject("fmi2SetString", &e.message);
            }
        }
        fmi2OK
    })
}

/// # Safety
/// `c` must be null or a live instance of this FMU; pointer arguments must be valid as FMI 2.0 requires.
pub unsafe fn get_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    guard::<M>(c, "fmi2GetFMUstate", |i| {
        if let Err(s) = i.check_state("fmi2GetFMUstate", mask::ANY) {
            return s;
        }
        if state.is_null() {
            return i.reject("fmi2GetFMUstate", "FMUstate is null");
        }
        // SAFETY: non-null pointer to an fmi2FMUstate slot provided by the host.
        let slot = unsafe { &mut *state };
        if !slot.is_null() && i.states.contains(&(*slot as usize)) {
            // Overwrite the given state in place (FMI 2.0 section 2.1.8).
            // SAFETY: the pointer is one of ours (checked against `states`).
            let s = unsafe { &mut *(*slot as *mut Snapshot<M>) };
            *s = i.snap.clone();
        } else {
            let p = Box::into_raw(Box::new(i.snap.clone()));
            i.states.insert(p as usize);
            *slot = p as fmi2FMUstate;
        }
        fmi2OK
    })
}

/// # Safety
/// `c` must be null or a live instance of this FMU; pointer arguments must be valid as FMI 2.0 requires.
pub unsafe fn set_fmu_state<M: Model>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    guard::<M>(c, "fmi2SetFMUstate", |i| {
        if let Err(s) = i.check_state("fmi2SetFMUstate", mask::ANY) {
            return s;
        }
        if state.is_null() || !i.states.contains(&(state as usize)) {
            return i.reject("fmi2SetFMUstate", "FMUstate was not created by fmi2GetFMUstate or fmi2DeSerializeFMUstate of this instance, or it was freed");
        }
        // SAFETY: the pointer is one of ours (checked against `states`).
        let s = unsafe { &*(state as *const Snapshot<M>) };
        i.snap = s.clone();
        fmi2OK
    })
}

/// # Safety
/// `c` must be null or a live instance of this FMU; pointer arguments must be valid as FMI 2.0 requires.
pub unsafe fn free_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    guard::<M>(c, "fmi2FreeFMUstate", |i| {
        if state.is_null() {
            return i.reject("fmi2FreeFMUstate", "FMUstate is null");
        }
        // SAFETY: non-null pointer to the host's fmi2FMUstate slot.
        let slot = unsafe { &mut *state };
        if slot.is_null() {
            return fmi2OK; // freeing a null state is a no-op
        }
        if !i.states.remove(&(*slot as usize)) {
            return i.reject("fmi2FreeFMUstate", "FMUstate was not created by this instance or was already freed");
        }
        // SAFETY: one of ours, removed from the registry, freed once.
        drop(unsafe { Box::from_raw(*slot as *mut Snapshot<M>) });
        *slot = std::ptr::null_mut();
        fmi2OK
    })
}

fn serialize_snapshot<M: Model>(i: &Instance<M>, s: &Snapshot<M>) -> Result<Vec<u8>, String> {
    let body = bincode::serialize(s).map_err(|e| e.to_string())?;
    let mut out = Vec::with_capacity(body.len() + 48);
    out.extend_from_slice(SERIAL_MAGIC);
    let g = i.guid.as_bytes();
    out.extend_from_slice(&(g.len() as u32).to_le_bytes());
    out.extend_from_slice(g);
    out.extend_from_slice(&body);
    Ok(out)
}

/// # Safety
/// `c` must be null or a live instance of this FMU; pointer arguments must be valid as FMI 2.0 requires.
pub unsafe fn serialized_fmu_state_size<M: Model>(c: fmi2Component, state: fmi2FMUstate, size: *mut usize) -> fmi2Status {
    guard::<M>(c, "fmi2SerializedFMUstateSize", |i| {
        if size.is_null() || state.is_null() || !i.states.contains(&(state as usize)) {
            return i.reject("fmi2SerializedFMUstateSize", "size is null or FMUstate is not a state of this instance");
        }
        // SAFETY: one of ours (checked).
        let s = unsafe { &*(state as *const Snapshot<M>) };
        match serialize_snapshot(i, s) {
            Ok(b) => {
                // SAFETY: non-null pointer from the host.
                unsafe { *size = b.len() };
                fmi2OK
            }
            Err(e) => i.reject("fmi2SerializedFMUstateSize", &e),
        }
    })
}

/// # Safety
/// `c` must be null or a live instance of this FMU; pointer arguments must be valid as FMI 2.0 requires.
pub unsafe fn serialize_fmu_state<M: Model>(c: fmi2Component, state: fmi2FMUstate, buf: *mut fmi2Byte, size: usize) -> fmi2Status {
    guard::<M>(c, "fmi2SerializeFMUstate", |i| {
        if state.is_null() || !i.states.contains(&(state as usize)) {
            return i.reject("fmi2SerializeFMUstate", "FMUstate is not a state of this instance");
        }
        // SAFETY: one of ours (checked).
        let s = unsafe { &*(state as *const Snapshot<M>) };
        let bytes = match serialize_snapshot(i, s) {
            Ok(b) => b,
            Err(e) => return i.reject("fmi2SerializeFMUstate", &e),
        };
        if bytes.len() != size {
            return i.reject("fmi2SerializeFMUstate", &format!("buffer size {} differs from fmi2SerializedFMUstateSize {}", size, bytes.len()));
        }
        // SAFETY: the host provides a buffer of `size` bytes (null checked by slice_mut).
        let Some(dst) = (unsafe { slice_mut(buf as *mut u8, size) }) else {
            return i.reject("fmi2SerializeFMUstate", "serializedState is null");
        };
        dst.copy_from_slice(&bytes);
        fmi2OK
    })
}

/// # Safety
/// `c` must be null or a live instance of this FMU; pointer arguments must be valid as FMI 2.0 requires.
pub unsafe fn deserialize_fmu_state<M: Model>(c: fmi2Component, buf: *const fmi2Byte, size: usize, state: *mut fmi2FMUstate) -> fmi2Status {
    guard::<M>(c, "fmi2DeSerializeFMUstate", |i| {
        if state.is_null() {
            return i.reject("fmi2DeSerializeFMUstate", "FMUstate is null");
        }
        // SAFETY: the host provides `size` bytes.
        let Some(b) = (unsafe { slice(buf as *const u8, size) }) else {
            return i.reject("fmi2DeSerializeFMUstate", "serializedState is null");
        };
        let g = i.guid.as_bytes();
        let hdr = SERIAL_MAGIC.len() + 4 + g.len();
        if b.len() < hdr || &b[..8] != SERIAL_MAGIC || b[8..12] != (g.len() as u32).to_le_bytes() || &b[12..hdr] != g {
            return i.reject("fmi2DeSerializeFMUstate", "the bytes are not a serialized state of this FMU (wrong header or GUID)");
        }
        let snap: Snapshot<M> = match bincode::deserialize(&b[hdr..]) {
            Ok(s) => s,
            Err(e) => return i.reject("fmi2DeSerializeFMUstate", &format!("corrupt serialized state: {}", e)),
        };
        // SAFETY: non-null slot from the host.
        let slot = unsafe { &mut *state };
        if !slot.is_null() && i.states.contains(&(*slot as usize)) {
            // SAFETY: one of ours.
            unsafe { *(*slot as *mut Snapshot<M>) = snap };
        } else {
            let p = Box::into_raw(Box::new(snap));
            i.states.insert(p as usize);
            *slot = p as fmi2FMUstate;
        }
        fmi2OK
    })
}

/// # Safety
/// `c` must be null or a live instance of this FMU; pointer arguments must be valid as FMI 2.0 requires.
pub unsafe fn get_directional_derivative<M: Model>(c: fmi2Component) -> fmi2Status {
    guard::<M>(c, "fmi2GetDirectionalDerivative", |i| i.reject("fmi2GetDirectionalDerivative", "not supported (providesDirectionalDerivative=\"false\")"))
}

/// # Safety
/// `c` must be null or a live instance of this FMU; pointer arguments must be valid as FMI 2.0 requires.
pub unsafe fn set_real_input_derivatives<M: Model>(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, order: *const fmi2Integer, value: *const fmi2Real) -> fmi2Status {
    guard::<M>(c, "fmi2SetRealInputDerivatives", |i| {
        if let Err(s) = i.check_state("fmi2SetRealInputDerivatives", mask::SET) {
            return s;
        }
        // SAFETY: arrays of nvr elements from the host.
        let (Some(vr), Some(order), Some(value)) = (unsafe { slice(vr, nvr) }, unsafe { slice(order, nvr) }, unsafe { slice(value, nvr) }) else {
            return i.reject("fmi2SetRealInputDerivatives", "vr, order or value is null with nvr > 0");
        };
        for k in 0..nvr {
            let v = match i.var("fmi2SetRealInputDerivatives", BaseType::Real, vr[k]) {
                Ok(v) => v,
                Err(s) => return s,
            };
            if v.causality != Causality::Input {
                let n = i.vars.names[v.name_idx].clone();
                return i.reject("fmi2SetRealInputDerivatives", &format!("'{}' is not an input", n));
            }
            if let Err(e) = i.snap.model.set_real_input_derivative(vr[k], order[k], value[k]) {
                return i.reject("fmi2SetRealInputDerivatives", &e.message);
            }
        }
        fmi2OK
    })
}

/// # Safety
/// `c` must be null or a live instance of this FMU; pointer arguments must be valid as FMI 2.0 requires.
pub unsafe fn get_real_output_derivatives<M: Model>(c: fmi2Component) -> fmi2Status {
    guard::<M>(c, "fmi2GetRealOutputDerivatives", |i| i.reject("fmi2GetRealOutputDerivatives", "not supported (maxOutputDerivativeOrder=\"0\")"))
}

/// # Safety
/// `c` must be null or a live instance of this FMU; pointer arguments must be valid as FMI 2.0 requires.
pub unsafe fn do_step<M: Model>(c: fmi2Component, t: f64, h: f64, _no_set_prior: fmi2Boolean) -> fmi2Status {
    guard::<M>(c, "fmi2DoStep", |i| {
        if let Err(s) = i.check_state("fmi2DoStep", mask::STEP) {
            return s;
        }
        if !(h > 0.0) || !h.is_finite() {
            return i.reject("fmi2DoStep", &format!("communicationStepSize {} must be positive and finite", h));
        }
        // The host owns time: t must be where this instance is (to within rounding of start + n·h).
        let tol = 1e-9 * (1.0 + t.abs().max(i.snap.time.abs()));
        if !t.is_finite() || (t - i.snap.time).abs() > tol.max(1e-6 * h) {
            return i.reject("fmi2DoStep", &format!("currentCommunicationPoint {} differs from the instance's time {}; steps must be contiguous (use fmi2SetFMUstate to go back)", t, i.snap.time));
        }
        if let Some(stop) = i.snap.stop_time {
            if t + h > stop + 1e-9 * (1.0 + stop.abs()) + 1e-6 * h {
                return i.reject("fmi2DoStep", &format!("step to {} goes beyond stopTime {} given in fmi2SetupExperiment", t + h, stop));
            }
        }
        match i.snap.model.do_step(t, h) {
            Ok(()) => {
                i.snap.time = t + h;
                i.snap.steps += 1;
                fmi2OK
            }
            Err(e) if e.discard => {
                i.log(fmi2Discard, "logStatusDiscard", &format!("fmi2DoStep: {}", e.message));
                i.snap.state = State::StepFailed;
                fmi2Discard
            }
            Err(e) => i.fail("fmi2DoStep", &format!("at t = {}: {}", t, e.message)),
        }
    })
}

/// # Safety
/// `c` must be null or a live instance of this FMU; pointer arguments must be valid as FMI 2.0 requires.
pub unsafe fn cancel_step<M: Model>(c: fmi2Component) -> fmi2Status {
    guard::<M>(c, "fmi2CancelStep", |i| i.reject("fmi2CancelStep", "not supported: doStep is synchronous (canRunAsynchronuously=\"false\")"))
}

/// # Safety
/// `c` must be null or a live instance of this FMU; pointer arguments must be valid as FMI 2.0 requires.
pub unsafe fn get_status<M: Model>(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Status) -> fmi2Status {
    guard::<M>(c, "fmi2GetStatus", |i| {
        if let Err(s) = i.check_state("fmi2GetStatus", mask::STATUS) {
            return s;
        }
        if value.is_null() || kind != fmi2DoStepStatus {
            return i.reject("fmi2GetStatus", "only fmi2DoStepStatus is available, with a non-null value pointer");
        }
        // SAFETY: non-null pointer from the host.
        unsafe { *value = if i.snap.state == State::StepFailed { fmi2Discard } else { fmi2OK } };
        fmi2OK
    })
}

/// # Safety
/// `c` must be null or a live instance of this FMU; pointer arguments must be valid as FMI 2.0 requires.
pub unsafe fn get_real_status<M: Model>(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status {
    guard::<M>(c, "fmi2GetRealStatus", |i| {
        if let Err(s) = i.check_state("fmi2GetRealStatus", mask::STATUS) {
            return s;
        }
        if value.is_null() || kind != fmi2LastSuccessfulTime {
            return i.reject("fmi2GetRealStatus", "only fmi2LastSuccessfulTime is available, with a non-null value pointer");
        }
        // SAFETY: non-null pointer from the host.
        unsafe { *value = i.snap.time };
        fmi2OK
    })
}

/// # Safety
/// `c` must be null or a live instance of this FMU; pointer arguments must be valid as FMI 2.0 requires.
pub unsafe fn get_integer_status<M: Model>(c: fmi2Component) -> fmi2Status {
    guard::<M>(c, "fmi2GetIntegerStatus", |i| i.reject("fmi2GetIntegerStatus", "no Integer status is defined for Co-Simulation in FMI 2.0"))
}

/// # Safety
/// `c` must be null or a live instance of this FMU; pointer arguments must be valid as FMI 2.0 requires.
pub unsafe fn get_boolean_status<M: Model>(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Boolean) -> fmi2Status {
    guard::<M>(c, "fmi2GetBooleanStatus", |i| {
        if let Err(s) = i.check_state("fmi2GetBooleanStatus", mask::STATUS) {
            return s;
        }
        if value.is_null() || kind != fmi2Terminated {
            return i.reject("fmi2GetBooleanStatus", "only fmi2Terminated is available, with a non-null value pointer");
        }
        // SAFETY: non-null pointer from the host.
        unsafe { *value = fmi2False };
        fmi2OK
    })
}

/// # Safety
/// `c` must be null or a live instance of this FMU; pointer arguments must be valid as FMI 2.0 requires.
pub unsafe fn get_string_status<M: Model>(c: fmi2Component) -> fmi2Status {
    guard::<M>(c, "fmi2GetStringStatus", |i| i.reject("fmi2GetStringStatus", "fmi2PendingStatus is not used: doStep is synchronous"))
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

/// Emit every `fmi2*` symbol of FMI 2.0 Co-Simulation (common functions + CS functions) for a type
/// implementing [`Model`]. Each symbol is checked at compile time against the header typedef.
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        /// The exported `fmi2*` symbols (public so in-process tests can call them directly).
        pub mod fmi2_exports {
            #![allow(non_snake_case, clippy::missing_safety_doc)]
            use super::*;
            use $crate::abi::*;
            use $crate::export as x;
            type M = $model;

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetTypesPlatform() -> *const ::std::os::raw::c_char { x::c_ptr(x::TYPES_PLATFORM) }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetVersion() -> *const ::std::os::raw::c_char { x::c_ptr(x::VERSION) }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetDebugLogging(c: fmi2Component, on: fmi2Boolean, n: usize, cats: *const fmi2String) -> fmi2Status { x::set_debug_logging::<M>(c, on, n, cats) }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Instantiate(name: fmi2String, ty: fmi2Type, guid: fmi2String, res: fmi2String, f: *const fmi2CallbackFunctions, vis: fmi2Boolean, log: fmi2Boolean) -> fmi2Component {
                // SAFETY: arguments come from the host per FMI 2.0.
                unsafe { x::instantiate::<M>(name, ty, guid, res, f, vis, log) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
                // SAFETY: c is null or an instance of ours not yet freed.
                unsafe { x::free_instance::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetupExperiment(c: fmi2Component, td: fmi2Boolean, tol: fmi2Real, t0: fmi2Real, sd: fmi2Boolean, t1: fmi2Real) -> fmi2Status { x::setup_experiment::<M>(c, td, tol, t0, sd, t1) }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status { x::enter_initialization_mode::<M>(c) }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status { x::exit_initialization_mode::<M>(c) }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status { x::terminate::<M>(c) }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status { x::reset::<M>(c) }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetReal(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *mut fmi2Real) -> fmi2Status { x::get_real::<M>(c, vr, n, v) }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetInteger(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *mut fmi2Integer) -> fmi2Status { x::get_integer::<M>(c, vr, n, v) }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBoolean(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *mut fmi2Boolean) -> fmi2Status { x::get_boolean::<M>(c, vr, n, v) }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetString(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *mut fmi2String) -> fmi2Status { x::get_string::<M>(c, vr, n, v) }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetReal(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *const fmi2Real) -> fmi2Status { x::set_real::<M>(c, vr, n, v) }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetInteger(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *const fmi2Integer) -> fmi2Status { x::set_integer::<M>(c, vr, n, v) }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetBoolean(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *const fmi2Boolean) -> fmi2Status { x::set_boolean::<M>(c, vr, n, v) }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetString(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *const fmi2String) -> fmi2Status { x::set_string::<M>(c, vr, n, v) }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status { x::get_fmu_state::<M>(c, s) }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, s: fmi2FMUstate) -> fmi2Status { x::set_fmu_state::<M>(c, s) }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeFMUstate(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status { x::free_fmu_state::<M>(c, s) }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(c: fmi2Component, s: fmi2FMUstate, size: *mut usize) -> fmi2Status { x::serialized_fmu_state_size::<M>(c, s, size) }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(c: fmi2Component, s: fmi2FMUstate, b: *mut fmi2Byte, n: usize) -> fmi2Status { x::serialize_fmu_state::<M>(c, s, b, n) }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(c: fmi2Component, b: *const fmi2Byte, n: usize, s: *mut fmi2FMUstate) -> fmi2Status { x::deserialize_fmu_state::<M>(c, b, n, s) }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(c: fmi2Component, _u: *const fmi2ValueReference, _nu: usize, _k: *const fmi2ValueReference, _nk: usize, _dk: *const fmi2Real, _du: *mut fmi2Real) -> fmi2Status { x::get_directional_derivative::<M>(c) }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, o: *const fmi2Integer, v: *const fmi2Real) -> fmi2Status { x::set_real_input_derivatives::<M>(c, vr, n, o, v) }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(c: fmi2Component, _vr: *const fmi2ValueReference, _n: usize, _o: *const fmi2Integer, _v: *mut fmi2Real) -> fmi2Status { x::get_real_output_derivatives::<M>(c) }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DoStep(c: fmi2Component, t: fmi2Real, h: fmi2Real, nsp: fmi2Boolean) -> fmi2Status { x::do_step::<M>(c, t, h, nsp) }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status { x::cancel_step::<M>(c) }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStatus(c: fmi2Component, k: fmi2StatusKind, v: *mut fmi2Status) -> fmi2Status { x::get_status::<M>(c, k, v) }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealStatus(c: fmi2Component, k: fmi2StatusKind, v: *mut fmi2Real) -> fmi2Status { x::get_real_status::<M>(c, k, v) }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(c: fmi2Component, _k: fmi2StatusKind, _v: *mut fmi2Integer) -> fmi2Status { x::get_integer_status::<M>(c) }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(c: fmi2Component, k: fmi2StatusKind, v: *mut fmi2Boolean) -> fmi2Status { x::get_boolean_status::<M>(c, k, v) }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStringStatus(c: fmi2Component, _k: fmi2StatusKind, _v: *mut fmi2String) -> fmi2Status { x::get_string_status::<M>(c) }

            // Compile-time signature checks against the header typedefs.
            const _: fmi2GetTypesPlatformTYPE = fmi2GetTypesPlatform;
            const _: fmi2GetVersionTYPE = fmi2GetVersion;
            const _: fmi2SetDebugLoggingTYPE = fmi2SetDebugLogging;
            const _: fmi2InstantiateTYPE = fmi2Instantiate;
            const _: fmi2FreeInstanceTYPE = fmi2FreeInstance;
            const _: fmi2SetupExperimentTYPE = fmi2SetupExperiment;
            const _: fmi2EnterInitializationModeTYPE = fmi2EnterInitializationMode;
            const _: fmi2ExitInitializationModeTYPE = fmi2ExitInitializationMode;
            const _: fmi2TerminateTYPE = fmi2Terminate;
            const _: fmi2ResetTYPE = fmi2Reset;
            const _: fmi2GetRealTYPE = fmi2GetReal;
            const _: fmi2GetIntegerTYPE = fmi2GetInteger;
            const _: fmi2GetBooleanTYPE = fmi2GetBoolean;
            const _: fmi2GetStringTYPE = fmi2GetString;
            const _: fmi2SetRealTYPE = fmi2SetReal;
            const _: fmi2SetIntegerTYPE = fmi2SetInteger;
            const _: fmi2SetBooleanTYPE = fmi2SetBoolean;
            const _: fmi2SetStringTYPE = fmi2SetString;
            const _: fmi2GetFMUstateTYPE = fmi2GetFMUstate;
            const _: fmi2SetFMUstateTYPE = fmi2SetFMUstate;
            const _: fmi2FreeFMUstateTYPE = fmi2FreeFMUstate;
            const _: fmi2SerializedFMUstateSizeTYPE = fmi2SerializedFMUstateSize;
            const _: fmi2SerializeFMUstateTYPE = fmi2SerializeFMUstate;
            const _: fmi2DeSerializeFMUstateTYPE = fmi2DeSerializeFMUstate;
            const _: fmi2GetDirectionalDerivativeTYPE = fmi2GetDirectionalDerivative;
            const _: fmi2SetRealInputDerivativesTYPE = fmi2SetRealInputDerivatives;
            const _: fmi2GetRealOutputDerivativesTYPE = fmi2GetRealOutputDerivatives;
            const _: fmi2DoStepTYPE = fmi2DoStep;
            const _: fmi2CancelStepTYPE = fmi2CancelStep;
            const _: fmi2GetStatusTYPE = fmi2GetStatus;
            const _: fmi2GetRealStatusTYPE = fmi2GetRealStatus;
            const _: fmi2GetIntegerStatusTYPE = fmi2GetIntegerStatus;
            const _: fmi2GetBooleanStatusTYPE = fmi2GetBooleanStatus;
            const _: fmi2GetStringStatusTYPE = fmi2GetStringStatus;
        }
    };
}
