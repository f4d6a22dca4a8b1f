//! Trapezoidal velocity profile (linear segment with parabolic blends, LSPB), synchronised
//! across axes.
//!
//! Every axis follows the same normalised profile `s(tau)` from 0 to 1, scaled by its
//! displacement: `p_i(tau) = p0_i + (p1_i - p0_i) s(tau)`, so all axes start, cruise and stop
//! together. With blend time `tb`, duration `T`, peak rate `V` and acceleration `A = V / tb`
//! (and `V (T - tb) = 1`, the area under the velocity):
//!
//! ```text
//! 0 <= tau < tb:        s = A tau² / 2,                 s' = A tau,     s'' =  A
//! tb <= tau <= T - tb:  s = A tb² / 2 + V (tau - tb),    s' = V,         s'' =  0
//! T - tb < tau <= T:    s = 1 - A (T - tau)² / 2,        s' = A (T - tau), s'' = -A
//! ```
//!
//! The jerk is zero inside each phase (the acceleration jumps at `tb` and `T - tb`; these
//! are the law's [`TimeLaw::breakpoints`]). `tb = T / 2` is the triangular profile.
//!
//! **From a duration** ([`Trapezoid::from_duration`]): `tb = blend * T`, `0 < blend <= 1/2`;
//! `blend = 1/3` cruises at 1.5 times the mean speed.
//!
//! **From limits** ([`Trapezoid::from_limits`]): the shortest synchronised profile with
//! `|p_i'| <= vmax_i` and `|p_i''| <= amax_i` for every axis. With `D_i = |p1_i - p0_i|` the
//! normalised limits are `V* = min_i vmax_i / D_i`, `A* = min_i amax_i / D_i`; the duration
//! `T = 1/V + V/A` is least for `A = A*`, `V = min(V*, sqrt(A*))` (triangular when the
//! cruise speed is never reached).

use crate::error::TrajError;
use crate::law::{Derivatives, Side, TimeLaw, check_duration, check_vec};

/// A synchronised trapezoidal-velocity segment.
///
/// ```
/// use rpr_traj::{Side, TimeLaw, Trapezoid};
/// // Two axes, limits 1 m/s and 2 m/s^2: axis 0 moves 2 m and decides the timing.
/// let tr = Trapezoid::from_limits(&[0.0, 0.0], &[2.0, 1.0], &[1.0, 1.0], &[2.0, 2.0]).unwrap();
/// assert!((tr.duration() - 2.5).abs() < 1e-12);         // 2 m / 1 m/s + 1 m/s / 2 m/s^2
/// let cruise = tr.eval(1.0, Side::Right);
/// assert!((cruise.vel[0] - 1.0).abs() < 1e-12 && (cruise.vel[1] - 0.5).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Trapezoid {
    p0: Vec<f64>,
    delta: Vec<f64>,
    duration: f64,
    blend_time: f64,
    rate: f64,
    accel: f64,
}

impl Trapezoid {
    /// The profile from `p0` to `p1` in `duration` s, accelerating for `blend * duration` s
    /// at each end (`0 < blend <= 0.5`).
    ///
    /// # Errors
    /// A non-positive duration, a blend outside (0, 0.5], vectors of unequal length.
    pub fn from_duration(p0: &[f64], p1: &[f64], duration: f64, blend: f64) -> Result<Trapezoid, TrajError> {
        check_duration("trapezoid segment", duration)?;
        if !(blend > 0.0 && blend <= 0.5) {
            return Err(TrajError::BadBlend { blend });
        }
        check_vec("p0", p0, p0.len())?;
        check_vec("p1", p1, p0.len())?;
        let tb = blend * duration;
        let rate = 1.0 / (duration - tb);
        Ok(Trapezoid {
            p0: p0.to_vec(),
            delta: p1.iter().zip(p0).map(|(b, a)| b - a).collect(),
            duration,
            blend_time: tb,
            rate,
            accel: rate / tb,
        })
    }

    /// The shortest synchronised profile from `p0` to `p1` within per-axis velocity limits
    /// `vmax` (> 0, may be infinite) and acceleration limits `amax` (> 0, finite).
    ///
    /// # Errors
    /// Non-positive limits, an infinite acceleration limit, no displacement at all,
    /// vectors of unequal length.
    pub fn from_limits(p0: &[f64], p1: &[f64], vmax: &[f64], amax: &[f64]) -> Result<Trapezoid, TrajError> {
        let n = p0.len();
        check_vec("p0", p0, n)?;
        check_vec("p1", p1, n)?;
        if vmax.len() != n {
            return Err(TrajError::Dimension { what: "vmax".into(), expected: n, got: vmax.len() });
        }
        if amax.len() != n {
            return Err(TrajError::Dimension { what: "amax".into(), expected: n, got: amax.len() });
        }
        let (mut v_star, mut a_star) = (f64::INFINITY, f64::INFINITY);
        for i in 0..n {
            if vmax[i].is_nan() || vmax[i] <= 0.0 {
                return Err(TrajError::BadLimit { what: "velocity", axis: i, value: vmax[i] });
            }
            if !amax[i].is_finite() || amax[i] <= 0.0 {
                return Err(TrajError::BadLimit { what: "acceleration", axis: i, value: amax[i] });
            }
            let d = (p1[i] - p0[i]).abs();
            if d > 0.0 {
                v_star = v_star.min(vmax[i] / d);
                a_star = a_star.min(amax[i] / d);
            }
        }
        if !a_star.is_finite() {
            return Err(TrajError::NoDisplacement);
        }
        let rate = v_star.min(a_star.sqrt());
        let duration = 1.0 / rate + rate / a_star;
        // rate^2 <= a_star, so tb <= T / 2; the min guards against rounding.
        let tb = (rate / a_star).min(duration / 2.0);
        Ok(Trapezoid {
            p0: p0.to_vec(),
            delta: p1.iter().zip(p0).map(|(b, a)| b - a).collect(),
            duration,
            blend_time: tb,
            rate,
            accel: a_star,
        })
    }

    /// Blend (acceleration) time `tb`, s.
    pub fn blend_time(&self) -> f64 {
        self.blend_time
    }

    /// The normalised profile s, s', s'' at local time `tau`.
    fn profile(&self, tau: f64, side: Side) -> (f64, f64, f64) {
        let (t, tb, v, a) = (self.duration, self.blend_time, self.rate, self.accel);
        let accelerating = match side {
            Side::Left => tau <= tb,
            Side::Right => tau < tb,
        };
        let decelerating = match side {
            Side::Left => tau > t - tb,
            Side::Right => tau >= t - tb,
        };
        if accelerating {
            (a * tau * tau / 2.0, a * tau, a)
        } else if decelerating {
            let r = t - tau;
            (1.0 - a * r * r / 2.0, a * r, -a)
        } else {
            (a * tb * tb / 2.0 + v * (tau - tb), v, 0.0)
        }
    }
}

impl TimeLaw for Trapezoid {
    fn dim(&self) -> usize {
        self.p0.len()
    }

    fn duration(&self) -> f64 {
        self.duration
    }

    fn eval_into(&self, tau: f64, side: Side, out: &mut Derivatives) -> Result<(), TrajError> {
        out.check(self.p0.len())?;
        let (s, sd, sdd) = self.profile(tau, side);
        for i in 0..self.p0.len() {
            out.pos[i] = self.p0[i] + self.delta[i] * s;
            out.vel[i] = self.delta[i] * sd;
            out.acc[i] = self.delta[i] * sdd;
            out.jerk[i] = 0.0;
        }
        Ok(())
    }

    fn eval_axis(&self, axis: usize, tau: f64, side: Side) -> [f64; 4] {
        let (s, sd, sdd) = self.profile(tau, side);
        let d = self.delta[axis];
        [self.p0[axis] + d * s, d * sd, d * sdd, 0.0]
    }

    fn breakpoints(&self) -> Vec<f64> {
        let (t, tb) = (self.duration, self.blend_time);
        if t - tb > tb { vec![tb, t - tb] } else { vec![t / 2.0] }
    }
}
