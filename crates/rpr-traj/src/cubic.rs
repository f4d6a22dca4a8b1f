//! Cubic time law: boundary positions and velocities.
//!
//! On `tau in [0, T]`, per axis,
//!
//! ```text
//! p(tau) = a0 + a1 tau + a2 tau² + a3 tau³
//! a0 = p0,  a1 = v0,
//! a2 = (3 (p1 - p0) - (2 v0 + v1) T) / T²,
//! a3 = (-2 (p1 - p0) + (v0 + v1) T) / T³
//! ```
//!
//! so that p(0) = p0, p'(0) = v0, p(T) = p1, p'(T) = v1. The jerk is the constant 6 a3; the
//! acceleration is not set at the ends (it jumps where two rest-to-rest cubics meet, as at
//! the report's via point). With v0 = v1 = 0, T = 1, p0 = 1.5, p1 = 2.5:
//! p = 1.5 + 3 tau² - 2 tau³, the report's segment A.

use crate::error::TrajError;
use crate::law::{check_duration, check_vec};
use crate::poly::{MAX_DEGREE, Poly};

/// A vector cubic segment (see the module docs for the coefficients).
///
/// ```
/// use rpr_traj::{Cubic, Side, TimeLaw};
/// let c = Cubic::new(1.0, &[1.5, 2.0], &[0.0, 0.0], &[2.5, 2.0], &[0.0, 0.0]).unwrap();
/// let d = c.eval(0.5, Side::Right);
/// assert!((d.pos[0] - 2.0).abs() < 1e-15 && (d.vel[0] - 1.5).abs() < 1e-15);
/// assert_eq!(c.poly().coefficients(0)[..4], [1.5, 0.0, 3.0, -2.0]);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Cubic {
    poly: Poly,
}

impl Cubic {
    /// The cubic from `p0`, `v0` at tau = 0 to `p1`, `v1` at tau = `duration` (s).
    ///
    /// # Errors
    /// A non-positive or non-finite duration, vectors of unequal length, non-finite entries.
    pub fn new(duration: f64, p0: &[f64], v0: &[f64], p1: &[f64], v1: &[f64]) -> Result<Cubic, TrajError> {
        check_duration("cubic segment", duration)?;
        let n = p0.len();
        check_vec("p0", p0, n)?;
        check_vec("v0", v0, n)?;
        check_vec("p1", p1, n)?;
        check_vec("v1", v1, n)?;
        let t = duration;
        let coef = (0..n)
            .map(|i| {
                let h = p1[i] - p0[i];
                let mut c = [0.0; MAX_DEGREE + 1];
                c[0] = p0[i];
                c[1] = v0[i];
                c[2] = (3.0 * h - (2.0 * v0[i] + v1[i]) * t) / (t * t);
                c[3] = (-2.0 * h + (v0[i] + v1[i]) * t) / (t * t * t);
                c
            })
            .collect();
        Ok(Cubic { poly: Poly { duration, coef } })
    }

    /// The rest-to-rest cubic (v0 = v1 = 0) from `p0` to `p1`.
    pub fn rest_to_rest(duration: f64, p0: &[f64], p1: &[f64]) -> Result<Cubic, TrajError> {
        let z = vec![0.0; p0.len()];
        Cubic::new(duration, p0, &z, p1, &z)
    }

    /// The polynomial (coefficients per axis).
    pub fn poly(&self) -> &Poly {
        &self.poly
    }
}

crate::poly::time_law_via_poly!(Cubic);
