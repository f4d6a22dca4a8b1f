//! The geometric path q(s), s in [0, 1], that TOPP-RA retimes, and its exact derivatives.
//!
//! A [`GeometricPath`] wraps an ordinary [`Trajectory`] whose "time" is a path parameter:
//! the motion's coordinate `tau = start + scale * s`. Evaluating it through
//! [`JointEvaluator`] gives, exactly (closed-form IK, `J⁻¹`, `Jdot` through rpr-kin):
//!
//! ```text
//! task space:   x(s) = P(tau),  q = IK(x),  q' = J⁻¹ x',  q'' = J⁻¹ (x'' − Jdot(q, q') q')
//! joint space:  q(s) = P(tau),  q' = P_tau scale,  q'' = P_tau,tau scale²
//! ```
//!
//! (`'` is d/ds; `Jdot(q, q')` is rpr-kin's Jdot with `qd := q'`, which is `dJ/ds`.)
//!
//! **Polylines** (waypoints joined by straight lines, in task or joint space) are a
//! piecewise-linear plan with the waypoints at s-knots: [`Spacing::Length`] spreads s by
//! the length of each segment (the Euclidean norm of the coordinate difference; in task
//! space 1 rad of phi counts as 1 m), [`Spacing::Equal`] gives every segment the same share.
//! At a knot where `x'(s)` changes (a corner: the direction turns, or with
//! [`Spacing::Equal`] the length changes) `q'(s)` jumps, and the time-optimal motion has to
//! stop there: the knot is a **junction**, and TOPP-RA runs on each piece between
//! junctions with rest at both ends. A knot where `x'` is continuous (collinear segments
//! with length spacing) is not a junction.
//!
//! **From an existing trajectory** ([`GeometricPath::from_trajectory`],
//! [`GeometricPath::from_scenario`]): a waypoint plan whose segments are all straight
//! (every `via = "stop"` plan: rest-to-rest cubic, quintic and trapezoid segments, and
//! linear ones, trace the straight line between their waypoints) becomes the polyline
//! through its waypoints (the pick-and-place path: segment A on s in [0, 2/3], segment B on
//! [2/3, 1] with length spacing, and a junction at the corner s = 2/3); a plan with curved
//! segments (`via = "continuous"`) keeps its own geometry with `s = (t − t0) / T`; a
//! task-space [`Path`] (line, circle, arc) is `P(s)` itself.

use rpr_dh::Robot;

use crate::error::TrajError;
use crate::joint_space::{Branch, JointEvaluator, Trajectory};
use crate::law::{Side, TimeLaw};
use crate::motion::{Motion, Space};
use crate::path::{Path, PathMotion};
use crate::plan::{Plan, Profile, Via, Waypoint};
use crate::scenario::Scenario;
use crate::segment::Segment;

use super::RetimeError;

/// How a polyline's segments share the path parameter s in [0, 1].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum Spacing {
    /// In proportion to each segment's length (Euclidean norm of the coordinate
    /// difference): `|x'(s)|` is the same on every segment.
    #[default]
    Length,
    /// Every segment gets `1 / segments` of s.
    Equal,
}

/// A geometric path `q(s)`, `s in [0, 1]`, with its junctions (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct GeometricPath {
    trajectory: Trajectory,
    start: f64,
    scale: f64,
    junctions: Vec<f64>,
}

/// Relative size below which two one-sided derivatives count as equal at a knot.
const JUNCTION_RTOL: f64 = 1e-9;

fn bad(what: impl Into<String>, rule: &'static str) -> RetimeError {
    RetimeError::BadPath { what: what.into(), rule }
}

impl GeometricPath {
    /// The straight lines through `points` (task space: poses `[x m, y m, phi rad]`, held on
    /// `branch`; joint space: q), with s spread by `spacing`. Repeated points are dropped.
    fn polyline(
        points: &[Vec<f64>],
        space: Space,
        spacing: Spacing,
        branch: Branch,
        singular_tolerance: Option<f64>,
    ) -> Result<GeometricPath, RetimeError> {
        let mut kept: Vec<&Vec<f64>> = Vec::with_capacity(points.len());
        for (k, p) in points.iter().enumerate() {
            if p.len() != points[0].len() {
                return Err(bad(
                    format!("path point {k} has {} entries, point 0 has {}", p.len(), points[0].len()),
                    "every point needs the same number of coordinates",
                ));
            }
            if let Some(v) = p.iter().find(|v| !v.is_finite()) {
                return Err(bad(format!("path point {k} holds {v}"), "coordinates must be finite"));
            }
            if kept.last().is_none_or(|last| *last != p) {
                kept.push(p);
            }
        }
        if kept.len() < 2 {
            return Err(bad(
                format!("{} distinct path point(s)", kept.len()),
                "a path needs at least two distinct points",
            ));
        }
        let lengths: Vec<f64> = kept
            .windows(2)
            .map(|w| w[0].iter().zip(w[1].iter()).map(|(a, b)| (b - a) * (b - a)).sum::<f64>().sqrt())
            .collect();
        let total: f64 = lengths.iter().sum();
        let segs = lengths.len();
        let mut knots = Vec::with_capacity(segs + 1);
        knots.push(0.0);
        let mut acc = 0.0;
        for (k, l) in lengths.iter().enumerate() {
            acc += match spacing {
                Spacing::Length => l / total,
                Spacing::Equal => 1.0 / segs as f64,
            };
            knots.push(if k + 1 == segs { 1.0 } else { acc });
        }
        let waypoints: Vec<Waypoint> =
            kept.iter().zip(knots.iter()).map(|(p, &s)| Waypoint::new(s, p.to_vec())).collect();
        let plan = Plan::through(&waypoints, Profile::Linear, &Via::Stop)?;
        // Junctions: knots where the derivative d(coordinates)/ds changes.
        let slope = |k: usize| -> Vec<f64> {
            let h = knots[k + 1] - knots[k];
            kept[k].iter().zip(kept[k + 1].iter()).map(|(a, b)| (b - a) / h).collect()
        };
        let mut junctions = Vec::new();
        for (k, &knot) in knots.iter().enumerate().take(segs).skip(1) {
            let (l, r) = (slope(k - 1), slope(k));
            let diff = l.iter().zip(&r).map(|(a, b)| (a - b) * (a - b)).sum::<f64>().sqrt();
            let size = l.iter().chain(&r).map(|v| v * v).sum::<f64>().sqrt();
            if diff > JUNCTION_RTOL * size {
                junctions.push(knot);
            }
        }
        let mut trajectory = Trajectory::new(Motion::Plan(plan), space, 1.0).with_branch(branch);
        if let Some(tol) = singular_tolerance {
            trajectory.singular_tolerance = tol;
        }
        Ok(GeometricPath { trajectory, start: 0.0, scale: 1.0, junctions })
    }

    /// The task-space polyline through `poses` (x m, y m, phi rad) on IK branch `branch`.
    ///
    /// # Errors
    /// Fewer than two distinct poses, non-finite values.
    pub fn task_polyline(
        poses: &[[f64; 3]],
        spacing: Spacing,
        branch: Branch,
    ) -> Result<GeometricPath, RetimeError> {
        let points: Vec<Vec<f64>> = poses.iter().map(|p| p.to_vec()).collect();
        GeometricPath::polyline(&points, Space::Task, spacing, branch, None)
    }

    /// The joint-space polyline through `points` (q, one entry per joint).
    ///
    /// # Errors
    /// Fewer than two distinct points, points of different lengths, non-finite values.
    pub fn joint_polyline(points: &[Vec<f64>], spacing: Spacing) -> Result<GeometricPath, RetimeError> {
        GeometricPath::polyline(points, Space::Joint, spacing, Branch::Nearest, None)
    }

    /// A task-space [`Path`] (line, circle, arc) with its own parameter s on IK branch `branch`.
    ///
    /// # Errors
    /// None in practice (the path is already validated); kept fallible for symmetry.
    pub fn task_path(path: Path, branch: Branch) -> Result<GeometricPath, RetimeError> {
        let motion = PathMotion::new(path, 0.0, 1.0, Profile::Linear)?;
        let trajectory = Trajectory::new(Motion::Path(motion), Space::Task, 1.0).with_branch(branch);
        Ok(GeometricPath { trajectory, start: 0.0, scale: 1.0, junctions: Vec::new() })
    }

    /// The geometric path of an existing trajectory (see the module docs): the polyline
    /// through its waypoints when every segment is straight, otherwise its own curve with
    /// `s = (t − t0) / T`; a path motion's [`Path`] as is. Branch and singularity tolerance
    /// are kept.
    ///
    /// # Errors
    /// A plan whose waypoints are all equal.
    pub fn from_trajectory(traj: &Trajectory, spacing: Spacing) -> Result<GeometricPath, RetimeError> {
        match &traj.motion {
            Motion::Path(pm) => {
                let mut g = GeometricPath::task_path(*pm.path(), traj.branch)?;
                g.trajectory.singular_tolerance = traj.singular_tolerance;
                Ok(g)
            }
            Motion::Plan(plan) => {
                if plan.segments().iter().all(is_straight) {
                    let mut points: Vec<Vec<f64>> =
                        plan.segments().iter().map(|s| s.eval(0.0, Side::Right).pos).collect();
                    if let Some(last) = plan.segments().last() {
                        points.push(last.eval(last.duration(), Side::Left).pos);
                    }
                    GeometricPath::polyline(
                        &points,
                        traj.space,
                        spacing,
                        traj.branch,
                        Some(traj.singular_tolerance),
                    )
                } else {
                    let (start, end) = (plan.start(), plan.end());
                    let scale = end - start;
                    let mut junctions = Vec::new();
                    for b in plan.breakpoints() {
                        let l = plan.eval(b, Side::Left)?.vel;
                        let r = plan.eval(b, Side::Right)?.vel;
                        let diff = l.iter().zip(&r).map(|(a, b)| (a - b) * (a - b)).sum::<f64>().sqrt();
                        let size = l.iter().chain(&r).map(|v| v * v).sum::<f64>().sqrt();
                        if diff > JUNCTION_RTOL * size {
                            junctions.push((b - start) / scale);
                        }
                    }
                    Ok(GeometricPath { trajectory: traj.clone(), start, scale, junctions })
                }
            }
        }
    }

    /// The geometric path of a scenario's motion ([`GeometricPath::from_trajectory`]).
    ///
    /// # Errors
    /// As [`GeometricPath::from_trajectory`].
    pub fn from_scenario(scenario: &Scenario, spacing: Spacing) -> Result<GeometricPath, RetimeError> {
        GeometricPath::from_trajectory(&scenario.trajectory, spacing)
    }

    /// Interior values of s where the path must stop (q'(s) jumps), increasing.
    pub fn junctions(&self) -> &[f64] {
        &self.junctions
    }

    /// The pieces between junctions, as `(s_start, s_end)`.
    pub fn pieces(&self) -> Vec<(f64, f64)> {
        let mut knots = vec![0.0];
        knots.extend_from_slice(&self.junctions);
        knots.push(1.0);
        knots.windows(2).map(|w| (w[0], w[1])).collect()
    }

    /// Joint or task space.
    pub fn space(&self) -> Space {
        self.trajectory.space
    }

    /// The underlying trajectory (its time is `start + scale * s`).
    pub fn trajectory(&self) -> &Trajectory {
        &self.trajectory
    }
}

/// True when a segment traces the straight line between its end points.
fn is_straight(seg: &Segment) -> bool {
    let t = seg.duration();
    let (a, b) = (seg.eval(0.0, Side::Right), seg.eval(t, Side::Left));
    let scale: f64 = a.pos.iter().zip(&b.pos).map(|(p, q)| (q - p).abs()).fold(0.0, f64::max) / t;
    let zero = |v: &[f64], s: f64| v.iter().all(|x| x.abs() <= 1e-12 * (1.0 + s));
    match seg {
        Segment::Linear(_) | Segment::Trapezoid(_) => true,
        // A cubic at rest at both ends is p0 + (p1 - p0) (3 u² - 2 u³).
        Segment::Cubic(_) => zero(&a.vel, scale) && zero(&b.vel, scale),
        // A quintic at rest with zero acceleration at both ends is p0 + (p1 - p0) (10 u³ - 15 u⁴ + 6 u⁵).
        Segment::Quintic(_) => {
            zero(&a.vel, scale) && zero(&b.vel, scale) && zero(&a.acc, scale / t) && zero(&b.acc, scale / t)
        }
    }
}

/// One point of the path: q(s), q'(s), q''(s) and the pose.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PathPoint {
    pub q: Vec<f64>,
    pub dq: Vec<f64>,
    pub ddq: Vec<f64>,
    pub pose: [f64; 3],
}

/// Evaluates a [`GeometricPath`] at any s with reused buffers.
#[derive(Debug)]
pub(crate) struct PathEvaluator<'a> {
    path: &'a GeometricPath,
    eval: JointEvaluator<'a>,
    point: PathPoint,
}

impl<'a> PathEvaluator<'a> {
    pub fn new(robot: &'a Robot, path: &'a GeometricPath) -> Result<PathEvaluator<'a>, RetimeError> {
        let n = robot.dof();
        Ok(PathEvaluator {
            path,
            eval: JointEvaluator::new(robot, &path.trajectory)?,
            point: PathPoint { q: vec![0.0; n], dq: vec![0.0; n], ddq: vec![0.0; n], pose: [0.0; 3] },
        })
    }

    /// The point at `s`; `side` picks the one-sided derivatives at a junction.
    pub fn eval(&mut self, s: f64, side: Side) -> Result<&PathPoint, RetimeError> {
        let m = &self.path.trajectory.motion;
        let tau = (self.path.start + self.path.scale * s).clamp(m.start(), m.end());
        let sample =
            self.eval.eval(tau, Some(side)).map_err(|source: TrajError| RetimeError::Path { s, source })?;
        let k = self.path.scale;
        let p = &mut self.point;
        for i in 0..p.q.len() {
            p.q[i] = sample.q[i];
            p.dq[i] = k * sample.qd[i];
            p.ddq[i] = k * k * sample.qdd[i];
        }
        p.pose = sample.pose;
        Ok(&self.point)
    }
}
