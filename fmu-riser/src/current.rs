//! Steady current profile (docs/model.md §3 "Current"): piecewise linear in z, constant beyond the
//! first and last points. Conventions: z up, z = 0 at MWL; u along +x.

// `!(x > 0.0)` is used on purpose throughout: it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use serde::{Deserialize, Serialize};

/// Invalid current profile.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum CurrentError {
    /// The text names the offending point and what is wrong with it.
    #[error("invalid current profile: {0}")]
    InvalidProfile(String),
}

/// Current profile: points (z [m], u [m/s]) sorted by ascending z, linear in between, constant
/// beyond the ends; no points means no current.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Current {
    /// (z, u) pairs sorted by ascending z.
    pub points: Vec<(f64, f64)>,
}

impl Current {
    /// No current.
    pub fn none() -> Self {
        Current { points: Vec::new() }
    }

    /// `surface_speed` at z = 0 falling linearly to 0 at the seabed z = −depth (the paper's case).
    pub fn linear(surface_speed: f64, depth: f64) -> Self {
        Current {
            points: vec![(-depth, 0.0), (0.0, surface_speed)],
        }
    }

    /// Builds a profile from points in any order: sorts them by z and checks that every value is
    /// finite and that no two points share a z.
    pub fn from_points(mut points: Vec<(f64, f64)>) -> Result<Self, CurrentError> {
        if let Some((i, p)) = points
            .iter()
            .enumerate()
            .find(|(_, p)| !(p.0.is_finite() && p.1.is_finite()))
        {
            return Err(CurrentError::InvalidProfile(format!("point {i} = {p:?} is not finite")));
        }
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        let c = Current { points };
        c.validate()?;
        Ok(c)
    }

    /// Checks that the points are finite and strictly increasing in z.
    pub fn validate(&self) -> Result<(), CurrentError> {
        for (i, p) in self.points.iter().enumerate() {
            if !(p.0.is_finite() && p.1.is_finite()) {
                return Err(CurrentError::InvalidProfile(format!("point {i} = {p:?} is not finite")));
            }
            if i > 0 && !(p.0 > self.points[i - 1].0) {
                return Err(CurrentError::InvalidProfile(format!(
                    "point {i} at z = {} m is not above point {} at z = {} m (sort by ascending z, no repeats)",
                    p.0,
                    i - 1,
                    self.points[i - 1].0
                )));
            }
        }
        Ok(())
    }

    /// True when the speed is zero everywhere.
    pub fn is_none(&self) -> bool {
        self.points.iter().all(|p| p.1 == 0.0)
    }

    /// Current speed u(z) [m/s].
    pub fn velocity(&self, z: f64) -> f64 {
        let pts = &self.points;
        match pts.len() {
            0 => return 0.0,
            1 => return pts[0].1,
            _ => {}
        }
        let first = pts[0];
        let last = pts[pts.len() - 1];
        if !(z > first.0) {
            // also NaN z → the bottom value rather than NaN propagation through the search
            return if z.is_nan() { f64::NAN } else { first.1 };
        }
        if z >= last.0 {
            return last.1;
        }
        // first index with points[i].z > z; 1 ≤ i ≤ len − 1 here
        let i = pts.partition_point(|p| p.0 <= z);
        let (z0, u0) = pts[i - 1];
        let (z1, u1) = pts[i];
        let dz = z1 - z0;
        if !(dz > 0.0) {
            return u1; // repeated z in an unvalidated profile: take the upper value
        }
        u0 + (u1 - u0) * (z - z0) / dz
    }
}

impl Default for Current {
    fn default() -> Self {
        Current::none()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper's profile u(z) = u0·(1 + z/h) for −h ≤ z ≤ 0 (linear, so interpolation is exact
    /// to rounding), u0 above the MWL and 0 below the seabed.
    #[test]
    fn linear_profile() {
        let (u0, h) = (0.25, 100.0);
        let c = Current::linear(u0, h);
        for i in 0..=100 {
            let z = -h + i as f64;
            let want = u0 * (1.0 + z / h);
            assert!((c.velocity(z) - want).abs() < 1e-15, "z = {z}");
        }
        assert_eq!(c.velocity(3.0), u0);
        assert_eq!(c.velocity(-150.0), 0.0);
        assert!(!c.is_none());
    }

    /// A three-point profile: exact at the points, linear in between (the mid-point of each
    /// segment is the mean of its ends), constant beyond the ends; unsorted input is sorted by
    /// `from_points`; bad input is rejected.
    #[test]
    fn piecewise_profile() {
        let c = Current::from_points(vec![(0.0, 1.0), (-100.0, 0.2), (-30.0, 0.5)]).unwrap();
        assert_eq!(c.points[0].0, -100.0);
        for &(z, u) in &c.points {
            assert_eq!(c.velocity(z), u);
        }
        assert!((c.velocity(-65.0) - 0.35).abs() < 1e-15);
        assert!((c.velocity(-15.0) - 0.75).abs() < 1e-15);
        assert_eq!(c.velocity(-1000.0), 0.2);
        assert_eq!(c.velocity(10.0), 1.0);
        assert!(Current::from_points(vec![(0.0, 1.0), (0.0, 2.0)]).is_err());
        assert!(Current::from_points(vec![(f64::NAN, 1.0)]).is_err());
        assert!(c.velocity(f64::NAN).is_nan());
    }

    /// No current: zero everywhere; one point: uniform.
    #[test]
    fn none_and_uniform() {
        let n = Current::none();
        assert!(n.is_none());
        assert_eq!(n.velocity(-10.0), 0.0);
        let u = Current {
            points: vec![(-5.0, 0.4)],
        };
        assert_eq!(u.velocity(-90.0), 0.4);
        assert_eq!(u.velocity(2.0), 0.4);
    }
}
