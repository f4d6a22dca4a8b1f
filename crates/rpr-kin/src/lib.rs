//! # rpr-kin — kinematics of serial arms
//!
//! Forward kinematics (every joint frame and the tool), the geometric 6xN Jacobian and the
//! planar (x, y, phi) task Jacobian, their exact time derivatives Jdot(q, qd),
//! singularity measures, inverse kinematics (closed form with every branch for RPR arms,
//! numeric for any chain) and the reachable and dexterous workspace, for any chain of
//! revolute and prismatic joints described by an [`rpr_dh::Robot`].
//!
//! The robot is immutable; the hot paths take a caller-owned [`KinData`] built once per
//! robot and allocate nothing (as Pinocchio's `Model` / `Data`); each `X` has an allocating
//! twin `X_alloc` for one-off calls (the rule of every rpr crate). Units: m, rad, s.
//!
//! ```
//! use std::f64::consts::FRAC_PI_2;
//! use rpr_dh::Robot;
//! use rpr_kin::{PlanarPose, KinData, ik_closed_form, planar_jacobian, planar_pose};
//!
//! let robot = Robot::report_arm(); // the ME-452 RPR arm, q = (theta1, d2, theta3)
//! let mut ws = KinData::new(&robot);
//!
//! // Forward kinematics: q = (0, 2 m, 0) puts the tool at (1.6, -2.0) with phi = 0.
//! let p = planar_pose(&robot, &ws, &[0.0, 2.0, 0.0]).unwrap();
//! assert!((p.x - 1.6).abs() < 1e-12 && (p.y + 2.0).abs() < 1e-12 && p.phi == 0.0);
//!
//! // Inverse kinematics: both branches, d2+ and d2-, each checked against the limits.
//! let target = PlanarPose::new(1.5, 2.0, FRAC_PI_2);
//! let [plus, minus] = ik_closed_form(&robot, &ws, target).unwrap();
//! assert!((plus.q[0] - 1.8159855).abs() < 1e-7 && plus.within_limits);
//! assert!((minus.q[1] + 1.7464249).abs() < 1e-7);
//! for s in [plus, minus] {
//!     assert!(planar_pose(&robot, &ws, &s.q).unwrap().max_error(&target) < 1e-12);
//! }
//!
//! // The planar Jacobian: det J = -d2.
//! let j = planar_jacobian(&robot, &mut ws, &plus.q).unwrap();
//! assert!((j.fixed_view::<3, 3>(0, 0).determinant() + plus.q[1]).abs() < 1e-12);
//! ```
//!
//! Modules are named after their algorithm: [`forward_kinematics`] (`forward.rs`),
//! the planar model ([`planar_pose`], `planar.rs`), Jacobians (`jacobian.rs`), Jdot
//! (`jdot.rs`), singularities (`singularity.rs`), resolved rates (`resolved_rate.rs`),
//! the reachable and dexterous workspace ([`workspace_analysis`], `reachable.rs`,
//! `boundary.rs`), inverse kinematics ([`ik`]: `ik/rpr.rs`, `ik/numeric.rs`, one entry
//! point [`solve_ik`]); the hot paths take their sines, cosines and arctangents from
//! [`rpr_dh::trig`] (branch-free, tested against libm to a few 1e-16).
//!
//! ## Conventions
//!
//! * Frames: entry i of a frame list is `T(0, i+1)`, the frame after joint i+1's DH row;
//!   the last entry is the tool. Poses are [`Pose`] (`IsometryMatrix3`, rotation matrix).
//! * The geometric Jacobian's rows are `[v; ω]` of the tool point in the base frame.
//! * The planar pose's phi is the tool x axis's angle, continuous in q (not wrapped);
//!   inverse kinematics returns revolute angles in (−pi, pi].
//! * Errors are [`KinError`] values naming the vector, joint, value or limit; nothing
//!   panics on user input and nothing returns NaN for an unreachable or singular case.
#![deny(missing_docs)]

mod boundary;
mod data;
mod error;
mod forward;
pub mod ik;
mod jacobian;
mod jdot;
mod once;
mod planar;
mod pose;
mod reachable;
mod resolved_rate;
mod singularity;

pub use data::KinData;
pub use error::KinError;
pub use forward::{forward_kinematics, forward_kinematics_alloc, tool_pose, tool_pose_alloc};
pub use ik::numeric::{IkTarget, NumericIkOptions, NumericIkReport, NumericSolution, ik_numeric};
pub use ik::rpr::{RprArm, RprBranch, RprSolution, ik_closed_form};
pub use ik::{Branch, IkMethod, IkResult, IkSolution, solve_ik};
pub use jacobian::{jacobian, planar_jacobian};
pub use jdot::{jacobian_and_dot, jacobian_dot, planar_jacobian_and_dot, planar_jacobian_dot};
pub use once::{
    ik_closed_form_alloc, jacobian_alloc, jacobian_dot_alloc, planar_jacobian_alloc,
    planar_jacobian_dot_alloc, planar_pose_alloc,
};
pub use planar::planar_pose;
pub use pose::{PlanarPose, Pose, from_isometry, to_isometry, wrap_angle};
pub use reachable::{
    DexterityMethod, Region, SweepProgress, WorkspaceAnalysis, WorkspaceOptions, workspace_analysis,
    workspace_analysis_with_progress, workspace_min_samples,
};
pub use resolved_rate::{JointRates, planar_joint_rates};
pub use singularity::{
    SINGULAR_TOLERANCE, Singularity, condition_number, manipulability, planar_singularity, singularity,
    spatial_singularity,
};
