//! The parameters of the `riser_platform` model and their checks: the integer-coded choices,
//! [`Params`] with the reference case as its `Default` (docs/reference-case.md), and
//! [`Params::validate`], which gives every parameter a plausible range.

// `!(x > 0.0)` is used on purpose: it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use crate::mooring::MooringParams;
use crate::platform::SparParams;
use crate::riser::RiserProps;
use crate::system::*;
use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum CouplingMode {
    /// input payout rate, output tension (default, kinetic–kinematic)
    PayoutRate,
    /// input wire force, output rod extension velocity (kinematic–kinetic)
    Force,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum PayoutMode {
    /// L_w = L_w0 + ∫ rate dt
    Rate,
    /// L_w = L_w0 + payout_in + rate·(t − t_comm)
    DriftFree,
}

/// When the LMRP is released: at `t_disconnect`, or at the first instant after it at which the
/// platform's heave reaches a phase of its motion (from the heave velocity v and acceleration a at
/// the internal steps). Defined on the platform's own heave, so it means the same in regular and
/// irregular seas.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum ReleasePhase {
    /// at `t_disconnect` itself
    AtTime,
    /// heave crest: v changes from rising to falling
    Crest,
    /// heave trough: v changes from falling to rising
    Trough,
    /// mid-rise: the fastest rise, a changes sign from + to − while v > 0
    MidRise,
    /// mid-fall: the fastest fall, a changes sign from − to + while v < 0
    MidFall,
}

impl ReleasePhase {
    /// Whether the heave passed this phase between the previous (v, a) and the present one.
    pub fn reached(self, prev: [f64; 2], now: [f64; 2]) -> bool {
        let ([v0, a0], [v1, a1]) = (prev, now);
        match self {
            ReleasePhase::AtTime => true,
            ReleasePhase::Crest => v0 > 0.0 && v1 <= 0.0,
            ReleasePhase::Trough => v0 < 0.0 && v1 >= 0.0,
            ReleasePhase::MidRise => a0 > 0.0 && a1 <= 0.0 && v1 > 0.0,
            ReleasePhase::MidFall => a0 < 0.0 && a1 >= 0.0 && v1 < 0.0,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum SeaKind {
    Calm,
    Regular,
    Jonswap,
}

/// All parameters, SI units. Defaults: docs/model.md §5 reference case in calm water.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Params {
    pub rho: f64,
    pub g: f64,
    pub depth: f64,
    /// ambient temperature [K] (not used by the mechanics; shared with the tensioner)
    pub t_amb: f64,
    pub sea: SeaKind,
    pub wave_height: f64,
    pub wave_period: f64,
    pub wave_phase: f64,
    pub hs: f64,
    pub tp: f64,
    pub gamma: f64,
    pub seed: u64,
    pub n_components: usize,
    pub ramp_start: f64,
    pub ramp_duration: f64,
    /// current at MWL, linear to 0 at the seabed [m/s]
    pub current_surface: f64,
    pub riser_od: f64,
    pub riser_wall: f64,
    pub riser_e: f64,
    pub riser_density: f64,
    /// LFJ (bottom node) height at rest [m]
    pub z_lfj: f64,
    /// tension ring (top node) height at rest [m]
    pub z_top: f64,
    pub n_segments: usize,
    pub riser_cd: f64,
    pub riser_ca: f64,
    pub riser_cd_axial: f64,
    /// axial structural damping, fraction of a segment's critical damping (acts on the highest,
    /// segment-scale modes; about 0.2 % of critical at the first axial mode)
    pub riser_damping_ratio: f64,
    /// structural damping of the first axial mode of the hung-off stack, fraction of critical
    /// (a dashpot along the riser chord, sized on that mode; see `axial_mode`)
    pub riser_axial_damping: f64,
    /// density of the riser's contents [kg/m³] (drilling mud; = rho: sea water)
    pub mud_density: f64,
    /// level of the contents while latched [m above MWL] (0 with sea water: free-flooding)
    pub mud_level: f64,
    /// drainage path through the LMRP after the release: area [m²] and discharge coefficient
    pub mud_orifice_area: f64,
    pub mud_cd: f64,
    pub lmrp_mass: f64,
    pub lmrp_volume: f64,
    pub lmrp_height: f64,
    pub lmrp_ca: f64,
    pub lmrp_cda_vertical: f64,
    pub lmrp_cda_lateral: f64,
    /// LMRP–BOP contact stiffness after the release [N/m]
    pub bop_stiffness: f64,
    /// LMRP–BOP coefficient of restitution of the LMRP alone (with added mass) on the contact
    pub bop_restitution: f64,
    /// N·m/rad
    pub ufj_stiffness: f64,
    /// N·m/rad
    pub lfj_stiffness: f64,
    pub spar_diameter: f64,
    pub spar_draft: f64,
    pub spar_freeboard: f64,
    pub spar_zg: f64,
    pub spar_kyy: f64,
    pub spar_cd: f64,
    pub spar_ca: f64,
    pub spar_ca_end: f64,
    pub spar_cd_end: f64,
    /// additional linear heave damping, fraction of critical (see `SparParams`)
    pub spar_heave_damping: f64,
    pub spar_strips: usize,
    /// mooring spread; its rho, g and depth are overridden by the values above
    pub mooring: MooringParams,
    /// cylinder attachment height in the body frame [m]
    pub z_attachment: f64,
    pub closed_length: f64,
    pub stroke: f64,
    pub y0: f64,
    pub wire_ea: f64,
    pub wire_damping: f64,
    pub tension_start: f64,
    pub endstop_k: f64,
    pub endstop_d: f64,
    pub guide_stiffness: f64,
    pub guide_damping: f64,
    pub t_disconnect: f64,
    /// the release at `t_disconnect` or at a phase of the heave after it
    pub release_phase: ReleasePhase,
    pub coupling: CouplingMode,
    pub payout_mode: PayoutMode,
    /// internal step [s], 0 = automatic
    pub dt_internal: f64,
    /// sampling interval of the fluid kinematics [s]
    pub fluid_dt: f64,
    /// interval between mooring solves (first-order Taylor model in between) [s]
    pub mooring_dt: f64,
}

impl Default for Params {
    fn default() -> Self {
        let deg = 180.0 / std::f64::consts::PI;
        Params {
            rho: 1025.0,
            g: 9.80665,
            depth: 100.0,
            t_amb: 293.15,
            sea: SeaKind::Calm,
            wave_height: 2.0,
            wave_period: 10.0,
            wave_phase: 0.0,
            hs: 2.0,
            tp: 10.0,
            gamma: 3.3,
            seed: 1,
            n_components: 100,
            ramp_start: 0.0,
            ramp_duration: 8.0,
            current_surface: 0.0,
            riser_od: 0.4064,
            riser_wall: 0.0159,
            riser_e: 207e9,
            riser_density: 7850.0,
            z_lfj: -85.0,
            z_top: 5.0,
            n_segments: 30,
            riser_cd: 1.2,
            riser_ca: 1.0,
            riser_cd_axial: 0.008,
            riser_damping_ratio: 0.05,
            riser_axial_damping: 0.01,
            mud_density: 1025.0,
            mud_level: 0.0,
            mud_orifice_area: 0.02,
            mud_cd: 0.6,
            lmrp_mass: 20_000.0,
            lmrp_volume: 2.55,
            lmrp_height: 5.0,
            lmrp_ca: 1.0,
            lmrp_cda_vertical: 6.0,
            lmrp_cda_lateral: 6.0,
            bop_stiffness: 1e8,
            bop_restitution: 0.5,
            ufj_stiffness: 10e3 * deg,
            lfj_stiffness: 10e3 * deg,
            spar_diameter: 10.0,
            spar_draft: 12.0,
            spar_freeboard: 11.0,
            spar_zg: -10.0,
            spar_kyy: 5.0,
            spar_cd: 0.8,
            spar_ca: 1.0,
            spar_ca_end: 0.6,
            spar_cd_end: 0.6,
            spar_heave_damping: 0.1,
            spar_strips: 12,
            mooring: MooringParams::default(),
            z_attachment: 10.5,
            closed_length: 4.0,
            stroke: 3.0,
            y0: 1.5,
            wire_ea: 1e8,
            wire_damping: 2e4,
            tension_start: 374e3,
            endstop_k: 1e9,
            endstop_d: 1e6,
            guide_stiffness: 1e8,
            guide_damping: 3e4,
            t_disconnect: 28.0,
            release_phase: ReleasePhase::AtTime,
            coupling: CouplingMode::PayoutRate,
            payout_mode: PayoutMode::Rate,
            dt_internal: 0.0,
            fluid_dt: 0.01,
            mooring_dt: 0.05,
        }
    }
}

/// A bound for a message: plain for ordinary magnitudes, exponent form otherwise.
pub(crate) fn num(x: f64) -> String {
    if x == 0.0 || (1e-3..1e6).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

impl Params {
    /// Check every field; the error names the field and why. Besides finiteness, every parameter
    /// has a physically plausible range: values far outside it (zero masses, 1e300 stiffnesses,
    /// denormal steps) would make the explicit integration need an absurd number of internal steps
    /// or blow up. The ranges are wide: the reference case sits well inside every one.
    pub fn validate(&self) -> Result<(), ParamError> {
        // (field, value, lower, upper, unit): lower < value ≤ upper
        let positive: [(&str, f64, f64, &str); 18] = [
            ("riser_od", self.riser_od, 5.0, "m"),
            ("riser_wall", self.riser_wall, 1.0, "m"),
            ("lmrp_height", self.lmrp_height, 100.0, "m"),
            ("spar_diameter", self.spar_diameter, 200.0, "m"),
            ("spar_draft", self.spar_draft, 1000.0, "m"),
            ("spar_freeboard", self.spar_freeboard, 200.0, "m"),
            ("spar_kyy", self.spar_kyy, 1000.0, "m"),
            ("z_attachment", self.z_attachment, 1000.0, "m"),
            ("closed_length", self.closed_length, 100.0, "m"),
            ("stroke", self.stroke, 50.0, "m"),
            ("tension_start", self.tension_start, 1e8, "N"),
            ("endstop_k", self.endstop_k, 1e12, "N/m"),
            ("guide_stiffness", self.guide_stiffness, 1e12, "N/m"),
            ("bop_stiffness", self.bop_stiffness, 1e11, "N/m"),
            ("gamma", self.gamma, 20.0, ""),
            ("mooring.anchor_radius", self.mooring.anchor_radius, 1e5, "m"),
            ("mooring.length", self.mooring.length, 1e5, "m"),
            ("mooring.steel_density", self.mooring.steel_density, 25000.0, "kg/m3"),
        ];
        for (name, v, hi, unit) in positive {
            if !(v.is_finite() && v > 0.0 && v <= hi) {
                return Err(perr(name, format!("= {} must be finite, > 0 and ≤ {} {unit}", num(v), num(hi)).trim_end()));
            }
        }
        // (field, value, lower, upper, unit): lower ≤ value ≤ upper
        let ranges: [(&str, f64, f64, f64, &str); 49] = [
            ("rho", self.rho, 500.0, 2000.0, "kg/m3"),
            ("riser_density", self.riser_density, 100.0, 25000.0, "kg/m3"),
            ("lmrp_mass", self.lmrp_mass, 100.0, 1e7, "kg"),
            ("mooring.mass_per_length", self.mooring.mass_per_length, 0.1, 1e4, "kg/m"),
            ("wave_height", self.wave_height, 0.0, 50.0, "m"),
            ("hs", self.hs, 0.0, 30.0, "m"),
            ("lmrp_volume", self.lmrp_volume, 0.0, 1e4, "m3"),
            ("lmrp_cda_vertical", self.lmrp_cda_vertical, 0.0, 1e4, "m2"),
            ("lmrp_cda_lateral", self.lmrp_cda_lateral, 0.0, 1e4, "m2"),
            ("g", self.g, 1.0, 30.0, "m/s2"),
            ("depth", self.depth, 1.0, 12000.0, "m"),
            ("wave_period", self.wave_period, 0.5, 100.0, "s"),
            ("tp", self.tp, 0.5, 100.0, "s"),
            ("ramp_duration", self.ramp_duration, 0.0, 1e6, "s"),
            ("current_surface", self.current_surface, -10.0, 10.0, "m/s"),
            ("riser_e", self.riser_e, 1e9, 1e12, "Pa"),
            ("riser_cd", self.riser_cd, 0.0, 10.0, ""),
            ("riser_ca", self.riser_ca, 0.0, 10.0, ""),
            ("riser_cd_axial", self.riser_cd_axial, 0.0, 10.0, ""),
            ("riser_damping_ratio", self.riser_damping_ratio, 0.0, 1.0, ""),
            ("riser_axial_damping", self.riser_axial_damping, 0.0, 0.5, ""),
            ("mud_density", self.mud_density, 500.0, 3000.0, "kg/m3"),
            ("mud_orifice_area", self.mud_orifice_area, 1e-5, 10.0, "m2"),
            ("mud_cd", self.mud_cd, 0.05, 1.0, ""),
            ("lmrp_ca", self.lmrp_ca, 0.0, 10.0, ""),
            ("ufj_stiffness", self.ufj_stiffness, 0.0, 1e10, "N.m/rad"),
            ("lfj_stiffness", self.lfj_stiffness, 0.0, 1e10, "N.m/rad"),
            ("spar_zg", self.spar_zg, -1000.0, 1000.0, "m"),
            ("spar_cd", self.spar_cd, 0.0, 10.0, ""),
            ("spar_ca", self.spar_ca, 0.0, 10.0, ""),
            ("spar_ca_end", self.spar_ca_end, 0.0, 10.0, ""),
            ("spar_cd_end", self.spar_cd_end, 0.0, 10.0, ""),
            ("spar_heave_damping", self.spar_heave_damping, 0.0, 1.0, ""),
            ("wire_ea", self.wire_ea, 1e5, 1e12, "N"),
            ("wire_damping", self.wire_damping, 0.0, 1e8, "N.s/m"),
            ("endstop_d", self.endstop_d, 0.0, 1e9, "N.s/m"),
            ("guide_damping", self.guide_damping, 0.0, 1e8, "N.s/m"),
            ("z_lfj", self.z_lfj, -12000.0, 1000.0, "m"),
            ("z_top", self.z_top, -12000.0, 1000.0, "m"),
            ("y0", self.y0, 0.0, 50.0, "m"),
            ("fluid_dt", self.fluid_dt, 1e-3, 1.0, "s"),
            ("mooring_dt", self.mooring_dt, 1e-3, 10.0, "s"),
            ("mooring.ea", self.mooring.ea, 1e5, 1e12, "N"),
            ("mooring.fairlead_radius", self.mooring.fairlead_radius, 0.0, 1000.0, "m"),
            ("mooring.fairlead_z", self.mooring.fairlead_z, -12000.0, 1000.0, "m"),
            ("mooring.azimuth0", self.mooring.azimuth0, -1000.0, 1000.0, "rad"),
            ("wave_phase", self.wave_phase, -1e6, 1e6, "rad"),
            ("ramp_start", self.ramp_start, -1e9, 1e9, "s"),
            ("t_amb", self.t_amb, 0.0, 1000.0, "K"),
        ];
        for (name, v, lo, hi, unit) in ranges {
            if !(v.is_finite() && v >= lo && v <= hi) {
                return Err(perr(name, format!("= {} must be finite and lie in [{}, {}] {unit}", num(v), num(lo), num(hi)).trim_end()));
            }
        }
        if crate::bop::damping_ratio_for(self.bop_restitution).is_none() {
            return Err(perr(
                "bop_restitution",
                format!(
                    "= {} must lie in [{:.3}, 1] (1 = elastic; below {:.3} the contact would be overdamped)",
                    num(self.bop_restitution),
                    crate::bop::restitution(crate::bop::ZETA_MAX),
                    crate::bop::restitution(crate::bop::ZETA_MAX)
                ),
            ));
        }
        if self.release_phase != ReleasePhase::AtTime && self.sea == SeaKind::Calm {
            return Err(perr("release_phase", "a release at a phase of the heave needs waves (waves.kind 1 or 2); in calm water use 0 (at disconnect.time)"));
        }
        if self.t_disconnect.is_nan() {
            return Err(perr("t_disconnect", "is NaN (use +inf for no timed disconnect)"));
        }
        if !(self.dt_internal == 0.0 || (self.dt_internal >= DT_INTERNAL_MIN && self.dt_internal <= DT_INTERNAL_MAX)) {
            return Err(perr(
                "dt_internal",
                format!(
                    "= {:e} s must be 0 (automatic from the stability bound) or lie in [{:e}, {}] s",
                    self.dt_internal, DT_INTERNAL_MIN, DT_INTERNAL_MAX
                ),
            ));
        }
        if self.tension_start / self.wire_ea > MAX_WIRE_STRAIN {
            return Err(perr(
                "wire_ea",
                format!(
                    "= {} N stretches the wire by {:.1} % at tension_start = {} N; it must be at least {} N (strain ≤ {} %)",
                    self.wire_ea,
                    100.0 * self.tension_start / self.wire_ea,
                    self.tension_start,
                    self.tension_start / MAX_WIRE_STRAIN,
                    100.0 * MAX_WIRE_STRAIN
                ),
            ));
        }
        if 2.0 * self.riser_wall >= self.riser_od {
            return Err(perr("riser_wall", format!("= {} m must be less than half the outer diameter {} m", self.riser_wall, self.riser_od)));
        }
        if !(2..=2000).contains(&self.n_segments) {
            return Err(perr("n_segments", format!("= {} must lie in [2, 2000]", self.n_segments)));
        }
        if !(1..=1000).contains(&self.spar_strips) {
            return Err(perr("spar_strips", format!("= {} must lie in [1, 1000]", self.spar_strips)));
        }
        if !(1..=64).contains(&self.mooring.n_lines) {
            return Err(perr("mooring.n_lines", format!("= {} must lie in [1, 64]", self.mooring.n_lines)));
        }
        if self.sea == SeaKind::Jonswap && !(1..=5000).contains(&self.n_components) {
            return Err(perr("n_components", format!("= {} must lie in [1, 5000]", self.n_components)));
        }
        if self.sea == SeaKind::Jonswap && self.gamma < 1.0 {
            return Err(perr("gamma", format!("= {} must be ≥ 1", self.gamma)));
        }
        if !(self.z_top > self.z_lfj) {
            return Err(perr("z_top", format!("= {} m must be above z_lfj = {} m", self.z_top, self.z_lfj)));
        }
        if !(self.z_lfj - self.lmrp_height > -self.depth) {
            return Err(perr("z_lfj", format!("the BOP top z_lfj − lmrp_height = {} m must be above the seabed at −{} m", self.z_lfj - self.lmrp_height, self.depth)));
        }
        if !(self.y0 >= 0.0 && self.y0 <= self.stroke) {
            return Err(perr("y0", format!("= {} m must lie in [0, stroke = {} m]", self.y0, self.stroke)));
        }
        let gap = self.z_attachment - self.z_top - (self.closed_length + self.y0);
        if gap.abs() > 1e-6 {
            return Err(perr(
                "z_top",
                format!(
                    "the attachment–ring distance z_attachment − z_top = {} m must equal closed_length + y0 = {} m",
                    self.z_attachment - self.z_top,
                    self.closed_length + self.y0
                ),
            ));
        }
        if !(self.z_top < self.z_attachment) {
            return Err(perr("z_attachment", "must be above the tension ring"));
        }
        if !(self.mud_level.is_finite() && self.mud_level >= self.z_lfj && self.mud_level <= self.z_top) {
            return Err(perr("mud_level", format!("= {} m must lie between the LFJ z_lfj = {} m and the ring z_top = {} m", num(self.mud_level), self.z_lfj, self.z_top)));
        }
        if !(self.spar_draft < self.depth) {
            return Err(perr("spar_draft", format!("= {} m must be less than the depth {} m", self.spar_draft, self.depth)));
        }
        Ok(())
    }

    pub(crate) fn riser_props(&self) -> RiserProps {
        RiserProps {
            od: self.riser_od,
            wall: self.riser_wall,
            e: self.riser_e,
            density: self.riser_density,
            rho: self.rho,
            g: self.g,
            cd: self.riser_cd,
            ca: self.riser_ca,
            cd_axial: self.riser_cd_axial,
            damping_ratio: self.riser_damping_ratio,
            bending: true,
        }
    }

    pub(crate) fn spar_params(&self) -> SparParams {
        SparParams {
            diameter: self.spar_diameter,
            draft: self.spar_draft,
            freeboard: self.spar_freeboard,
            zg: self.spar_zg,
            kyy: self.spar_kyy,
            cd: self.spar_cd,
            ca: self.spar_ca,
            ca_end: self.spar_ca_end,
            cd_end: self.spar_cd_end,
            heave_damping_ratio: self.spar_heave_damping,
            rho: self.rho,
            g: self.g,
            n_strips: self.spar_strips,
        }
    }
}
