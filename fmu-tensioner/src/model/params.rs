//! Parameters of the DAT model (SI units throughout) and their validation.

use serde::{Deserialize, Serialize};

/// Exchange direction of the tensioner.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Mode {
    /// Kinetic–kinematic (the paper's choice): input rod force, output rod velocity.
    ForceIn,
    /// Kinematic–kinetic: input rod velocity (held over the step), output rod force.
    VelocityIn,
}

/// A parameter set that cannot be simulated: names the field, its value and why (the shape every
/// model of the project shares).
pub use fmi2::ParamError;

/// Every parameter of the DAT model, SI units. `Default` is the reference case of docs/model.md §5.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Params {
    // ---- cylinder geometry ----
    /// Annulus (gland-side) area A_ann [m²]. Default: sized so that `force_start` = 374 kN, see
    /// [`Params::annulus_area_for_static_force`].
    pub a_ann: f64,
    /// Rod diameter [m]; A_rod = π·d²/4, cap area A_cap = A_ann + A_rod.
    pub d_rod: f64,
    /// Stroke S [m]: y ∈ [0, S], y = 0 fully retracted (cap-end stop).
    pub stroke: f64,
    /// Start stroke y0 [m].
    pub y0: f64,
    /// Dead length δ at each end [m].
    pub dead_length: f64,
    /// Piston-and-rod mass m_p [kg].
    pub m_piston: f64,
    /// Interface mass M_int [kg] (docs/model.md §2, mass element). Used in `ForceIn` mode only.
    pub m_interface: f64,
    // ---- LPV circuit (cap side, air) ----
    /// LPV volume [m³]; V_L = V_LPV + A_cap·(y + δ).
    pub v_lpv: f64,
    /// LPV-circuit gas pressure at the start state (y = y0) [Pa].
    pub p_lpv0: f64,
    /// LPV-circuit gas temperature at the start state [K].
    pub t_lpv0: f64,
    /// LPV-circuit wall heat-transfer conductance hA [W/K].
    pub ha_lpv: f64,
    // ---- HPV circuit (gland side: accumulator gas + HPV) ----
    /// HPV volume [m³]; V_H = V_HPV + V_acc,gas.
    pub v_hpv: f64,
    /// HPV-circuit gas pressure at the start state [Pa].
    pub p_hpv0: f64,
    /// HPV-circuit gas temperature at the start state [K].
    pub t_hpv0: f64,
    /// HPV-circuit wall heat-transfer conductance hA [W/K].
    pub ha_hpv: f64,
    // ---- accumulator ----
    /// Accumulator piston area A_acc [m²].
    pub a_acc: f64,
    /// Accumulator gas volume at y0 [m³] (default 1.1·A_ann·y0). Must exceed A_ann·(S − y0) so the
    /// gas volume stays positive at the gland-end stop.
    pub v_acc_gas0: f64,
    /// Linear damper on the accumulator piston c_acc [N·s/m]: Δp = c_acc·ẋ_acc/A_acc.
    pub c_acc: f64,
    // ---- oil and oil line ----
    /// Oil density [kg/m³].
    pub rho_oil: f64,
    /// Oil bulk modulus β [Pa] (used only when `oil_compressible`).
    pub beta_oil: f64,
    /// Switch: annulus pressure as a state with bulk modulus β (default off: incompressible oil).
    pub oil_compressible: bool,
    /// Discharge coefficient of the line orifice and of the ARV.
    pub cd_line: f64,
    /// Line orifice area A_line [m²].
    pub a_line: f64,
    /// Laminar transition flow Q_t of the orifice regularisation [m³/s]:
    /// Δp = ρ·Q·√(Q² + Q_t²)/(2·C_D²·A²), linear for |Q| ≪ Q_t, turbulent Q|Q| for |Q| ≫ Q_t.
    /// Default 3·10⁻⁴ m³/s: an oil velocity of 1 cm/s in the 0.03 m² line (a pipe Reynolds number
    /// of a few tens for a mineral oil, the usual laminar/turbulent transition of a sharp orifice).
    /// In piston terms this is 2.3 mm/s, so the regularisation only matters at a standstill.
    pub q_laminar: f64,
    // ---- anti-recoil valve ----
    /// Switch: the ARV is present (a second orifice in series for flow into the annulus).
    pub arv_enabled: bool,
    /// Closed ARV area A_ARV [m²]. Default: see [`Params::arv_area_for_steady_recoil`].
    pub a_arv: f64,
    /// Time over which the ARV area closes linearly from A_line to A_ARV after the trigger [s].
    pub t_arv_close: f64,
    // ---- end stops (both ends) ----
    /// End-stop stiffness k_s [N/m].
    pub k_stop: f64,
    /// End-stop damping d_s [N·s/m].
    pub d_stop: f64,
    // ---- seal friction ----
    /// Coulomb friction force F_c [N] (smoothed: F_c·tanh(ẏ/v_s)).
    pub f_coulomb: f64,
    /// Velocity scale v_s of the smoothed Coulomb friction [m/s].
    pub v_coulomb: f64,
    /// Viscous friction coefficient [N·s/m].
    pub c_viscous: f64,
    // ---- environment and gas ----
    /// Ambient temperature [K].
    pub t_amb: f64,
    /// Ambient pressure on the rod end [Pa].
    pub p_amb: f64,
    /// Gravitational acceleration [m/s²].
    pub g: f64,
    /// Specific gas constant [J/(kg·K)].
    pub r_gas: f64,
    /// Specific heat at constant volume [J/(kg·K)].
    pub cv_gas: f64,
    // ---- exchange and numerics ----
    /// Exchange direction.
    pub mode: Mode,
    /// Largest internal integration step [s].
    pub h_max: f64,
    /// Relative error tolerance of the adaptive integrator (per step, max norm, see `integrator`).
    pub rel_tol: f64,
}

/// Static wire tension of the reference case [N] (docs/model.md §5: 30 % overpull on ≈ 288 kN).
pub const REFERENCE_STATIC_TENSION: f64 = 374.0e3;
/// Rod force after the disconnect in the reference case [N]: the stack's submerged weight.
pub const REFERENCE_RECOIL_FORCE: f64 = 288.0e3;
/// Recoil velocity the default ARV area is sized to hold [m/s] (negative: retraction).
pub const REFERENCE_ARV_RECOIL_VELOCITY: f64 = -0.5;

impl Default for Params {
    /// The "basic realistic system" of docs/model.md §5.
    ///
    /// `a_ann` comes from [`Params::annulus_area_for_static_force`] with 374 kN:
    /// A_rod = π·0.15²/4 = 0.017 671 m²; m_p·g = 1500·9.806 65 = 14 710.0 N;
    /// (p_L0 − p_amb)·A_rod = (1.05 − 1.01325)·10⁵·0.017 671 = 64.9 N;
    /// A_ann = (374 000 + 14 710.0 + 64.9)/(31.05·10⁵ − 1.05·10⁵) = 388 774.9/3.0·10⁶
    /// = 0.129 592 m² (bore √(4·(A_ann + A_rod)/π) = 0.433 m).
    ///
    /// `v_acc_gas0` = 1.1·A_ann·y0 = 0.213 826 m³.
    ///
    /// `a_arv` comes from [`Params::arv_area_for_steady_recoil`] at 288 kN, −0.5 m/s: ≈ 29 cm²
    /// (the arithmetic is in that function's doc).
    fn default() -> Self {
        let mut p = Params {
            a_ann: 0.125, // replaced below
            d_rod: 0.15,
            stroke: 3.0,
            y0: 1.5,
            dead_length: 0.05,
            m_piston: 1500.0,
            m_interface: 0.0,
            v_lpv: 0.5,
            p_lpv0: 1.05e5,
            t_lpv0: 293.15,
            ha_lpv: 40.0,
            v_hpv: 10.0,
            p_hpv0: 31.05e5,
            t_hpv0: 293.15,
            ha_hpv: 580.0,
            a_acc: 0.5,
            v_acc_gas0: 0.0, // replaced below
            c_acc: 5.0e4,
            rho_oil: 870.0,
            beta_oil: 1.7e9,
            oil_compressible: false,
            cd_line: 0.61,
            a_line: 0.03,
            q_laminar: 3.0e-4,
            arv_enabled: false,
            a_arv: 25.0e-4, // replaced below
            t_arv_close: 0.5,
            k_stop: 1.0e9,
            d_stop: 1.0e6,
            f_coulomb: 3.0e3,
            v_coulomb: 1.0e-3,
            c_viscous: 1.0e4,
            t_amb: 293.15,
            p_amb: 1.01325e5,
            g: 9.80665,
            r_gas: 287.05,
            cv_gas: 718.0,
            mode: Mode::ForceIn,
            h_max: 1.0e-3,
            rel_tol: 1.0e-10,
        };
        p.a_ann = p.annulus_area_for_static_force(REFERENCE_STATIC_TENSION);
        p.v_acc_gas0 = 1.1 * p.a_ann * p.y0;
        p.a_arv =
            p.arv_area_for_steady_recoil(REFERENCE_RECOIL_FORCE, REFERENCE_ARV_RECOIL_VELOCITY);
        p
    }
}

impl Params {
    /// Rod area A_rod = π·d_rod²/4 [m²].
    pub fn a_rod(&self) -> f64 {
        std::f64::consts::PI * self.d_rod * self.d_rod / 4.0
    }

    /// Cap area A_cap = A_ann + A_rod [m²].
    pub fn a_cap(&self) -> f64 {
        self.a_ann + self.a_rod()
    }

    /// The annulus area for which the static rod force at the start state equals `force`:
    /// force = p_H0·A_ann − p_L0·(A_ann + A_rod) + p_amb·A_rod − m_p·g, so
    /// A_ann = (force + m_p·g + (p_L0 − p_amb)·A_rod)/(p_H0 − p_L0).
    pub fn annulus_area_for_static_force(&self, force: f64) -> f64 {
        let a_rod = self.a_rod();
        (force + self.m_piston * self.g + (self.p_lpv0 - self.p_amb) * a_rod)
            / (self.p_hpv0 - self.p_lpv0)
    }

    /// The closed-ARV area that holds a steady retraction at velocity `v` (< 0) at the start stroke
    /// y0 (gas at its start state) under the rod force `f_rod`, with the line orifice, the
    /// accumulator damper and the seal friction in the balance (uses `self.a_ann`, not `a_arv`).
    ///
    /// Steady state (ÿ = 0, M_int = 0): F_cyl = F_rod + m_p·g − F_fric(v), and F_cyl = F_cyl,0 +
    /// A_ann·Δp_total with F_cyl,0 = force_start + m_p·g = 388 710 N. Reference case, v = −0.5 m/s,
    /// Q = A_ann·v = −0.064 796 m³/s:
    /// - F_fric(v) = −3000·tanh(500) − 10⁴·0.5 = −8000 N, so the needed F_cyl = 288 000 + 14 710 + 8000
    ///   = 310 710 N and Δp_total = (310 710 − 388 710)/A_ann = −78 000/0.129 592 = −601 890 Pa;
    /// - line orifice: ρ/(2·C_D²·A_line²) = 870/(2·0.61²·0.03²) = 1.2989·10⁶ Pa·s²/m⁶, times
    ///   Q·√(Q² + Q_t²) = −4.1987·10⁻³ m⁶/s²: −5 454 Pa;
    /// - accumulator damper: c_acc·Q/A_acc² = 5·10⁴·(−0.064 796)/0.25 = −12 959 Pa;
    /// - ARV: −601 890 + 5 454 + 12 959 = −583 477 Pa = ρ·Q·|Q|/(2·C_D²·A_ARV²) (its one-sided
    ///   weight is 1 − 10⁻⁵ here), so A_ARV = |Q|·√(ρ/(2·C_D²·583 477)) = 0.064 796·0.044 76
    ///   = 2.90·10⁻³ m² ≈ 29 cm² (the first hand estimate of ≈ 25 cm², docs/model.md §5, was a rough figure).
    ///
    /// Returns NaN when no positive area can do it (the other losses already exceed the need).
    pub fn arv_area_for_steady_recoil(&self, f_rod: f64, v: f64) -> f64 {
        let a_rod = self.a_rod();
        let f_cyl0 =
            self.p_hpv0 * self.a_ann - self.p_lpv0 * (self.a_ann + a_rod) + self.p_amb * a_rod;
        let f_fric = self.f_coulomb * (v / self.v_coulomb).tanh() + self.c_viscous * v;
        let f_cyl_needed = f_rod + self.m_piston * self.g - f_fric;
        let dp_needed = (f_cyl_needed - f_cyl0) / self.a_ann;
        let q = self.a_ann * v;
        let k_line = orifice_coefficient(self.rho_oil, self.cd_line, self.a_line);
        let dp_other =
            k_line * reg_sq(q, self.q_laminar) + self.c_acc * q / (self.a_acc * self.a_acc);
        let dp_arv = dp_needed - dp_other;
        let shape = reg_sq_inflow(q, self.q_laminar);
        // dp_arv = k_arv·shape with k_arv = ρ/(2·C_D²·A²) > 0; both negative for inflow.
        let k_arv = dp_arv / shape;
        if !(k_arv > 0.0) || !k_arv.is_finite() {
            return f64::NAN;
        }
        (self.rho_oil / (2.0 * self.cd_line * self.cd_line * k_arv)).sqrt()
    }

    /// Checks every field; the error names the first bad field and says why.
    pub fn validate(&self) -> Result<(), ParamError> {
        fn err(field: &'static str, value: f64, reason: &str) -> Result<(), ParamError> {
            Err(ParamError::with_value(field, value, reason))
        }
        let positive: [(&'static str, f64); 26] = [
            ("a_ann", self.a_ann),
            ("d_rod", self.d_rod),
            ("stroke", self.stroke),
            ("m_piston", self.m_piston),
            ("v_lpv", self.v_lpv),
            ("p_lpv0", self.p_lpv0),
            ("t_lpv0", self.t_lpv0),
            ("p_hpv0", self.p_hpv0),
            ("t_hpv0", self.t_hpv0),
            ("a_acc", self.a_acc),
            ("v_acc_gas0", self.v_acc_gas0),
            ("rho_oil", self.rho_oil),
            ("beta_oil", self.beta_oil),
            ("cd_line", self.cd_line),
            ("a_line", self.a_line),
            ("q_laminar", self.q_laminar),
            ("a_arv", self.a_arv),
            ("t_arv_close", self.t_arv_close),
            ("k_stop", self.k_stop),
            ("v_coulomb", self.v_coulomb),
            ("t_amb", self.t_amb),
            ("r_gas", self.r_gas),
            ("cv_gas", self.cv_gas),
            ("h_max", self.h_max),
            ("rel_tol", self.rel_tol),
            ("g", self.g.abs().max(f64::MIN_POSITIVE)), // sign of g checked below
        ];
        for (name, v) in positive {
            if !v.is_finite() {
                return err(name, v, "must be a finite number");
            }
            if !(v > 0.0) {
                return err(name, v, "must be > 0");
            }
        }
        let non_negative: [(&'static str, f64); 9] = [
            ("dead_length", self.dead_length),
            ("m_interface", self.m_interface),
            ("ha_lpv", self.ha_lpv),
            ("ha_hpv", self.ha_hpv),
            ("v_hpv", self.v_hpv),
            ("c_acc", self.c_acc),
            ("d_stop", self.d_stop),
            ("f_coulomb", self.f_coulomb),
            ("c_viscous", self.c_viscous),
        ];
        for (name, v) in non_negative {
            if !v.is_finite() {
                return err(name, v, "must be a finite number");
            }
            if !(v >= 0.0) {
                return err(name, v, "must be >= 0");
            }
        }
        if !self.g.is_finite() || self.g < 0.0 {
            return err(
                "g",
                self.g,
                "must be a finite number >= 0 (gravity points down, -z)",
            );
        }
        if !self.p_amb.is_finite() || self.p_amb < 0.0 {
            return err("p_amb", self.p_amb, "must be a finite number >= 0");
        }
        if !(self.y0 >= 0.0 && self.y0 <= self.stroke) {
            return err("y0", self.y0, "start stroke must lie in [0, stroke]");
        }
        let v_acc_min = self.v_acc_gas0 - self.a_ann * (self.stroke - self.y0);
        if !(self.v_hpv + v_acc_min > 0.0) {
            return err(
                "v_acc_gas0",
                self.v_acc_gas0,
                "the HPV-circuit gas volume v_hpv + v_acc_gas0 - a_ann*(stroke - y0) at the gland-end stop must stay > 0: increase v_acc_gas0 or v_hpv",
            );
        }
        if !(self.v_acc_gas0 - self.a_ann * (self.stroke - self.y0) > 0.0) {
            return err(
                "v_acc_gas0",
                self.v_acc_gas0,
                "the accumulator would run out of gas before the gland-end stop: need v_acc_gas0 > a_ann*(stroke - y0)",
            );
        }
        if self.rel_tol > 1.0e-3 {
            return err(
                "rel_tol",
                self.rel_tol,
                "must be <= 1e-3 (a looser tolerance is not meaningful)",
            );
        }
        if self.h_max > 1.0 {
            return err("h_max", self.h_max, "must be <= 1 s");
        }
        Ok(())
    }
}

/// ρ/(2·C_D²·A²): the turbulent orifice coefficient [Pa·s²/m⁶].
pub(crate) fn orifice_coefficient(rho: f64, cd: f64, area: f64) -> f64 {
    rho / (2.0 * cd * cd * area * area)
}

/// Regularised Q·|Q|: Q·√(Q² + Q_t²). Smooth (C^∞), odd, monotone; linear with slope Q_t near 0.
#[inline]
pub(crate) fn reg_sq(q: f64, qt: f64) -> f64 {
    q * (q * q + qt * qt).sqrt()
}

/// One-sided (inflow, Q < 0) regularised Q·|Q| for the ARV: reg_sq(Q)·w(Q) with the smooth weight
/// w = ½(1 − Q/√(Q² + Q_t²)) (1 for Q ≪ −Q_t, 0 for Q ≫ Q_t). Simplifies to ½·Q·(s − Q) with
/// s = √(Q² + Q_t²): zero at Q = 0, monotone (derivative (s − Q)²/(2s) ≥ 0), → −Q² for inflow and
/// → Q_t²/4 (negligible) for outflow.
#[inline]
pub(crate) fn reg_sq_inflow(q: f64, qt: f64) -> f64 {
    let s = (q * q + qt * qt).sqrt();
    0.5 * q * (s - q)
}
