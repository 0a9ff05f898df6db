//! Winch wire and end-stop elements between the drill-floor attachment and the tension ring.
//!
//! * Wire (OrcaFlex winch): a straight, tension-only axial spring–damper with unstretched length
//!   L_w = L_w0 + payout. Tension T = EA_w·(d − L_w)/L_w + c_w·(ḋ − L̇_w) while taut (d > L_w),
//!   clamped at ≥ 0 (a wire never pushes), 0 when slack.
//! * End stop (the paper's end-stop element): when the attachment–ring distance d is below the
//!   closed cylinder length, a one-sided compressive contact k_s·δ + d_s·δ̇ with δ = closed − d,
//!   clamped at ≥ 0 (never pulls, Modelica ElastoGap style).

use serde::{Deserialize, Serialize};

/// Tension of the wire [N] for distance `d`, its rate `d_dot`, unstretched length `l_w` and its
/// rate `l_w_dot` (= the payout rate).
#[inline]
pub fn wire_tension(ea: f64, damping: f64, d: f64, d_dot: f64, l_w: f64, l_w_dot: f64) -> f64 {
    if d <= l_w {
        return 0.0;
    }
    (ea * (d - l_w) / l_w + damping * (d_dot - l_w_dot)).max(0.0)
}

/// Elastic energy stored in the wire [J] (½·(EA/L_w)·(d − L_w)² while taut).
#[inline]
pub fn wire_energy(ea: f64, d: f64, l_w: f64) -> f64 {
    if d <= l_w {
        0.0
    } else {
        0.5 * ea / l_w * (d - l_w) * (d - l_w)
    }
}

/// Compressive end-stop force [N] (≥ 0; pushes the ring away from the attachment).
#[inline]
pub fn endstop_force(k: f64, c: f64, closed: f64, d: f64, d_dot: f64) -> f64 {
    let delta = closed - d;
    if delta <= 0.0 {
        return 0.0;
    }
    (k * delta - c * d_dot).max(0.0)
}

/// Elastic energy of the end-stop spring [J].
#[inline]
pub fn endstop_energy(k: f64, closed: f64, d: f64) -> f64 {
    let delta = closed - d;
    if delta <= 0.0 {
        0.0
    } else {
        0.5 * k * delta * delta
    }
}

/// Unstretched wire length that carries tension `t0` at distance `d0`:
/// t0 = EA·(d0 − L)/L → L = d0·EA/(EA + t0).
pub fn unstretched_length(ea: f64, d0: f64, t0: f64) -> f64 {
    d0 * ea / (ea + t0)
}

/// Counter of contact episodes (a rising edge of "in contact" counts one).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct ContactCounter {
    pub count: i32,
    pub in_contact: bool,
}

impl ContactCounter {
    pub fn update(&mut self, touching: bool) {
        if touching && !self.in_contact {
            self.count = self.count.saturating_add(1);
        }
        self.in_contact = touching;
    }

    /// Like [`update`](Self::update), but an episode ends only once the parts have separated by
    /// more than `release` (the gap, positive when open): a ring resting on the stop and flickering
    /// in and out of contact by micrometres is one contact, not hundreds.
    pub fn update_with_release(&mut self, touching: bool, gap: f64, release: f64) {
        if touching {
            if !self.in_contact {
                self.count = self.count.saturating_add(1);
            }
            self.in_contact = true;
        } else if gap > release {
            self.in_contact = false;
        }
    }
}

/// Separation that ends an end-stop contact episode [m] (1 mm: far above the micro-bounces of a
/// resting ring, far below the decimetre rebounds of a real hit).
pub const CONTACT_RELEASE_GAP: f64 = 1e-3;

#[cfg(test)]
mod tests {
    use super::*;

    /// The wire built with `unstretched_length` carries exactly t0 at d0 (Hooke's law inverted);
    /// rounding only: tolerance 1e-9 relative.
    #[test]
    fn static_stretch_carries_tension() {
        let (ea, d0, t0) = (1e8, 5.5, 374e3);
        let l = unstretched_length(ea, d0, t0);
        let t = wire_tension(ea, 0.0, d0, 0.0, l, 0.0);
        assert!((t - t0).abs() < 1e-9 * t0);
        // the stiffness EA/L: a 1 mm stretch adds EA/L·1e-3
        let t1 = wire_tension(ea, 0.0, d0 + 1e-3, 0.0, l, 0.0);
        assert!(((t1 - t) - ea / l * 1e-3).abs() < 1e-6 * ea / l * 1e-3);
    }

    /// Tension-only: slack (d < L_w) gives 0, and a large closing rate cannot make it push.
    #[test]
    fn wire_never_pushes() {
        assert_eq!(wire_tension(1e8, 1e4, 5.0, 0.0, 5.1, 0.0), 0.0);
        assert_eq!(wire_tension(1e8, 1e6, 5.2, -100.0, 5.1, 0.0), 0.0);
        assert!(wire_tension(1e8, 1e4, 5.2, 0.0, 5.1, 0.0) > 0.0);
    }

    /// End stop: zero outside contact, k·δ when penetrating at rest, never pulls when separating
    /// fast, and energy ½kδ² consistent with the force (−dE/dd = k·δ, checked by a difference).
    #[test]
    fn endstop_one_sided() {
        let (k, c, closed) = (1e9, 1e6, 4.0);
        assert_eq!(endstop_force(k, c, closed, 4.1, -1.0), 0.0);
        let f = endstop_force(k, c, closed, 3.999, 0.0);
        assert!((f - k * 1e-3).abs() < 1e-6 * f);
        assert_eq!(endstop_force(k, c, closed, 3.999, 10.0), 0.0);
        let h = 1e-7;
        let de = (endstop_energy(k, closed, 3.999 - h) - endstop_energy(k, closed, 3.999 + h)) / (2.0 * h);
        assert!((de - f).abs() < 1e-4 * f);
    }

    #[test]
    fn contact_counter_counts_episodes() {
        let mut c = ContactCounter::default();
        for touching in [false, true, true, false, true, false, false, true] {
            c.update(touching);
        }
        assert_eq!(c.count, 3);
    }

    /// With a release gap, flickering contact while resting counts once; a real rebound counts again.
    #[test]
    fn resting_flicker_is_one_contact() {
        let mut c = ContactCounter::default();
        for (touching, gap) in [(true, -1e-4), (false, 1e-6), (true, -1e-5), (false, 5e-4), (true, 0.0), (false, 0.05), (true, -1e-4)] {
            c.update_with_release(touching, gap, CONTACT_RELEASE_GAP);
        }
        assert_eq!(c.count, 2);
    }
}
