//! The `dat_tensioner` FMU: the variable table and the one export-macro call. Everything about FMI
//! call order, pointers, panics and FMU state is in `fmi2::export`; the physics is in [`crate::model`].

use crate::model::{Inputs, Mode, Outputs, Params, Tensioner};
use fmi2::description::{Causality::*, DefaultExperiment, ModelDescription, Variability::*};
use fmi2::table::{Boolean, Integer, Real, Table};
use fmi2::{Model, ModelError, ModelResult};
use serde::{Deserialize, Serialize};

pub const MODEL_IDENTIFIER: &str = "dat_tensioner";

/// The FMU instance data: parameters and inputs as set by the host, the model once initialised.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct TensionerFmu {
    p: Params,
    /// `coupling.mode` as set (validated at fmi2ExitInitializationMode).
    mode_raw: i32,
    inp: Inputs,
    model: Option<Tensioner>,
    /// Outputs of `model` for the current inputs; refreshed lazily after a step or an input change.
    out: Outputs,
    force_start: f64,
    fresh: bool,
}

macro_rules! param {
    ($name:literal, $unit:literal, $desc:literal, $field:ident) => {
        Real { name: $name, causality: Parameter, variability: Fixed, unit: $unit, description: $desc, get: |f: &TensionerFmu| f.p.$field, set: Some(|f: &mut TensionerFmu, v| f.p.$field = v) }
    };
}
macro_rules! output {
    ($name:literal, $unit:literal, $desc:literal, $field:ident) => {
        Real { name: $name, causality: Output, variability: Continuous, unit: $unit, description: $desc, get: |f: &TensionerFmu| f.out.$field, set: None }
    };
}
macro_rules! input {
    ($name:literal, $unit:literal, $desc:literal, $field:ident) => {
        Real { name: $name, causality: Input, variability: Continuous, unit: $unit, description: $desc, get: |f: &TensionerFmu| f.inp.$field, set: Some(|f: &mut TensionerFmu, v| f.inp.$field = v) }
    };
}

/// (Params field, FMI name) for messages: a rejected parameter is named as the user set it.
const FIELD_NAMES: &[(&str, &str)] = &[
    ("a_ann", "cylinder.A_ann"), ("d_rod", "cylinder.d_rod"), ("stroke", "cylinder.stroke"), ("y0", "cylinder.y0"),
    ("dead_length", "cylinder.dead_length"), ("m_piston", "piston.mass"), ("m_interface", "interface.mass"),
    ("v_lpv", "lpv.V"), ("p_lpv0", "lpv.p0"), ("t_lpv0", "lpv.T0"), ("ha_lpv", "lpv.hA"),
    ("v_hpv", "hpv.V"), ("p_hpv0", "hpv.p0"), ("t_hpv0", "hpv.T0"), ("ha_hpv", "hpv.hA"),
    ("a_acc", "accumulator.A"), ("v_acc_gas0", "accumulator.V_gas0"), ("c_acc", "accumulator.c"),
    ("rho_oil", "oil.rho"), ("beta_oil", "oil.beta"), ("oil_compressible", "oil.compressible"), ("cd_line", "line.Cd"),
    ("a_line", "line.A"), ("q_laminar", "line.Q_laminar"), ("arv_enabled", "arv.enabled"), ("a_arv", "arv.A"),
    ("t_arv_close", "arv.t_close"), ("k_stop", "endstop.k"), ("d_stop", "endstop.d"), ("f_coulomb", "friction.coulomb"),
    ("v_coulomb", "friction.v_coulomb"), ("c_viscous", "friction.viscous"), ("t_amb", "env.T_amb"), ("p_amb", "env.p_amb"),
    ("g", "env.g"), ("r_gas", "gas.R"), ("cv_gas", "gas.cv"), ("mode", "coupling.mode"), ("h_max", "solver.h_max"),
    ("rel_tol", "solver.rel_tol"),
];

static REALS: &[Real<TensionerFmu>] = &[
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
    Real { name: "cylinder.force_start", causality: CalculatedParameter, variability: Fixed, unit: "N",
        description: "Rod force that holds the piston at rest at y0 with the gas at its start state (the static wire tension)",
        get: |f: &TensionerFmu| f.force_start, set: None },
];

static INTEGERS: &[Integer<TensionerFmu>] = &[
    Integer { name: "coupling.mode", causality: Parameter, variability: Fixed,
        description: "Exchange direction: 0 = force in, velocity out (kinetic-kinematic, default); 1 = velocity in, force out (kinematic-kinetic)",
        get: |f: &TensionerFmu| f.mode_raw, set: Some(|f: &mut TensionerFmu, v| f.mode_raw = v) },
    Integer { name: "endstop.contacts", causality: Output, variability: Discrete,
        description: "Number of end-stop contact episodes so far (both ends)", get: |f: &TensionerFmu| f.out.endstop_contacts, set: None },
];

static BOOLEANS: &[Boolean<TensionerFmu>] = &[
    Boolean { name: "oil.compressible", causality: Parameter, variability: Fixed, description: "Oil compressibility with bulk modulus oil.beta as an extra pressure state",
        get: |f: &TensionerFmu| f.p.oil_compressible, set: Some(|f: &mut TensionerFmu, v| f.p.oil_compressible = v) },
    Boolean { name: "arv.enabled", causality: Parameter, variability: Fixed, description: "Anti-recoil valve present (off in the paper's basic system)",
        get: |f: &TensionerFmu| f.p.arv_enabled, set: Some(|f: &mut TensionerFmu, v| f.p.arv_enabled = v) },
    Boolean { name: "arv.trigger", causality: Input, variability: Discrete, description: "ARV trigger: the valve starts closing when this becomes true (connect riser.disconnected)",
        get: |f: &TensionerFmu| f.inp.arv_trigger, set: Some(|f: &mut TensionerFmu, v| f.inp.arv_trigger = v) },
];

/// The variable table of the FMU.
pub static TABLE: Table<TensionerFmu> = Table { reals: REALS, integers: INTEGERS, booleans: BOOLEANS };

fn mode_from(raw: i32) -> ModelResult<Mode> {
    match raw {
        0 => Ok(Mode::ForceIn),
        1 => Ok(Mode::VelocityIn),
        v => Err(ModelError::new(format!("parameter 'coupling.mode' = {} is not valid: use 0 (force in, velocity out) or 1 (velocity in, force out)", v))),
    }
}

impl TensionerFmu {
    /// A model built from the current parameters (validated), as the host has set them.
    fn build(&self) -> ModelResult<Tensioner> {
        let mut p = self.p.clone();
        p.mode = mode_from(self.mode_raw)?;
        Tensioner::new(p).map_err(|e| {
            let name = FIELD_NAMES.iter().find(|(f, _)| *f == e.field).map(|(_, n)| *n).unwrap_or(e.field);
            ModelError::new(format!("parameter '{}' = {} is not valid: {}", name, e.value, e.reason))
        })
    }

    /// Make sure `model` and `out` reflect the parameters and inputs (lazily, for fmi2Get*).
    fn refresh(&mut self) -> ModelResult<()> {
        if self.model.is_none() {
            let m = self.build()?;
            self.force_start = m.force_start();
            self.model = Some(m);
            self.fresh = false;
        }
        if !self.fresh {
            let m = self.model.as_mut().expect("built above");
            m.set_inputs(self.inp);
            self.out = m.outputs();
            self.fresh = true;
        }
        Ok(())
    }

    fn invalidate_model_if_initialising(&mut self) {
        // Parameters can change only before fmi2ExitInitializationMode (fixed parameters, enforced by
        // the export layer); any change discards the provisional model built for fmi2Get* calls.
        self.model = None;
        self.fresh = false;
    }
}

impl fmi2::table::TableModel for TensionerFmu {
    fn table() -> &'static Table<Self> {
        &TABLE
    }
    fn refresh(&mut self) -> ModelResult<()> {
        TensionerFmu::refresh(self)
    }
    fn parameters_changed(&mut self) {
        self.invalidate_model_if_initialising();
    }
    fn inputs_changed(&mut self) {
        self.fresh = false;
    }
}

impl Model for TensionerFmu {
    fn model_description() -> ModelDescription {
        let mut md = ModelDescription::co_simulation_fmu(
            "dat_tensioner",
            MODEL_IDENTIFIER,
            "Hydro-pneumatic Direct Acting Tensioner (DAT) with a mass element: force on the rod in, rod velocity out (or the reverse). riser-cosim, SPEC.md section 2.",
            env!("CARGO_PKG_VERSION"),
        );
        md.default_experiment = Some(DefaultExperiment { start_time: Some(-8.0), stop_time: Some(80.0), tolerance: None, step_size: Some(1e-3) });
        md.model_variables = TABLE.variables(&TensionerFmu::instantiate("", ""));
        md.finish()
    }

    fn instantiate(_name: &str, _res: &str) -> Self {
        let p = Params::default();
        let m = Tensioner::new(p.clone()).expect("the reference parameters are valid");
        TensionerFmu { p, mode_raw: 0, inp: m.inputs(), force_start: m.force_start(), out: m.outputs(), model: None, fresh: false }
    }

    fmi2::table_access!();

    fn exit_initialization(&mut self) -> ModelResult<()> {
        let m = self.build()?;
        self.force_start = m.force_start();
        self.model = Some(m);
        self.fresh = false;
        self.refresh()
    }

    fn do_step(&mut self, _t: f64, h: f64) -> ModelResult<()> {
        let m = self.model.as_mut().ok_or_else(|| ModelError::new("the model is not initialised"))?;
        m.set_inputs(self.inp);
        // The model validates its inputs and leaves its state unchanged on error.
        m.step(h).map_err(|e| ModelError::new(e.to_string()))?;
        self.fresh = false;
        Ok(())
    }
}

fmi2::export_fmu!(TensionerFmu);
