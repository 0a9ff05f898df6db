//! Lumped-mass riser line in the vertical x–z plane (MoorDyn / OrcaFlex formulation).
//!
//! Nodes are numbered from the top (node 0, the tension ring) to the bottom (node N, the LFJ).
//! Segment `j` joins node `j` to node `j + 1`; its unit vector `t_j` points *down* the line.
//!
//! Per node: steel mass, internal sea water (free flooding; counted in the inertia where the node's
//! half segments are submerged at the nominal geometry, empty above MWL), added mass `C_a·ρ·V`
//! normal to the line (an anisotropic 2×2 node mass), Froude–Krylov `(1 + C_a)·ρ·V·a_fluid` normal
//! to the line, steel weight.
//! Per segment: an axial spring–damper (`EA/l0`, structural damping as a fraction of the segment's
//! critical damping), hydrostatics (buoyancy of the outer volume minus the weight of the internal
//! water, i.e. `ρ·g·A_steel` per submerged metre, as the gradient of an exact potential, so the
//! segment piercing the MWL is treated consistently), Morison drag on the relative velocity at the
//! segment midpoint, normal (`½ρ·C_d·D`) and tangential (`½ρ·C_d,ax·π·D`), on the submerged length.
//! Bending: rotational springs `k_b = EI/l` at interior nodes with the potential `k_b·(1 − t_{i−1}·t_i)`
//! (exactly `½k_b·φ²` for small angles, conservative, no trigonometry in the step).
//! The effective tension is the axial spring force (buoyancy is applied as a vertical force).

use serde::{Deserialize, Serialize};

/// Fluid kinematics at one point (horizontal/vertical velocity and acceleration), already
/// including current and the ramp factor.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct FluidPoint {
    pub u: f64,
    pub w: f64,
    pub du: f64,
    pub dw: f64,
}

impl FluidPoint {
    /// Linear blend `a + s·(b − a)`.
    #[inline]
    pub fn lerp(a: &FluidPoint, b: &FluidPoint, s: f64) -> FluidPoint {
        FluidPoint {
            u: a.u + s * (b.u - a.u),
            w: a.w + s * (b.w - a.w),
            du: a.du + s * (b.du - a.du),
            dw: a.dw + s * (b.dw - a.dw),
        }
    }
}

/// Physical properties of the riser pipe and its hydrodynamics.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct RiserProps {
    /// outer diameter [m]
    pub od: f64,
    /// wall thickness [m]
    pub wall: f64,
    /// Young's modulus [Pa]
    pub e: f64,
    /// steel density [kg/m³]
    pub density: f64,
    /// sea-water density [kg/m³]
    pub rho: f64,
    /// gravity [m/s²]
    pub g: f64,
    /// normal drag coefficient
    pub cd: f64,
    /// normal added-mass coefficient
    pub ca: f64,
    /// tangential drag coefficient (on the area π·D per metre)
    pub cd_axial: f64,
    /// axial structural damping as a fraction of each segment's critical damping
    pub damping_ratio: f64,
    /// bending stiffness switch (1 = EI from the pipe, 0 = a string); used by the tests
    pub bending: bool,
}

impl RiserProps {
    pub fn area_outer(&self) -> f64 {
        std::f64::consts::FRAC_PI_4 * self.od * self.od
    }
    pub fn id(&self) -> f64 {
        self.od - 2.0 * self.wall
    }
    pub fn area_inner(&self) -> f64 {
        std::f64::consts::FRAC_PI_4 * self.id() * self.id()
    }
    pub fn area_steel(&self) -> f64 {
        self.area_outer() - self.area_inner()
    }
    pub fn ea(&self) -> f64 {
        self.e * self.area_steel()
    }
    pub fn ei(&self) -> f64 {
        let (o, i) = (self.od, self.id());
        self.e * std::f64::consts::PI / 64.0 * (o.powi(4) - i.powi(4))
    }
}

/// Scratch buffers of one force evaluation (kept to avoid allocation in the step).
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct RiserScratch {
    /// segment unit vectors (pointing down the line)
    pub t: Vec<[f64; 2]>,
    /// segment lengths
    pub len: Vec<f64>,
    /// inverse segment lengths
    pub inv_len: Vec<f64>,
    /// per-segment generalised force dV/ds accumulator
    pub gs: Vec<[f64; 2]>,
    /// node tangents (unit)
    pub tau: Vec<[f64; 2]>,
    /// effective tension per segment (axial spring + damper) [N]
    pub tension: Vec<f64>,
}

/// The discretised line. All per-node arrays have `n + 1` entries, per-segment arrays `n`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct RiserLine {
    pub props: RiserProps,
    pub n: usize,
    /// unstretched segment lengths [m]
    pub l0: Vec<f64>,
    /// nominal (built) segment lengths [m], used for hydrostatics and masses
    pub l_nom: Vec<f64>,
    /// axial damping coefficient per segment [N·s/m]
    pub c_ax: Vec<f64>,
    /// node rotational bending stiffness (0 at the end nodes) [N·m/rad]
    pub kb: Vec<f64>,
    /// node inertia in all directions: steel + internal water [kg]
    pub m_s: Vec<f64>,
    /// per node: the part of `m_s` that is the internal sea water of the free-flooding pipe
    pub m_w: Vec<f64>,
    /// node normal added mass [kg]
    pub m_a: Vec<f64>,
    /// node submerged displaced volume for Froude–Krylov [m³]
    pub v_fk: Vec<f64>,
    /// node steel weight [N]
    pub w_steel: Vec<f64>,
    pub ea: f64,
    /// EA/l0 per segment (kept in step with `l0` by the constructor and `set_static_lengths`)
    pub k_ax: Vec<f64>,
    /// 1/m_s and 1/(m_s + m_a) per node (no extra mass)
    pub inv_m: Vec<[f64; 2]>,
}

/// Antiderivative used by the hydrostatic potential: H(z) = −min(z, 0)²/2, H' = max(−z, 0).
#[inline]
fn h_anti(z: f64) -> f64 {
    let m = z.min(0.0);
    -0.5 * m * m
}

/// Mean submerged depth G(z_a, z_b) = (1/l)∫ max(−z, 0) ds along a straight segment and its partial
/// derivatives. U_hydro = ρ·g·A_s·l·G is the potential of the net buoyancy ρ·g·A_s per submerged metre.
#[inline]
fn depth_mean(za: f64, zb: f64) -> (f64, f64, f64) {
    if za <= 0.0 && zb <= 0.0 {
        return (-(za + zb) * 0.5, -0.5, -0.5);
    }
    if za >= 0.0 && zb >= 0.0 {
        return (0.0, 0.0, 0.0);
    }
    let dz = zb - za;
    if dz.abs() < 1e-9 {
        return ((-0.5 * (za + zb)).max(0.0), 0.0, 0.0);
    }
    let g = (h_anti(zb) - h_anti(za)) / dz;
    let dgb = ((-zb).max(0.0) - g) / dz;
    let dga = (g - (-za).max(0.0)) / dz;
    (g, dga, dgb)
}

/// Submerged fraction of a straight segment between heights za and zb.
#[inline]
pub fn submerged_fraction(za: f64, zb: f64) -> f64 {
    if za <= 0.0 && zb <= 0.0 {
        1.0
    } else if za >= 0.0 && zb >= 0.0 {
        0.0
    } else {
        let lo = za.min(zb);
        let hi = za.max(zb);
        -lo / (hi - lo)
    }
}

impl RiserLine {
    /// Build a line on the nominal node positions `pos` (top first), unstretched lengths equal to the
    /// nominal lengths (call [`RiserLine::set_static_lengths`] afterwards for a prestressed line).
    pub fn new(props: RiserProps, pos: &[[f64; 2]]) -> Self {
        let n = pos.len() - 1;
        let l_nom: Vec<f64> = (0..n)
            .map(|j| {
                let dx = pos[j + 1][0] - pos[j][0];
                let dz = pos[j + 1][1] - pos[j][1];
                (dx * dx + dz * dz).sqrt()
            })
            .collect();
        let ea = props.ea();
        let a_s = props.area_steel();
        let a_i = props.area_inner();
        let a_o = props.area_outer();
        let mut m_s = vec![0.0; n + 1];
        let mut m_w = vec![0.0; n + 1];
        let mut m_a = vec![0.0; n + 1];
        let mut v_fk = vec![0.0; n + 1];
        let mut w_steel = vec![0.0; n + 1];
        for j in 0..n {
            let l = l_nom[j];
            let sub = l * submerged_fraction(pos[j][1], pos[j + 1][1]);
            for node in [j, j + 1] {
                m_s[node] += 0.5 * (props.density * a_s * l + props.rho * a_i * sub);
                m_w[node] += 0.5 * props.rho * a_i * sub;
                m_a[node] += 0.5 * props.ca * props.rho * a_o * sub;
                v_fk[node] += 0.5 * a_o * sub;
                w_steel[node] += 0.5 * props.density * a_s * l * props.g;
            }
        }
        let c_ax: Vec<f64> = (0..n)
            .map(|j| {
                // critical damping of a segment between two node masses m1, m2: 2·sqrt(k·m_red)
                let k = ea / l_nom[j];
                let m_red = m_s[j] * m_s[j + 1] / (m_s[j] + m_s[j + 1]);
                props.damping_ratio * 2.0 * (k * m_red).sqrt()
            })
            .collect();
        let ei = if props.bending { props.ei() } else { 0.0 };
        let mut kb = vec![0.0; n + 1];
        for (i, k) in kb.iter_mut().enumerate().take(n).skip(1) {
            // rotational spring at a node: EI over the mean of the adjacent segment lengths
            *k = ei / (0.5 * (l_nom[i - 1] + l_nom[i]));
        }
        let k_ax = l_nom.iter().map(|l| ea / l).collect();
        let inv_m = m_s.iter().zip(m_a.iter()).map(|(s, a)| [1.0 / s, 1.0 / (s + a)]).collect();
        RiserLine { props, n, l0: l_nom.clone(), l_nom, c_ax, kb, m_s, m_w, m_a, v_fk, w_steel, ea, k_ax, inv_m }
    }

    pub fn scratch(&self) -> RiserScratch {
        RiserScratch {
            t: vec![[0.0; 2]; self.n],
            len: vec![0.0; self.n],
            inv_len: vec![0.0; self.n],
            gs: vec![[0.0; 2]; self.n],
            tau: vec![[0.0, -1.0]; self.n + 1],
            tension: vec![0.0; self.n],
        }
    }

    /// Internal and hydrodynamic forces on every node for positions `pos`, velocities `vel` and the
    /// fluid kinematics at the nodes (`fluid`, None = still water). Writes `f` (overwritten) and the
    /// scratch (segment directions, tensions, node tangents). Boundary elements (UFJ/LFJ, wire,
    /// guides, LMRP) are added by the caller through [`RiserLine::add_segment_gradient`] or directly.
    pub fn forces(
        &self,
        pos: &[[f64; 2]],
        vel: &[[f64; 2]],
        fluid: Option<&[FluidPoint]>,
        sc: &mut RiserScratch,
        f: &mut [[f64; 2]],
    ) {
        let n = self.n;
        let p = &self.props;
        let rho_g_as = p.rho * p.g * p.area_steel();
        for fi in f.iter_mut() {
            *fi = [0.0, 0.0];
        }
        // segments: geometry, axial force, hydrostatics
        for j in 0..n {
            let dx = pos[j + 1][0] - pos[j][0];
            let dz = pos[j + 1][1] - pos[j][1];
            let l = (dx * dx + dz * dz).sqrt();
            let il = 1.0 / l;
            let t = [dx * il, dz * il];
            sc.t[j] = t;
            sc.len[j] = l;
            sc.inv_len[j] = il;
            let ldot = t[0] * (vel[j + 1][0] - vel[j][0]) + t[1] * (vel[j + 1][1] - vel[j][1]);
            let ten = self.k_ax[j] * (l - self.l0[j]) + self.c_ax[j] * ldot;
            sc.tension[j] = ten;
            sc.gs[j] = [ten * t[0], ten * t[1]];
            // hydrostatics: U = ρ g A_s l_nom G(z_j, z_j+1); F_z = −∂U/∂z
            let (_, dga, dgb) = depth_mean(pos[j][1], pos[j + 1][1]);
            let c = rho_g_as * self.l_nom[j];
            f[j][1] -= c * dga;
            f[j + 1][1] -= c * dgb;
        }
        // bending at interior nodes: V = kb (1 − t_{i−1}·t_i)
        for i in 1..n {
            let kb = self.kb[i];
            if kb == 0.0 {
                continue;
            }
            let a = sc.t[i - 1];
            let b = sc.t[i];
            let c = a[0] * b[0] + a[1] * b[1];
            let ka = kb * sc.inv_len[i - 1];
            let kbb = kb * sc.inv_len[i];
            // dV/ds_{i−1} = −kb (b − c a)/la ; dV/ds_i = −kb (a − c b)/lb
            sc.gs[i - 1][0] -= ka * (b[0] - c * a[0]);
            sc.gs[i - 1][1] -= ka * (b[1] - c * a[1]);
            sc.gs[i][0] -= kbb * (a[0] - c * b[0]);
            sc.gs[i][1] -= kbb * (a[1] - c * b[1]);
        }
        // node tangents
        sc.tau[0] = sc.t[0];
        sc.tau[n] = sc.t[n - 1];
        for i in 1..n {
            let sx = sc.t[i - 1][0] + sc.t[i][0];
            let sz = sc.t[i - 1][1] + sc.t[i][1];
            let il = 1.0 / (sx * sx + sz * sz).sqrt();
            sc.tau[i] = [sx * il, sz * il];
        }
        // weight
        for i in 0..=n {
            f[i][1] -= self.w_steel[i];
        }
        // hydrodynamics
        let half_rho = 0.5 * p.rho;
        let cdn = half_rho * p.cd * p.od;
        let cdt = half_rho * p.cd_axial * std::f64::consts::PI * p.od;
        for j in 0..n {
            let frac = submerged_fraction(pos[j][1], pos[j + 1][1]);
            if frac == 0.0 {
                continue;
            }
            let (uf, wf) = match fluid {
                Some(fl) => (0.5 * (fl[j].u + fl[j + 1].u), 0.5 * (fl[j].w + fl[j + 1].w)),
                None => (0.0, 0.0),
            };
            let vr = [uf - 0.5 * (vel[j][0] + vel[j + 1][0]), wf - 0.5 * (vel[j][1] + vel[j + 1][1])];
            let t = sc.t[j];
            let vt = vr[0] * t[0] + vr[1] * t[1];
            let vn = [vr[0] - vt * t[0], vr[1] - vt * t[1]];
            let vn_mag = (vn[0] * vn[0] + vn[1] * vn[1]).sqrt();
            let ls = sc.len[j] * frac;
            let fnx = cdn * ls * vn_mag * vn[0];
            let fnz = cdn * ls * vn_mag * vn[1];
            let ft = cdt * ls * vt.abs() * vt;
            let fx = fnx + ft * t[0];
            let fz = fnz + ft * t[1];
            f[j][0] += 0.5 * fx;
            f[j][1] += 0.5 * fz;
            f[j + 1][0] += 0.5 * fx;
            f[j + 1][1] += 0.5 * fz;
        }
        if let Some(fl) = fluid {
            let cfk = (1.0 + p.ca) * p.rho;
            for i in 0..=n {
                if self.v_fk[i] == 0.0 {
                    continue;
                }
                let a = [fl[i].du, fl[i].dw];
                let tau = sc.tau[i];
                let at = a[0] * tau[0] + a[1] * tau[1];
                let c = cfk * self.v_fk[i];
                f[i][0] += c * (a[0] - at * tau[0]);
                f[i][1] += c * (a[1] - at * tau[1]);
            }
        }
    }

    /// Scatter the per-segment generalised forces (axial, bending, flex joints) to the nodes:
    /// s_j = p_{j+1} − p_j, so F_j += dV/ds_j, F_{j+1} −= dV/ds_j. Call after all
    /// `add_segment_gradient` contributions.
    pub fn scatter(&self, sc: &RiserScratch, f: &mut [[f64; 2]]) {
        for j in 0..self.n {
            let g = sc.gs[j];
            f[j][0] += g[0];
            f[j][1] += g[1];
            f[j + 1][0] -= g[0];
            f[j + 1][1] -= g[1];
        }
    }

    /// Rotational spring `k·(1 + t_j·a)` between segment `j` (pointing down) and a reference
    /// direction `a` pointing *up* (platform axis or vertical): adds dV/ds_j to the scratch and
    /// returns −∂V/∂a (the generalised force on the direction, for the platform moment).
    pub fn add_flex_joint(&self, sc: &mut RiserScratch, j: usize, k: f64, a: [f64; 2]) -> [f64; 2] {
        let t = sc.t[j];
        let c = t[0] * a[0] + t[1] * a[1];
        let kl = k * sc.inv_len[j];
        sc.gs[j][0] += kl * (a[0] - c * t[0]);
        sc.gs[j][1] += kl * (a[1] - c * t[1]);
        [-k * t[0], -k * t[1]]
    }

    /// Node acceleration from the total force, with the anisotropic node mass
    /// M = (m_s + m_x)·I + m_a·(I − τ τᵀ) and an extra isotropic mass `m_x` (e.g. the LMRP).
    #[inline]
    pub fn accel(&self, i: usize, f: [f64; 2], tau: [f64; 2], m_x: f64) -> [f64; 2] {
        let (it, inn) = if m_x == 0.0 {
            (self.inv_m[i][0], self.inv_m[i][1])
        } else {
            let m_t = self.m_s[i] + m_x;
            (1.0 / m_t, 1.0 / (m_t + self.m_a[i]))
        };
        let ft = f[0] * tau[0] + f[1] * tau[1];
        let c = it - inn;
        [f[0] * inn + c * ft * tau[0], f[1] * inn + c * ft * tau[1]]
    }

    /// Kinetic energy of node i with the anisotropic mass.
    pub fn kinetic(&self, i: usize, v: [f64; 2], tau: [f64; 2], m_x: f64) -> f64 {
        let vt = v[0] * tau[0] + v[1] * tau[1];
        let v2 = v[0] * v[0] + v[1] * v[1];
        0.5 * ((self.m_s[i] + m_x) * v2 + self.m_a[i] * (v2 - vt * vt))
    }

    /// Potential energy of the line (axial springs, bending, weight, hydrostatics); flex joints
    /// and boundary springs are added by the caller. Uses the scratch of a preceding `forces` call.
    pub fn potential(&self, pos: &[[f64; 2]], sc: &RiserScratch) -> f64 {
        let rho_g_as = self.props.rho * self.props.g * self.props.area_steel();
        let mut e = 0.0;
        for j in 0..self.n {
            let d = sc.len[j] - self.l0[j];
            e += 0.5 * self.ea / self.l0[j] * d * d;
            let (g, _, _) = depth_mean(pos[j][1], pos[j + 1][1]);
            e += rho_g_as * self.l_nom[j] * g;
        }
        for i in 1..self.n {
            let a = sc.t[i - 1];
            let b = sc.t[i];
            e += self.kb[i] * (1.0 - (a[0] * b[0] + a[1] * b[1]));
        }
        for i in 0..=self.n {
            e += self.w_steel[i] * pos[i][1];
        }
        e
    }

    /// Set the unstretched lengths so that the line, straight on its present positions `pos` and at
    /// rest in still water, is in axial equilibrium with the vertical force `f_top` [N, upward]
    /// applied at the top node. Returns the effective tension of each segment (top first).
    /// Assumes a straight vertical line (the bending and joint springs are then unloaded).
    pub fn set_static_lengths(&mut self, pos: &[[f64; 2]], f_top: f64) -> Vec<f64> {
        self.set_static_lengths_loaded(pos, f_top, None)
    }

    /// [`RiserLine::set_static_lengths`] with extra vertical node loads `extra_fz` [N] (positive
    /// up; e.g. the weight of the riser's contents beyond free-flooding sea water).
    pub fn set_static_lengths_loaded(&mut self, pos: &[[f64; 2]], f_top: f64, extra_fz: Option<&[f64]>) -> Vec<f64> {
        // with l0 = l_nom on the nominal geometry the axial springs are unloaded and the straight
        // line has no bending moments, so `f` holds only weight and hydrostatics.
        let mut sc = self.scratch();
        let mut f = vec![[0.0; 2]; self.n + 1];
        let vel = vec![[0.0; 2]; self.n + 1];
        self.l0 = self.l_nom.clone();
        self.k_ax = self.l_nom.iter().map(|l| self.ea / l).collect();
        self.forces(pos, &vel, None, &mut sc, &mut f);
        // vertical equilibrium from the top (segments point down):
        // node 0: f_top + f0_z − T_0 = 0 ; node i: T_{i−1} + fi_z − T_i = 0
        let mut ten = vec![0.0; self.n];
        let mut acc = f_top;
        for j in 0..self.n {
            acc += f[j][1];
            if let Some(x) = extra_fz {
                acc += x[j];
            }
            ten[j] = acc;
            self.l0[j] = sc.len[j] / (1.0 + ten[j] / self.ea);
            self.k_ax[j] = self.ea / self.l0[j];
        }
        ten
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 16"×5/8" steel pipe as in docs/model.md §5, with optional switches for the tests.
    fn props(cd: f64, bending: bool) -> RiserProps {
        RiserProps {
            od: 0.4064,
            wall: 0.0159,
            e: 207e9,
            density: 7850.0,
            rho: 1025.0,
            g: 9.80665,
            cd,
            ca: 1.0,
            cd_axial: 0.0,
            damping_ratio: 0.0,
            bending,
        }
    }

    fn vertical(n: usize, z_top: f64, len: f64) -> Vec<[f64; 2]> {
        (0..=n).map(|i| [0.0, z_top - len * i as f64 / n as f64]).collect()
    }

    /// Velocity-Verlet integration with some nodes fixed; `fluid` constant in time.
    /// Calls `obs(t, pos)` after each step.
    #[allow(clippy::too_many_arguments)]
    fn run(
        line: &RiserLine,
        pos: &mut [[f64; 2]],
        vel: &mut [[f64; 2]],
        fixed: &[bool],
        fluid: Option<&[FluidPoint]>,
        dt: f64,
        steps: usize,
        obs: impl FnMut(f64, &[[f64; 2]]),
    ) {
        run_top(line, pos, vel, fixed, None, fluid, dt, steps, obs)
    }

    /// As `run`; with `top_force = Some(F)` node 0 is guided laterally (x fixed) and pulled up by
    /// the constant force F (a constant-tension top).
    #[allow(clippy::too_many_arguments)]
    fn run_top(
        line: &RiserLine,
        pos: &mut [[f64; 2]],
        vel: &mut [[f64; 2]],
        fixed: &[bool],
        top_force: Option<f64>,
        fluid: Option<&[FluidPoint]>,
        dt: f64,
        steps: usize,
        mut obs: impl FnMut(f64, &[[f64; 2]]),
    ) {
        let n = line.n;
        let mut sc = line.scratch();
        let mut f = vec![[0.0; 2]; n + 1];
        let mut acc = vec![[0.0; 2]; n + 1];
        let eval = |pos: &[[f64; 2]], vel: &[[f64; 2]], sc: &mut RiserScratch, f: &mut [[f64; 2]], acc: &mut [[f64; 2]]| {
            line.forces(pos, vel, fluid, sc, f);
            line.scatter(sc, f);
            for i in 0..=n {
                acc[i] = if fixed[i] { [0.0; 2] } else { line.accel(i, f[i], sc.tau[i], 0.0) };
            }
            if let Some(ft) = top_force {
                acc[0] = [0.0, (f[0][1] + ft) / line.m_s[0]];
            }
        };
        eval(pos, vel, &mut sc, &mut f, &mut acc);
        let mut vpred = vel.to_vec();
        for k in 0..steps {
            for i in 0..=n {
                for d in 0..2 {
                    vel[i][d] += 0.5 * dt * acc[i][d];
                    pos[i][d] += dt * vel[i][d];
                    vpred[i][d] = vel[i][d] + 0.5 * dt * acc[i][d];
                }
            }
            eval(pos, &vpred, &mut sc, &mut f, &mut acc);
            for i in 0..=n {
                for d in 0..2 {
                    vel[i][d] += 0.5 * dt * acc[i][d];
                }
            }
            obs((k + 1) as f64 * dt, pos);
        }
    }

    /// Mean period from the upward zero crossings of a sampled signal (linear interpolation).
    fn period_from_crossings(t: &[f64], y: &[f64]) -> f64 {
        let mut cross = Vec::new();
        for k in 1..y.len() {
            if y[k - 1] < 0.0 && y[k] >= 0.0 {
                let s = -y[k - 1] / (y[k] - y[k - 1]);
                cross.push(t[k - 1] + s * (t[k] - t[k - 1]));
            }
        }
        assert!(cross.len() >= 3, "too few zero crossings: {}", cross.len());
        (cross[cross.len() - 1] - cross[0]) / (cross.len() - 1) as f64
    }

    /// Axial modes of a line fixed at the top and free at the bottom, in air without gravity:
    /// u_tt = c² u_ss, u(0)=0, u_s(L)=0 → f_n = (2n−1)·c/(4L), c = sqrt(EA/m), m = steel mass per
    /// metre. Started from the continuous mode shape sin((2n−1)πs/(2L)), the free bottom node
    /// oscillates at f_n. The lumped chain (N segments, half mass at the free end) has
    /// ω_d = (2c N/L)·sin((2n−1)π/(4N)), relative error ≈ ((2n−1)π/(4N))²/6 = 1.1e-4 (n=1) and
    /// 1.0e-3 (n=2) for N = 30; the crossing measurement adds ~dt/T·(1/cycles) ≈ 1e-4. Tolerance
    /// 2e-3 (n=1) and 3e-3 (n=2).
    #[test]
    fn axial_modes_fixed_free() {
        let mut p = props(0.0, false);
        p.g = 0.0;
        p.rho = 0.0; // in air: no internal water, no added mass
        let n = 30;
        let len = 90.0;
        for (mode, tol) in [(1usize, 2e-3), (2usize, 3e-3)] {
            let mut pos = vertical(n, 0.0, len);
            let line = RiserLine::new(p.clone(), &pos);
            let m = p.density * p.area_steel();
            let c = (line.ea / m).sqrt();
            let f_exact = (2 * mode - 1) as f64 * c / (4.0 * len);
            let amp = 1e-3;
            for (i, pi) in pos.iter_mut().enumerate() {
                let s = len * i as f64 / n as f64;
                pi[1] -= amp * ((2 * mode - 1) as f64 * std::f64::consts::PI * s / (2.0 * len)).sin();
            }
            let mut vel = vec![[0.0; 2]; n + 1];
            let mut fixed = vec![false; n + 1];
            fixed[0] = true;
            let dt = 2e-5;
            let steps = (10.0 / f_exact / dt) as usize;
            let (mut ts, mut ys) = (Vec::new(), Vec::new());
            run(&line, &mut pos, &mut vel, &fixed, None, dt, steps, |t, p| {
                ts.push(t);
                ys.push(p[n][1] + len);
            });
            let f_meas = 1.0 / period_from_crossings(&ts, &ys);
            let err = (f_meas - f_exact).abs() / f_exact;
            eprintln!("axial mode {mode}: exact {f_exact:.4} Hz, measured {f_meas:.4} Hz, rel err {err:.2e}");
            assert!(err < tol, "mode {mode}: rel err {err}");
        }
    }

    /// Bessel J0 and Y0 (Abramowitz & Stegun 9.4.1–9.4.6, |error| < 1e-7).
    fn j0(x: f64) -> f64 {
        if x.abs() <= 3.0 {
            let y = (x / 3.0).powi(2);
            1.0 + y * (-2.2499997 + y * (1.2656208 + y * (-0.3163866 + y * (0.0444479 + y * (-0.0039444 + y * 0.00021)))))
        } else {
            let (f0, th0) = f0_theta0(x);
            f0 * th0.cos() / x.sqrt()
        }
    }
    fn y0(x: f64) -> f64 {
        if x <= 3.0 {
            let y = (x / 3.0).powi(2);
            2.0 / std::f64::consts::PI * (x / 2.0).ln() * j0(x)
                + 0.36746691
                + y * (0.60559366 + y * (-0.74350384 + y * (0.25300117 + y * (-0.04261214 + y * (0.00427916 - y * 0.00024846)))))
        } else {
            let (f0, th0) = f0_theta0(x);
            f0 * th0.sin() / x.sqrt()
        }
    }
    fn f0_theta0(x: f64) -> (f64, f64) {
        let y = 3.0 / x;
        let f0 = 0.79788456
            + y * (-0.00000077 + y * (-0.00552740 + y * (-0.00009512 + y * (0.00137237 + y * (-0.00072805 + y * 0.00014476)))));
        let th0 = x - std::f64::consts::FRAC_PI_4
            + y * (-0.04166397 + y * (-0.00003954 + y * (0.00262573 + y * (-0.00054125 + y * (-0.00029333 + y * 0.00013558)))));
        (f0, th0)
    }
    /// Smallest root of g on (a, b] by scanning and bisection.
    fn first_root(g: impl Fn(f64) -> f64, a: f64, b: f64) -> f64 {
        let steps = 20000;
        let mut x0 = a;
        let mut g0 = g(a);
        for k in 1..=steps {
            let x1 = a + (b - a) * k as f64 / steps as f64;
            let g1 = g(x1);
            if g0 * g1 <= 0.0 {
                let (mut lo, mut hi) = (x0, x1);
                for _ in 0..100 {
                    let mid = 0.5 * (lo + hi);
                    if g(lo) * g(mid) <= 0.0 {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                return 0.5 * (lo + hi);
            }
            x0 = x1;
            g0 = g1;
        }
        panic!("no root");
    }

    /// Lateral frequency of a submerged string (EI = 0) of submerged weight w per metre and lateral
    /// mass m (steel + internal water + added) per metre, with the effective tension growing
    /// linearly upwards T(σ) = w·σ, σ = s_from_bottom + T_b/w. m·y_tt = (T y_σ)_σ gives
    /// y = A·J0(ζ) + B·Y0(ζ), ζ = 2ω·sqrt(m σ/w).
    /// (a) pinned–pinned with bottom tension T_b: J0(ζb)Y0(ζt) − J0(ζt)Y0(ζb) = 0;
    /// (b) hanging chain (T_b = 0, free bottom): J0(ζt) = 0 → ω1 = (2.404826/2)·sqrt(w/(m L)).
    /// The lumped string with N = 40 segments has a relative frequency error ~ (π/N)²/24 ≈ 2.6e-4
    /// for mode 1; zero-crossing measurement ~1e-4; axial–lateral coupling is second order in
    /// the 1e-3 amplitude. Tolerance 2e-3. (The free end of the chain carries half a segment: the
    /// O(1/N) end correction of the hanging chain is ~ 1/(8N) ≈ 3e-3; tolerance 1e-2 there.)
    #[test]
    fn lateral_modes_linear_tension_bessel_and_hanging_chain() {
        let p = props(0.0, false);
        let n = 40;
        let len = 90.0;
        let z_top = -1.0; // fully submerged
        let w = (p.density - p.rho) * p.area_steel() * p.g;
        let m_lat = p.density * p.area_steel() + p.rho * p.area_inner() + p.ca * p.rho * p.area_outer();
        for (t_b, tol) in [(1.0e5, 2e-3), (0.0, 1e-2)] {
            let mut pos = vertical(n, z_top, len);
            let mut line = RiserLine::new(p.clone(), &pos);
            // top force = total submerged weight + T_b (vertical equilibrium of the line)
            let w_tot: f64 = line.w_steel.iter().sum::<f64>() - p.rho * p.g * p.area_steel() * len;
            let ten = line.set_static_lengths(&pos, w_tot + t_b);
            // bottom node equilibrium: the bottom segment carries T_b + half a segment's weight
            assert!((ten[n - 1] - (t_b + 0.5 * w * len / n as f64)).abs() < 1e-6 * w_tot);
            // exact frequency
            let sb = t_b / w;
            let st = sb + len;
            let omega = if t_b > 0.0 {
                let g = |om: f64| {
                    let zb = 2.0 * om * (m_lat * sb / w).sqrt();
                    let zt = 2.0 * om * (m_lat * st / w).sqrt();
                    j0(zb) * y0(zt) - j0(zt) * y0(zb)
                };
                first_root(g, 0.05, 20.0)
            } else {
                2.404825557695773 / 2.0 * (w / (m_lat * len)).sqrt()
            };
            // initial shape: the exact mode, small amplitude
            let shape = |s_from_bottom: f64| {
                let zeta = |sig: f64| 2.0 * omega * (m_lat * sig / w).sqrt();
                if t_b > 0.0 {
                    let zb = zeta(sb);
                    j0(zeta(sb + s_from_bottom)) * y0(zb) - y0(zeta(sb + s_from_bottom)) * j0(zb)
                } else {
                    j0(zeta(s_from_bottom))
                }
            };
            let norm = (0..=n).map(|i| shape(len * (n - i) as f64 / n as f64).abs()).fold(0.0, f64::max);
            for (i, pi) in pos.iter_mut().enumerate() {
                pi[0] = 1e-3 * shape(len * (n - i) as f64 / n as f64) / norm;
            }
            let mut vel = vec![[0.0; 2]; n + 1];
            let mut fixed = vec![false; n + 1];
            fixed[0] = true;
            fixed[n] = t_b > 0.0;
            let probe = if t_b > 0.0 { n / 2 } else { n };
            let dt = 2e-4;
            let period = 2.0 * std::f64::consts::PI / omega;
            let steps = (6.0 * period / dt) as usize;
            let (mut ts, mut ys) = (Vec::new(), Vec::new());
            run(&line, &mut pos, &mut vel, &fixed, None, dt, steps, |t, p| {
                ts.push(t);
                ys.push(p[probe][0]);
            });
            // start the crossing search after the first quarter period (signal starts at a crest)
            let meas = 2.0 * std::f64::consts::PI / period_from_crossings(&ts, &ys);
            let err = (meas - omega).abs() / omega;
            eprintln!("lateral T_b={t_b}: exact ω {omega:.5} rad/s, measured {meas:.5}, rel err {err:.2e}");
            assert!(err < tol, "T_b={t_b}: rel err {err}");
        }
    }

    /// Tensioned pinned–pinned beam (uniform tension T, no gravity, in air):
    /// ω_n² = [T (nπ/L)² + EI (nπ/L)⁴]/m. The rotational springs EI/l at the nodes reproduce the
    /// fourth difference; lumped error ≈ (nπ/N)²/12·(relative) ≈ 5e-4 for n = 1, N = 40.
    /// Tolerance 3e-3.
    #[test]
    fn lateral_mode_tensioned_beam() {
        let mut p = props(0.0, true);
        p.g = 0.0;
        p.rho = 0.0;
        let n = 40;
        let len = 90.0;
        let t0 = 2.0e5;
        let mut pos = vertical(n, 0.0, len);
        let mut line = RiserLine::new(p.clone(), &pos);
        line.set_static_lengths(&pos, t0);
        let m = p.density * p.area_steel();
        let kw = std::f64::consts::PI / len;
        let omega = ((t0 * kw * kw + p.ei() * kw.powi(4)) / m).sqrt();
        for (i, pi) in pos.iter_mut().enumerate() {
            pi[0] = 1e-3 * (kw * len * i as f64 / n as f64).sin();
        }
        let mut vel = vec![[0.0; 2]; n + 1];
        let mut fixed = vec![false; n + 1];
        fixed[0] = true;
        fixed[n] = true;
        let dt = 1e-4;
        let period = 2.0 * std::f64::consts::PI / omega;
        let (mut ts, mut ys) = (Vec::new(), Vec::new());
        run(&line, &mut pos, &mut vel, &fixed, None, dt, (6.0 * period / dt) as usize, |t, p| {
            ts.push(t);
            ys.push(p[n / 2][0]);
        });
        let meas = 2.0 * std::f64::consts::PI / period_from_crossings(&ts, &ys);
        let err = (meas - omega).abs() / omega;
        eprintln!("tensioned beam: exact ω {omega:.5}, measured {meas:.5}, rel err {err:.2e}");
        assert!(err < 3e-3);
    }

    /// Static deflection of a tensioned pinned–pinned string (EI = 0, g = 0, uniform tension T held
    /// by a constant top force, the top guided laterally, as a tensioner does) in a current: T y'' = −q(s), q = ½ρ C_d D U(s)².
    /// (a) uniform U: y(s) = q s (L − s)/(2T), midspan q L²/(8T);
    /// (b) U linear from 0 at the bottom (s = 0) to U0 at the top: q = q0 (s/L)²,
    ///     y = q0 (L³ s − s⁴)/(12 T L²), midspan 7 q0 L²/(192 T).
    /// The lumped string is exact at the nodes for a quadratic y and O(h²) ≈ 1e-4 for (b); the
    /// normal-velocity reduction cos²φ with slope φ ≈ 4·y_max/L ≈ 0.02 gives ≤ 4e-4. Solved by
    /// dynamic relaxation (the drag damps the motion). Tolerance 3e-3.
    #[test]
    fn static_current_deflection_string() {
        let mut p = props(1.2, false);
        p.g = 0.0;
        p.damping_ratio = 0.2;
        let n = 30;
        let len = 90.0;
        let t0 = 2.0e5;
        let u0 = 0.5;
        for linear in [false, true] {
            let mut pos = vertical(n, -1.0, len);
            let mut line = RiserLine::new(p.clone(), &pos);
            line.set_static_lengths(&pos, t0);
            let fluid: Vec<FluidPoint> = (0..=n)
                .map(|i| {
                    let s = len * (n - i) as f64 / n as f64; // from the bottom
                    let u = if linear { u0 * s / len } else { u0 };
                    FluidPoint { u, ..Default::default() }
                })
                .collect();
            let mut vel = vec![[0.0; 2]; n + 1];
            let mut fixed = vec![false; n + 1];
            fixed[n] = true;
            run_top(&line, &mut pos, &mut vel, &fixed, Some(t0), Some(&fluid), 2e-4, 200_000, |_, _| {});
            let q0 = 0.5 * p.rho * p.cd * p.od * u0 * u0;
            let mut max_err: f64 = 0.0;
            let mut ymax: f64 = 0.0;
            for (i, pi) in pos.iter().enumerate() {
                let s = len * (n - i) as f64 / n as f64;
                let y = if linear {
                    q0 * (len.powi(3) * s - s.powi(4)) / (12.0 * t0 * len * len)
                } else {
                    q0 * s * (len - s) / (2.0 * t0)
                };
                ymax = ymax.max(y);
                max_err = max_err.max((pi[0] - y).abs());
            }
            let rel = max_err / ymax;
            eprintln!("current deflection (linear={linear}): max deflection {ymax:.4} m, rel err {rel:.2e}");
            assert!(rel < 3e-3);
        }
    }

    /// Energy of a freely vibrating submerged riser with gravity, buoyancy (a segment piercing the
    /// MWL), bending and no damping/drag: the forces are gradients of `potential`, so velocity
    /// Verlet keeps the energy within O((ω dt)²) of its initial value (bounded oscillation). The
    /// added mass rotating with the line is not Hamiltonian, a second-order effect in the ~1e-3
    /// rotations. Tolerance: 1 % of the initial perturbation energy.
    #[test]
    fn energy_conserved_without_damping() {
        let p = props(0.0, true);
        let n = 30;
        let len = 90.0;
        let mut pos = vertical(n, 5.0, len);
        let mut line = RiserLine::new(p.clone(), &pos);
        let w_tot: f64 = line.w_steel.iter().sum::<f64>() - p.rho * p.g * p.area_steel() * 85.0;
        line.set_static_lengths(&pos, w_tot + 1e5);
        let mut sc = line.scratch();
        let mut f = vec![[0.0; 2]; n + 1];
        let zero = vec![[0.0; 2]; n + 1];
        line.forces(&pos, &zero, None, &mut sc, &mut f);
        let e_static = line.potential(&pos, &sc);
        for (i, pi) in pos.iter_mut().enumerate() {
            let s = len * i as f64 / n as f64;
            pi[0] += 0.05 * (std::f64::consts::PI * s / len).sin();
            pi[1] += 0.002 * (std::f64::consts::PI * s / len).sin();
        }
        let mut vel = vec![[0.0; 2]; n + 1];
        let mut fixed = vec![false; n + 1];
        fixed[0] = true;
        fixed[n] = true;
        line.forces(&pos, &zero, None, &mut sc, &mut f);
        let e0 = line.potential(&pos, &sc);
        let de0 = e0 - e_static;
        let mut max_dev: f64 = 0.0;
        let mut sc2 = line.scratch();
        let mut f2 = vec![[0.0; 2]; n + 1];
        let linec = line.clone();
        let mut velc = vel.clone();
        let mut posc = pos.clone();
        // integrate in chunks, measuring energy after each
        for _ in 0..50 {
            run(&linec, &mut posc, &mut velc, &fixed, None, 1e-4, 1000, |_, _| {});
            linec.forces(&posc, &velc, None, &mut sc2, &mut f2);
            let mut e = linec.potential(&posc, &sc2);
            for i in 0..=n {
                e += linec.kinetic(i, velc[i], sc2.tau[i], 0.0);
            }
            max_dev = max_dev.max((e - e0).abs());
        }
        let _ = (&mut vel, &mut pos);
        eprintln!("riser energy: perturbation {de0:.3e} J, max deviation {max_dev:.3e} J ({:.2e})", max_dev / de0);
        assert!(max_dev < 0.01 * de0);
    }

    #[test]
    fn depth_mean_gradient_matches_finite_difference() {
        for (za, zb) in [(2.0, -1.0), (-1.0, 2.0), (-3.0, -6.0), (0.5, -0.2)] {
            let (_, ga, gb) = depth_mean(za, zb);
            let h = 1e-6;
            let fa = (depth_mean(za + h, zb).0 - depth_mean(za - h, zb).0) / (2.0 * h);
            let fb = (depth_mean(za, zb + h).0 - depth_mean(za, zb - h).0) / (2.0 * h);
            assert!((ga - fa).abs() < 1e-6 && (gb - fb).abs() < 1e-6, "{za} {zb}");
        }
    }
}
