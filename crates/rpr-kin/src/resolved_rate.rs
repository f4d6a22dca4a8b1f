//! Task-space rates to joint rates for square planar arms (3 joints):
//! `qd = J⁻¹ xdot`, `qdd = J⁻¹ (xddot − Jdot qd)`, with the exact Jacobian and Jdot.

use nalgebra::{Matrix3, Vector3};
use rpr_dh::Robot;

use crate::data::KinData;
use crate::error::{KinError, check_vec};
use crate::jdot::planar_jacobian_and_dot;
use crate::singularity::SINGULAR_TOLERANCE;

/// Joint velocities and accelerations of a 3-joint planar arm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointRates {
    /// Joint velocities (rad/s or m/s).
    pub qd: [f64; 3],
    /// Joint accelerations (rad/s² or m/s²).
    pub qdd: [f64; 3],
}

/// The joint velocity and acceleration that give the planar task velocity `xd`
/// (m/s, m/s, rad/s) and acceleration `xdd` (m/s², m/s², rad/s²) at `q`, for a planar arm with
/// exactly 3 joints: `qd = J⁻¹ xd`, `qdd = J⁻¹ (xdd − Jdot(q, qd) qd)`. Allocates nothing.
///
/// J is singular when `|det J| ≤ SINGULAR_TOLERANCE · Π |column_i|` (Hadamard's bound, so
/// the test is scale-free); that is [`KinError::Singular`], not a NaN. For the report's arm
/// this is d2 = 0.
///
/// ```
/// use rpr_kin::{KinData, planar_joint_rates};
/// let robot = rpr_dh::Robot::report_arm();
/// let mut ws = KinData::new(&robot);
/// let r = planar_joint_rates(&robot, &mut ws, &[0.3, 2.0, 0.1], [0.0, 0.0, 1.0], [0.0; 3]).unwrap();
/// assert!(r.qd.iter().all(|v| v.is_finite()));
/// assert!(planar_joint_rates(&robot, &mut ws, &[0.3, 0.0, 0.1], [1.0, 0.0, 0.0], [0.0; 3]).is_err());
/// ```
pub fn planar_joint_rates(
    robot: &Robot,
    ws: &mut KinData,
    q: &[f64],
    xd: [f64; 3],
    xdd: [f64; 3],
) -> Result<JointRates, KinError> {
    if ws.dof != 3 {
        return Err(KinError::NotSquare { what: "planar_joint_rates", rows: 3, dof: ws.dof });
    }
    check_vec("xd", 3, &xd)?;
    check_vec("xdd", 3, &xdd)?;
    // J(q) first (qd is not known yet): Jdot with qd = 0 is only used for J.
    let zero = [0.0; 3];
    let (j, _) = planar_jacobian_and_dot(robot, ws, q, &zero)?;
    let j3: Matrix3<f64> = j.fixed_view::<3, 3>(0, 0).into_owned();
    let lu = j3.lu();
    let det = lu.determinant();
    let scale: f64 = (0..3).map(|c| j3.column(c).norm()).product();
    if det.is_nan() || det.abs() <= SINGULAR_TOLERANCE * scale {
        return Err(KinError::Singular {
            what: "planar Jacobian",
            q: q.to_vec(),
            sigma_min: det.abs(),
            tolerance: SINGULAR_TOLERANCE * scale,
        });
    }
    let singular =
        || KinError::Singular { what: "planar Jacobian", q: q.to_vec(), sigma_min: 0.0, tolerance: 0.0 };
    let qd = lu.solve(&Vector3::from(xd)).ok_or_else(singular)?;
    let (_, jd) = planar_jacobian_and_dot(robot, ws, q, qd.as_slice())?;
    let jd3: Matrix3<f64> = jd.fixed_view::<3, 3>(0, 0).into_owned();
    let qdd = lu.solve(&(Vector3::from(xdd) - jd3 * qd)).ok_or_else(singular)?;
    Ok(JointRates { qd: qd.into(), qdd: qdd.into() })
}
