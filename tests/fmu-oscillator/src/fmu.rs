//! The `oscillator` test FMU: the variable table of [`Oscillator`], inputs with their
//! derivatives (fmi2SetRealInputDerivatives up to order 2) included.

use crate::model::{Mode, Oscillator, Params};
use fmi2::description::DefaultExperiment;
use fmi2::table::{Boolean, Integer, Physics, Real, Table, TableFmu};
use fmi2::{bool_param, calculated, input, int_param, output, param, ModelError};
use serde::{Deserialize, Serialize};

/// The FMU instance.
pub type OscillatorFmu = TableFmu<Oscillator>;

/// Value references: the Reals from 0, the Integer 20, the Boolean 21 (unique across types).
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
    pub const FORCE: u32 = 9;
    pub const PORT_VELOCITY: u32 = 10;
    pub const X: u32 = 11;
    pub const V: u32 = 12;
    pub const A: u32 = 13;
    pub const PORT_FORCE: u32 = 14;
    pub const ENERGY: u32 = 15;
    pub const X_START: u32 = 16;
    pub const MODE: u32 = 20;
    pub const VERBOSE: u32 = 21;
}

/// Both inputs, each as its value and its first two derivatives at the communication point.
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize)]
pub struct Inputs {
    pub force: [f64; 3],
    pub port_velocity: [f64; 3],
}

#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize)]
pub struct Outputs {
    pub x: f64,
    pub v: f64,
    pub a: f64,
    pub port_force: f64,
    pub energy: f64,
}

impl Physics for Oscillator {
    type Params = Params;
    type Inputs = Inputs;
    type Outputs = Outputs;
    fn table() -> &'static Table<Self> {
        &TABLE
    }
}

fmi2::int_codes!(Mode { 0 => Force: "force input", 1 => Coupler: "coupling spring" });

static REALS: &[Real<Oscillator>] = &[
    param!("mass", "kg", "mass m", mass),
    param!("stiffness", "N/m", "spring to ground k", stiffness),
    param!("damping", "N.s/m", "damper to ground d", damping),
    param!("x0", "m", "initial position", x0),
    param!("v0", "m/s", "initial velocity", v0),
    param!("coupling_stiffness", "N/m", "coupling spring kc (mode 1)", coupling_stiffness),
    param!("coupling_damping", "N.s/m", "coupling damper dc (mode 1)", coupling_damping),
    param!("e0", "m", "initial coupling-spring elongation (mode 1)", e0),
    param!("fail_time", "s", "a step ending after this time fails (testing)", fail_time),
    input!("force", "N", "external force on the mass (mode 0)", force, derivatives = 2),
    input!("port.velocity", "m/s", "velocity of the coupling spring's far end (mode 1)", port_velocity, derivatives = 2),
    output!("x", "m", "position", x),
    output!("v", "m/s", "velocity", v),
    output!("a", "m/s2", "acceleration", a),
    output!("port.force", "N", "force of the coupling spring on the far body (mode 1)", port_force),
    output!("energy", "J", "mechanical energy", energy),
    calculated!("x_start", "m", "initial position (calculated parameter)", x_start),
];

static INTEGERS: &[Integer<Oscillator>] = &[int_param!("mode", "0: force input; 1: coupling spring with velocity input", mode)];

static BOOLEANS: &[Boolean<Oscillator>] = &[bool_param!("verbose", "unused flag (Boolean parameter for tests)", verbose)];

pub static TABLE: Table<Oscillator> = Table {
    model_name: "oscillator",
    model_identifier: "oscillator",
    description: "Linear mass-spring-damper with exact integration (test FMU of the cosim master). mode 0: force in, motion out; mode 1: coupling spring, velocity in, port.force out.",
    version: env!("CARGO_PKG_VERSION"),
    default_experiment: DefaultExperiment { start_time: Some(0.0), stop_time: Some(10.0), tolerance: None, step_size: Some(0.01) },
    reals: REALS,
    integers: INTEGERS,
    booleans: BOOLEANS,
    vr_base: [0, 20, 21],
    feedthrough: None,
    build: |p, _t_start| Oscillator::new(p.clone()),
    start_inputs: |_| Inputs::default(),
    // the input of the active mode, as a polynomial over the step
    set_inputs: |m, i| {
        m.input = match m.params.mode {
            Mode::Force => i.force,
            Mode::Coupler => i.port_velocity,
        }
    },
    outputs: |m| Outputs { x: m.x, v: m.v, a: m.accel(), port_force: m.port_force(), energy: m.energy() },
    step: |m, t, h| {
        let mut next = m.clone();
        next.step(h, t + h).map_err(|e| ModelError::new(e.to_string()))?;
        *m = next;
        Ok(())
    },
    check_restored: None,
};

fmi2::export_fmu!(OscillatorFmu);
