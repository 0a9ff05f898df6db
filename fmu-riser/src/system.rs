//! The assembled `riser_platform` model: waves, current, spar, mooring, riser, LMRP, winch wire,
//! end stop (docs/model.md §3), stepped by velocity Verlet with one force evaluation per internal step.
//!
//! Modelling decisions (see also the module docs of `riser`, `platform`, `winch`):
//! * Platform reference point on the centreline at MWL; the cylinder attachment at body z_att;
//!   the tension ring is the riser top node, guided laterally onto the platform axis by a stiff
//!   spring–damper (`guide_stiffness`, `guide_damping`; the reaction acts on the platform at the
//!   ring's projection on the axis). Axially the ring hangs on the wire and the end stop only.
//! * Wire stiffness EA_w/L_w: default EA_w = 1e8 N → ≈ 1.8e7 N/m, > 1000× the tensioner's
//!   ≈ 11 kN/m gas stiffness, while its frequency on the ring mass (≈ 280 rad/s) stays below the
//!   riser's axial segment frequency, so it does not set the time step.
//! * UFJ: rotational spring between the top segment and the platform axis (reaction moment on the
//!   platform); LFJ: between the bottom segment and the vertical while latched. After the release
//!   the LMRP is a point mass (no rotational inertia), so the LFJ carries no moment.
//! * LMRP at the bottom node: mass, buoyancy ρgV, isotropic added mass C_a·ρ·V, Froude–Krylov
//!   (1 + C_a)ρV·a_fluid, drag ½ρ·C_dA·|v|v separately in the vertical (`lmrp_cda_vertical`) and the
//!   horizontal (`lmrp_cda_lateral`). Latched: the node is fixed and `connector_force` is the
//!   vertical load the connector carries (positive = tension: the stack pulls the LMRP up).
//!   After the release, a one-sided compliant contact with the BOP top (`bop_stiffness`,
//!   `bop_restitution`; module `bop`) catches a stack that comes back down.
//! * Fluid kinematics (waves + current, times the ramp) are sampled at the nodes, hull strips and
//!   keel on a fixed time grid (`fluid_dt`, default 10 ms, positions at the sampling instant) and
//!   interpolated linearly in time: the interpolation error (ω·Δt)²/8 ≈ 5e-6 at T = 10 s. Hull
//!   strips use their nominal depth and the platform's surge position.
//! * Mooring: the quasi-static catenary is solved every `mooring_dt` (default 50 ms; Newton,
//!   warm-started) together with its 3×3 stiffness (`Mooring::stiffness`, central differences);
//!   in between, the force is its first-order Taylor expansion in (x, z, θ) (the platform moves
//!   a few cm in 50 ms; the second-order remainder ~½·|∂K/∂q|·Δq² is negligible against the
//!   line tensions). Its work is accumulated to give the mooring potential in
//!   [`RiserPlatform::energy`].
//! * Time step: Gershgorin bound on the axial/contact stiffness over the node masses gives
//!   ω_max; dt = 0.75·(2/ω_max)·(√(1 + ζ²) − ζ) with ζ the damping ratio of the stiffest node
//!   (segment + wire + guide damping), unless `dt_internal` > 0. A communication step in which
//!   the ring may reach the end stop uses the (smaller) bound that includes the end-stop spring
//!   and damper. The automatic step is also limited by the same bound across the line (bending,
//!   flex joints, guide over the normal node mass), which only matters for short segments. Each
//!   communication step is split into ⌈h/dt⌉ equal substeps.
//! * Robustness: every parameter has a plausible range ([`Params::validate`]); the internal steps
//!   in use must not fall below [`DT_INTERNAL_MIN`] ([`DT_CONTACT_MIN`] near contact); a
//!   communication step whose estimated work exceeds [`STEP_WORK_BUDGET`] (a few seconds) is
//!   refused before it starts ([`StepError::StepBudget`]); a model restored from bytes is
//!   re-validated by [`RiserPlatform::check_restored`].

use crate::current::Current;
use crate::mooring::Mooring;
use crate::platform::Spar;
use crate::riser::{FluidPoint, RiserLine, RiserScratch};
use crate::waves::{Ramp, Waves};
use crate::winch::{endstop_energy, endstop_force, unstretched_length, wire_energy, wire_tension, ContactCounter};
use serde::{Deserialize, Serialize};

use crate::params::num;
pub use crate::params::{CouplingMode, Params, PayoutMode, ReleasePhase, SeaKind};

/// A parameter out of range: names the field and why.
pub use fmi2::ParamError;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum StepError {
    NonFiniteInput { name: String, value: f64 },
    InvalidStep { t: f64, h: f64 },
    Diverged { t: f64, what: String },
    Mooring { t: f64, message: String },
    /// The communication step would need more work than [`STEP_WORK_BUDGET`] (refused before
    /// any work; the state is unchanged).
    StepBudget {
        t: f64,
        h: f64,
        /// internal steps it would need, of `dt` each
        n_sub: f64,
        dt: f64,
        /// the `dt_internal` parameter (0 = automatic)
        dt_internal: f64,
        /// estimated work and the budget, in point updates
        work: f64,
        budget: f64,
    },
}

impl StepError {
    /// The message, with the parameters it mentions named by `name` (the model's field name in,
    /// e.g. the FMI variable name out; `Display` uses the field names).
    pub fn describe(&self, name: &dyn Fn(&'static str) -> &'static str) -> String {
        match self {
            StepError::NonFiniteInput { name, value } => format!("input `{name}` = {value} is not finite; the step was not taken"),
            StepError::InvalidStep { t, h } => format!("invalid step: t = {t}, h = {h} (need finite t and finite h > 0)"),
            StepError::Diverged { t, what } => format!(
                "the riser_platform state blew up near t = {t} s ({what}); the state was restored to the step start; \
                 reduce {} or check the inputs",
                name("dt_internal")
            ),
            StepError::Mooring { t, message } => format!("mooring failed at t = {t} s: {message}"),
            StepError::StepBudget { t, h, n_sub, dt, dt_internal, work, budget } => {
                let dti = name("dt_internal");
                let origin = if *dt_internal > 0.0 {
                    format!("{dti} = {dt_internal:e} s")
                } else {
                    format!("the automatic step, {dti} = 0")
                };
                format!(
                    "the communication step h = {h} s at t = {t} s would need {n_sub} internal steps of {dt:e} s ({origin}), \
                     an estimated {work:.3e} point updates, more than the budget of {budget:e} per communication step \
                     (a few seconds of computing); the step was not taken and the state is unchanged: \
                     use a shorter communication step{}",
                    if *dt_internal > 0.0 { format!(" or a larger {dti}") } else { String::new() }
                )
            }
        }
    }
}

impl std::fmt::Display for StepError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        // the message names parameters by field; the FMU names them by FMI variable (`describe`)
        f.write_str(&self.describe(&|field| field))
    }
}
impl std::error::Error for StepError {}

/// Why a restored (deserialised) model was refused by [`RiserPlatform::check_restored`].
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RestoreError {
    /// A parameter is out of its bounds (or the model cannot be built from the parameters).
    #[error("{0}")]
    Param(ParamError),
    /// The state is inconsistent with the parameters, mis-sized or not finite.
    #[error("{0}")]
    State(String),
}

#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize)]
pub struct Inputs {
    pub payout_rate: f64,
    pub payout: f64,
    pub disconnect: bool,
    pub wire_force: f64,
}

#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize)]
pub struct Outputs {
    pub winch_tension: f64,
    pub winch_accel: f64,
    pub winch_velocity: f64,
    pub winch_payout: f64,
    pub platform_surge: f64,
    pub platform_heave: f64,
    pub platform_pitch: f64,
    pub platform_accel_z: f64,
    pub riser_top_tension: f64,
    pub endstop_force: f64,
    pub lmrp_x: f64,
    pub lmrp_z: f64,
    pub lmrp_vz: f64,
    pub lmrp_clearance: f64,
    pub connector_force: f64,
    pub ufj_angle: f64,
    pub lfj_angle: f64,
    pub wave_elevation: f64,
    pub endstop_contacts: i32,
    pub disconnected: bool,
    /// LMRP–BOP contact force after the release [N] (≥ 0)
    pub bop_contact_force: f64,
    pub bop_impacts: i32,
    /// closing speed of the fastest and of the latest LMRP impact on the BOP [m/s]
    pub bop_impact_speed_max: f64,
    pub bop_impact_speed_last: f64,
    /// the riser contents' level [m above MWL], volume drained since the release [m³] and flow
    /// rate out of the bottom [m³/s]
    pub mud_level: f64,
    pub mud_drained: f64,
    pub mud_flow: f64,
}

impl Outputs {
    /// The real-valued outputs (for finiteness checks).
    pub fn reals(&self) -> [f64; 24] {
        [
            self.winch_tension, self.winch_accel, self.winch_velocity, self.winch_payout, self.platform_surge, self.platform_heave,
            self.platform_pitch, self.platform_accel_z, self.riser_top_tension, self.endstop_force, self.lmrp_x, self.lmrp_z,
            self.lmrp_vz, self.lmrp_clearance, self.connector_force, self.ufj_angle, self.lfj_angle, self.wave_elevation,
            self.bop_contact_force, self.bop_impact_speed_max, self.bop_impact_speed_last, self.mud_level, self.mud_drained,
            self.mud_flow,
        ]
    }
}

/// Fluid samples at two grid times.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
struct FluidGrid {
    /// grid index of slot 0 (None = not sampled)
    k: Option<i64>,
    nodes: [Vec<FluidPoint>; 2],
    strips: [Vec<FluidPoint>; 2],
    keel: [FluidPoint; 2],
    p_keel: [f64; 2],
}

/// Mooring linearisation about the last solve.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
struct MooringLin {
    k: Option<i64>,
    q0: [f64; 3],
    f0: [f64; 3],
    /// jac[i][j] = ∂F_i/∂q_j
    jac: [[f64; 3]; 3],
}

impl MooringLin {
    fn force(&self, q: &[f64; 3]) -> [f64; 3] {
        let d = [q[0] - self.q0[0], q[1] - self.q0[1], q[2] - self.q0[2]];
        let mut f = self.f0;
        for (i, fi) in f.iter_mut().enumerate() {
            *fi += self.jac[i][0] * d[0] + self.jac[i][1] * d[1] + self.jac[i][2] * d[2];
        }
        f
    }
}

/// The dynamic state (everything `step` changes).
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
struct State {
    t: f64,
    pos: Vec<[f64; 2]>,
    vel: Vec<[f64; 2]>,
    acc: Vec<[f64; 2]>,
    q: [f64; 3],
    qd: [f64; 3],
    qdd: [f64; 3],
    payout: f64,
    latched: bool,
    /// the contents' level [m above MWL] and the column's rate ḣ [m/s]
    mud: [f64; 2],
    /// heave velocity and acceleration at the last internal step while waiting for the release
    /// phase (None before `t_disconnect`)
    heave_prev: Option<[f64; 2]>,
    contacts: ContactCounter,
    /// LMRP impacts on the BOP after the release
    bop: crate::bop::Impacts,
    /// work done by the mooring on the platform since the start [J]
    mooring_work: f64,
    f_moor: [f64; 3],
    /// attachment–ring distance at the last evaluation [m]
    dist: f64,
    /// wire-force input used by the last evaluation (Force coupling)
    wire_force_used: f64,
    fluid: FluidGrid,
    moor: MooringLin,
    out: Outputs,
}

impl State {
    /// Field-wise copy reusing the allocations (no allocation in the step).
    fn copy_from(&mut self, o: &State) {
        self.t = o.t;
        self.pos.clone_from(&o.pos);
        self.vel.clone_from(&o.vel);
        self.acc.clone_from(&o.acc);
        self.q = o.q;
        self.qd = o.qd;
        self.qdd = o.qdd;
        self.payout = o.payout;
        self.latched = o.latched;
        self.mud = o.mud;
        self.heave_prev = o.heave_prev;
        self.contacts = o.contacts;
        self.bop = o.bop;
        self.mooring_work = o.mooring_work;
        self.f_moor = o.f_moor;
        self.dist = o.dist;
        self.wire_force_used = o.wire_force_used;
        self.fluid.k = o.fluid.k;
        for s in 0..2 {
            self.fluid.nodes[s].clone_from(&o.fluid.nodes[s]);
            self.fluid.strips[s].clone_from(&o.fluid.strips[s]);
        }
        self.fluid.keel = o.fluid.keel;
        self.fluid.p_keel = o.fluid.p_keel;
        self.moor.k = o.moor.k;
        self.moor.q0 = o.moor.q0;
        self.moor.f0 = o.moor.f0;
        self.moor.jac = o.moor.jac;
        self.out = o.out;
    }
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct RiserPlatform {
    p: Params,
    line: RiserLine,
    spar: Spar,
    mooring: Mooring,
    waves: Waves,
    current: Current,
    ramp: Ramp,
    fluid_active: bool,
    t_start: f64,
    l_w0: f64,
    /// Attachment–ring distance at which the ring meets the closed cylinder with an unloaded
    /// rod: the cap-end limit seen from the ring, l_w0 − y0 (the wire's unstretched length at
    /// y = 0). With a taut rod the same limit is reached through the tensioner's piston stop.
    d_stop: f64,
    /// LMRP–BOP contact damping [N·s/m], from `bop_stiffness` and `bop_restitution` on the LMRP
    /// mass with added mass
    bop_damping: f64,
    /// the mud column (None: sea water to the MWL, free-flooding, as without this model)
    column: Option<crate::mud::Column>,
    /// first axial mode of the hung-off stack: angular frequency [rad/s]
    axial_omega: f64,
    /// the chord dashpot between ring and LMRP that gives that mode `riser_axial_damping` [N·s/m]
    chord_damping: f64,
    dt_auto: f64,
    dt_contact_auto: f64,
    lmrp_m_total: f64,
    hull_mass: f64,
    stack_mass: f64,
    stack_submerged_weight: f64,
    s: State,
    inputs: Inputs,
    /// step-local: payout base and rate, communication time
    payout_base: f64,
    t_comm: f64,
    #[serde(skip)]
    backup: State,
    #[serde(skip)]
    sc: RiserScratch,
    #[serde(skip)]
    f: Vec<[f64; 2]>,
    #[serde(skip)]
    vpred: Vec<[f64; 2]>,
    #[serde(skip)]
    fl_nodes: Vec<FluidPoint>,
    #[serde(skip)]
    fl_strips: Vec<FluidPoint>,
    /// per node: the contents' weight beyond free-flooding sea water [N, down] and mass [kg]
    #[serde(skip)]
    mud_dw: Vec<f64>,
    #[serde(skip)]
    mud_dm: Vec<f64>,
}

/// Fraction of the explicit stability bound used for the automatic internal step
/// (Gershgorin ω_max·dt ≤ 1.5 < 2 for velocity Verlet; in the reference run the contact phase
/// stays stable up to ≈ 1.5× the automatic step).
const SAFETY: f64 = 0.75;

pub(crate) fn perr(field: &str, reason: impl Into<String>) -> ParamError {
    ParamError::new(field, reason)
}

/// Smallest internal step [s]: for `dt_internal` set by hand and for the automatic step away from
/// end-stop contact. A 1 ms communication step (the default experiment step) then needs at most
/// 10⁴ internal steps, within [`STEP_WORK_BUDGET`] even for the largest model (2001 nodes + 1000
/// strips + keel ≈ 3·10³ points: 3·10⁷ point updates). The automatic step of the reference case
/// is 3.9·10⁻⁴ s; with 2000 segments and E = 10¹² Pa it is ≈ 2·10⁻⁷ s.
pub const DT_INTERNAL_MIN: f64 = 1e-7;
/// Smallest internal step [s] near end-stop contact (the step above, reduced by the stiffer
/// contact bound: ×0.87 in the reference case, ×0.06 with endstop.k = 10¹² N/m). Such steps are
/// used only in communication steps that may see contact; a 1 ms one needs at most 10⁵ of them.
pub const DT_CONTACT_MIN: f64 = 1e-8;
/// Largest internal step [s] that may be set by hand: above this nothing is resolved (the
/// axial riser modes are at ≈ 10³ rad/s, the automatic step is ~10⁻⁴ s). A hand-set step above
/// the stability bound is not refused here; it blows up and the step is refused
/// ([`StepError::Diverged`]).
pub const DT_INTERNAL_MAX: f64 = 0.1;
/// Work one communication step may take, in point updates (one node, strip or keel point through
/// one force evaluation; one point × one wave component of a fluid sample; see
/// [`RiserPlatform::step_work`]). Measured in release builds: ≈ 23 ns per point update in the
/// force evaluation, ≈ 40 ns per point and wave component in the fluid sampling, so 10⁸ is 2–4 s
/// of computing: a step that would take longer (a tiny internal step, a huge communication step)
/// is refused up front with [`StepError::StepBudget`] instead of seeming to hang. A 1 ms step of
/// any valid parameter set stays below it (see [`DT_INTERNAL_MIN`]); the reference case needs
/// ≈ 130, a 10 s communication step ≈ 10⁶.
pub const STEP_WORK_BUDGET: f64 = 1e8;
/// Work of one mooring update per line, in the units of [`STEP_WORK_BUDGET`]: the stiffness by
/// central differences plus the force at q, about 8 warm-started catenary solves of ≈ 0.3 µs.
const MOORING_UPDATE_WORK_PER_LINE: f64 = 128.0;
/// Largest wire strain at the start tension, tension_start / wire_ea (a steel wire rope breaks
/// at 1–2 %; as for the mooring lines, 10 % is far beyond anything physical).
pub const MAX_WIRE_STRAIN: f64 = 0.1;

/// The bincode bytes of a value (as the FMU state stores it): exact, bit for bit, NaN payloads included.
fn ser<T: Serialize>(x: &T) -> Vec<u8> {
    bincode::serialize(x).expect("the model types serialise")
}



#[inline]
fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

/// The riser's contents beyond free-flooding sea water, per node: with the contents (density
/// `rho_c`) up to `level` and air above it, against sea water (`rho_w`) up to the MWL, each segment
/// j carries A_i·l_j·(ρ_c·f_level − ρ_w·f_MWL) more mass, with f the fraction of the segment below
/// that height, and g times that more weight; each node gets half of its segments'. Writes the
/// weights [N, down] into `dw` and the masses [kg] into `dm`.
#[allow(clippy::too_many_arguments)]
fn contents(line: &RiserLine, pos: &[[f64; 2]], level: f64, rho_c: f64, rho_w: f64, g: f64, dw: &mut [f64], dm: &mut [f64]) {
    let a_i = line.props.area_inner();
    for (w, m) in dw.iter_mut().zip(dm.iter_mut()) {
        *w = 0.0;
        *m = 0.0;
    }
    for j in 0..line.n {
        let (za, zb) = (pos[j][1], pos[j + 1][1]);
        let below = crate::riser::submerged_fraction(za - level, zb - level);
        let sub = crate::riser::submerged_fraction(za, zb);
        let half = 0.5 * a_i * line.l_nom[j] * (rho_c * below - rho_w * sub);
        for i in [j, j + 1] {
            dm[i] += half;
            dw[i] += g * half;
        }
    }
}

/// The first axial mode of the hung-off stack: the platform's heave (its mass with added mass
/// `platform_mass` on the hydrostatic spring `platform_k`), the wire (`k_wire`, at its length with
/// the piston resting on its cap-end stop), the line's node masses (steel and internal water) with the LMRP's mass and added
/// mass at the bottom node, and the segments' axial springs. Returns (ω [rad/s], modal mass
/// φᵀMφ, φ_LMRP − φ_ring) for the mode shape φ scaled to max |φ| = 1: the second mode of the
/// tridiagonal K φ = ω² M φ (the first is the platform's heave), by inverse iteration. A dashpot c along the riser chord adds c·(φ_LMRP − φ_ring)² to the
/// modal damping, so c = 2ζω·φᵀMφ / (φ_LMRP − φ_ring)² gives the mode the damping ratio ζ (to
/// first order in ζ).
fn axial_mode(line: &RiserLine, k_wire: f64, lmrp_mass: f64, platform_mass: f64, platform_k: f64) -> (f64, f64, f64) {
    let n = line.n;
    // chain nodes: 0 = platform, 1 + i = riser node i; k[j] joins node j − 1 (ground for j = 0) and j
    let m: Vec<f64> = std::iter::once(platform_mass).chain((0..=n).map(|i| line.m_s[i] + if i == n { lmrp_mass } else { 0.0 })).collect();
    let k: Vec<f64> = [platform_k, k_wire].into_iter().chain((0..n).map(|j| line.ea / line.l0[j])).collect();
    let nn = m.len();
    let d: Vec<f64> = (0..nn).map(|i| k[i] + if i + 1 < nn { k[i + 1] } else { 0.0 }).collect();
    let off = |i: usize| -k[i]; // K[i−1][i] = K[i][i−1] for i ≥ 1
    // inverse iteration: the lowest mode is the platform's heave with the stack riding along
    // (period ~20 s); the stack's first axial mode is the next, found with the heave mode
    // M-orthogonalised away at every iteration
    let inverse_iteration = |deflate: Option<&[f64]>| {
        let mut phi: Vec<f64> = (0..nn).map(|i| 1.0 + i as f64).collect();
        let (mut cp, mut dp, mut x) = (vec![0.0; nn], vec![0.0; nn], vec![0.0; nn]);
        for _ in 0..300 {
            if let Some(v) = deflate {
                let c = (0..nn).map(|i| m[i] * v[i] * phi[i]).sum::<f64>() / (0..nn).map(|i| m[i] * v[i] * v[i]).sum::<f64>();
                for i in 0..nn {
                    phi[i] -= c * v[i];
                }
            }
            // solve K x = M φ (Thomas algorithm; K is symmetric positive definite)
            for i in 0..nn {
                let a = if i > 0 { off(i) } else { 0.0 };
                let c = if i + 1 < nn { off(i + 1) } else { 0.0 };
                let den = d[i] - if i > 0 { a * cp[i - 1] } else { 0.0 };
                cp[i] = c / den;
                dp[i] = (m[i] * phi[i] - if i > 0 { a * dp[i - 1] } else { 0.0 }) / den;
            }
            for i in (0..nn).rev() {
                x[i] = dp[i] - if i + 1 < nn { cp[i] * x[i + 1] } else { 0.0 };
            }
            let norm = x.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            for (p, v) in phi.iter_mut().zip(&x) {
                *p = v / norm;
            }
        }
        phi
    };
    let heave = inverse_iteration(None);
    let phi = inverse_iteration(Some(&heave));
    let mut kq = k[0] * phi[0] * phi[0];
    for j in 1..nn {
        kq += k[j] * (phi[j] - phi[j - 1]).powi(2);
    }
    let mq: f64 = (0..nn).map(|i| m[i] * phi[i] * phi[i]).sum();
    ((kq / mq).sqrt(), mq, phi[nn - 1] - phi[1])
}

impl RiserPlatform {
    /// Validate, build, solve the statics at `t_start` (ramps at zero) and start at rest there.
    pub fn new(p: Params, t_start: f64) -> Result<Self, ParamError> {
        p.validate()?;
        if !t_start.is_finite() {
            return Err(perr("t_start", format!("= {t_start} must be finite")));
        }
        let waves = match p.sea {
            SeaKind::Calm => Waves::calm(p.depth, p.g),
            SeaKind::Regular => Waves::try_regular(p.wave_height, p.wave_period, p.wave_phase, p.depth, p.g)
                .map_err(|e| perr("wave_height", e.to_string()))?,
            SeaKind::Jonswap => Waves::try_jonswap(p.hs, p.tp, p.gamma, p.seed, p.n_components, p.depth, p.g)
                .map_err(|e| perr("hs", e.to_string()))?,
        };
        let current = if p.current_surface == 0.0 { Current::none() } else { Current::linear(p.current_surface, p.depth) };
        let ramp = Ramp::new(p.ramp_start, p.ramp_duration);
        let fluid_active = !waves.is_calm() || !current.is_none();

        // riser on its nominal straight geometry
        let n = p.n_segments;
        let pos: Vec<[f64; 2]> = (0..=n).map(|i| [0.0, p.z_top - (p.z_top - p.z_lfj) * i as f64 / n as f64]).collect();
        let mut line = RiserLine::new(p.riser_props(), &pos);
        let a_i = p.riser_props().area_inner();
        let column = if p.mud_density == p.rho && p.mud_level == 0.0 {
            None
        } else {
            Some(crate::mud::Column::new(p.mud_density, p.rho, p.g, a_i, p.mud_orifice_area, p.mud_cd))
        };
        let mut static_dw = vec![0.0; n + 1];
        if column.is_some() {
            contents(&line, &pos, p.mud_level, p.mud_density, p.rho, p.g, &mut static_dw, &mut vec![0.0; n + 1]);
        }
        let extra_up: Vec<f64> = static_dw.iter().map(|w| -w).collect();
        let ten = if column.is_some() { line.set_static_lengths_loaded(&pos, p.tension_start, Some(&extra_up)) } else { line.set_static_lengths(&pos, p.tension_start) };
        if ten.iter().any(|t| !(*t > 0.0)) {
            return Err(perr(
                "tension_start",
                format!("= {} N does not keep the riser in tension (bottom segment {:.0} N); raise it", p.tension_start, ten[n - 1]),
            ));
        }
        // mooring (top-level rho, g, depth win)
        let mut mp = p.mooring.clone();
        mp.rho = p.rho;
        mp.g = p.g;
        mp.depth = p.depth;
        let mut mooring = Mooring::new(mp).map_err(|e| perr("mooring", e.to_string()))?;
        let (fx_m, fz_m, my_m) = mooring.forces(0.0, 0.0, 0.0).map_err(|e| perr("mooring", e.to_string()))?;
        // ballast: buoyancy = hull weight + wire tension + mooring pull-down
        let sp = p.spar_params();
        let hull_mass = Spar::ballast_mass(&sp, p.tension_start - fz_m);
        if !(hull_mass > 0.0) {
            return Err(perr("spar_draft", format!("the hull cannot carry the riser and mooring loads at this draft (ballast mass {hull_mass:.0} kg)")));
        }
        let spar = Spar::new(sp, hull_mass).ok_or_else(|| perr("spar_kyy", "singular platform mass matrix"))?;
        let d0 = p.z_attachment - p.z_top;
        let l_w0 = unstretched_length(p.wire_ea, d0, p.tension_start);
        let d_stop = l_w0 - p.y0;

        // stack properties
        let riser_steel: f64 = line.w_steel.iter().sum::<f64>() / p.g;
        let stack_mass = riser_steel + p.lmrp_mass;
        let riser_sub_weight = p.tension_start - ten[n - 1] + line.w_steel[n]
            - p.rho * p.g * p.riser_props().area_steel() * 0.5 * line.l_nom[n - 1] * crate::riser::submerged_fraction(pos[n - 1][1], pos[n][1]);
        let stack_submerged_weight = riser_sub_weight + static_dw[n] + (p.lmrp_mass - p.rho * p.lmrp_volume) * p.g;
        let lmrp_m_total = p.lmrp_mass + p.lmrp_ca * p.rho * p.lmrp_volume;
        let (axial_omega, chord_damping) = {
            // hung off, the piston rests on its cap-end stop: the wire at its length for y = 0
            let (omega, modal_mass, stretch) = axial_mode(&line, p.wire_ea / d_stop, lmrp_m_total, spar.mass + spar.a33, spar.c33);
            (omega, 2.0 * p.riser_axial_damping * omega * modal_mass / (stretch * stretch))
        };
        let bop_damping = crate::bop::damping_for(p.bop_stiffness, lmrp_m_total, p.bop_restitution).ok_or_else(|| perr("bop_restitution", "out of range"))?;

        // time step from the stiffest node (Gershgorin row sums over the node masses), without and
        // with the end-stop contact spring–damper on the ring
        let dt_bound = |with_contact: bool| {
        let mut w2max: f64 = 0.0;
        let mut zeta: f64 = 0.0;
        for i in 0..=n {
            let kl = if i > 0 { line.ea / line.l0[i - 1] } else { 0.0 };
            let kr = if i < n { line.ea / line.l0[i] } else { 0.0 };
            let cl = if i > 0 { line.c_ax[i - 1] } else { 0.0 };
            let cr = if i < n { line.c_ax[i] } else { 0.0 };
            let mut k = 2.0 * (kl + kr);
            let mut c = 2.0 * (cl + cr);
            // with a mud column the contents may drain to air: the lightest node is steel only
            let mut m = if column.is_some() { line.m_s[i] - line.m_w[i] } else { line.m_s[i] };
            if i == 0 || i == n {
                c += chord_damping;
            }
            if i == 0 {
                k += p.wire_ea / l_w0 + p.guide_stiffness;
                c += p.wire_damping + p.guide_damping;
                if with_contact {
                    // the end-stop damper is integrated implicitly (see eval_with): only its
                    // spring enters the explicit bound
                    k += p.endstop_k;
                }
            }
            if i == n {
                m += p.lmrp_mass;
                // the BOP contact after the release (its damper is explicit: c/m ≪ 2/dt)
                k += p.bop_stiffness;
            }
            let w2 = k / m;
            if w2 > w2max {
                w2max = w2;
                zeta = c / (2.0 * (k * m).sqrt());
            }
        }
        let w = w2max.sqrt();
        SAFETY * 2.0 / w * ((1.0 + zeta * zeta).sqrt() - zeta)
        };
        // The same bound across the line: bending (rotational node springs, a segment-angle
        // stencil (1/l_a, −1/l_a − 1/l_b, 1/l_b)), the flex joints on the end segments and the ring
        // guide, over the normal node mass (steel + internal water + added mass). For a (nearly)
        // straight line the axial springs act along it and these across it, so each bound applies
        // by itself. Bending only matters for short segments, l ≲ 2 radii of gyration (more than
        // ≈ 300 segments of the reference pipe; with the axial bound alone 600 segments blew up).
        let dt_across = {
            let mut w2max: f64 = 0.0;
            for i in 0..=n {
                let mut k = 0.0;
                for j in i.saturating_sub(1)..=(i + 1).min(n) {
                    if j == 0 || j == n {
                        continue; // no bending spring at the end nodes
                    }
                    let (a, b) = (1.0 / line.l0[j - 1], 1.0 / line.l0[j]);
                    let v = if i + 1 == j { a } else if i == j { a + b } else { b };
                    k += line.kb[j] * v * 2.0 * (a + b);
                }
                if i <= 1 {
                    k += p.ufj_stiffness * 2.0 / (line.l0[0] * line.l0[0]);
                }
                if i + 1 >= n {
                    k += p.lfj_stiffness * 2.0 / (line.l0[n - 1] * line.l0[n - 1]);
                }
                if i == 0 {
                    k += p.guide_stiffness;
                }
                let mut m = line.m_s[i] + line.m_a[i] - if column.is_some() { line.m_w[i] } else { 0.0 };
                if i == n {
                    m += p.lmrp_mass;
                }
                w2max = w2max.max(k / m);
            }
            SAFETY * 2.0 / w2max.sqrt()
        };
        // (min: where the axial bound is the smaller one, as in the reference case, it is used
        // bit for bit)
        let dt_auto = dt_bound(false).min(dt_across);
        let dt_contact_auto = dt_bound(true).min(dt_auto);
        // The internal steps in use (see `dt_internal`, `dt_internal_contact`) must be finite and
        // not below DT_INTERNAL_MIN (DT_CONTACT_MIN near contact), so that a 1 ms communication
        // step stays within the work budget; a stiffer or lighter combination than the parameter
        // ranges allow one by one is refused here rather than at the first step.
        let dt_free = if p.dt_internal > 0.0 { p.dt_internal } else { dt_auto };
        let steps = [(dt_free, DT_INTERNAL_MIN, "away from end-stop contact"), (dt_free * (dt_contact_auto / dt_auto), DT_CONTACT_MIN, "near end-stop contact")];
        for (dt, dt_min, what) in steps {
            if !(dt.is_finite() && dt >= dt_min) {
                let origin = if p.dt_internal > 0.0 {
                    format!("dt_internal = {:e} s scaled by the end-stop contact bound", p.dt_internal)
                } else {
                    "automatic: the explicit stability bound of the stiffest riser node (axial and bending stiffness of the segments, wire, guide and end-stop springs and dampers over the node masses)".to_string()
                };
                return Err(perr(
                    "dt_internal",
                    format!(
                        "the internal step {what}, {} s ({origin}), is below the smallest allowed {dt_min:e} s: \
                         the riser is too stiff, too light or too finely divided for explicit integration",
                        num(dt)
                    ),
                ));
            }
        }

        let s = State {
            t: t_start,
            pos: pos.clone(),
            vel: vec![[0.0; 2]; n + 1],
            acc: vec![[0.0; 2]; n + 1],
            q: [0.0; 3],
            qd: [0.0; 3],
            qdd: [0.0; 3],
            payout: 0.0,
            latched: true,
            mud: [p.mud_level, 0.0],
            heave_prev: None,
            contacts: ContactCounter::default(),
            bop: crate::bop::Impacts::default(),
            mooring_work: 0.0,
            f_moor: [fx_m, fz_m, my_m],
            dist: d0,
            wire_force_used: p.tension_start,
            fluid: FluidGrid::default(),
            moor: MooringLin::default(),
            out: Outputs::default(),
        };
        let mut m = RiserPlatform {
            line,
            spar,
            mooring,
            waves,
            current,
            ramp,
            fluid_active,
            t_start,
            l_w0,
            d_stop,
            bop_damping,
            axial_omega,
            chord_damping,
            dt_auto,
            dt_contact_auto,
            lmrp_m_total,
            hull_mass,
            stack_mass,
            stack_submerged_weight,
            s,
            // the static state: wire force = tension_start (used in Force coupling)
            inputs: Inputs { wire_force: p.tension_start, ..Inputs::default() },
            payout_base: 0.0,
            t_comm: t_start,
            backup: State::default(),
            sc: RiserScratch::default(),
            f: Vec::new(),
            vpred: Vec::new(),
            fl_nodes: Vec::new(),
            fl_strips: Vec::new(),
            mud_dw: Vec::new(),
            mud_dm: Vec::new(),
            column,
            p,
        };
        m.ensure_buffers();
        m.s.fluid.nodes = [vec![FluidPoint::default(); n + 1], vec![FluidPoint::default(); n + 1]];
        let ns = m.spar.strip_z.len();
        m.s.fluid.strips = [vec![FluidPoint::default(); ns], vec![FluidPoint::default(); ns]];
        m.vpred.clone_from(&m.s.vel);
        m.eval(t_start).map_err(|e| perr("mooring", e.to_string()))?;
        m.s.out.wave_elevation = 0.0;
        Ok(m)
    }

    /// (Re)create the scratch buffers (after deserialisation they are empty).
    fn ensure_buffers(&mut self) {
        let n = self.line.n;
        if self.f.len() != n + 1 || self.mud_dw.len() != n + 1 {
            self.mud_dw = vec![0.0; n + 1];
            self.mud_dm = vec![0.0; n + 1];
            self.sc = self.line.scratch();
            self.f = vec![[0.0; 2]; n + 1];
            self.vpred = vec![[0.0; 2]; n + 1];
            self.fl_nodes = vec![FluidPoint::default(); n + 1];
            self.fl_strips = vec![FluidPoint::default(); self.spar.strip_z.len()];
        }
    }

    pub fn params(&self) -> &Params {
        &self.p
    }
    /// The start time the statics were solved at.
    pub fn start_time(&self) -> f64 {
        self.t_start
    }
    pub fn hull_mass(&self) -> f64 {
        self.hull_mass
    }
    /// Riser steel + LMRP mass in air [kg].
    pub fn stack_mass(&self) -> f64 {
        self.stack_mass
    }
    /// Period of the first axial mode of the hung-off stack [s] (the mode `riser_axial_damping`
    /// refers to).
    pub fn axial_period(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.axial_omega
    }
    /// Weight in water of riser (submerged part buoyant, internal water free-flooding) + LMRP [N].
    pub fn stack_submerged_weight(&self) -> f64 {
        self.stack_submerged_weight
    }
    /// Maximum internal step [s] away from end-stop contact (parameter or automatic).
    pub fn dt_internal(&self) -> f64 {
        if self.p.dt_internal > 0.0 {
            self.p.dt_internal
        } else {
            self.dt_auto
        }
    }
    /// Maximum internal step [s] in communication steps that may see end-stop contact: the
    /// automatic contact bound, scaled with `dt_internal` when that is given.
    pub fn dt_internal_contact(&self) -> f64 {
        self.dt_internal() * (self.dt_contact_auto / self.dt_auto)
    }
    pub fn set_inputs(&mut self, i: Inputs) {
        self.inputs = i;
    }
    pub fn inputs(&self) -> Inputs {
        self.inputs
    }
    pub fn time(&self) -> f64 {
        self.s.t
    }
    /// Linearised heave stiffness of the hull ρ·g·A_wp, total heave mass and pitch restoring
    /// C55 (diagnostics for the report).
    pub fn spar(&self) -> &Spar {
        &self.spar
    }

    /// Fluid point at (x, z, t): waves × ramp + current × ramp (and the ramp-rate terms).
    fn fluid_at(&self, x: f64, z: f64, t: f64) -> (FluidPoint, f64) {
        let r = self.ramp.factor(t);
        let rd = self.ramp.derivative(t);
        let k = self.waves.kinematics(x, z, t, self.p.rho);
        let uc = if z <= 0.0 { self.current.velocity(z) } else { self.current.velocity(0.0) };
        let u = k.u + uc;
        (
            FluidPoint { u: r * u, w: r * k.w, du: r * k.du_dt + rd * u, dw: r * k.dw_dt + rd * k.w },
            r * k.p_dyn,
        )
    }

    fn sample_slot(&mut self, slot: usize, t: f64) {
        let n = self.line.n;
        for i in 0..=n {
            let (fp, _) = self.fluid_at(self.s.pos[i][0], self.s.pos[i][1], t);
            self.s.fluid.nodes[slot][i] = fp;
        }
        let x = self.s.q[0];
        for k in 0..self.spar.strip_z.len() {
            let (fp, _) = self.fluid_at(x, self.spar.strip_z[k], t);
            self.s.fluid.strips[slot][k] = fp;
        }
        let (fk, pk) = self.fluid_at(x, self.spar.keel_z(), t);
        self.s.fluid.keel[slot] = fk;
        self.s.fluid.p_keel[slot] = pk;
    }

    fn grid_index(&self, tau: f64) -> i64 {
        (((tau - self.t_start) / self.p.fluid_dt) + 1e-9).floor() as i64
    }

    fn mooring_index(&self, tau: f64) -> i64 {
        (((tau - self.t_start) / self.p.mooring_dt) + 1e-9).floor() as i64
    }

    /// Update the fluid samples for time tau and interpolate into the work buffers.
    fn update_fluid(&mut self, tau: f64) -> (FluidPoint, f64) {
        let k = self.grid_index(tau);
        if self.s.fluid.k != Some(k) {
            let t0 = self.t_start + k as f64 * self.p.fluid_dt;
            let t1 = t0 + self.p.fluid_dt;
            if self.s.fluid.k == Some(k - 1) {
                self.s.fluid.nodes.swap(0, 1);
                self.s.fluid.strips.swap(0, 1);
                self.s.fluid.keel.swap(0, 1);
                self.s.fluid.p_keel.swap(0, 1);
            } else {
                self.sample_slot(0, t0);
            }
            self.sample_slot(1, t1);
            self.s.fluid.k = Some(k);
        }
        let t0 = self.t_start + k as f64 * self.p.fluid_dt;
        let s = ((tau - t0) / self.p.fluid_dt).clamp(0.0, 1.0);
        let fg = &self.s.fluid;
        for i in 0..self.fl_nodes.len() {
            self.fl_nodes[i] = FluidPoint::lerp(&fg.nodes[0][i], &fg.nodes[1][i], s);
        }
        for i in 0..self.fl_strips.len() {
            self.fl_strips[i] = FluidPoint::lerp(&fg.strips[0][i], &fg.strips[1][i], s);
        }
        (FluidPoint::lerp(&fg.keel[0], &fg.keel[1], s), fg.p_keel[0] + s * (fg.p_keel[1] - fg.p_keel[0]))
    }

    /// Re-solve the mooring and its stiffness when tau enters a new grid interval.
    fn update_mooring(&mut self, tau: f64) -> Result<(), StepError> {
        let k = self.mooring_index(tau);
        if self.s.moor.k == Some(k) {
            return Ok(());
        }
        let q = self.s.q;
        if !(q.iter().all(|v| v.is_finite()) && q[1].abs() < self.p.depth && q[2].abs() < 1.0) {
            return Err(StepError::Diverged { t: tau, what: format!("platform at x = {} m, z = {} m, pitch = {} rad", q[0], q[1], q[2]) });
        }
        let merr = |e: crate::mooring::MooringError| StepError::Mooring { t: tau, message: e.to_string() };
        // central-difference stiffness K = −∂F/∂q (ends with a solve at q), then the force at q
        let kmat = self.mooring.stiffness(q[0], q[1], q[2]).map_err(merr)?;
        let f0 = self.mooring.forces(q[0], q[1], q[2]).map_err(merr)?;
        let f0 = [f0.0, f0.1, f0.2];
        let mut jac = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                jac[i][j] = -kmat[i][j];
            }
        }
        self.s.moor = MooringLin { k: Some(k), q0: q, f0, jac };
        Ok(())
    }

    fn payout_at(&self, tau: f64) -> f64 {
        self.payout_base + self.inputs.payout_rate * (tau - self.t_comm)
    }

    /// One force evaluation at time tau on (pos, vpred, q, qd_pred = vpred-consistent): fills the
    /// accelerations, the stored outputs and counts end-stop contacts.
    /// `hdt` is half the internal step (0 = explicit evaluation): the end-stop damper then uses
    /// the ring velocity at the end of the step (linearly implicit), which removes its stiff
    /// damping from the stability bound.
    fn eval_with(&mut self, tau: f64, qd: [f64; 3], hdt: f64) -> Result<(), StepError> {
        let n = self.line.n;
        let a_old0 = self.s.acc[0];
        let (keel, p_keel) = if self.fluid_active { self.update_fluid(tau) } else { (FluidPoint::default(), 0.0) };
        self.update_mooring(tau)?;
        let p = &self.p;
        let fluid = if self.fluid_active { Some(&self.fl_nodes[..]) } else { None };
        self.line.forces(&self.s.pos, &self.vpred, fluid, &mut self.sc, &mut self.f);
        let q = self.s.q;
        let (sn, cs) = q[2].sin_cos();
        let a = [sn, cs]; // platform axis (up)
        let nrm = [cs, -sn]; // normal, = ∂a/∂θ
        // flex joints
        let g_ufj = self.line.add_flex_joint(&mut self.sc, 0, p.ufj_stiffness, a);
        let mut my_plat = dot(g_ufj, nrm);
        if self.s.latched {
            self.line.add_flex_joint(&mut self.sc, n - 1, p.lfj_stiffness, [0.0, 1.0]);
        }
        self.line.scatter(&self.sc, &mut self.f);
        if self.column.is_some() {
            contents(&self.line, &self.s.pos, self.s.mud[0], p.mud_density, p.rho, p.g, &mut self.mud_dw, &mut self.mud_dm);
            for i in 0..=n {
                self.f[i][1] -= self.mud_dw[i];
            }
        }

        // the chord dashpot between ring and LMRP (structural damping of the first axial mode)
        if self.chord_damping > 0.0 {
            let (pa, pb) = (self.s.pos[0], self.s.pos[n]);
            let ch = [pb[0] - pa[0], pb[1] - pa[1]];
            let len = (ch[0] * ch[0] + ch[1] * ch[1]).sqrt();
            let u = [ch[0] / len, ch[1] / len];
            let rate = dot([self.vpred[n][0] - self.vpred[0][0], self.vpred[n][1] - self.vpred[0][1]], u);
            let fc = self.chord_damping * rate;
            self.f[0][0] += fc * u[0];
            self.f[0][1] += fc * u[1];
            self.f[n][0] -= fc * u[0];
            self.f[n][1] -= fc * u[1];
        }

        // wire and end stop between the attachment and the ring (node 0)
        let r_ref = [q[0], q[1]];
        let v_ref = [qd[0], qd[1]];
        let r_att = [r_ref[0] + p.z_attachment * a[0], r_ref[1] + p.z_attachment * a[1]];
        let v_att = [v_ref[0] + p.z_attachment * qd[2] * nrm[0], v_ref[1] + p.z_attachment * qd[2] * nrm[1]];
        let p0 = self.s.pos[0];
        let v0 = self.vpred[0];
        let dv = [r_att[0] - p0[0], r_att[1] - p0[1]];
        let d = (dv[0] * dv[0] + dv[1] * dv[1]).sqrt();
        let u = [dv[0] / d, dv[1] / d];
        let vrel = [v_att[0] - v0[0], v_att[1] - v0[1]];
        let d_dot = dot(vrel, u);
        let payout = self.payout_at(tau);
        let l_w = self.l_w0 + payout;
        let t_w = match p.coupling {
            CouplingMode::PayoutRate => wire_tension(p.wire_ea, p.wire_damping, d, d_dot, l_w, self.inputs.payout_rate),
            CouplingMode::Force => self.inputs.wire_force.max(0.0),
        };
        self.s.wire_force_used = self.inputs.wire_force;
        // The cap-end limit, one physical stop seen from both sides: the ring meets the closed
        // cylinder (d below d_stop, only with a slack rod), or the piston sits on its cap-end stop
        // (the stroke y = y0 + payout at or below 0: the tensioner's stop carries the load). One
        // contact episode lasts until both are more than CONTACT_RELEASE_GAP open.
        let mut f_es = endstop_force(p.endstop_k, p.endstop_d, self.d_stop, d, d_dot);
        let stroke = p.y0 + payout;
        let gap = (d - self.d_stop).min(stroke);
        self.s.contacts.update_with_release(f_es > 0.0 || stroke <= 0.0, gap, crate::winch::CONTACT_RELEASE_GAP);
        let net = t_w - f_es; // along u on the ring, −u on the platform at the attachment
        self.f[0][0] += net * u[0];
        self.f[0][1] += net * u[1];
        let f_att = [-net * u[0], -net * u[1]];
        let r_a = [p.z_attachment * a[0], p.z_attachment * a[1]];
        let mut f_plat = [f_att[0], f_att[1], 0.0];
        my_plat += r_a[1] * f_att[0] - r_a[0] * f_att[1];
        // lateral guide of the ring on the platform axis
        let rel = [p0[0] - r_ref[0], p0[1] - r_ref[1]];
        let s_ax = dot(rel, a);
        let e = dot(rel, nrm);
        let e_dot = dot([v0[0] - v_ref[0], v0[1] - v_ref[1]], nrm) - s_ax * qd[2];
        let fg = p.guide_stiffness * e + p.guide_damping * e_dot;
        self.f[0][0] -= fg * nrm[0];
        self.f[0][1] -= fg * nrm[1];
        f_plat[0] += fg * nrm[0];
        f_plat[1] += fg * nrm[1];
        my_plat += s_ax * fg;

        // bottom node: latched or LMRP free
        let connector;
        let mut f_bop = 0.0;
        if self.s.latched {
            connector = self.f[n][1] + (p.rho * p.lmrp_volume - p.lmrp_mass) * p.g;
        } else {
            connector = 0.0;
            // LMRP–BOP contact: the clearance is the bottom node's height above its latched height
            let clearance = self.s.pos[n][1] - p.z_lfj;
            let vz = self.vpred[n][1];
            f_bop = crate::bop::contact_force(p.bop_stiffness, self.bop_damping, clearance, vz);
            self.s.bop.update(f_bop > 0.0, clearance, vz, crate::winch::CONTACT_RELEASE_GAP);
            self.f[n][1] += f_bop;
            let fl = if self.fluid_active { self.fl_nodes[n] } else { FluidPoint::default() };
            let vb = self.vpred[n];
            let (ur, wr) = (fl.u - vb[0], fl.w - vb[1]);
            let c_fk = (1.0 + p.lmrp_ca) * p.rho * p.lmrp_volume;
            self.f[n][0] += c_fk * fl.du + 0.5 * p.rho * p.lmrp_cda_lateral * ur.abs() * ur;
            self.f[n][1] += (p.rho * p.lmrp_volume - p.lmrp_mass) * p.g + c_fk * fl.dw + 0.5 * p.rho * p.lmrp_cda_vertical * wr.abs() * wr;
        }
        let with_mud = self.column.is_some();
        for i in 0..=n {
            let m_x = if i == n { self.lmrp_m_total } else { 0.0 } + if with_mud { self.mud_dm[i] } else { 0.0 };
            self.s.acc[i] = self.line.accel(i, self.f[i], self.sc.tau[i], m_x);
        }
        if self.s.latched {
            self.s.acc[n] = [0.0, 0.0];
        }
        // linearly implicit end-stop damper on the ring: with a0 the ring acceleration,
        // F_es = F_es,pred + c·hdt·(a0_new − a0_old)·u and a0_new = a0_pred − ΔF·A·u
        if f_es > 0.0 && hdt > 0.0 && p.endstop_d > 0.0 {
            let au = self.line.accel(0, u, self.sc.tau[0], 0.0);
            let beta = dot(u, au);
            let ch = p.endstop_d * hdt;
            let a_pred_u = dot(self.s.acc[0], u);
            let a_old_u = dot(a_old0, u);
            let a_new_u = (a_pred_u + beta * ch * a_old_u) / (1.0 + beta * ch);
            let df = (ch * (a_new_u - a_old_u)).max(-f_es);
            f_es += df;
            self.s.acc[0][0] -= df * au[0];
            self.s.acc[0][1] -= df * au[1];
            f_plat[0] += df * u[0];
            f_plat[1] += df * u[1];
            my_plat += r_a[1] * df * u[0] - r_a[0] * df * u[1];
        }

        // platform
        let strips = if self.fluid_active { Some(&self.fl_strips[..]) } else { None };
        let fh = self.spar.forces(q, qd, strips, keel, p_keel);
        let fm = self.s.moor.force(&q);
        self.s.f_moor = fm;
        let ftot = [fh[0] + fm[0] + f_plat[0], fh[1] + fm[1] + f_plat[1], fh[2] + fm[2] + f_plat[2] + my_plat];
        self.s.qdd = self.spar.accel(ftot);

        // outputs depending on forces
        let qdd = self.s.qdd;
        let a_att = [
            qdd[0] + p.z_attachment * (qdd[2] * nrm[0] - qd[2] * qd[2] * a[0]),
            qdd[1] + p.z_attachment * (qdd[2] * nrm[1] - qd[2] * qd[2] * a[1]),
        ];
        let a0 = self.s.acc[0];
        let arel = [a_att[0] - a0[0], a_att[1] - a0[1]];
        let vr2 = dot(vrel, vrel);
        let o = &mut self.s.out;
        o.winch_tension = t_w;
        o.winch_velocity = d_dot;
        o.winch_accel = dot(arel, u) + (vr2 - d_dot * d_dot) / d;
        o.platform_accel_z = a_att[1];
        o.riser_top_tension = self.sc.tension[0];
        o.endstop_force = f_es;
        o.connector_force = connector;
        o.bop_contact_force = f_bop;
        o.winch_payout = payout;
        self.s.dist = d;
        Ok(())
    }

    fn eval(&mut self, tau: f64) -> Result<(), StepError> {
        let qd = self.s.qd;
        self.eval_with(tau, qd, 0.0)
    }

    fn check_finite(&self) -> Result<(), String> {
        let big = 1e5;
        for (i, (p, v)) in self.s.pos.iter().zip(self.s.vel.iter()).enumerate() {
            if !(p[0].abs() < big && p[1].abs() < big && v[0].abs() < big && v[1].abs() < big) {
                return Err(format!("riser node {i} at ({}, {}) m moving at ({}, {}) m/s", p[0], p[1], v[0], v[1]));
            }
        }
        for j in 0..3 {
            if !(self.s.q[j].abs() < big && self.s.qd[j].abs() < big) {
                return Err(format!("platform coordinate {j} = {} with rate {}", self.s.q[j], self.s.qd[j]));
            }
        }
        if !self.s.out.winch_tension.is_finite() {
            return Err("wire tension".into());
        }
        Ok(())
    }

    /// Re-validates a model restored from bytes (an FMU state from fmi2DeSerializeFMUstate, which
    /// may have been corrupted on the way): the parameters within their bounds; everything derived
    /// from them (riser line, hull, mooring layout, waves, current, internal steps, masses) bit for
    /// bit what [`RiserPlatform::new`] builds from them; the dynamic state sized for the line, the
    /// hull strips and the mooring lines, finite, and within the bounds `step` enforces after every
    /// step. Costs one [`RiserPlatform::new`] (≈ 40 µs for the reference case).
    pub fn check_restored(&self) -> Result<(), RestoreError> {
        let mut fresh = RiserPlatform::new(self.p.clone(), self.t_start).map_err(RestoreError::Param)?;
        self.check_state().map_err(RestoreError::State)?;
        // the derived quantities: the fresh model with this one's dynamic state must serialise to
        // the very same bytes
        fresh.s = self.s.clone();
        fresh.inputs = self.inputs;
        fresh.payout_base = self.payout_base;
        fresh.t_comm = self.t_comm;
        if !fresh.mooring.copy_solver_state_from(&self.mooring) {
            return Err(RestoreError::State("the number of mooring lines differs from mooring.n_lines".into()));
        }
        if ser(&fresh) != ser(self) {
            let parts = [
                ("riser line", ser(&fresh.line), ser(&self.line)),
                ("hull", ser(&fresh.spar), ser(&self.spar)),
                ("mooring", ser(&fresh.mooring), ser(&self.mooring)),
                ("waves", ser(&fresh.waves), ser(&self.waves)),
                ("current", ser(&fresh.current), ser(&self.current)),
                ("ramp", ser(&fresh.ramp), ser(&self.ramp)),
            ];
            let what = parts.iter().find(|(_, a, b)| a != b).map_or("internal step, mass or wire length", |p| p.0);
            return Err(RestoreError::State(format!("the restored state does not match its parameters: the {what} differs from what they give")));
        }
        Ok(())
    }

    /// The dynamic state of a restored model: sizes, finiteness, and the bounds of `check_finite`.
    fn check_state(&self) -> Result<(), String> {
        let n = self.line.n;
        let ns = self.spar.strip_z.len();
        let s = &self.s;
        if n != self.p.n_segments || ns != self.p.spar_strips {
            return Err(format!("{n} riser segments and {ns} hull strips for n_segments = {}, spar_strips = {}", self.p.n_segments, self.p.spar_strips));
        }
        let sizes = [
            ("node positions", s.pos.len(), n + 1),
            ("node velocities", s.vel.len(), n + 1),
            ("node accelerations", s.acc.len(), n + 1),
            ("fluid samples at the nodes", s.fluid.nodes[0].len(), n + 1),
            ("fluid samples at the nodes", s.fluid.nodes[1].len(), n + 1),
            ("fluid samples on the hull", s.fluid.strips[0].len(), ns),
            ("fluid samples on the hull", s.fluid.strips[1].len(), ns),
        ];
        for (what, len, want) in sizes {
            if len != want {
                return Err(format!("{len} {what}, expected {want}"));
            }
        }
        let o = &s.out;
        let fp = |f: &FluidPoint| [f.u, f.w, f.du, f.dw];
        let scalars = [
            ("time", s.t),
            ("payout", s.payout),
            ("mooring work", s.mooring_work),
            ("attachment–ring distance", s.dist),
            ("wire force used", s.wire_force_used),
            ("payout base", self.payout_base),
            ("communication time", self.t_comm),
            ("payout rate input", self.inputs.payout_rate),
            ("payout input", self.inputs.payout),
            ("wire force input", self.inputs.wire_force),
            ("keel pressure sample", s.fluid.p_keel[0]),
            ("keel pressure sample", s.fluid.p_keel[1]),
        ];
        for (what, v) in scalars {
            if !v.is_finite() {
                return Err(format!("{what} = {v}"));
            }
        }
        let groups: [(&str, Vec<f64>); 5] = [
            ("node positions, velocities, accelerations", s.pos.iter().chain(&s.vel).chain(&s.acc).flatten().copied().collect()),
            ("platform coordinates, rates, accelerations", s.q.iter().chain(&s.qd).chain(&s.qdd).chain(&s.f_moor).copied().collect()),
            ("fluid samples", s.fluid.nodes.iter().chain(&s.fluid.strips).flatten().chain(&s.fluid.keel).flat_map(fp).collect()),
            ("mooring linearisation", s.moor.q0.iter().chain(&s.moor.f0).chain(s.moor.jac.iter().flatten()).copied().collect()),
            ("outputs", o.reals().to_vec()),
        ];
        for (what, vals) in &groups {
            if let Some(v) = vals.iter().find(|v| !v.is_finite()) {
                return Err(format!("{what}: {v}"));
            }
        }
        if s.contacts.count < 0 || o.endstop_contacts < 0 {
            return Err(format!("negative end-stop contact count {}", s.contacts.count.min(o.endstop_contacts)));
        }
        self.mooring.check_solver_state()?;
        self.check_finite()
    }

    /// Advance from the communication point t (trusted as the current time) to t + h.
    /// A non-finite input or step size, or a blown-up state, returns Err with the state unchanged.
    pub fn step(&mut self, t: f64, h: f64) -> Result<(), StepError> {
        if !(t.is_finite() && h.is_finite() && h > 0.0) {
            return Err(StepError::InvalidStep { t, h });
        }
        for (name, v) in [("payout_rate", self.inputs.payout_rate), ("payout", self.inputs.payout), ("wire_force", self.inputs.wire_force)] {
            if !v.is_finite() {
                return Err(StepError::NonFiniteInput { name: name.into(), value: v });
            }
        }
        self.ensure_buffers();
        self.backup.copy_from(&self.s);
        let (pb, tc) = (self.payout_base, self.t_comm);
        let r = self.step_inner(t, h);
        let r = r.and_then(|_| self.check_finite().map_err(|what| StepError::Diverged { t: t + h, what }));
        if r.is_err() {
            std::mem::swap(&mut self.s, &mut self.backup);
            self.payout_base = pb;
            self.t_comm = tc;
        }
        r
    }

    /// Estimated work of a communication step of length `h` split into `n_sub` internal steps, in
    /// point updates (the unit of [`STEP_WORK_BUDGET`]): every internal step evaluates the forces
    /// on all nodes, hull strips and the keel; a fluid sample (≤ 2 per internal step, or one per
    /// `fluid_dt` when that is longer) evaluates every wave component at each of those points; a
    /// mooring update (≤ 1 per internal step or per `mooring_dt`) solves every line a few times.
    pub fn step_work(&self, h: f64, n_sub: f64) -> f64 {
        let points = (self.line.n + 1 + self.spar.strip_z.len() + 1) as f64;
        let mut work = n_sub * points;
        if self.fluid_active {
            let samples = (2.0 * (n_sub + 1.0)).min(h / self.p.fluid_dt + 3.0);
            work += samples * points * self.waves.components.len().max(1) as f64;
        }
        let updates = (n_sub + 1.0).min(h / self.p.mooring_dt + 2.0);
        work + updates * MOORING_UPDATE_WORK_PER_LINE * self.p.mooring.n_lines as f64
    }

    fn step_inner(&mut self, t: f64, h: f64) -> Result<(), StepError> {
        // the end-stop contact is stiffer: use its step when the ring may reach the stop within
        // this communication step (twice the distance covered at the present rate and
        // acceleration, plus 1 mm)
        let gap = self.s.dist - self.d_stop;
        let reach = 2.0 * (self.s.out.winch_velocity.abs() * h + 0.5 * self.s.out.winch_accel.abs() * h * h) + 1e-3;
        let near = self.s.contacts.in_contact || gap < reach;
        let dt_max = if near { self.dt_internal_contact() } else { self.dt_internal() };
        // The sub-step budget: the number of internal steps is known here, so a step that would
        // take too long is refused before any work (in f64: h/dt may exceed usize or be +inf).
        let n_sub_f = ((h / dt_max) - 1e-9).ceil().max(1.0);
        let work = self.step_work(h, n_sub_f);
        if !(work <= STEP_WORK_BUDGET) {
            return Err(StepError::StepBudget {
                t,
                h,
                n_sub: n_sub_f,
                dt: h / n_sub_f,
                dt_internal: self.p.dt_internal,
                work,
                budget: STEP_WORK_BUDGET,
            });
        }
        let n_sub = n_sub_f as usize;
        let dt = h / n_sub as f64;
        let n = self.line.n;
        self.s.t = t;
        self.t_comm = t;
        self.payout_base = match self.p.payout_mode {
            PayoutMode::Rate => self.s.payout,
            PayoutMode::DriftFree => self.inputs.payout,
        };
        // an input that jumps at the communication point (the drift-free payout, the wire force
        // in Force coupling) invalidates the stored accelerations: refresh them
        let jump = match self.p.coupling {
            CouplingMode::PayoutRate => (self.payout_base - self.s.payout).abs() > 1e-12,
            CouplingMode::Force => self.inputs.wire_force != self.s.wire_force_used,
        };
        if jump {
            self.vpred.clone_from(&self.s.vel);
            self.eval(t)?;
        }
        for k in 0..n_sub {
            let tau0 = t + k as f64 * dt;
            let tau1 = if k + 1 == n_sub { t + h } else { t + (k + 1) as f64 * dt };
            let timed = self.s.latched && tau0 + 1e-9 >= self.p.t_disconnect && {
                let now = [self.s.qd[1], self.s.qdd[1]];
                match self.p.release_phase {
                    ReleasePhase::AtTime => true,
                    phase => {
                        let hit = self.s.heave_prev.is_some_and(|prev| phase.reached(prev, now));
                        self.s.heave_prev = Some(now);
                        hit
                    }
                }
            };
            if self.s.latched && (self.inputs.disconnect || timed) {
                self.s.latched = false;
                self.vpred.clone_from(&self.s.vel);
                self.eval(tau0)?;
            }
            let hdt = 0.5 * dt;
            for i in 0..=n {
                let a = self.s.acc[i];
                let v = &mut self.s.vel[i];
                v[0] += hdt * a[0];
                v[1] += hdt * a[1];
                let pp = &mut self.s.pos[i];
                pp[0] += dt * v[0];
                pp[1] += dt * v[1];
                self.vpred[i] = [v[0] + hdt * a[0], v[1] + hdt * a[1]];
            }
            let q_old = self.s.q;
            let f_old = self.s.f_moor;
            let mut qd_pred = [0.0; 3];
            for j in 0..3 {
                self.s.qd[j] += hdt * self.s.qdd[j];
                self.s.q[j] += dt * self.s.qd[j];
                qd_pred[j] = self.s.qd[j] + hdt * self.s.qdd[j];
            }
            self.eval_with(tau1, qd_pred, hdt)?;
            for j in 0..3 {
                self.s.mooring_work += 0.5 * (f_old[j] + self.s.f_moor[j]) * (self.s.q[j] - q_old[j]);
                self.s.qd[j] += hdt * self.s.qdd[j];
            }
            for i in 0..=n {
                let a = self.s.acc[i];
                let v = &mut self.s.vel[i];
                v[0] += hdt * a[0];
                v[1] += hdt * a[1];
            }
            if self.s.latched {
                self.s.vel[n] = [0.0, 0.0];
            } else if let Some(col) = self.column {
                // the mud column drains through the open bottom (semi-implicit Euler; its time
                // scales are seconds, the internal step a fraction of a millisecond)
                let z_open = self.s.pos[n][1];
                let h_max = (self.s.pos[0][1] - z_open).max(1e-3);
                let h = (self.s.mud[0] - z_open).clamp(1e-3, h_max);
                let mut hd = self.s.mud[1] + dt * col.accel(h, self.s.mud[1], -z_open, self.s.acc[n][1]);
                let mut h_new = h + dt * hd;
                if h_new <= 1e-3 || h_new >= h_max {
                    h_new = h_new.clamp(1e-3, h_max);
                    hd = 0.0;
                }
                self.s.mud = [z_open + h_new, hd];
            }
        }
        self.s.payout = self.payout_base + self.inputs.payout_rate * h;
        self.s.t = t + h;
        let x = self.s.q[0];
        self.s.out.wave_elevation = self.ramp.factor(t + h) * self.waves.elevation(x, t + h);
        Ok(())
    }

    pub fn outputs(&self) -> Outputs {
        let mut o = self.s.out;
        let n = self.line.n;
        o.platform_surge = self.s.q[0];
        o.platform_heave = self.s.q[1];
        o.platform_pitch = self.s.q[2];
        o.lmrp_x = self.s.pos[n][0];
        o.lmrp_z = self.s.pos[n][1];
        o.lmrp_vz = self.s.vel[n][1];
        o.lmrp_clearance = self.s.pos[n][1] - self.p.z_lfj;
        o.endstop_contacts = self.s.contacts.count;
        o.bop_impacts = self.s.bop.count();
        o.bop_impact_speed_max = self.s.bop.speed_max;
        o.bop_impact_speed_last = self.s.bop.speed_last;
        o.mud_level = self.s.mud[0];
        if self.column.is_some() && !self.s.latched {
            let a_i = self.p.riser_props().area_inner();
            let h0 = self.p.mud_level - self.p.z_lfj;
            o.mud_drained = a_i * (h0 - (self.s.mud[0] - self.s.pos[n][1]));
            o.mud_flow = -a_i * self.s.mud[1];
        }
        o.disconnected = !self.s.latched;
        // angles: top segment (pointing up) against the platform axis; bottom segment against vertical
        let (p0, p1) = (self.s.pos[0], self.s.pos[1]);
        let up = [p0[0] - p1[0], p0[1] - p1[1]];
        let th = self.s.q[2];
        let ax = [th.sin(), th.cos()];
        o.ufj_angle = (ax[1] * up[0] - ax[0] * up[1]).atan2(dot(ax, up));
        let (pb1, pb) = (self.s.pos[n - 1], self.s.pos[n]);
        o.lfj_angle = (pb1[0] - pb[0]).atan2(pb1[1] - pb[1]);
        o
    }

    /// Mechanical energy [J]: kinetic (riser with added mass, LMRP, platform with added mass) +
    /// potentials (riser axial/bending/weight/hydrostatics, flex joints, wire, end stop, guide,
    /// LMRP weight and buoyancy, platform hydrostatics) − work done by the mooring since the start.
    pub fn energy(&self) -> f64 {
        let p = &self.p;
        let n = self.line.n;
        let mut sc = self.line.scratch();
        let mut f = vec![[0.0; 2]; n + 1];
        self.line.forces(&self.s.pos, &self.s.vel, None, &mut sc, &mut f);
        let mut e = self.line.potential(&self.s.pos, &sc);
        for i in 0..=n {
            e += self.line.kinetic(i, self.s.vel[i], sc.tau[i], if i == n { self.lmrp_m_total } else { 0.0 });
        }
        e += (p.lmrp_mass - p.rho * p.lmrp_volume) * p.g * self.s.pos[n][1];
        if !self.s.latched {
            e += crate::bop::contact_energy(p.bop_stiffness, self.s.pos[n][1] - p.z_lfj);
        }
        let q = self.s.q;
        let a = [q[2].sin(), q[2].cos()];
        let t0 = sc.t[0];
        e += p.ufj_stiffness * (1.0 + dot(t0, a));
        if self.s.latched {
            e += p.lfj_stiffness * (1.0 + sc.t[n - 1][1]);
        }
        let r_att = [q[0] + p.z_attachment * a[0], q[1] + p.z_attachment * a[1]];
        let p0 = self.s.pos[0];
        let d = ((r_att[0] - p0[0]).powi(2) + (r_att[1] - p0[1]).powi(2)).sqrt();
        if p.coupling == CouplingMode::PayoutRate {
            e += wire_energy(p.wire_ea, d, self.l_w0 + self.s.payout);
        }
        e += endstop_energy(p.endstop_k, self.d_stop, d);
        let rel = [p0[0] - q[0], p0[1] - q[1]];
        let ee = rel[0] * a[1] - rel[1] * a[0];
        e += 0.5 * p.guide_stiffness * ee * ee;
        e += self.spar.kinetic(self.s.qd) + self.spar.potential(q);
        e -= self.s.mooring_work;
        e
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::standin::SpringTensioner;

    fn run(m: &mut RiserPlatform, t0: f64, h: f64, steps: usize, tens: Option<&mut SpringTensioner>, mut obs: impl FnMut(f64, &Outputs)) {
        let mut tens = tens;
        for k in 0..steps {
            let t = t0 + k as f64 * h;
            if let Some(ts) = tens.as_deref_mut() {
                let i = m.inputs();
                m.set_inputs(Inputs { payout_rate: ts.v, payout: ts.payout(), ..i });
            }
            m.step(t, h).unwrap();
            let o = m.outputs();
            if let Some(ts) = tens.as_deref_mut() {
                ts.step(o.winch_tension, h);
            }
            obs(t + h, &o);
        }
    }

    /// Calm water, no current, zero payout, latched: the initial state is the exact static
    /// equilibrium (riser lengths from the tension distribution, wire stretched to carry
    /// tension_start, hull ballasted), so only rounding (~1e-16 relative of ~1e6 N forces)
    /// drives any motion. Over 60 s heave, ring and LMRP must stay within 1 mm and the wire
    /// tension within 0.1 % (docs/model.md §3 "Statics").
    #[test]
    fn calm_static_state_stays_static() {
        let mut p = Params::default();
        p.t_disconnect = f64::INFINITY;
        let t0 = -8.0;
        let mut m = RiserPlatform::new(p.clone(), t0).unwrap();
        let z_ring0 = m.s.pos[0][1];
        let (mut max_heave, mut max_ring, mut max_lmrp, mut max_dt): (f64, f64, f64, f64) = (0.0, 0.0, 0.0, 0.0);
        let mut max_surge: f64 = 0.0;
        run(&mut m, t0, 0.001, 60_000, None, |_, o| {
            max_heave = max_heave.max(o.platform_heave.abs());
            max_surge = max_surge.max(o.platform_surge.abs());
            max_lmrp = max_lmrp.max((o.lmrp_z - p.z_lfj).abs());
            max_dt = max_dt.max((o.winch_tension - p.tension_start).abs() / p.tension_start);
        });
        max_ring = max_ring.max((m.s.pos[0][1] - z_ring0).abs());
        eprintln!("calm static: max |heave| {max_heave:.2e} m, |surge| {max_surge:.2e} m, ring drift {max_ring:.2e} m, LMRP drift {max_lmrp:.2e} m, tension dev {max_dt:.2e}");
        assert!(max_heave < 1e-3 && max_ring < 1e-3 && max_lmrp < 1e-3 && max_dt < 1e-3);
        assert_eq!(m.outputs().endstop_contacts, 0);
    }

    /// Statics consistency: ballast floats the hull with the wire tension and mooring pull-down,
    /// the connector carries T_bottom − LMRP submerged weight, and the stack submerged weight is
    /// the riser's (steel − water on the submerged part, dry above MWL) plus the LMRP's:
    /// w_sub = (ρ_s − ρ)·A_s·g·85 m + ρ_s·A_s·g·5 m + (m_L − ρV_L)·g, to rounding.
    #[test]
    fn statics_closed_form() {
        let p = Params::default();
        let m = RiserPlatform::new(p.clone(), -8.0).unwrap();
        let rp = p.riser_props();
        let a_s = rp.area_steel();
        let sub = 85.0;
        let dry = 5.0;
        let w_riser = (p.riser_density - p.rho) * a_s * p.g * sub + p.riser_density * a_s * p.g * dry;
        let w_lmrp = (p.lmrp_mass - p.rho * p.lmrp_volume) * p.g;
        let w = w_riser + w_lmrp;
        let err = (m.stack_submerged_weight() - w).abs() / w;
        eprintln!("stack submerged weight {:.1} N (closed form {:.1} N), rel err {err:.1e}; overpull {:.3}", m.stack_submerged_weight(), w, p.tension_start / w);
        assert!(err < 1e-9);
        let o = m.outputs();
        let conn = p.tension_start - w;
        assert!((o.connector_force - conn).abs() < 1e-6 * p.tension_start, "connector {} vs {conn}", o.connector_force);
        assert!((o.winch_tension - p.tension_start).abs() < 1e-6 * p.tension_start);
        // the top segment carries the wire tension less the ring node's dry weight (half a segment)
        let t_top = p.tension_start - p.riser_density * a_s * p.g * 1.5;
        assert!((o.riser_top_tension - t_top).abs() < 1e-6 * p.tension_start);
    }

    /// Energy with drag, damping and waves off: the forces are gradients of the potentials in
    /// `energy()` (the mooring through its accumulated work), so velocity Verlet keeps the total
    /// within O((ω dt)²) of the start; the platform/riser modes excited here have ω dt < 0.01,
    /// the anisotropic riser added mass is non-Hamiltonian only to second order in the ~1e-4
    /// rotations, and the mooring's Taylor model (re-expanded every 50 ms, central-difference
    /// stiffness) adds a path-dependence of order |Δq|·|∂K| per update. Tolerance: 1 % of the
    /// injected kinetic energy.
    #[test]
    fn energy_conserved_without_damping() {
        let mut p = Params::default();
        p.t_disconnect = f64::INFINITY;
        p.riser_cd = 0.0;
        p.riser_cd_axial = 0.0;
        p.riser_damping_ratio = 0.0;
        p.riser_axial_damping = 0.0;
        p.lmrp_cda_vertical = 0.0;
        p.lmrp_cda_lateral = 0.0;
        p.spar_cd = 0.0;
        p.spar_cd_end = 0.0;
        p.spar_heave_damping = 0.0;
        p.wire_damping = 0.0;
        p.endstop_d = 0.0;
        p.guide_damping = 0.0;
        let t0 = 0.0;
        let mut m = RiserPlatform::new(p, t0).unwrap();
        let e_static = m.energy();
        m.s.qd = [0.1, 0.005, 0.002];
        m.eval(t0).unwrap();
        let e0 = m.energy();
        let de0 = e0 - e_static;
        let mut max_dev: f64 = 0.0;
        for k in 0..30 {
            run(&mut m, t0 + k as f64, 0.001, 1000, None, |_, _| {});
            max_dev = max_dev.max((m.energy() - e0).abs());
        }
        eprintln!("system energy: injected {de0:.3e} J, max deviation {max_dev:.3e} J ({:.2e})", max_dev / de0);
        assert!(max_dev < 0.01 * de0);
    }

    /// Disconnect in calm water with the payout following a stand-in spring tensioner (1.5 t
    /// piston, 11 kN/m, 10 kN·s/m): the net upward force at release is T0 − W_sub ≈ 85 kN on
    /// ≈ 48 t (stack + internal water + LMRP added mass + piston) → a0 ≈ 1.75 m/s², falling
    /// with the gas spring and the LMRP drag; the 1.5 m stroke closes after t ≈ sqrt(2·1.5/a)
    /// ∈ [1.2, 1.7] s for a ∈ [1, 2] m/s². Checks: `disconnected` turns true at the input, the
    /// first end-stop contact falls in [1.0, 2.5] s after the release, by then the LMRP has risen
    /// by more than 1 m (the stroke less the wire and riser recovery), and the riser top goes into
    /// compression at the hit (the paper's observation).
    #[test]
    fn disconnect_lmrp_rises_and_ring_recoils() {
        let mut p = Params::default();
        p.t_disconnect = f64::INFINITY;
        let t0 = 0.0;
        let mut m = RiserPlatform::new(p.clone(), t0).unwrap();
        let mut tens = SpringTensioner::new(p.tension_start, p.y0);
        let h = 0.001;
        run(&mut m, t0, h, 1000, Some(&mut tens), |_, o| assert!(!o.disconnected));
        let t_rel = 1.0;
        m.set_inputs(Inputs { disconnect: true, ..m.inputs() });
        let mut first_hit: Option<(f64, f64)> = None;
        let mut min_top: f64 = f64::INFINITY;
        run(&mut m, t_rel, h, 4000, Some(&mut tens), |t, o| {
            assert!(o.disconnected);
            if o.endstop_contacts > 0 && first_hit.is_none() {
                first_hit = Some((t, o.lmrp_clearance));
            }
            if first_hit.is_some() && t < first_hit.unwrap().0 + 0.2 {
                min_top = min_top.min(o.riser_top_tension);
            }
        });
        let (t_hit, clearance) = first_hit.expect("the ring reaches the end stop");
        eprintln!("disconnect: first end-stop hit {:.3} s after release, LMRP clearance {clearance:.3} m, min top tension {min_top:.0} N", t_hit - t_rel);
        assert!(t_hit - t_rel > 1.0 && t_hit - t_rel < 2.5);
        assert!(clearance > 1.0);
        assert!(min_top < 0.0);
    }

    /// Run `p` from t0 for `steps` communication steps of 1 ms with the stand-in tensioner, at the
    /// automatic internal step and at half of it; returns both output series.
    fn halving_pair(p: &Params, t0: f64, steps: usize) -> (Vec<Outputs>, Vec<Outputs>, f64) {
        let mut out = Vec::new();
        let mut dt = 0.0;
        for half in [false, true] {
            let mut pp = p.clone();
            let m0 = RiserPlatform::new(pp.clone(), t0).unwrap();
            dt = m0.dt_internal();
            if half {
                pp.dt_internal = 0.5 * dt;
            }
            let mut m = RiserPlatform::new(pp, t0).unwrap();
            let mut tens = SpringTensioner::new(p.tension_start, p.y0);
            let mut s = Vec::new();
            run(&mut m, t0, 0.001, steps, Some(&mut tens), |_, o| s.push(*o));
            out.push(s);
        }
        let b = out.pop().unwrap();
        let a = out.pop().unwrap();
        (a, b, dt)
    }

    /// Worst differences of the reference outputs, each relative to its scale: tension_start for
    /// forces, `amp` for platform and LMRP motions, 0.01 rad for angles.
    fn worst_diff(a: &[Outputs], b: &[Outputs], p: &Params, amp: f64) -> [f64; 7] {
        let mut worst = [0.0f64; 7];
        for (x, y) in a.iter().zip(b.iter()) {
            let d = [
                (x.winch_tension - y.winch_tension).abs() / p.tension_start,
                (x.riser_top_tension - y.riser_top_tension).abs() / p.tension_start,
                (x.platform_heave - y.platform_heave).abs() / amp,
                (x.platform_surge - y.platform_surge).abs() / amp,
                (x.connector_force - y.connector_force).abs() / p.tension_start,
                (x.lmrp_z - y.lmrp_z).abs() / amp,
                (x.ufj_angle - y.ufj_angle).abs() / 0.01,
            ];
            for k in 0..7 {
                worst[k] = worst[k].max(d[k]);
            }
        }
        worst
    }

    /// Internal step halving (docs/model.md §3 "Numerics"), connected in the reference sea (H = 2 m,
    /// T = 10 s) with a 20 s ramp so that no end-stop contact occurs, over [−20, 0] s with a
    /// compensating stand-in tensioner. Velocity Verlet is second order: the difference is ≈ 3/4
    /// of the coarse-step error. All reference outputs must agree within 0.1 % of their scale
    /// (tension_start for forces, the wave amplitude for motions, 0.01 rad for angles).
    #[test]
    fn step_halving_connected_in_waves_below_0p1_percent() {
        let mut p = Params::default();
        p.sea = SeaKind::Regular;
        p.ramp_start = -20.0;
        p.ramp_duration = 20.0;
        let (a, b, dt) = halving_pair(&p, -20.0, 20_000);
        assert_eq!(a.last().unwrap().endstop_contacts, 0);
        let w = worst_diff(&a, &b, &p, 0.5 * p.wave_height);
        eprintln!("step halving (connected, waves; dt {dt:.3e} s): tension {:.1e}, top tension {:.1e}, heave {:.1e}, surge {:.1e}, connector {:.1e}, lmrp {:.1e}, ufj {:.1e}", w[0], w[1], w[2], w[3], w[4], w[5], w[6]);
        assert!(w.iter().all(|x| *x < 1e-3));
    }

    /// Internal step halving through the calm disconnect, up to 20 ms before the first end-stop
    /// hit (the recoil): the same 0.1 % criterion (motions relative to the 1.5 m stroke). At and
    /// after the hit the 1e9 N/m contact resolved on a 1 ms output grid is sensitive to the
    /// step; the first-hit compression peak is only required to agree within 5 % (reported).
    #[test]
    fn step_halving_through_disconnect() {
        let mut p = Params::default();
        p.t_disconnect = 0.0;
        let (a, b, dt) = halving_pair(&p, -1.0, 4000);
        let k_hit = a.iter().position(|o| o.endstop_contacts > 0).expect("recoil reaches the end stop");
        let w = worst_diff(&a[..k_hit - 20], &b[..k_hit - 20], &p, p.y0);
        let peak = |s: &[Outputs]| s[k_hit.saturating_sub(5)..(k_hit + 100).min(s.len())].iter().map(|o| o.riser_top_tension).fold(f64::MAX, f64::min);
        let (pa, pb) = (peak(&a), peak(&b));
        let dpeak = (pa - pb).abs() / pb.abs();
        eprintln!(
            "step halving (disconnect; dt {dt:.3e} s) before the hit: tension {:.1e}, top tension {:.1e}, heave {:.1e}, lmrp {:.1e}; first-hit peak top tension {pa:.0} vs {pb:.0} N ({dpeak:.1e})",
            w[0], w[1], w[2], w[5]
        );
        assert!(w.iter().all(|x| *x < 1e-3));
        assert!(dpeak < 0.05);
    }

    /// NaN inputs and invalid step sizes are rejected with the state unchanged; a blown-up state
    /// (an internal step far above the stability bound) returns Err and restores the step start.
    /// The mud-filled reference case: 1.5 SG mud up to the ring, the static tension raised by the
    /// mud's extra weight so the overpull stays the sea-water case's.
    fn mud_params() -> (Params, f64) {
        let sea = Params::default();
        let w_sea = RiserPlatform::new(sea.clone(), 0.0).unwrap().stack_submerged_weight;
        let mut p = sea.clone();
        p.mud_density = 1.5 * p.rho;
        p.mud_level = p.z_top;
        let w_mud = RiserPlatform::new(p.clone(), 0.0).unwrap().stack_submerged_weight;
        p.tension_start = w_mud + (sea.tension_start - w_sea);
        (p, w_sea)
    }

    /// Latched with a mud column, calm water: the statics include the contents' weight, so the
    /// state stays static (as `calm_static_state_stays_static`: 1 mm, 0.1 %), and the stack's
    /// submerged weight grows by the contents' excess weight in closed form:
    /// g·A_i·(ρ_m·(z_top − z_lfj) − ρ_w·(0 − z_lfj)) (mud from the LFJ to the ring, against sea
    /// water from the LFJ to the MWL), to 1e-9 relative.
    #[test]
    fn mud_filled_static_state_stays_static() {
        let (mut p, w_sea) = mud_params();
        p.t_disconnect = f64::INFINITY;
        let mut m = RiserPlatform::new(p.clone(), 0.0).unwrap();
        let a_i = p.riser_props().area_inner();
        let excess = p.g * a_i * (p.mud_density * (p.z_top - p.z_lfj) - p.rho * (0.0 - p.z_lfj));
        let w_mud = m.stack_submerged_weight;
        assert!(((w_mud - w_sea) / excess - 1.0).abs() < 1e-9, "{} vs {excess}", w_mud - w_sea);
        let o0 = m.outputs();
        let mut worst = [0.0f64; 3];
        run(&mut m, 0.0, 0.001, 20_000, None, |_, o| {
            worst[0] = worst[0].max((o.platform_heave - o0.platform_heave).abs());
            worst[1] = worst[1].max((o.lmrp_z - o0.lmrp_z).abs());
            worst[2] = worst[2].max((o.winch_tension / o0.winch_tension - 1.0).abs());
            assert_eq!(o.mud_level, p.mud_level);
        });
        eprintln!("mud statics: excess weight {excess:.0} N, drift heave {:.2e} m, LMRP {:.2e} m, tension {:.2e}", worst[0], worst[1], worst[2]);
        assert!(worst[0] < 1e-3 && worst[1] < 1e-3 && worst[2] < 1e-3);
    }

    /// After the release (calm water, the stand-in tensioner) the mud drains through the LMRP:
    /// the level falls from the ring towards the balance level z_lfj + (ρ_w/ρ_m)·(−z_lfj) (the
    /// opening moves with the LMRP, which has risen by then; the check uses the opening's height
    /// at the end), the drained volume is A_i times the fall of the column, the flow is outward
    /// at first, and after 80 s, with the column at rest, the hung-off stack weighs what the
    /// sea-water-filled one does (the contents' excess weight is gone at the balance level): the
    /// wire tension's mean over the last 10 s within 1 % of that weight.
    #[test]
    fn mud_drains_to_the_balance_level_and_the_stack_gets_lighter() {
        let (mut p, w_sea) = mud_params();
        p.t_disconnect = 1.0;
        let mut m = RiserPlatform::new(p.clone(), 0.0).unwrap();
        let mut tens = SpringTensioner::new(p.tension_start, p.y0);
        let h = 1e-3;
        let mut first_flow = None;
        let mut tail = Vec::new();
        let mut t = 0.0;
        run(&mut m, t, h, 81_000, Some(&mut tens), |tt, o| {
            if o.disconnected && first_flow.is_none() && o.mud_flow != 0.0 {
                first_flow = Some(o.mud_flow);
            }
            if tt > 71.0 {
                tail.push(o.winch_tension);
            }
            t = tt;
        });
        let o = m.outputs();
        let z_open = o.lmrp_z;
        let eq = z_open + p.rho / p.mud_density * (-z_open);
        let a_i = p.riser_props().area_inner();
        let drained_exact = a_i * ((p.mud_level - p.z_lfj) - (o.mud_level - z_open));
        let mean = tail.iter().sum::<f64>() / tail.len() as f64;
        eprintln!(
            "mud drain: level {:.2} m (balance {eq:.2} m), drained {:.3} m3, first flow {:?} m3/s; hung-off tension {mean:.0} N vs sea-water stack {w_sea:.0} N",
            o.mud_level, o.mud_drained, first_flow
        );
        assert!(first_flow.unwrap() > 0.0);
        assert!((o.mud_level - eq).abs() < 0.5, "level {} vs {eq}", o.mud_level);
        assert!((o.mud_drained - drained_exact).abs() < 1e-9);
        assert!((mean / w_sea - 1.0).abs() < 0.01, "{mean} vs {w_sea}");
    }

    /// The release at a phase of the platform heave (issue 10, item 5): in 2 m, 10 s regular waves,
    /// with the stand-in tensioner (so the platform heaves freely), on the scenarios' axis (ramp [0, 8] s, the
    /// wave phase of waves-2m, disconnect.time = 28 s), each phase releases within one wave period after 28 s, at an
    /// instant where the heave shows that phase: crest and trough at a heave velocity within
    /// 2 % of its amplitude of zero with the heave above / below its mean, mid-rise and mid-fall at
    /// a heave acceleration within 2 % of its amplitude of zero, rising / falling. The amplitudes
    /// and the mean come from the latched run's last period before 28 s. At `AtTime` the release
    /// is at 28 s exactly. Calm water refuses a phase.
    #[test]
    fn release_at_a_phase_of_the_heave() {
        let mut base = Params::default();
        base.sea = SeaKind::Regular;
        base.wave_height = 2.0;
        base.wave_period = 10.0;
        base.wave_phase = 8.0 * std::f64::consts::TAU / 10.0;
        base.t_disconnect = 28.0;
        let t0 = 0.0;
        let h = 1e-3;
        for phase in [ReleasePhase::AtTime, ReleasePhase::Crest, ReleasePhase::Trough, ReleasePhase::MidRise, ReleasePhase::MidFall] {
            let mut p = base.clone();
            p.release_phase = phase;
            let mut tens = SpringTensioner::new(p.tension_start, p.y0);
            let mut m = RiserPlatform::new(p, t0).unwrap();
            let mut last_period: Vec<[f64; 3]> = Vec::new(); // heave, velocity, acceleration
            let mut released: Option<(f64, [f64; 3])> = None;
            let mut t = t0;
            while t < 39.0 && released.is_none() {
                run(&mut m, t, h, 1, Some(&mut tens), |_, _| {});
                t += h;
                let hv = [m.s.q[1], m.s.qd[1], m.s.qdd[1]];
                if t > 18.0 && t <= 28.0 {
                    last_period.push(hv);
                }
                if m.outputs().disconnected {
                    released = Some((t, hv));
                }
            }
            let (t_r, [z, v, a]) = released.expect("released");
            let amp = |i: usize| last_period.iter().map(|x| x[i].abs()).fold(0.0, f64::max);
            let mean = last_period.iter().map(|x| x[0]).sum::<f64>() / last_period.len() as f64;
            eprintln!("{phase:?}: released at {t_r:.3} s, heave {z:.3} m (mean {mean:.3}), v {v:.3} m/s, a {a:.3} m/s2");
            assert!(t_r >= 28.0 && t_r < 38.0 + h, "{phase:?} at {t_r}");
            match phase {
                ReleasePhase::AtTime => assert!((t_r - 28.0).abs() < 1.5 * h),
                ReleasePhase::Crest => assert!(v.abs() < 0.02 * amp(1) && z > mean),
                ReleasePhase::Trough => assert!(v.abs() < 0.02 * amp(1) && z < mean),
                ReleasePhase::MidRise => assert!(a.abs() < 0.02 * amp(2) && v > 0.0),
                ReleasePhase::MidFall => assert!(a.abs() < 0.02 * amp(2) && v < 0.0),
            }
        }
        let mut calm = Params::default();
        calm.release_phase = ReleasePhase::Crest;
        assert_eq!(RiserPlatform::new(calm, 0.0).unwrap_err().field, "release_phase");
    }

    /// The chain mode `axial_mode` finds, against a closed form: with a rigid riser (E = 1e20 Pa:
    /// its axial stiffness, 2e16 N/m, is 1e9 times the wire's) the chain is two masses, the
    /// platform M_p on its water-plane spring k_p and the whole stack m on the wire k_w, and its
    /// second mode solves det(K − ω²M) = 0: ω² is the larger root of
    /// M_p·m·λ² − (M_p·k_w + m·(k_p + k_w))·λ + k_p·k_w = 0. The riser's
    /// compliance shifts it by ~1e-9 relative; the inverse iteration converges to rounding.
    /// Tolerance 1e-6. The stretch φ_LMRP − φ_ring of a rigid riser is zero to the same order.
    #[test]
    fn axial_mode_of_a_rigid_stack_is_the_two_mass_closed_form() {
        let p = Params::default();
        let mut props = p.riser_props();
        props.e = 1e20;
        let n = p.n_segments;
        let pos: Vec<[f64; 2]> = (0..=n).map(|i| [0.0, p.z_top - (p.z_top - p.z_lfj) * i as f64 / n as f64]).collect();
        let line = RiserLine::new(props, &pos);
        let (k_w, m_lmrp, m_p, k_p) = (1.8e7, 22_614.0, 1.2e6, 7.9e5);
        let (omega, _, stretch) = axial_mode(&line, k_w, m_lmrp, m_p, k_p);
        let m = line.m_s.iter().sum::<f64>() + m_lmrp;
        let (a, b, c) = (m_p * m, m_p * k_w + m * (k_p + k_w), k_p * k_w);
        let lambda = (b + (b * b - 4.0 * a * c).sqrt()) / (2.0 * a);
        assert!((omega / lambda.sqrt() - 1.0).abs() < 1e-6, "{omega} vs {}", lambda.sqrt());
        assert!(stretch.abs() < 1e-6, "{stretch}");
    }

    /// Logarithmic decrement of the first axial mode of the hung-off stack (issue 10, "the hung-off
    /// stack rings for minutes"). Calm water, the cylinder at its cap end from the start (y0 = 0,
    /// the closed length the whole attachment–ring distance: the hung-off geometry), released at
    /// t = 0 with the overpull of the static state (374 kN against 289 kN), zero payout (the wire
    /// end fixed, as with the piston on its stop); every other damper of that mode switched off (segment damping, axial and LMRP drag,
    /// wire damping), `riser_axial_damping` = 2 %. The stack's stretch (ring height − LMRP height;
    /// the platform rises slowly after the release and moves both alike) rings at the first mode:
    /// * its period equals the computed mode's (`axial_period`) within 1 %;
    /// * the amplitude, half of each cycle's peak to peak, decays at ζ·ω: ζ from a least-squares fit
    ///   of ln A over 20 cycles equals 2 % within 10 % (the chord dashpot is sized to first order
    ///   in ζ, and the higher axial modes the release also excites perturb the peaks).
    #[test]
    fn first_axial_mode_decays_at_the_specified_damping() {
        let mut p = Params::default();
        p.closed_length += p.y0;
        p.y0 = 0.0;
        p.t_disconnect = 0.0;
        p.riser_damping_ratio = 0.0;
        p.riser_cd_axial = 0.0;
        p.lmrp_cda_vertical = 0.0;
        p.wire_damping = 0.0;
        p.riser_axial_damping = 0.02;
        let mut m = RiserPlatform::new(p.clone(), 0.0).unwrap();
        let period = m.axial_period();
        let h = 1e-4;
        let steps = (24.0 * period / h) as usize;
        let mut z = Vec::with_capacity(steps);
        let mut t = 0.0;
        for _ in 0..steps {
            m.step(t, h).unwrap();
            t += h;
            // the stack's stretch, LMRP below ring: the platform's slow rise after the release
            // moves both alike
            z.push(m.s.pos[0][1] - m.s.pos[m.line.n][1]);
        }
        // cycles: split at the upward crossings of the centred mean of one period
        let w = (period / h).round() as usize;
        let mut cycles: Vec<(f64, f64)> = Vec::new(); // (time of the cycle's middle, amplitude)
        let mut start = None;
        for k in w..z.len() - w / 2 {
            let mean: f64 = z[k - w / 2..k + w / 2].iter().sum::<f64>() / (2 * (w / 2)) as f64;
            let (a, b) = (z[k - 1] - mean, z[k] - mean);
            if a < 0.0 && b >= 0.0 {
                if let Some(s0) = start {
                    let seg = &z[s0..k];
                    let (lo, hi) = seg.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| (lo.min(v), hi.max(v)));
                    cycles.push(((s0 + k) as f64 * 0.5 * h, 0.5 * (hi - lo)));
                }
                start = Some(k);
            }
        }
        assert!(cycles.len() >= 20, "{} cycles", cycles.len());
        let c = &cycles[..20];
        let measured_period = (c[19].0 - c[0].0) / 19.0;
        // least squares: ln A = a − σ t
        let nf = c.len() as f64;
        let (st, sl) = (c.iter().map(|x| x.0).sum::<f64>() / nf, c.iter().map(|x| x.1.ln()).sum::<f64>() / nf);
        let sigma = -c.iter().map(|x| (x.0 - st) * (x.1.ln() - sl)).sum::<f64>() / c.iter().map(|x| (x.0 - st).powi(2)).sum::<f64>();
        let omega = 2.0 * std::f64::consts::PI / measured_period;
        let zeta = sigma / omega;
        eprintln!("axial mode: period {measured_period:.4} s (computed {period:.4} s), zeta {zeta:.4} (specified 0.02), first amplitude {:.2e} m", c[0].1);
        assert!((measured_period / period - 1.0).abs() < 0.01);
        assert!((zeta / 0.02 - 1.0).abs() < 0.1, "zeta {zeta}");
    }

    /// The LMRP lowered back onto the BOP (regression, issue 10: "the LMRP passes through the BOP";
    /// before the contact, the clearance went on falling below zero). Calm water; the static
    /// tension equals the stack's submerged weight, so the release at t = 0 starts no axial
    /// transient. The wire is then paid in by 0.5 m (a smooth 2 s bell of the rate), held for 1 s,
    /// and paid out with the rate ramped smoothly (1 s, ≫ the stack's 0.17 s axial period) to
    /// v_p = 0.5 m/s, until 0.2 s after the first impact:
    /// * the stack lands at the lowering speed: the first impact at v_p within 10 %;
    /// * later impacts are slower than the first (the contact and the water dissipate energy);
    /// * it never sinks deeper into the BOP than the whole stack's kinetic energy and submerged
    ///   weight could push it: ½·M·v² + W·δ ≤ ½·k·δ² gives δ ≤ W/k + √((W/k)² + M·v²/k), with M the
    ///   riser's mass with internal water and added mass plus the LMRP's;
    /// * at the end the LMRP rests on (or just above) the BOP, not below it by more than that.
    #[test]
    fn lowered_lmrp_lands_on_the_bop_and_does_not_pass_through() {
        let mut p = Params::default();
        p.t_disconnect = 0.0;
        p.tension_start = RiserPlatform::new(p.clone(), 0.0).unwrap().stack_submerged_weight;
        let mut m = RiserPlatform::new(p.clone(), 0.0).unwrap();
        let h = 1e-3;
        let v_p = 0.5;
        let pi = std::f64::consts::PI;
        let mut t = 0.0;
        let mut first: Option<(f64, f64)> = None;
        let mut min_clearance = f64::INFINITY;
        let mut speeds = Vec::new();
        let mut seen = 0;
        while t < 12.0 {
            let rate = match first {
                Some((t1, _)) if t > t1 + 0.2 => 0.0,
                _ if t < 2.0 => -0.5 * (1.0 - (pi * t).cos()) * 0.5, // ∫ over 2 s = −0.5 m
                _ if t < 3.0 => 0.0,
                _ => v_p * 0.5 * (1.0 - (pi * (t - 3.0).min(1.0)).cos()),
            };
            m.set_inputs(Inputs { payout_rate: rate, ..m.inputs() });
            m.step(t, h).unwrap();
            t += h;
            let o = m.outputs();
            assert!(o.disconnected);
            if t > 1.0 {
                min_clearance = min_clearance.min(o.lmrp_clearance);
            }
            if o.bop_impacts > seen {
                seen = o.bop_impacts;
                speeds.push(o.bop_impact_speed_last);
                if first.is_none() {
                    first = Some((t, o.bop_impact_speed_last));
                }
            }
        }
        let (t1, v1) = first.expect("the LMRP lands on the BOP");
        eprintln!("BOP landing: first impact at {t1:.3} s at {v1:.3} m/s, {} impacts {speeds:?}, min clearance {min_clearance:.4} m", speeds.len());
        assert!(t1 > 3.0, "no impact before the lowering");
        assert!((v1 - v_p).abs() < 0.1 * v_p, "first impact at {v1} m/s");
        assert!(speeds[1..].iter().all(|&v| v < v1), "{speeds:?}");
        let o = m.outputs();
        assert!((o.bop_impact_speed_max - v1).abs() < 1e-12);
        let big_m = m.line.m_s.iter().sum::<f64>() + m.line.m_a.iter().sum::<f64>() + m.lmrp_m_total;
        let (w, k) = (m.stack_submerged_weight, p.bop_stiffness);
        let bound = w / k + ((w / k).powi(2) + big_m * v1 * v1 / k).sqrt();
        assert!(-min_clearance < bound, "penetration {} m beyond the energy bound {bound} m", -min_clearance);
        assert!(o.lmrp_clearance > -bound && o.lmrp_clearance < 0.05, "rests on the BOP: clearance {}", o.lmrp_clearance);
    }

    #[test]
    fn bad_input_and_blow_up_rejected() {
        let p = Params::default();
        let mut m = RiserPlatform::new(p.clone(), 0.0).unwrap();
        m.step(0.0, 0.001).unwrap();
        let before = bincode_like(&m);
        m.set_inputs(Inputs { payout_rate: f64::NAN, ..Default::default() });
        assert!(matches!(m.step(0.001, 0.001), Err(StepError::NonFiniteInput { .. })));
        m.set_inputs(Inputs { wire_force: f64::INFINITY, ..Default::default() });
        assert!(m.step(0.001, 0.001).is_err());
        m.set_inputs(Inputs::default());
        assert!(matches!(m.step(0.001, f64::NAN), Err(StepError::InvalidStep { .. })));
        assert!(matches!(m.step(0.001, -1.0), Err(StepError::InvalidStep { .. })));
        assert_eq!(before, bincode_like(&m));
        let mut pb = p.clone();
        pb.dt_internal = 0.05;
        let mut mb = RiserPlatform::new(pb, 0.0).unwrap();
        let snap = bincode_like(&mb);
        let r = mb.step(0.0, 0.5);
        assert!(matches!(r, Err(StepError::Diverged { .. })), "{r:?}");
        assert_eq!(snap, bincode_like(&mb));
    }

    /// A state fingerprint: the Debug text of the outputs, time and dynamic state.
    fn bincode_like(m: &RiserPlatform) -> String {
        format!("{:?}{:?}{:?}{:?}{:?}", m.outputs(), m.time(), m.s.pos, m.s.vel, m.s.q)
    }

    #[test]
    fn params_validate_names_the_field() {
        let mut p = Params::default();
        p.riser_wall = 0.3;
        assert_eq!(p.validate().unwrap_err().field, "riser_wall");
        let mut p = Params::default();
        p.z_top = 6.0;
        assert_eq!(p.validate().unwrap_err().field, "z_top");
        let mut p = Params::default();
        p.rho = f64::NAN;
        assert_eq!(p.validate().unwrap_err().field, "rho");
        let mut p = Params::default();
        p.n_segments = 1;
        assert_eq!(p.validate().unwrap_err().field, "n_segments");
        let mut p = Params::default();
        p.tension_start = 1e5; // below the stack weight: the riser would be in compression
        assert_eq!(RiserPlatform::new(p, 0.0).unwrap_err().field, "tension_start");
        assert!(Params::default().validate().is_ok());
    }

    /// Coupled surge–pitch free oscillation of the platform in the full system (calm, drag off,
    /// stand-in tensioner): docs/model.md §5 wants the pitch period well away from the 10 s wave period.
    /// The period follows from the 2×2 surge–pitch mass matrix and the restoring (C55, riser and
    /// mooring); expected ≈ 7 s. Assert only |T − 10 s| > 1.5 s and report the value.
    #[test]
    fn pitch_period_away_from_wave_period() {
        let mut p = Params::default();
        p.t_disconnect = f64::INFINITY;
        p.spar_cd = 0.0;
        p.spar_cd_end = 0.0;
        p.spar_heave_damping = 0.0;
        let mut m = RiserPlatform::new(p.clone(), 0.0).unwrap();
        m.s.qd[2] = 0.002;
        m.eval(0.0).unwrap();
        let mut tens = SpringTensioner::new(p.tension_start, p.y0);
        let (mut ts, mut ys) = (Vec::new(), Vec::new());
        run(&mut m, 0.0, 0.002, 30_000, Some(&mut tens), |t, o| {
            ts.push(t);
            ys.push(o.platform_pitch);
        });
        let mut cross = Vec::new();
        for k in 1..ys.len() {
            if ys[k - 1] < 0.0 && ys[k] >= 0.0 {
                cross.push(ts[k - 1] + (-ys[k - 1]) / (ys[k] - ys[k - 1]) * (ts[k] - ts[k - 1]));
            }
        }
        let period = (cross[cross.len() - 1] - cross[0]) / (cross.len() - 1) as f64;
        eprintln!("pitch period (coupled, with riser and mooring): {period:.3} s over {} cycles; C55 {:.3e} N·m/rad", cross.len() - 1, m.spar.c55);
        assert!((period - 10.0).abs() > 1.5);
    }

    /// A steady current in +x (0.25 m/s at MWL, linear to 0 at the seabed), calm sea, connected:
    /// the drag bows the riser downstream. With the top guided on the platform and the bottom
    /// latched, a string under ≈ 300 kN with q ≈ ½ρC_dD·U² ≈ 16 N/m near the top deflects by
    /// O(q·L²/(8T)) ≈ 5 cm: the mid node must bow to +x of the ring–LFJ chord by 1 mm … 0.5 m,
    /// and the LFJ angle
    /// (bottom segment against the vertical, positive towards +x) must be positive.
    #[test]
    fn current_bows_riser_downstream() {
        let mut p = Params::default();
        p.current_surface = 0.25;
        p.ramp_start = 0.0;
        p.ramp_duration = 5.0;
        p.t_disconnect = f64::INFINITY;
        let mut m = RiserPlatform::new(p.clone(), 0.0).unwrap();
        let mut tens = SpringTensioner::new(p.tension_start, p.y0);
        run(&mut m, 0.0, 0.002, 20_000, Some(&mut tens), |_, _| {});
        let n = p.n_segments;
        // bow relative to the chord between the ring and the LFJ (the platform drifts downstream)
        let x_mid = m.s.pos[n / 2][0] - 0.5 * (m.s.pos[0][0] + m.s.pos[n][0]);
        let o = m.outputs();
        eprintln!("current: mid-node bow {x_mid:.4} m, platform surge {:.4} m, LFJ {:.3} deg, UFJ {:.3} deg", o.platform_surge, o.lfj_angle.to_degrees(), o.ufj_angle.to_degrees());
        assert!(x_mid > 1e-3 && x_mid < 0.5);
        assert!(o.lfj_angle > 0.0);
    }

    /// An irregular (JONSWAP) sea runs through the same interface: the wave elevation output is
    /// non-zero once ramped and the state stays finite.
    #[test]
    fn jonswap_sea_runs() {
        let mut p = Params::default();
        p.sea = SeaKind::Jonswap;
        p.n_components = 50;
        p.ramp_start = 0.0;
        p.ramp_duration = 2.0;
        p.t_disconnect = f64::INFINITY;
        let mut m = RiserPlatform::new(p.clone(), 0.0).unwrap();
        let mut tens = SpringTensioner::new(p.tension_start, p.y0);
        let mut max_eta: f64 = 0.0;
        run(&mut m, 0.0, 0.002, 2500, Some(&mut tens), |_, o| max_eta = max_eta.max(o.wave_elevation.abs()));
        assert!(max_eta > 0.05 && max_eta < 4.0 * p.hs, "max elevation {max_eta}");
    }

    /// Drift-free payout: L_w = L_w0 + payout_in + rate·(t − t_comm). Feeding payout_in = r·(t − t0)
    /// with rate r reproduces the integrated-rate mode (same wire length at every internal time up
    /// to the rounding of the two sums, ~1e-16·t/h relative), so the outputs agree to 1e-9.
    #[test]
    fn drift_free_payout_matches_integrated_rate() {
        let mut p = Params::default();
        p.t_disconnect = f64::INFINITY;
        let r = 0.05;
        let mut res = Vec::new();
        for mode in [PayoutMode::Rate, PayoutMode::DriftFree] {
            let mut pp = p.clone();
            pp.payout_mode = mode;
            let mut m = RiserPlatform::new(pp, 0.0).unwrap();
            for k in 0..2000 {
                let t = k as f64 * 0.001;
                m.set_inputs(Inputs { payout_rate: r, payout: r * t, ..Default::default() });
                m.step(t, 0.001).unwrap();
            }
            res.push(m.outputs());
        }
        let (a, b) = (&res[0], &res[1]);
        assert!((a.winch_payout - 0.1).abs() < 1e-12 && (b.winch_payout - 0.1).abs() < 1e-12);
        assert!((a.winch_tension - b.winch_tension).abs() < 1e-9 * p.tension_start);
        // paying out 0.1 m slackens the wire: the tension must have dropped
        assert!(a.winch_tension < p.tension_start);
    }

    /// Force coupling (kinematic–kinetic): the input wire force replaces the winch spring. With
    /// the static tension as input in calm water the state stays static (as in
    /// `calm_static_state_stays_static`) and the output tension is the input force.
    #[test]
    fn force_coupling_holds_static_state() {
        let mut p = Params::default();
        p.t_disconnect = f64::INFINITY;
        p.coupling = CouplingMode::Force;
        let mut m = RiserPlatform::new(p.clone(), 0.0).unwrap();
        m.set_inputs(Inputs { wire_force: p.tension_start, ..Default::default() });
        let mut max_v: f64 = 0.0;
        run(&mut m, 0.0, 0.001, 5000, None, |_, o| max_v = max_v.max(o.winch_velocity.abs()));
        let o = m.outputs();
        assert_eq!(o.winch_tension, p.tension_start);
        assert!(max_v < 1e-6 && o.platform_heave.abs() < 1e-6, "v {max_v}, heave {}", o.platform_heave);
    }

    /// FMU-state round trip (the fmi2 layer snapshots the model with bincode): a model restored
    /// from its bytes mid-run (waves, disconnect, end-stop contacts ahead) continues exactly like
    /// the original, byte for byte; the skipped scratch buffers are rebuilt on the first step.
    #[test]
    fn bincode_snapshot_round_trip_is_exact() {
        let mut p = Params::default();
        p.sea = SeaKind::Regular;
        p.t_disconnect = 0.5;
        let mut a = RiserPlatform::new(p.clone(), 0.0).unwrap();
        let mut ta = SpringTensioner::new(p.tension_start, p.y0);
        run(&mut a, 0.0, 0.001, 300, Some(&mut ta), |_, _| {});
        let bytes = bincode::serialize(&a).unwrap();
        let mut b: RiserPlatform = bincode::deserialize(&bytes).unwrap();
        assert_eq!(bytes, bincode::serialize(&b).unwrap());
        let mut tb = ta.clone();
        run(&mut a, 0.3, 0.001, 2000, Some(&mut ta), |_, _| {});
        run(&mut b, 0.3, 0.001, 2000, Some(&mut tb), |_, _| {});
        assert!(a.outputs().disconnected);
        assert_eq!(bincode::serialize(&a).unwrap(), bincode::serialize(&b).unwrap());
    }

    /// The sub-step budget (fuzzing finding: fmi2DoStep never returned with dt_internal = 1e-12):
    /// a communication step that would need more work than STEP_WORK_BUDGET is refused at once,
    /// before any work, with the numbers in the message and the state unchanged.
    #[test]
    fn step_budget_refuses_long_steps_before_any_work() {
        let mut p = Params::default();
        p.dt_internal = DT_INTERNAL_MIN;
        let mut m = RiserPlatform::new(p, 0.0).unwrap();
        m.step(0.0, 1e-3).unwrap();
        let before = bincode_like(&m);
        let t0 = std::time::Instant::now();
        let r = m.step(1e-3, 100.0);
        assert!(t0.elapsed().as_secs_f64() < 0.5, "{:?}", t0.elapsed());
        match &r {
            Err(StepError::StepBudget { n_sub, dt, work, budget, .. }) => {
                assert_eq!((*n_sub, *dt, *budget), (1e9, 1e-7, STEP_WORK_BUDGET));
                assert!(*work > *budget);
            }
            other => panic!("{other:?}"),
        }
        let msg = r.unwrap_err().to_string();
        assert!(msg.contains("dt_internal = 1e-7 s") && msg.contains("1000000000 internal steps"), "{msg}");
        assert_eq!(before, bincode_like(&m));
        m.step(1e-3, 1e-3).unwrap();
        // the reference case: a 1 ms step is ~10² point updates, a 10 s step ~10⁶
        let m = RiserPlatform::new(Params::default(), 0.0).unwrap();
        let w = |h: f64| m.step_work(h, ((h / m.dt_internal()) - 1e-9).ceil().max(1.0));
        assert!(w(1e-3) < 1e3 && w(10.0) < 2e6, "{} {}", w(1e-3), w(10.0));
    }

    /// Every parameter has a plausible range: zero, negative, 1e300, denormal or NaN values that
    /// would make the explicit integration need absurdly many internal steps or blow up are
    /// refused, naming the field. The reference case and the edges of the ranges pass.
    #[test]
    fn absurd_parameters_are_rejected() {
        type Set = fn(&mut Params, f64);
        let cases: &[(&str, Set, &[f64])] = &[
            ("riser_e", |p, v| p.riser_e = v, &[1e300, 1e13, 1e8, 0.0, -207e9, f64::NAN]),
            ("wire_ea", |p, v| p.wire_ea = v, &[1e300, 1e13, 1e4, 0.0, 1e6]), // 1e6: 37 % strain at the start
            ("dt_internal", |p, v| p.dt_internal = v, &[5e-324, 1e-12, 1e-8, -1e-3, 0.2, 1e300, f64::NAN]),
            ("guide_stiffness", |p, v| p.guide_stiffness = v, &[1e300, 0.0]),
            ("endstop_k", |p, v| p.endstop_k = v, &[1e300, 0.0]),
            ("riser_damping_ratio", |p, v| p.riser_damping_ratio = v, &[1e300, 1.5, -0.1]),
            ("wire_damping", |p, v| p.wire_damping = v, &[1e300, -1.0]),
            ("guide_damping", |p, v| p.guide_damping = v, &[1e300]),
            ("endstop_d", |p, v| p.endstop_d = v, &[1e300]),
            ("riser_density", |p, v| p.riser_density = v, &[1e-300, 0.0, 1e300]),
            ("lmrp_mass", |p, v| p.lmrp_mass = v, &[1e-300, 1e300]),
            ("fluid_dt", |p, v| p.fluid_dt = v, &[1e-300, 1e-6, 1e300]),
            ("mooring_dt", |p, v| p.mooring_dt = v, &[1e-300, 1e300]),
            ("mooring.ea", |p, v| p.mooring.ea = v, &[1e300, 0.0]),
            ("mooring.mass_per_length", |p, v| p.mooring.mass_per_length = v, &[1e-300, 1e300]),
            ("ufj_stiffness", |p, v| p.ufj_stiffness = v, &[1e300]),
            ("rho", |p, v| p.rho = v, &[0.0, 1e300]),
            ("g", |p, v| p.g = v, &[1e-300, 1e300]),
            ("depth", |p, v| p.depth = v, &[1e300]),
            ("wave_period", |p, v| p.wave_period = v, &[1e-300, 1e300]),
            ("wave_height", |p, v| p.wave_height = v, &[1e300, -1.0, f64::NAN]),
            ("hs", |p, v| p.hs = v, &[1e300, f64::NAN]),
            ("current_surface", |p, v| p.current_surface = v, &[1e300]),
            ("spar_heave_damping", |p, v| p.spar_heave_damping = v, &[1e300]),
            ("spar_kyy", |p, v| p.spar_kyy = v, &[1e300, 0.0]),
            ("tension_start", |p, v| p.tension_start = v, &[1e300]),
        ];
        for (field, set, values) in cases {
            for &v in values.iter() {
                let mut p = Params::default();
                set(&mut p, v);
                match p.validate() {
                    Err(e) => assert_eq!(e.field, *field, "{field} = {v:e}: {e}"),
                    Ok(()) => panic!("{field} = {v:e} accepted"),
                }
            }
        }
        // the edges pass
        let mut p = Params::default();
        p.riser_e = 1e12;
        p.wire_ea = 1e12;
        p.dt_internal = DT_INTERNAL_MAX;
        p.fluid_dt = 1e-3;
        assert!(p.validate().is_ok());
        p.dt_internal = DT_INTERNAL_MIN;
        assert!(RiserPlatform::new(p, 0.0).is_ok());
        // within the ranges one by one, but together too stiff for explicit integration: refused
        // by the check of the internal step it gives
        let mut p = Params::default();
        p.n_segments = 2000;
        p.riser_e = 1e12;
        p.riser_density = 100.0;
        let e = RiserPlatform::new(p, 0.0).unwrap_err();
        assert_eq!(e.field, "dt_internal", "{e}");
        assert!(e.reason.contains("below the smallest allowed"), "{e}");
    }

    /// Short segments (≳ 400 for the reference pipe) are stiffer in bending than axially, and the
    /// automatic step from the axial bound alone blew up (1000 segments: at the second 1 ms step).
    /// The automatic step now also bounds the bending (transverse) frequency; in the reference
    /// case the axial bound is the smaller one and is used unchanged.
    #[test]
    fn many_segments_stay_stable_with_the_automatic_step() {
        let mut p = Params::default();
        p.n_segments = 1000;
        let mut m = RiserPlatform::new(p.clone(), 0.0).unwrap();
        let mut tens = SpringTensioner::new(p.tension_start, p.y0);
        run(&mut m, 0.0, 1e-3, 30, Some(&mut tens), |_, _| {});
        assert!((m.outputs().winch_tension / p.tension_start - 1.0).abs() < 1e-3);
        assert!(m.dt_internal() < 5e-6, "{}", m.dt_internal()); // the axial bound alone: 1.2e-5 s
    }

    /// FMU states restored from bytes are re-validated (fuzzing finding: one flipped bit in a
    /// deserialised state made the internal step tiny and the next step never returned). Real
    /// states pass at any point of a run (waves, current, disconnect, end-stop contact, both
    /// couplings); corrupted parameters, derived data or state are refused.
    #[test]
    fn restored_states_are_checked() {
        let mut cases = Vec::new();
        let mut p = Params::default();
        p.sea = SeaKind::Regular;
        p.t_disconnect = 0.3;
        cases.push(p);
        let mut p = Params::default();
        p.sea = SeaKind::Jonswap;
        p.n_components = 20;
        p.current_surface = 0.25;
        p.ramp_duration = 0.5;
        p.ramp_start = 0.0;
        cases.push(p);
        let mut p = Params::default();
        p.coupling = CouplingMode::Force;
        p.payout_mode = PayoutMode::DriftFree;
        cases.push(p);
        for p in cases {
            let mut m = RiserPlatform::new(p.clone(), 0.0).unwrap();
            let mut tens = SpringTensioner::new(p.tension_start, p.y0);
            for k in 0..6 {
                let b = bincode::serialize(&m).unwrap();
                let r: RiserPlatform = bincode::deserialize(&b).unwrap();
                r.check_restored().unwrap_or_else(|e| panic!("{:?} after {} steps: {e}", p.sea, 200 * k));
                run(&mut m, 0.2 * k as f64, 1e-3, 200, Some(&mut tens), |_, _| {});
            }
        }
        let p = Params::default();
        let mut m = RiserPlatform::new(p.clone(), 0.0).unwrap();
        m.step(0.0, 1e-3).unwrap();
        type Corrupt = fn(&mut RiserPlatform);
        let corrupt: &[(&str, Corrupt)] = &[
            ("dt_auto", |m| m.dt_auto = 1e-150),
            ("dt_contact_auto", |m| m.dt_contact_auto = f64::NAN),
            ("p.dt_internal", |m| m.p.dt_internal = 5e-324),
            ("p.riser_e", |m| m.p.riser_e = 1e300),
            ("line.ea", |m| m.line.ea *= 1.0 + f64::EPSILON),
            ("line.l0", |m| {
                m.line.l0.pop();
            }),
            ("spar.m_inv", |m| m.spar.m_inv[0][0] = 1e300),
            ("s.pos", |m| m.s.pos.push([0.0, 0.0])),
            ("s.vel", |m| m.s.vel[3][1] = f64::NAN),
            ("s.q", |m| m.s.q[1] = 1e300),
            ("s.fluid", |m| m.s.fluid.strips[1].clear()),
            ("s.moor.jac", |m| m.s.moor.jac[2][2] = f64::INFINITY),
            ("inputs", |m| m.inputs.payout_rate = f64::NAN),
            ("t_start", |m| m.t_start = f64::NAN),
        ];
        for (what, f) in corrupt {
            let mut r = m.clone();
            f(&mut r);
            let r: RiserPlatform = bincode::deserialize(&bincode::serialize(&r).unwrap()).unwrap();
            assert!(r.check_restored().is_err(), "corrupted {what} accepted");
        }
    }
}

#[cfg(test)]
mod bending_bound_tests {
    use super::*;

    /// The bending part of the automatic internal step against the closed form. For a locally
    /// uniform line the rotational node springs give K = (kb/l²)·DᵀD with D the second-difference
    /// stencil (1, −2, 1); the largest eigenvalue of DᵀD on N interior nodes is
    /// 16·sin⁴(Nπ/(2(N+1))) → 16, and Gershgorin's row sum of an interior row, which the bound
    /// uses, is kb/l²·(1 + 2 + 1)·4 = 16·kb/l² as well: the bound is safe and, in the interior,
    /// tight. So at 1000 segments, where bending governs, the automatic step equals
    /// SAFETY·2/ω with ω² = 16·kb/(l²·m) at the lightest interior node.
    #[test]
    fn bending_step_bound_matches_the_closed_form_of_a_uniform_line() {
        let mut p = Params::default();
        p.n_segments = 1000;
        let m = RiserPlatform::new(p, 0.0).unwrap();
        let line = &m.line;
        let n = line.n;
        let nn = (n - 1) as f64; // interior nodes
        let eig_ratio = (nn * std::f64::consts::PI / (2.0 * (nn + 1.0))).sin().powi(4); // λ_max/16
        assert!(1.0 - eig_ratio < 1e-5, "{eig_ratio}");
        let mut dt_interior = f64::INFINITY;
        for i in 3..n - 2 {
            // the unstretched lengths differ by the static stretch along the line (< 1e-5)
            let uniform = (i - 1..=i + 1).all(|j| (line.l0[j] - line.l0[i]).abs() <= 1e-4 * line.l0[i] && (line.kb[j] - line.kb[i]).abs() <= 1e-4 * line.kb[i]);
            if !uniform {
                continue;
            }
            let w2 = 16.0 * line.kb[i] / (line.l0[i] * line.l0[i]) / (line.m_s[i] + line.m_a[i]);
            dt_interior = dt_interior.min(SAFETY * 2.0 / w2.sqrt());
        }
        assert!(dt_interior.is_finite(), "no locally uniform interior node: l0 {:?}, kb {:?}", &line.l0[n / 2 - 1..n / 2 + 2], &line.kb[n / 2 - 1..n / 2 + 2]);
        let dt = m.dt_internal();
        eprintln!("automatic step {dt:e} s, interior closed form {dt_interior:e} s");
        // never above the interior closed form (to round-off), and equal to it unless an end row
        // governs (then within the flex-joint/guide stiffening, measured below 1 %)
        // 1e-3: the local non-uniformity allowed above changes ω² by at most about 4·1e-4, so the
        // step by 2·1e-4; the interior governs at 1000 segments (measured: 5e-8 apart), so the
        // step equals the closed form to that tolerance, from both sides
        assert!((dt / dt_interior - 1.0).abs() < 1e-3, "automatic {dt} s against the closed form {dt_interior} s");
    }
}
