//! FMI 2.0 wrapper of [`crate::model::Oscillator`]: the variable table and the export macro.

use crate::model::{Mode, Oscillator, Params};
use fmi2::description::{boolean, integer, real, Causality, ModelDescription, Variability};
use fmi2::{Model, ModelError, ModelResult};
use serde::{Deserialize, Serialize};

/// Value references (unique across types).
pub mod vr {
    pub const MASS: u32 = 0;
    pub const STIFFNESS: u32 = 1;
    pub const DAMPING: u32 = 2;
    pub const X0: u32 = 3;
    pub const V0: u32 = 4;
    pub const COUPLING_STIFFNESS: u32 = 5;
    pub const COUPLING_DAMPING: u32 = 6;
    pub const E0: u32 = 7;
    pub const FAIL_TIME: u32 = 8;
    pub const FORCE: u32 = 10;
    pub const PORT_VELOCITY: u32 = 11;
    pub const MODE: u32 = 20;
    pub const VERBOSE: u32 = 21;
    pub const X: u32 = 30;
    pub const V: u32 = 31;
    pub const A: u32 = 32;
    pub const PORT_FORCE: u32 = 33;
    pub const ENERGY: u32 = 34;
    pub const X_START: u32 = 40;
}

/// The FMU instance data: parameters, the model, and both inputs with their derivatives.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct OscillatorFmu {
    params: Params,
    model: Oscillator,
    force: [f64; 3],
    port_velocity: [f64; 3],
    verbose: bool,
}

impl OscillatorFmu {
    fn active_input(&self) -> [f64; 3] {
        match self.params.mode {
            Mode::Force => self.force,
            Mode::Coupler => self.port_velocity,
        }
    }

    fn sync_input(&mut self) {
        self.model.input = self.active_input();
    }

    fn set_param(&mut self, vr: u32, v: f64) -> ModelResult<()> {
        let p = &mut self.params;
        match vr {
            vr::MASS => p.mass = v,
            vr::STIFFNESS => p.stiffness = v,
            vr::DAMPING => p.damping = v,
            vr::X0 => p.x0 = v,
            vr::V0 => p.v0 = v,
            vr::COUPLING_STIFFNESS => p.coupling_stiffness = v,
            vr::COUPLING_DAMPING => p.coupling_damping = v,
            vr::E0 => p.e0 = v,
            vr::FAIL_TIME => p.fail_time = v,
            _ => return Err(ModelError::new(format!("no Real parameter with value reference {vr}"))),
        }
        // Before exitInitializationMode the state follows the parameters (start values).
        self.model.params = self.params.clone();
        self.model.x = self.params.x0;
        self.model.v = self.params.v0;
        self.model.e = self.params.e0;
        Ok(())
    }
}

impl Model for OscillatorFmu {
    fn model_description() -> ModelDescription {
        use Causality::*;
        use Variability::*;
        let mut md = ModelDescription::co_simulation_fmu(
            "oscillator",
            "oscillator",
            "Linear mass-spring-damper with exact integration (test FMU of the cosim master). mode 0: force in, motion out; mode 1: coupling spring, velocity in, port.force out.",
            env!("CARGO_PKG_VERSION"),
        );
        if let Some(cs) = md.co_simulation.as_mut() {
            cs.can_interpolate_inputs = true;
            // Input derivatives up to order 2 are accepted (canInterpolateInputs); output
            // derivatives are not provided, so maxOutputDerivativeOrder stays 0.
            cs.max_output_derivative_order = 0;
        }
        let d = Params::default();
        md.model_variables = vec![
            real("mass", vr::MASS, Parameter, Fixed, "kg", Some(d.mass), "mass m"),
            real("stiffness", vr::STIFFNESS, Parameter, Fixed, "N/m", Some(d.stiffness), "spring to ground k"),
            real("damping", vr::DAMPING, Parameter, Fixed, "N.s/m", Some(d.damping), "damper to ground d"),
            real("x0", vr::X0, Parameter, Fixed, "m", Some(d.x0), "initial position"),
            real("v0", vr::V0, Parameter, Fixed, "m/s", Some(d.v0), "initial velocity"),
            real("coupling_stiffness", vr::COUPLING_STIFFNESS, Parameter, Fixed, "N/m", Some(d.coupling_stiffness), "coupling spring kc (mode 1)"),
            real("coupling_damping", vr::COUPLING_DAMPING, Parameter, Fixed, "N.s/m", Some(d.coupling_damping), "coupling damper dc (mode 1)"),
            real("e0", vr::E0, Parameter, Fixed, "m", Some(d.e0), "initial coupling-spring elongation (mode 1)"),
            real("fail_time", vr::FAIL_TIME, Parameter, Fixed, "s", Some(d.fail_time), "a step ending after this time fails (testing)"),
            real("force", vr::FORCE, Input, Continuous, "N", Some(0.0), "external force on the mass (mode 0)"),
            real("port.velocity", vr::PORT_VELOCITY, Input, Continuous, "m/s", Some(0.0), "velocity of the coupling spring's far end (mode 1)"),
            integer("mode", vr::MODE, Parameter, Fixed, Some(0), "0: force input; 1: coupling spring with velocity input"),
            boolean("verbose", vr::VERBOSE, Parameter, Fixed, Some(false), "unused flag (Boolean parameter for tests)"),
            real("x", vr::X, Output, Continuous, "m", None, "position"),
            real("v", vr::V, Output, Continuous, "m/s", None, "velocity"),
            real("a", vr::A, Output, Continuous, "m/s2", None, "acceleration"),
            real("port.force", vr::PORT_FORCE, Output, Continuous, "N", None, "force of the coupling spring on the far body (mode 1)"),
            real("energy", vr::ENERGY, Output, Continuous, "J", None, "mechanical energy"),
            real("x_start", vr::X_START, CalculatedParameter, Fixed, "m", None, "initial position (calculated parameter)"),
        ];
        md.default_experiment = Some(fmi2::description::DefaultExperiment { start_time: Some(0.0), stop_time: Some(10.0), tolerance: None, step_size: Some(0.01) });
        md.finish()
    }

    fn instantiate(_instance_name: &str, _resource_location: &str) -> Self {
        let params = Params::default();
        let model = Oscillator { params: params.clone(), x: params.x0, v: params.v0, e: params.e0, input: [0.0; 3] };
        OscillatorFmu { params, model, force: [0.0; 3], port_velocity: [0.0; 3], verbose: false }
    }

    fn get_real(&mut self, r: u32) -> ModelResult<f64> {
        self.sync_input();
        let p = &self.params;
        Ok(match r {
            vr::MASS => p.mass,
            vr::STIFFNESS => p.stiffness,
            vr::DAMPING => p.damping,
            vr::X0 => p.x0,
            vr::V0 => p.v0,
            vr::COUPLING_STIFFNESS => p.coupling_stiffness,
            vr::COUPLING_DAMPING => p.coupling_damping,
            vr::E0 => p.e0,
            vr::FAIL_TIME => p.fail_time,
            vr::FORCE => self.force[0],
            vr::PORT_VELOCITY => self.port_velocity[0],
            vr::X => self.model.x,
            vr::V => self.model.v,
            vr::A => self.model.accel(),
            vr::PORT_FORCE => self.model.port_force(),
            vr::ENERGY => self.model.energy(),
            vr::X_START => p.x0,
            _ => return Err(ModelError::new(format!("no Real variable with value reference {r}"))),
        })
    }

    fn set_real(&mut self, r: u32, value: f64) -> ModelResult<()> {
        match r {
            // a new input value starts a new input polynomial: derivatives reset to zero
            vr::FORCE => self.force = [value, 0.0, 0.0],
            vr::PORT_VELOCITY => self.port_velocity = [value, 0.0, 0.0],
            _ => self.set_param(r, value)?,
        }
        Ok(())
    }

    fn get_integer(&mut self, r: u32) -> ModelResult<i32> {
        match r {
            vr::MODE => Ok(match self.params.mode {
                Mode::Force => 0,
                Mode::Coupler => 1,
            }),
            _ => Err(ModelError::new(format!("no Integer variable with value reference {r}"))),
        }
    }

    fn set_integer(&mut self, r: u32, value: i32) -> ModelResult<()> {
        match (r, value) {
            (vr::MODE, 0) => self.params.mode = Mode::Force,
            (vr::MODE, 1) => self.params.mode = Mode::Coupler,
            (vr::MODE, v) => return Err(ModelError::new(format!("mode must be 0 (force input) or 1 (coupling spring), got {v}"))),
            _ => return Err(ModelError::new(format!("no Integer variable with value reference {r}"))),
        }
        self.model.params = self.params.clone();
        Ok(())
    }

    fn get_boolean(&mut self, r: u32) -> ModelResult<bool> {
        match r {
            vr::VERBOSE => Ok(self.verbose),
            _ => Err(ModelError::new(format!("no Boolean variable with value reference {r}"))),
        }
    }

    fn set_boolean(&mut self, r: u32, value: bool) -> ModelResult<()> {
        match r {
            vr::VERBOSE => {
                self.verbose = value;
                Ok(())
            }
            _ => Err(ModelError::new(format!("no Boolean variable with value reference {r}"))),
        }
    }

    fn exit_initialization(&mut self) -> ModelResult<()> {
        self.model = Oscillator::new(self.params.clone()).map_err(|e| ModelError::new(e.to_string()))?;
        self.sync_input();
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64) -> ModelResult<()> {
        self.sync_input();
        let mut next = self.model.clone();
        next.step(h, t + h).map_err(|e| ModelError::new(e.to_string()))?;
        self.model = next;
        Ok(())
    }

    fn set_real_input_derivative(&mut self, r: u32, order: i32, value: f64) -> ModelResult<()> {
        let idx = match order {
            1 | 2 => order as usize,
            _ => return Err(ModelError::new(format!("input derivative order {order} is not supported (1 or 2)"))),
        };
        match r {
            vr::FORCE => self.force[idx] = value,
            vr::PORT_VELOCITY => self.port_velocity[idx] = value,
            _ => return Err(ModelError::new(format!("value reference {r} is not a Real input"))),
        }
        Ok(())
    }
}

fmi2::export_fmu!(OscillatorFmu);
