//! The FMI 2.0 Co-Simulation export layer: a [`Model`] trait, and the [`export_fmu!`](crate::export_fmu)
//! macro that emits every `fmi2*` symbol of the Co-Simulation interface for it.
//!
//! The model implements physics and variable access only; everything the standard prescribes about
//! call order, pointer checks and messages lives here, once, for every FMU of the project:
//!
//! - [`instance`]: the instance with its state machine and allowed-state masks, the registry of
//!   variables, the panic barrier and [`guard`], logging through the host's logger;
//! - [`calls`]: instantiation, the life cycle and the Co-Simulation functions;
//! - [`access`]: fmi2Get/Set of each base type;
//! - [`fmu_state`]: fmi2Get/Set/FreeFMUstate and state serialization;
//! - `macros`: [`export_fmu!`](crate::export_fmu).

pub mod access;
pub mod calls;
pub mod fmu_state;
pub mod instance;
mod macros;

pub use access::*;
pub use calls::*;
pub use fmu_state::*;
pub use instance::{barrier, c_ptr, guard, instance, last_message, mask, model_info, Instance, ModelInfo, State};

use crate::description::ModelDescription;
use serde::{de::DeserializeOwned, Serialize};

/// An error the model reports; the export layer logs it through the host's logger and returns
/// `fmi2Error` (or `fmi2Discard` when [`ModelError::discard`] is set).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct ModelError {
    pub message: String,
    pub discard: bool,
}

impl ModelError {
    pub fn new(m: impl Into<String>) -> Self {
        ModelError { message: m.into(), discard: false }
    }
}

pub type ModelResult<T> = Result<T, ModelError>;

/// What a model implements to become an FMU. Variable access is by value reference; the export layer
/// has already checked that the reference exists with the right type and that the variable may be
/// set in the current state (FMI 2.0 section 2.2.7, causality/variability rules), so a model only maps
/// references to fields.
pub trait Model: Clone + Serialize + DeserializeOwned + 'static {
    /// The complete model description. The export layer calls it once per process
    /// ([`model_info`]) and the packaging tool once; must be deterministic.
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
    /// A state read back by fmi2DeSerializeFMUstate, before it is accepted: refuse what the
    /// model could not have produced (the previous state is kept). Default: accept.
    fn check_restored(&self) -> ModelResult<()> {
        Ok(())
    }
}
