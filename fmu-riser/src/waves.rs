//! Linear (Airy) waves in finite depth, Wheeler stretching, JONSWAP seas and the start-up ramp
//! (docs/model.md §3 "Waves", "Ramp").
//!
//! Conventions: z up, z = 0 at mean water level (MWL), seabed at z = −h, x along the wave
//! direction. A component is η = a·cos(k·x − ω·t + φ); a positive k travels towards +x.
//!
//! The vertical profiles are evaluated in a numerically safe exponential form that needs one
//! `exp` per component and call instead of a cosh/sinh pair, and never overflows, even for
//! k·h in the thousands (short JONSWAP components in deep water):
//!
//! ```text
//! cosh(k(z'+h))/sinh(kh) = (E1 + E2)/(1 − e^{−2kh}),  sinh(k(z'+h))/sinh(kh) = (E1 − E2)/(1 − e^{−2kh})
//! cosh(k(z'+h))/cosh(kh) = (E1 + E2)/(1 + e^{−2kh}),  E1 = e^{k z'},  E2 = e^{−2kh}/E1  (z' ≤ 0)
//! ```
//!
//! The depth-only constants e^{−2kh}, 1/(1 ∓ e^{−2kh}) are precomputed per component when the
//! [`Waves`] value is built (constructors or [`Waves::new`]); the dispersion relation is never
//! solved during a kinematics call.

// `!(x > 0.0)` is used on purpose throughout: it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Invalid wave input (a constructor's `try_` variant or [`Waves::validate`]).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum WaveError {
    /// A parameter is out of range or not finite; the text names it and the valid range.
    #[error("invalid wave parameter: {0}")]
    InvalidParameter(String),
}

/// One linear wave component η = amplitude·cos(k·x − ω·t + phase).
/// `k` must satisfy the dispersion relation ω² = g·|k|·tanh(|k|·h) (the constructors do this).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WaveComponent {
    /// Amplitude a = H/2 [m].
    pub amplitude: f64,
    /// Circular frequency ω [rad/s].
    pub omega: f64,
    /// Wave number k [rad/m]; negative for a component travelling towards −x.
    pub k: f64,
    /// Phase φ [rad].
    pub phase: f64,
}

/// Per-component constants that depend on k and h only.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
struct Prepared {
    /// The k these constants were computed from (staleness check against the public fields).
    k: f64,
    /// |k|
    kabs: f64,
    /// sign of k (direction of travel), ±1
    sgn: f64,
    /// e^{−2|k|h}
    e2kh: f64,
    /// 1/(1 − e^{−2|k|h}) = e^{|k|h}/(2·sinh(|k|h)) (see module doc)
    inv_s: f64,
    /// 1/(1 + e^{−2|k|h})
    inv_c: f64,
    /// false if the component contributes nothing (amplitude 0 or k = 0)
    active: bool,
}

impl Prepared {
    fn new(c: &WaveComponent, depth: f64) -> Self {
        let kabs = c.k.abs();
        let sgn = if c.k < 0.0 { -1.0 } else { 1.0 };
        let e2kh = (-2.0 * kabs * depth).exp();
        Prepared {
            k: c.k,
            kabs,
            sgn,
            e2kh,
            inv_s: 1.0 / (1.0 - e2kh),
            inv_c: 1.0 / (1.0 + e2kh),
            // NaN amplitude or k stays active so that invalid input shows as NaN output.
            active: !(c.amplitude == 0.0 || c.k == 0.0),
        }
    }
}

/// Linear wave field: a sum of Airy components in water of depth `depth`.
///
/// Build it with [`Waves::new`], [`Waves::calm`], [`Waves::regular`] or [`Waves::jonswap`]: they
/// precompute per-component constants. If the public fields are changed afterwards the results
/// stay correct (a changed k or depth is detected and the constants are recomputed on the fly,
/// more slowly); call [`Waves::prepare`] after editing to get the fast path back.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Waves {
    /// Water depth h [m].
    pub depth: f64,
    /// Gravitational acceleration [m/s²].
    pub g: f64,
    /// The components.
    pub components: Vec<WaveComponent>,
    prepared: Vec<Prepared>,
    prepared_depth: f64,
}

/// Linear wave kinematics at a point.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Kinematics {
    /// Horizontal particle velocity [m/s].
    pub u: f64,
    /// Vertical particle velocity [m/s].
    pub w: f64,
    /// Local horizontal acceleration ∂u/∂t [m/s²].
    pub du_dt: f64,
    /// Local vertical acceleration ∂w/∂t [m/s²].
    pub dw_dt: f64,
    /// Dynamic pressure [Pa] (total pressure = p_atm − ρ·g·z + p_dyn).
    pub p_dyn: f64,
}

/// Wave number k [rad/m] from the exact finite-depth dispersion relation ω² = g·k·tanh(k·h).
///
/// Newton's method on q = k·h for q·tanh(q) = ω²h/g, started from Guo's (2002) explicit
/// approximation (error < 1 %), converges to machine precision in 2–4 iterations.
/// `depth = +∞` gives the deep-water k = ω²/g. Returns 0 for ω = 0, the k of |ω| for ω < 0, and
/// NaN (never panics) when ω, depth or g is NaN, depth ≤ 0 or g ≤ 0.
pub fn wave_number(omega: f64, depth: f64, g: f64) -> f64 {
    if omega.is_nan() || depth.is_nan() || g.is_nan() || !(depth > 0.0) || !(g > 0.0) {
        return f64::NAN;
    }
    let omega = omega.abs();
    if omega == 0.0 {
        return 0.0;
    }
    if !omega.is_finite() || !g.is_finite() {
        return f64::NAN;
    }
    if depth == f64::INFINITY {
        return omega * omega / g;
    }
    let x = omega * omega * depth / g; // deep-water k·h
    let y = omega * (depth / g).sqrt();
    // Guo (2002): kh ≈ x·(1 − exp(−y^{5/2}))^{−2/5}; expm1 keeps it accurate as y → 0.
    let mut q = x * (-(-(y.powf(2.5))).exp_m1()).powf(-0.4);
    if !q.is_finite() || q <= 0.0 {
        q = x.max(y);
    }
    for _ in 0..50 {
        let t = q.tanh();
        let ch = q.cosh();
        let f = q * t - x;
        let df = t + q / (ch * ch); // q/cosh² → 0 (not NaN) when cosh overflows
        let dq = f / df;
        let q_new = q - dq;
        // Newton is monotone for this convex function from either side after one step, but
        // guard against a step to q ≤ 0 anyway.
        q = if q_new > 0.0 { q_new } else { 0.5 * q };
        if dq.abs() <= 4.0 * f64::EPSILON * q {
            break;
        }
    }
    q / depth
}

/// splitmix64 (Steele, Lea & Flood 2014): a tiny deterministic PRNG for the random phases.
#[derive(Clone, Debug)]
struct SplitMix64(u64);

impl SplitMix64 {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1) with 53 random bits.
    fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// The JONSWAP spectrum S(ω) = C·ω⁻⁵·exp(−5/4·(ω_p/ω)⁴)·γ^r, r = exp(−(ω−ω_p)²/(2σ²ω_p²)),
/// σ = 0.07 for ω ≤ ω_p and 0.09 above, with C fixed so that m0 = ∫S dω = Hs²/16 exactly
/// (computed by quadrature, not by the approximate 1 − 0.287·ln γ factor).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Jonswap {
    /// Significant wave height Hs [m].
    pub hs: f64,
    /// Peak period Tp [s].
    pub tp: f64,
    /// Peak enhancement factor γ (1 = Pierson–Moskowitz).
    pub gamma: f64,
    /// C/(5/16·Hs²·ω_p⁴): 1 for γ = 1; ≈ 1 − 0.287·ln γ otherwise.
    pub norm: f64,
}

/// Number of Simpson intervals for the spectrum quadrature in u = 5/4·(ω_p/ω)⁴ on [0, U_MAX].
const JS_INTERVALS: usize = 40_000;
/// e^{−U_MAX} ≈ 2·10⁻²² of the energy lies beyond (below 0.4·ω_p).
const JS_U_MAX: f64 = 50.0;

impl Jonswap {
    /// Validates the parameters and computes the normalisation.
    pub fn new(hs: f64, tp: f64, gamma: f64) -> Result<Self, WaveError> {
        if !(hs.is_finite() && hs >= 0.0) {
            return Err(WaveError::InvalidParameter(format!(
                "Hs = {hs} m must be finite and ≥ 0"
            )));
        }
        if !(tp.is_finite() && tp > 0.0) {
            return Err(WaveError::InvalidParameter(format!(
                "Tp = {tp} s must be finite and > 0"
            )));
        }
        if !(gamma.is_finite() && (1.0..=20.0).contains(&gamma)) {
            return Err(WaveError::InvalidParameter(format!(
                "JONSWAP gamma = {gamma} must lie in [1, 20]"
            )));
        }
        let mut s = Jonswap {
            hs,
            tp,
            gamma,
            norm: 1.0,
        };
        // With u = 5/4·(ω_p/ω)⁴ the integral of ω⁻⁵·exp(−5/4(ω_p/ω)⁴)·γ^r becomes
        // 1/(5ω_p⁴)·∫₀^∞ e^{−u}·γ^{r(u)} du, and ∫₀^∞ e^{−u} du = 1 for the PM part.
        let (_, total) = s.cumulative_u();
        s.norm = 1.0 / total;
        Ok(s)
    }

    /// Peak circular frequency ω_p = 2π/Tp.
    pub fn omega_peak(&self) -> f64 {
        2.0 * PI / self.tp
    }

    fn peak_factor(&self, omega: f64) -> f64 {
        if self.gamma == 1.0 {
            return 1.0;
        }
        let wp = self.omega_peak();
        let sigma = if omega <= wp { 0.07 } else { 0.09 };
        let d = (omega - wp) / (sigma * wp);
        self.gamma.powf((-0.5 * d * d).exp())
    }

    /// Spectral density S(ω) [m²·s/rad].
    pub fn density(&self, omega: f64) -> f64 {
        if !(omega > 0.0) {
            return 0.0;
        }
        let wp = self.omega_peak();
        let c = 5.0 / 16.0 * self.hs * self.hs * wp.powi(4) * self.norm;
        let r4 = (wp / omega).powi(4);
        c / omega.powi(5) * (-1.25 * r4).exp() * self.peak_factor(omega)
    }

    fn omega_of_u(&self, u: f64) -> f64 {
        self.omega_peak() * (1.25 / u).powf(0.25)
    }

    /// Energy density in u: e^{−u}·γ^{r(ω(u))}; at u = 0 (ω = ∞) its limit is e^0·γ^0 = 1.
    fn u_integrand(&self, u: f64) -> f64 {
        if u <= 0.0 {
            1.0
        } else {
            (-u).exp() * self.peak_factor(self.omega_of_u(u))
        }
    }

    /// Cumulative ∫₀^u e^{−u'}·γ^{r(u')} du' (u = 0 is ω = ∞) on the Simpson grid, not yet
    /// normalised: (values at the even nodes, total).
    fn cumulative_u(&self) -> (Vec<f64>, f64) {
        let n = JS_INTERVALS;
        let h = JS_U_MAX / n as f64;
        let f = |u: f64| self.u_integrand(u);
        let f0 = self.u_integrand(0.0);
        let mut cum = Vec::with_capacity(n / 2 + 1);
        cum.push(0.0);
        let mut acc = 0.0;
        let mut fa = f0;
        for i in (0..n).step_by(2) {
            let um = (i + 1) as f64 * h;
            let ub = (i + 2) as f64 * h;
            let fm = f(um);
            let fb = f(ub);
            acc += h / 3.0 * (fa + 4.0 * fm + fb);
            cum.push(acc);
            fa = fb;
        }
        (cum, acc)
    }

    /// Equal-energy discretisation into `n` components: band j holds the energy fraction
    /// [j/n, (j+1)/n); its component sits at the band's median frequency (energy fraction
    /// (j+½)/n) with amplitude √(2·m0/n). Returns (ω, band lower edge, band upper edge) sorted by
    /// ascending ω (the top band's upper edge is +∞).
    pub fn equal_energy_bands(&self, n: usize) -> Vec<(f64, f64, f64)> {
        let (cum, total) = self.cumulative_u();
        let h2 = 2.0 * JS_U_MAX / JS_INTERVALS as f64;
        // Inverse of the cumulative (monotone increasing in u): locate the table interval, then
        // Newton on F(u) = cum[i−1] + ∫_{u_{i−1}}^u f (three-point Simpson on a sub-interval of
        // at most one table step: error ≈ 10⁻¹⁶), so the band energies are exact to rounding
        // rather than to the table's linear-interpolation error.
        let u_at = |frac: f64| -> f64 {
            let target = frac * total;
            // first index with cum[i] >= target
            let i = cum.partition_point(|&c| c < target);
            if i == 0 {
                return 0.0;
            }
            if i >= cum.len() {
                return JS_U_MAX;
            }
            let (c0, c1) = (cum[i - 1], cum[i]);
            let u0 = (i - 1) as f64 * h2;
            let f0 = self.u_integrand(u0);
            let s = if c1 > c0 { (target - c0) / (c1 - c0) } else { 0.0 };
            let mut u = u0 + s * h2;
            for _ in 0..6 {
                let fu = self.u_integrand(u);
                let fm = self.u_integrand(0.5 * (u0 + u));
                let big_f = c0 + (u - u0) / 6.0 * (f0 + 4.0 * fm + fu);
                if !(fu > 0.0) {
                    break;
                }
                let du = (big_f - target) / fu;
                u = (u - du).clamp(u0, u0 + h2);
                if du.abs() <= 1e-15 * u.max(h2) {
                    break;
                }
            }
            u
        };
        let om = |u: f64| if u <= 0.0 { f64::INFINITY } else { self.omega_of_u(u) };
        let mut out: Vec<(f64, f64, f64)> = (0..n)
            .map(|j| {
                // fraction counted from ω = ∞ downwards in u-space
                let f_lo = j as f64 / n as f64;
                let f_mid = (j as f64 + 0.5) / n as f64;
                let f_hi = (j + 1) as f64 / n as f64;
                let w_mid = om(u_at(f_mid));
                let w_upper = om(u_at(f_lo));
                let w_lower = if j + 1 == n { 0.0 } else { om(u_at(f_hi)) };
                (w_mid, w_lower, w_upper)
            })
            .collect();
        out.reverse();
        out
    }
}

impl Waves {
    /// A wave field from explicit components (k as given); precomputes the per-component
    /// constants.
    pub fn new(depth: f64, g: f64, components: Vec<WaveComponent>) -> Self {
        let mut w = Waves {
            depth,
            g,
            components,
            prepared: Vec::new(),
            prepared_depth: f64::NAN,
        };
        w.prepare();
        w
    }

    /// Recomputes the per-component constants after the public fields were edited.
    pub fn prepare(&mut self) {
        self.prepared = self.components.iter().map(|c| Prepared::new(c, self.depth)).collect();
        self.prepared_depth = self.depth;
    }

    /// No waves.
    pub fn calm(depth: f64, g: f64) -> Self {
        Self::new(depth, g, Vec::new())
    }

    /// A field that reports NaN everywhere (what infallible constructors return on bad input).
    fn invalid(depth: f64, g: f64) -> Self {
        Self::new(
            depth,
            g,
            vec![WaveComponent {
                amplitude: f64::NAN,
                omega: f64::NAN,
                k: f64::NAN,
                phase: 0.0,
            }],
        )
    }

    fn check_depth_g(depth: f64, g: f64) -> Result<(), WaveError> {
        if !(depth.is_finite() && depth > 0.0) {
            return Err(WaveError::InvalidParameter(format!(
                "water depth = {depth} m must be finite and > 0"
            )));
        }
        if !(g.is_finite() && g > 0.0) {
            return Err(WaveError::InvalidParameter(format!(
                "g = {g} m/s² must be finite and > 0"
            )));
        }
        Ok(())
    }

    /// Regular Airy wave η = H/2·cos(k·x − ω·t + phase), ω = 2π/period, k from the exact
    /// dispersion relation. Returns an error for H < 0, period ≤ 0, depth ≤ 0, g ≤ 0 or non-finite
    /// input; H = 0 gives a calm sea.
    pub fn try_regular(height: f64, period: f64, phase: f64, depth: f64, g: f64) -> Result<Self, WaveError> {
        Self::check_depth_g(depth, g)?;
        if !(height.is_finite() && height >= 0.0) {
            return Err(WaveError::InvalidParameter(format!(
                "wave height = {height} m must be finite and ≥ 0"
            )));
        }
        if !(period.is_finite() && period > 0.0) {
            return Err(WaveError::InvalidParameter(format!(
                "wave period = {period} s must be finite and > 0"
            )));
        }
        if !phase.is_finite() {
            return Err(WaveError::InvalidParameter(format!(
                "wave phase = {phase} rad must be finite"
            )));
        }
        if height == 0.0 {
            return Ok(Self::calm(depth, g));
        }
        let omega = 2.0 * PI / period;
        let k = wave_number(omega, depth, g);
        Ok(Self::new(
            depth,
            g,
            vec![WaveComponent {
                amplitude: 0.5 * height,
                omega,
                k,
                phase,
            }],
        ))
    }

    /// As [`Waves::try_regular`]; on invalid input it returns a field whose outputs are NaN and
    /// whose [`Waves::validate`] fails (never panics).
    pub fn regular(height: f64, period: f64, phase: f64, depth: f64, g: f64) -> Self {
        Self::try_regular(height, period, phase, depth, g).unwrap_or_else(|_| Self::invalid(depth, g))
    }

    /// Irregular JONSWAP sea: `n_components` equal-energy components (see
    /// [`Jonswap::equal_energy_bands`]) of amplitude √(2·m0/n), m0 = Hs²/16, with phases uniform
    /// in [0, 2π) from splitmix64 seeded with `seed` (same seed → bit-identical sea).
    pub fn try_jonswap(
        hs: f64,
        tp: f64,
        gamma: f64,
        seed: u64,
        n_components: usize,
        depth: f64,
        g: f64,
    ) -> Result<Self, WaveError> {
        Self::check_depth_g(depth, g)?;
        let spec = Jonswap::new(hs, tp, gamma)?;
        if n_components == 0 || n_components > 100_000 {
            return Err(WaveError::InvalidParameter(format!(
                "JONSWAP component count = {n_components} must lie in [1, 100000]"
            )));
        }
        if hs == 0.0 {
            return Ok(Self::calm(depth, g));
        }
        let m0 = hs * hs / 16.0;
        let amplitude = (2.0 * m0 / n_components as f64).sqrt();
        let mut rng = SplitMix64(seed);
        let components = spec
            .equal_energy_bands(n_components)
            .into_iter()
            .map(|(omega, _, _)| WaveComponent {
                amplitude,
                omega,
                k: wave_number(omega, depth, g),
                phase: 2.0 * PI * rng.next_f64(),
            })
            .collect();
        Ok(Self::new(depth, g, components))
    }

    /// As [`Waves::try_jonswap`]; on invalid input it returns a field whose outputs are NaN.
    pub fn jonswap(hs: f64, tp: f64, gamma: f64, seed: u64, n_components: usize, depth: f64, g: f64) -> Self {
        Self::try_jonswap(hs, tp, gamma, seed, n_components, depth, g).unwrap_or_else(|_| Self::invalid(depth, g))
    }

    /// Checks depth, g and every component (finite, amplitude ≥ 0, ω ≥ 0, and k consistent
    /// with the dispersion relation to 10⁻⁹ relative).
    pub fn validate(&self) -> Result<(), WaveError> {
        Self::check_depth_g(self.depth, self.g)?;
        for (i, c) in self.components.iter().enumerate() {
            let ok = c.amplitude.is_finite()
                && c.amplitude >= 0.0
                && c.omega.is_finite()
                && c.omega >= 0.0
                && c.k.is_finite()
                && c.phase.is_finite();
            if !ok {
                return Err(WaveError::InvalidParameter(format!(
                    "wave component {i} {c:?}: amplitude and ω must be finite and ≥ 0, k and phase finite"
                )));
            }
            let k = c.k.abs();
            let res = c.omega * c.omega - self.g * k * (k * self.depth).tanh();
            if res.abs() > 1e-9 * (c.omega * c.omega).max(f64::MIN_POSITIVE) && c.amplitude > 0.0 {
                return Err(WaveError::InvalidParameter(format!(
                    "wave component {i}: k = {} does not satisfy ω² = g·k·tanh(k·h) for ω = {}",
                    c.k, c.omega
                )));
            }
        }
        Ok(())
    }

    /// True when no component has a non-zero amplitude.
    pub fn is_calm(&self) -> bool {
        self.components.iter().all(|c| c.amplitude == 0.0)
    }

    /// Free-surface elevation η(x, t) [m].
    pub fn elevation(&self, x: f64, t: f64) -> f64 {
        self.components
            .iter()
            .map(|c| c.amplitude * (c.k * x - c.omega * t + c.phase).cos())
            .sum()
    }

    /// True when the precomputed constants belong to the current public fields (bitwise, so
    /// that NaN input does not look stale forever).
    #[inline]
    fn prepared_ok(&self) -> bool {
        self.prepared.len() == self.components.len()
            && self.prepared_depth.to_bits() == self.depth.to_bits()
            && self
                .prepared
                .iter()
                .zip(&self.components)
                .all(|(p, c)| p.k.to_bits() == c.k.to_bits())
    }

    /// Linear Airy kinematics at (x, z, t) with Wheeler stretching: the profile is evaluated at
    /// z' = (z − η)·h/(h + η), so the MWL values of the linear profile appear at the
    /// instantaneous surface z = η; everything is zero above the surface (z > η). Points below
    /// the seabed get the seabed values. Accelerations are the local linear ∂u/∂t, ∂w/∂t at the
    /// stretched point (the stretching's own time derivative is neglected, as is usual).
    /// `rho` [kg/m³] scales the dynamic pressure.
    pub fn kinematics(&self, x: f64, z: f64, t: f64, rho: f64) -> Kinematics {
        if self.components.is_empty() {
            return Kinematics::default();
        }
        if self.prepared_ok() {
            self.eval(&self.prepared, x, z, t, rho, true)
        } else {
            let prep: Vec<Prepared> = self.components.iter().map(|c| Prepared::new(c, self.depth)).collect();
            self.eval(&prep, x, z, t, rho, true)
        }
    }

    /// Plain linear Airy kinematics at (x, z, t) without stretching or free-surface cut-off: the
    /// textbook profiles evaluated at z itself (meaningful for −h ≤ z ≤ 0; z above 0
    /// extrapolates the profile exponentially, z below −h is clamped to the seabed).
    pub fn kinematics_linear(&self, x: f64, z: f64, t: f64, rho: f64) -> Kinematics {
        if self.components.is_empty() {
            return Kinematics::default();
        }
        if self.prepared_ok() {
            self.eval(&self.prepared, x, z, t, rho, false)
        } else {
            let prep: Vec<Prepared> = self.components.iter().map(|c| Prepared::new(c, self.depth)).collect();
            self.eval(&prep, x, z, t, rho, false)
        }
    }

    #[inline]
    fn eval(&self, prep: &[Prepared], x: f64, z: f64, t: f64, rho: f64, wheeler: bool) -> Kinematics {
        let h = self.depth;
        if prep.len() == 1 {
            // Fast path for a regular wave: one sin/cos and one exp.
            let c = &self.components[0];
            let p = &prep[0];
            if !p.active {
                return Kinematics::default();
            }
            let (s, co) = (c.k * x - c.omega * t + c.phase).sin_cos();
            let zs = if wheeler {
                match stretched(z, c.amplitude * co, h) {
                    Some(zs) => zs,
                    None => return Kinematics::default(),
                }
            } else {
                z.max(-h)
            };
            let (ch, sh, cc) = profile(p, zs);
            let aw = c.amplitude * c.omega;
            let aw2 = aw * c.omega;
            return Kinematics {
                u: p.sgn * aw * ch * co,
                w: aw * sh * s,
                du_dt: p.sgn * aw2 * ch * s,
                dw_dt: -aw2 * sh * co,
                p_dyn: rho * self.g * c.amplitude * cc * co,
            };
        }
        // Up to BUF components: one sin/cos per component, kept on the stack between the
        // elevation sum (needed first, for the stretching) and the profile sum.
        const BUF: usize = 256;
        let n = self.components.len();
        let mut sc = [(0.0, 0.0); BUF];
        let buffered = n <= BUF;
        let eta = if buffered {
            let mut eta = 0.0;
            for (c, slot) in self.components.iter().zip(sc.iter_mut()) {
                *slot = (c.k * x - c.omega * t + c.phase).sin_cos();
                eta += c.amplitude * slot.1;
            }
            eta
        } else if wheeler {
            self.elevation(x, t)
        } else {
            0.0
        };
        let zs = if wheeler {
            match stretched(z, eta, h) {
                Some(zs) => zs,
                None => return Kinematics::default(),
            }
        } else {
            z.max(-h)
        };
        let mut k = Kinematics::default();
        let mut pa = 0.0;
        for (i, (c, p)) in self.components.iter().zip(prep).enumerate() {
            if !p.active {
                continue;
            }
            let (s, co) = if buffered {
                sc[i]
            } else {
                (c.k * x - c.omega * t + c.phase).sin_cos()
            };
            let (ch, sh, cc) = profile(p, zs);
            let aw = c.amplitude * c.omega;
            let aw2 = aw * c.omega;
            k.u += p.sgn * aw * ch * co;
            k.w += aw * sh * s;
            k.du_dt += p.sgn * aw2 * ch * s;
            k.dw_dt -= aw2 * sh * co;
            pa += c.amplitude * cc * co;
        }
        k.p_dyn = rho * self.g * pa;
        k
    }
}

/// Wheeler-stretched coordinate z' = (z − η)·h/(h + η), clamped at the seabed; None above the
/// surface (or for a surface at or below the seabed).
#[inline]
fn stretched(z: f64, eta: f64, h: f64) -> Option<f64> {
    if eta.is_nan() {
        return Some(f64::NAN); // invalid waves must show, not read as "above the surface"
    }
    if z > eta || !(h + eta > 0.0) {
        return None;
    }
    Some(((z - eta) * h / (h + eta)).max(-h))
}

/// (cosh(k(z+h))/sinh(kh), sinh(k(z+h))/sinh(kh), cosh(k(z+h))/cosh(kh)) for z ≤ 0 in the
/// overflow-free exponential form of the module doc (valid also slightly above 0).
#[inline]
fn profile(p: &Prepared, z: f64) -> (f64, f64, f64) {
    let e1 = (p.kabs * z).exp();
    let e2 = if e1 > 0.0 { p.e2kh / e1 } else { 0.0 };
    let sum = e1 + e2;
    (sum * p.inv_s, (e1 - e2) * p.inv_s, sum * p.inv_c)
}

/// Smooth start-up ramp: 0 before `t_start`, ½(1 − cos(π·s)) with s = (t − t_start)/duration
/// during the ramp, 1 after it. `duration` ≤ 0 is a step at `t_start`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Ramp {
    /// Ramp start [s].
    pub t_start: f64,
    /// Ramp duration [s].
    pub duration: f64,
}

impl Ramp {
    /// A ramp over [t_start, t_start + duration].
    pub fn new(t_start: f64, duration: f64) -> Self {
        Ramp { t_start, duration }
    }

    /// No ramp: the factor is 1 at every finite time.
    pub fn none() -> Self {
        Ramp {
            t_start: f64::NEG_INFINITY,
            duration: 0.0,
        }
    }

    /// The ramp factor in [0, 1].
    pub fn factor(&self, t: f64) -> f64 {
        if !(self.duration > 0.0) {
            return if t >= self.t_start { 1.0 } else { 0.0 };
        }
        let s = ((t - self.t_start) / self.duration).clamp(0.0, 1.0);
        0.5 * (1.0 - (PI * s).cos())
    }

    /// d(factor)/dt [1/s] (0 outside the ramp and for a step).
    pub fn derivative(&self, t: f64) -> f64 {
        if !(self.duration > 0.0) {
            return 0.0;
        }
        let s = (t - self.t_start) / self.duration;
        if !(s > 0.0 && s < 1.0) {
            return 0.0;
        }
        0.5 * PI / self.duration * (PI * s).sin()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const G: f64 = 9.80665;
    const RHO: f64 = 1025.0;

    /// Textbook Airy kinematics (cosh/sinh form) of one component at (x, z, t), written
    /// independently of the exponential form used by the module:
    /// u = aω·cosh(k(z+h))/sinh(kh)·cos θ, w = aω·sinh(k(z+h))/sinh(kh)·sin θ,
    /// ∂u/∂t = aω²·cosh(k(z+h))/sinh(kh)·sin θ, ∂w/∂t = −aω²·sinh(k(z+h))/sinh(kh)·cos θ,
    /// p = ρga·cosh(k(z+h))/cosh(kh)·cos θ, θ = kx − ωt + φ.
    fn airy(c: &WaveComponent, h: f64, x: f64, z: f64, t: f64) -> Kinematics {
        let (a, w, k) = (c.amplitude, c.omega, c.k);
        let th = k * x - w * t + c.phase;
        let ch = (k * (z + h)).cosh() / (k * h).sinh();
        let sh = (k * (z + h)).sinh() / (k * h).sinh();
        Kinematics {
            u: a * w * ch * th.cos(),
            w: a * w * sh * th.sin(),
            du_dt: a * w * w * ch * th.sin(),
            dw_dt: -a * w * w * sh * th.cos(),
            p_dyn: RHO * G * a * (k * (z + h)).cosh() / (k * h).cosh() * th.cos(),
        }
    }

    /// |a − b| ≤ tol·scale for every field.
    fn assert_kin_close(a: &Kinematics, b: &Kinematics, scale_v: f64, scale_a: f64, scale_p: f64, tol: f64) {
        let pairs = [
            (a.u, b.u, scale_v, "u"),
            (a.w, b.w, scale_v, "w"),
            (a.du_dt, b.du_dt, scale_a, "du_dt"),
            (a.dw_dt, b.dw_dt, scale_a, "dw_dt"),
            (a.p_dyn, b.p_dyn, scale_p, "p_dyn"),
        ];
        for (x, y, s, name) in pairs {
            assert!(
                (x - y).abs() <= tol * s,
                "{name}: {x} vs {y} (diff {:e}, allowed {:e})",
                (x - y).abs(),
                tol * s
            );
        }
    }

    /// The dispersion residual |ω² − g·k·tanh(kh)|/ω² is at rounding level (Newton is iterated
    /// to 4 ulp in kh; evaluating the residual costs a few ulp more), over the whole range from
    /// very shallow to very deep water.
    #[test]
    fn dispersion_residual_is_rounding_level() {
        for &h in &[0.5, 5.0, 30.0, 100.0, 1000.0, 5000.0] {
            for &t in &[0.5, 2.0, 5.0, 10.0, 20.0, 60.0, 300.0] {
                let w = 2.0 * PI / t;
                let k = wave_number(w, h, G);
                let res = (w * w - G * k * (k * h).tanh()).abs() / (w * w);
                assert!(res < 1e-14, "h = {h}, T = {t}: residual {res:e}");
            }
        }
    }

    /// Deep water: for kh ≥ 20, tanh(kh) = 1 − 2e^{−2kh} rounds to 1, so k = ω²/g to rounding.
    /// Also depth = ∞.
    #[test]
    fn deep_water_limit() {
        for &t in &[1.0, 3.0, 5.0] {
            let w = 2.0 * PI / t;
            let kd = w * w / G;
            let h = 20.0 / kd * 2.0; // kh = 40
            let k = wave_number(w, h, G);
            assert!((k / kd - 1.0).abs() < 1e-15, "T = {t}: {k} vs {kd}");
            assert_eq!(wave_number(w, f64::INFINITY, G), kd);
        }
    }

    /// Shallow water: with q0 = k0·h, k0 = ω/√(gh), expanding tanh q = q − q³/3 + 2q⁵/15 in
    /// ω² = g·k·tanh(kh) gives k/k0 = 1 + q0²/6 + (1/18 − 1/40)·q0⁴ + O(q0⁶); so
    /// |k/k0 − 1 − q0²/6| ≈ 0.0306·q0⁴; asserted ≤ 0.04·q0⁴ (room for the O(q0⁶) term and rounding),
    /// and ≥ 0.02·q0⁴ so that the fourth-order term itself is confirmed.
    #[test]
    fn shallow_water_limit() {
        for &(h, t) in &[(0.1, 100.0), (1.0, 60.0), (2.0, 300.0)] {
            let w: f64 = 2.0 * PI / t;
            let k0 = w / (G * h).sqrt();
            let q0 = k0 * h;
            let k = wave_number(w, h, G);
            let dev = k / k0 - 1.0 - q0 * q0 / 6.0;
            assert!(
                dev <= 0.04 * q0.powi(4) + 4e-16 && dev >= 0.02 * q0.powi(4) - 4e-16,
                "h = {h}, T = {t}: dev {dev:e}, q0 = {q0}"
            );
        }
    }

    /// Bad input gives NaN or 0, never a panic.
    #[test]
    fn wave_number_bad_input() {
        assert_eq!(wave_number(0.0, 100.0, G), 0.0);
        assert!(wave_number(f64::NAN, 100.0, G).is_nan());
        assert!(wave_number(1.0, -1.0, G).is_nan());
        assert!(wave_number(1.0, 0.0, G).is_nan());
        assert!(wave_number(1.0, 100.0, 0.0).is_nan());
        assert!(wave_number(f64::INFINITY, 100.0, G).is_nan());
        assert_eq!(wave_number(-1.0, 100.0, G), wave_number(1.0, 100.0, G));
        // extreme but valid
        assert!(wave_number(1e-9, 1e-3, G).is_finite());
        assert!(wave_number(100.0, 1e4, G).is_finite());
    }

    /// Linear (unstretched) kinematics equal the textbook cosh/sinh forms at several depths and
    /// levels; the two forms differ only by rounding (relative 10⁻¹², allowing for
    /// cosh(kh) ≈ e^{kh}/2 cancellation-free evaluation on one side only). Special values:
    /// u at MWL under the crest = ωH/2·coth(kh); w = 0 at the bottom; w at MWL = ωH/2 at the
    /// zero up-crossing (sin θ = 1).
    #[test]
    fn linear_kinematics_match_closed_forms() {
        for &h in &[10.0, 30.0, 100.0, 1000.0] {
            for &period in &[6.0, 10.0, 15.0] {
                let wv = Waves::regular(2.0, period, 0.3, h, G);
                let c = wv.components[0].clone();
                let (a, w, k) = (c.amplitude, c.omega, c.k);
                let sv = a * w / (k * h).tanh();
                let sa = sv * w;
                let sp = RHO * G * a;
                for &zf in &[0.0, -0.1, -0.37, -0.8, -1.0] {
                    for &(x, t) in &[(0.0, 0.0), (13.0, 2.1), (-40.0, 7.7)] {
                        let z = zf * h;
                        let got = wv.kinematics_linear(x, z, t, RHO);
                        let want = airy(&c, h, x, z, t);
                        assert_kin_close(&got, &want, sv, sa, sp, 1e-12);
                    }
                }
                // crest at x = 0, t = phase/ω (θ = 0): u(MWL) = aω·coth(kh), w = 0
                let t_crest = c.phase / w;
                let kin = wv.kinematics_linear(0.0, 0.0, t_crest, RHO);
                let u_mwl = a * w / (k * h).tanh();
                assert!(
                    (kin.u - u_mwl).abs() <= 1e-12 * u_mwl,
                    "h {h} T {period}: {} vs {u_mwl}",
                    kin.u
                );
                // zero up-crossing (θ = −π/2 ⇒ sin θ = −1; use θ = π/2: sin = 1)
                let t_q = (c.phase - 0.5 * PI) / w;
                let kin = wv.kinematics_linear(0.0, 0.0, t_q, RHO);
                assert!((kin.w - a * w).abs() <= 1e-12 * a * w, "w(MWL) {} vs {}", kin.w, a * w);
                // bottom: w = 0 exactly (sinh 0), ∂w/∂t = 0
                let kin = wv.kinematics_linear(5.0, -h, 1.3, RHO);
                assert!(
                    kin.w.abs() <= 1e-15 * a * w && kin.dw_dt.abs() <= 1e-15 * a * w * w,
                    "{kin:?}"
                );
            }
        }
    }

    /// Dynamic pressure on the seabed p = ρga·cos θ/cosh(kh) (Wheeler leaves the seabed fixed:
    /// z' = −h for z = −h); and p_dyn = ρgη at the instantaneous surface, so the total pressure
    /// p_dyn − ρgz vanishes there.
    #[test]
    fn dynamic_pressure_seabed_and_surface() {
        for &h in &[12.0, 40.0, 100.0] {
            let wv = Waves::regular(3.5, 10.0, 0.0, h, G);
            let c = &wv.components[0];
            for &(x, t) in &[(0.0, 0.0), (10.0, 1.0), (3.0, 4.5)] {
                let th = c.k * x - c.omega * t + c.phase;
                let want = RHO * G * c.amplitude * th.cos() / (c.k * h).cosh();
                let got = wv.kinematics(x, -h, t, RHO).p_dyn;
                assert!((got - want).abs() <= 1e-12 * RHO * G * c.amplitude, "{got} vs {want}");
                let eta = wv.elevation(x, t);
                let ps = wv.kinematics(x, eta, t, RHO).p_dyn;
                assert!(
                    (ps - RHO * G * eta).abs() <= 1e-12 * RHO * G * c.amplitude,
                    "{ps} vs {}",
                    RHO * G * eta
                );
            }
        }
    }

    /// Wheeler stretching: at the instantaneous surface z = η the kinematics equal the MWL
    /// values of the unstretched profile (z' = 0), at crest and trough; above the surface
    /// everything is zero; the seabed values are unchanged.
    #[test]
    fn wheeler_stretching_at_crest_and_trough() {
        for &h in &[15.0, 100.0] {
            let wv = Waves::regular(2.0, 10.0, 0.0, h, G);
            let c = wv.components[0].clone();
            let sv = c.amplitude * c.omega / (c.k * h).tanh();
            let (sa, sp) = (sv * c.omega, RHO * G * c.amplitude);
            for &t in &[0.0, 5.0, 2.5, 1.0] {
                // t = 0: crest at x = 0; t = 5: trough (half period)
                let eta = wv.elevation(0.0, t);
                let at_surface = wv.kinematics(0.0, eta, t, RHO);
                let mwl = wv.kinematics_linear(0.0, 0.0, t, RHO);
                assert_kin_close(&at_surface, &mwl, sv, sa, sp, 1e-12);
                let above = wv.kinematics(0.0, eta + 1e-9, t, RHO);
                assert_eq!(above, Kinematics::default());
                let bottom = wv.kinematics(0.0, -h, t, RHO);
                let bottom_lin = wv.kinematics_linear(0.0, -h, t, RHO);
                assert_kin_close(&bottom, &bottom_lin, sv, sa, sp, 1e-12);
                // stretching is linear in between: half-way down the stretched column
                let zmid = 0.5 * (eta - h);
                let mid = wv.kinematics(0.0, zmid, t, RHO);
                let mid_lin = wv.kinematics_linear(0.0, -0.5 * h, t, RHO);
                assert_kin_close(&mid, &mid_lin, sv, sa, sp, 1e-12);
            }
            // crest: u = aω·coth(kh) at z = a
            let crest = wv.kinematics(0.0, c.amplitude, 0.0, RHO);
            let u_mwl = c.amplitude * c.omega / (c.k * h).tanh();
            assert!((crest.u - u_mwl).abs() <= 1e-12 * u_mwl);
        }
    }

    /// The linear field is a potential flow satisfying the linearised boundary conditions:
    /// continuity ∂u/∂x + ∂w/∂z = 0, the kinematic surface condition ∂η/∂t = w(0), the
    /// acceleration ∂u/∂t, and the irrotationality ∂u/∂z = ∂w/∂x. Checked with central
    /// differences of step δ: truncation (kδ)²/6 ≈ 10⁻⁸ for δ = 10⁻² m, k ≤ 0.1, rounding
    /// ε/(kδ) ≈ 10⁻¹³, so 10⁻⁶ of the scale bounds both.
    #[test]
    fn potential_flow_identities() {
        let d = 1e-2;
        for &h in &[20.0, 100.0] {
            let wv = Waves::regular(2.0, 10.0, 0.7, h, G);
            let c = wv.components[0].clone();
            let sv = c.amplitude * c.omega / (c.k * h).tanh();
            let sk = sv * c.k; // scale of velocity gradients
            for &(x, z, t) in &[(0.0, -3.0, 0.0), (7.0, -12.0, 2.0), (-20.0, -0.5 * h, 6.3)] {
                let f = |x: f64, z: f64, t: f64| wv.kinematics_linear(x, z, t, RHO);
                let dudx = (f(x + d, z, t).u - f(x - d, z, t).u) / (2.0 * d);
                let dwdz = (f(x, z + d, t).w - f(x, z - d, t).w) / (2.0 * d);
                assert!((dudx + dwdz).abs() < 1e-6 * sk, "continuity {dudx} + {dwdz}");
                let dudz = (f(x, z + d, t).u - f(x, z - d, t).u) / (2.0 * d);
                let dwdx = (f(x + d, z, t).w - f(x - d, z, t).w) / (2.0 * d);
                assert!((dudz - dwdx).abs() < 1e-6 * sk, "curl {dudz} − {dwdx}");
                // δt = 10⁻⁴ s: truncation (ωδt)²/6 ≈ 10⁻⁹, rounding ε/δt ≈ 10⁻¹²
                let dt = 1e-4;
                let dudt = (f(x, z, t + dt).u - f(x, z, t - dt).u) / (2.0 * dt);
                assert!((dudt - f(x, z, t).du_dt).abs() < 1e-6 * sv * c.omega);
                let detadt = (wv.elevation(x, t + dt) - wv.elevation(x, t - dt)) / (2.0 * dt);
                assert!((detadt - f(x, 0.0, t).w).abs() < 1e-6 * sv * c.omega, "kinematic BC");
            }
        }
    }

    /// Several components superpose linearly below the trough-free region when stretching is
    /// neutral (a point where η = 0 exactly is awkward to find for several components, so the
    /// check is on kinematics_linear) and the general path of `kinematics` agrees with the
    /// single-component fast path for one component.
    #[test]
    fn superposition_and_fast_path() {
        let h = 80.0;
        let a = Waves::regular(2.0, 9.0, 0.2, h, G);
        let b = Waves::regular(1.0, 5.0, 1.1, h, G);
        let mut comps = a.components.clone();
        comps.extend(b.components.clone());
        let ab = Waves::new(h, G, comps);
        for &(x, z, t) in &[(0.0, -5.0, 0.0), (4.0, -30.0, 1.7)] {
            let (ka, kb, kab) = (
                a.kinematics_linear(x, z, t, RHO),
                b.kinematics_linear(x, z, t, RHO),
                ab.kinematics_linear(x, z, t, RHO),
            );
            assert!((ka.u + kb.u - kab.u).abs() < 1e-14 * 10.0);
            assert!((ka.p_dyn + kb.p_dyn - kab.p_dyn).abs() < 1e-9);
        }
        // the general (n > 1) path with a zero-amplitude extra component equals the fast path
        let mut c2 = a.components.clone();
        c2.push(WaveComponent {
            amplitude: 0.0,
            omega: 1.0,
            k: wave_number(1.0, h, G),
            phase: 0.0,
        });
        let a2 = Waves::new(h, G, c2);
        for &(x, z, t) in &[(0.0, 0.5, 0.0), (4.0, -30.0, 1.7), (1.0, -0.2, 3.0)] {
            let (k1, k2) = (a.kinematics(x, z, t, RHO), a2.kinematics(x, z, t, RHO));
            // same arithmetic up to the order of the final products: a few ulp
            assert_kin_close(&k1, &k2, 1.0, 1.0, RHO * G, 1e-14);
        }
    }

    /// Calm water and stale caches: calm gives zeros; editing the public fields after
    /// construction still gives the correct (recomputed) kinematics.
    #[test]
    fn calm_and_edited_fields() {
        let calm = Waves::calm(100.0, G);
        assert!(calm.is_calm());
        assert_eq!(calm.kinematics(0.0, -10.0, 3.0, RHO), Kinematics::default());
        assert_eq!(calm.elevation(3.0, 1.0), 0.0);
        assert!(Waves::regular(0.0, 10.0, 0.0, 100.0, G).is_calm());

        let mut wv = Waves::regular(2.0, 10.0, 0.0, 100.0, G);
        let other = Waves::regular(2.0, 7.0, 0.0, 50.0, G);
        wv.components = other.components.clone();
        wv.depth = 50.0;
        let p = (3.0, -7.0, 1.2);
        assert_eq!(wv.kinematics(p.0, p.1, p.2, RHO), other.kinematics(p.0, p.1, p.2, RHO));
        wv.prepare();
        assert_eq!(wv.kinematics(p.0, p.1, p.2, RHO), other.kinematics(p.0, p.1, p.2, RHO));
    }

    /// A wave travelling towards −x (k < 0) mirrors the +x wave: u(−x) = −u(x), w(−x) = w(x).
    #[test]
    fn negative_direction() {
        let h = 60.0;
        let fwd = Waves::regular(2.0, 8.0, 0.4, h, G);
        let mut c = fwd.components[0].clone();
        c.k = -c.k;
        let back = Waves::new(h, G, vec![c]);
        for &(x, z, t) in &[(3.0, -5.0, 0.3), (10.0, -40.0, 2.0)] {
            let kf = fwd.kinematics(x, z, t, RHO);
            let kb = back.kinematics(-x, z, t, RHO);
            assert!((kf.u + kb.u).abs() < 1e-14 && (kf.w - kb.w).abs() < 1e-14 && (kf.p_dyn - kb.p_dyn).abs() < 1e-9);
        }
    }

    /// Invalid input never panics: the try_ constructors report it, the plain ones give NaN
    /// output that `validate` rejects.
    #[test]
    fn invalid_waves() {
        assert!(Waves::try_regular(2.0, 0.0, 0.0, 100.0, G).is_err());
        assert!(Waves::try_regular(-1.0, 10.0, 0.0, 100.0, G).is_err());
        assert!(Waves::try_regular(2.0, 10.0, 0.0, -5.0, G).is_err());
        assert!(Waves::try_regular(2.0, 10.0, f64::NAN, 100.0, G).is_err());
        let bad = Waves::regular(2.0, -3.0, 0.0, 100.0, G);
        assert!(bad.validate().is_err());
        assert!(bad.kinematics(0.0, -1.0, 0.0, RHO).u.is_nan());
        assert!(Waves::try_jonswap(2.0, 10.0, 0.5, 1, 10, 100.0, G).is_err());
        assert!(Waves::try_jonswap(2.0, 10.0, 3.3, 1, 0, 100.0, G).is_err());
        assert!(Waves::jonswap(2.0, f64::NAN, 3.3, 1, 10, 100.0, G).validate().is_err());
        assert!(Waves::regular(2.0, 10.0, 0.0, 100.0, G).validate().is_ok());
        assert!(Waves::jonswap(2.0, 10.0, 3.3, 1, 50, 100.0, G).validate().is_ok());
        let mut w = Waves::regular(2.0, 10.0, 0.0, 100.0, G);
        w.components[0].k *= 1.01;
        assert!(w.validate().is_err(), "k off the dispersion relation");
    }

    /// JONSWAP spectrum: ∫S dω = Hs²/16 (independent trapezoid quadrature in ω on
    /// [0.2·ω_p, 60·ω_p] with 4·10⁵ steps; the tail above holds 1.25/60⁴ ≈ 10⁻⁷ of m0 (S ≈
    /// C·ω⁻⁵ there), the range below e^{−1.25·5⁴}; trapezoid error ≈ 10⁻⁸), so 10⁻⁶ relative.
    /// For γ = 1 the closed-form Pierson–Moskowitz density 5/16·Hs²·ω_p⁴·ω⁻⁵·e^{−5/4(ω_p/ω)⁴}
    /// holds to rounding. The density peaks at ω_p = 2π/Tp.
    #[test]
    fn jonswap_spectrum_m0_and_peak() {
        let (hs, tp) = (3.0, 9.0);
        let wp = 2.0 * PI / tp;
        for &gamma in &[1.0, 2.0, 3.3, 7.0] {
            let s = Jonswap::new(hs, tp, gamma).unwrap();
            let n = 400_000;
            let (lo, hi) = (0.2 * wp, 60.0 * wp);
            let dw = (hi - lo) / n as f64;
            let mut m0 = 0.5 * (s.density(lo) + s.density(hi));
            for i in 1..n {
                m0 += s.density(lo + i as f64 * dw);
            }
            m0 *= dw;
            let want = hs * hs / 16.0;
            assert!(
                (m0 / want - 1.0).abs() < 1e-6,
                "γ = {gamma}: m0 = {m0}, Hs²/16 = {want}"
            );
            // peak: the grid maximum lies within one grid step of ω_p
            let grid: Vec<f64> = (0..20_001).map(|i| 0.5 * wp + i as f64 * 1e-4 * wp).collect();
            let imax = (0..grid.len())
                .max_by(|&a, &b| s.density(grid[a]).total_cmp(&s.density(grid[b])))
                .unwrap();
            assert!(
                (grid[imax] - wp).abs() <= 1e-4 * wp,
                "γ = {gamma}: peak at {} vs {wp}",
                grid[imax]
            );
        }
        let pm = Jonswap::new(hs, tp, 1.0).unwrap();
        for &w in &[0.5 * wp, wp, 1.7 * wp, 4.0 * wp] {
            let want = 5.0 / 16.0 * hs * hs * wp.powi(4) / w.powi(5) * (-1.25 * (wp / w).powi(4)).exp();
            assert!((pm.density(w) / want - 1.0).abs() < 1e-12);
        }
    }

    /// JONSWAP sea: equal-energy components carry m0 = Σa²/2 = Hs²/16 (to rounding); each
    /// band [lo, hi] holds exactly m0/n of the spectrum, checked by an independent 1024-step
    /// Simpson quadrature of S over the band (error ≪ 10⁻⁹; the bottom band is integrated from
    /// 0.2·ω_p, below which e^{−1.25·5⁴} of the energy lies; the top band reaches ω = ∞ and is
    /// left out); the component sits inside its band, the narrowest (densest) band is at ω_p
    /// (within the 0.3 % spacing of the bands there); k satisfies the dispersion relation.
    #[test]
    fn jonswap_components() {
        let (hs, tp, gamma, n) = (2.5, 10.0, 3.3, 400);
        let h = 100.0;
        let wp = 2.0 * PI / tp;
        let sea = Waves::jonswap(hs, tp, gamma, 42, n, h, G);
        assert_eq!(sea.components.len(), n);
        let m0: f64 = sea.components.iter().map(|c| 0.5 * c.amplitude * c.amplitude).sum();
        assert!((m0 / (hs * hs / 16.0) - 1.0).abs() < 1e-12, "m0 = {m0}");
        sea.validate().unwrap();
        let spec = Jonswap::new(hs, tp, gamma).unwrap();
        let bands = spec.equal_energy_bands(n);
        let mut worst: f64 = 0.0;
        let mut densest = (0.0, 0.0);
        for (j, &(w, lo, hi)) in bands.iter().enumerate() {
            assert!(lo < w && w < hi, "band {j}: {lo} {w} {hi}");
            assert_eq!(w, sea.components[j].omega);
            if j + 1 == n {
                continue;
            }
            let lo = lo.max(0.2 * wp);
            let m = 1024;
            let dw = (hi - lo) / m as f64;
            let mut e = spec.density(lo) + spec.density(hi);
            for i in 1..m {
                e += if i % 2 == 1 { 4.0 } else { 2.0 } * spec.density(lo + i as f64 * dw);
            }
            e *= dw / 3.0;
            worst = worst.max((e / (m0 / n as f64) - 1.0).abs());
            let est = (m0 / n as f64) / (hi - lo);
            if est > densest.0 {
                densest = (est, w);
            }
        }
        assert!(worst < 1e-9, "band energy vs m0/n: worst relative error {worst:e}");
        assert!(
            (densest.1 - wp).abs() < 0.003 * wp,
            "densest band at {} vs ω_p {wp}",
            densest.1
        );
    }

    /// More components than the stack buffer (256) take the unbuffered path, which must give the
    /// same kinematics as splitting the sea into two buffered halves and superposing them
    /// (linear below the surface when the stretching is computed from the whole sea: checked on
    /// the unstretched profile; and the surface cut-off uses the total elevation).
    #[test]
    fn many_components_path() {
        let sea = Waves::jonswap(2.0, 10.0, 3.3, 3, 300, 100.0, G);
        let (c1, c2) = sea.components.split_at(150);
        let a = Waves::new(100.0, G, c1.to_vec());
        let b = Waves::new(100.0, G, c2.to_vec());
        for &(x, z, t) in &[(0.0, -3.0, 0.0), (5.0, -40.0, 17.0)] {
            let (ka, kb, ks) = (
                a.kinematics_linear(x, z, t, RHO),
                b.kinematics_linear(x, z, t, RHO),
                sea.kinematics_linear(x, z, t, RHO),
            );
            assert!((ka.u + kb.u - ks.u).abs() < 1e-13 && (ka.dw_dt + kb.dw_dt - ks.dw_dt).abs() < 1e-13);
            assert!((ka.p_dyn + kb.p_dyn - ks.p_dyn).abs() < 1e-9);
        }
        let t = 4.0;
        let eta = sea.elevation(0.0, t);
        assert!((sea.elevation(0.0, t) - a.elevation(0.0, t) - b.elevation(0.0, t)).abs() < 1e-13);
        assert_eq!(sea.kinematics(0.0, eta + 1e-6, t, RHO), Kinematics::default());
        let at = sea.kinematics(0.0, eta, t, RHO);
        let mwl = sea.kinematics_linear(0.0, 0.0, t, RHO);
        assert!((at.u - mwl.u).abs() < 1e-12 && (at.p_dyn - mwl.p_dyn).abs() < 1e-8);
    }

    /// Same seed → bit-identical sea; another seed → other phases, same frequencies; phases in
    /// [0, 2π) and roughly uniform (mean π within 4σ = 4·π/√(3n)).
    #[test]
    fn jonswap_determinism() {
        let a = Waves::jonswap(2.0, 10.0, 3.3, 7, 300, 100.0, G);
        let b = Waves::jonswap(2.0, 10.0, 3.3, 7, 300, 100.0, G);
        let c = Waves::jonswap(2.0, 10.0, 3.3, 8, 300, 100.0, G);
        assert_eq!(a.components, b.components);
        assert!(a.components.iter().zip(&c.components).all(|(x, y)| x.omega == y.omega));
        assert!(
            a.components
                .iter()
                .zip(&c.components)
                .filter(|(x, y)| x.phase != y.phase)
                .count()
                > 290
        );
        let n = a.components.len() as f64;
        assert!(a.components.iter().all(|c| (0.0..2.0 * PI).contains(&c.phase)));
        let mean = a.components.iter().map(|c| c.phase).sum::<f64>() / n;
        assert!((mean - PI).abs() < 4.0 * PI / (3.0 * n).sqrt(), "mean phase {mean}");
        let (t, x, z) = (12.3, 4.0, -6.0);
        assert_eq!(a.kinematics(x, z, t, RHO), b.kinematics(x, z, t, RHO));
    }

    /// Ramp: 0 before, ½(1 − cos πs) = sin²(πs/2) inside, 1 after; the derivative is continuous
    /// (0 at both ends) and equals the central difference (truncation (π/D)³δ²/6·½ ≈ 10⁻¹⁰ for
    /// δ = 10⁻⁴ s); duration 0 is a step; `none` is 1.
    #[test]
    fn ramp_values_and_smoothness() {
        let r = Ramp::new(-8.0, 8.0);
        assert_eq!(r.factor(-100.0), 0.0);
        assert_eq!(r.factor(-8.0), 0.0);
        assert!((r.factor(-4.0) - 0.5).abs() < 1e-15);
        assert_eq!(r.factor(0.0), 1.0);
        assert_eq!(r.factor(50.0), 1.0);
        for i in 0..=80 {
            let t = -8.0 + 0.1 * i as f64;
            let s = (t + 8.0) / 8.0;
            assert!((r.factor(t) - (0.5 * PI * s).sin().powi(2)).abs() < 1e-14);
            let d = 1e-4;
            let fd = (r.factor(t + d) - r.factor(t - d)) / (2.0 * d);
            // at the two ends the second derivative jumps by (π/D)²/2, so the central difference
            // is off by (π/D)²/2·δ/4 ≈ 2·10⁻⁶ there
            let tol = if i == 0 || i == 80 {
                0.25 * (PI / 8.0).powi(2) * d
            } else {
                1e-8
            };
            assert!(
                (fd - r.derivative(t)).abs() < tol,
                "t = {t}: {fd} vs {}",
                r.derivative(t)
            );
            if i > 0 {
                assert!(r.factor(t) >= r.factor(t - 0.1));
            }
        }
        assert_eq!(r.derivative(-8.0), 0.0);
        assert_eq!(r.derivative(0.0), 0.0);
        // continuous derivative: → 0 at both ends from inside (slope (π/D)²/2·ε)
        assert!(r.derivative(-8.0 + 1e-6) < 1e-6 && r.derivative(-1e-6) < 1e-6);
        let step = Ramp::new(1.0, 0.0);
        assert_eq!(step.factor(0.999), 0.0);
        assert_eq!(step.factor(1.0), 1.0);
        assert_eq!(Ramp::none().factor(-1e300), 1.0);
    }

    /// Speed of `kinematics` (run with
    /// `cargo test -p fmu-riser --release -- --ignored --nocapture bench_kinematics`).
    #[test]
    #[ignore]
    fn bench_kinematics() {
        use std::time::Instant;
        for (name, wv) in [
            ("regular", Waves::regular(2.0, 10.0, 0.0, 100.0, G)),
            ("jonswap-100", Waves::jonswap(2.0, 10.0, 3.3, 1, 100, 100.0, G)),
        ] {
            let n = if wv.components.len() == 1 { 10_000_000 } else { 200_000 };
            let t0 = Instant::now();
            let mut acc = 0.0;
            for i in 0..n {
                let k = wv.kinematics((i % 7) as f64, -((i % 90) as f64) + 0.5, i as f64 * 1e-3, RHO);
                acc += k.u + k.w + k.du_dt + k.dw_dt + k.p_dyn;
            }
            let dt = t0.elapsed().as_secs_f64();
            println!(
                "{name}: {:.1} ns per kinematics call ({n} calls, checksum {acc:e})",
                dt / n as f64 * 1e9
            );
        }
    }
}
