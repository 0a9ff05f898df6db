//! The `dat_tensioner` FMU: the variable table of [`Tensioner`]. Everything about FMI call order,
//! pointers, panics and FMU state is in `fmi2::export`, the instance in `fmi2::table`; the
//! physics is in [`crate::model`].

use crate::model::{Inputs, Mode, Outputs, Params, Tensioner};
use fmi2::description::DefaultExperiment;
use fmi2::table::{Boolean, Feedthrough, Integer, Physics, Real, Table, TableFmu};
use fmi2::{bool_input, bool_param, calculated, input, int_output, int_param, output, param, ModelError};

pub const MODEL_IDENTIFIER: &str = "dat_tensioner";

/// The FMU instance.
pub type TensionerFmu = TableFmu<Tensioner>;

impl Physics for Tensioner {
    type Params = Params;
    type Inputs = Inputs;
    type Outputs = Outputs;
    fn table() -> &'static Table<Self> {
        &TABLE
    }
}

fmi2::int_codes!(Mode { 0 => ForceIn: "force in, velocity out", 1 => VelocityIn: "velocity in, force out" });

static REALS: &[Real<Tensioner>] = &[
    param!("cylinder.A_ann", "m2", "Annulus (gland-side, oil) area; default sized so that cylinder.force_start is the 374 kN static tension", a_ann),
    param!("cylinder.d_rod", "m", "Piston rod diameter", d_rod),
    param!("cylinder.stroke", "m", "Stroke S: rod extension y in [0, S], y = 0 fully retracted (cap-end stop)", stroke),
    param!("cylinder.y0", "m", "Start stroke y0", y0),
    param!("cylinder.dead_length", "m", "Dead length at each end of the cylinder", dead_length),
    param!("piston.mass", "kg", "Piston-and-rod mass m_p", m_piston),
    param!("interface.mass", "kg", "Interface mass M_int (stack mass represented in the tensioner; its inertial force is removed via rod.accel)", m_interface),
    param!("lpv.V", "m3", "Low-pressure vessel volume (cap side, air)", v_lpv),
    param!("lpv.p0", "Pa", "LPV-circuit gas pressure at the start stroke", p_lpv0),
    param!("lpv.T0", "K", "LPV-circuit gas temperature at the start", t_lpv0),
    param!("lpv.hA", "W/K", "LPV-circuit wall heat-transfer conductance", ha_lpv),
    param!("hpv.V", "m3", "High-pressure vessel volume (accumulator gas side)", v_hpv),
    param!("hpv.p0", "Pa", "HPV-circuit gas pressure at the start stroke", p_hpv0),
    param!("hpv.T0", "K", "HPV-circuit gas temperature at the start", t_hpv0),
    param!("hpv.hA", "W/K", "HPV-circuit wall heat-transfer conductance", ha_hpv),
    param!("accumulator.A", "m2", "Accumulator piston area", a_acc),
    param!("accumulator.V_gas0", "m3", "Accumulator gas volume at the start stroke", v_acc_gas0),
    param!("accumulator.c", "N.s/m", "Linear damper on the accumulator piston", c_acc),
    param!("oil.rho", "kg/m3", "Oil density", rho_oil),
    param!("oil.beta", "Pa", "Oil bulk modulus (used when oil.compressible)", beta_oil),
    param!("line.Cd", "1", "Discharge coefficient of the line orifice and the ARV", cd_line),
    param!("line.A", "m2", "Oil line orifice area", a_line),
    param!("line.Q_laminar", "m3/s", "Laminar transition flow of the orifice regularisation", q_laminar),
    param!("arv.A", "m2", "Anti-recoil valve area when closed", a_arv),
    param!("arv.t_close", "s", "ARV closing time after the trigger", t_arv_close),
    param!("endstop.k", "N/m", "End-stop contact stiffness (both ends)", k_stop),
    param!("endstop.d", "N.s/m", "End-stop contact damping (both ends)", d_stop),
    param!("friction.coulomb", "N", "Seal Coulomb friction force", f_coulomb),
    param!("friction.v_coulomb", "m/s", "Velocity scale of the smoothed Coulomb friction", v_coulomb),
    param!("friction.viscous", "N.s/m", "Seal viscous friction coefficient", c_viscous),
    param!("env.T_amb", "K", "Ambient temperature", t_amb),
    param!("env.p_amb", "Pa", "Ambient pressure on the rod end", p_amb),
    param!("env.g", "m/s2", "Gravitational acceleration", g),
    param!("gas.R", "J/(kg.K)", "Specific gas constant", r_gas),
    param!("gas.cv", "J/(kg.K)", "Specific heat at constant volume", cv_gas),
    param!("solver.h_max", "s", "Largest internal integration step", h_max),
    param!("solver.rel_tol", "1", "Relative tolerance of the internal adaptive integrator", rel_tol),
    input!("rod.force", "N", "Force pulling the rod out (the wire tension); kinetic-kinematic mode", rod_force),
    input!("rod.accel", "m/s2", "Rod-end extension acceleration reported by the riser side (used when interface.mass > 0)", rod_accel),
    input!("platform.accel_z", "m/s2", "Vertical acceleration of the platform at the cylinder", platform_accel_z),
    input!("rod.velocity", "m/s", "Rod extension velocity; kinematic-kinetic mode (coupling.mode = 1)", rod_velocity),
    output!("piston.stroke", "m", "Rod extension y (0 = fully retracted)", stroke),
    output!("piston.payout", "m", "Stroke change since the start, y - y0", payout),
    output!("piston.velocity", "m/s", "Rod extension velocity (the winch payout rate)", velocity),
    output!("piston.accel", "m/s2", "Rod extension acceleration", accel),
    output!("cylinder.force", "N", "Hydraulic force pulling the rod in, p_o*A_ann - p_L*A_cap + p_amb*A_rod", cylinder_force),
    output!("lpv.p", "Pa", "LPV-circuit (cap side) gas pressure", lpv_p),
    output!("lpv.T", "K", "LPV-circuit gas temperature", lpv_t),
    output!("hpv.p", "Pa", "HPV-circuit (accumulator) gas pressure", hpv_p),
    output!("hpv.T", "K", "HPV-circuit gas temperature", hpv_t),
    output!("annulus.p", "Pa", "Oil pressure in the annulus", annulus_p),
    output!("accumulator.position", "m", "Accumulator piston displacement from its start position", accumulator_position),
    output!("endstop.force", "N", "End-stop contact force (positive pushes the rod out, at the cap end)", endstop_force),
    output!("arv.area", "m2", "Current ARV flow area", arv_area),
    output!("rod.force_out", "N", "Rod force the riser side must feel; kinematic-kinetic mode output", rod_force),
    calculated!("cylinder.force_start", "N", "Rod force that holds the piston at rest at y0 with the gas at its start state (the static wire tension)", force_start),
];

static INTEGERS: &[Integer<Tensioner>] = &[
    int_param!("coupling.mode", "Exchange direction: 0 = force in, velocity out (kinetic-kinematic, default); 1 = velocity in, force out (kinematic-kinetic)", mode),
    int_output!("endstop.contacts", "Number of end-stop contact episodes so far (both ends)", endstop_contacts),
];

static BOOLEANS: &[Boolean<Tensioner>] = &[
    bool_param!("oil.compressible", "Oil compressibility with bulk modulus oil.beta as an extra pressure state", oil_compressible),
    bool_param!("arv.enabled", "Anti-recoil valve present (off in the paper's basic system)", arv_enabled),
    bool_input!("arv.trigger", "ARV trigger: the valve starts closing when this becomes true (connect riser.disconnected)", arv_trigger),
];

/// Direct feedthrough, from [`Tensioner::outputs`]: with force in (coupling.mode = 0) the
/// acceleration is the force balance on the piston at the current inputs and `rod.force_out`
/// echoes `rod.force`; with velocity in (coupling.mode = 1) the velocity is the input, and the
/// orifice pressure drop (incompressible oil), the friction and the end-stop damping make the
/// forces and the annulus pressure follow it at once. Every other output is a state of the model
/// (the stroke, the gas states, the contact count, the ARV area, which moves only in fmi2DoStep).
/// An output not listed here has no feedthrough; `master/tests/feedthrough.rs` measures it on the built FMU.
static FEEDTHROUGH: &[Feedthrough] = &[
    ("piston.velocity", &["rod.velocity"]),
    ("piston.accel", &["rod.force", "rod.accel", "platform.accel_z"]),
    ("cylinder.force", &["rod.velocity"]),
    ("annulus.p", &["rod.velocity"]),
    ("endstop.force", &["rod.velocity"]),
    ("rod.force_out", &["rod.force", "rod.velocity", "platform.accel_z"]),
];

/// The variable table of the FMU.
pub static TABLE: Table<Tensioner> = Table {
    model_name: "dat_tensioner",
    model_identifier: MODEL_IDENTIFIER,
    description: "Hydro-pneumatic Direct Acting Tensioner (DAT) with a mass element: force on the rod in, rod velocity out (or the reverse). riser-cosim, docs/model.md section 2.",
    version: env!("CARGO_PKG_VERSION"),
    default_experiment: DefaultExperiment { start_time: Some(0.0), stop_time: Some(88.0), tolerance: None, step_size: Some(1e-3) },
    reals: REALS,
    integers: INTEGERS,
    booleans: BOOLEANS,
    vr_base: [0, 0, 0],
    feedthrough: Some(FEEDTHROUGH),
    build: |p, _t_start| Tensioner::new(p.clone()),
    // The inputs start at the static holding force, so the FMU is at rest if nobody sets them.
    start_inputs: |p| Tensioner::new(p.clone()).expect("the reference parameters are valid").inputs(),
    set_inputs: Tensioner::set_inputs,
    outputs: Tensioner::outputs,
    // The model validates its inputs and leaves its state unchanged on error.
    step: |m, _t, h| m.step(h).map_err(|e| ModelError::new(e.to_string())),
    check_restored: None,
};

fmi2::export_fmu!(TensionerFmu);
