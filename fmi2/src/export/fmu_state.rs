//! FMU state: fmi2GetFMUstate, fmi2SetFMUstate, fmi2FreeFMUstate and the serialization
//! (a header with a magic number and the GUID, then the snapshot in bincode). A state read back
//! is checked by [`Model::check_restored`] before it is accepted.

use super::instance::{instance, guard, mask, slice, slice_mut, Instance, Snapshot};
use super::Model;
use crate::abi::*;

const SERIAL_MAGIC: &[u8; 8] = b"RCFMUST1";

/// # Safety
/// `c` must be null or a live instance of this FMU; pointer arguments must be valid as FMI 2.0 requires.
pub unsafe fn get_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: `c` is null or a live instance of this FMU and the pointers are valid as FMI 2.0
    // requires (this function's own contract).
    let Some(inst) = (unsafe { instance::<M>(c) }) else { return fmi2Error };
    guard(inst, "fmi2GetFMUstate", mask::ANY, |i| {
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
    // SAFETY: `c` is null or a live instance of this FMU and the pointers are valid as FMI 2.0
    // requires (this function's own contract).
    let Some(inst) = (unsafe { instance::<M>(c) }) else { return fmi2Error };
    guard(inst, "fmi2SetFMUstate", mask::ANY, |i| {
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
    // SAFETY: `c` is null or a live instance of this FMU and the pointers are valid as FMI 2.0
    // requires (this function's own contract).
    let Some(inst) = (unsafe { instance::<M>(c) }) else { return fmi2Error };
    guard(inst, "fmi2FreeFMUstate", mask::ANY, |i| {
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
    let g = i.info.description.guid.as_bytes();
    out.extend_from_slice(&(g.len() as u32).to_le_bytes());
    out.extend_from_slice(g);
    out.extend_from_slice(&body);
    Ok(out)
}

/// # Safety
/// `c` must be null or a live instance of this FMU; pointer arguments must be valid as FMI 2.0 requires.
pub unsafe fn serialized_fmu_state_size<M: Model>(c: fmi2Component, state: fmi2FMUstate, size: *mut usize) -> fmi2Status {
    // SAFETY: `c` is null or a live instance of this FMU and the pointers are valid as FMI 2.0
    // requires (this function's own contract).
    let Some(inst) = (unsafe { instance::<M>(c) }) else { return fmi2Error };
    guard(inst, "fmi2SerializedFMUstateSize", mask::ANY, |i| {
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
    // SAFETY: `c` is null or a live instance of this FMU and the pointers are valid as FMI 2.0
    // requires (this function's own contract).
    let Some(inst) = (unsafe { instance::<M>(c) }) else { return fmi2Error };
    guard(inst, "fmi2SerializeFMUstate", mask::ANY, |i| {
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
    // SAFETY: `c` is null or a live instance of this FMU and the pointers are valid as FMI 2.0
    // requires (this function's own contract).
    let Some(inst) = (unsafe { instance::<M>(c) }) else { return fmi2Error };
    guard(inst, "fmi2DeSerializeFMUstate", mask::ANY, |i| {
        if state.is_null() {
            return i.reject("fmi2DeSerializeFMUstate", "FMUstate is null");
        }
        // SAFETY: the host provides `size` bytes.
        let Some(b) = (unsafe { slice(buf as *const u8, size) }) else {
            return i.reject("fmi2DeSerializeFMUstate", "serializedState is null");
        };
        let g = i.info.description.guid.as_bytes();
        let hdr = SERIAL_MAGIC.len() + 4 + g.len();
        if b.len() < hdr || &b[..8] != SERIAL_MAGIC || b[8..12] != (g.len() as u32).to_le_bytes() || &b[12..hdr] != g {
            return i.reject("fmi2DeSerializeFMUstate", "the bytes are not a serialized state of this FMU (wrong header or GUID)");
        }
        let snap: Snapshot<M> = match bincode::deserialize(&b[hdr..]) {
            Ok(s) => s,
            Err(e) => return i.reject("fmi2DeSerializeFMUstate", &format!("corrupt serialized state: {}", e)),
        };
        if let Err(e) = snap.model.check_restored() {
            return i.reject("fmi2DeSerializeFMUstate", &format!("corrupt serialized state: {}", e.message));
        }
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

