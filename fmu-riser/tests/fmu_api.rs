//! riser_platform through its C interface, in process: parameter errors name the FMI variable,
//! NaN inputs are refused with the state kept, FMU state round trips are bit-identical.

use fmi2::abi::*;
use fmi2::Model;
use riser_platform::fmu::fmi2_exports::*;
use riser_platform::fmu::{RiserFmu, TABLE};
use std::ffi::CString;

struct Fmu(fmi2Component);

impl Fmu {
    fn new() -> Fmu {
        let guid = CString::new(RiserFmu::model_description().guid).unwrap();
        let cb = fmi2CallbackFunctions { logger: None, allocateMemory: None, freeMemory: None, stepFinished: None, componentEnvironment: std::ptr::null_mut() };
        let c = unsafe { fmi2Instantiate(c"riser".as_ptr(), fmi2CoSimulation, guid.as_ptr(), c"".as_ptr(), &cb, 0, 0) };
        assert!(!c.is_null());
        assert_eq!(unsafe { fmi2SetupExperiment(c, 0, 0.0, -8.0, 0, 0.0) }, fmi2OK);
        Fmu(c)
    }
    fn msg(&self) -> String {
        unsafe { fmi2::export::last_message::<RiserFmu>(self.0) }
    }
    fn set(&self, name: &str, v: f64) -> fmi2Status {
        let r = TABLE.real_vr(name).unwrap();
        unsafe { fmi2SetReal(self.0, &r, 1, &v) }
    }
    fn get(&self, name: &str) -> f64 {
        let r = TABLE.real_vr(name).unwrap();
        let mut v = f64::NAN;
        assert_eq!(unsafe { fmi2GetReal(self.0, &r, 1, &mut v) }, fmi2OK, "{}", self.msg());
        v
    }
    fn init(&self) -> fmi2Status {
        assert_eq!(unsafe { fmi2EnterInitializationMode(self.0) }, fmi2OK);
        unsafe { fmi2ExitInitializationMode(self.0) }
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        unsafe { fmi2FreeInstance(self.0) }
    }
}

#[test]
fn bad_parameters_name_the_fmi_variable() {
    for (name, value) in [("riser.wall", -0.01), ("cylinder.y0", 4.0), ("riser.z_top", -200.0)] {
        let f = Fmu::new();
        assert_eq!(f.set(name, value), fmi2OK);
        assert_eq!(f.init(), fmi2Error, "{} = {} accepted", name, value);
        assert!(f.msg().contains(&format!("'{}'", name)), "message for {} does not name it: {}", name, f.msg());
    }
    let f = Fmu::new();
    let r = TABLE.integer_vr("riser.n_segments").unwrap();
    assert_eq!(unsafe { fmi2SetInteger(f.0, &r, 1, &0) }, fmi2OK);
    assert_eq!(f.init(), fmi2Error);
    assert!(f.msg().contains("'riser.n_segments'"), "{}", f.msg());
}

#[test]
fn calculated_parameters_and_state_round_trip() {
    let f = Fmu::new();
    assert_eq!(f.init(), fmi2OK, "{}", f.msg());
    // the ballast balance of docs/reference-case.md: 966.0 t displaced less (wire + mooring)/g
    let hull = f.get("platform.hull_mass");
    assert!(hull > 8.0e5 && hull < 9.66e5, "{}", hull);
    let step = |t: f64| assert_eq!(unsafe { fmi2DoStep(f.0, t, 1e-3, 1) }, fmi2OK, "{}", f.msg());
    for k in 0..200 {
        step(-8.0 + k as f64 * 1e-3);
    }
    let mut s: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(unsafe { fmi2GetFMUstate(f.0, &mut s) }, fmi2OK);
    assert_eq!(f.set("winch.payout_rate", f64::NAN), fmi2Error);
    assert!(f.msg().contains("winch.payout_rate"), "{}", f.msg());
    assert_eq!(f.set("winch.payout_rate", 0.05), fmi2OK);
    let t1 = -8.0 + 200.0 * 1e-3;
    for k in 0..300 {
        step(t1 + k as f64 * 1e-3);
    }
    let a = (f.get("winch.tension"), f.get("platform.heave"), f.get("riser.top_tension"));
    // The inputs are part of the saved state: restoring brings back payout rate 0, so set it again.
    assert_eq!(unsafe { fmi2SetFMUstate(f.0, s) }, fmi2OK);
    assert_eq!(f.set("winch.payout_rate", 0.05), fmi2OK);
    for k in 0..300 {
        step(t1 + k as f64 * 1e-3);
    }
    assert_eq!((f.get("winch.tension"), f.get("platform.heave"), f.get("riser.top_tension")), a);
    assert_eq!(unsafe { fmi2FreeFMUstate(f.0, &mut s) }, fmi2OK);
}
