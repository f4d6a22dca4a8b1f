//! # rpr-traj
//!
//! Trajectories for rpr: time laws, via-point plans, task-space paths, exact conversion to joint space, scenario files.
//!
//! (Docs to be completed.)
#![deny(missing_docs)]

mod cubic;
mod error;
mod joint_space;
mod law;
mod limits;
mod linear;
mod motion;
mod path;
mod plan;
mod poly;
mod quintic;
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
pub use path::{Path, PathMotion};
pub use plan::{Plan, Profile, Via, Waypoint};
pub use poly::Poly;
pub use quintic::Quintic;
pub use sample::{DEFAULT_MAX_SAMPLES, SampleTime, SampleTimes};
pub use scenario::{DEFAULT_BLEND, Scenario};
pub use segment::Segment;
pub use trapezoid::Trapezoid;
