//! Quintic time law: boundary positions, velocities and accelerations.
//!
//! On `tau in [0, T]`, per axis, with `h = p1 - p0`,
//!
//! ```text
//! p(tau) = sum_{k=0..5} a_k tau^k
//! a0 = p0,  a1 = v0,  a2 = A0 / 2,
//! a3 = ( 20 h - (8 v1 + 12 v0) T - (3 A0 -   A1) T²) / (2 T³)
//! a4 = (-30 h + (14 v1 + 16 v0) T + (3 A0 - 2 A1) T²) / (2 T⁴)
//! a5 = ( 12 h -  6 (v1 + v0) T    + (A1 - A0) T²)    / (2 T⁵)
//! ```
//!
//! (the six conditions p, p', p'' at both ends solved for a0..a5). Velocity and acceleration
//! are continuous where quintic segments with matching end conditions meet.

use crate::error::TrajError;
use crate::law::{check_duration, check_vec};
use crate::poly::{MAX_DEGREE, Poly};

/// A vector quintic segment (see the module docs).
///
/// ```
/// use rpr_traj::{Quintic, Side, TimeLaw};
/// let q = Quintic::rest_to_rest(2.0, &[0.0], &[1.0]).unwrap();
/// let mid = q.eval(1.0, Side::Right);
/// assert!((mid.pos[0] - 0.5).abs() < 1e-15);
/// let end = q.eval(2.0, Side::Left);
/// assert!(end.vel[0].abs() < 1e-14 && end.acc[0].abs() < 1e-13);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Quintic {
    poly: Poly,
}

impl Quintic {
    /// The quintic from (`p0`, `v0`, `a0`) at tau = 0 to (`p1`, `v1`, `a1`) at tau = `duration`.
    ///
    /// # Errors
    /// A non-positive or non-finite duration, vectors of unequal length, non-finite entries.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        duration: f64,
        p0: &[f64],
        v0: &[f64],
        a0: &[f64],
        p1: &[f64],
        v1: &[f64],
        a1: &[f64],
    ) -> Result<Quintic, TrajError> {
        check_duration("quintic segment", duration)?;
        let n = p0.len();
        for (what, v) in [("p0", p0), ("v0", v0), ("a0", a0), ("p1", p1), ("v1", v1), ("a1", a1)] {
            check_vec(what, v, n)?;
        }
        let t = duration;
        let (t2, t3) = (t * t, t * t * t);
        let coef = (0..n)
            .map(|i| {
                let h = p1[i] - p0[i];
                let mut c = [0.0; MAX_DEGREE + 1];
                c[0] = p0[i];
                c[1] = v0[i];
                c[2] = a0[i] / 2.0;
                c[3] =
                    (20.0 * h - (8.0 * v1[i] + 12.0 * v0[i]) * t - (3.0 * a0[i] - a1[i]) * t2) / (2.0 * t3);
                c[4] = (-30.0 * h + (14.0 * v1[i] + 16.0 * v0[i]) * t + (3.0 * a0[i] - 2.0 * a1[i]) * t2)
                    / (2.0 * t3 * t);
                c[5] = (12.0 * h - 6.0 * (v1[i] + v0[i]) * t + (a1[i] - a0[i]) * t2) / (2.0 * t3 * t2);
                c
            })
            .collect();
        Ok(Quintic { poly: Poly { duration, coef } })
    }

    /// The rest-to-rest quintic (zero velocity and acceleration at both ends).
    pub fn rest_to_rest(duration: f64, p0: &[f64], p1: &[f64]) -> Result<Quintic, TrajError> {
        let z = vec![0.0; p0.len()];
        Quintic::new(duration, p0, &z, &z, p1, &z, &z)
    }

    /// The polynomial (coefficients per axis).
    pub fn poly(&self) -> &Poly {
        &self.poly
    }
}

crate::poly::time_law_via_poly!(Quintic);
