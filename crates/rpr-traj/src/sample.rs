//! Sample times: a uniform grid at step `dt` merged with the motion's breakpoints, with
//! both one-sided values where a derivative jumps.
//!
//! [`SampleTimes`] is an `ExactSizeIterator` of [`SampleTime`]s, computed one at a time
//! (constant memory for any count). It yields `t_k = start + k dt` for `k = 0, 1, ...` while
//! `t_k <= end`, every segment boundary and law breakpoint (a grid point within
//! `1e-6 dt` of one is replaced by it, so `t = 1.0` is exactly 1.0; the start is always sampled
//! at itself), and `end`. Where the
//! velocity or acceleration jumps (a `via = "stop"` boundary, a trapezoid blend point) it
//! yields the time twice: first with `side = Some(Side::Left)` (the value at t⁻), then with
//! `Some(Side::Right)` (t⁺). Elsewhere `side` is `None` and both limits agree.
//!
//! The number of samples is capped ([`DEFAULT_MAX_SAMPLES`] = 10^8 unless the caller sets
//! another cap): a schedule that would exceed it is an error when it is built, not an
//! out-of-memory later.

use crate::error::TrajError;
use crate::law::{Derivatives, Side};
use crate::motion::Motion;

/// The default cap on the number of samples of one trajectory: 10^8.
pub const DEFAULT_MAX_SAMPLES: u64 = 100_000_000;

/// Relative tolerance (of dt) within which a grid point is merged with a breakpoint.
const MERGE_TOL: f64 = 1e-6;

/// One sample time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampleTime {
    /// Time, s.
    pub t: f64,
    /// `None` where the motion is smooth; `Some(Left)` / `Some(Right)` for the two one-sided
    /// samples at a time where the velocity or acceleration jumps.
    pub side: Option<Side>,
}

impl SampleTime {
    /// The side to evaluate with (`Right` when both agree).
    pub fn eval_side(&self) -> Side {
        self.side.unwrap_or(Side::Right)
    }
}

/// The sample schedule of a motion (see the module docs).
///
/// ```
/// use rpr_traj::{Plan, Profile, SampleTimes, Side, Via, Waypoint, Motion};
/// let plan = Plan::through(
///     &[Waypoint::new(0.0, [0.0]), Waypoint::new(1.0, [1.0]), Waypoint::new(2.0, [1.5])],
///     Profile::Cubic,
///     &Via::Stop,
/// )
/// .unwrap();
/// let times = SampleTimes::new(&Motion::Plan(plan), 0.25, None).unwrap();
/// // The acceleration jumps from -6 to 3 at t = 1: two samples there.
/// assert_eq!(times.len(), 10); // 0, 0.25, 0.5, 0.75, 1-, 1+, 1.25, 1.5, 1.75, 2
/// let at_one: Vec<_> = times.filter(|s| s.t == 1.0).map(|s| s.side).collect();
/// assert_eq!(at_one, [Some(Side::Left), Some(Side::Right)]);
/// ```
#[derive(Debug, Clone)]
pub struct SampleTimes {
    start: f64,
    dt: f64,
    last_k: u64,
    next_k: u64,
    /// Interior breakpoints and the end, with "derivatives jump here".
    breaks: Vec<(f64, bool)>,
    next_b: usize,
    pending_right: Option<f64>,
    remaining: u64,
}

impl SampleTimes {
    /// The schedule of `motion` at step `dt` (s), with at most `max_samples` samples
    /// (`None`: [`DEFAULT_MAX_SAMPLES`]).
    ///
    /// # Errors
    /// `dt` not positive and finite; more samples than the cap.
    pub fn new(motion: &Motion, dt: f64, max_samples: Option<u64>) -> Result<SampleTimes, TrajError> {
        let cap = max_samples.unwrap_or(DEFAULT_MAX_SAMPLES);
        if !(dt.is_finite() && dt > 0.0) {
            return Err(TrajError::BadDt { dt });
        }
        let (start, end) = (motion.start(), motion.end());
        let interior = motion.breakpoints();
        let span = (end - start) / dt;
        // A lower bound first, so that an absurd dt fails before any counting.
        let rough = span.floor() + 1.0;
        if rough.is_nan() || rough > cap as f64 {
            return Err(TrajError::TooManySamples { start, end, dt, count: rough, cap });
        }
        let last_k = (span + MERGE_TOL).floor() as u64;
        // Jump detection on the reference motion: compare the one-sided values.
        let mut left = Derivatives::zeros(motion.dim());
        let mut right = Derivatives::zeros(motion.dim());
        let mut breaks: Vec<(f64, bool)> = Vec::with_capacity(interior.len() + 1);
        for &b in &interior {
            if breaks.last().is_some_and(|&(p, _)| p == b) || b <= start || b >= end {
                continue;
            }
            motion.eval_into(b, Side::Left, &mut left)?;
            motion.eval_into(b, Side::Right, &mut right)?;
            let jumps = |l: &[f64], r: &[f64]| {
                l.iter().zip(r).any(|(a, b)| (a - b).abs() > 1e-9 * (1.0 + a.abs() + b.abs()))
            };
            breaks.push((b, jumps(&left.vel, &right.vel) || jumps(&left.acc, &right.acc)));
        }
        breaks.push((end, false));
        // Exact count: grid points, plus breakpoints off the grid, plus the extra one-sided samples.
        let tol = MERGE_TOL * dt;
        // A grid point absorbs at most one breakpoint (the first within tol), as `next` does.
        let mut count = last_k + 1;
        let mut absorbed: Option<u64> = None;
        for &(b, jump) in &breaks {
            let k = ((b - start) / dt).round();
            // The start (k = 0) is always sampled at itself.
            let on_grid = k >= 1.0
                && (k as u64) <= last_k
                && (start + k * dt - b).abs() <= tol
                && absorbed.is_none_or(|a| a < k as u64);
            if on_grid {
                absorbed = Some(k as u64);
            }
            count += u64::from(!on_grid) + u64::from(jump);
        }
        if count > cap {
            return Err(TrajError::TooManySamples { start, end, dt, count: count as f64, cap });
        }
        Ok(SampleTimes {
            start,
            dt,
            last_k,
            next_k: 0,
            breaks,
            next_b: 0,
            pending_right: None,
            remaining: count,
        })
    }

    /// The step, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }
}

impl Iterator for SampleTimes {
    type Item = SampleTime;

    #[inline]
    fn next(&mut self) -> Option<SampleTime> {
        if let Some(t) = self.pending_right.take() {
            self.remaining = self.remaining.saturating_sub(1);
            return Some(SampleTime { t, side: Some(Side::Right) });
        }
        let tol = MERGE_TOL * self.dt;
        let grid = (self.next_k <= self.last_k).then_some(self.start + self.next_k as f64 * self.dt);
        let brk = self.breaks.get(self.next_b).copied();
        let out = match (grid, brk) {
            (None, None) => return None,
            (Some(tg), Some((tb, jump))) if self.next_k > 0 && tg >= tb - tol => {
                if tg <= tb + tol {
                    self.next_k += 1;
                }
                self.next_b += 1;
                self.breakpoint(tb, jump)
            }
            (Some(tg), _) => {
                self.next_k += 1;
                SampleTime { t: tg, side: None }
            }
            (None, Some((tb, jump))) => {
                self.next_b += 1;
                self.breakpoint(tb, jump)
            }
        };
        self.remaining = self.remaining.saturating_sub(1);
        Some(out)
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        let n = usize::try_from(self.remaining).unwrap_or(usize::MAX);
        (n, Some(n))
    }
}

impl ExactSizeIterator for SampleTimes {}

impl SampleTimes {
    fn breakpoint(&mut self, t: f64, jump: bool) -> SampleTime {
        if jump {
            self.pending_right = Some(t);
            SampleTime { t, side: Some(Side::Left) }
        } else {
            SampleTime { t, side: None }
        }
    }
}
