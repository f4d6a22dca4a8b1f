//! # rpr-traj — trajectories
//!
//! Time laws, multi-segment plans through via points, task-space paths, their exact
//! conversion to joint space (IK, `qd = J⁻¹ xdot`, `qdd = J⁻¹ (xddot − Jdot qd)` through
//! rpr-kin), joint torques along the way (RNEA through rpr-dyn), streaming sampling, and
//! scenario files.
//!
//! ```
//! use rpr_traj::{Sampler, Scenario, Side};
//! // The report's pick-and-place motion (configs/scenarios/pick-place.toml), on the built-in arm.
//! let scenario = Scenario::from_toml_str(r#"
//!     dt = 0.01
//!     branch = "d2+"
//!     [motion]
//!     space = "task"
//!     profile = "cubic"
//!     via = "stop"
//!     [[motion.waypoint]]
//!     t = 0.0
//!     at = [1.5, 2.0, "pi/2"]
//!     [[motion.waypoint]]
//!     t = 1.0
//!     at = [2.5, 2.0, "pi/2"]
//!     [[motion.waypoint]]
//!     t = 2.0
//!     at = [2.5, 2.5, "pi/2"]
//! "#).unwrap();
//! let mut sampler = Sampler::new(&scenario.robot, &scenario.trajectory).unwrap();
//! assert_eq!(sampler.len(), 202); // every 10 ms, and t = 1 twice (the acceleration jumps)
//! while let Some(sample) = sampler.next_sample() {
//!     let s = sample.unwrap();
//!     if s.t == 1.0 && s.side == Some(Side::Left) {
//!         // PHYSICS.md: tau(1⁻) = (65.319066 N m, -8.829891 N, 2.4 N m)
//!         assert!((s.tau[0] - 65.319066).abs() < 1e-6 && (s.tau[1] + 8.829891).abs() < 1e-6);
//!     }
//! }
//! ```
//!
//! ## Layers
//!
//! | layer | types | file |
//! |---|---|---|
//! | time laws (vector-valued, exact p, v, a, jerk at any t) | [`Cubic`], [`Quintic`], [`Trapezoid`], [`Linear`], [`Segment`]; trait [`TimeLaw`] | `cubic.rs`, `quintic.rs`, `trapezoid.rs`, `linear.rs` |
//! | plans through waypoints at given times | [`Plan`], [`Waypoint`], [`Profile`], [`Via`] | `plan.rs`, `spline.rs` (C2 spline, Thomas algorithm) |
//! | task-space paths | [`Path`] (line, circle, arc), [`PathMotion`] (path ∘ time law, chain rule) | `path.rs` |
//! | sample schedule | [`SampleTimes`], [`SampleTime`], [`DEFAULT_MAX_SAMPLES`] | `sample.rs` |
//! | joint space and torques | [`Trajectory`], [`Sampler`], [`JointEvaluator`], [`Sample`], [`Branch`], [`LimitReport`] | `joint_space.rs`, `limits.rs` |
//! | sampling on all cores | [`Sampler::for_each_par`], [`Sampler::collect_par`], [`Sampler::fold_chunks_par`], [`SAMPLE_CHUNK`] | `parallel.rs` |
//! | scenario files | [`Scenario`] | `scenario.rs` |
//!
//! Every evaluation writes into caller-owned buffers ([`Derivatives`], the sampler's
//! [`Sample`]): after [`Sampler::new`], producing samples allocates nothing (a test with a
//! counting allocator proves it), so `rpr traj` can stream 10^7 samples in flat memory.
//! The parallel sampler ([`parallel`]) splits the samples into fixed chunks on rayon's pool
//! and returns the serial samples bit for bit, allocating per call and block, never per
//! sample.
//!
//! ## Sampling
//!
//! Samples fall at `start + k dt`, plus every segment boundary and law breakpoint (a grid
//! point within 1e-6 dt of one is replaced by it). Where the velocity or acceleration jumps
//! (a `via = "stop"` boundary, a trapezoid's blend points) the time is sampled twice: first
//! [`Sample::side`] = `Some(Side::Left)` (the value at t⁻), then `Some(Side::Right)` (t⁺);
//! elsewhere `side` is `None`. The count is capped (default [`DEFAULT_MAX_SAMPLES`] = 10^8,
//! `max_samples` in a scenario): a larger schedule is an error when the sampler is built.
//!
//! ## Errors and warnings
//!
//! One error type, [`TrajError`]. Along a trajectory, the first sample that is unreachable
//! ([`TrajError::Unreachable`]), within `singular_tolerance` of a singularity (`|det J|`;
//! [`TrajError::Singular`]; d2 = 0 for the report's arm) or outside a joint's position limits
//! ([`TrajError::JointLimit`]) ends it with an error that names the time. Velocity and effort
//! limits are warnings: [`LimitReport`] lists, per joint, the samples over the limit, the
//! first and last time and the peak.
//!
//! ## Scenario files (TOML)
//!
//! ```toml
//! # configs/scenarios/pick-place.toml — the report's section 5
//! name = "pick and place"          # optional; the file stem when omitted
//! robot = "../rpr.toml"            # optional, relative to this file; the built-in arm
//!                                  # (rpr_dh::Robot::report_arm()) when omitted
//! dt = 0.01                        # s, required, > 0: sampling step (boundaries are always sampled)
//! branch = "d2+"                   # optional: "d2+" | "d2-" (closed-form RPR branch) | "nearest" (default)
//! max_samples = 100000000          # optional cap on the sample count (default 10^8)
//! singular_tolerance = 1e-3        # optional: |det J| below which a task-space sample is singular
//!
//! [motion]
//! space = "task"                   # "task": waypoints are poses [x m, y m, phi rad]
//!                                  # "joint": waypoints are q, one entry per joint
//! profile = "cubic"                # "cubic" | "quintic" | "trapezoid" | "linear"
//! via = "stop"                     # optional: "stop" (default; rest at every waypoint, the report)
//!                                  #         | "continuous" (C2 through the via points)
//! # blend = 0.25                   # trapezoid only: share of each segment spent accelerating,
//!                                  # (0, 0.5], default 1/3
//! # start_velocity = [0, 0, 0]     # continuous only: velocity at the first / last waypoint,
//! # end_velocity = [0, 0, 0]       # default zero
//! # max_velocity = [1, 1, 1]       # trapezoid only, both or neither: per-axis limits; each segment
//! # max_acceleration = [2, 2, 2]   # is then the fastest synchronised trapezoid within them, and
//!                                  # only the first waypoint has a `t` (optional, default 0)
//!
//! [[motion.waypoint]]              # at least two; times strictly increasing
//! t = 0.0                          # s
//! at = [1.5, 2.0, "pi/2"]
//!
//! [[motion.waypoint]]
//! t = 1.0
//! at = [2.5, 2.0, "pi/2"]
//!
//! [[motion.waypoint]]
//! t = 2.0
//! at = [2.5, 2.5, "pi/2"]
//! ```
//!
//! A path instead of waypoints (task space only), driven from s = 0 to 1 by `profile`
//! (`linear` is uniform speed; `cubic`, `quintic` and `trapezoid` start and end at rest):
//!
//! ```toml
//! [motion]
//! space = "task"
//! profile = "linear"
//! duration = 1.0                   # s, required with a path
//! start = 0.0                      # s, optional start time (default 0)
//! path = { kind = "circle", center = [1.5, 2.5], radius = 0.3, turns = 1.0, phi = "pi/2" }
//! # circle: center [x, y] m, radius m, turns (signed: negative is clockwise),
//! #         start_angle rad (optional, default 0: the point (cx + r, cy)), phi rad (held)
//! # arc:    center, radius, from_angle, to_angle (rad; the sign of the difference is the direction), phi
//! # line:   from = [x, y, phi], to = [x, y, phi] (phi interpolated)
//! ```
//!
//! Numbers may be written as TOML numbers or as strings: angles (phi, revolute joints, path
//! angles) accept expressions such as `"pi/2"`, `"-3*pi/4"`, `"90deg"`
//! ([`rpr_dh::parse_angle`]); lengths and times accept plain expressions (`"1/3"`,
//! [`rpr_dh::parse_number`]), without units. Unknown keys are errors. Every error names the
//! file, line and column, the field (waypoints are numbered from 1: `motion.waypoint[3].t`),
//! the value and the rule, e.g.
//!
//! ```text
//! pick.toml:12:5: field `motion.waypoint[3].t`: value 1 equals the previous waypoint's t = 1 s; that makes a zero-length segment
//! ```
//!
//! Profile and via combinations: `stop` goes with every profile (linear: C0, the velocity
//! jumps at waypoints; cubic and trapezoid: C1, the acceleration jumps; quintic: C2);
//! `continuous` needs `cubic` (the clamped C2 cubic spline) or `quintic` (quintic segments
//! through the spline's knot velocities and accelerations, zero acceleration at the ends).
//!
//! The shipped scenarios are the report's three motions: `configs/scenarios/fk-sweep.toml`
//! (joint space, linear: theta1 = pi/3 t, d2 = 2 + 3t, theta3 = pi/3 t on [0, 1]),
//! `ik-circle.toml` (the circle x = 1.5 + 0.3 cos 2 pi t, y = 2.5 + 0.3 sin 2 pi t, phi = pi/2,
//! uniform speed, 1 s) and `pick-place.toml` (above), each at dt = 0.01 s.
//!
//! ## Where this differs from the report
//!
//! The report fitted cubic polynomials to sampled joint angles and differentiated them to get
//! joint velocities and accelerations (its eqs. 38–40). Here they are exact: from the
//! Jacobian and its time derivative at every sample, so the torques at t = 1⁻ and 1⁺ are
//! PHYSICS.md's, to 1e-6.
#![deny(missing_docs)]

mod cubic;
mod error;
mod joint_space;
mod law;
mod limits;
mod linear;
mod motion;
pub mod parallel;
mod path;
mod plan;
mod poly;
mod quintic;
pub mod retime;
mod sample;
mod scenario;
mod segment;
mod spline;
mod trapezoid;

pub use cubic::Cubic;
pub use error::{LimitKind, ScenarioLocation, TrajError};
pub use joint_space::{Branch, DEFAULT_SINGULAR_TOLERANCE, JointEvaluator, Sample, Sampler, Trajectory};
pub use law::{Derivatives, Side, TimeLaw};
pub use limits::{LimitExcess, LimitReport};
pub use linear::Linear;
pub use motion::{Motion, Space};
pub use parallel::{BLOCK_CHUNKS, SAMPLE_CHUNK};
pub use path::{Path, PathMotion};
pub use plan::{Plan, Profile, Via, Waypoint};
pub use poly::Poly;
pub use quintic::Quintic;
pub use sample::{DEFAULT_MAX_SAMPLES, SampleTime, SampleTimes};
pub use scenario::{DEFAULT_BLEND, Scenario};
pub use segment::Segment;
pub use trapezoid::Trapezoid;
