//! Numeric inverse kinematics for any chain: Levenberg–Marquardt (damped least squares)
//! with joint limits enforced by projection, and seeded restarts that collect distinct
//! solutions.
//!
//! **Residual** `e(q)` (target minus current), by target kind:
//! planar `(x_t − x, y_t − y, wrap(phi_t − phi))` (m, m, rad); position `p_t − p` (m);
//! pose `[p_t − p ; log(R_t Rᵀ)]` (m; rad, the rotation vector in the base frame). Its task
//! Jacobian is the planar Jacobian, the linear rows of the geometric Jacobian, or all of it.
//!
//! **Step** (the damped least-squares form of Levenberg–Marquardt; Wampler 1986,
//! Nakamura & Hanafusa 1986): `dq = Jᵀ (J Jᵀ + λ I)⁻¹ e`, then `q ← Π(q + dq)` with Π the
//! projection on the joint limits (clamping; a revolute joint whose range spans a full turn
//! is wrapped instead). A step is accepted when it lowers |e|, and λ
//! shrinks (÷10); otherwise λ grows (×4) and the step is retried. λ is relative to the mean
//! diagonal of `J Jᵀ`, so it is unit-free. A start ends when |e| ≤ `tolerance` (converged),
//! after `max_iterations` accepted steps, or when λ exceeds 1e10 (stuck at a local minimum
//! or against a limit).
//!
//! **Restarts**: start 0 is `initial` (or the middle of the limits box), later starts are
//! drawn uniformly in the limits box (unbounded revolute joints in [−pi, pi], unbounded
//! prismatic joints in [−2, 2] m) by [`rpr_dh::rng::SplitMix64`] from `seed`, so a run is reproducible.
//! Converged results that differ from every earlier one (revolute joints compared modulo
//! 2 pi) are collected, up to `max_solutions`. Revolute angles are reported wrapped to
//! (−pi, pi] when that keeps them within their limits.
//!
//! The inner loop works in the [`KinData`] and fixed 6x6 storage; a call allocates only
//! its result and two scratch vectors.

use std::f64::consts::{PI, TAU};

use nalgebra::{Matrix6, Vector3, Vector6};
use rpr_dh::{JointKind, Robot};

use crate::data::KinData;
use crate::error::{KinError, check_vec};
use crate::jacobian::{fill_jacobian, fill_planar_jacobian};
use crate::pose::{PlanarPose, Pose, wrap_angle};

/// What the tool should reach.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IkTarget {
    /// A planar pose (x m, y m, phi rad); planar arms only.
    Planar(PlanarPose),
    /// The tool point's position in the base frame, m (orientation free).
    Position(Vector3<f64>),
    /// The full tool pose in the base frame.
    Pose(Pose),
}

impl IkTarget {
    /// Number of task coordinates (3, 3 or 6).
    pub fn rows(&self) -> usize {
        match self {
            IkTarget::Planar(_) | IkTarget::Position(_) => 3,
            IkTarget::Pose(_) => 6,
        }
    }

    fn check(&self) -> Result<(), KinError> {
        let v: Vec<f64> = match self {
            IkTarget::Planar(p) => p.to_array().to_vec(),
            IkTarget::Position(p) => p.iter().copied().collect(),
            IkTarget::Pose(p) => p.to_homogeneous().iter().copied().collect(),
        };
        check_vec("target", v.len(), &v)
    }
}

/// Options of the numeric solver (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct NumericIkOptions {
    /// Accepted steps per start (default 100).
    pub max_iterations: usize,
    /// Convergence: residual norm |e| at most this (default 1e-10; m and rad).
    pub tolerance: f64,
    /// Number of starts (default 16).
    pub attempts: usize,
    /// Stop after this many distinct solutions (default 8).
    pub max_solutions: usize,
    /// Seed of the restart generator (default 452).
    pub seed: u64,
    /// First start (default: the middle of the limits box).
    pub initial: Option<Vec<f64>>,
    /// Initial relative damping (default 1e-3).
    pub damping: f64,
    /// Two solutions are the same when every joint differs by less than this (default 1e-6).
    pub distinct: f64,
}

impl Default for NumericIkOptions {
    fn default() -> Self {
        NumericIkOptions {
            max_iterations: 100,
            tolerance: 1e-10,
            attempts: 16,
            max_solutions: 8,
            seed: 452,
            initial: None,
            damping: 1e-3,
            distinct: 1e-6,
        }
    }
}

impl NumericIkOptions {
    fn validate(&self, dof: usize) -> Result<(), KinError> {
        let bad = |name, value: f64, rule| Err(KinError::BadOption { name, value, rule });
        if self.tolerance.is_nan() || self.tolerance <= 0.0 {
            return bad("tolerance", self.tolerance, "must be > 0");
        }
        if !(self.damping > 0.0 && self.damping.is_finite()) {
            return bad("damping", self.damping, "must be finite and > 0");
        }
        if self.distinct.is_nan() || self.distinct <= 0.0 {
            return bad("distinct", self.distinct, "must be > 0");
        }
        if self.attempts == 0 {
            return bad("attempts", 0.0, "must be at least 1");
        }
        if let Some(q0) = &self.initial {
            check_vec("initial", dof, q0)?;
        }
        Ok(())
    }
}

/// One start's result.
#[derive(Debug, Clone, PartialEq)]
pub struct NumericSolution {
    /// Joint values reached.
    pub q: Vec<f64>,
    /// True when the residual norm reached the tolerance.
    pub converged: bool,
    /// Accepted steps taken.
    pub iterations: usize,
    /// Final residual norm |e| (m and rad).
    pub residual: f64,
    /// Which start (0 = the initial guess).
    pub start: usize,
    /// True when every joint is within its position limits (always, by projection, unless
    /// a revolute angle had to stay outside (−pi, pi]).
    pub within_limits: bool,
}

/// The result of a numeric solve.
#[derive(Debug, Clone, PartialEq)]
pub struct NumericIkReport {
    /// Distinct converged solutions, in the order found.
    pub solutions: Vec<NumericSolution>,
    /// The start with the smallest residual (converged or not).
    pub best: NumericSolution,
    /// Starts tried.
    pub attempts: usize,
    /// Accepted steps over all starts.
    pub total_iterations: usize,
}

/// The sampling box of joint i.
fn sample_range(robot: &Robot, i: usize) -> (f64, f64) {
    let j = robot.joint(i);
    let (dlo, dhi) = match j.kind {
        JointKind::Revolute => (-PI, PI),
        JointKind::Prismatic => (-2.0, 2.0),
    };
    let lo = if j.limits.lower.is_finite() { j.limits.lower } else { dlo.min(j.limits.upper - (dhi - dlo)) };
    let hi = if j.limits.upper.is_finite() { j.limits.upper } else { dhi.max(lo + (dhi - dlo)) };
    (lo, hi)
}

/// Residual into `e` (rows as the target), its norm returned. FK (and for planar targets the
/// planar model) evaluated in `ws`.
fn residual(ws: &mut KinData, target: &IkTarget, q: &[f64], e: &mut Vector6<f64>) -> Result<f64, KinError> {
    e.fill(0.0);
    match target {
        IkTarget::Planar(t) => {
            let p = ws.planar_model()?.eval(q, None);
            e[0] = t.x - p.x;
            e[1] = t.y - p.y;
            e[2] = wrap_angle(t.phi - p.phi);
        }
        IkTarget::Position(t) => {
            ws.run_fk(q, false);
            let p = ws.frames[ws.dof].translation.vector;
            e.fixed_rows_mut::<3>(0).copy_from(&(t - p));
        }
        IkTarget::Pose(t) => {
            ws.run_fk(q, false);
            let f = ws.frames[ws.dof];
            e.fixed_rows_mut::<3>(0).copy_from(&(t.translation.vector - f.translation.vector));
            let w = rotation_log(&(t.rotation * f.rotation.inverse()));
            e.fixed_rows_mut::<3>(3).copy_from(&w);
        }
    }
    Ok(e.norm())
}

/// The rotation vector of R (axis times angle), accurate near the identity: from the skew
/// part `v = vee(R − Rᵀ)/2 = sin θ · axis` and `θ = atan2(|v|, (tr R − 1)/2)`; near θ = pi
/// (where the skew part vanishes) nalgebra's eigen-based logarithm.
fn rotation_log(r: &nalgebra::Rotation3<f64>) -> Vector3<f64> {
    let m = r.matrix();
    let v = Vector3::new(m[(2, 1)] - m[(1, 2)], m[(0, 2)] - m[(2, 0)], m[(1, 0)] - m[(0, 1)]) * 0.5;
    let s = v.norm();
    let c = 0.5 * (m.trace() - 1.0);
    if c > -0.99 {
        if s == 0.0 {
            return Vector3::zeros();
        }
        v * (s.atan2(c) / s)
    } else {
        r.scaled_axis()
    }
}

/// The task Jacobian's entry (row a, column k) after `fill_task_jacobian`.
#[inline]
fn jt(ws: &KinData, target: &IkTarget, a: usize, k: usize) -> f64 {
    match target {
        IkTarget::Planar(_) => ws.jp[(a, k)],
        IkTarget::Position(_) | IkTarget::Pose(_) => ws.j6[(a, k)],
    }
}

fn fill_task_jacobian(ws: &mut KinData, target: &IkTarget, q: &[f64]) -> Result<(), KinError> {
    match target {
        IkTarget::Planar(_) => fill_planar_jacobian(ws, q).map(|_| ()),
        _ => {
            fill_jacobian(ws, q);
            Ok(())
        }
    }
}

/// Projection on the limits: clamping, except that a revolute joint whose range spans a
/// full turn is wrapped into [lower, lower + 2 pi) (it can reach every angle).
fn project(robot: &Robot, q: &mut [f64]) {
    for (qi, j) in q.iter_mut().zip(robot.joints()) {
        let (lo, hi) = (j.limits.lower, j.limits.upper);
        if j.kind == JointKind::Revolute && hi - lo >= TAU && lo.is_finite() && !(lo..=hi).contains(qi) {
            *qi = lo + (*qi - lo).rem_euclid(TAU);
        }
        *qi = qi.clamp(lo, hi);
    }
}

/// Wraps revolute angles to (−pi, pi] where that keeps them within limits.
fn tidy(robot: &Robot, q: &mut [f64]) {
    for (qi, j) in q.iter_mut().zip(robot.joints()) {
        if j.kind == JointKind::Revolute {
            let w = wrap_angle(*qi);
            if j.limits.contains(w) {
                *qi = w;
            }
        }
    }
}

/// One Levenberg–Marquardt run from `q` (in place).
fn run_from(
    robot: &Robot,
    ws: &mut KinData,
    target: &IkTarget,
    q: &mut [f64],
    trial: &mut [f64],
    opts: &NumericIkOptions,
) -> Result<(bool, usize, f64), KinError> {
    let n = ws.dof;
    let m = target.rows();
    project(robot, q);
    let mut e = Vector6::zeros();
    let mut e_trial = Vector6::zeros();
    let mut cost = residual(ws, target, q, &mut e)?;
    let mut mu = opts.damping;
    let mut iterations = 0;
    while cost > opts.tolerance && iterations < opts.max_iterations {
        fill_task_jacobian(ws, target, q)?;
        let mut a = Matrix6::identity();
        let mut trace = 0.0;
        for r in 0..m {
            for c in 0..=r {
                let v: f64 = (0..n).map(|k| jt(ws, target, r, k) * jt(ws, target, c, k)).sum();
                a[(r, c)] = v;
                a[(c, r)] = v;
            }
            trace += a[(r, r)];
        }
        let scale = (trace / m as f64).max(1e-12);
        let mut accepted = false;
        while mu <= 1e10 {
            let mut damped = a;
            for r in 0..m {
                damped[(r, r)] += mu * scale;
            }
            let Some(ch) = damped.cholesky() else {
                mu *= 4.0;
                continue;
            };
            let y = ch.solve(&e);
            for k in 0..n {
                let dq: f64 = (0..m).map(|r| jt(ws, target, r, k) * y[r]).sum();
                trial[k] = q[k] + dq;
            }
            project(robot, trial);
            let c = residual(ws, target, trial, &mut e_trial)?;
            if c < cost {
                q.copy_from_slice(trial);
                e = e_trial;
                cost = c;
                mu = (mu / 10.0).max(1e-12);
                accepted = true;
                break;
            }
            mu *= 4.0;
        }
        if !accepted {
            break;
        }
        iterations += 1;
    }
    Ok((cost <= opts.tolerance, iterations, cost))
}

fn same_solution(robot: &Robot, a: &[f64], b: &[f64], tol: f64) -> bool {
    a.iter().zip(b).zip(robot.joints()).all(|((x, y), j)| {
        let d = match j.kind {
            JointKind::Revolute => {
                let d = (x - y).rem_euclid(TAU);
                d.min(TAU - d)
            }
            JointKind::Prismatic => (x - y).abs(),
        };
        d < tol
    })
}

/// Numeric inverse kinematics with restarts (see the module docs). Errors only for bad
/// input (lengths, non-finite values, options, a planar target for a non-planar arm); a
/// target that no start reaches gives a report with no `solutions` and the `best` attempt.
///
/// ```
/// use nalgebra::Vector3;
/// use rpr_kin::{IkTarget, NumericIkOptions, KinData, ik_numeric, tool_pose_alloc};
/// let robot = rpr_dh::Robot::report_arm();
/// let mut ws = KinData::new(&robot);
/// let goal = Vector3::new(1.2, 2.4, 0.0);
/// let report = ik_numeric(&robot, &mut ws, &IkTarget::Position(goal), &NumericIkOptions::default()).unwrap();
/// assert!(!report.solutions.is_empty());
/// for s in &report.solutions {
///     assert!(s.converged && (tool_pose_alloc(&robot, &s.q).unwrap().translation.vector - goal).norm() < 1e-9);
/// }
/// ```
pub fn ik_numeric(
    robot: &Robot,
    ws: &mut KinData,
    target: &IkTarget,
    opts: &NumericIkOptions,
) -> Result<NumericIkReport, KinError> {
    ws.check(robot);
    let n = ws.dof;
    opts.validate(n)?;
    target.check()?;
    if let IkTarget::Planar(_) = target {
        ws.planar_model()?;
    }
    let mut rng = rpr_dh::rng::SplitMix64::new(opts.seed);
    let mut q = vec![0.0; n];
    let mut trial = vec![0.0; n];
    let mut solutions: Vec<NumericSolution> = Vec::new();
    let mut best: Option<NumericSolution> = None;
    let mut total = 0;
    let mut attempts = 0;
    for start in 0..opts.attempts {
        attempts += 1;
        for (i, qi) in q.iter_mut().enumerate() {
            let (lo, hi) = sample_range(robot, i);
            *qi = match (&opts.initial, start) {
                (Some(q0), 0) => q0[i],
                (None, 0) => 0.5 * (lo + hi),
                _ => lo + (hi - lo) * rng.unit(),
            };
        }
        let (converged, iterations, res) = run_from(robot, ws, target, &mut q, &mut trial, opts)?;
        total += iterations;
        tidy(robot, &mut q);
        let within_limits = robot.joints().iter().zip(&q).all(|(j, &v)| j.limits.contains(v));
        let sol =
            NumericSolution { q: q.clone(), converged, iterations, residual: res, start, within_limits };
        if best.as_ref().is_none_or(|b| res < b.residual) {
            best = Some(sol.clone());
        }
        if converged && !solutions.iter().any(|s| same_solution(robot, &s.q, &sol.q, opts.distinct)) {
            solutions.push(sol);
            if solutions.len() >= opts.max_solutions {
                break;
            }
        }
    }
    let best = best.expect("at least one attempt");
    Ok(NumericIkReport { solutions, best, attempts, total_iterations: total })
}
