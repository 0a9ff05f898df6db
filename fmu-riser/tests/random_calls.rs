//! A seeded random FMI call sequence against riser_platform through its C interface (the
//! exported `fmi2*` functions, in process, as `fmu_api.rs` calls them): instantiate, setup,
//! initialization, get/set of every type with valid and hostile value references and values
//! (NaN, infinities, extremes, random bits), doStep with random, zero, negative, NaN and
//! infinite steps, FMU state get/set/free/serialize/deserialize including corrupted and foreign
//! bytes, reset, terminate, free, and calls in every wrong order.
//!
//! Asserted: no crash (a panic escaping the FMU or undefined behaviour would abort this
//! process), no hang (a watchdog aborts the process when one call takes longer than
//! `CALL_LIMIT`, naming the call; the whole sequence must end within `TOTAL_LIMIT`), and every
//! returned status is a valid fmi2Status. Deterministic: a fixed seed and a small in-file
//! xorshift generator. The driver below the FMU-specific part is shared with the other FMU's
//! test: tests/support/fmi_random_calls.rs, included.
//!
//! Hostile parameter values (solver.dt_internal, stiffnesses, masses at 1e300, 5e-324, NaN…),
//! huge steps and restoring corrupted states are all included: they rely on the riser's
//! sub-step budget and parameter/state validation ("riser: fmi2DoStep can no longer hang"),
//! which `budget_in_place` checks first, so that a regression there fails with a message
//! instead of a hang.

#![allow(non_upper_case_globals)]

use riser_platform::fmu::fmi2_exports::*;
use riser_platform::fmu::RiserFmu as M;

/// Whether the riser refuses an internal step that would make fmi2DoStep run for hours (the
/// probe itself cannot hang: it stops at fmi2ExitInitializationMode).
fn budget_in_place() -> bool {
    let guid = CString::new(M::model_description().guid).unwrap();
    let cb = fmi2CallbackFunctions { logger: None, allocateMemory: None, freeMemory: None, stepFinished: None, componentEnvironment: std::ptr::null_mut() };
    let vr = riser_platform::fmu::TABLE.real_vr("solver.dt_internal").expect("solver.dt_internal");
    // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
    // with pointers to locals valid for the lengths passed.
    unsafe {
        let c = fmi2Instantiate(c"probe".as_ptr(), fmi2CoSimulation, guid.as_ptr(), c"".as_ptr(), &cb, 0, 0);
        assert!(!c.is_null());
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
        assert_eq!(fmi2SetReal(c, &vr, 1, &1e-12), fmi2OK);
        assert_eq!(fmi2EnterInitializationMode(c), fmi2OK);
        let refused = fmi2ExitInitializationMode(c) != fmi2OK;
        fmi2FreeInstance(c);
        refused
    }
}

/// What the driver needs to know about this FMU.
fn spec() -> Spec {
    assert!(
        budget_in_place(),
        "riser_platform accepts solver.dt_internal = 1e-12: the sub-step budget is gone, and hostile parameters would make fmi2DoStep run for hours"
    );
    Spec {
        name: "riser_platform",
        seed: 0x5153_e800_0000_0001,
        calls: 20_000 * fuzz_scale() as usize,
        hostile_parameters: true,
        huge_steps: true,
        restore_corrupted_states: true,
        typical_steps: &[1e-3, 1e-3, 1e-3, 2e-3, 5e-3],
        start_time: 0.0,
    }
}

// ------------------------------------------------------------------------------------------------
// The driver, shared with the other FMU's random-call test.
include!("../../tests/support/fmi_random_calls.rs");
