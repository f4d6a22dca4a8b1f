//! # rpr-kin
//!
//! Kinematics for rpr: forward kinematics, Jacobians, Jdot, singularities, inverse kinematics (closed form and numeric), workspace.
//!
//! This crate is a skeleton; its issue fills it.
//!
//! ```
//! let robot = rpr_dh::Robot::report_arm();
//! assert_eq!(robot.dof(), 3);
//! ```
#![deny(missing_docs)]
