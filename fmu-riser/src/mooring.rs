//! Quasi-static elastic catenary mooring (SPEC.md §3 "Mooring"), the MoorPy / MAP++ single-line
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

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use std::fmt;

/// Largest axial strain accepted in a solution (10 %, far beyond the ≈ 1 % at which steel chain
/// breaks): a solution that needs more is reported as [`MooringError::OverStretched`].
pub const MAX_STRAIN: f64 = 0.1;

/// Newton iteration limit before the bracketing fallback takes over.
const NEWTON_MAX_IT: u32 = 40;

/// A mooring error (never a panic).
#[derive(Clone, Debug, PartialEq)]
pub enum MooringError {
    /// A parameter or span is out of range or not finite; the text names it.
    InvalidParameter(String),
    /// The fairlead is farther from the anchor than the line can reach within [`MAX_STRAIN`].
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
    NoSolution(String),
    /// An error of line `index` of a spread.
    Line {
        /// Line index (0-based, line i at azimuth azimuth0 + 2π·i/n).
        index: usize,
        /// What went wrong.
        source: Box<MooringError>,
    },
}

impl fmt::Display for MooringError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MooringError::InvalidParameter(s) => write!(f, "invalid mooring parameter: {s}"),
            MooringError::OverStretched { x_span, z_span, length, strain } => write!(
                f,
                "mooring line over-stretched: spans X = {x_span:.3} m, Z = {z_span:.3} m need a strain of \
                 {:.2} % of the {length} m line (limit {:.0} %); the platform offset is too large or the \
                 line too short",
                100.0 * strain,
                100.0 * MAX_STRAIN
            ),
            MooringError::NoSolution(s) => write!(f, "mooring catenary has no solution: {s}"),
            MooringError::Line { index, source } => write!(f, "mooring line {index}: {source}"),
        }
    }
}

impl std::error::Error for MooringError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            MooringError::Line { source, .. } => Some(source.as_ref()),
            _ => None,
        }
    }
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
            Err(MooringError::InvalidParameter(format!("line {name} = {v} must be finite and > 0")))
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
        CatenaryLine { props, warm: None, iterations: 0, used_fallback: false }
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
                None => return Err(MooringError::NoSolution(format!("no V bracket for X = {x} m, Z = {z} m"))),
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
                None => return Err(MooringError::NoSolution(format!("no V bracket for X = {x} m, Z = {z} m"))),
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

/// Parameters of a spread of identical catenary lines (SPEC.md §5 "mooring").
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
    /// The reference case of SPEC.md §5: three 440 m chain lines, 115 kg/m, EA = 5·10⁸ N,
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
        for (name, v) in [("azimuth0", self.azimuth0), ("fairlead_radius", self.fairlead_radius), ("fairlead_z", self.fairlead_z), ("rho", self.rho)] {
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
        let props = LineProps { length: p.length, w: p.submerged_weight(), ea: p.ea };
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
        let saved: Vec<CatenaryLine> = self.lines.clone();
        let mut load = MooringLoad3::default();
        let depth = self.params.depth;
        for i in 0..self.lines.len() {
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
                    self.lines = saved;
                    return Err(MooringError::Line { index: i, source: Box::new(e) });
                }
            };
            self.tensions[i] = (h, v);
            let (ux, uy) = if x_span > 0.0 { (dx / x_span, dy / x_span) } else { (0.0, 0.0) };
            let f = [h * ux, h * uy, -v];
            let r = [pf[0] - x, pf[1], pf[2] - z];
            load.force[0] += f[0];
            load.force[1] += f[1];
            load.force[2] += f[2];
            load.moment[0] += r[1] * f[2] - r[2] * f[1];
            load.moment[1] += r[2] * f[0] - r[0] * f[2];
            load.moment[2] += r[0] * f[1] - r[1] * f[0];
        }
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

    /// Last solved fairlead tensions (H, V) [N] per line (H towards the anchor, V downwards).
    pub fn line_tensions(&self) -> Vec<(f64, f64)> {
        self.tensions.clone()
    }
}
