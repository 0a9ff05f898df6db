//! The life cycle and the Co-Simulation functions: instantiation, experiment setup,
//! initialization, termination, reset, the step, the status queries, input and output
//! derivatives. `export_fmu!` emits thin extern "C" wrappers around these.

use super::instance::{instance, barrier, cstr, guard, mask, model_info, slice, Instance, Snapshot, State};
use super::Model;
use crate::abi::*;
use crate::description::{BaseType, Causality};
use std::collections::HashSet;
use std::ffi::{CStr, CString};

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
        let info = model_info::<M>();
        if fmu_type != fmi2CoSimulation {
            early_log(&format!("fmi2Instantiate: fmuType {} requested, but this FMU supports only Co-Simulation (fmi2CoSimulation = 1)", fmu_type));
            return std::ptr::null_mut();
        }
        // SAFETY: as above.
        let given = unsafe { cstr(guid) }.unwrap_or("");
        if given != info.description.guid {
            early_log(&format!("fmi2Instantiate: GUID '{}' does not match this FMU's GUID '{}'; the modelDescription.xml and the binary come from different builds", given, info.description.guid));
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
            info,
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
    // SAFETY: `c` is null or a live instance of this FMU and the pointers are valid as FMI 2.0
    // requires (this function's own contract).
    let Some(inst) = (unsafe { instance::<M>(c) }) else { return fmi2Error };
    guard(inst, "fmi2SetDebugLogging", mask::ANY, |i| {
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
    // SAFETY: `c` is null or a live instance of this FMU and the pointers are valid as FMI 2.0
    // requires (this function's own contract).
    let Some(inst) = (unsafe { instance::<M>(c) }) else { return fmi2Error };
    guard(inst, "fmi2SetupExperiment", mask::INST, |i| {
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
    // SAFETY: `c` is null or a live instance of this FMU and the pointers are valid as FMI 2.0
    // requires (this function's own contract).
    let Some(inst) = (unsafe { instance::<M>(c) }) else { return fmi2Error };
    guard(inst, "fmi2EnterInitializationMode", mask::INST, |i| {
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
    // SAFETY: `c` is null or a live instance of this FMU and the pointers are valid as FMI 2.0
    // requires (this function's own contract).
    let Some(inst) = (unsafe { instance::<M>(c) }) else { return fmi2Error };
    guard(inst, "fmi2ExitInitializationMode", mask::INIT, |i| {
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
    // SAFETY: `c` is null or a live instance of this FMU and the pointers are valid as FMI 2.0
    // requires (this function's own contract).
    let Some(inst) = (unsafe { instance::<M>(c) }) else { return fmi2Error };
    guard(inst, "fmi2Terminate", mask::STEP | mask::FAIL, |i| {
        i.snap.state = State::Terminated;
        fmi2OK
    })
}

/// # Safety
/// `c` must be null or a live instance of this FMU; pointer arguments must be valid as FMI 2.0 requires.
pub unsafe fn reset<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `c` is null or a live instance of this FMU and the pointers are valid as FMI 2.0
    // requires (this function's own contract).
    let Some(inst) = (unsafe { instance::<M>(c) }) else { return fmi2Error };
    guard(inst, "fmi2Reset", mask::ANY, |i| {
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

/// # Safety
/// `c` must be null or a live instance of this FMU; pointer arguments must be valid as FMI 2.0 requires.
pub unsafe fn get_directional_derivative<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `c` is null or a live instance of this FMU and the pointers are valid as FMI 2.0
    // requires (this function's own contract).
    let Some(inst) = (unsafe { instance::<M>(c) }) else { return fmi2Error };
    guard(inst, "fmi2GetDirectionalDerivative", mask::ANY, |i| i.reject("fmi2GetDirectionalDerivative", "not supported (providesDirectionalDerivative=\"false\")"))
}

/// # Safety
/// `c` must be null or a live instance of this FMU; pointer arguments must be valid as FMI 2.0 requires.
pub unsafe fn set_real_input_derivatives<M: Model>(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, order: *const fmi2Integer, value: *const fmi2Real) -> fmi2Status {
    // SAFETY: `c` is null or a live instance of this FMU and the pointers are valid as FMI 2.0
    // requires (this function's own contract).
    let Some(inst) = (unsafe { instance::<M>(c) }) else { return fmi2Error };
    guard(inst, "fmi2SetRealInputDerivatives", mask::SET, |i| {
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
                let n = i.info.vars.names[v.name_idx].clone();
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
    // SAFETY: `c` is null or a live instance of this FMU and the pointers are valid as FMI 2.0
    // requires (this function's own contract).
    let Some(inst) = (unsafe { instance::<M>(c) }) else { return fmi2Error };
    guard(inst, "fmi2GetRealOutputDerivatives", mask::ANY, |i| i.reject("fmi2GetRealOutputDerivatives", "not supported (maxOutputDerivativeOrder=\"0\")"))
}

/// The communication point as the model sees it: `t` rounded to the nearest nanosecond.
///
/// Masters keep time in two ways. cosim and libcosim count whole steps (start + k·h, or integer
/// nanoseconds); FMPy, ecos and OMSimulator add the step up (`time += h`), so after 80 000 steps of
/// 1 ms their clock is some 1e-11 s off the grid. A model that evaluates waves at that time then
/// differs in the last bits, and a run with many end-stop hits carries that into visible
/// differences (1e-3 of the wire tension in waves-3.5m, docs/interop.md). Both clocks are far closer
/// than half a nanosecond to the same grid point, so rounding gives every master the same time, and
/// the same answer. The price is a time resolution of 1 ns in the forcing, which a physical model
/// stepped in milliseconds does not notice. Beyond 2^53 ns (104 days) `t` is passed unchanged.
pub fn grid_time(t: f64) -> f64 {
    const NS: f64 = 1e9;
    let n = (t * NS).round();
    if n.abs() < 9.0e15 { n / NS } else { t }
}

/// The communication step as the model sees it: `h` rounded to the nearest nanosecond when it is
/// within 1e-9 of its size of that (the last bits that masters lose when they pass the step as a
/// difference of two times, `t_next - t`, or convert it from integer nanoseconds, as libcosim and
/// OMSimulator do); any other step is passed unchanged. With [`grid_time`] the model then
/// integrates from the same time over the same step in every master.
pub fn grid_step(h: f64) -> f64 {
    let g = grid_time(h);
    if g > 0.0 && (g - h).abs() <= 1e-9 * h { g } else { h }
}

/// # Safety
/// `c` must be null or a live instance of this FMU; pointer arguments must be valid as FMI 2.0 requires.
pub unsafe fn do_step<M: Model>(c: fmi2Component, t: f64, h: f64, _no_set_prior: fmi2Boolean) -> fmi2Status {
    // SAFETY: `c` is null or a live instance of this FMU and the pointers are valid as FMI 2.0
    // requires (this function's own contract).
    let Some(inst) = (unsafe { instance::<M>(c) }) else { return fmi2Error };
    guard(inst, "fmi2DoStep", mask::STEP, |i| {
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
        match i.snap.model.do_step(grid_time(t), grid_step(h)) {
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
    // SAFETY: `c` is null or a live instance of this FMU and the pointers are valid as FMI 2.0
    // requires (this function's own contract).
    let Some(inst) = (unsafe { instance::<M>(c) }) else { return fmi2Error };
    guard(inst, "fmi2CancelStep", mask::ANY, |i| i.reject("fmi2CancelStep", "not supported: doStep is synchronous (canRunAsynchronuously=\"false\")"))
}

/// # Safety
/// `c` must be null or a live instance of this FMU; pointer arguments must be valid as FMI 2.0 requires.
pub unsafe fn get_status<M: Model>(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Status) -> fmi2Status {
    // SAFETY: `c` is null or a live instance of this FMU and the pointers are valid as FMI 2.0
    // requires (this function's own contract).
    let Some(inst) = (unsafe { instance::<M>(c) }) else { return fmi2Error };
    guard(inst, "fmi2GetStatus", mask::STATUS, |i| {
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
    // SAFETY: `c` is null or a live instance of this FMU and the pointers are valid as FMI 2.0
    // requires (this function's own contract).
    let Some(inst) = (unsafe { instance::<M>(c) }) else { return fmi2Error };
    guard(inst, "fmi2GetRealStatus", mask::STATUS, |i| {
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
    // SAFETY: `c` is null or a live instance of this FMU and the pointers are valid as FMI 2.0
    // requires (this function's own contract).
    let Some(inst) = (unsafe { instance::<M>(c) }) else { return fmi2Error };
    guard(inst, "fmi2GetIntegerStatus", mask::ANY, |i| i.reject("fmi2GetIntegerStatus", "no Integer status is defined for Co-Simulation in FMI 2.0"))
}

/// # Safety
/// `c` must be null or a live instance of this FMU; pointer arguments must be valid as FMI 2.0 requires.
pub unsafe fn get_boolean_status<M: Model>(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Boolean) -> fmi2Status {
    // SAFETY: `c` is null or a live instance of this FMU and the pointers are valid as FMI 2.0
    // requires (this function's own contract).
    let Some(inst) = (unsafe { instance::<M>(c) }) else { return fmi2Error };
    guard(inst, "fmi2GetBooleanStatus", mask::STATUS, |i| {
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
    // SAFETY: `c` is null or a live instance of this FMU and the pointers are valid as FMI 2.0
    // requires (this function's own contract).
    let Some(inst) = (unsafe { instance::<M>(c) }) else { return fmi2Error };
    guard(inst, "fmi2GetStringStatus", mask::ANY, |i| i.reject("fmi2GetStringStatus", "fmi2PendingStatus is not used: doStep is synchronous"))
}

