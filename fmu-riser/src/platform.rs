//! Spar buoy: rigid body in surge x, heave z and pitch θ of the reference point on the centreline
//! at MWL (body frame: origin at the reference point, z_b up along the axis). A body point
//! (0, z_b) is at (x + z_b·sinθ, z + z_b·cosθ); positive θ turns the axis from +z towards +x
//! (right-handed about y). Generalised forces (F_x, F_z, M_y) with M_y = r_z·F_x − r_x·F_z.
//!
//! Mass matrix (small-angle, constant): rigid body with CG at z_G and radius of gyration k_yy
//! about the CG, plus the added mass of the Morison strips (surge/pitch, C_a on the hull cross
//! section along the draft) and the heave added mass ρ·C_a,end·(2/3)·π·r³.
//! Hydrostatics: heave ρ g ∇ − m g − ρ g A_wp z; pitch −C55·θ with
//! C55 = ρ g (I_wp + ∇ z_B) − m g z_G, i.e. ρ g ∇·GM of the hull with its own weight; the riser and
//! mooring loads act at their real points and bring their own (de)stabilising moments.
//! Excitation: Morison strips at their nominal depth (Froude–Krylov (1 + C_a)ρA·u̇ and drag on the
//! relative velocity, the hull velocity at the strip being ẋ + z·θ̇); heave: the dynamic pressure
//! on the keel times the keel area and keel drag ½ρ·C_d,end·A·|w_r|·w_r.

use crate::riser::FluidPoint;
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SparParams {
    pub diameter: f64,
    pub draft: f64,
    pub freeboard: f64,
    /// CG height in the body frame (negative below MWL) [m]
    pub zg: f64,
    /// pitch radius of gyration about the CG [m]
    pub kyy: f64,
    pub cd: f64,
    pub ca: f64,
    pub ca_end: f64,
    pub cd_end: f64,
    /// Additional linear heave damping as a fraction of critical, ζ·2·√(C33·(m + a33)): the radiation
    /// and viscous (strake, keel-edge) damping that strip theory leaves out (a usual practice for
    /// spars; the paper gives no value, see docs/model.md §5).
    pub heave_damping_ratio: f64,
    pub rho: f64,
    pub g: f64,
    /// number of Morison strips along the draft
    pub n_strips: usize,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Spar {
    pub p: SparParams,
    pub mass: f64,
    /// total (rigid + added) mass matrix over (x, z, θ)
    pub m: [[f64; 3]; 3],
    pub m_inv: [[f64; 3]; 3],
    pub a33: f64,
    /// additional linear heave damping [N·s/m]
    pub c_heave: f64,
    pub area: f64,
    pub volume: f64,
    pub c33: f64,
    pub c55: f64,
    /// strip centre depths (nominal, body frame) and length
    pub strip_z: Vec<f64>,
    pub strip_dz: f64,
}

/// Inverse of a symmetric positive-definite 3×3 matrix (adjugate formula).
pub fn inv3(a: &[[f64; 3]; 3]) -> Option<[[f64; 3]; 3]> {
    let det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
        + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
    if !(det.abs() > 0.0) || !det.is_finite() {
        return None;
    }
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            let (i1, i2) = ((j + 1) % 3, (j + 2) % 3);
            let (j1, j2) = ((i + 1) % 3, (i + 2) % 3);
            r[i][j] = (a[i1][j1] * a[i2][j2] - a[i1][j2] * a[i2][j1]) / det;
        }
    }
    Some(r)
}

impl Spar {
    pub fn area(p: &SparParams) -> f64 {
        std::f64::consts::FRAC_PI_4 * p.diameter * p.diameter
    }
    pub fn displaced_volume(p: &SparParams) -> f64 {
        Self::area(p) * p.draft
    }
    /// Hull mass that floats the hull at its draft when the external loads pull it down by
    /// `f_down` [N] (riser wire tension at the attachment minus the mooring's vertical force).
    pub fn ballast_mass(p: &SparParams, f_down: f64) -> f64 {
        p.rho * Self::displaced_volume(p) - f_down / p.g
    }

    pub fn new(p: SparParams, mass: f64) -> Option<Self> {
        let area = Self::area(&p);
        let r = 0.5 * p.diameter;
        let d = p.draft;
        let volume = area * d;
        let ma = p.rho * p.ca * area;
        let a11 = ma * d;
        let a15 = -ma * d * d / 2.0;
        let a55 = ma * d * d * d / 3.0;
        let a33 = p.rho * p.ca_end * 2.0 / 3.0 * std::f64::consts::PI * r * r * r;
        let i55 = mass * (p.kyy * p.kyy + p.zg * p.zg);
        let m = [
            [mass + a11, 0.0, mass * p.zg + a15],
            [0.0, mass + a33, 0.0],
            [mass * p.zg + a15, 0.0, i55 + a55],
        ];
        let m_inv = inv3(&m)?;
        let i_wp = std::f64::consts::PI * r.powi(4) / 4.0;
        let z_b = -d / 2.0;
        let c33 = p.rho * p.g * area;
        let c55 = p.rho * p.g * (i_wp + volume * z_b) - mass * p.g * p.zg;
        let n = p.n_strips.max(1);
        let strip_dz = d / n as f64;
        let strip_z = (0..n).map(|k| -d + (k as f64 + 0.5) * strip_dz).collect();
        let c_heave = p.heave_damping_ratio * 2.0 * (c33 * (mass + a33)).sqrt();
        Some(Spar { p, mass, m, m_inv, a33, area, volume, c33, c55, c_heave, strip_z, strip_dz })
    }

    /// Keel depth (body frame).
    pub fn keel_z(&self) -> f64 {
        -self.p.draft
    }

    /// Hydrostatic + gravity + hydrodynamic generalised force. `strips[k]` is the fluid kinematics
    /// at strip k (nominal depth), `keel` and `p_keel` [Pa] at the keel centre.
    pub fn forces(&self, q: [f64; 3], qd: [f64; 3], strips: Option<&[FluidPoint]>, keel: FluidPoint, p_keel: f64) -> [f64; 3] {
        let p = &self.p;
        let mut f = [0.0; 3];
        f[1] = p.rho * p.g * self.volume - self.mass * p.g - self.c33 * q[1];
        f[2] = -self.c55 * q[2];
        let cfk = p.rho * (1.0 + p.ca) * self.area * self.strip_dz;
        let cd = 0.5 * p.rho * p.cd * p.diameter * self.strip_dz;
        for (k, &z) in self.strip_z.iter().enumerate() {
            let fl = strips.map(|s| s[k]).unwrap_or_default();
            let ur = fl.u - (qd[0] + z * qd[2]);
            let fx = cfk * fl.du + cd * ur.abs() * ur;
            f[0] += fx;
            f[2] += z * fx;
        }
        let wr = keel.w - qd[1];
        // Keel: Froude–Krylov (dynamic pressure on the keel area) + the Morison added-mass inertia
        // a33·ẇ on the fluid acceleration (the same (1 + C_a) split as the strips; −a33·z̈ is in
        // the mass matrix) + keel drag. Without the a33·ẇ term the heave RAO at 10 s is 1.41
        // instead of the ≈ 1.2 of docs/model.md §5.
        f[1] += p_keel * self.area + self.a33 * keel.dw + 0.5 * p.rho * p.cd_end * self.area * wr.abs() * wr - self.c_heave * qd[1];
        f
    }

    #[inline]
    pub fn accel(&self, f: [f64; 3]) -> [f64; 3] {
        let mi = &self.m_inv;
        [
            mi[0][0] * f[0] + mi[0][1] * f[1] + mi[0][2] * f[2],
            mi[1][0] * f[0] + mi[1][1] * f[1] + mi[1][2] * f[2],
            mi[2][0] * f[0] + mi[2][1] * f[1] + mi[2][2] * f[2],
        ]
    }

    pub fn kinetic(&self, qd: [f64; 3]) -> f64 {
        let mut e = 0.0;
        for i in 0..3 {
            for j in 0..3 {
                e += 0.5 * qd[i] * self.m[i][j] * qd[j];
            }
        }
        e
    }

    /// Potential of the hydrostatic + gravity forces (zero at q = 0).
    pub fn potential(&self, q: [f64; 3]) -> f64 {
        let p = &self.p;
        -(p.rho * p.g * self.volume - self.mass * p.g) * q[1] + 0.5 * self.c33 * q[1] * q[1] + 0.5 * self.c55 * q[2] * q[2]
    }

    /// Heave natural period of the free hull, 2π·sqrt((m + a33)/C33).
    pub fn heave_period(&self) -> f64 {
        2.0 * std::f64::consts::PI * (self.m[1][1] / self.c33).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> SparParams {
        SparParams {
            diameter: 10.0,
            draft: 12.0,
            freeboard: 11.0,
            zg: -10.0,
            kyy: 5.0,
            cd: 0.0,
            ca: 1.0,
            ca_end: 0.6,
            cd_end: 0.0,
            heave_damping_ratio: 0.0,
            rho: 1025.0,
            g: 9.80665,
            n_strips: 12,
        }
    }

    /// Deep/finite-depth Airy wave: k from ω² = g k tanh(k h) (Newton), dynamic pressure at the
    /// keel p = ρ g a cosh(k(z+h))/cosh(kh)·cos(ωt) (at x = 0).
    fn wave_number(omega: f64, h: f64, g: f64) -> f64 {
        let mut k = omega * omega / g;
        for _ in 0..50 {
            let f = g * k * (k * h).tanh() - omega * omega;
            let df = g * (k * h).tanh() + g * k * h / (k * h).cosh().powi(2);
            k -= f / df;
        }
        k
    }

    /// Velocity-Verlet heave-only run (surge/pitch untouched since the forcing is vertical).
    #[allow(clippy::too_many_arguments)]
    fn run_heave(s: &Spar, z0: f64, w0: f64, dt: f64, steps: usize, p_amp: f64, dw_amp: f64, omega: f64, mut obs: impl FnMut(f64, f64)) {
        let mut q = [0.0, z0, 0.0];
        let mut qd = [0.0, w0, 0.0];
        let force = |t: f64, q: [f64; 3], qd: [f64; 3]| {
            let pk = p_amp * (omega * t).cos();
            let keel = FluidPoint { dw: dw_amp * (omega * t).cos(), ..Default::default() };
            let mut f = s.forces(q, qd, None, keel, pk);
            // remove the static offset (this test hull is ballasted to float free: ρ∇ = m)
            f[1] -= s.p.rho * s.p.g * s.volume - s.mass * s.p.g;
            s.accel(f)
        };
        let mut a = force(0.0, q, qd);
        for k in 0..steps {
            let t1 = (k + 1) as f64 * dt;
            for i in 0..3 {
                qd[i] += 0.5 * dt * a[i];
                q[i] += dt * qd[i];
            }
            a = force(t1, q, qd);
            for i in 0..3 {
                qd[i] += 0.5 * dt * a[i];
            }
            obs(t1, q[1]);
        }
    }

    /// Free heave of the hull: T_n = 2π·sqrt((m + a33)/(ρ g A_wp)), with m = ρ∇ (free floating) and
    /// a33 = ρ·C_a,end·(2/3)π r³. Velocity Verlet's period error is (ωdt)²/24 ≈ 1e-7 at dt = 1 ms;
    /// the crossing interpolation ~1e-6. Tolerance 1e-4.
    #[test]
    fn heave_natural_period() {
        let p = params();
        let m = p.rho * Spar::displaced_volume(&p);
        let s = Spar::new(p.clone(), m).unwrap();
        let r: f64 = 5.0;
        let a33 = p.rho * 0.6 * 2.0 / 3.0 * std::f64::consts::PI * r.powi(3);
        let t_exact = 2.0 * std::f64::consts::PI * ((m + a33) / (p.rho * p.g * Spar::area(&p))).sqrt();
        let mut cross = Vec::new();
        let mut prev = (0.0, 0.1);
        run_heave(&s, 0.1, 0.0, 1e-3, 60_000, 0.0, 0.0, 0.0, |t, z| {
            if prev.1 < 0.0 && z >= 0.0 {
                cross.push(prev.0 + (-prev.1) / (z - prev.1) * (t - prev.0));
            }
            prev = (t, z);
        });
        let t_meas = (cross[cross.len() - 1] - cross[0]) / (cross.len() - 1) as f64;
        let err = (t_meas - t_exact).abs() / t_exact;
        eprintln!("spar heave period: exact {t_exact:.4} s, measured {t_meas:.4} s, rel err {err:.2e}");
        assert!(err < 1e-4);
    }

    /// Free heave decay with the additional linear damping ratio ζ (drag off): successive maxima of
    /// z = A·e^(−ζω t)·cos(ω_d t − φ) are one damped period apart, so their ratio is exactly
    /// exp(−2πζ/√(1 − ζ²)) (logarithmic decrement). Velocity Verlet evaluates the damper with the
    /// half-kicked velocity, an O(ω·dt) ≈ 1e-3 error in the decay rate; the sampled maxima add
    /// (ω·dt)²/8 ≈ 1e-7. Tolerance 2e-3 on the decrement.
    #[test]
    fn heave_damping_ratio_gives_the_logarithmic_decrement() {
        let zeta = 0.1;
        let mut p = params();
        p.heave_damping_ratio = zeta;
        let m = p.rho * Spar::displaced_volume(&p);
        let s = Spar::new(p, m).unwrap();
        let mut peaks = Vec::new();
        let mut w = [0.0f64; 3];
        run_heave(&s, 0.5, 0.0, 1e-3, 40_000, 0.0, 0.0, 0.0, |_, z| {
            w = [w[1], w[2], z];
            if w[1] > w[0] && w[1] >= w[2] && w[1] > 0.0 {
                peaks.push(w[1]);
            }
        });
        assert!(peaks.len() >= 4, "{} maxima", peaks.len());
        let exact = 2.0 * std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt();
        for pair in peaks.windows(2).take(3) {
            let meas = (pair[0] / pair[1]).ln();
            let err = (meas - exact).abs() / exact;
            eprintln!("spar heave damping: decrement exact {exact:.5}, measured {meas:.5}, rel err {err:.2e}");
            assert!(err < 2e-3);
        }
    }

    /// Heave RAO in a regular wave (drag off) from the keel Froude–Krylov force and the keel's
    /// added-mass inertia on the fluid acceleration ẇ = −ω²a·sinh(k(h − d))/sinh(kh)·cos ωt:
    /// F/a = ρgA·cosh(k(h − d))/cosh(kh) − a33·ω²·sinh(k(h − d))/sinh(kh), Z/a = (F/a)/(C33 − ω²(m + a33)).
    /// Started on the particular solution (z(0) = Z, ż(0) = 0 for a cos forcing) there are no free
    /// oscillations to beat with; the measured amplitude differs only by the integrator's
    /// O((ωdt)²) ≈ 1e-6 error. Tolerance 1e-3.
    #[test]
    fn heave_rao_from_keel_pressure() {
        let p = params();
        let m = p.rho * Spar::displaced_volume(&p);
        let s = Spar::new(p.clone(), m).unwrap();
        let h = 100.0;
        let a = 1.0;
        let omega = 2.0 * std::f64::consts::PI / 10.0;
        let k = wave_number(omega, h, p.g);
        let p_amp = p.rho * p.g * a * (k * (h - p.draft)).cosh() / (k * h).cosh();
        let dw_amp = -omega * omega * a * (k * (h - p.draft)).sinh() / (k * h).sinh();
        let rao = (p_amp * s.area + s.a33 * dw_amp) / (s.c33 - omega * omega * s.m[1][1]);
        let mut zmax: f64 = 0.0;
        run_heave(&s, rao * a, 0.0, 1e-3, 100_000, p_amp, dw_amp, omega, |_, z| zmax = zmax.max(z.abs()));
        let err = (zmax / a - rao).abs() / rao;
        eprintln!("spar heave RAO at T=10 s: exact {rao:.4}, measured {:.4}, rel err {err:.2e}", zmax / a);
        assert!(err < 1e-3);
    }

    #[test]
    fn inverse_is_inverse() {
        let s = Spar::new(params(), 8.0e5).unwrap();
        for i in 0..3 {
            for j in 0..3 {
                let mut v = 0.0;
                for k in 0..3 {
                    v += s.m[i][k] * s.m_inv[k][j];
                }
                assert!((v - if i == j { 1.0 } else { 0.0 }).abs() < 1e-12);
            }
        }
    }
}
