//! A stand-in tensioner for the tests and examples of fmu-riser, included by path (not part of
//! the library, not the DAT model): a piston of mass `m` on a
//! linear gas spring, F_cyl(y) = F0 + k·(y − y0) pulling the rod in, viscous friction c, and a
//! rigid cap-end stop at y = 0 (position clamp). Stepped explicitly with the wire tension of the
//! riser side (Gauss–Seidel, riser first, as in the paper); its velocity is the payout rate.

use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SpringTensioner {
    pub m: f64,
    pub k: f64,
    pub c: f64,
    pub f0: f64,
    pub y0: f64,
    pub y: f64,
    pub v: f64,
    pub hits: u32,
}

impl SpringTensioner {
    /// Reference-like values: 1.5 t piston, 11 kN/m gas stiffness, 10 kN·s/m friction.
    pub fn new(f0: f64, y0: f64) -> Self {
        SpringTensioner { m: 1500.0, k: 11e3, c: 1e4, f0, y0, y: y0, v: 0.0, hits: 0 }
    }

    /// Advance by h with the rod force `tension` (semi-implicit Euler, exact enough for a stand-in).
    pub fn step(&mut self, tension: f64, h: f64) {
        let f_cyl = self.f0 + self.k * (self.y - self.y0);
        let a = (tension - f_cyl - self.c * self.v) / self.m;
        self.v += h * a;
        self.y += h * self.v;
        if self.y < 0.0 {
            self.y = 0.0;
            if self.v < 0.0 {
                self.v = 0.0;
                self.hits += 1;
            }
        }
    }

    pub fn payout(&self) -> f64 {
        self.y - self.y0
    }
}
