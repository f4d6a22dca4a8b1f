//! # rpr-dyn
//!
//! Dynamics for rpr: RNEA, CRBA, Coriolis matrix, gravity, forward dynamics, energy, the RPR closed form, simulation.
//!
//! This crate is a skeleton; its issue fills it.
//!
//! ```
//! let robot = rpr_dh::Robot::report_arm();
//! assert_eq!(robot.dof(), 3);
//! ```
#![deny(missing_docs)]
