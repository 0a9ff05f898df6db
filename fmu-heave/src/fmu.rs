//! The `heave_source` FMU: the variable table of [`Heave`].

use crate::{Heave, Inputs, Outputs, Params};
use fmi2::description::DefaultExperiment;
use fmi2::table::{Physics, Real, Table, TableFmu};
use fmi2::{calculated, output, param};

/// The FMU instance.
pub type HeaveFmu = TableFmu<Heave>;

impl Physics for Heave {
    type Params = Params;
    type Inputs = Inputs;
    type Outputs = Outputs;
    fn table() -> &'static Table<Self> {
        &TABLE
    }
}

static REALS: &[Real<Heave>] = &[
    param!("heave.amplitude", "m", "Amplitude A of the heave motion", amplitude),
    param!("heave.period", "s", "Period T of the heave motion", period),
    param!("heave.phase", "rad", "Phase of the heave motion at ramp.start", phase),
    param!("ramp.start", "s", "Start of the smooth ramp 0.5*(1 - cos(pi*s)) of the motion", ramp_start),
    param!("ramp.duration", "s", "Duration of the ramp (0: no ramp)", ramp_duration),
    param!("force.mean", "N", "Mean of the force signal (default: the tensioner's static set point)", force_mean),
    param!("force.stiffness", "N/m", "Force per metre of heave, force = force.mean + force.stiffness*heave.z", force_stiffness),
    output!("heave.z", "m", "Heave position", z),
    output!("heave.velocity", "m/s", "Heave velocity (connect to a velocity input)", velocity),
    output!("heave.accel", "m/s2", "Heave acceleration (connect to tensioner.platform.accel_z)", accel),
    output!("force", "N", "Force signal (connect to tensioner.rod.force)", force),
    calculated!("heave.frequency", "Hz", "Frequency 1/T of the heave motion", frequency),
];

pub static TABLE: Table<Heave> = Table {
    model_name: "heave_source",
    model_identifier: "heave_source",
    description: "Regular heave motion with a smooth start (position, velocity, acceleration) and a force signal following it: a source to drive dat_tensioner alone. riser-cosim.",
    version: env!("CARGO_PKG_VERSION"),
    default_experiment: DefaultExperiment { start_time: Some(0.0), stop_time: Some(88.0), tolerance: None, step_size: Some(1e-3) },
    reals: REALS,
    integers: &[],
    booleans: &[],
    vr_base: [0, 0, 0],
    feedthrough: Some(&[]),
    build: |p, t_start| Heave::new(p.clone(), t_start),
    start_inputs: |_| Inputs {},
    set_inputs: |_, _| {},
    outputs: Heave::outputs,
    step: |m, t, h| {
        m.step(t, h);
        Ok(())
    },
    check_restored: None,
};

fmi2::export_fmu!(HeaveFmu);
