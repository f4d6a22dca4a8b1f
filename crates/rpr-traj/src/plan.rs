//! Multi-segment plans through via points at given times.
//!
//! A [`Plan`] is a sequence of [`Segment`]s laid end to end in time. [`Plan::through`] builds
//! one from [`Waypoint`]s with a [`Profile`] and a [`Via`] policy:
//!
//! | profile | `Via::Stop` | `Via::Continuous` |
//! |---|---|---|
//! | cubic | rest-to-rest cubic per segment: C1, the acceleration jumps at via points (the report) | the C2 clamped cubic spline (`spline.rs`, the Thomas algorithm) with the given end velocities |
//! | quintic | rest-to-rest quintic per segment (v = a = 0 at every waypoint): C2 | quintic segments through the spline's knot velocities and accelerations, with the given end velocities and zero end accelerations: C2 |
//! | trapezoid | a [`Trapezoid::from_duration`] per segment, at rest at every waypoint (or, timed by velocity and acceleration limits, [`Plan::trapezoid_with_limits`]) | not supported (a blended LSPB does not pass through its via points) |
//! | linear | piecewise linear interpolation: C0, the velocity jumps at waypoints | not supported (piecewise linear cannot be C1) |
//!
//! The same plans serve joint space (waypoints are q) and task space (waypoints are
//! (x, y, phi)); phi is interpolated as a plain number, without wrapping.

use crate::cubic::Cubic;
use crate::error::TrajError;
use crate::law::{Derivatives, Side, TimeLaw, check_vec};
use crate::linear::Linear;
use crate::quintic::Quintic;
use crate::segment::Segment;
use crate::spline;
use crate::trapezoid::Trapezoid;

/// A waypoint: where to be (`at`, one entry per axis) at time `t` (s).
#[derive(Debug, Clone, PartialEq)]
pub struct Waypoint {
    /// Time, s.
    pub t: f64,
    /// Position (joint values, or x m, y m, phi rad).
    pub at: Vec<f64>,
}

impl Waypoint {
    /// A waypoint at `t` s.
    pub fn new(t: f64, at: impl Into<Vec<f64>>) -> Waypoint {
        Waypoint { t, at: at.into() }
    }
}

/// The time law of each segment.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum Profile {
    /// [`Cubic`].
    Cubic,
    /// [`Quintic`].
    Quintic,
    /// [`Trapezoid`], accelerating for `blend` of each segment's duration (0 < blend <= 0.5).
    Trapezoid {
        /// Share of the duration spent in each blend.
        blend: f64,
    },
    /// [`Linear`].
    Linear,
}

impl Profile {
    /// The profile's name in scenario files.
    pub fn name(&self) -> &'static str {
        match self {
            Profile::Cubic => "cubic",
            Profile::Quintic => "quintic",
            Profile::Trapezoid { .. } => "trapezoid",
            Profile::Linear => "linear",
        }
    }
}

/// What happens at via points (the interior waypoints).
#[derive(Debug, Clone, PartialEq, Default)]
#[non_exhaustive]
pub enum Via {
    /// Zero velocity at every waypoint (the report's method).
    #[default]
    Stop,
    /// Continuous velocity and acceleration through via points (C2), with the given
    /// velocities at the first and last waypoint (`None`: zero).
    Continuous {
        /// Velocity at the first waypoint.
        start_velocity: Option<Vec<f64>>,
        /// Velocity at the last waypoint.
        end_velocity: Option<Vec<f64>>,
    },
}

impl Via {
    /// `Via::Continuous` starting and ending at rest.
    pub fn continuous() -> Via {
        Via::Continuous { start_velocity: None, end_velocity: None }
    }

    /// The policy's name in scenario files.
    pub fn name(&self) -> &'static str {
        match self {
            Via::Stop => "stop",
            Via::Continuous { .. } => "continuous",
        }
    }
}

/// Segments laid end to end in time: segment k covers `[starts[k], starts[k] + T_k]`.
///
/// ```
/// use rpr_traj::{Plan, Profile, Side, Via, Waypoint};
/// // The report's pick-and-place motion in task space (x, y, phi).
/// let phi = std::f64::consts::FRAC_PI_2;
/// let plan = Plan::through(
///     &[
///         Waypoint::new(0.0, [1.5, 2.0, phi]),
///         Waypoint::new(1.0, [2.5, 2.0, phi]),
///         Waypoint::new(2.0, [2.5, 2.5, phi]),
///     ],
///     Profile::Cubic,
///     &Via::Stop,
/// )
/// .unwrap();
/// // x(t) = 1.5 + 3t^2 - 2t^3 on [0, 1]: x(0.5) = 2.0, xdot(0.5) = 1.5.
/// let d = plan.eval(0.5, Side::Right).unwrap();
/// assert!((d.pos[0] - 2.0).abs() < 1e-15 && (d.vel[0] - 1.5).abs() < 1e-15);
/// // The acceleration jumps at the via point t = 1: xddot(1-) = -6, xddot(1+) = 0.
/// assert!((plan.eval(1.0, Side::Left).unwrap().acc[0] + 6.0).abs() < 1e-12);
/// assert_eq!(plan.eval(1.0, Side::Right).unwrap().acc[0], 0.0);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    starts: Vec<f64>,
    segments: Vec<Segment>,
    end: f64,
}

impl Plan {
    /// Segments in sequence from time `start` (s).
    ///
    /// # Errors
    /// No segments, segments with different axis counts, a non-finite start.
    pub fn from_segments(start: f64, segments: Vec<Segment>) -> Result<Plan, TrajError> {
        if !start.is_finite() {
            return Err(TrajError::NotFinite { what: "plan start time".into(), value: start });
        }
        let Some(first) = segments.first() else {
            return Err(TrajError::TooFewWaypoints { got: 0 });
        };
        let dim = first.dim();
        let mut starts = Vec::with_capacity(segments.len());
        let mut t = start;
        for (k, s) in segments.iter().enumerate() {
            if s.dim() != dim {
                return Err(TrajError::Dimension {
                    what: format!("segment {k}"),
                    expected: dim,
                    got: s.dim(),
                });
            }
            starts.push(t);
            t += s.duration();
        }
        Ok(Plan { starts, segments, end: t })
    }

    /// The plan through `waypoints` (at least two, strictly increasing times, equal lengths)
    /// with `profile` on each segment and `via` at the via points (see the module docs).
    ///
    /// # Errors
    /// Fewer than two waypoints, times not strictly increasing (equal times make a
    /// zero-length segment), waypoints of different lengths, non-finite values, an
    /// unsupported profile and via combination, end velocities of the wrong length.
    pub fn through(waypoints: &[Waypoint], profile: Profile, via: &Via) -> Result<Plan, TrajError> {
        if waypoints.len() < 2 {
            return Err(TrajError::TooFewWaypoints { got: waypoints.len() });
        }
        let dim = waypoints[0].at.len();
        for (k, w) in waypoints.iter().enumerate() {
            if !w.t.is_finite() {
                return Err(TrajError::NotFinite { what: format!("waypoint {k} time"), value: w.t });
            }
            check_vec(&format!("waypoint {k}"), &w.at, dim)?;
            if k > 0 && w.t <= waypoints[k - 1].t {
                return Err(TrajError::TimesNotIncreasing { index: k, t: w.t, previous: waypoints[k - 1].t });
            }
        }
        let n = waypoints.len() - 1;
        let dur = |k: usize| waypoints[k + 1].t - waypoints[k].t;
        let zeros = vec![0.0; dim];
        let mut segments = Vec::with_capacity(n);
        match (via, profile) {
            (Via::Stop, Profile::Cubic) => {
                for k in 0..n {
                    segments
                        .push(Cubic::rest_to_rest(dur(k), &waypoints[k].at, &waypoints[k + 1].at)?.into());
                }
            }
            (Via::Stop, Profile::Quintic) => {
                for k in 0..n {
                    segments
                        .push(Quintic::rest_to_rest(dur(k), &waypoints[k].at, &waypoints[k + 1].at)?.into());
                }
            }
            (Via::Stop, Profile::Trapezoid { blend }) => {
                for k in 0..n {
                    segments.push(
                        Trapezoid::from_duration(&waypoints[k].at, &waypoints[k + 1].at, dur(k), blend)?
                            .into(),
                    );
                }
            }
            (_, Profile::Linear) => {
                if let Via::Continuous { .. } = via {
                    return Err(TrajError::Unsupported {
                        profile: "linear",
                        via: "continuous",
                        why: "piecewise linear motion cannot have a continuous velocity; use cubic or quintic",
                    });
                }
                for k in 0..n {
                    segments.push(Linear::new(dur(k), &waypoints[k].at, &waypoints[k + 1].at)?.into());
                }
            }
            (Via::Continuous { .. }, Profile::Trapezoid { .. }) => {
                return Err(TrajError::Unsupported {
                    profile: "trapezoid",
                    via: "continuous",
                    why: "blended trapezoids do not pass through their via points; use cubic or quintic, or via = \"stop\"",
                });
            }
            (Via::Continuous { start_velocity, end_velocity }, Profile::Cubic | Profile::Quintic) => {
                let v0 = start_velocity.as_deref().unwrap_or(&zeros);
                let v1 = end_velocity.as_deref().unwrap_or(&zeros);
                check_vec("start_velocity", v0, dim)?;
                check_vec("end_velocity", v1, dim)?;
                let times: Vec<f64> = waypoints.iter().map(|w| w.t).collect();
                let points: Vec<&[f64]> = waypoints.iter().map(|w| w.at.as_slice()).collect();
                let v = spline::knot_velocities(&times, &points, v0, v1);
                let cubics = (0..n)
                    .map(|k| Cubic::new(dur(k), points[k], &v[k], points[k + 1], &v[k + 1]))
                    .collect::<Result<Vec<_>, _>>()?;
                if profile == Profile::Cubic {
                    segments.extend(cubics.into_iter().map(Segment::from));
                } else {
                    // Accelerations of the C2 spline at the interior knots; zero at the ends.
                    let mut acc = vec![zeros.clone(); n + 1];
                    let mut buf = Derivatives::zeros(dim);
                    for (k, c) in cubics.iter().enumerate().skip(1) {
                        c.eval_into(0.0, Side::Right, &mut buf)?;
                        acc[k].copy_from_slice(&buf.acc);
                    }
                    for k in 0..n {
                        segments.push(
                            Quintic::new(
                                dur(k),
                                points[k],
                                &v[k],
                                &acc[k],
                                points[k + 1],
                                &v[k + 1],
                                &acc[k + 1],
                            )?
                            .into(),
                        );
                    }
                }
            }
        }
        // The waypoint times themselves (not sums of durations) so boundaries are exact.
        let starts = waypoints[..n].iter().map(|w| w.t).collect();
        Ok(Plan { starts, segments, end: waypoints[n].t })
    }

    /// The fastest rest-to-rest plan through `points` starting at `start` (s): a
    /// [`Trapezoid::from_limits`] per segment (synchronised across axes, within `vmax` and
    /// `amax` per axis), stopping at every point. The waypoint times follow from the limits.
    ///
    /// ```
    /// use rpr_traj::Plan;
    /// let plan = Plan::trapezoid_with_limits(0.0, &[vec![0.0], vec![2.0], vec![1.0]], &[1.0], &[2.0]).unwrap();
    /// // 2 m at 1 m/s, 2 m/s^2: 2.5 s; then 1 m: 1.5 s.
    /// assert_eq!(plan.segment_starts(), &[0.0, 2.5]);
    /// assert!((plan.end() - 4.0).abs() < 1e-12);
    /// ```
    ///
    /// # Errors
    /// Fewer than two points, points of different lengths, two equal consecutive points (no
    /// displacement to time), non-positive limits.
    pub fn trapezoid_with_limits(
        start: f64,
        points: &[Vec<f64>],
        vmax: &[f64],
        amax: &[f64],
    ) -> Result<Plan, TrajError> {
        if points.len() < 2 {
            return Err(TrajError::TooFewWaypoints { got: points.len() });
        }
        let dim = points[0].len();
        for (k, p) in points.iter().enumerate() {
            check_vec(&format!("waypoint {k}"), p, dim)?;
        }
        let segments = points
            .windows(2)
            .map(|w| Trapezoid::from_limits(&w[0], &w[1], vmax, amax).map(Segment::from))
            .collect::<Result<Vec<_>, _>>()?;
        Plan::from_segments(start, segments)
    }

    /// Number of axes.
    pub fn dim(&self) -> usize {
        self.segments[0].dim()
    }

    /// Start time, s.
    pub fn start(&self) -> f64 {
        self.starts[0]
    }

    /// End time, s.
    pub fn end(&self) -> f64 {
        self.end
    }

    /// The segments.
    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }

    /// Start time of each segment, s.
    pub fn segment_starts(&self) -> &[f64] {
        &self.starts
    }

    /// The segment that holds `t` from `side`: at a boundary, `Left` takes the segment that
    /// ends there and `Right` the one that starts there. Times outside are clamped.
    pub fn segment_at(&self, t: f64, side: Side) -> usize {
        let n = self.segments.len();
        let k = match side {
            // first segment whose end >= t
            Side::Left => self.starts[1..].partition_point(|&s| s < t),
            // last segment whose start <= t
            Side::Right => self.starts.partition_point(|&s| s <= t).saturating_sub(1),
        };
        k.min(n - 1)
    }

    /// Evaluates at global time `t` (s) into `out`; allocation-free.
    ///
    /// # Errors
    /// `t` outside `[start, end]`, `out` of the wrong size.
    #[inline]
    pub fn eval_into(&self, t: f64, side: Side, out: &mut Derivatives) -> Result<(), TrajError> {
        if !(t >= self.start() && t <= self.end) {
            return Err(TrajError::TimeOutOfRange { t, start: self.start(), end: self.end });
        }
        let k = self.segment_at(t, side);
        self.segments[k].eval_into(t - self.starts[k], side, out)
    }

    /// The allocating twin of [`Plan::eval_into`].
    pub fn eval(&self, t: f64, side: Side) -> Result<Derivatives, TrajError> {
        let mut d = Derivatives::zeros(self.dim());
        self.eval_into(t, side, &mut d)?;
        Ok(d)
    }

    /// Global interior times (s) where a derivative may jump: every segment boundary and
    /// each segment's own breakpoints, increasing.
    pub fn breakpoints(&self) -> Vec<f64> {
        let mut out = Vec::new();
        for (k, s) in self.segments.iter().enumerate() {
            if k > 0 {
                out.push(self.starts[k]);
            }
            out.extend(s.breakpoints().into_iter().map(|b| self.starts[k] + b));
        }
        out
    }
}
