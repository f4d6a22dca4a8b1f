//! # rpr-traj
//!
//! Trajectories for rpr: time laws, via-point plans, task-space paths, exact conversion to joint space, scenario files.
//!
//! This crate is a skeleton; its issue fills it.
//!
//! ```
//! let robot = rpr_dh::Robot::report_arm();
//! assert_eq!(robot.dof(), 3);
//! ```
#![deny(missing_docs)]
