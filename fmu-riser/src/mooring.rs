//! Quasi-static elastic catenary mooring (docs/model.md §3 "Mooring"), the MoorPy / MAP++ single-line
//! formulation with seabed contact and no seabed friction, and the spread of lines acting on the
//! platform.
//!
//! # One line
//!
//! Line frame: anchor at the origin, fairlead at horizontal distance X and height Z > 0 above it.
//! Unknowns: the fairlead tension components H (horizontal, = the tension everywhere along a
//! frictionless line) and V (vertical). Unstretched length L, submerged weight per length w,
//! axial stiffness EA. With a = V/H, b = (V − wL)/H:
//!
//! * fully suspended (V ≥ wL, the anchor end lifts or just touches):
//!   X = (H/w)·(asinh a − asinh b) + H·L/EA,
//!   Z = (H/w)·(√(1+a²) − √(1+b²)) + (V·L − w·L²/2)/EA;
//! * seabed contact (V < wL, suspended length V/w, the rest lies straight on the seabed):
//!   X = L − V/w + (H/w)·asinh a + H·L/EA,
//!   Z = (H/w)·(√(1+a²) − 1) + V²/(2·EA·w).
//!
//! Both branches and their first derivatives agree at V = wL, so Newton's method with the
//! analytic Jacobian converges quadratically across the touchdown switch. The flexibility matrix
//! ∂(X, Z)/∂(H, V) is symmetric (the line is conservative).
//!
//! Special cases solved in closed form: a slack line hanging vertically from the fairlead with the
//! surplus lying slack on the seabed (H = 0), and a vertical line with X = 0.
//!
//! # The spread
//!
//! See [`Mooring::forces`] for the geometry and the sign conventions.

// `!(x > 0.0)` is used on purpose throughout: it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Largest axial strain accepted in a solution (10 %, far beyond the ≈ 1 % at which steel chain
/// breaks): a solution that needs more is reported as [`MooringError::OverStretched`].
pub const MAX_STRAIN: f64 = 0.1;

/// Newton iteration limit before the bracketing fallback takes over.
const NEWTON_MAX_IT: u32 = 40;

/// A mooring error (never a panic).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MooringError {
    /// A parameter or span is out of range or not finite; the text names it.
    #[error("invalid mooring parameter: {0}")]
    InvalidParameter(String),
    /// The fairlead is farther from the anchor than the line can reach within [`MAX_STRAIN`].
    #[error(
        "mooring line over-stretched: spans X = {x_span:.3} m, Z = {z_span:.3} m need a strain of \
         {:.2} % of the {length} m line (limit {:.0} %); the platform offset is too large or the \
         line too short",
        100.0 * strain,
        100.0 * MAX_STRAIN
    )]
    OverStretched {
        /// Horizontal span [m].
        x_span: f64,
        /// Vertical span [m].
        z_span: f64,
        /// Unstretched line length [m].
        length: f64,
        /// Strain the geometry needs (chord/L − 1, or the solution's fairlead T/EA).
        strain: f64,
    },
    /// The solver found no solution (should not happen for valid input; reported rather than
    /// hidden).
    #[error("mooring catenary has no solution: {0}")]
    NoSolution(String),
    /// An error of line `index` of a spread.
    #[error("mooring line {index}: {source}")]
    Line {
        /// Line index (0-based, line i at azimuth azimuth0 + 2π·i/n).
        index: usize,
        /// What went wrong.
        #[source]
        source: Box<MooringError>,
    },
}

/// Properties of one line.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LineProps {
    /// Unstretched length L [m].
    pub length: f64,
    /// Submerged weight per unit length w [N/m] (> 0).
    pub w: f64,
    /// Axial stiffness EA [N].
    pub ea: f64,
}

impl LineProps {
    /// Checks that all three are finite and positive.
    pub fn validate(&self) -> Result<(), MooringError> {
        let bad = |name: &str, v: f64| {
            Err(MooringError::InvalidParameter(format!(
                "line {name} = {v} must be finite and > 0"
            )))
        };
        if !(self.length.is_finite() && self.length > 0.0) {
            return bad("length", self.length);
        }
        if !(self.w.is_finite() && self.w > 0.0) {
            return bad("submerged weight per length w", self.w);
        }
        if !(self.ea.is_finite() && self.ea > 0.0) {
            return bad("EA", self.ea);
        }
        Ok(())
    }
}

/// Spans and flexibility matrix of the elastic catenary at fairlead tensions (H, V).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CatenaryEval {
    /// Horizontal span X(H, V) [m].
    pub x: f64,
    /// Vertical span Z(H, V) [m].
    pub z: f64,
    /// ∂X/∂H, ∂X/∂V, ∂Z/∂H, ∂Z/∂V [m/N].
    pub dx_dh: f64,
    /// ∂X/∂V
    pub dx_dv: f64,
    /// ∂Z/∂H (= ∂X/∂V)
    pub dz_dh: f64,
    /// ∂Z/∂V
    pub dz_dv: f64,
    /// True on the seabed-contact branch (V < wL).
    pub contact: bool,
}

/// The closed-form elastic catenary X(H, V), Z(H, V) of the module doc and its Jacobian, for
/// H > 0 and V ≥ 0 (written in cancellation-free forms).
pub fn catenary_spans(p: &LineProps, h: f64, v: f64) -> CatenaryEval {
    let (l, w, ea) = (p.length, p.w, p.ea);
    let a = v / h;
    let sa = (1.0 + a * a).sqrt();
    if v >= w * l {
        let b = (v - w * l) / h;
        let sb = (1.0 + b * b).sqrt();
        // asinh a − asinh b = ln((a + √(1+a²))/(b + √(1+b²))), both ≥ 0 here
        let dasinh = ((a + sa) / (b + sb)).ln();
        // √(1+a²) − √(1+b²) = (a − b)(a + b)/(√(1+a²) + √(1+b²)), a − b = wL/H
        let x = h / w * dasinh + h * l / ea;
        let z = l * (a + b) / (sa + sb) + (v * l - 0.5 * w * l * l) / ea;
        let cross = (1.0 / sa - 1.0 / sb) / w;
        CatenaryEval {
            x,
            z,
            dx_dh: (dasinh - a / sa + b / sb) / w + l / ea,
            dx_dv: cross,
            dz_dh: cross,
            dz_dv: (a / sa - b / sb) / w + l / ea,
            contact: false,
        }
    } else {
        // √(1+a²) − 1 = a²/(√(1+a²) + 1)
        let sm1 = a * a / (sa + 1.0);
        let x = l - v / w + h / w * a.asinh() + h * l / ea;
        let z = h / w * sm1 + v * v / (2.0 * ea * w);
        let cross = -sm1 / (sa * w); // (1/√(1+a²) − 1)/w
        CatenaryEval {
            x,
            z,
            dx_dh: (a.asinh() - a / sa) / w + l / ea,
            dx_dv: cross,
            dz_dh: cross,
            dz_dv: a / (sa * w) + v / (ea * w),
            contact: true,
        }
    }
}

/// One quasi-static elastic catenary line with a warm start for its Newton solver.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CatenaryLine {
    /// Line properties.
    pub props: LineProps,
    /// Last solution (H, V), the warm start of the next solve; None before the first solve.
    warm: Option<(f64, f64)>,
    /// Newton iterations (Jacobian solves) of the last solve.
    iterations: u32,
    /// Whether the last solve needed the bracketing fallback.
    used_fallback: bool,
}

impl CatenaryLine {
    /// A line without a warm start.
    pub fn new(props: LineProps) -> Self {
        CatenaryLine {
            props,
            warm: None,
            iterations: 0,
            used_fallback: false,
        }
    }

    /// Newton iterations (Jacobian solves) of the last solve (0 for a closed-form case or when the
    /// warm start already satisfied the tolerance).
    pub fn last_iterations(&self) -> u32 {
        self.iterations
    }

    /// Whether the last solve fell back to bracketing (Newton failed from its start point).
    pub fn last_used_fallback(&self) -> bool {
        self.used_fallback
    }

    /// The last solution (H, V), if any.
    pub fn last_solution(&self) -> Option<(f64, f64)> {
        self.warm
    }

    /// Forgets the warm start (the next solve starts from the textbook initial guess).
    pub fn reset_warm_start(&mut self) {
        self.warm = None;
    }

    /// Span tolerance [m]: 10⁻¹⁰·L, some 10³ times the rounding error of the closed-form spans.
    fn tol(&self) -> f64 {
        1e-10 * self.props.length
    }

    /// Solves for the fairlead tensions (H, V) [N] (horizontal towards the anchor, vertical
    /// downwards on the fairlead) for horizontal span `x_span` ≥ 0 and vertical span
    /// `z_span` > 0 (fairlead above the anchor). Newton's method from the last solution, with a
    /// bracketing fallback; an over-stretched or invalid configuration returns Err and leaves
    /// the warm start unchanged.
    pub fn solve(&mut self, x_span: f64, z_span: f64) -> Result<(f64, f64), MooringError> {
        self.props.validate()?;
        if !(x_span.is_finite() && x_span >= 0.0) {
            return Err(MooringError::InvalidParameter(format!(
                "horizontal span X = {x_span} m must be finite and ≥ 0"
            )));
        }
        if !(z_span.is_finite() && z_span > 0.0) {
            return Err(MooringError::InvalidParameter(format!(
                "vertical span Z = {z_span} m must be finite and > 0 (fairlead above the anchor)"
            )));
        }
        let LineProps { length: l, w, ea } = self.props;
        let chord = x_span.hypot(z_span);
        if chord > l * (1.0 + MAX_STRAIN) {
            return Err(MooringError::OverStretched {
                x_span,
                z_span,
                length: l,
                strain: chord / l - 1.0,
            });
        }
        // Closed-form vertical cases. A line hanging straight down from the fairlead to the
        // seabed has suspended length s with Z = s + w·s²/(2EA) (self-weight stretch).
        let s_vert = 2.0 * z_span / (1.0 + (1.0 + 2.0 * w * z_span / ea).sqrt());
        if s_vert < l && x_span <= l - s_vert {
            // slack: H = 0, the surplus lies (slack) on the seabed
            return self.accept(x_span, z_span, 0.0, w * s_vert, 0, false);
        }
        if s_vert >= l && x_span == 0.0 {
            // taut vertical: Z = L + (V·L − w·L²/2)/EA
            let v = ea * (z_span - l) / l + 0.5 * w * l;
            return self.accept(x_span, z_span, 0.0, v, 0, false);
        }

        let start = match self.warm {
            Some((h, v)) if h > 0.0 && v > 0.0 && h.is_finite() && v.is_finite() => (h, v),
            _ => initial_guess(&self.props, x_span, z_span),
        };
        if let Some((h, v, it)) = self.newton(start, x_span, z_span) {
            return self.accept(x_span, z_span, h, v, it, false);
        }
        // Fallback: restart Newton from the textbook guess, then bracketing.
        let guess = initial_guess(&self.props, x_span, z_span);
        if let Some((h, v, it)) = self.newton(guess, x_span, z_span) {
            return self.accept(x_span, z_span, h, v, it, true);
        }
        let (h, v) = self.bracket(x_span, z_span)?;
        match self.newton((h, v), x_span, z_span) {
            Some((h, v, it)) => self.accept(x_span, z_span, h, v, it, true),
            None => {
                let e = catenary_spans(&self.props, h, v);
                let res = (e.x - x_span).abs().max((e.z - z_span).abs());
                if res <= 1e3 * self.tol() {
                    self.accept(x_span, z_span, h, v, NEWTON_MAX_IT, true)
                } else {
                    Err(MooringError::NoSolution(format!(
                        "no convergence for X = {x_span} m, Z = {z_span} m, line {:?} (residual {res:e} m)",
                        self.props
                    )))
                }
            }
        }
    }

    /// Checks the strain limit and stores the solution as the next warm start.
    fn accept(
        &mut self,
        x_span: f64,
        z_span: f64,
        h: f64,
        v: f64,
        iterations: u32,
        fallback: bool,
    ) -> Result<(f64, f64), MooringError> {
        let strain = h.hypot(v) / self.props.ea;
        if strain > MAX_STRAIN {
            return Err(MooringError::OverStretched {
                x_span,
                z_span,
                length: self.props.length,
                strain,
            });
        }
        self.warm = Some((h, v));
        self.iterations = iterations;
        self.used_fallback = fallback;
        Ok((h, v))
    }

    /// Damped Newton with the analytic Jacobian; None if it does not reach the tolerance.
    fn newton(&self, start: (f64, f64), x: f64, z: f64) -> Option<(f64, f64, u32)> {
        let tol = self.tol();
        let (mut h, mut v) = start;
        let resid = |e: &CatenaryEval| (e.x - x).abs().max((e.z - z).abs());
        let mut e = catenary_spans(&self.props, h, v);
        let mut rn = resid(&e);
        for it in 0..NEWTON_MAX_IT {
            if !rn.is_finite() {
                return None;
            }
            if rn <= tol {
                return Some((h, v, it));
            }
            let (rx, rz) = (e.x - x, e.z - z);
            let det = e.dx_dh * e.dz_dv - e.dx_dv * e.dz_dh;
            if !(det.is_finite() && det != 0.0) {
                return None;
            }
            let dh = -(e.dz_dv * rx - e.dx_dv * rz) / det;
            let dv = -(-e.dz_dh * rx + e.dx_dh * rz) / det;
            // keep H and V positive: at most a 90 % reduction per step
            let mut alpha: f64 = 1.0;
            if h + dh < 0.1 * h {
                alpha = alpha.min(0.9 * h / -dh);
            }
            if v + dv < 0.1 * v {
                alpha = alpha.min(0.9 * v / -dv);
            }
            // backtracking on the residual
            let mut accepted = false;
            for _ in 0..30 {
                let (hn, vn) = (h + alpha * dh, v + alpha * dv);
                let en = catenary_spans(&self.props, hn, vn);
                let rnn = resid(&en);
                if rnn.is_finite() && rnn < rn {
                    h = hn;
                    v = vn;
                    e = en;
                    rn = rnn;
                    accepted = true;
                    break;
                }
                alpha *= 0.5;
            }
            if !accepted {
                // no decrease possible: converged to rounding, or stuck
                return if rn <= 1e3 * tol { Some((h, v, it + 1)) } else { None };
            }
        }
        if rn <= tol {
            Some((h, v, NEWTON_MAX_IT))
        } else {
            None
        }
    }

    /// Robust fallback: for fixed H, Z(H, V) increases monotonically in V, so V(H) follows by
    /// bisection; X(H, V(H)) increases with H, so H follows by bisection too.
    fn bracket(&self, x: f64, z: f64) -> Result<(f64, f64), MooringError> {
        let p = &self.props;
        let v_of_h = |h: f64| -> Option<f64> {
            let (mut lo, mut hi) = (0.0, (p.w * p.length).max(1.0));
            let mut n = 0;
            while catenary_spans(p, h, hi).z < z {
                hi *= 2.0;
                n += 1;
                if n > 200 {
                    return None;
                }
            }
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if mid <= lo || mid >= hi {
                    break;
                }
                if catenary_spans(p, h, mid).z < z {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            Some(0.5 * (lo + hi))
        };
        let g = |h: f64| -> Option<f64> { v_of_h(h).map(|v| catenary_spans(p, h, v).x - x) };
        let h_max = p.ea * MAX_STRAIN;
        let mut lo = 1e-12 * p.w * p.length;
        let mut hi = p.w * p.length;
        loop {
            match g(hi) {
                Some(gh) if gh >= 0.0 => break,
                Some(_) => {
                    lo = hi;
                    hi *= 2.0;
                    if hi > h_max {
                        return Err(MooringError::OverStretched {
                            x_span: x,
                            z_span: z,
                            length: p.length,
                            strain: hi / p.ea,
                        });
                    }
                }
                None => {
                    return Err(MooringError::NoSolution(format!(
                        "no V bracket for X = {x} m, Z = {z} m"
                    )))
                }
            }
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            match g(mid) {
                Some(gm) if gm < 0.0 => lo = mid,
                Some(_) => hi = mid,
                None => {
                    return Err(MooringError::NoSolution(format!(
                        "no V bracket for X = {x} m, Z = {z} m"
                    )))
                }
            }
        }
        let h = 0.5 * (lo + hi);
        let v = v_of_h(h).ok_or_else(|| MooringError::NoSolution(format!("no V bracket for X = {x} m, Z = {z} m")))?;
        Ok((h, v))
    }
}

/// Textbook start point (Peyrot & Goulois 1979, as in MAP++ and MoorPy).
fn initial_guess(p: &LineProps, x: f64, z: f64) -> (f64, f64) {
    let l = p.length;
    let lambda = if x <= 1e-6 * l {
        1e6
    } else if x.hypot(z) >= l {
        0.2
    } else {
        (3.0 * ((l * l - z * z) / (x * x) - 1.0)).sqrt()
    };
    let h = (0.5 * p.w * x / lambda).abs().max(1e-6 * p.w * l);
    let v = 0.5 * p.w * (z / lambda.tanh() + l);
    (h, v)
}

/// Parameters of a spread of identical catenary lines (docs/model.md §5 "mooring").
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MooringParams {
    /// Number of lines, equally spaced in azimuth.
    pub n_lines: usize,
    /// Azimuth of line 0 [rad], measured from +x towards +y.
    pub azimuth0: f64,
    /// Radius of the anchor circle (on the seabed, about the platform's rest position) [m].
    pub anchor_radius: f64,
    /// Radius of the fairlead circle in the body frame [m].
    pub fairlead_radius: f64,
    /// Fairlead height in the body frame relative to the reference point [m] (negative below).
    pub fairlead_z: f64,
    /// Water depth (anchors at z = −depth) [m].
    pub depth: f64,
    /// Unstretched line length [m].
    pub length: f64,
    /// Mass per unit length in air [kg/m].
    pub mass_per_length: f64,
    /// Density of the line material [kg/m³] (for the buoyancy).
    pub steel_density: f64,
    /// Axial stiffness EA [N].
    pub ea: f64,
    /// Sea-water density [kg/m³].
    pub rho: f64,
    /// Gravitational acceleration [m/s²].
    pub g: f64,
}

impl Default for MooringParams {
    /// The reference case of docs/model.md §5: three 440 m chain lines, 115 kg/m, EA = 5·10⁸ N,
    /// anchors at 400 m radius in 100 m of water, fairleads at 5 m radius, 8 m below the
    /// reference point.
    fn default() -> Self {
        MooringParams {
            n_lines: 3,
            azimuth0: 0.0,
            anchor_radius: 400.0,
            fairlead_radius: 5.0,
            fairlead_z: -8.0,
            depth: 100.0,
            length: 440.0,
            mass_per_length: 115.0,
            steel_density: 7850.0,
            ea: 5e8,
            rho: 1025.0,
            g: 9.80665,
        }
    }
}

impl MooringParams {
    /// Submerged weight per length w = m·g·(1 − ρ/ρ_steel) [N/m].
    pub fn submerged_weight(&self) -> f64 {
        self.mass_per_length * self.g * (1.0 - self.rho / self.steel_density)
    }

    /// Checks ranges and finiteness.
    pub fn validate(&self) -> Result<(), MooringError> {
        let err = |s: String| Err(MooringError::InvalidParameter(s));
        if self.n_lines == 0 || self.n_lines > 64 {
            return err(format!("mooring n_lines = {} must lie in [1, 64]", self.n_lines));
        }
        let pos = [
            ("anchor_radius", self.anchor_radius),
            ("depth", self.depth),
            ("length", self.length),
            ("mass_per_length", self.mass_per_length),
            ("steel_density", self.steel_density),
            ("ea", self.ea),
            ("g", self.g),
        ];
        for (name, v) in pos {
            if !(v.is_finite() && v > 0.0) {
                return err(format!("mooring {name} = {v} must be finite and > 0"));
            }
        }
        for (name, v) in [
            ("azimuth0", self.azimuth0),
            ("fairlead_radius", self.fairlead_radius),
            ("fairlead_z", self.fairlead_z),
            ("rho", self.rho),
        ] {
            if !v.is_finite() {
                return err(format!("mooring {name} = {v} must be finite"));
            }
        }
        if self.fairlead_radius < 0.0 || self.rho < 0.0 {
            return err("mooring fairlead_radius and rho must be ≥ 0".into());
        }
        if !(self.fairlead_z > -self.depth) {
            return err(format!(
                "mooring fairlead_z = {} m must be above the seabed at −{} m",
                self.fairlead_z, self.depth
            ));
        }
        if !(self.steel_density > self.rho) {
            return err(format!(
                "mooring steel_density = {} kg/m³ must exceed the water density {} kg/m³ (the line would float)",
                self.steel_density, self.rho
            ));
        }
        Ok(())
    }
}

/// Resultant of all lines on the platform in 3-D (world axes, moment about the reference point).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MooringLoad3 {
    /// Force [N] (x, y, z).
    pub force: [f64; 3],
    /// Moment about the reference point [N·m] (x, y, z), right-handed.
    pub moment: [f64; 3],
}

/// A spread of catenary lines on a platform moving in surge, heave and pitch.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Mooring {
    params: MooringParams,
    lines: Vec<CatenaryLine>,
    /// Fairleads in the body frame (relative to the reference point), [x, y, z].
    fairleads: Vec<[f64; 3]>,
    /// Anchors in the world frame, [x, y, z].
    anchors: Vec<[f64; 3]>,
    tensions: Vec<(f64, f64)>,
}

impl Mooring {
    /// Builds the spread and solves it once at rest (x = z = θ = 0), which also warm-starts the
    /// lines. Fails for invalid parameters or when the rest configuration has no solution.
    pub fn new(p: MooringParams) -> Result<Self, MooringError> {
        p.validate()?;
        let props = LineProps {
            length: p.length,
            w: p.submerged_weight(),
            ea: p.ea,
        };
        props.validate()?;
        let n = p.n_lines;
        let mut fairleads = Vec::with_capacity(n);
        let mut anchors = Vec::with_capacity(n);
        for i in 0..n {
            let psi = p.azimuth0 + 2.0 * PI * i as f64 / n as f64;
            let (s, c) = psi.sin_cos();
            fairleads.push([p.fairlead_radius * c, p.fairlead_radius * s, p.fairlead_z]);
            anchors.push([p.anchor_radius * c, p.anchor_radius * s, -p.depth]);
        }
        let mut m = Mooring {
            lines: vec![CatenaryLine::new(props); n],
            params: p,
            fairleads,
            anchors,
            tensions: vec![(0.0, 0.0); n],
        };
        m.forces(0.0, 0.0, 0.0)?;
        Ok(m)
    }

    /// The parameters.
    pub fn params(&self) -> &MooringParams {
        &self.params
    }

    /// The lines (with their warm starts).
    pub fn lines(&self) -> &[CatenaryLine] {
        &self.lines
    }

    /// Largest Newton iteration count of the lines in the last evaluation.
    pub fn last_iterations(&self) -> u32 {
        self.lines.iter().map(|l| l.last_iterations()).max().unwrap_or(0)
    }

    /// World position of fairlead `i` for surge x, heave z and pitch θ.
    pub fn fairlead_position(&self, i: usize, x: f64, z: f64, theta: f64) -> Option<[f64; 3]> {
        let b = self.fairleads.get(i)?;
        let (s, c) = theta.sin_cos();
        Some([x + c * b[0] + s * b[2], b[1], z - s * b[0] + c * b[2]])
    }

    /// Full 3-D resultant of all lines for surge `x`, heave `z` and pitch `theta` (see
    /// [`Mooring::forces`] for the conventions). On Err no warm start or tension changes.
    pub fn loads_3d(&mut self, x: f64, z: f64, theta: f64) -> Result<MooringLoad3, MooringError> {
        if !(x.is_finite() && z.is_finite() && theta.is_finite()) {
            return Err(MooringError::InvalidParameter(format!(
                "platform position x = {x} m, z = {z} m, pitch = {theta} rad must be finite"
            )));
        }
        // New tensions go to a stack buffer and are committed only when every line solved; on
        // an error the warm starts of the lines already solved are put back (n ≤ 64).
        let mut new_t = [(0.0, 0.0); 64];
        let mut load = MooringLoad3::default();
        let depth = self.params.depth;
        let n = self.lines.len().min(64);
        #[allow(clippy::needless_range_loop)] // i indexes lines, anchors, fairleads and buffers
        for i in 0..n {
            let pf = match self.fairlead_position(i, x, z, theta) {
                Some(p) => p,
                None => break,
            };
            let a = self.anchors[i];
            let (dx, dy) = (a[0] - pf[0], a[1] - pf[1]);
            let x_span = dx.hypot(dy);
            let z_span = pf[2] + depth;
            let (h, v) = match self.lines[i].solve(x_span, z_span) {
                Ok(hv) => hv,
                Err(e) => {
                    for j in 0..i {
                        self.lines[j].warm = Some(self.tensions[j]);
                    }
                    return Err(MooringError::Line {
                        index: i,
                        source: Box::new(e),
                    });
                }
            };
            new_t[i] = (h, v);
            let (ux, uy) = if x_span > 0.0 {
                (dx / x_span, dy / x_span)
            } else {
                (0.0, 0.0)
            };
            let f = [h * ux, h * uy, -v];
            let r = [pf[0] - x, pf[1], pf[2] - z];
            load.force[0] += f[0];
            load.force[1] += f[1];
            load.force[2] += f[2];
            load.moment[0] += r[1] * f[2] - r[2] * f[1];
            load.moment[1] += r[2] * f[0] - r[0] * f[2];
            load.moment[2] += r[0] * f[1] - r[1] * f[0];
        }
        self.tensions[..n].copy_from_slice(&new_t[..n]);
        Ok(load)
    }

    /// In-plane resultant (fx [N], fz [N], my [N·m]) of all lines on the platform.
    ///
    /// Geometry: the reference point is at (x, 0, z) in the world (at rest (0, 0, 0): on the
    /// centreline at MWL); pitch θ is a right-handed rotation about +y, positive turning +z
    /// towards +x (the top of the platform moves towards +x), so a body point b goes to
    /// (x + cos θ·b_x + sin θ·b_z, b_y, z − sin θ·b_x + cos θ·b_z). Fairlead i sits at
    /// (r_f cos ψ_i, r_f sin ψ_i, fairlead_z) in the body frame, its anchor at
    /// (r_a cos ψ_i, r_a sin ψ_i, −depth), ψ_i = azimuth0 + 2π·i/n.
    ///
    /// Sign conventions: fx, fz are the force of the lines on the platform in world axes (fz < 0:
    /// the lines pull down); my = Σ (r_z·F_x − r_x·F_z) is the moment about +y at the reference
    /// point, positive in the sense of positive θ, so (fx, fz, my) are the generalised forces
    /// conjugate to (x, z, θ) (virtual work δW = fx·δx + fz·δz + my·δθ).
    ///
    /// The out-of-plane components (fy, mx, mz, see [`Mooring::loads_3d`]) vanish when the layout
    /// is symmetric about the x–z plane (e.g. n = 3, azimuth0 = 0) and are dropped here.
    pub fn forces(&mut self, x: f64, z: f64, theta: f64) -> Result<(f64, f64, f64), MooringError> {
        let l = self.loads_3d(x, z, theta)?;
        Ok((l.force[0], l.force[2], l.moment[1]))
    }

    /// Linearised stiffness K = −∂(fx, fz, my)/∂(x, z, θ) at (x, z, θ) by central differences
    /// (steps 1 cm, 1 cm, 10⁻⁴ rad: truncation ≈ 10⁻⁶ relative, rounding ≈ 10⁻⁸), for statics and
    /// linear analyses. Symmetric to that accuracy (the spread is conservative). Ends with an
    /// evaluation at (x, z, θ), so [`Mooring::line_tensions`] refer to that point.
    pub fn stiffness(&mut self, x: f64, z: f64, theta: f64) -> Result<[[f64; 3]; 3], MooringError> {
        let steps = [1e-2, 1e-2, 1e-4];
        let q0 = [x, z, theta];
        let mut k = [[0.0; 3]; 3];
        for j in 0..3 {
            let (mut qp, mut qm) = (q0, q0);
            qp[j] += steps[j];
            qm[j] -= steps[j];
            let fp = self.forces(qp[0], qp[1], qp[2])?;
            let fm = self.forces(qm[0], qm[1], qm[2])?;
            let (fp, fm) = ([fp.0, fp.1, fp.2], [fm.0, fm.1, fm.2]);
            for i in 0..3 {
                k[i][j] = -(fp[i] - fm[i]) / (2.0 * steps[j]);
            }
        }
        self.forces(x, z, theta)?;
        Ok(k)
    }

    /// Last solved fairlead tensions (H, V) [N] per line (H towards the anchor, V downwards).
    pub fn line_tensions(&self) -> Vec<(f64, f64)> {
        self.tensions.clone()
    }

    /// Takes the solver state of `other` (warm starts, iteration counts, last tensions) and keeps
    /// this spread's configuration (parameters, layout, line properties): with `other` a restored
    /// copy, the two then agree exactly iff `other`'s configuration is this one. False (nothing
    /// copied) if the line counts differ.
    pub fn copy_solver_state_from(&mut self, other: &Mooring) -> bool {
        if other.lines.len() != self.lines.len() || other.tensions.len() != self.tensions.len() {
            return false;
        }
        for (a, b) in self.lines.iter_mut().zip(&other.lines) {
            a.warm = b.warm;
            a.iterations = b.iterations;
            a.used_fallback = b.used_fallback;
        }
        self.tensions.clone_from(&other.tensions);
        true
    }

    /// Checks the solver state of a restored spread: one warm start and tension per line, all
    /// finite (a warm start that is not positive is ignored by the solver).
    pub fn check_solver_state(&self) -> Result<(), String> {
        if self.lines.len() != self.params.n_lines || self.tensions.len() != self.params.n_lines {
            return Err(format!(
                "{} mooring lines and {} tensions for n_lines = {}",
                self.lines.len(),
                self.tensions.len(),
                self.params.n_lines
            ));
        }
        for (i, (l, t)) in self.lines.iter().zip(&self.tensions).enumerate() {
            let (h, v) = l.warm.unwrap_or((0.0, 0.0));
            if !(h.is_finite() && v.is_finite() && t.0.is_finite() && t.1.is_finite()) {
                return Err(format!("mooring line {i}: warm start ({h}, {v}) N, tension ({}, {}) N", t.0, t.1));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Spans of an elastic line with fairlead tensions (H, V) by direct quadrature of its shape,
    /// independent of the closed form: along the unstretched arc length s from the anchor the
    /// vertical tension is V_a + w·s with V_a = max(V − wL, 0) (a frictionless seabed carries
    /// the rest: the first L_B = L − V/w lie flat with tension H), and the stretched element
    /// (1 + T/EA)·ds has direction (H, V(s))/T, so dx/ds = H/T + H/EA, dz/ds = V(s)/T + V(s)/EA.
    /// Composite Simpson with `n` steps on the suspended part (error ∝ n⁻⁴, < 10⁻¹² relative
    /// for n = 4000 and these smooth integrands).
    fn spans_by_quadrature(p: &LineProps, h: f64, v: f64, n: usize) -> (f64, f64) {
        let (l, w, ea) = (p.length, p.w, p.ea);
        let (s0, va) = if v >= w * l { (0.0, v - w * l) } else { (l - v / w, 0.0) };
        let mut x = s0 * (1.0 + h / ea);
        let mut z = 0.0;
        let ds = (l - s0) / n as f64;
        for i in 0..=n {
            let s = i as f64 * ds;
            let vs = va + w * s;
            let t = h.hypot(vs);
            let c = if i == 0 || i == n {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            x += c * ds / 3.0 * (h / t + h / ea);
            z += c * ds / 3.0 * (vs / t + vs / ea);
        }
        (x, z)
    }

    /// The textbook closed forms (MAP++ / MoorPy with zero seabed friction), written directly
    /// with asinh and square roots.
    fn spans_textbook(p: &LineProps, h: f64, v: f64) -> (f64, f64) {
        let (l, w, ea) = (p.length, p.w, p.ea);
        if v >= w * l {
            let vb = v - w * l;
            let x = h / w * ((v / h).asinh() - (vb / h).asinh()) + h * l / ea;
            let z = h / w * ((1.0 + (v / h).powi(2)).sqrt() - (1.0 + (vb / h).powi(2)).sqrt())
                + (v * l - 0.5 * w * l * l) / ea;
            (x, z)
        } else {
            let x = l - v / w + h / w * (v / h).asinh() + h * l / ea;
            let z = h / w * ((1.0 + (v / h).powi(2)).sqrt() - 1.0) + v * v / (2.0 * ea * w);
            (x, z)
        }
    }

    fn chain() -> LineProps {
        let p = MooringParams::default();
        LineProps {
            length: p.length,
            w: p.submerged_weight(),
            ea: p.ea,
        }
    }

    /// Fully suspended line (a soft line, EA = 10⁷ N, so that stretch matters: 1–2 %): spans
    /// are generated from chosen (H0, V0) with V0 > wL by the independent shape quadrature; the
    /// solver recovers (H0, V0), and the textbook closed form at the solution reproduces the
    /// spans. Solver tolerance 10⁻¹⁰·L on the spans; quadrature and rounding ≈ 10⁻¹²; hence
    /// 10⁻⁹·L on spans and 10⁻⁷ relative on the tensions (the inverse map's condition number
    /// here is below 10²).
    #[test]
    fn suspended_line_matches_elastic_catenary() {
        let p = LineProps {
            length: 100.0,
            w: 800.0,
            ea: 1e7,
        };
        for &(h0, v0) in &[(1e5, 1.2e5), (2e4, 9e4), (1.5e5, 8.1e4), (5e3, 1.5e5)] {
            assert!(v0 > p.w * p.length);
            let (x, z) = spans_by_quadrature(&p, h0, v0, 4000);
            let mut line = CatenaryLine::new(p.clone());
            let (h, v) = line.solve(x, z).unwrap();
            assert!(
                (h / h0 - 1.0).abs() < 1e-7 && (v / v0 - 1.0).abs() < 1e-7,
                "({h0}, {v0}) → ({h}, {v})"
            );
            let (xt, zt) = spans_textbook(&p, h, v);
            for (a, b, what) in [(xt, x, "X textbook"), (zt, z, "Z textbook")] {
                assert!((a - b).abs() < 1e-9 * p.length, "({x}, {z}) {what}: {a} vs {b}");
            }
        }
    }

    /// Seabed contact (the reference chain at rest: X = 395 m, Z = 92 m): the same two
    /// independent checks, and the suspended length V/w is shorter than L.
    #[test]
    fn contact_line_matches_elastic_catenary() {
        let p = chain();
        for &(x, z) in &[(395.0, 92.0), (380.0, 92.0), (410.0, 100.0), (400.0, 60.0)] {
            let mut line = CatenaryLine::new(p.clone());
            let (h, v) = line.solve(x, z).unwrap();
            assert!(v < p.w * p.length, "({x}, {z}) should touch the seabed");
            let (xt, zt) = spans_textbook(&p, h, v);
            let (xq, zq) = spans_by_quadrature(&p, h, v, 4000);
            for (a, b, what) in [
                (xt, x, "X textbook"),
                (zt, z, "Z textbook"),
                (xq, x, "X quadrature"),
                (zq, z, "Z quadrature"),
            ] {
                assert!((a - b).abs() < 1e-9 * p.length, "({x}, {z}) {what}: {a} vs {b}");
            }
        }
    }

    /// Inextensible limit (EA = 10¹⁶ N, stretch T/EA ≈ 10⁻¹¹): a catenary y = a·cosh(ξ/a)
    /// between ξ1 (anchor) and ξ2 (fairlead) has X = ξ2 − ξ1, Z = a(cosh(ξ2/a) − cosh(ξ1/a)),
    /// L = a(sinh(ξ2/a) − sinh(ξ1/a)), H = w·a, V = w·a·sinh(ξ2/a) (suspended, ξ1 ≥ 0), and with
    /// seabed contact (vertex at the touchdown point, suspended length s) X = L − s + a·asinh(s/a),
    /// Z = √(a² + s²) − a, V = w·s. The solver recovers H and V to 10⁻⁸ (the elastic correction
    /// ≈ 10⁻¹¹ and the span tolerance 10⁻¹⁰·L amplified by the condition of the inverse map).
    #[test]
    fn inextensible_limit() {
        let w = 500.0;
        // suspended: a = 40 m, ξ1 = 10 m, ξ2 = 70 m
        let (a, x1, x2): (f64, f64, f64) = (40.0, 10.0, 70.0);
        let l = a * ((x2 / a).sinh() - (x1 / a).sinh());
        let p = LineProps { length: l, w, ea: 1e16 };
        let (x, z) = (x2 - x1, a * ((x2 / a).cosh() - (x1 / a).cosh()));
        let (h, v) = CatenaryLine::new(p.clone()).solve(x, z).unwrap();
        assert!((h / (w * a) - 1.0).abs() < 1e-8, "H {h} vs {}", w * a);
        assert!((v / (w * a * (x2 / a).sinh()) - 1.0).abs() < 1e-8);
        // contact: L = 300 m, a = 50 m, s = 120 m
        let (l, a, s): (f64, f64, f64) = (300.0, 50.0, 120.0);
        let p = LineProps { length: l, w, ea: 1e16 };
        let (x, z) = (l - s + a * (s / a).asinh(), (a * a + s * s).sqrt() - a);
        let (h, v) = CatenaryLine::new(p).solve(x, z).unwrap();
        assert!((h / (w * a) - 1.0).abs() < 1e-8, "H {h} vs {}", w * a);
        assert!((v / (w * s) - 1.0).abs() < 1e-8, "V {v} vs {}", w * s);
    }

    /// Hanging limits. Slack: a line hanging straight down from the fairlead with the surplus on
    /// the seabed has H = 0 and V = w·s with s + w·s²/(2EA) = Z (self-weight stretch), for any
    /// X ≤ L − s. Taut vertical (X = 0, Z > L): V = EA·(Z − L)/L + wL/2. Nearly vertical taut
    /// (X = 10⁻⁴·L, tension ≥ 0.8·V along the whole line, so a taut elastic string): the chord
    /// grows by X²/(2Z), which adds ΔV ≈ EA/L·X²/(2Z), i.e. ΔV/V ≈ 4.5·10⁻⁷ here; asserted
    /// within a factor 2 of that estimate (the sag correction is of order wL/V ≈ 0.2).
    #[test]
    fn hanging_limits() {
        let p = LineProps {
            length: 200.0,
            w: 1000.0,
            ea: 1e8,
        };
        let z = 80.0;
        let s = (-1.0 + (1.0 + 2.0 * p.w * z / p.ea).sqrt()) * p.ea / p.w;
        for &x in &[0.0, 50.0, p.length - s - 1e-6] {
            let (h, v) = CatenaryLine::new(p.clone()).solve(x, z).unwrap();
            assert_eq!(h, 0.0);
            assert!((v / (p.w * s) - 1.0).abs() < 1e-12, "X = {x}: V = {v} vs {}", p.w * s);
        }
        // just beyond the slack limit H becomes small and positive, V continuous
        let (h, v) = CatenaryLine::new(p.clone()).solve(p.length - s + 0.01, z).unwrap();
        assert!(h > 0.0 && h < 0.01 * p.w * s, "H = {h}");
        assert!((v / (p.w * s) - 1.0).abs() < 1e-2);
        // taut vertical
        let zt = p.length * 1.01;
        let vt = p.ea * (zt - p.length) / p.length + 0.5 * p.w * p.length;
        let (h, v) = CatenaryLine::new(p.clone()).solve(0.0, zt).unwrap();
        assert_eq!(h, 0.0);
        assert!((v / vt - 1.0).abs() < 1e-12);
        let xs = 1e-4 * p.length;
        let (h, v) = CatenaryLine::new(p.clone()).solve(xs, zt).unwrap();
        let pred = p.ea / p.length * xs * xs / (2.0 * zt) / vt;
        let rel = v / vt - 1.0;
        assert!(
            h > 0.0 && rel > 0.5 * pred && rel < 2.0 * pred,
            "H = {h}, ΔV/V = {rel:e} vs {pred:e}"
        );
    }

    /// The tension map is conservative: (H, V) = ∇E(X, Z) for the line's energy, so
    /// ∂H/∂Z = ∂V/∂X (central differences, step 1 mm: truncation ≈ (δ/ℓ)² with ℓ ≈ 10 m the
    /// catenary scale, hence 10⁻⁴ relative to the larger of the two). The analytic flexibility
    /// matrix is symmetric by construction; this checks the solved map.
    #[test]
    fn tension_map_is_conservative() {
        let p = chain();
        let mut line = CatenaryLine::new(p);
        let d = 1e-3;
        for &(x, z) in &[(395.0, 92.0), (410.0, 90.0), (380.0, 95.0)] {
            let (_, v_xp) = line.solve(x + d, z).unwrap();
            let (_, v_xm) = line.solve(x - d, z).unwrap();
            let (h_zp, _) = line.solve(x, z + d).unwrap();
            let (h_zm, _) = line.solve(x, z - d).unwrap();
            let dv_dx = (v_xp - v_xm) / (2.0 * d);
            let dh_dz = (h_zp - h_zm) / (2.0 * d);
            assert!(
                (dv_dx - dh_dz).abs() < 1e-4 * dv_dx.abs().max(dh_dz.abs()),
                "{dv_dx} vs {dh_dz}"
            );
            // positive horizontal stiffness
            let (h_xp, _) = line.solve(x + d, z).unwrap();
            let (h_xm, _) = line.solve(x - d, z).unwrap();
            assert!(h_xp > h_xm);
        }
    }

    /// Warm start: over a sequence of spans changing by up to 5 cm per call (a platform at
    /// 1 m/s with a 50 ms step, far more than the riser step), Newton needs at most 3 Jacobian
    /// solves per call and never the fallback; cold solves agree with the warm ones to the
    /// tolerance.
    #[test]
    fn warm_start_converges_fast() {
        let p = chain();
        let mut warm = CatenaryLine::new(p.clone());
        warm.solve(395.0, 92.0).unwrap();
        let mut worst = 0;
        for i in 0..2000 {
            let t = i as f64 * 0.05;
            let x = 395.0 + 10.0 * (0.3 * t).sin();
            let z = 92.0 + 1.0 * (0.63 * t).sin();
            let (h, v) = warm.solve(x, z).unwrap();
            assert!(!warm.last_used_fallback());
            worst = worst.max(warm.last_iterations());
            if i % 97 == 0 {
                let (hc, vc) = CatenaryLine::new(p.clone()).solve(x, z).unwrap();
                assert!((h - hc).abs() < 1e-6 * h && (v - vc).abs() < 1e-6 * v);
            }
        }
        assert!(worst <= 3, "worst Newton iteration count {worst}");
    }

    /// The bracketing fallback finds the same solution as Newton (it is the safety net when
    /// Newton fails), both for suspended and contact lines.
    #[test]
    fn fallback_agrees_with_newton() {
        for (p, x, z) in [
            (chain(), 395.0, 92.0),
            (
                LineProps {
                    length: 100.0,
                    w: 800.0,
                    ea: 1e7,
                },
                60.0,
                75.0,
            ),
        ] {
            let line = CatenaryLine::new(p.clone());
            let (hb, vb) = line.bracket(x, z).unwrap();
            let (h, v) = CatenaryLine::new(p).solve(x, z).unwrap();
            assert!(
                (hb - h).abs() < 1e-6 * h && (vb - v).abs() < 1e-6 * v,
                "{hb} {vb} vs {h} {v}"
            );
        }
    }

    /// Over-stretched (chord beyond L·(1 + MAX_STRAIN)) and invalid input are errors, not
    /// panics, and leave the warm start alone.
    #[test]
    fn errors_not_panics() {
        let p = chain();
        let mut line = CatenaryLine::new(p.clone());
        let ok = line.solve(395.0, 92.0).unwrap();
        assert!(matches!(
            line.solve(500.0, 92.0),
            Err(MooringError::OverStretched { .. })
        ));
        assert_eq!(line.last_solution(), Some(ok));
        // taut but within the chord limit: the needed tension exceeds MAX_STRAIN·EA
        let soft = LineProps {
            length: 100.0,
            w: 100.0,
            ea: 1e5,
        };
        let r = CatenaryLine::new(soft).solve(0.0, 100.0 * (1.0 + 0.5 * MAX_STRAIN) + 9.0);
        assert!(r.is_err(), "{r:?}");
        for (x, z) in [
            (f64::NAN, 92.0),
            (-1.0, 92.0),
            (395.0, 0.0),
            (395.0, -3.0),
            (f64::INFINITY, 1.0),
        ] {
            assert!(
                matches!(line.solve(x, z), Err(MooringError::InvalidParameter(_))),
                "({x}, {z})"
            );
        }
        for bad in [
            LineProps {
                length: 0.0,
                ..p.clone()
            },
            LineProps { w: -1.0, ..p.clone() },
            LineProps {
                ea: f64::NAN,
                ..p.clone()
            },
        ] {
            assert!(CatenaryLine::new(bad).solve(395.0, 92.0).is_err());
        }
        assert_eq!(line.last_solution(), Some(ok));
        let msg = format!("{}", line.solve(500.0, 92.0).unwrap_err());
        assert!(msg.contains("over-stretched"), "{msg}");
    }

    /// At rest the three-line spread is symmetric: fx = 0 and my = 0 to rounding (relative to
    /// the line's H), fz = −3·V, every line carries the tensions of one line at X = R_a − R_f,
    /// Z = h + z_f, and the out-of-plane fy, mx, mz vanish also when displaced in x, z and θ.
    #[test]
    fn spread_symmetry() {
        let p = MooringParams::default();
        let mut m = Mooring::new(p.clone()).unwrap();
        let (fx, fz, my) = m.forces(0.0, 0.0, 0.0).unwrap();
        let (h, v) = CatenaryLine::new(chain())
            .solve(p.anchor_radius - p.fairlead_radius, p.depth + p.fairlead_z)
            .unwrap();
        assert!(fx.abs() < 1e-9 * h, "fx = {fx}");
        assert!(my.abs() < 1e-9 * h * p.fairlead_radius, "my = {my}");
        assert!((fz + 3.0 * v).abs() < 1e-9 * v);
        for &(hi, vi) in &m.line_tensions() {
            assert!((hi - h).abs() < 1e-9 * h && (vi - v).abs() < 1e-9 * v);
        }
        for &(x, z, th) in &[(10.0, 0.0, 0.0), (-7.0, 1.5, 0.03), (3.0, -2.0, -0.05)] {
            let l = m.loads_3d(x, z, th).unwrap();
            let scale = h * p.anchor_radius;
            assert!(l.force[1].abs() < 1e-9 * h, "fy = {}", l.force[1]);
            assert!(
                l.moment[0].abs() < 1e-9 * scale && l.moment[2].abs() < 1e-9 * scale,
                "{l:?}"
            );
        }
    }

    /// Restoring: surge +x gives fx < 0 (and −x gives fx > 0) and heave up pulls harder down.
    /// The quasi-static spread is conservative, so its stiffness matrix K = −∂(fx, fz, my)/
    /// ∂(x, z, θ) is symmetric; this holds only if my is the generalised force conjugate to θ,
    /// which checks the moment's sign convention and lever arms. `Mooring::stiffness` uses
    /// central differences (δx = δz = 1 cm, δθ = 10⁻⁴): truncation ≈ (δ/ℓ)² ≈ 10⁻⁶ of the
    /// entries; the solver's span tolerance 10⁻¹⁰·L = 44 nm adds force noise ≈ K·44 nm, i.e.
    /// ≈ 44 nm/(2δ) ≈ 2·10⁻⁶ relative; so 10⁻⁴ relative to √(K_ii·K_jj) leaves a wide margin
    /// while a wrong sign or lever arm in my (an error of order 1) cannot pass.
    #[test]
    fn spread_restoring_and_symmetric_stiffness() {
        let mut m = Mooring::new(MooringParams::default()).unwrap();
        let (fx_p, _, _) = m.forces(5.0, 0.0, 0.0).unwrap();
        let (fx_m, _, _) = m.forces(-5.0, 0.0, 0.0).unwrap();
        assert!(fx_p < 0.0 && fx_m > 0.0, "{fx_p} {fx_m}");
        let (_, fz0, _) = m.forces(0.0, 0.0, 0.0).unwrap();
        let (_, fz_up, _) = m.forces(0.0, 1.0, 0.0).unwrap();
        assert!(fz_up < fz0);
        for &q0 in &[[0.0, 0.0, 0.0], [8.0, 0.5, 0.02]] {
            let k = m.stiffness(q0[0], q0[1], q0[2]).unwrap();
            for i in 0..3 {
                assert!(k[i][i] > 0.0, "K[{i}][{i}] = {} at {q0:?}", k[i][i]);
                for j in 0..i {
                    let scale = (k[i][i] * k[j][j]).sqrt();
                    assert!(
                        (k[i][j] - k[j][i]).abs() < 1e-4 * scale,
                        "K[{i}][{j}] = {} vs K[{j}][{i}] = {} at {q0:?}",
                        k[i][j],
                        k[j][i]
                    );
                }
            }
        }
    }

    /// docs/model.md §5 quotes ≈ 60 kN horizontal and ≈ 140 kN vertical per line at rest for the
    /// reference chain; "≈" with two significant figures is read as ±5 %.
    #[test]
    fn reference_tensions_as_in_spec() {
        let m = Mooring::new(MooringParams::default()).unwrap();
        for &(h, v) in &m.line_tensions() {
            assert!((h / 60e3 - 1.0).abs() < 0.05, "H = {h}");
            assert!((v / 140e3 - 1.0).abs() < 0.05, "V = {v}");
        }
    }

    /// A failing line is reported with its index, the spread's state is left unchanged, and bad
    /// parameters are rejected by `new`.
    #[test]
    fn spread_errors() {
        let mut m = Mooring::new(MooringParams::default()).unwrap();
        let before = m.line_tensions();
        let e = m.forces(-100.0, 0.0, 0.0).unwrap_err();
        assert!(matches!(e, MooringError::Line { index: 0, .. }), "{e:?}");
        assert_eq!(m.line_tensions(), before);
        assert!(m.forces(f64::NAN, 0.0, 0.0).is_err());
        let bad = |f: fn(&mut MooringParams)| {
            let mut p = MooringParams::default();
            f(&mut p);
            Mooring::new(p).is_err()
        };
        assert!(bad(|p| p.n_lines = 0));
        assert!(bad(|p| p.steel_density = 1000.0));
        assert!(bad(|p| p.fairlead_z = -150.0));
        assert!(bad(|p| p.length = 300.0)); // shorter than the rest chord ≈ 406 m
        assert!(bad(|p| p.ea = -1.0));
    }

    /// Speed of `Mooring::forces` along a smooth platform motion, one call per 1 ms step (run
    /// with `cargo test -p fmu-riser --release -- --ignored --nocapture bench_mooring`).
    #[test]
    #[ignore]
    fn bench_mooring() {
        use std::time::Instant;
        let mut m = Mooring::new(MooringParams::default()).unwrap();
        let n = 200_000;
        let mut iters = 0u64;
        let t0 = Instant::now();
        let mut acc = 0.0;
        for i in 0..n {
            let t = i as f64 * 1e-3;
            let (fx, fz, my) = m
                .forces(
                    3.0 * (0.628 * t).sin(),
                    0.8 * (0.628 * t).cos(),
                    0.02 * (0.628 * t).sin(),
                )
                .unwrap();
            acc += fx + fz + my;
            iters += m.lines().iter().map(|l| l.last_iterations() as u64).sum::<u64>();
        }
        let dt = t0.elapsed().as_secs_f64();
        println!(
            "mooring: {:.0} ns per forces() call, {:.2} Newton iterations per line solve ({n} calls, checksum {acc:e})",
            dt / n as f64 * 1e9,
            iters as f64 / (3 * n) as f64
        );
    }
}
