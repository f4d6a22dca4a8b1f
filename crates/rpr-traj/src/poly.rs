//! Vector-valued polynomials of degree at most 5 in the local time, evaluated by Horner's rule
//! with their first three derivatives. The storage behind [`crate::Cubic`],
//! [`crate::Quintic`] and [`crate::Linear`].

use crate::error::TrajError;
use crate::law::{Derivatives, Side, TimeLaw};

/// Highest degree stored.
pub(crate) const MAX_DEGREE: usize = 5;

/// `p_i(tau) = sum_k c[i][k] tau^k`, k = 0..=5, for each axis i, on `[0, duration]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Poly {
    pub(crate) duration: f64,
    pub(crate) coef: Vec<[f64; MAX_DEGREE + 1]>,
}

impl Poly {
    /// Coefficients of axis `axis` in the local time tau = t - t_start, lowest degree first.
    pub fn coefficients(&self, axis: usize) -> [f64; MAX_DEGREE + 1] {
        self.coef[axis]
    }

    /// Coefficients of axis `axis` as a polynomial in the global time `t`, for a segment
    /// that starts at `t_start` (the binomial expansion of `p(t - t_start)`), lowest degree
    /// first. The report writes its via-point cubics this way:
    /// segment B of the pick-and-place motion is `y(t) = 4.5 - 6t + 4.5t² - t³` on [1, 2].
    pub fn global_coefficients(&self, axis: usize, t_start: f64) -> [f64; MAX_DEGREE + 1] {
        let c = &self.coef[axis];
        let mut out = [0.0; MAX_DEGREE + 1];
        // (t - s)^k = sum_j binom(k, j) t^j (-s)^(k-j)
        for (k, &ck) in c.iter().enumerate() {
            let mut binom = 1.0;
            for (j, o) in out.iter_mut().enumerate().take(k + 1) {
                if j > 0 {
                    binom = binom * (k + 1 - j) as f64 / j as f64;
                }
                *o += ck * binom * (-t_start).powi((k - j) as i32);
            }
        }
        out
    }
}

impl TimeLaw for Poly {
    fn dim(&self) -> usize {
        self.coef.len()
    }

    fn duration(&self) -> f64 {
        self.duration
    }

    fn eval_into(&self, tau: f64, side: Side, out: &mut Derivatives) -> Result<(), TrajError> {
        out.check(self.coef.len())?;
        for i in 0..self.coef.len() {
            let [p, v, a, j] = self.eval_axis(i, tau, side);
            out.pos[i] = p;
            out.vel[i] = v;
            out.acc[i] = a;
            out.jerk[i] = j;
        }
        Ok(())
    }

    #[inline]
    fn eval_axis(&self, axis: usize, tau: f64, _side: Side) -> [f64; 4] {
        let c = &self.coef[axis];
        // Horner for p and its first three derivatives at once.
        let (mut p, mut v, mut a, mut j) = (0.0, 0.0, 0.0, 0.0);
        for k in (0..=MAX_DEGREE).rev() {
            j = j * tau + 3.0 * a;
            a = a * tau + 2.0 * v;
            v = v * tau + p;
            p = p * tau + c[k];
        }
        [p, v, a, j]
    }
}

/// Implements [`TimeLaw`] for a time law that is one [`Poly`] in a field `poly`
/// (cubic, quintic, linear), by delegating to it.
macro_rules! time_law_via_poly {
    ($law:ty) => {
        impl $crate::law::TimeLaw for $law {
            fn dim(&self) -> usize {
                self.poly.dim()
            }
            fn duration(&self) -> f64 {
                self.poly.duration
            }
            fn eval_into(
                &self,
                tau: f64,
                side: $crate::law::Side,
                out: &mut $crate::law::Derivatives,
            ) -> Result<(), $crate::error::TrajError> {
                self.poly.eval_into(tau, side, out)
            }
            fn eval_axis(&self, axis: usize, tau: f64, side: $crate::law::Side) -> [f64; 4] {
                self.poly.eval_axis(axis, tau, side)
            }
        }
    };
}
pub(crate) use time_law_via_poly;
