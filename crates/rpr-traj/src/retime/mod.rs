//! Time-optimal motion along a path under torque, velocity and acceleration limits
//! (TOPP-RA: time-optimal path parameterisation by reachability analysis, Pham & Pham,
//! *A New Approach to Time-Optimal Path Parameterization Based on Reachability Analysis*,
//! IEEE T-RO 2018).
//!
//! Given a geometric path `q(s)`, `s in [0, 1]` ([`GeometricPath`]: a task-space path
//! converted through IK, or a joint-space one), [`retime`] finds the fastest `s(t)` that
//! starts and ends at rest and keeps, for every joint i,
//! `|tau_i| <= effort_i`, `|qd_i| <= velocity_i` (the robot's [`rpr_dh::Limits`]) and,
//! optionally, `|qdd_i| <= acceleration_i`.
//!
//! ```
//! use rpr_traj::{Scenario, retime::{GeometricPath, RetimeOptions, Spacing, retime}};
//! let scenario = Scenario::from_file(concat!(env!("CARGO_MANIFEST_DIR"), "/../../configs/scenarios/pick-place.toml")).unwrap();
//! let path = GeometricPath::from_scenario(&scenario, Spacing::Length).unwrap();
//! assert_eq!(path.junctions().len(), 1); // the corner at the via point: stop there
//! let options = RetimeOptions { stages: 200, ..RetimeOptions::default() };
//! let fast = retime(&scenario.robot, &path, &options).unwrap();
//! assert!(fast.duration < 2.0); // the report's motion takes 2 s
//! for g in &fast.grid {
//!     for (i, joint) in scenario.robot.joints().iter().enumerate() {
//!         assert!(g.tau[i].abs() <= joint.limits.effort * (1.0 + 1e-9));
//!         assert!(g.qd[i].abs() <= joint.limits.velocity * (1.0 + 1e-9));
//!     }
//! }
//! ```
//!
//! ## The dynamics along the path
//!
//! With `qd = q' sd` and `qdd = q' sdd + q'' sd²` (`'` = d/ds, `sd = ds/dt`), the
//! torques `tau = M(q) qdd + C(q, qd) qd + G(q)` are linear in `u = sdd` and `x = sd²`:
//!
//! ```text
//! tau(s) = a(s) u + b(s) x + c(s),
//! a = M(q) q'                       = RNEA(q, 0, q') − G(q)
//! b = M(q) q'' + C(q, q') q'        = RNEA(q, q', q'') − G(q) − F(q')
//! c = G(q) + F(q')                  = G(q) + fc sign(q')
//! ```
//!
//! (C is quadratic in the velocity, so `C(q, q' sd) q' sd = x C(q, q') q'`.) With the
//! joints' armature and friction (`rpr_dyn::drive`), `M` has the armature on its diagonal
//! and the Coulomb friction `F = fc sign(q' sd) = fc sign(q')` (sd > 0) joins `c`; viscous
//! friction `b q' sd` is linear in `sd`, not of this form, and a robot with it is refused
//! ([`RetimeError::BadPath`]). Three RNEA
//! passes per grid point (rpr-dyn), with `q'`, `q''` exact from the path
//! ([`GeometricPath`]: `q' = J⁻¹ x'`, `q'' = J⁻¹ (x'' − Jdot(q, q') q')` for task paths),
//! never finite differences. Velocity limits are `x <= min_i (v_i / |q'_i|)²`;
//! acceleration limits are `|q'_i u + q''_i x| <= A_i`.
//!
//! ## The algorithm
//!
//! The path is split at its junctions (corners, where q'(s) jumps and the motion must
//! stop) into pieces; each piece gets a share of the `stages` by its length in s (at least
//! 2) on a uniform grid `s_0 < … < s_N`, `Δ = s_{k+1} − s_k`. Over a stage `u` is constant,
//! so `x_{k+1} = x_k + 2 Δ u_k` exactly. Stage k's constraints are linear in `(u_k, x_k)`:
//! the torque, acceleration and velocity limits at `s_k` and (with
//! [`Discretization::Interpolation`], the default) also at `s_{k+1}` with
//! `x_{k+1} = x_k + 2 Δ u_k` substituted, so the limits hold at every grid point whichever
//! neighbouring stage's u is used there.
//!
//! 1. **Backward pass** (controllable sets): `K_N = {0}` (rest at the end);
//!    `K_k = {x_k >= 0 : some u_k satisfies stage k and x_k + 2 Δ u_k ∈ K_{k+1}}`.
//!    Each `K_k` is an interval, the two optima of a 2-variable LP.
//! 2. **Forward pass** (greedy): `x_0 = 0`; at each stage the largest `u_k` that keeps
//!    stage k's limits and lands in `K_{k+1}`. `0 ∈ K_0` guarantees the pass never gets
//!    stuck; when `0 ∉ K_0` or some `K_k` is empty the path is infeasible.
//! 3. **Time**: `t_{k+1} = t_k + 2 Δ / (sd_k + sd_{k+1})` (exact for constant u).
//!
//! Every LP has two variables and is solved **in closed form** by Fourier–Motzkin
//! elimination of u (`lp.rs`): the feasible x form an interval whose ends pair-wise
//! combinations of the constraint rows give directly; no LP crate is used. For the
//! figures, the reachable sets (forward from `{0}`) and the maximal velocity curve (MVC:
//! the largest `sd` at which some `sdd` is feasible, from all limits, from the torques
//! alone, and from the velocity limits alone) come out of the same routine.
//!
//! The result ([`Retimed`]) holds the grid points ([`GridPoint`]: s, t, sd, sdd, q, qd,
//! qdd, tau, the limit curves, the sets, and which constraint is active) and samples at a
//! uniform dt ([`RetimedSample`], from [`RetimedEvaluator`]: within a stage s(t) is the
//! exact quadratic of constant u, and tau is RNEA of the resulting state). Between grid
//! points the limits are not enforced; a finer grid tightens them.
//!
//! ## Errors
//!
//! [`RetimeError`]: an infeasible path (the position s, the pose and q, the joint, its
//! effort limit and its gravity torque there: gravity alone may exceed the limit, e.g. a
//! holding torque above `effort` at a rest point), a joint with a zero velocity limit that
//! moves along the path, a path whose speed nothing limits, an IK or dynamics failure at s.
//!
//! [`uniform_time_scaling`] finds, for comparison, the fastest uniform time scaling
//! `t -> k t` of an existing trajectory within the same limits.

mod lp;
mod path;
mod scaling;
mod topp;

use rpr_dh::text::{num, quote};
use rpr_dyn::DynError;

use crate::error::{TrajError, nums};

pub use path::{GeometricPath, Spacing};
pub use scaling::{UniformScaling, uniform_time_scaling};
pub use topp::{RetimedEvaluator, retime};

/// Where the limits of a stage are imposed (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum Discretization {
    /// At `s_k` only (TOPP-RA's collocation scheme).
    Collocation,
    /// At `s_k` and at `s_{k+1}` (first-order interpolation): the limits hold at every grid
    /// point with both neighbouring stages' accelerations.
    #[default]
    Interpolation,
}

/// Options of [`retime`].
#[derive(Debug, Clone, PartialEq)]
pub struct RetimeOptions {
    /// Number of stages over the whole path (>= 2; each piece gets at least 2).
    pub stages: usize,
    /// Step of the uniform samples, s; `None`: grid points only.
    pub dt: Option<f64>,
    /// Optional acceleration limits, one per joint (rad/s² or m/s²; infinite: none).
    pub acceleration: Option<Vec<f64>>,
    /// Where a stage's limits apply.
    pub discretization: Discretization,
    /// Cap on the number of uniform samples.
    pub max_samples: usize,
    /// Cap on `stages` (default [`MAX_STAGES`]): memory grows by about `0.6 + 0.05 n` kB
    /// per stage for `n` joints (the grid points with their state), time by three RNEA
    /// passes and a few 2-variable LPs per stage.
    pub max_stages: usize,
}

/// The default cap on the stages of [`retime`] (10^5: about 70 MB for a 3-joint arm;
/// TOPP-RA converges long before, a few hundred to a few thousand stages are typical).
pub const MAX_STAGES: usize = 100_000;

impl Default for RetimeOptions {
    /// 400 stages, samples every 10 ms, no acceleration limits, interpolation, at most 10^7
    /// samples and [`MAX_STAGES`] stages.
    fn default() -> Self {
        RetimeOptions {
            stages: 400,
            dt: Some(0.01),
            acceleration: None,
            discretization: Discretization::Interpolation,
            max_samples: 10_000_000,
            max_stages: MAX_STAGES,
        }
    }
}

/// The constraint that limits a stage of the time-optimal motion (serialises as
/// `{"kind": "effort", "joint": 0, "upper": true}` and so on).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
#[non_exhaustive]
pub enum ActiveConstraint {
    /// A torque or force at its limit (`joint` 0-based; `upper`: at `+effort`, else `−effort`).
    Effort {
        /// 0-based joint index.
        joint: usize,
        /// True at `+effort`.
        upper: bool,
    },
    /// A joint velocity at its limit.
    Velocity {
        /// 0-based joint index.
        joint: usize,
    },
    /// A joint acceleration at its limit.
    Acceleration {
        /// 0-based joint index.
        joint: usize,
    },
    /// No limit of this stage binds; the speed is held by the controllable set (the need
    /// to brake later).
    Controllable,
    /// The end of a piece: at rest.
    Rest,
}

impl ActiveConstraint {
    /// A short name: `effort`, `velocity`, `acceleration`, `controllable`, `rest`.
    pub fn name(&self) -> &'static str {
        match self {
            ActiveConstraint::Effort { .. } => "effort",
            ActiveConstraint::Velocity { .. } => "velocity",
            ActiveConstraint::Acceleration { .. } => "acceleration",
            ActiveConstraint::Controllable => "controllable",
            ActiveConstraint::Rest => "rest",
        }
    }

    /// The joint concerned (0-based), if any.
    pub fn joint(&self) -> Option<usize> {
        match *self {
            ActiveConstraint::Effort { joint, .. }
            | ActiveConstraint::Velocity { joint }
            | ActiveConstraint::Acceleration { joint } => Some(joint),
            _ => None,
        }
    }
}

/// One grid point of the retimed motion: the phase-plane profile and the state there.
///
/// Path velocities `sd` are in 1/s (s is dimensionless), `sdd` in 1/s². At a junction the
/// point appears twice (end of one piece, start of the next), with the one-sided q'.
/// Serialisable (infinite curve values become `null` in JSON).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct GridPoint {
    /// Path position.
    pub s: f64,
    /// The piece (between junctions) it belongs to.
    pub piece: usize,
    /// Time, s.
    pub t: f64,
    /// ds/dt.
    pub sd: f64,
    /// d²s/dt² of the stage that starts here (the last point of a piece: of the stage
    /// that ends here).
    pub sdd: f64,
    /// The pose (x m, y m, phi rad) for planar arms.
    pub pose: [f64; 3],
    /// Joint positions.
    pub q: Vec<f64>,
    /// dq/ds.
    pub dq: Vec<f64>,
    /// d²q/ds².
    pub ddq: Vec<f64>,
    /// Joint velocities `q' sd`.
    pub qd: Vec<f64>,
    /// Joint accelerations `q' sdd + q'' sd²`.
    pub qdd: Vec<f64>,
    /// Joint torques and forces `a sdd + b sd² + c` (= RNEA(q, qd, qdd)).
    pub tau: Vec<f64>,
    /// The velocity-limit curve: `min_i v_i / |q'_i|` (infinite when no joint limits it).
    pub sd_velocity: f64,
    /// The torque-limit curve: the largest sd at which some sdd keeps every
    /// `|tau_i| <= effort_i` (infinite when unbounded).
    pub sd_torque: f64,
    /// The MVC: the largest sd at which some sdd keeps every limit of this point.
    pub sd_mvc: f64,
    /// The controllable set `[sd_lo, sd_hi]` (backward pass).
    pub controllable: [f64; 2],
    /// The reachable set `[sd_lo, sd_hi]` from rest at the piece's start (NaN if empty).
    pub reachable: [f64; 2],
    /// The constraint that binds at this stage.
    pub active: ActiveConstraint,
}

/// A uniform-time sample of the retimed motion.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RetimedSample {
    /// Time, s.
    pub t: f64,
    /// Path position.
    pub s: f64,
    /// ds/dt, 1/s.
    pub sd: f64,
    /// d²s/dt², 1/s².
    pub sdd: f64,
    /// The pose (x m, y m, phi rad) for planar arms.
    pub pose: [f64; 3],
    /// Joint positions.
    pub q: Vec<f64>,
    /// Joint velocities.
    pub qd: Vec<f64>,
    /// Joint accelerations.
    pub qdd: Vec<f64>,
    /// Joint torques and forces (RNEA).
    pub tau: Vec<f64>,
}

/// One piece of the path (between junctions) as retimed.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Piece {
    /// `[s_start, s_end]`.
    pub s: [f64; 2],
    /// `[t_start, t_end]`, s.
    pub t: [f64; 2],
    /// Number of stages.
    pub stages: usize,
    /// Index of its first grid point in [`Retimed::grid`].
    pub first: usize,
}

/// The time-optimal motion along a path ([`retime`]). Serialisable without the path.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Retimed {
    /// Total time, s.
    pub duration: f64,
    /// The grid points, in order (junction points twice).
    pub grid: Vec<GridPoint>,
    /// Samples at the uniform `dt` of the options (and at the end), empty without `dt`.
    pub samples: Vec<RetimedSample>,
    /// The pieces.
    pub pieces: Vec<Piece>,
    /// The path (kept to evaluate the motion at any time, [`Retimed::evaluator`]).
    #[serde(skip)]
    pub path: GeometricPath,
}

/// What can go wrong while retiming.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RetimeError {
    /// Building the path or its trajectory.
    #[error(transparent)]
    Traj(#[from] TrajError),
    /// A bad path description.
    #[error("{what}: {rule}")]
    BadPath {
        /// What is wrong.
        what: String,
        /// The rule.
        rule: &'static str,
    },
    /// The path cannot be evaluated at s (unreachable pose, singular Jacobian, joint limit;
    /// the inner error's t is the path's own parameter).
    #[error("the path at s = {}: {source}", num(*s))]
    Path {
        /// Path position.
        s: f64,
        /// The cause.
        source: TrajError,
    },
    /// The dynamics failed at s.
    #[error("dynamics at path position s = {}: {source}", num(*s))]
    Dynamics {
        /// Path position.
        s: f64,
        /// The cause.
        source: DynError,
    },
    /// No motion along the path keeps the effort limits at s.
    #[error(
        "the path is infeasible at s = {} (pose ({}, {}, {}), q = {}): joint {joint} {} cannot stay within its effort limit {} ({reason}; its gravity torque there is {})",
        num(*s), num(pose[0]), num(pose[1]), num(pose[2]), nums(q), quote(name), num(*effort), num(*gravity)
    )]
    Infeasible {
        /// Path position.
        s: f64,
        /// The pose there (x m, y m, phi rad).
        pose: [f64; 3],
        /// The joint positions there.
        q: Vec<f64>,
        /// 1-based joint number.
        joint: usize,
        /// Joint name.
        name: String,
        /// The joint's effort limit (N m or N).
        effort: f64,
        /// Its gravity torque `G_i(q)` there.
        gravity: f64,
        /// Why: gravity alone exceeds the limit, or no speed satisfies it.
        reason: &'static str,
    },
    /// A joint with a zero velocity limit moves along the path.
    #[error(
        "joint {joint} {} has velocity limit 0 but moves along the path at s = {} (pose ({}, {}, {}), dq/ds = {}): the path cannot be traversed",
        quote(name), num(*s), num(pose[0]), num(pose[1]), num(pose[2]), num(*rate)
    )]
    ZeroVelocity {
        /// Path position.
        s: f64,
        /// The pose there.
        pose: [f64; 3],
        /// 1-based joint number.
        joint: usize,
        /// Joint name.
        name: String,
        /// dq_i/ds there.
        rate: f64,
    },
    /// Nothing bounds the path speed (no finite effort or velocity limit acts).
    #[error(
        "nothing limits the speed at path position s = {}: give the joints finite velocity or effort limits",
        num(*s)
    )]
    Unbounded {
        /// Path position.
        s: f64,
    },
    /// The greedy motion stands still over a stage (both ends at rest inside a piece).
    #[error("the motion stalls at path position s = {} (pose ({}, {}, {})): no speed is allowed there", num(*s), num(pose[0]), num(pose[1]), num(pose[2]))]
    Stalled {
        /// Path position.
        s: f64,
        /// The pose there.
        pose: [f64; 3],
    },
    /// A bad option.
    #[error("option `{name}` is {}: {rule}", num(*value))]
    BadOption {
        /// The option.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The rule.
        rule: &'static str,
    },
    /// More stages than the cap [`RetimeOptions::max_stages`].
    #[error("{stages} stages exceed the cap of {max} stages")]
    TooManyStages {
        /// Stages asked for.
        stages: usize,
        /// The cap.
        max: usize,
    },
    /// Too many uniform samples.
    #[error("{count} samples at dt = {dt} s over {duration} s exceed the cap of {max}")]
    TooManySamples {
        /// Samples needed.
        count: f64,
        /// Step, s.
        dt: f64,
        /// Duration, s.
        duration: f64,
        /// The cap.
        max: usize,
    },
}
