//! A seeded random FMI call sequence against dat_tensioner through its C interface (the
//! exported `fmi2*` functions, in process, as `fmu_api.rs` calls them): instantiate, setup,
//! initialization, get/set of every type with valid and hostile value references and values
//! (NaN, infinities, extremes, random bits), doStep with random, zero, negative, NaN, infinite
//! and huge steps, FMU state get/set/free/serialize/deserialize including corrupted and foreign
//! bytes, reset, terminate, free, and calls in every wrong order.
//!
//! Asserted: no crash (a panic escaping the FMU or undefined behaviour would abort this
//! process), no hang (a watchdog aborts the process when one call takes longer than
//! `CALL_LIMIT`, naming the call; the whole sequence must end within `TOTAL_LIMIT`), and every
//! returned status is a valid fmi2Status. Deterministic: a fixed seed and a small in-file
//! xorshift generator. The driver below the FMU-specific part is shared with the other FMU's
//! test: tests/support/fmi_random_calls.rs, included.

#![allow(non_upper_case_globals)]

use dat_tensioner::fmu::fmi2_exports::*;
use dat_tensioner::fmu::TensionerFmu as M;

/// What the driver needs to know about this FMU.
fn spec() -> Spec {
    Spec {
        name: "dat_tensioner",
        seed: 0x7e45_10e8_0000_0001,
        calls: 20_000 * fuzz_scale() as usize,
        // Any parameter value and any step size may be tried: the tensioner validates its
        // parameters at initialization and bounds the sub-steps of one fmi2DoStep.
        hostile_parameters: true,
        huge_steps: true,
        restore_corrupted_states: true,
        typical_steps: &[1e-3, 1e-3, 1e-3, 2e-3, 1e-2],
        start_time: 0.0,
    }
}

// ------------------------------------------------------------------------------------------------
// The driver, shared with the other FMU's random-call test.
include!("../../tests/support/fmi_random_calls.rs");
