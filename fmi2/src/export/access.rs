//! fmi2Get/Set of each base type: every value reference is looked up once in the registry
//! ([`super::instance`]), checked there for settability, and then handed to the model.

use super::instance::{instance, cstr, guard, mask, slice, slice_mut};
use super::Model;
use crate::abi::*;
use crate::description::BaseType;
use std::ffi::CString;

macro_rules! getter {
    ($fname:ident, $cname:literal, $bt:expr, $t:ty, $get:ident, $conv:expr) => {
        /// # Safety
        /// `c` must be null or a live instance; `vr` and `value` must hold `nvr` elements.
        pub unsafe fn $fname<M: Model>(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut $t) -> fmi2Status {
            // SAFETY: `c` is null or a live instance of this FMU and the pointers are valid as FMI 2.0
            // requires (this function's own contract).
            let Some(inst) = (unsafe { instance::<M>(c) }) else { return fmi2Error };
            guard(inst, $cname, mask::GET, |i| {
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
    // SAFETY: `c` is null or a live instance of this FMU and the pointers are valid as FMI 2.0
    // requires (this function's own contract).
    let Some(inst) = (unsafe { instance::<M>(c) }) else { return fmi2Error };
    guard(inst, "fmi2GetString", mask::GET, |i| {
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
            // SAFETY: `c` is null or a live instance of this FMU and the pointers are valid as FMI 2.0
            // requires (this function's own contract).
            let Some(inst) = (unsafe { instance::<M>(c) }) else { return fmi2Error };
            guard(inst, $cname, mask::SET, |i| {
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
                        let name = i.info.vars.names[v.name_idx].clone();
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
    // SAFETY: `c` is null or a live instance of this FMU and the pointers are valid as FMI 2.0
    // requires (this function's own contract).
    let Some(inst) = (unsafe { instance::<M>(c) }) else { return fmi2Error };
    guard(inst, "fmi2SetString", mask::SET, |i| {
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

