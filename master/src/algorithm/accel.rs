//! Convergence acceleration for the fixed point x = H(x) of one iterated coupling step.
//! Both work on scaled variables (each divided by its nominal magnitude).

/// Aitken's dynamic relaxation (Irons–Tuck): x_k+1 = x_k + ω_k·r_k with r_k = H(x_k) − x_k and
/// ω_k = −ω_k−1 · r_k−1ᵀ(r_k − r_k−1) / ‖r_k − r_k−1‖².
#[derive(Clone, Debug)]
pub struct Aitken {
    omega0: f64,
    omega: f64,
    prev_r: Option<Vec<f64>>,
}

impl Aitken {
    pub fn new(omega0: f64) -> Self {
        Aitken { omega0, omega: omega0, prev_r: None }
    }

    /// Next iterate from the current one `x` and its image `hx`.
    pub fn next(&mut self, x: &[f64], hx: &[f64]) -> Vec<f64> {
        let r: Vec<f64> = hx.iter().zip(x).map(|(a, b)| a - b).collect();
        self.omega = match &self.prev_r {
            None => self.omega0,
            Some(pr) => {
                let dr: Vec<f64> = r.iter().zip(pr).map(|(a, b)| a - b).collect();
                let den: f64 = dr.iter().map(|d| d * d).sum();
                let num: f64 = pr.iter().zip(&dr).map(|(a, b)| a * b).sum();
                if den > 0.0 && den.is_finite() {
                    -self.omega * num / den
                } else {
                    self.omega
                }
            }
        };
        let out = x.iter().zip(&r).map(|(xi, ri)| xi + self.omega * ri).collect();
        self.prev_r = Some(r);
        out
    }
}

/// IQN-ILS (Degroote, Bathe, Vierendeels 2009): from the differences of residuals V and of
/// images W collected in this step, solve min‖V·α + r_k‖ (QR by modified Gram–Schmidt,
/// dropping nearly dependent columns) and set x_k+1 = H(x_k) + W·α. The first iteration is a
/// plain fixed-point step.
#[derive(Clone, Debug, Default)]
pub struct IqnIls {
    prev_r: Option<Vec<f64>>,
    prev_hx: Option<Vec<f64>>,
    v: Vec<Vec<f64>>,
    w: Vec<Vec<f64>>,
}

impl IqnIls {
    pub fn new() -> Self {
        Self::default()
    }

    /// Next iterate from the current one `x` and its image `hx`.
    pub fn next(&mut self, x: &[f64], hx: &[f64]) -> Vec<f64> {
        let n = x.len();
        let r: Vec<f64> = hx.iter().zip(x).map(|(a, b)| a - b).collect();
        if let (Some(pr), Some(ph)) = (&self.prev_r, &self.prev_hx) {
            self.v.insert(0, r.iter().zip(pr).map(|(a, b)| a - b).collect());
            self.w.insert(0, hx.iter().zip(ph).map(|(a, b)| a - b).collect());
            self.v.truncate(n);
            self.w.truncate(n);
        }
        self.prev_r = Some(r.clone());
        self.prev_hx = Some(hx.to_vec());
        if self.v.is_empty() {
            return hx.to_vec();
        }
        // modified Gram–Schmidt on the columns of V
        let mut q: Vec<Vec<f64>> = Vec::new();
        let mut rr: Vec<Vec<f64>> = Vec::new(); // upper-triangular, column-wise: rr[j][i] for i ≤ j
        let mut kept: Vec<usize> = Vec::new();
        for (j, col) in self.v.iter().enumerate() {
            let norm0 = col.iter().map(|c| c * c).sum::<f64>().sqrt();
            let mut u = col.clone();
            let mut coef = Vec::with_capacity(q.len() + 1);
            for qi in &q {
                let d: f64 = qi.iter().zip(&u).map(|(a, b)| a * b).sum();
                for (uu, qq) in u.iter_mut().zip(qi) {
                    *uu -= d * qq;
                }
                coef.push(d);
            }
            let norm = u.iter().map(|c| c * c).sum::<f64>().sqrt();
            if !(norm > 1e-10 * norm0) || norm == 0.0 {
                continue; // nearly dependent: drop
            }
            for uu in u.iter_mut() {
                *uu /= norm;
            }
            coef.push(norm);
            q.push(u);
            rr.push(coef);
            kept.push(j);
        }
        if q.is_empty() {
            return hx.to_vec();
        }
        // α = R⁻¹ Qᵀ (−r)
        let m = q.len();
        let b: Vec<f64> = q.iter().map(|qi| -qi.iter().zip(&r).map(|(a, c)| a * c).sum::<f64>()).collect();
        let mut alpha = vec![0.0; m];
        for i in (0..m).rev() {
            let mut s = b[i];
            for j in i + 1..m {
                s -= rr[j][i] * alpha[j];
            }
            alpha[i] = s / rr[i][i];
        }
        let mut out = hx.to_vec();
        for (a, &j) in alpha.iter().zip(&kept) {
            for (o, wv) in out.iter_mut().zip(&self.w[j]) {
                *o += a * wv;
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// On a linear fixed point H(x) = A·x + b, IQN-ILS reaches the solution after n + 1
    /// iterations in exact arithmetic (the secant model becomes exact); Aitken converges on a
    /// scalar linear map in one correction (ω becomes 1/(1 − a)). Checked to round-off.
    #[test]
    fn accelerators_solve_linear_fixed_points() {
        let a = [[0.9, 0.3], [-0.4, 0.8]]; // spectral radius > 0.9: plain iteration is slow
        let b = [1.0, 2.0];
        let h = |x: &[f64]| vec![a[0][0] * x[0] + a[0][1] * x[1] + b[0], a[1][0] * x[0] + a[1][1] * x[1] + b[1]];
        // exact: (I − A) x = b
        let det = (1.0 - a[0][0]) * (1.0 - a[1][1]) - a[0][1] * a[1][0];
        let xs = [
            ((1.0 - a[1][1]) * b[0] + a[0][1] * b[1]) / det,
            (a[1][0] * b[0] + (1.0 - a[0][0]) * b[1]) / det,
        ];
        let mut iqn = IqnIls::new();
        let mut x = vec![0.0, 0.0];
        for _ in 0..4 {
            let hx = h(&x);
            x = iqn.next(&x, &hx);
        }
        assert!((x[0] - xs[0]).abs() < 1e-9 && (x[1] - xs[1]).abs() < 1e-9, "{x:?} vs {xs:?}");

        let mut ait = Aitken::new(1.0);
        let g = |x: f64| 0.95 * x + 1.0; // fixed point 20
        let mut x = vec![0.0];
        for _ in 0..3 {
            let hx = vec![g(x[0])];
            x = ait.next(&x, &hx);
        }
        assert!((x[0] - 20.0).abs() < 1e-9, "{x:?}");
    }
}
