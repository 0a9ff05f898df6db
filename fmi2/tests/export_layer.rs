//! The export layer on a minimal model: the description is built once per process, and the
//! error type is a standard error.

use fmi2::abi::*;
use fmi2::description::{real, Causality, ModelDescription, Variability};
use fmi2::{Model, ModelError, ModelResult};
use serde::{Deserialize, Serialize};
use std::ffi::CString;
use std::sync::atomic::{AtomicUsize, Ordering};

static DESCRIPTIONS_BUILT: AtomicUsize = AtomicUsize::new(0);

/// One input, copied to one output by each step.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct Echo {
    u: f64,
    y: f64,
}

impl Model for Echo {
    fn model_description() -> ModelDescription {
        DESCRIPTIONS_BUILT.fetch_add(1, Ordering::SeqCst);
        let mut md = ModelDescription::co_simulation_fmu("echo", "echo", "test model", "1");
        md.model_variables = vec![
            real("u", 0, Causality::Input, Variability::Continuous, "", Some(0.0), "input"),
            real("y", 1, Causality::Output, Variability::Continuous, "", None, "output"),
        ];
        md.finish()
    }
    fn instantiate(_: &str, _: &str) -> Self {
        Echo { u: 0.0, y: 0.0 }
    }
    fn get_real(&mut self, vr: u32) -> ModelResult<f64> {
        Ok(if vr == 0 { self.u } else { self.y })
    }
    fn set_real(&mut self, _vr: u32, v: f64) -> ModelResult<()> {
        self.u = v;
        Ok(())
    }
    fn exit_initialization(&mut self) -> ModelResult<()> {
        Ok(())
    }
    fn do_step(&mut self, _t: f64, _h: f64) -> ModelResult<()> {
        self.y = self.u;
        Ok(())
    }
}

/// Regression (issue 13): `model_description()` ran on every fmi2Instantiate (to hash the GUID;
/// for the tensioner that built the model twice and wrote the XML twice per instance). It now
/// runs once per process.
#[test]
fn model_description_is_built_once_per_process_not_per_instantiate() {
    let guid = CString::new(fmi2::export::model_info::<Echo>().description.guid.clone()).unwrap();
    let cb = fmi2CallbackFunctions { logger: None, allocateMemory: None, freeMemory: None, stepFinished: None, componentEnvironment: std::ptr::null_mut() };
    for _ in 0..3 {
        // SAFETY: valid NUL-terminated strings and callbacks that live across the call.
        let c = unsafe { fmi2::export::instantiate::<Echo>(c"e".as_ptr(), fmi2CoSimulation, guid.as_ptr(), c"".as_ptr(), &cb, 0, 0) };
        assert!(!c.is_null());
        // SAFETY: c was just created by instantiate::<Echo> and is freed once.
        unsafe { fmi2::export::free_instance::<Echo>(c) };
    }
    assert_eq!(DESCRIPTIONS_BUILT.load(Ordering::SeqCst), 1);
}

/// `ModelError` is a standard error whose Display is its message (it implemented neither).
#[test]
fn model_error_is_a_std_error_that_displays_its_message() {
    fn boxed(e: ModelError) -> Box<dyn std::error::Error + Send + Sync> {
        Box::new(e)
    }
    assert_eq!(boxed(ModelError::new("parameter 'x' is not valid")).to_string(), "parameter 'x' is not valid");
}
