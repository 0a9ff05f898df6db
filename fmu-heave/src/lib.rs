#![deny(unsafe_op_in_unsafe_fn)]
//! `heave_source`: a signal source FMU, a regular heave motion of the platform with a smooth
//! start, and a force that follows it, to drive the `dat_tensioner` FMU alone in another tool
//! (connect `heave.accel` to `platform.accel_z` and `force` to `rod.force`).
//!
//! z(t) = r(t)·A·sin(ω·(t − t_r) + φ) with ω = 2π/T and the ramp r(t) = ½·(1 − cos(π·s)),
//! s = (t − t_r)/D clamped to [0, 1] (r = 1 for D = 0); the velocity and the acceleration are
//! the exact derivatives; force = F_mean + k·z. Every output is a function of the time alone,
//! evaluated at the communication point (no integration, no inputs).

pub mod fmu;

use fmi2::ParamError;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// The parameters (SI units).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Params {
    pub amplitude: f64,
    pub period: f64,
    pub phase: f64,
    pub ramp_start: f64,
    pub ramp_duration: f64,
    pub force_mean: f64,
    pub force_stiffness: f64,
}

impl Default for Params {
    /// 1 m at 10 s from 0 s on, ramped in over 8 s (the scenarios' start); the force around the
    /// tensioner's 374 kN static set point.
    fn default() -> Self {
        Params { amplitude: 1.0, period: 10.0, phase: 0.0, ramp_start: 0.0, ramp_duration: 8.0, force_mean: 374e3, force_stiffness: 0.0 }
    }
}

/// No inputs.
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize)]
pub struct Inputs {}

#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Outputs {
    pub z: f64,
    pub velocity: f64,
    pub accel: f64,
    pub force: f64,
}

/// The source at time `t`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Heave {
    p: Params,
    t: f64,
}

impl Heave {
    /// The source at `t_start`; every parameter finite, the period positive, the ramp not negative.
    pub fn new(p: Params, t_start: f64) -> Result<Self, ParamError> {
        for (field, v) in [
            ("amplitude", p.amplitude),
            ("period", p.period),
            ("phase", p.phase),
            ("ramp_start", p.ramp_start),
            ("ramp_duration", p.ramp_duration),
            ("force_mean", p.force_mean),
            ("force_stiffness", p.force_stiffness),
        ] {
            if !v.is_finite() {
                return Err(ParamError::with_value(field, v, "must be finite"));
            }
        }
        if p.period <= 0.0 {
            return Err(ParamError::with_value("period", p.period, "must be positive"));
        }
        if p.ramp_duration < 0.0 {
            return Err(ParamError::with_value("ramp_duration", p.ramp_duration, "cannot be negative"));
        }
        Ok(Heave { p, t: t_start })
    }

    pub fn time(&self) -> f64 {
        self.t
    }

    /// Advance to `t + h`.
    pub fn step(&mut self, t: f64, h: f64) {
        self.t = t + h;
    }

    /// z, ż, z̈ and the force at the current time.
    pub fn outputs(&self) -> Outputs {
        let p = &self.p;
        let w = 2.0 * PI / p.period;
        let tau = self.t - p.ramp_start;
        let arg = w * tau + p.phase;
        let (a0, a1, a2) = (p.amplitude * arg.sin(), p.amplitude * w * arg.cos(), -p.amplitude * w * w * arg.sin());
        let (r0, r1, r2) = if p.ramp_duration == 0.0 || tau >= p.ramp_duration {
            (1.0, 0.0, 0.0)
        } else if tau <= 0.0 {
            (0.0, 0.0, 0.0)
        } else {
            let c = PI / p.ramp_duration;
            (0.5 * (1.0 - (c * tau).cos()), 0.5 * c * (c * tau).sin(), 0.5 * c * c * (c * tau).cos())
        };
        let z = r0 * a0;
        Outputs { z, velocity: r1 * a0 + r0 * a1, accel: r2 * a0 + 2.0 * r1 * a1 + r0 * a2, force: p.force_mean + p.force_stiffness * z }
    }

    /// The frequency 1/T of the motion [Hz] (the calculated parameter `heave.frequency`).
    pub fn frequency(&self) -> f64 {
        1.0 / self.p.period
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn after_the_ramp_the_motion_is_the_sine_and_its_derivatives() {
        let p = Params { amplitude: 2.0, period: 8.0, phase: 0.3, ramp_start: 0.0, ramp_duration: 4.0, force_mean: 1e5, force_stiffness: 1e3 };
        let mut m = Heave::new(p.clone(), 0.0).unwrap();
        m.step(0.0, 5.0);
        let o = m.outputs();
        let w = 2.0 * PI / 8.0;
        let arg = w * 5.0 + 0.3;
        assert!((o.z - 2.0 * arg.sin()).abs() < 1e-12);
        assert!((o.velocity - 2.0 * w * arg.cos()).abs() < 1e-12);
        assert!((o.accel + 2.0 * w * w * arg.sin()).abs() < 1e-12);
        assert!((o.force - (1e5 + 1e3 * o.z)).abs() < 1e-9);
    }

    #[test]
    fn velocity_and_acceleration_are_the_derivatives_inside_the_ramp() {
        let m = |t: f64| {
            let mut h = Heave::new(Params::default(), -8.0).unwrap();
            h.step(t, 0.0);
            h.outputs()
        };
        let (t, d) = (-5.0, 1e-5);
        let (a, b, c) = (m(t - d), m(t), m(t + d));
        assert!(((c.z - a.z) / (2.0 * d) - b.velocity).abs() < 1e-8);
        assert!(((c.velocity - a.velocity) / (2.0 * d) - b.accel).abs() < 1e-7);
        assert_eq!(m(-9.0), Outputs { force: 374e3, ..Outputs::default() });
    }

    #[test]
    fn a_non_positive_period_is_refused_naming_the_field() {
        let e = Heave::new(Params { period: 0.0, ..Params::default() }, 0.0).unwrap_err();
        assert_eq!((e.field.as_str(), e.value), ("period", Some(0.0)));
    }
}
