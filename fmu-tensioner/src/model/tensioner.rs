//! The DAT cylinder with its gas circuits, oil line, ARV, end stops, friction and mass element
//! (docs/model.md §2), and its time stepping.
//!
//! # Sign conventions
//! - y: rod extension (stroke), y = 0 fully retracted (cap-end stop), y = S gland-end stop.
//! - v = ẏ > 0: extending (paying out). Q = A_ann·ẏ > 0: oil leaves the annulus towards the
//!   accumulator (compressing the accumulator gas).
//! - F_rod > 0 pulls the rod out; F_cyl > 0 pulls it in; the end-stop force is reported
//!   signed, > 0 pushing the rod out (cap end), < 0 pushing it in (gland end).
//! - `accumulator_position` x_acc: accumulator piston travel from the start state, > 0 when
//!   oil has entered the accumulator (gas compressed).
//!
//! # Equations
//! V_L = V_LPV + A_cap·(y + δ), V_H = V_HPV + V_acc,gas0 − A_acc·x_acc, p = m·R·T/V and
//! m·c_v·Ṫ = −p·V̇ + hA·(T_amb − T) for each gas. Incompressible oil (default):
//! x_acc = A_ann·(y − y0)/A_acc, Q = A_ann·ẏ, p_o = p_H + Δp(Q). Compressible oil: p_o is a
//! state, ṗ_o = β/V_ann·(A_ann·ẏ − Q), ẋ_acc = Q/A_acc, and Q solves Δp(Q) = p_o − p_H.
//! Δp(Q) = K_line·Q·√(Q² + Q_t²) + (c_acc/A_acc²)·Q + K_ARV(t)·½·Q·(√(Q² + Q_t²) − Q), the last
//! term (ARV, one-sided, inflow only) present only when `arv_enabled`.
//! F_cyl = p_o·A_ann − p_L·A_cap + p_amb·A_rod.
//! (m_p + M_int)·ÿ = F_rod − M_int·a_rod + m_p·(g + a_plat) − F_cyl − F_fric(ẏ) + F_stop.
//!
//! # Numerics
//! Dormand–Prince 5(4) ([`super::dopri`]) with step-size control (max norm of the error scaled by
//! `rel_tol`·(|x| + reference)), steps ≤ `h_max`, and event location: the end-stop force is a
//! discrete mode (active or not) per end that is held fixed inside a sub-step, and a sub-step in
//! which the mode condition "penetration > 0 and k·δ + d·δ̇ > 0" changes is cut back by bisection
//! on the step length to the switching instant (to 1e-12 s) before the mode is changed. The ARV
//! closing ramp ends on a sub-step boundary. All of it is a pure function of the state, the
//! inputs and the step: bit-identical on reruns.

use serde::{Deserialize, Serialize};
use thiserror::Error;

use super::dopri;
use super::params::{orifice_coefficient, reg_sq, reg_sq_inflow, Mode, ParamError, Params};

/// Number of continuous states: y, v, T_L, T_H, p_o (compressible oil), x_acc (compressible oil).
const N: usize = 6;
const IY: usize = 0;
const IV: usize = 1;
const ITL: usize = 2;
const ITH: usize = 3;
const IPA: usize = 4;
const IXA: usize = 5;

/// Cap end (y = 0) and gland end (y = S).
const CAP: usize = 0;
const GLAND: usize = 1;

/// Bisection stops when the switching instant is bracketed this tightly [s].
const EVENT_TIME_TOL: f64 = 1.0e-12;
/// Separation from an end stop that ends a contact episode [m]: 1 mm, far above the micrometre
/// flicker of a piston resting on its stop, far below the decimetre rebounds of a hit. The riser
/// FMU ends its episodes of the same cap-end limit at the same gap, so both count alike.
pub const RELEASE_GAP: f64 = 1.0e-3;
/// Sub-steps (accepted + rejected + event iterations) allowed in one `step` call.
const MAX_SUBSTEPS: usize = 2_000_000;

/// Inputs of the tensioner (held constant over a `step`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    /// Force pulling the rod out (wire tension) [N]; `ForceIn` mode.
    pub rod_force: f64,
    /// Rod-end extension acceleration reported by the riser side [m/s²] (with M_int > 0).
    pub rod_accel: f64,
    /// Platform vertical acceleration at the cylinder [m/s²].
    pub platform_accel_z: f64,
    /// ARV trigger: the valve starts closing at the first step that sees it true (latched).
    pub arv_trigger: bool,
    /// Rod velocity [m/s]; `VelocityIn` mode.
    pub rod_velocity: f64,
}

/// Outputs at the current time (see the module doc for signs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Outputs {
    /// Stroke y [m].
    pub stroke: f64,
    /// Payout y − y0 [m].
    pub payout: f64,
    /// Rod velocity ẏ [m/s] (= winch payout rate).
    pub velocity: f64,
    /// Piston acceleration ÿ [m/s²] (VelocityIn: the estimate used for `rod_force`).
    pub accel: f64,
    /// Hydraulic force pulling the rod in, F_cyl [N].
    pub cylinder_force: f64,
    /// LPV-circuit pressure [Pa].
    pub lpv_p: f64,
    /// LPV-circuit temperature [K].
    pub lpv_t: f64,
    /// HPV-circuit pressure [Pa].
    pub hpv_p: f64,
    /// HPV-circuit temperature [K].
    pub hpv_t: f64,
    /// Oil pressure at the annulus p_o [Pa].
    pub annulus_p: f64,
    /// Accumulator piston travel from the start, > 0 with oil entering the accumulator [m].
    pub accumulator_position: f64,
    /// End-stop force on the rod [N], > 0 pushing out (cap end), < 0 pushing in (gland end).
    pub endstop_force: f64,
    /// Current ARV area [m²] (0 when there is no ARV).
    pub arv_area: f64,
    /// Rod force [N]: in `VelocityIn` mode the force the riser side must feel; in `ForceIn`
    /// mode the input echoed.
    pub rod_force: f64,
    /// Number of end-stop contact episodes so far (both ends).
    pub endstop_contacts: i32,
}

/// Why a step was refused. The tensioner state is unchanged after any of these.
#[derive(Clone, Debug, PartialEq, Error, Serialize, Deserialize)]
pub enum StepError {
    /// An input is NaN or infinite.
    #[error("tensioner input `{name}` is not a finite number ({value}); the step was not taken")]
    InvalidInput { name: &'static str, value: f64 },
    /// The communication step is not a positive finite number.
    #[error("tensioner step size {h} s is not a positive finite number")]
    InvalidStepSize { h: f64 },
    /// The state left the physical range (gas volume, pressure or temperature not positive).
    /// `into_step`: how far into the communication step (the host's clock gives the step's
    /// start, so the message carries one clock only).
    #[error("tensioner state became non-physical {into_step:.6} s into the step: {what}; the step was not taken")]
    NonPhysical { into_step: f64, what: String },
    /// The integrator could not make progress (step size underflow or sub-step budget).
    #[error("tensioner integrator failed {into_step:.6} s into the step: {what}; the step was not taken")]
    Integrator { into_step: f64, what: String },
}

/// Integrator counters (for diagnostics and benchmarks).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Stats {
    pub accepted: u64,
    pub rejected: u64,
    pub events: u64,
    pub rhs_evals: u64,
}

/// Constants derived from the parameters once.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct Derived {
    a_rod: f64,
    a_cap: f64,
    mass: f64,
    m_l: f64,
    m_h: f64,
    k_line: f64,
    r_acc: f64,
    /// F_cyl at the start state, computed by the same code as during the run.
    f_cyl0: f64,
    force_start: f64,
    inv_mcv_l: f64,
    inv_mcv_h: f64,
    inv_mass: f64,
}

/// Everything the right-hand side computes, for outputs.
#[derive(Clone, Copy, Debug, Default)]
struct Eval {
    p_l: f64,
    p_h: f64,
    p_o: f64,
    x_acc: f64,
    f_cyl: f64,
    f_fric: f64,
    f_stop: f64,
    accel: f64,
    arv_area: f64,
}

/// The DAT tensioner model.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Tensioner {
    p: Params,
    c: Derived,
    t: f64,
    x: [f64; N],
    /// End-stop force mode per end (CAP, GLAND).
    active: [bool; 2],
    /// Per end: in a contact episode (set on activation, cleared once the piston is more than
    /// [`RELEASE_GAP`] off the stop).
    engaged: [bool; 2],
    contacts: i32,
    inputs: Inputs,
    arv_trigger_time: Option<f64>,
    /// VelocityIn: acceleration estimate of the last step, Δv_in/h.
    a_est: f64,
    /// Step-size controller memory.
    h_next: f64,
    stats: Stats,
}

impl Tensioner {
    /// Validates `p` and builds the tensioner at rest at y0, t = 0, gas at its start state.
    /// The inputs start at the static rod force (`rod_force = force_start()`), zero accelerations.
    pub fn new(p: Params) -> Result<Self, ParamError> {
        p.validate()?;
        let a_rod = p.a_rod();
        let a_cap = p.a_cap();
        let v_l0 = p.v_lpv + a_cap * (p.y0 + p.dead_length);
        let v_h0 = p.v_hpv + p.v_acc_gas0;
        let m_l = p.p_lpv0 * v_l0 / (p.r_gas * p.t_lpv0);
        let m_h = p.p_hpv0 * v_h0 / (p.r_gas * p.t_hpv0);
        let mass = p.m_piston
            + if p.mode == Mode::ForceIn {
                p.m_interface
            } else {
                0.0
            };
        let c = Derived {
            a_rod,
            a_cap,
            mass,
            m_l,
            m_h,
            k_line: orifice_coefficient(p.rho_oil, p.cd_line, p.a_line),
            r_acc: p.c_acc / (p.a_acc * p.a_acc),
            f_cyl0: 0.0,
            force_start: 0.0,
            inv_mcv_l: 1.0 / (m_l * p.cv_gas),
            inv_mcv_h: 1.0 / (m_h * p.cv_gas),
            inv_mass: 1.0 / mass,
        };
        let mut x = [0.0; N];
        x[IY] = p.y0;
        x[IV] = 0.0;
        x[ITL] = p.t_lpv0;
        x[ITH] = p.t_hpv0;
        x[IXA] = 0.0;
        let h_next = p.h_max;
        let mut tens = Tensioner {
            p,
            c,
            t: 0.0,
            x,
            active: [false; 2],
            engaged: [false; 2],
            contacts: 0,
            inputs: Inputs::default(),
            arv_trigger_time: None,
            a_est: 0.0,
            h_next,
            stats: Stats::default(),
        };
        // Annulus pressure state = p_H at the start (the oil is at rest).
        tens.x[IPA] = tens.gas_h(&tens.x).0;
        let e = tens.eval(0.0, &tens.x, [false; 2]).1;
        tens.c.f_cyl0 = e.f_cyl;
        tens.c.force_start = e.f_cyl - tens.p.m_piston * tens.p.g;
        tens.inputs.rod_force = tens.c.force_start;
        // A start stroke at an end (y0 = 0 or S) starts without penetration: no contact yet.
        Ok(tens)
    }

    /// The parameters.
    pub fn params(&self) -> &Params {
        &self.p
    }

    /// Static rod force at the start: F_cyl(y0) − m_p·g with the gas at its start state [N].
    pub fn force_start(&self) -> f64 {
        self.c.force_start
    }

    /// Sets the inputs for the next step (validated by `step`).
    pub fn set_inputs(&mut self, i: Inputs) {
        self.inputs = i;
    }

    /// The current inputs.
    pub fn inputs(&self) -> Inputs {
        self.inputs
    }

    /// Current time [s] (sum of the steps taken since `new`).
    pub fn time(&self) -> f64 {
        self.t
    }

    /// Integrator counters since `new`.
    pub fn stats(&self) -> Stats {
        self.stats
    }

    /// Kinetic energy + gas internal energy (m·c_v·T, both circuits) + end-stop spring energy [J].
    pub fn energy(&self) -> f64 {
        let v = self.x[IV];
        let d_cap = (-self.x[IY]).max(0.0);
        let d_gl = (self.x[IY] - self.p.stroke).max(0.0);
        0.5 * self.c.mass * v * v
            + self.c.m_l * self.p.cv_gas * self.x[ITL]
            + self.c.m_h * self.p.cv_gas * self.x[ITH]
            + 0.5 * self.p.k_stop * (d_cap * d_cap + d_gl * d_gl)
    }

    /// Outputs at the current time, with the current inputs (in `VelocityIn` mode the velocity is
    /// the current input and the acceleration the estimate of the last step).
    pub fn outputs(&self) -> Outputs {
        let mut x = self.x;
        if self.p.mode == Mode::VelocityIn {
            x[IV] = self.inputs.rod_velocity;
        }
        let (_, e) = self.eval_with(self.t, &x, self.active, true);
        let (velocity, accel, rod_force) = match self.p.mode {
            Mode::ForceIn => (x[IV], e.accel, self.inputs.rod_force),
            Mode::VelocityIn => (x[IV], self.a_est, self.rod_force_kinematic(&e)),
        };
        Outputs {
            stroke: x[IY],
            payout: x[IY] - self.p.y0,
            velocity,
            accel,
            cylinder_force: e.f_cyl,
            lpv_p: e.p_l,
            lpv_t: x[ITL],
            hpv_p: e.p_h,
            hpv_t: x[ITH],
            annulus_p: e.p_o,
            accumulator_position: e.x_acc,
            endstop_force: e.f_stop,
            arv_area: e.arv_area,
            rod_force,
            endstop_contacts: self.contacts,
        }
    }

    /// VelocityIn output: F_rod = F_cyl + F_fric − F_stop − m_p·(g + a_plat) + m_p·a_est, written
    /// relative to the start values so that it is exactly `force_start` at rest at y0.
    /// a_est = (v_in,n+1 − v_in,n)/h is the piston acceleration implied by the step change of the
    /// velocity input, spread over the step (the kinematic input itself is piecewise constant).
    /// M_int is not used in this direction: the interface-mass trick belongs to the force input.
    fn rod_force_kinematic(&self, e: &Eval) -> f64 {
        let m = self.p.m_piston;
        self.c.force_start + (e.f_cyl - self.c.f_cyl0) + e.f_fric
            - e.f_stop
            - m * self.inputs.platform_accel_z
            + m * self.a_est
    }

    /// LPV circuit: (p, V, V̇ factor) at state x.
    #[inline]
    fn gas_l(&self, x: &[f64; N]) -> (f64, f64) {
        let v = self.p.v_lpv + self.c.a_cap * (x[IY] + self.p.dead_length);
        (self.c.m_l * self.p.r_gas * x[ITL] / v, v)
    }

    /// HPV circuit: (p, V, x_acc) at state x.
    #[inline]
    fn gas_h(&self, x: &[f64; N]) -> (f64, f64, f64) {
        let x_acc = if self.p.oil_compressible {
            x[IXA]
        } else {
            self.p.a_ann * (x[IY] - self.p.y0) / self.p.a_acc
        };
        let v = self.p.v_hpv + self.p.v_acc_gas0 - self.p.a_acc * x_acc;
        (self.c.m_h * self.p.r_gas * x[ITH] / v, v, x_acc)
    }

    /// ARV area at time t (None without ARV).
    #[inline]
    fn arv_area(&self, t: f64) -> Option<f64> {
        if !self.p.arv_enabled {
            return None;
        }
        let s = match self.arv_trigger_time {
            None => 0.0,
            Some(tt) => ((t - tt) / self.p.t_arv_close).clamp(0.0, 1.0),
        };
        Some(self.p.a_line + (self.p.a_arv - self.p.a_line) * s)
    }

    /// Pressure loss p_o − p_H for the flow q with the ARV coefficient k_arv.
    #[inline]
    fn dp_total(&self, q: f64, k_arv: f64) -> f64 {
        let qt = self.p.q_laminar;
        let mut dp = self.c.k_line * reg_sq(q, qt) + self.c.r_acc * q;
        if k_arv > 0.0 {
            dp += k_arv * reg_sq_inflow(q, qt);
        }
        dp
    }

    /// Solves dp_total(Q) = dp for Q (compressible oil): Newton from the turbulent estimate.
    /// dp_total is strictly increasing, so the root is unique.
    fn solve_flow(&self, dp: f64, k_arv: f64) -> f64 {
        if dp == 0.0 {
            return 0.0;
        }
        let qt = self.p.q_laminar;
        let k = self.c.k_line + if dp < 0.0 { k_arv } else { 0.0 };
        let r = self.c.r_acc + self.c.k_line * qt;
        let mut q = dp.signum() * 2.0 * dp.abs() / (r + (r * r + 4.0 * k * dp.abs()).sqrt());
        for _ in 0..60 {
            let s = (q * q + qt * qt).sqrt();
            let mut f = self.c.k_line * q * s + self.c.r_acc * q - dp;
            let mut df = self.c.k_line * (s + q * q / s) + self.c.r_acc;
            if k_arv > 0.0 {
                f += k_arv * 0.5 * q * (s - q);
                df += k_arv * 0.5 * (s - q) * (s - q) / s;
            }
            let dq = f / df;
            q -= dq;
            if !(dq.abs() > 1.0e-15 * (q.abs() + qt)) {
                break;
            }
        }
        q
    }

    /// Penetration and its rate at an end.
    #[inline]
    fn penetration(&self, x: &[f64; N], end: usize) -> (f64, f64) {
        if end == CAP {
            (-x[IY], -x[IV])
        } else {
            (x[IY] - self.p.stroke, x[IV])
        }
    }

    /// The end-stop mode condition at an end: penetration > 0 and k·δ + d·δ̇ > 0.
    #[inline]
    fn stop_wants_active(&self, x: &[f64; N], end: usize) -> bool {
        let (d, dd) = self.penetration(x, end);
        d > 0.0 && self.p.k_stop * d + self.p.d_stop * dd > 0.0
    }

    #[inline]
    fn eval(&self, t: f64, x: &[f64; N], active: [bool; 2]) -> ([f64; N], Eval) {
        self.eval_with(t, x, active, false)
    }

    /// Right-hand side. `clip`: clip the stop force at zero (outputs only; inside a sub-step the
    /// active mode uses the smooth unclipped law).
    fn eval_with(&self, t: f64, x: &[f64; N], active: [bool; 2], clip: bool) -> ([f64; N], Eval) {
        let p = &self.p;
        let v = x[IV];
        let (p_l, _) = self.gas_l(x);
        let (p_h, _, x_acc) = self.gas_h(x);
        let area = self.arv_area(t);
        let k_arv = match area {
            Some(a) => orifice_coefficient(p.rho_oil, p.cd_line, a),
            None => 0.0,
        };
        let mut dx = [0.0; N];
        let (p_o, vdot_h) = if p.oil_compressible {
            let p_o = x[IPA];
            let q = self.solve_flow(p_o - p_h, k_arv);
            let v_ann = p.a_ann * (p.stroke - x[IY] + p.dead_length);
            dx[IPA] = p.beta_oil / v_ann * (p.a_ann * v - q);
            dx[IXA] = q / p.a_acc;
            (p_o, -q)
        } else {
            let q = p.a_ann * v;
            (p_h + self.dp_total(q, k_arv), -q)
        };
        let vdot_l = self.c.a_cap * v;
        dx[ITL] = (-p_l * vdot_l + p.ha_lpv * (p.t_amb - x[ITL])) * self.c.inv_mcv_l;
        dx[ITH] = (-p_h * vdot_h + p.ha_hpv * (p.t_amb - x[ITH])) * self.c.inv_mcv_h;

        let f_cyl = p_o * p.a_ann - p_l * self.c.a_cap + p.p_amb * self.c.a_rod;
        let f_fric = p.f_coulomb * (v / p.v_coulomb).tanh() + p.c_viscous * v;
        let mut f_stop = 0.0;
        for end in [CAP, GLAND] {
            if active[end] {
                let (d, dd) = self.penetration(x, end);
                let mut f = p.k_stop * d + p.d_stop * dd;
                if clip {
                    f = f.max(0.0);
                }
                f_stop += if end == CAP { f } else { -f };
            }
        }
        let accel = match p.mode {
            Mode::ForceIn => {
                let i = &self.inputs;
                // Relative to the start values: exactly zero at rest at y0 under force_start.
                let net = (i.rod_force - self.c.force_start)
                    - (f_cyl - self.c.f_cyl0)
                    - p.m_interface * i.rod_accel
                    + p.m_piston * i.platform_accel_z
                    - f_fric
                    + f_stop;
                net * self.c.inv_mass
            }
            Mode::VelocityIn => 0.0,
        };
        dx[IY] = v;
        dx[IV] = accel;
        let e = Eval {
            p_l,
            p_h,
            p_o,
            x_acc,
            f_cyl,
            f_fric,
            f_stop,
            accel: if p.mode == Mode::ForceIn {
                accel
            } else {
                self.a_est
            },
            arv_area: area.unwrap_or(0.0),
        };
        (dx, e)
    }

    /// One Dormand–Prince 5(4) step ([`dopri::step`]) of the model's right-hand side with the stop
    /// modes held: (5th-order solution, error estimate, last stage).
    fn dp_step(&self, t: f64, x: &[f64; N], h: f64, active: [bool; 2], k1_known: Option<&[f64; N]>, stats: &mut Stats) -> ([f64; N], [f64; N], [f64; N]) {
        dopri::step(&mut |t, x| self.eval(t, x, active).0, t, x, h, k1_known, &mut stats.rhs_evals)
    }

    /// Max-norm of the error scaled by rel_tol·(max(|x|, |x_new|) + reference).
    fn error_norm(&self, x: &[f64; N], xn: &[f64; N], err: &[f64; N]) -> f64 {
        let p = &self.p;
        let refs = [p.stroke, 1.0, 0.0, 0.0, 0.0, p.stroke * p.a_ann / p.a_acc];
        let mut e: f64 = 0.0;
        for i in 0..N {
            let sc = p.rel_tol * (x[i].abs().max(xn[i].abs()) + refs[i]);
            e = e.max(err[i].abs() / sc);
        }
        e
    }

    /// Checks that the state is physical; None if fine, else what is wrong.
    fn check_physical(&self, x: &[f64; N]) -> Option<String> {
        if x.iter().any(|v| !v.is_finite()) {
            return Some(format!("a state is not finite: {:?}", x));
        }
        let (p_l, v_l) = self.gas_l(x);
        let (p_h, v_h, x_acc) = self.gas_h(x);
        if !(v_l > 0.0) {
            return Some(format!(
                "LPV-circuit gas volume {v_l} m^3 <= 0 at stroke {} m",
                x[IY]
            ));
        }
        let v_acc = self.p.v_acc_gas0 - self.p.a_acc * x_acc;
        if !(v_acc > 0.0) || !(v_h > 0.0) {
            return Some(format!(
                "accumulator gas volume {v_acc} m^3 <= 0 (HPV circuit {v_h} m^3) at stroke {} m",
                x[IY]
            ));
        }
        if !(x[ITL] > 0.0) || !(x[ITH] > 0.0) || !(p_l > 0.0) || !(p_h > 0.0) {
            return Some(format!(
                "gas temperature or pressure <= 0 (T_L {} K, T_H {} K, p_L {p_l} Pa, p_H {p_h} Pa)",
                x[ITL], x[ITH]
            ));
        }
        if self.p.oil_compressible {
            let v_ann = self.p.a_ann * (self.p.stroke - x[IY] + self.p.dead_length);
            if !(v_ann > 0.0) {
                return Some(format!(
                    "annulus oil volume {v_ann} m^3 <= 0 at stroke {} m",
                    x[IY]
                ));
            }
            if !(x[IPA] > 0.0) {
                return Some(format!(
                    "annulus oil pressure {} Pa <= 0 (cavitation)",
                    x[IPA]
                ));
            }
        }
        None
    }

    fn validate_inputs(&self) -> Result<(), StepError> {
        let i = &self.inputs;
        for (name, value) in [
            ("rod_force", i.rod_force),
            ("rod_accel", i.rod_accel),
            ("platform_accel_z", i.platform_accel_z),
            ("rod_velocity", i.rod_velocity),
        ] {
            if !value.is_finite() {
                return Err(StepError::InvalidInput { name, value });
            }
        }
        Ok(())
    }

    /// Integrates from t to t + h with the current inputs. On error nothing is changed.
    pub fn step(&mut self, h: f64) -> Result<(), StepError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(StepError::InvalidStepSize { h });
        }
        self.validate_inputs()?;
        let mut w = self.clone();
        w.advance(h)?;
        *self = w;
        Ok(())
    }

    /// The body of `step`, on a working copy.
    fn advance(&mut self, h: f64) -> Result<(), StepError> {
        let t0 = self.t;
        if self.p.arv_enabled && self.inputs.arv_trigger && self.arv_trigger_time.is_none() {
            self.arv_trigger_time = Some(t0);
        }
        if self.p.mode == Mode::VelocityIn {
            let v_in = self.inputs.rod_velocity;
            self.a_est = (v_in - self.x[IV]) / h;
            self.x[IV] = v_in;
        }
        // A velocity jump (VelocityIn) can change the stop condition at once.
        let x0 = self.x;
        self.switch_modes(&x0);

        let t_break_local = match (self.p.arv_enabled, self.arv_trigger_time) {
            (true, Some(tt)) => Some(tt + self.p.t_arv_close - t0),
            _ => None,
        };
        let mut tau = 0.0; // local time in [0, h]
        let mut stats = self.stats;
        let mut budget = MAX_SUBSTEPS;
        // First-same-as-last: the last stage of an accepted step is the first of the next one
        // (same inputs within a call, same stop modes).
        let mut fsal: Option<[f64; N]> = None;
        while tau < h {
            if budget == 0 {
                return Err(StepError::Integrator {
                    into_step: tau,
                    what: format!("more than {MAX_SUBSTEPS} sub-steps in one step"),
                });
            }
            budget -= 1;
            let remaining = h - tau;
            let h_try = self.h_next.min(self.p.h_max);
            let mut hh = if remaining <= h_try {
                remaining
            } else if remaining < 2.0 * h_try {
                0.5 * remaining
            } else {
                h_try
            };
            if let Some(tb) = t_break_local {
                if tb > tau + 1.0e-12 && tb < tau + hh - 1.0e-12 {
                    hh = tb - tau;
                }
            }
            if !(hh > 1.0e-14 * (1.0 + (t0 + tau).abs())) && hh < remaining {
                return Err(StepError::Integrator {
                    into_step: tau,
                    what: format!("step size underflow (h = {hh} s)"),
                });
            }
            let t_now = t0 + tau;
            let (xn, err, k7) =
                self.dp_step(t_now, &self.x, hh, self.active, fsal.as_ref(), &mut stats);
            let en = self.error_norm(&self.x, &xn, &err);
            if !(en <= 1.0) {
                stats.rejected += 1;
                self.h_next = hh * dopri::reject_factor(en);
                continue;
            }
            // Step-size proposal for the next sub-step.
            let mut proposal = (hh * dopri::accept_factor(en)).min(self.p.h_max);
            if hh < h_try {
                // Cut short by the end of the step or a breakpoint, not by the error: the
                // controller's step stays valid.
                proposal = proposal.max(h_try);
            }

            let changed =
                |s: &Self, xx: &[f64; N]| (0..2).any(|e| s.stop_wants_active(xx, e) != s.active[e]);
            let (x_acc, h_acc) = if changed(self, &xn) {
                // Locate the first switching instant in (0, hh] by bisection on the step length.
                stats.events += 1;
                let this = &*self;
                dopri::locate_switch(
                    hh,
                    xn,
                    EVENT_TIME_TOL,
                    |len| this.dp_step(t_now, &this.x, len, this.active, fsal.as_ref(), &mut stats).0,
                    |xm| changed(this, xm),
                )
            } else {
                (xn, hh)
            };
            if let Some(what) = self.check_physical(&x_acc) {
                return Err(StepError::NonPhysical {
                    into_step: t_now + h_acc - t0,
                    what,
                });
            }
            self.x = x_acc;
            let modes_before = self.active;
            self.switch_modes(&x_acc);
            fsal = if h_acc == hh && self.active == modes_before {
                Some(k7)
            } else {
                None
            };
            stats.accepted += 1;
            tau = if h_acc == remaining { h } else { tau + h_acc };
            // After an event the accepted piece is shorter than hh; the proposal made for hh
            // stays valid (the error of the shorter piece is smaller).
            self.h_next = proposal;
        }
        self.stats = stats;
        self.t = t0 + h;
        Ok(())
    }

    /// Sets each end's stop mode from the state, counting new contact episodes (a new one once the
    /// piston has separated from that stop by more than [`RELEASE_GAP`]).
    fn switch_modes(&mut self, x: &[f64; N]) {
        for end in [CAP, GLAND] {
            let want = self.stop_wants_active(x, end);
            if want && !self.active[end] && !self.engaged[end] {
                self.contacts = self.contacts.saturating_add(1);
                self.engaged[end] = true;
            }
            self.active[end] = want;
            // an episode ends once the piston has left the stop by more than RELEASE_GAP: a
            // piston resting on the stop that flickers in and out of contact by micrometres is
            // one contact, as the riser side counts the same cap-end limit
            if !want && self.penetration(x, end).0 < -RELEASE_GAP {
                self.engaged[end] = false;
            }
        }
    }
}
