//! Linear time law: constant velocity `(p1 - p0) / T`, zero acceleration and jerk.
//!
//! `p(tau) = p0 + (p1 - p0) tau / T`. The velocity jumps at the ends (from and to whatever
//! comes before and after); on a path parameter it gives uniform speed, as the report's circle.

use crate::error::TrajError;
use crate::law::{check_duration, check_vec};
use crate::poly::{MAX_DEGREE, Poly};

/// A vector linear segment.
///
/// ```
/// use rpr_traj::{Linear, Side, TimeLaw};
/// let l = Linear::new(1.0, &[0.0, 2.0], &[1.0, 5.0]).unwrap();
/// let d = l.eval(0.25, Side::Right);
/// assert_eq!(d.pos, vec![0.25, 2.75]);
/// assert_eq!(d.vel, vec![1.0, 3.0]);
/// assert_eq!(d.acc, vec![0.0, 0.0]);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Linear {
    poly: Poly,
}

impl Linear {
    /// From `p0` at tau = 0 to `p1` at tau = `duration` (s).
    ///
    /// # Errors
    /// A non-positive or non-finite duration, vectors of unequal length, non-finite entries.
    pub fn new(duration: f64, p0: &[f64], p1: &[f64]) -> Result<Linear, TrajError> {
        check_duration("linear segment", duration)?;
        check_vec("p0", p0, p0.len())?;
        check_vec("p1", p1, p0.len())?;
        let coef = p0
            .iter()
            .zip(p1)
            .map(|(&a, &b)| {
                let mut c = [0.0; MAX_DEGREE + 1];
                c[0] = a;
                c[1] = (b - a) / duration;
                c
            })
            .collect();
        Ok(Linear { poly: Poly { duration, coef } })
    }

    /// The polynomial (coefficients per axis).
    pub fn poly(&self) -> &Poly {
        &self.poly
    }
}

crate::poly::time_law_via_poly!(Linear);
