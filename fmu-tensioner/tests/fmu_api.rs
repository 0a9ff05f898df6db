//! The FMU through its C interface, in process: the functions a host calls, in the order it calls
//! them. Messages are read back with `fmi2::export::last_message` (hosts get them via their logger).

use dat_tensioner::fmu::fmi2_exports::*;
use dat_tensioner::fmu::{TensionerFmu, TABLE};
use fmi2::abi::*;
use fmi2::Model;
use std::ffi::CString;

struct Fmu {
    c: fmi2Component,
}

fn callbacks() -> fmi2CallbackFunctions {
    fmi2CallbackFunctions { logger: None, allocateMemory: None, freeMemory: None, stepFinished: None, componentEnvironment: std::ptr::null_mut() }
}

fn vr(name: &str) -> u32 {
    TABLE.real_vr(name).unwrap_or_else(|| panic!("no Real {}", name))
}

impl Fmu {
    fn new(name: &str) -> Fmu {
        let guid = CString::new(TensionerFmu::model_description().guid).unwrap();
        let n = CString::new(name).unwrap();
        let cb = callbacks();
        // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
        // with pointers to locals valid for the lengths passed.
        let c = unsafe { fmi2Instantiate(n.as_ptr(), fmi2CoSimulation, guid.as_ptr(), c"".as_ptr(), &cb, 0, 0) };
        assert!(!c.is_null());
        Fmu { c }
    }
    fn msg(&self) -> String {
        // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
        // with pointers to locals valid for the lengths passed.
        unsafe { fmi2::export::last_message::<TensionerFmu>(self.c) }
    }
    fn init(&self, t0: f64) {
        // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
        // with pointers to locals valid for the lengths passed.
        assert_eq!(unsafe { fmi2SetupExperiment(self.c, 0, 0.0, t0, 0, 0.0) }, fmi2OK);
        // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
        // with pointers to locals valid for the lengths passed.
        assert_eq!(unsafe { fmi2EnterInitializationMode(self.c) }, fmi2OK);
        // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
        // with pointers to locals valid for the lengths passed.
        assert_eq!(unsafe { fmi2ExitInitializationMode(self.c) }, fmi2OK, "{}", self.msg());
    }
    fn set(&self, name: &str, v: f64) -> fmi2Status {
        let r = vr(name);
        // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
        // with pointers to locals valid for the lengths passed.
        unsafe { fmi2SetReal(self.c, &r, 1, &v) }
    }
    fn get(&self, name: &str) -> f64 {
        let r = vr(name);
        let mut v = f64::NAN;
        // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
        // with pointers to locals valid for the lengths passed.
        assert_eq!(unsafe { fmi2GetReal(self.c, &r, 1, &mut v) }, fmi2OK, "{}", self.msg());
        v
    }
    fn step(&self, t: f64, h: f64) -> fmi2Status {
        // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
        // with pointers to locals valid for the lengths passed.
        unsafe { fmi2DoStep(self.c, t, h, 1) }
    }
    fn outputs(&self) -> Vec<f64> {
        ["piston.stroke", "piston.velocity", "lpv.p", "hpv.p", "lpv.T", "hpv.T", "cylinder.force", "endstop.force"].iter().map(|n| self.get(n)).collect()
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
        // with pointers to locals valid for the lengths passed.
        unsafe { fmi2FreeInstance(self.c) }
    }
}

/// Run a recoil (force dropped to the stack weight) over n steps of h from t.
fn recoil(f: &Fmu, t0: f64, n: usize, h: f64) -> f64 {
    assert_eq!(f.set("rod.force", 288e3), fmi2OK);
    for k in 0..n {
        let t = t0 + k as f64 * h;
        assert_eq!(f.step(t, h), fmi2OK, "{}", f.msg());
    }
    t0 + n as f64 * h
}

#[test]
fn wrong_guid_and_wrong_type_are_refused() {
    let cb = callbacks();
    // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
    // with pointers to locals valid for the lengths passed.
    let c = unsafe { fmi2Instantiate(c"x".as_ptr(), fmi2CoSimulation, c"{not-the-guid}".as_ptr(), c"".as_ptr(), &cb, 0, 0) };
    assert!(c.is_null());
    let guid = CString::new(TensionerFmu::model_description().guid).unwrap();
    // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
    // with pointers to locals valid for the lengths passed.
    let c = unsafe { fmi2Instantiate(c"x".as_ptr(), fmi2ModelExchange, guid.as_ptr(), c"".as_ptr(), &cb, 0, 0) };
    assert!(c.is_null());
    // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
    // with pointers to locals valid for the lengths passed.
    let c = unsafe { fmi2Instantiate(c"x".as_ptr(), fmi2CoSimulation, guid.as_ptr(), c"".as_ptr(), std::ptr::null(), 0, 0) };
    assert!(c.is_null());
}

#[test]
fn wrong_call_order_gives_error_with_message() {
    let f = Fmu::new("order");
    assert_eq!(f.step(0.0, 1e-3), fmi2Error);
    assert!(f.msg().contains("fmi2DoStep") && f.msg().contains("not allowed in state Instantiated"), "{}", f.msg());
    // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
    // with pointers to locals valid for the lengths passed.
    assert_eq!(unsafe { fmi2ExitInitializationMode(f.c) }, fmi2Error);
    assert!(f.msg().contains("fmi2ExitInitializationMode"), "{}", f.msg());
    // Still usable after the refused calls.
    f.init(0.0);
    // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
    // with pointers to locals valid for the lengths passed.
    assert_eq!(unsafe { fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0) }, fmi2Error);
    // A fixed parameter cannot change after initialisation.
    assert_eq!(f.set("cylinder.A_ann", 0.2), fmi2Error);
    assert!(f.msg().contains("cylinder.A_ann") && f.msg().contains("fixed parameter"), "{}", f.msg());
    // Outputs cannot be set.
    assert_eq!(f.set("piston.stroke", 1.0), fmi2Error);
    // Non-contiguous communication points are refused.
    assert_eq!(f.step(5.0, 1e-3), fmi2Error);
    assert!(f.msg().contains("differs from the instance's time"), "{}", f.msg());
    assert_eq!(f.step(0.0, 1e-3), fmi2OK);
    // Unknown value reference.
    let bad = 9999u32;
    let mut v = 0.0;
    // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
    // with pointers to locals valid for the lengths passed.
    assert_eq!(unsafe { fmi2GetReal(f.c, &bad, 1, &mut v) }, fmi2Error);
    assert!(f.msg().contains("9999"), "{}", f.msg());
    // Null arrays.
    // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
    // with pointers to locals valid for the lengths passed.
    assert_eq!(unsafe { fmi2GetReal(f.c, std::ptr::null(), 1, &mut v) }, fmi2Error);
    // Null instance.
    // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
    // with pointers to locals valid for the lengths passed.
    assert_eq!(unsafe { fmi2DoStep(std::ptr::null_mut(), 0.0, 1e-3, 1) }, fmi2Error);
}

#[test]
fn bad_parameters_fail_exit_initialization_naming_the_parameter() {
    for (name, value) in [("lpv.V", -0.5), ("cylinder.y0", 3.5), ("hpv.p0", 0.0), ("piston.mass", -1.0)] {
        let f = Fmu::new("bad");
        assert_eq!(f.set(name, value), fmi2OK);
        // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
        // with pointers to locals valid for the lengths passed.
        assert_eq!(unsafe { fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0) }, fmi2OK);
        // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
        // with pointers to locals valid for the lengths passed.
        assert_eq!(unsafe { fmi2EnterInitializationMode(f.c) }, fmi2OK);
        // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
        // with pointers to locals valid for the lengths passed.
        assert_eq!(unsafe { fmi2ExitInitializationMode(f.c) }, fmi2Error, "{} = {} accepted", name, value);
        assert!(f.msg().contains(name), "message for {} does not name it: {}", name, f.msg());
    }
    let f = Fmu::new("mode");
    let r = TABLE.integer_vr("coupling.mode").unwrap();
    // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
    // with pointers to locals valid for the lengths passed.
    assert_eq!(unsafe { fmi2SetInteger(f.c, &r, 1, &7) }, fmi2OK);
    // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
    // with pointers to locals valid for the lengths passed.
    assert_eq!(unsafe { fmi2EnterInitializationMode(f.c) }, fmi2OK);
    // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
    // with pointers to locals valid for the lengths passed.
    assert_eq!(unsafe { fmi2ExitInitializationMode(f.c) }, fmi2Error);
    assert!(f.msg().contains("coupling.mode"), "{}", f.msg());
}

#[test]
fn nan_and_infinite_inputs_are_rejected_and_the_state_is_kept() {
    let f = Fmu::new("nan");
    f.init(0.0);
    let t = recoil(&f, 0.0, 100, 1e-3);
    let before = f.outputs();
    assert_eq!(f.set("rod.force", f64::NAN), fmi2Error);
    assert!(f.msg().contains("rod.force") && f.msg().contains("not a finite number"), "{}", f.msg());
    assert_eq!(f.set("platform.accel_z", f64::INFINITY), fmi2Error);
    assert_eq!(f.outputs(), before);
    // The instance goes on as if the bad values had never been sent.
    assert_eq!(f.step(t, 1e-3), fmi2OK, "{}", f.msg());
}

#[test]
fn fmu_state_get_set_and_serialize_reproduce_identical_outputs() {
    let f = Fmu::new("state");
    f.init(0.0);
    let t = recoil(&f, 0.0, 500, 1e-3);
    let mut s: fmi2FMUstate = std::ptr::null_mut();
    // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
    // with pointers to locals valid for the lengths passed.
    assert_eq!(unsafe { fmi2GetFMUstate(f.c, &mut s) }, fmi2OK);
    let t_end = recoil(&f, t, 1500, 1e-3);
    let reference = f.outputs();
    // Roll back and repeat: bit-identical.
    // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
    // with pointers to locals valid for the lengths passed.
    assert_eq!(unsafe { fmi2SetFMUstate(f.c, s) }, fmi2OK);
    assert_eq!(recoil(&f, t, 1500, 1e-3), t_end);
    assert_eq!(f.outputs(), reference);
    // Serialize, deserialize into a second instance, repeat there.
    let mut size = 0usize;
    // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
    // with pointers to locals valid for the lengths passed.
    assert_eq!(unsafe { fmi2SerializedFMUstateSize(f.c, s, &mut size) }, fmi2OK);
    let mut buf = vec![0 as fmi2Byte; size];
    // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
    // with pointers to locals valid for the lengths passed.
    assert_eq!(unsafe { fmi2SerializeFMUstate(f.c, s, buf.as_mut_ptr(), size) }, fmi2OK);
    let g = Fmu::new("other");
    g.init(0.0);
    let mut s2: fmi2FMUstate = std::ptr::null_mut();
    // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
    // with pointers to locals valid for the lengths passed.
    assert_eq!(unsafe { fmi2DeSerializeFMUstate(g.c, buf.as_ptr(), size, &mut s2) }, fmi2OK, "{}", g.msg());
    // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
    // with pointers to locals valid for the lengths passed.
    assert_eq!(unsafe { fmi2SetFMUstate(g.c, s2) }, fmi2OK);
    recoil(&g, t, 1500, 1e-3);
    assert_eq!(g.outputs(), reference);
    // The serialized bytes of the same state are identical.
    let mut size2 = 0usize;
    // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
    // with pointers to locals valid for the lengths passed.
    assert_eq!(unsafe { fmi2SerializedFMUstateSize(g.c, s2, &mut size2) }, fmi2OK);
    let mut buf2 = vec![0 as fmi2Byte; size2];
    // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
    // with pointers to locals valid for the lengths passed.
    assert_eq!(unsafe { fmi2SerializeFMUstate(g.c, s2, buf2.as_mut_ptr(), size2) }, fmi2OK);
    assert_eq!(buf, buf2);
    // Corrupt bytes are refused with a message.
    let mut bad = buf.clone();
    bad[0] ^= 0x55;
    let mut s3: fmi2FMUstate = std::ptr::null_mut();
    // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
    // with pointers to locals valid for the lengths passed.
    assert_eq!(unsafe { fmi2DeSerializeFMUstate(g.c, bad.as_ptr(), size, &mut s3) }, fmi2Error);
    assert!(g.msg().contains("not a serialized state"), "{}", g.msg());
    // A state of one instance is not accepted by another; freeing twice is refused.
    // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
    // with pointers to locals valid for the lengths passed.
    assert_eq!(unsafe { fmi2SetFMUstate(g.c, s) }, fmi2Error);
    // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
    // with pointers to locals valid for the lengths passed.
    assert_eq!(unsafe { fmi2FreeFMUstate(f.c, &mut s) }, fmi2OK);
    assert!(s.is_null());
    // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
    // with pointers to locals valid for the lengths passed.
    assert_eq!(unsafe { fmi2FreeFMUstate(g.c, &mut s2) }, fmi2OK);
}

#[test]
fn two_instances_do_not_interfere() {
    let a = Fmu::new("a");
    let b = Fmu::new("b");
    a.init(0.0);
    b.init(0.0);
    // Interleave: a recoils, b is held at the static force; then a fresh run of a alone must match.
    for k in 0..1000 {
        let t = k as f64 * 1e-3;
        assert_eq!(a.set("rod.force", 288e3), fmi2OK);
        assert_eq!(a.step(t, 1e-3), fmi2OK);
        assert_eq!(b.step(t, 1e-3), fmi2OK);
    }
    let c = Fmu::new("c");
    c.init(0.0);
    recoil(&c, 0.0, 1000, 1e-3);
    assert_eq!(a.outputs(), c.outputs());
    // b stayed at rest: the static force holds the start stroke (to rounding of the force balance).
    assert!((b.get("piston.stroke") - 1.5).abs() < 1e-9, "{}", b.get("piston.stroke"));
}

#[test]
fn reset_returns_to_instantiated_with_defaults() {
    let f = Fmu::new("reset");
    f.init(0.0);
    recoil(&f, 0.0, 200, 1e-3);
    // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
    // with pointers to locals valid for the lengths passed.
    assert_eq!(unsafe { fmi2Reset(f.c) }, fmi2OK);
    assert_eq!(f.step(0.2, 1e-3), fmi2Error);
    f.init(0.0);
    assert!((f.get("piston.stroke") - 1.5).abs() < 1e-12);
}

/// The variables the coupling contract (docs/model.md §2) names are all there.
#[test]
fn model_description_lists_the_contract_variables() {
    let md = TensionerFmu::model_description();
    for name in [
        "rod.force", "rod.accel", "platform.accel_z", "arv.trigger", "rod.velocity", "piston.stroke", "piston.payout",
        "piston.velocity", "piston.accel", "cylinder.force", "lpv.p", "lpv.T", "hpv.p", "hpv.T", "annulus.p",
        "accumulator.position", "endstop.force", "endstop.contacts", "arv.area", "cylinder.force_start", "rod.force_out",
    ] {
        assert!(md.variable(name).is_some(), "variable {} missing", name);
    }
}
