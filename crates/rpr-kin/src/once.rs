//! Allocating twins of the hot paths, for one-off calls: each builds a [`Workspace`] (and
//! returns owned results). In a loop, build the workspace once and call the functions at
//! the crate root instead.
//!
//! ```
//! use rpr_kin::once;
//! let robot = rpr_dh::Robot::report_arm();
//! let j = once::planar_jacobian(&robot, &[0.0, 2.0, 0.0]).unwrap();
//! assert!((j.fixed_view::<3, 3>(0, 0).determinant() + 2.0).abs() < 1e-12);
//! ```

use nalgebra::{Matrix3xX, Matrix6xX};
use rpr_dh::Robot;

use crate::error::KinError;
use crate::ik::rpr::RprSolution;
use crate::pose::{PlanarPose, Pose};
use crate::workspace::Workspace;

/// [`crate::forward_kinematics`], allocating: every joint frame and the tool (last).
pub fn forward_kinematics(robot: &Robot, q: &[f64]) -> Result<Vec<Pose>, KinError> {
    Ok(crate::forward_kinematics(robot, &mut Workspace::new(robot), q)?.to_vec())
}

/// [`crate::planar_pose`] without a workspace.
pub fn planar_pose(robot: &Robot, q: &[f64]) -> Result<PlanarPose, KinError> {
    crate::planar_pose(robot, &Workspace::new(robot), q)
}

/// [`crate::jacobian`], allocating.
pub fn jacobian(robot: &Robot, q: &[f64]) -> Result<Matrix6xX<f64>, KinError> {
    Ok(crate::jacobian(robot, &mut Workspace::new(robot), q)?.clone())
}

/// [`crate::jacobian_dot`], allocating.
pub fn jacobian_dot(robot: &Robot, q: &[f64], qd: &[f64]) -> Result<Matrix6xX<f64>, KinError> {
    Ok(crate::jacobian_dot(robot, &mut Workspace::new(robot), q, qd)?.clone())
}

/// [`crate::planar_jacobian`], allocating.
pub fn planar_jacobian(robot: &Robot, q: &[f64]) -> Result<Matrix3xX<f64>, KinError> {
    Ok(crate::planar_jacobian(robot, &mut Workspace::new(robot), q)?.clone())
}

/// [`crate::planar_jacobian_dot`], allocating.
pub fn planar_jacobian_dot(robot: &Robot, q: &[f64], qd: &[f64]) -> Result<Matrix3xX<f64>, KinError> {
    Ok(crate::planar_jacobian_dot(robot, &mut Workspace::new(robot), q, qd)?.clone())
}

/// [`crate::ik_closed_form`] without a workspace (recognises the structure each call).
pub fn ik_closed_form(robot: &Robot, target: PlanarPose) -> Result<[RprSolution; 2], KinError> {
    crate::RprArm::recognise(robot)?.solve(target)
}
