//! The caller-owned kinematics data (Pinocchio's `Data`).

use nalgebra::{Matrix3xX, Matrix6xX, Vector3};
use rpr_dh::Robot;

use crate::forward::{Axis, Compiled, compile, fk_core};
use crate::ik::rpr::RprArm;
use crate::planar::PlanarModel;
use crate::pose::Pose;

/// Preallocated buffers and per-robot constants for forward kinematics, Jacobians, Jdot and
/// the closed-form inverse kinematics (as Pinocchio's `Data` for its `Model`).
///
/// Build it once with [`KinData::new`] from the robot it serves and reuse it: after that
/// the hot paths ([`forward_kinematics`](crate::forward_kinematics),
/// [`jacobian`](crate::jacobian), [`jacobian_dot`](crate::jacobian_dot),
/// [`planar_pose`](crate::planar_pose), [`planar_jacobian`](crate::planar_jacobian),
/// [`planar_jacobian_dot`](crate::planar_jacobian_dot),
/// [`ik_closed_form`](crate::ik_closed_form)) allocate nothing.
///
/// A `KinData` belongs to the robot it was made from. Passing another robot is a logic
/// error: a different number of joints is reported as [`KinError::Dimension`](crate::KinError),
/// and debug builds assert that the robot's DH placements are those it was built from.
#[derive(Debug, Clone)]
pub struct KinData {
    pub(crate) dof: usize,
    pub(crate) name: String,
    /// The motion chain's rows in hot-path form.
    pub(crate) rows: Compiled,
    /// Planar model, or why the arm is not planar.
    pub(crate) planar: Result<PlanarModel, String>,
    /// Recognised RPR structure, or why not.
    pub(crate) rpr: Result<RprArm, String>,
    pub(crate) frames: Vec<Pose>,
    pub(crate) axes: Vec<Axis>,
    pub(crate) zdot: Vec<Vector3<f64>>,
    pub(crate) pdot: Vec<Vector3<f64>>,
    pub(crate) j6: Matrix6xX<f64>,
    pub(crate) j6dot: Matrix6xX<f64>,
    pub(crate) jp: Matrix3xX<f64>,
    pub(crate) jpdot: Matrix3xX<f64>,
    /// Planar scratch: current joint centres / directions and their velocities.
    pub(crate) pc: Vec<[f64; 2]>,
    pub(crate) pcdot: Vec<[f64; 2]>,
    #[cfg(debug_assertions)]
    placements: Vec<rpr_dh::Placement>,
}

/// The plain form of the recursion as a function of its own, so that the general form's
/// code does not share (and crowd) its registers.
#[inline(never)]
fn fk_plain(rows: &Compiled, q: &[f64], frames: &mut [crate::Pose], axes: Option<&mut [Axis]>) {
    fk_core::<true>(rows, q, frames, axes);
}

impl KinData {
    /// Allocates every buffer for `robot` and precomputes its constant factors, its planar
    /// model (when [`Robot::is_planar`]) and its closed-form IK structure (when it is an RPR arm).
    pub fn new(robot: &Robot) -> KinData {
        let n = robot.dof();
        let rows = compile(robot);
        let planar = PlanarModel::new(robot);
        let rpr = RprArm::recognise_with(robot, &planar).map_err(|e| match e {
            crate::KinError::NotRpr { reason, .. } => reason,
            other => other.to_string(),
        });
        let planar = planar.map_err(|e| match e {
            crate::KinError::NotPlanar { reason, .. } => reason,
            other => other.to_string(),
        });
        KinData {
            dof: n,
            name: robot.name().to_string(),
            rows,
            planar,
            rpr,
            frames: vec![Pose::identity(); n + 1],
            axes: vec![Axis::default(); n],
            zdot: vec![Vector3::zeros(); n],
            pdot: vec![Vector3::zeros(); n],
            j6: Matrix6xX::zeros(n),
            j6dot: Matrix6xX::zeros(n),
            jp: Matrix3xX::zeros(n),
            jpdot: Matrix3xX::zeros(n),
            pc: vec![[0.0; 2]; n],
            pcdot: vec![[0.0; 2]; n],
            #[cfg(debug_assertions)]
            placements: robot.placements().to_vec(),
        }
    }

    /// The number of joints of the robot this data serves.
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// True when the robot is planar (see [`Robot::is_planar`]) and has a planar pose.
    pub fn is_planar(&self) -> bool {
        self.planar.is_ok()
    }

    /// The recognised RPR structure, when the closed-form inverse applies.
    pub fn rpr_arm(&self) -> Option<&RprArm> {
        self.rpr.as_ref().ok()
    }

    /// Why the closed-form RPR inverse does not apply (`None` when it does).
    pub fn rpr_rejection(&self) -> Option<&str> {
        self.rpr.as_ref().err().map(String::as_str)
    }

    /// The frames of the last forward-kinematics call (`dof() + 1` poses, the tool last),
    /// as left by [`forward_kinematics`](crate::forward_kinematics).
    pub fn frames(&self) -> &[Pose] {
        &self.frames
    }

    /// The geometric Jacobian of the last [`jacobian`](crate::jacobian) or
    /// [`jacobian_dot`](crate::jacobian_dot) call.
    pub fn jacobian(&self) -> &Matrix6xX<f64> {
        &self.j6
    }

    /// The planar Jacobian of the last [`planar_jacobian`](crate::planar_jacobian) or
    /// [`planar_jacobian_dot`](crate::planar_jacobian_dot) call.
    pub fn planar_jacobian(&self) -> &Matrix3xX<f64> {
        &self.jp
    }

    #[inline(always)]
    pub(crate) fn check(&self, robot: &Robot) {
        #[cfg(debug_assertions)]
        debug_assert!(
            robot.placements() == self.placements.as_slice(),
            "rpr-kin: a KinData built for robot {:?} was used with robot {:?}",
            self.name,
            robot.name()
        );
        let _ = robot;
    }

    /// FK into `frames` (and `axes` when asked).
    #[inline(always)]
    pub(crate) fn run_fk(&mut self, q: &[f64], with_axes: bool) {
        let axes = if with_axes { Some(self.axes.as_mut_slice()) } else { None };
        if self.rows.plain {
            fk_plain(&self.rows, q, &mut self.frames, axes);
        } else {
            fk_core::<false>(&self.rows, q, &mut self.frames, axes);
        }
    }

    pub(crate) fn planar_model(&self) -> Result<&PlanarModel, crate::KinError> {
        self.planar
            .as_ref()
            .map_err(|reason| crate::KinError::NotPlanar { robot: self.name.clone(), reason: reason.clone() })
    }
}
