//! The `riser_platform` FMU: the variable table of [`RiserPlatform`]. FMI call order, pointers,
//! panics and FMU state are handled by `fmi2::export`, the instance by `fmi2::table`; the
//! physics is in [`crate::system`].

use crate::system::{CouplingMode, Inputs, Outputs, Params, PayoutMode, ReleasePhase, RestoreError, RiserPlatform, SeaKind};
use fmi2::description::DefaultExperiment;
use fmi2::table::{Boolean, Feedthrough, Integer, Physics, Real, Table, TableFmu};
use fmi2::{bool_input, bool_output, calculated, input, int_output, int_param, output, param, ModelError};

pub const MODEL_IDENTIFIER: &str = "riser_platform";

/// The FMU instance. An FMU state coming back through fmi2DeSerializeFMUstate is re-validated
/// before it is accepted ([`check_restored`]); on failure the export layer reports fmi2Error and
/// keeps the previous state. (fmi2SetFMUstate takes in-memory states this instance made itself.)
pub type RiserFmu = TableFmu<RiserPlatform>;

impl Physics for RiserPlatform {
    type Params = Params;
    type Inputs = Inputs;
    type Outputs = Outputs;
    fn table() -> &'static Table<Self> {
        &TABLE
    }
}

fmi2::int_codes!(SeaKind { 0 => Calm: "calm", 1 => Regular: "regular", 2 => Jonswap: "JONSWAP" });
fmi2::int_codes!(CouplingMode { 0 => PayoutRate: "payout rate in", 1 => Force: "force in" });
fmi2::int_codes!(ReleasePhase { 0 => AtTime: "at disconnect.time", 1 => Crest: "crest", 2 => Trough: "trough", 3 => MidRise: "mid-rise", 4 => MidFall: "mid-fall" });
fmi2::int_codes!(PayoutMode { 0 => Rate: "rate", 1 => DriftFree: "drift-free" });

static REALS: &[Real<RiserPlatform>] = &[
    param!("env.rho", "kg/m3", "Sea water density", rho),
    param!("env.g", "m/s2", "Gravitational acceleration", g),
    param!("env.depth", "m", "Water depth h (seabed at z = -h)", depth),
    param!("waves.height", "m", "Regular wave height H (waves.kind = 1)", wave_height),
    param!("waves.period", "s", "Regular wave period T (waves.kind = 1)", wave_period),
    param!("waves.phase", "rad", "Regular wave phase at x = 0, t = 0", wave_phase),
    param!("waves.Hs", "m", "JONSWAP significant wave height (waves.kind = 2)", hs),
    param!("waves.Tp", "s", "JONSWAP peak period (waves.kind = 2)", tp),
    param!("waves.gamma", "1", "JONSWAP peak enhancement factor", gamma),
    param!("waves.ramp_start", "s", "Start of the smooth ramp of waves and current", ramp_start),
    param!("waves.ramp_duration", "s", "Duration of the ramp (0.5*(1 - cos(pi*s)))", ramp_duration),
    param!("current.surface_speed", "m/s", "Current at MWL, falling linearly to 0 at the seabed", current_surface),
    param!("riser.OD", "m", "Riser pipe outer diameter", riser_od),
    param!("riser.wall", "m", "Riser pipe wall thickness", riser_wall),
    param!("riser.E", "Pa", "Young's modulus of the riser steel", riser_e),
    param!("riser.density", "kg/m3", "Density of the riser steel", riser_density),
    param!("riser.z_lfj", "m", "Height of the lower flex joint (bottom node) at rest", z_lfj),
    param!("riser.z_top", "m", "Height of the tension ring (top node) at rest", z_top),
    param!("riser.Cd", "1", "Normal drag coefficient of the riser", riser_cd),
    param!("riser.Ca", "1", "Normal added-mass coefficient of the riser", riser_ca),
    param!("riser.Cd_axial", "1", "Tangential drag coefficient of the riser", riser_cd_axial),
    param!("riser.damping_ratio", "1", "Axial structural damping as a fraction of a segment's critical damping (damps the highest, segment-scale modes)", riser_damping_ratio),
    param!("riser.axial_damping", "1", "Structural damping of the first axial mode of the hung-off stack, fraction of critical (period: riser.axial_period)", riser_axial_damping),
    param!("mud.density", "kg/m3", "Density of the riser's contents (drilling mud); equal to env.rho with mud.initial_level 0: sea water, free-flooding", mud_density),
    param!("mud.initial_level", "m", "Level of the contents while latched, above MWL (air above it); it drains after the release", mud_level),
    param!("mud.orifice_area", "m2", "Area of the drainage path through the LMRP after the release", mud_orifice_area),
    param!("mud.Cd", "1", "Discharge coefficient of the drainage path", mud_cd),
    param!("lmrp.mass", "kg", "LMRP mass", lmrp_mass),
    param!("lmrp.volume", "m3", "LMRP displaced volume", lmrp_volume),
    param!("lmrp.height", "m", "LMRP height (its bottom is this far below the LFJ)", lmrp_height),
    param!("lmrp.Ca", "1", "LMRP added-mass coefficient on its volume", lmrp_ca),
    param!("lmrp.CdA_vertical", "m2", "LMRP vertical drag coefficient times area", lmrp_cda_vertical),
    param!("lmrp.CdA_lateral", "m2", "LMRP lateral drag coefficient times area", lmrp_cda_lateral),
    param!("bop.stiffness", "N/m", "Stiffness of the LMRP-BOP contact after the release", bop_stiffness),
    param!("bop.restitution", "1", "Coefficient of restitution of the LMRP (with added mass) on the BOP contact, in [0.14, 1]", bop_restitution),
    param!("ufj.stiffness", "N.m/rad", "Upper flex joint rotational stiffness", ufj_stiffness),
    param!("lfj.stiffness", "N.m/rad", "Lower flex joint rotational stiffness", lfj_stiffness),
    param!("spar.diameter", "m", "Spar hull diameter", spar_diameter),
    param!("spar.draft", "m", "Spar draft", spar_draft),
    param!("spar.freeboard", "m", "Spar freeboard", spar_freeboard),
    param!("spar.zG", "m", "Height of the spar's centre of gravity", spar_zg),
    param!("spar.kyy", "m", "Pitch radius of gyration about the centre of gravity", spar_kyy),
    param!("spar.Cd", "1", "Hull drag coefficient (Morison strips)", spar_cd),
    param!("spar.Ca", "1", "Hull added-mass coefficient (Morison strips)", spar_ca),
    param!("spar.Ca_end", "1", "Keel added-mass coefficient (heave)", spar_ca_end),
    param!("spar.Cd_end", "1", "Keel drag coefficient (heave)", spar_cd_end),
    param!("spar.heave_damping", "1", "Additional linear heave damping, fraction of critical (radiation and viscous damping strip theory leaves out)", spar_heave_damping),
    param!("mooring.anchor_radius", "m", "Horizontal distance of the anchors from the spar axis", mooring.anchor_radius),
    param!("mooring.fairlead_radius", "m", "Fairlead radius in the body frame", mooring.fairlead_radius),
    param!("mooring.fairlead_z", "m", "Fairlead height in the body frame", mooring.fairlead_z),
    param!("mooring.length", "m", "Unstretched length of each mooring line", mooring.length),
    param!("mooring.mass_per_length", "kg/m", "Mooring chain mass per length in air", mooring.mass_per_length),
    param!("mooring.steel_density", "kg/m3", "Mooring chain steel density (for its submerged weight)", mooring.steel_density),
    param!("mooring.EA", "N", "Axial stiffness of each mooring line", mooring.ea),
    param!("mooring.azimuth0", "rad", "Azimuth of the first mooring line (the others follow at equal spacing)", mooring.azimuth0),
    param!("cylinder.z_attachment", "m", "Height of the cylinder's drill-floor attachment in the body frame", z_attachment),
    param!("cylinder.closed_length", "m", "Attachment-to-ring distance with the cylinder fully retracted and the rod at the static tension (z_attachment - z_top - y0)", closed_length),
    param!("cylinder.stroke", "m", "Cylinder stroke S (shared with the tensioner)", stroke),
    param!("cylinder.y0", "m", "Start stroke y0 (shared with the tensioner)", y0),
    param!("winch.EA", "N", "Axial stiffness EA of the winch wire standing in for the cylinder", wire_ea),
    param!("winch.damping", "N.s/m", "Axial damping of the winch wire", wire_damping),
    param!("winch.tension_start", "N", "Static wire tension at the start (link it to tensioner.cylinder.force_start)", tension_start),
    param!("endstop.k", "N/m", "Stiffness of the ring-cylinder contact at the cap-end limit (it engages only with a slack rod; a taut rod reaches the limit through the tensioner piston stop)", endstop_k),
    param!("endstop.d", "N.s/m", "Damping of the ring-cylinder contact at the cap-end limit", endstop_d),
    param!("guide.stiffness", "N/m", "Lateral stiffness keeping the tension ring on the platform axis", guide_stiffness),
    param!("guide.damping", "N.s/m", "Lateral damping of the ring guide", guide_damping),
    param!("disconnect.time", "s", "Time of the LMRP disconnect (or the disconnect input, whichever first)", t_disconnect),
    param!("solver.dt_internal", "s", "Internal integration step; 0 = automatic from the stability bound", dt_internal),
    param!("solver.fluid_dt", "s", "Sampling interval of wave kinematics and mooring solution", fluid_dt),
    input!("winch.payout_rate", "m/s", "Winch payout rate (connect tensioner.piston.velocity)", payout_rate),
    input!("winch.payout", "m", "Payout since start for drift-free mode (connect tensioner.piston.payout)", payout),
    input!("winch.force", "N", "Wire force applied between attachment and ring (kinematic-kinetic mode, connect tensioner.rod.force_out)", wire_force),
    output!("winch.tension", "N", "Wire tension (connect to tensioner.rod.force)", winch_tension),
    output!("winch.accel", "m/s2", "Rod-end extension acceleration along the wire", winch_accel),
    output!("winch.velocity", "m/s", "Rod-end extension velocity along the wire (kinematic-kinetic mode output)", winch_velocity),
    output!("winch.payout_used", "m", "Payout the wire has used since the start", winch_payout),
    output!("platform.surge", "m", "Platform surge", platform_surge),
    output!("platform.heave", "m", "Platform heave", platform_heave),
    output!("platform.pitch", "rad", "Platform pitch", platform_pitch),
    output!("platform.accel_z", "m/s2", "Vertical acceleration of the platform at the cylinder attachment", platform_accel_z),
    output!("riser.top_tension", "N", "Effective tension in the top riser segment (negative in compression)", riser_top_tension),
    output!("endstop.force", "N", "Ring-cylinder contact force at the cap-end limit (non-zero only with a slack rod)", endstop_force),
    output!("lmrp.x", "m", "LMRP (bottom node) horizontal position", lmrp_x),
    output!("lmrp.z", "m", "LMRP (bottom node, LFJ) height", lmrp_z),
    output!("lmrp.vz", "m/s", "LMRP vertical velocity", lmrp_vz),
    output!("lmrp.clearance", "m", "LMRP bottom above the BOP top", lmrp_clearance),
    output!("bop.contact_force", "N", "LMRP-BOP contact force after the release (pushing the LMRP up)", bop_contact_force),
    output!("bop.impact_speed_max", "m/s", "Closing speed of the fastest LMRP impact on the BOP so far", bop_impact_speed_max),
    output!("bop.impact_speed_last", "m/s", "Closing speed of the latest LMRP impact on the BOP", bop_impact_speed_last),
    output!("mud.level", "m", "Level of the riser's contents above MWL", mud_level),
    output!("mud.drained_volume", "m3", "Volume of contents drained through the LMRP since the release", mud_drained),
    output!("mud.flow_rate", "m3/s", "Flow rate of contents out of the LMRP (negative: flowing back in)", mud_flow),
    output!("connector.force", "N", "LMRP connector force while latched (0 after the disconnect)", connector_force),
    output!("ufj.angle", "rad", "Upper flex joint angle", ufj_angle),
    output!("lfj.angle", "rad", "Lower flex joint angle", lfj_angle),
    output!("wave.elevation", "m", "Wave elevation at the platform", wave_elevation),
    calculated!("platform.hull_mass", "kg", "Hull mass from ballasting at the given draft in the static state", hull_mass),
    calculated!("riser.stack_mass", "kg", "Mass of the disconnected stack (riser steel + LMRP)", stack_mass),
    calculated!("riser.stack_submerged_weight", "N", "Submerged weight of the disconnected stack", stack_submerged_weight),
    calculated!("riser.axial_period", "s", "Period of the first axial mode of the hung-off stack (platform heave, wire, riser and LMRP)", axial_period),
    calculated!("solver.dt_used", "s", "Internal integration step in use", dt_internal),
];

static INTEGERS: &[Integer<RiserPlatform>] = &[
    int_param!("waves.kind", "Sea state: 0 = calm, 1 = regular Airy waves, 2 = irregular JONSWAP", sea),
    int_param!("waves.seed", "JONSWAP random phase seed", seed),
    int_param!("waves.n_components", "JONSWAP component count", n_components),
    int_param!("riser.n_segments", "Number of riser segments", n_segments),
    int_param!("spar.strips", "Number of Morison strips along the hull", spar_strips),
    int_param!("mooring.n_lines", "Number of mooring lines", mooring.n_lines),
    int_param!("coupling.mode", "Exchange direction: 0 = payout rate in, tension out (kinetic-kinematic); 1 = wire force in, rod velocity out (kinematic-kinetic)", coupling),
    int_param!("disconnect.phase", "When to release after disconnect.time: 0 = at disconnect.time, 1 = at the next heave crest, 2 = trough, 3 = mid-rise, 4 = mid-fall (of the platform heave)", release_phase),
    int_param!("winch.payout_mode", "0 = integrate the payout rate; 1 = drift-free: payout input plus rate times the time since the communication point", payout_mode),
    int_output!("bop.impacts", "Number of LMRP impacts on the BOP after the release", bop_impacts),
    int_output!("endstop.contacts", "Number of cap-end limit episodes so far (piston on its cap-end stop, or the ring on the closed cylinder)", endstop_contacts),
];

static BOOLEANS: &[Boolean<RiserPlatform>] = &[
    bool_input!("disconnect", "Release the LMRP when this becomes true (besides disconnect.time)", disconnect),
    bool_output!("disconnected", "True once the LMRP has been released (connect to tensioner.arv.trigger)", disconnected),
];

/// Direct feedthrough: none. [`RiserPlatform::set_inputs`] only stores the inputs for the next
/// fmi2DoStep and [`RiserPlatform::outputs`] reads the state, so no output changes when an input
/// is set. A new output that does follow an input at once needs its entry here
/// (`("output", &["input", ..])`); `master/tests/feedthrough.rs` measures it on the built FMU.
static FEEDTHROUGH: &[Feedthrough] = &[];

pub static TABLE: Table<RiserPlatform> = Table {
    model_name: "riser_platform",
    model_identifier: MODEL_IDENTIFIER,
    description: "Spar platform with catenary mooring, lumped-mass riser, LMRP disconnect, winch wire standing in for the tensioner cylinder and the end-stop arrangement: payout rate in, wire tension out (or the reverse). riser-cosim, docs/model.md section 3.",
    version: env!("CARGO_PKG_VERSION"),
    default_experiment: DefaultExperiment { start_time: Some(0.0), stop_time: Some(88.0), tolerance: None, step_size: Some(1e-3) },
    reals: REALS,
    integers: INTEGERS,
    booleans: BOOLEANS,
    vr_base: [0, 0, 0],
    feedthrough: Some(FEEDTHROUGH),
    // in static equilibrium at the start time
    build: |p, t_start| RiserPlatform::new(p.clone(), t_start),
    start_inputs: |_| Inputs::default(),
    set_inputs: RiserPlatform::set_inputs,
    outputs: RiserPlatform::outputs,
    // errors name parameters by their FMI variables (e.g. the sub-step budget: solver.dt_internal)
    step: |m, t, h| m.step(t, h).map_err(|e| ModelError::new(e.describe(&|field| TABLE.fmi_name(field)))),
    check_restored: Some(check_restored),
};

/// The checks of a restored model (after the inputs and the start time, which every table FMU
/// checks finite): the model re-validated ([`RiserPlatform::check_restored`]: parameters within
/// their bounds, derived data as the parameters give it, state sized and finite), built from the
/// parameters and start time this instance holds, and its cached outputs finite. (Before
/// initialisation the parameters are checked at fmi2ExitInitializationMode as usual.)
fn check_restored(m: &RiserPlatform, p: &Params, start_time: f64, o: &Outputs) -> Result<(), String> {
    m.check_restored().map_err(|e| match e {
        RestoreError::Param(e) => TABLE.param_message(&e),
        RestoreError::State(s) => s,
    })?;
    if bincode::serialize(p).ok() != bincode::serialize(m.params()).ok() || m.start_time().to_bits() != start_time.to_bits() {
        return Err("the model's parameters or start time differ from the instance's".into());
    }
    if o.reals().iter().any(|v| !v.is_finite()) || o.endstop_contacts < 0 {
        return Err("a cached output is not finite".into());
    }
    Ok(())
}

fmi2::export_fmu!(RiserFmu);
