//! Allocating twins of the hot paths, for one-off calls (`X_alloc` beside `X`, the rule of
//! every rpr crate): each builds a [`KinData`] and returns owned results. In a loop,
//! build the `KinData` once and call `X` instead.
//!
//! ```
//! let robot = rpr_dh::Robot::report_arm();
//! let j = rpr_kin::planar_jacobian_alloc(&robot, &[0.0, 2.0, 0.0]).unwrap();
//! assert!((j.fixed_view::<3, 3>(0, 0).determinant() + 2.0).abs() < 1e-12);
//! ```

use nalgebra::{Matrix3xX, Matrix6xX};
use rpr_dh::Robot;

use crate::data::KinData;
use crate::error::KinError;
use crate::ik::rpr::RprSolution;
use crate::pose::PlanarPose;

/// [`crate::planar_pose`] without a `KinData`.
pub fn planar_pose_alloc(robot: &Robot, q: &[f64]) -> Result<PlanarPose, KinError> {
    crate::planar_pose(robot, &KinData::new(robot), q)
}

/// [`crate::jacobian`], allocating.
pub fn jacobian_alloc(robot: &Robot, q: &[f64]) -> Result<Matrix6xX<f64>, KinError> {
    Ok(crate::jacobian(robot, &mut KinData::new(robot), q)?.clone())
}

/// [`crate::jacobian_dot`], allocating.
pub fn jacobian_dot_alloc(robot: &Robot, q: &[f64], qd: &[f64]) -> Result<Matrix6xX<f64>, KinError> {
    Ok(crate::jacobian_dot(robot, &mut KinData::new(robot), q, qd)?.clone())
}

/// [`crate::planar_jacobian`], allocating.
pub fn planar_jacobian_alloc(robot: &Robot, q: &[f64]) -> Result<Matrix3xX<f64>, KinError> {
    Ok(crate::planar_jacobian(robot, &mut KinData::new(robot), q)?.clone())
}

/// [`crate::planar_jacobian_dot`], allocating.
pub fn planar_jacobian_dot_alloc(robot: &Robot, q: &[f64], qd: &[f64]) -> Result<Matrix3xX<f64>, KinError> {
    Ok(crate::planar_jacobian_dot(robot, &mut KinData::new(robot), q, qd)?.clone())
}

/// [`crate::ik_closed_form`] without a `KinData` (recognises the structure each call).
pub fn ik_closed_form_alloc(robot: &Robot, target: PlanarPose) -> Result<[RprSolution; 2], KinError> {
    crate::RprArm::recognise(robot)?.solve(target)
}
