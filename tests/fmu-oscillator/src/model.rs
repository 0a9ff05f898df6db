//! Linear mass–spring–damper, integrated exactly over each communication step.
//!
//! Two modes:
//! - [`Mode::Force`]: input `force` acts on the mass; outputs position, velocity, acceleration.
//!   m·ẍ = −k·x − d·ẋ + F.
//! - [`Mode::Coupler`]: the mass carries a coupling spring (kc, dc) whose far end moves with the
//!   input velocity u. Elongation e obeys ė = u − ẋ; the spring pushes this mass with
//!   kc·e + dc·(u − ẋ) and the far body with the opposite force, reported as output `port.force`.
//!   m·ẍ = −k·x − d·ẋ + kc·e + dc·(u − ẋ).
//!
//! Over a step the input is a polynomial u(t_n + s) = u0 + u1·s + u2·s²/2 (value and the
//! derivatives set with fmi2SetRealInputDerivatives). State and input polynomial together form
//! the linear autonomous system ż = M·z, so z(t_n + h) = exp(M·h)·z(t_n) exactly; the matrix
//! exponential is computed by scaling and squaring with a Taylor series to round-off.

use serde::{Deserialize, Serialize};

/// Which side of a force/velocity exchange the oscillator plays.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Mode {
    /// Force in, kinematics out.
    Force,
    /// Velocity in, force out (a coupling spring between the input motion and this mass).
    Coupler,
}

/// Parameters (SI units).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Params {
    pub mass: f64,
    pub stiffness: f64,
    pub damping: f64,
    pub x0: f64,
    pub v0: f64,
    pub mode: Mode,
    pub coupling_stiffness: f64,
    pub coupling_damping: f64,
    pub e0: f64,
    /// A step that ends after this time fails (for testing a master's failure handling).
    pub fail_time: f64,
    /// An unused flag (a Boolean parameter for tests).
    pub verbose: bool,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            mass: 1.0,
            stiffness: 1.0,
            damping: 0.0,
            x0: 0.0,
            v0: 0.0,
            mode: Mode::Force,
            coupling_stiffness: 0.0,
            coupling_damping: 0.0,
            e0: 0.0,
            fail_time: 1e300,
            verbose: false,
        }
    }
}

/// Errors from the model's step.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// An argument is out of range; the string says which and why.
    #[error("{0}")]
    BadParameter(String),
    /// The configured failure time was reached.
    #[error("configured failure at t = {0} s (parameter fail_time)")]
    Failure(f64),
}

/// The oscillator state: position, velocity and coupling-spring elongation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Oscillator {
    pub params: Params,
    pub x: f64,
    pub v: f64,
    pub e: f64,
    /// Input value and its first two time derivatives at the start of the next step.
    pub input: [f64; 3],
}

/// Dense square matrix helpers (row-major, n×n) for the tiny systems here.
fn matmul(a: &[f64], b: &[f64], n: usize) -> Vec<f64> {
    let mut c = vec![0.0; n * n];
    for i in 0..n {
        for k in 0..n {
            let aik = a[i * n + k];
            if aik == 0.0 {
                continue;
            }
            for j in 0..n {
                c[i * n + j] += aik * b[k * n + j];
            }
        }
    }
    c
}

/// exp(A) for a small dense n×n matrix (row-major) by scaling and squaring: A is scaled by 2^-s
/// so that ‖A‖∞·2^-s ≤ 1/2, the Taylor series is summed until the terms fall below round-off
/// (at most 30 terms, error < 0.5^30/30! relative), then squared s times.
pub fn expm(a: &[f64], n: usize) -> Vec<f64> {
    let norm = (0..n)
        .map(|i| (0..n).map(|j| a[i * n + j].abs()).sum::<f64>())
        .fold(0.0_f64, f64::max);
    let mut s = 0u32;
    while norm / 2f64.powi(s as i32) > 0.5 {
        s += 1;
    }
    let scale = 2f64.powi(-(s as i32));
    let a_s: Vec<f64> = a.iter().map(|x| x * scale).collect();
    let mut result = vec![0.0; n * n];
    for i in 0..n {
        result[i * n + i] = 1.0;
    }
    let mut term = result.clone();
    for k in 1..=30 {
        term = matmul(&term, &a_s, n);
        let inv = 1.0 / k as f64;
        let mut biggest = 0.0_f64;
        for t in term.iter_mut() {
            *t *= inv;
            biggest = biggest.max(t.abs());
        }
        for (r, t) in result.iter_mut().zip(&term) {
            *r += t;
        }
        if biggest < 1e-18 {
            break;
        }
    }
    for _ in 0..s {
        result = matmul(&result, &result, n);
    }
    result
}

impl Oscillator {
    /// A new oscillator at its initial state, after checking the parameters.
    pub fn new(params: Params) -> Result<Self, fmi2::ParamError> {
        if !(params.mass > 0.0 && params.mass.is_finite()) {
            return Err(fmi2::ParamError::with_value("mass", params.mass, "must be positive and finite"));
        }
        for (name, v) in [
            ("stiffness", params.stiffness),
            ("damping", params.damping),
            ("coupling_stiffness", params.coupling_stiffness),
            ("coupling_damping", params.coupling_damping),
            ("x0", params.x0),
            ("v0", params.v0),
            ("e0", params.e0),
        ] {
            if !v.is_finite() {
                return Err(fmi2::ParamError::with_value(name, v, "must be finite"));
            }
        }
        Ok(Oscillator { x: params.x0, v: params.v0, e: params.e0, params, input: [0.0; 3] })
    }

    /// Number of mechanical states in this mode.
    fn n_states(&self) -> usize {
        match self.params.mode {
            Mode::Force => 2,
            Mode::Coupler => 3,
        }
    }

    /// The augmented system matrix M (row-major, size n+3) of ż = M·z with
    /// z = [x, v, (e,) u, u̇, ü].
    pub fn augmented_matrix(&self) -> (Vec<f64>, usize) {
        let p = &self.params;
        let ns = self.n_states();
        let n = ns + 3;
        let mut m = vec![0.0; n * n];
        let iu = ns; // index of u in z
        m[1] = 1.0; // ẋ = v
        match p.mode {
            Mode::Force => {
                m[n] = -p.stiffness / p.mass;
                m[n + 1] = -p.damping / p.mass;
                m[n + iu] = 1.0 / p.mass;
            }
            Mode::Coupler => {
                m[n] = -p.stiffness / p.mass;
                m[n + 1] = -(p.damping + p.coupling_damping) / p.mass;
                m[n + 2] = p.coupling_stiffness / p.mass;
                m[n + iu] = p.coupling_damping / p.mass;
                // ė = u − v
                m[2 * n + 1] = -1.0;
                m[2 * n + iu] = 1.0;
            }
        }
        // u̇ chain: d/dt u = u̇, d/dt u̇ = ü, d/dt ü = 0
        m[iu * n + iu + 1] = 1.0;
        m[(iu + 1) * n + iu + 2] = 1.0;
        (m, n)
    }

    /// Advances the state exactly over `h` seconds with the current input polynomial; the input
    /// value at the end of the step becomes the held value (derivatives are kept as set).
    /// `end_time` is only checked against `fail_time`.
    pub fn step(&mut self, h: f64, end_time: f64) -> Result<(), ModelError> {
        if !(h >= 0.0 && h.is_finite()) {
            return Err(ModelError::BadParameter(format!("step size must be ≥ 0, got {h}")));
        }
        if end_time > self.params.fail_time {
            return Err(ModelError::Failure(self.params.fail_time));
        }
        let (mut m, n) = self.augmented_matrix();
        for x in m.iter_mut() {
            *x *= h;
        }
        let phi = expm(&m, n);
        let ns = self.n_states();
        let mut z = vec![0.0; n];
        z[0] = self.x;
        z[1] = self.v;
        if ns == 3 {
            z[2] = self.e;
        }
        z[ns..].copy_from_slice(&self.input);
        let mut z1 = vec![0.0; n];
        for i in 0..n {
            z1[i] = (0..n).map(|j| phi[i * n + j] * z[j]).sum();
        }
        self.x = z1[0];
        self.v = z1[1];
        if ns == 3 {
            self.e = z1[2];
        }
        // The FMI standard says the input keeps its last set value unless set again; we keep
        // the value set (not the extrapolated end value) so that a master that sets only values
        // sees a zero-order hold, and keep derivatives until set again.
        Ok(())
    }

    /// Acceleration with the current input value.
    /// The initial position (the calculated parameter `x_start`).
    pub fn x_start(&self) -> f64 {
        self.params.x0
    }

    pub fn accel(&self) -> f64 {
        let p = &self.params;
        let u = self.input[0];
        match p.mode {
            Mode::Force => (-p.stiffness * self.x - p.damping * self.v + u) / p.mass,
            Mode::Coupler => {
                (-p.stiffness * self.x - p.damping * self.v + self.coupling_force_on_self()) / p.mass
            }
        }
    }

    /// Force the coupling spring exerts on this mass (Coupler mode; 0 in Force mode).
    pub fn coupling_force_on_self(&self) -> f64 {
        let p = &self.params;
        match p.mode {
            Mode::Force => 0.0,
            Mode::Coupler => p.coupling_stiffness * self.e + p.coupling_damping * (self.input[0] - self.v),
        }
    }

    /// Output `port.force`: the force the coupling spring exerts on the far body.
    pub fn port_force(&self) -> f64 {
        -self.coupling_force_on_self()
    }

    /// Mechanical energy of the mass and its springs.
    pub fn energy(&self) -> f64 {
        let p = &self.params;
        0.5 * p.mass * self.v * self.v
            + 0.5 * p.stiffness * self.x * self.x
            + 0.5 * p.coupling_stiffness * self.e * self.e
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Free undamped oscillator from x0 = 1: x(t) = cos(ω t), ω = √(k/m). The integration is
    /// exact up to round-off, so after 1000 steps of 0.01 s the error is a few ulp × step count
    /// (≈ 1e-13 allowed).
    #[test]
    fn free_oscillation_matches_cosine() {
        let mut o = Oscillator::new(Params { mass: 2.0, stiffness: 8.0, x0: 1.0, ..Params::default() })
            .unwrap();
        let w = 2.0_f64;
        for n in 1..=1000 {
            o.step(0.01, n as f64 * 0.01).unwrap();
        }
        let t = 10.0;
        assert!((o.x - (w * t).cos()).abs() < 1e-12, "x = {}", o.x);
        assert!((o.v + w * (w * t).sin()).abs() < 1e-12, "v = {}", o.v);
    }

    /// Constant force F on m, k from rest: x(t) = (F/k)(1 − cos ω t). A linearly rising force
    /// F = c·t (set as value 0 and derivative c): x(t) = (c/k)(t − sin(ω t)/ω).
    #[test]
    fn polynomial_inputs_are_integrated_exactly() {
        let mut o = Oscillator::new(Params { stiffness: 4.0, ..Params::default() }).unwrap();
        o.input = [3.0, 0.0, 0.0];
        o.step(1.3, 1.3).unwrap();
        let exp = 3.0 / 4.0 * (1.0 - (2.0_f64 * 1.3).cos());
        assert!((o.x - exp).abs() < 1e-14);

        let mut o = Oscillator::new(Params { stiffness: 4.0, ..Params::default() }).unwrap();
        o.input = [0.0, 0.5, 0.0];
        o.step(2.0, 2.0).unwrap();
        let exp = 0.5 / 4.0 * (2.0 - (2.0_f64 * 2.0).sin() / 2.0);
        assert!((o.x - exp).abs() < 1e-14);
    }

    /// Coupler mode with a fixed far end (u = 0): the mass sees k + kc, so ω² = (k + kc)/m
    /// when e0 = −x0 (spring initially consistent with the far end at the origin).
    #[test]
    fn coupler_with_fixed_far_end() {
        let p = Params {
            mode: Mode::Coupler,
            stiffness: 1.0,
            coupling_stiffness: 3.0,
            x0: 0.5,
            e0: -0.5,
            ..Params::default()
        };
        let mut o = Oscillator::new(p).unwrap();
        o.step(0.7, 0.7).unwrap();
        let exp = 0.5 * (2.0_f64 * 0.7).cos();
        assert!((o.x - exp).abs() < 1e-14);
        assert!((o.e + o.x).abs() < 1e-14, "e stays −x when u = 0");
        assert!((o.port_force() - 3.0 * o.x).abs() < 1e-13);
    }

    #[test]
    fn bad_parameters_and_failure_are_errors() {
        assert!(Oscillator::new(Params { mass: 0.0, ..Params::default() }).is_err());
        let mut o = Oscillator::new(Params { fail_time: 0.5, ..Params::default() }).unwrap();
        assert!(o.step(0.4, 0.4).is_ok());
        assert_eq!(o.step(0.4, 0.8), Err(ModelError::Failure(0.5)));
    }
}
