//! From the reference motion to joint space, exactly, one sample at a time.
//!
//! **Task-space motions** (poses x, y, phi; a planar arm with 3 joints):
//!
//! ```text
//! q    = IK(x)                       (the scenario's branch, or the solution nearest the last sample)
//! qd   = J(q)⁻¹ xdot
//! qdd  = J(q)⁻¹ (xddot − Jdot(q, qd) qd)
//! ```
//!
//! IK is rpr-kin's closed form on RPR arms (such as the report's; allocation-free, every
//! branch) and its numeric solver on other planar arms (Levenberg–Marquardt from the previous
//! sample, so the solution is followed continuously; with restarts at the first sample;
//! this path allocates inside rpr-kin). J is the planar Jacobian and Jdot its exact time
//! derivative, from rpr-kin (never by
//! fitting polynomials to sampled angles, as the report did). Revolute angles are unwrapped
//! to stay within pi of the previous sample, so the joint path is continuous.
//!
//! **Joint-space motions**: q, qd, qdd are the plan's; the pose and its rates come from
//! forward kinematics, `xdot = J qd`, `xddot = J qdd + Jdot qd` (planar arms; for other arms
//! the pose is the tool's (x, y, yaw) and its rates are NaN).
//!
//! Then `tau = RNEA(q, qd, qdd)` (rpr-dyn).
//!
//! **Checks**, at every sample: the first sample whose pose is out of reach
//! ([`TrajError::Unreachable`]), within tolerance of a singularity (`|det J| <
//! singular_tolerance`, task space; [`TrajError::Singular`]; d2 = 0 for the report's arm) or
//! outside a joint's position limits ([`TrajError::JointLimit`]) stops the trajectory with
//! an error naming the time. Velocity and effort limits are warnings, collected per joint in
//! a [`LimitReport`].

use nalgebra::{Matrix3, Vector3};
use rpr_dh::{JointKind, Robot};
use rpr_dyn::DynData;
use rpr_kin::{IkTarget, KinData, KinError, NumericIkOptions, PlanarPose, RprBranch};

use crate::error::TrajError;
use crate::law::{Derivatives, Side};
use crate::limits::LimitReport;
use crate::motion::{Motion, Space};
use crate::sample::{DEFAULT_MAX_SAMPLES, SampleTime, SampleTimes};

/// Default `|det J|` below which a task-space sample counts as singular (m for the report's
/// arm, where det J = −d2).
pub const DEFAULT_SINGULAR_TOLERANCE: f64 = 1e-3;

/// Which inverse-kinematics solution to follow in task space.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum Branch {
    /// A closed-form branch of the RPR arm (`"d2+"`, `"d2-"`), held for the whole motion.
    Rpr(RprBranch),
    /// The first solution within the joint limits at the first sample, then at each sample
    /// the solution nearest the previous one.
    #[default]
    Nearest,
}

impl Branch {
    /// Parses `"d2+"`, `"d2-"` or `"nearest"`.
    pub fn parse(s: &str) -> Result<Branch, String> {
        if s.trim() == "nearest" {
            return Ok(Branch::Nearest);
        }
        s.parse::<RprBranch>().map(Branch::Rpr).map_err(|e| format!("{e}, or \"nearest\""))
    }

    /// The name in scenario files.
    pub fn name(&self) -> &'static str {
        match self {
            Branch::Rpr(b) => b.name(),
            Branch::Nearest => "nearest",
        }
    }
}

/// A reference motion with everything needed to sample it in joint space.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// The motion (waypoint plan or path).
    pub motion: Motion,
    /// Joint or task space.
    pub space: Space,
    /// IK branch (task space).
    pub branch: Branch,
    /// Sampling step, s.
    pub dt: f64,
    /// Cap on the number of samples ([`DEFAULT_MAX_SAMPLES`]).
    pub max_samples: u64,
    /// `|det J|` below which a task-space sample is singular ([`DEFAULT_SINGULAR_TOLERANCE`]).
    pub singular_tolerance: f64,
}

impl Trajectory {
    /// A trajectory with the default branch, cap and tolerance.
    pub fn new(motion: Motion, space: Space, dt: f64) -> Trajectory {
        Trajectory {
            motion,
            space,
            branch: Branch::Nearest,
            dt,
            max_samples: DEFAULT_MAX_SAMPLES,
            singular_tolerance: DEFAULT_SINGULAR_TOLERANCE,
        }
    }

    /// Sets the IK branch.
    pub fn with_branch(mut self, branch: Branch) -> Trajectory {
        self.branch = branch;
        self
    }
}

/// One joint-space sample.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// Time, s.
    pub t: f64,
    /// `None` where the motion is smooth; `Some(Left)` / `Some(Right)` for the two values at
    /// a time where the acceleration (or velocity) jumps.
    pub side: Option<Side>,
    /// Planar pose (x m, y m, phi rad).
    pub pose: [f64; 3],
    /// Its time derivative (m/s, m/s, rad/s).
    pub pose_vel: [f64; 3],
    /// Its second time derivative (m/s², m/s², rad/s²).
    pub pose_acc: [f64; 3],
    /// Joint positions (rad or m).
    pub q: Vec<f64>,
    /// Joint velocities (rad/s or m/s).
    pub qd: Vec<f64>,
    /// Joint accelerations (rad/s² or m/s²).
    pub qdd: Vec<f64>,
    /// Joint torques and forces (N m or N), RNEA.
    pub tau: Vec<f64>,
    /// det of the planar Jacobian (NaN unless the arm is planar with 3 joints).
    pub det_j: f64,
}

impl Sample {
    pub(crate) fn zeros(n: usize) -> Sample {
        Sample {
            t: 0.0,
            side: None,
            pose: [0.0; 3],
            pose_vel: [0.0; 3],
            pose_acc: [0.0; 3],
            q: vec![0.0; n],
            qd: vec![0.0; n],
            qdd: vec![0.0; n],
            tau: vec![0.0; n],
            det_j: f64::NAN,
        }
    }
}

/// Evaluates a [`Trajectory`] in joint space at any time, with caller-independent, reused
/// buffers: after [`JointEvaluator::new`] nothing allocates (errors aside).
#[derive(Debug)]
pub struct JointEvaluator<'a> {
    robot: &'a Robot,
    traj: &'a Trajectory,
    kin: KinData,
    dynws: DynData,
    reference: Derivatives,
    sample: Sample,
    have_prev: bool,
    prev_q: Vec<f64>,
    planar3: bool,
    planar: bool,
    revolute: Vec<bool>,
    limits: LimitReport,
    /// Closed-form IK (a recognised RPR arm) or the numeric solver.
    closed_form: bool,
    /// Numeric IK: restarts for the first sample, one start from the previous sample after.
    first_opts: NumericIkOptions,
    track_opts: NumericIkOptions,
}

fn kin(t: f64) -> impl Fn(KinError) -> TrajError {
    move |source| TrajError::Kinematics { t, source }
}

impl<'a> JointEvaluator<'a> {
    /// Prepares the buffers for `robot`.
    ///
    /// # Errors
    /// A motion whose axis count does not fit the space (joint: `robot.dof()`, task: 3), a
    /// task-space motion on an arm that is not planar with 3 joints.
    pub fn new(robot: &'a Robot, traj: &'a Trajectory) -> Result<JointEvaluator<'a>, TrajError> {
        let n = robot.dof();
        let planar = robot.is_planar();
        let planar3 = planar && n == 3;
        let dim = traj.motion.dim();
        match traj.space {
            Space::Joint if dim != n => {
                return Err(TrajError::Dimension {
                    what: "joint-space waypoints".into(),
                    expected: n,
                    got: dim,
                });
            }
            Space::Task if !planar3 => {
                return Err(TrajError::NotPlanar3 { robot: robot.name().to_string(), dof: n, planar });
            }
            Space::Task if dim != 3 => {
                return Err(TrajError::Dimension {
                    what: "task-space waypoints".into(),
                    expected: 3,
                    got: dim,
                });
            }
            _ => {}
        }
        let kin = KinData::new(robot);
        let closed_form = kin.rpr_arm().is_some();
        if let (Space::Task, Branch::Rpr(b), false) = (traj.space, traj.branch, closed_form) {
            return Err(TrajError::BranchNotApplicable {
                branch: b.name(),
                robot: robot.name().to_string(),
                reason: kin.rpr_rejection().unwrap_or("it is not an RPR arm").to_string(),
            });
        }
        let track_opts =
            NumericIkOptions { attempts: 1, initial: Some(vec![0.0; n]), ..NumericIkOptions::default() };
        Ok(JointEvaluator {
            robot,
            traj,
            kin,
            dynws: DynData::new(robot),
            reference: Derivatives::zeros(dim),
            sample: Sample::zeros(n),
            have_prev: false,
            prev_q: vec![0.0; n],
            planar3,
            planar,
            revolute: robot.joints().iter().map(|j| j.kind == JointKind::Revolute).collect(),
            limits: LimitReport::new(robot),
            closed_form,
            first_opts: NumericIkOptions::default(),
            track_opts,
        })
    }

    /// Forgets the previous sample (the next task-space sample picks its branch afresh).
    pub fn reset(&mut self) {
        self.have_prev = false;
    }

    /// The state carried from one sample to the next: whether there is a previous sample,
    /// and its joint positions (the branch choice and the unwrapping of revolute angles
    /// depend on them, nothing else does).
    pub(crate) fn carried(&self) -> (bool, &[f64]) {
        (self.have_prev, &self.prev_q)
    }

    /// Sets the carried state (see [`JointEvaluator::carried`]); allocates nothing.
    pub(crate) fn set_carried(&mut self, have_prev: bool, prev_q: &[f64]) {
        self.have_prev = have_prev;
        self.prev_q.copy_from_slice(prev_q);
    }

    /// True when a sample depends on the previous one through more than a discrete choice:
    /// numeric IK in task space starts from the previous solution, so its result moves with
    /// every bit of it. Closed-form IK and joint-space motions depend on the previous sample
    /// only through the branch picked and the multiple of 2 pi added to revolute angles.
    pub(crate) fn follows_continuously(&self) -> bool {
        self.traj.space == Space::Task && !self.closed_form
    }

    /// The robot and trajectory evaluated.
    pub(crate) fn parts(&self) -> (&'a Robot, &'a Trajectory) {
        (self.robot, self.traj)
    }

    /// The velocity and effort excesses recorded so far (by [`JointEvaluator::eval`]).
    pub fn limit_report(&self) -> &LimitReport {
        &self.limits
    }

    /// The sample at time `t` (s); `side` picks the one-sided value where the acceleration
    /// jumps (`None`: the right-hand one). Task-space samples follow the branch of the
    /// previous call (see [`Branch`]).
    ///
    /// # Errors
    /// `t` outside the motion; an unreachable pose, a singular Jacobian or a joint outside its
    /// position limits at `t`; a kinematics or dynamics error.
    pub fn eval(&mut self, t: f64, side: Option<Side>) -> Result<&Sample, TrajError> {
        self.traj.motion.eval_into(t, side.unwrap_or(Side::Right), &mut self.reference)?;
        self.sample.t = t;
        self.sample.side = side;
        let space = self.traj.space;
        let r = &self.reference;
        // Gate the reference motion first: IK and RNEA are never fed NaN or infinity.
        if let Some((k, i)) = first_non_finite(&[&r.pos, &r.vel, &r.acc]) {
            return Err(non_finite(self.robot, t, k, i, space == Space::Task));
        }
        match space {
            Space::Task => self.task_to_joint(t)?,
            Space::Joint => self.joint_to_task(t)?,
        }
        let s = &mut self.sample;
        // The finiteness gate: no NaN or infinity leaves the evaluator (huge or too fast
        // motions overflow here, not in the caller's output).
        if let Some((k, i)) = first_non_finite(&[&s.q, &s.qd, &s.qdd]) {
            return Err(non_finite(self.robot, t, k, i, false));
        }
        // The pose derivatives exist for planar arms only (NaN by design otherwise).
        let pose_groups: &[&[f64]] =
            if self.planar { &[&s.pose, &s.pose_vel, &s.pose_acc] } else { &[&s.pose] };
        if let Some((k, i)) = first_non_finite(pose_groups) {
            return Err(non_finite(self.robot, t, k, i, true));
        }
        if let Some((i, value, lower, upper)) = self.robot.first_out_of_limits(&s.q) {
            return Err(TrajError::JointLimit {
                t,
                joint: i + 1,
                name: self.robot.joint(i).name.clone(),
                value,
                lower,
                upper,
            });
        }
        let tau = rpr_dyn::rnea(self.robot, &mut self.dynws, &s.q, &s.qd, &s.qdd)
            .map_err(|source| TrajError::Dynamics { t, source })?;
        s.tau.copy_from_slice(tau);
        if let Some(i) = s.tau.iter().position(|x| !x.is_finite()) {
            let name = rpr_dh::text::quote(&self.robot.joint(i).name);
            let quantity = format!("tau{} (the torque or force of joint {} {name})", i + 1, i + 1);
            return Err(TrajError::NonFinite { t, quantity });
        }
        self.limits.record(t, &s.qd, &s.tau);
        self.prev_q.copy_from_slice(&s.q);
        self.have_prev = true;
        Ok(&self.sample)
    }

    fn task_to_joint(&mut self, t: f64) -> Result<(), TrajError> {
        let pose = [self.reference.pos[0], self.reference.pos[1], self.reference.pos[2]];
        let target = PlanarPose::new(pose[0], pose[1], pose[2]);
        if self.closed_form {
            self.closed_form_ik(t, pose, target)?;
        } else {
            self.numeric_ik(t, pose, target)?;
        }
        let r = &self.reference;
        let s = &mut self.sample;
        if self.have_prev {
            // Unwrap revolute angles to within pi of the previous sample: a continuous path.
            for i in 0..3 {
                if self.revolute[i] {
                    let k = ((self.prev_q[i] - s.q[i]) / std::f64::consts::TAU).round();
                    s.q[i] += k * std::f64::consts::TAU;
                }
            }
        }
        // qd = J^-1 xdot, qdd = J^-1 (xddot - Jdot qd).
        let j = rpr_kin::planar_jacobian(self.robot, &mut self.kin, &s.q).map_err(kin(t))?;
        let j3: Matrix3<f64> = j.fixed_view::<3, 3>(0, 0).into_owned();
        let lu = j3.lu();
        let det = lu.determinant();
        s.det_j = det;
        if det.is_nan() || det == 0.0 || det.abs() < self.traj.singular_tolerance {
            return Err(TrajError::Singular { t, det, tol: self.traj.singular_tolerance, q: s.q.clone() });
        }
        let singular = || TrajError::Singular { t, det, tol: self.traj.singular_tolerance, q: s.q.clone() };
        let xd = Vector3::new(r.vel[0], r.vel[1], r.vel[2]);
        let qd = lu.solve(&xd).ok_or_else(singular)?;
        let (_, jd) = rpr_kin::planar_jacobian_and_dot(self.robot, &mut self.kin, &s.q, qd.as_slice())
            .map_err(kin(t))?;
        let jd3: Matrix3<f64> = jd.fixed_view::<3, 3>(0, 0).into_owned();
        let xdd = Vector3::new(r.acc[0], r.acc[1], r.acc[2]);
        let qdd = lu.solve(&(xdd - jd3 * qd)).ok_or_else(singular)?;
        s.qd.copy_from_slice(qd.as_slice());
        s.qdd.copy_from_slice(qdd.as_slice());
        s.pose = pose;
        s.pose_vel = [r.vel[0], r.vel[1], r.vel[2]];
        s.pose_acc = [r.acc[0], r.acc[1], r.acc[2]];
        Ok(())
    }

    /// The closed-form RPR solution on the scenario's branch (or the nearest), into `sample.q`.
    fn closed_form_ik(&mut self, t: f64, pose: [f64; 3], target: PlanarPose) -> Result<(), TrajError> {
        let sols = rpr_kin::ik_closed_form(self.robot, &self.kin, target).map_err(|e| match e {
            // The pose is in the message already: give only the reason.
            KinError::Unreachable { distance, minimum, short, .. } => TrajError::Unreachable {
                t,
                pose,
                reason: format!(
                    "the wrist point is {} m from the base axis but must be at least {} m away ({} m short)",
                    rpr_dh::text::num(distance),
                    rpr_dh::text::num(minimum),
                    rpr_dh::text::num(short)
                ),
            },
            KinError::InfiniteSolutions { .. } => TrajError::Unreachable { t, pose, reason: e.to_string() },
            other => TrajError::Kinematics { t, source: other },
        })?;
        let pick = match (self.traj.branch, self.have_prev) {
            (Branch::Rpr(b), _) => sols.iter().position(|x| x.branch == b).unwrap_or(0),
            (Branch::Nearest, false) => sols.iter().position(|x| x.within_limits).unwrap_or(0),
            (Branch::Nearest, true) => {
                if self.distance(&sols[0].q) <= self.distance(&sols[1].q) {
                    0
                } else {
                    1
                }
            }
        };
        self.sample.q.copy_from_slice(&sols[pick].q);
        Ok(())
    }

    /// Numeric IK (rpr-kin's Levenberg-Marquardt) into `sample.q`: from the previous sample
    /// when there is one (so the branch is followed continuously), else with restarts, taking
    /// the first solution within the limits. Allocates inside rpr-kin.
    fn numeric_ik(&mut self, t: f64, pose: [f64; 3], target: PlanarPose) -> Result<(), TrajError> {
        let goal = IkTarget::Planar(target);
        let kin_err = |source| TrajError::Kinematics { t, source };
        if self.have_prev {
            if let Some(init) = self.track_opts.initial.as_mut() {
                init.copy_from_slice(&self.prev_q);
            }
            let r =
                rpr_kin::ik_numeric(self.robot, &mut self.kin, &goal, &self.track_opts).map_err(kin_err)?;
            if let Some(sol) = r.solutions.first() {
                self.sample.q.copy_from_slice(&sol.q);
                return Ok(());
            }
        }
        let r = rpr_kin::ik_numeric(self.robot, &mut self.kin, &goal, &self.first_opts).map_err(kin_err)?;
        let best = if self.have_prev {
            r.solutions.iter().min_by(|a, b| self.distance(&a.q).total_cmp(&self.distance(&b.q)))
        } else {
            r.solutions.iter().find(|s| s.within_limits).or(r.solutions.first())
        };
        match best {
            Some(sol) => {
                self.sample.q.copy_from_slice(&sol.q);
                Ok(())
            }
            None => Err(TrajError::Unreachable {
                t,
                pose,
                reason: format!(
                    "numeric IK found no solution in {} starts (best residual {}, tolerance {})",
                    r.attempts,
                    rpr_dh::text::num(r.best.residual),
                    rpr_dh::text::num(self.first_opts.tolerance)
                ),
            }),
        }
    }

    /// Squared joint-space distance to the previous sample (revolute differences wrapped).
    fn distance(&self, q: &[f64]) -> f64 {
        q.iter()
            .zip(&self.prev_q)
            .zip(&self.revolute)
            .map(|((a, b), &rev)| {
                let d = if rev { rpr_kin::wrap_angle(a - b) } else { a - b };
                d * d
            })
            .sum()
    }

    fn joint_to_task(&mut self, t: f64) -> Result<(), TrajError> {
        let r = &self.reference;
        let s = &mut self.sample;
        s.q.copy_from_slice(&r.pos);
        s.qd.copy_from_slice(&r.vel);
        s.qdd.copy_from_slice(&r.acc);
        if self.planar {
            let p = rpr_kin::planar_pose(self.robot, &self.kin, &s.q).map_err(kin(t))?;
            s.pose = [p.x, p.y, p.phi];
            let (j, jd) =
                rpr_kin::planar_jacobian_and_dot(self.robot, &mut self.kin, &s.q, &s.qd).map_err(kin(t))?;
            for row in 0..3 {
                let (mut v, mut a) = (0.0, 0.0);
                for c in 0..s.q.len() {
                    v += j[(row, c)] * s.qd[c];
                    a += j[(row, c)] * s.qdd[c] + jd[(row, c)] * s.qd[c];
                }
                s.pose_vel[row] = v;
                s.pose_acc[row] = a;
            }
            s.det_j = if self.planar3 { j.fixed_view::<3, 3>(0, 0).determinant() } else { f64::NAN };
        } else {
            let tp = rpr_kin::tool_pose(self.robot, &mut self.kin, &s.q).map_err(kin(t))?;
            let m = tp.rotation;
            s.pose = [tp.translation.x, tp.translation.y, m[(1, 0)].atan2(m[(0, 0)])];
            s.pose_vel = [f64::NAN; 3];
            s.pose_acc = [f64::NAN; 3];
            s.det_j = f64::NAN;
        }
        Ok(())
    }
}

/// Streams the joint-space samples of a [`Trajectory`] one at a time (flat memory for any
/// count; nothing allocates after [`Sampler::new`] unless a sample fails). On all cores,
/// with the same samples bit for bit: [`Sampler::for_each_par`], [`Sampler::collect_par`],
/// [`Sampler::fold_chunks_par`] (see [`crate::parallel`]).
///
/// ```
/// use rpr_traj::{Branch, Motion, Plan, Profile, Sampler, Space, Trajectory, Via, Waypoint};
/// use rpr_kin::RprBranch;
/// let robot = rpr_dh::Robot::report_arm();
/// let phi = std::f64::consts::FRAC_PI_2;
/// let plan = Plan::through(
///     &[Waypoint::new(0.0, [1.5, 2.0, phi]), Waypoint::new(1.0, [2.5, 2.0, phi]), Waypoint::new(2.0, [2.5, 2.5, phi])],
///     Profile::Cubic,
///     &Via::Stop,
/// )
/// .unwrap();
/// let traj = Trajectory::new(Motion::Plan(plan), Space::Task, 0.01).with_branch(Branch::Rpr(RprBranch::D2Plus));
/// let mut sampler = Sampler::new(&robot, &traj).unwrap();
/// assert_eq!(sampler.len(), 202); // 201 grid points and a second sample at the via point
/// let first = sampler.next_sample().unwrap().unwrap();
/// // PHYSICS.md: tau(0) = (11.499579, 16.403652, -2.4)
/// assert!((first.tau[0] - 11.499579).abs() < 1e-6 && (first.tau[2] + 2.4).abs() < 1e-6);
/// let report = sampler.for_each(|_| {}).unwrap();
/// assert!(report.is_clean());
/// ```
#[derive(Debug)]
pub struct Sampler<'a> {
    pub(crate) eval: JointEvaluator<'a>,
    pub(crate) times: SampleTimes,
    pub(crate) failed: bool,
}

impl<'a> Sampler<'a> {
    /// The sampler of `traj` on `robot`.
    ///
    /// # Errors
    /// A bad dt, too many samples, a motion that does not fit the robot.
    pub fn new(robot: &'a Robot, traj: &'a Trajectory) -> Result<Sampler<'a>, TrajError> {
        let times = SampleTimes::new(&traj.motion, traj.dt, Some(traj.max_samples))?;
        Ok(Sampler { eval: JointEvaluator::new(robot, traj)?, times, failed: false })
    }

    /// Samples left.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// True when no samples are left.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The next sample, `None` at the end. After an error, the sampler ends.
    #[allow(clippy::should_implement_trait)] // a lending iterator: the sample borrows the sampler
    pub fn next_sample(&mut self) -> Option<Result<&Sample, TrajError>> {
        if self.failed {
            return None;
        }
        let SampleTime { t, side } = self.times.next()?;
        match self.eval.eval(t, side) {
            Ok(_) => Some(Ok(&self.eval.sample)),
            Err(e) => {
                self.failed = true;
                Some(Err(e))
            }
        }
    }

    /// Calls `f` with every remaining sample, then returns the velocity and effort excesses.
    ///
    /// # Errors
    /// The first sample that fails (see [`JointEvaluator::eval`]).
    pub fn for_each(mut self, mut f: impl FnMut(&Sample)) -> Result<LimitReport, TrajError> {
        while let Some(s) = self.next_sample() {
            f(s?);
        }
        Ok(self.eval.limits)
    }

    /// The excesses recorded so far.
    pub fn limit_report(&self) -> &LimitReport {
        self.eval.limit_report()
    }
}

/// The first entry that is NaN or infinite: (which slice, which entry).
#[inline]
fn first_non_finite(groups: &[&[f64]]) -> Option<(usize, usize)> {
    groups.iter().enumerate().find_map(|(k, g)| g.iter().position(|x| !x.is_finite()).map(|i| (k, i)))
}

/// The [`TrajError::NonFinite`] of derivative `order` (0 position, 1 velocity, 2
/// acceleration) of entry `i`: of the pose (x, y, phi) when `pose`, else of joint `i`.
fn non_finite(robot: &Robot, t: f64, order: usize, i: usize, pose: bool) -> TrajError {
    let what = ["position", "velocity", "acceleration"][order.min(2)];
    let quantity = if pose || i >= robot.dof() {
        let axis = ["x", "y", "phi"][i.min(2)];
        let mark = ["", "dot", "ddot"][order.min(2)];
        format!("the tool pose's {axis}{mark} (the {what} of {axis})")
    } else {
        let col = ["q", "qd", "qdd"][order.min(2)];
        let name = rpr_dh::text::quote(&robot.joint(i).name);
        format!("{col}{} (the {what} of joint {} {name})", i + 1, i + 1)
    };
    TrajError::NonFinite { t, quantity }
}
