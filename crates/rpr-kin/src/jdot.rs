//! The time derivative of the Jacobians, `Jdot(q, qd) = dJ/dt` along a motion with joint
//! velocity `qd`, from the analytic recursion (no finite differences).
//!
//! Joint i's axis `z_i` and axis point `p_i` are fixed in link i-1, whose angular velocity
//! is `ω_{i-1} = Σ_{j<i} J_ω,j qd_j`. A forward pass accumulates the velocity of link i-1
//! as (ω, v0), v0 being the velocity of the link point passing through the base origin,
//! so that a point p of the link moves at `v0 + ω × p`:
//!
//! ```text
//! ż_i = ω_{i-1} × z_i,     ṗ_i = v0_{i-1} + ω_{i-1} × p_i,     ṗ_e = J_v qd
//! revolute j:  ω += z_j qd_j,  v0 += (p_j × z_j) qd_j;     prismatic j:  v0 += z_j qd_j
//! ```
//!
//! and the columns follow by the product rule:
//!
//! ```text
//! revolute:  Jdot_i = [ ż_i × (p_e − p_i) + z_i × (ṗ_e − ṗ_i) ;  ż_i ]
//! prismatic: Jdot_i = [ ż_i ; 0 ]
//! ```
//!
//! This recursion was chosen over dual numbers because it reuses the frames of the
//! Jacobian pass and costs O(n) extra cross products with no generic re-evaluation.
//! The planar Jdot is the same recursion in the plane (ω a scalar, `z × v = (−v_y, v_x)`).
//! Units: the rows of Jdot qd are m/s² and rad/s² (planar: m/s², m/s², rad/s²).

use nalgebra::{Matrix3xX, Matrix6xX, Vector3};
use rpr_dh::{JointKind, Robot};

use crate::data::KinData;
use crate::error::{KinError, check_vec};
use crate::jacobian::{fill_jacobian, fill_planar_jacobian};
use crate::planar::perp;

/// `Jdot(q, qd)` of the geometric Jacobian (6 x dof), left in the `KinData` together with
/// `J(q)` (read it with [`KinData::jacobian`]). Allocates nothing.
///
/// ```
/// use rpr_kin::{KinData, jacobian_dot};
/// let robot = rpr_dh::Robot::report_arm();
/// let mut ws = KinData::new(&robot);
/// let jd = jacobian_dot(&robot, &mut ws, &[0.0, 2.0, 0.0], &[0.0, 1.0, 0.0]).unwrap();
/// // Sliding at 1 m/s lengthens the lever of joint 1: d/dt (z × (p_e − p_1)) = z × (0, −1, 0).
/// assert!((jd[(0, 0)] - 1.0).abs() < 1e-12 && jd[(1, 0)].abs() < 1e-12);
/// // Sliding turns no axis, so the angular rows stay zero.
/// assert!(jd.fixed_rows::<3>(3).abs().max() == 0.0);
/// ```
pub fn jacobian_dot<'w>(
    robot: &Robot,
    ws: &'w mut KinData,
    q: &[f64],
    qd: &[f64],
) -> Result<&'w Matrix6xX<f64>, KinError> {
    Ok(jacobian_and_dot(robot, ws, q, qd)?.1)
}

/// `J(q)` and `Jdot(q, qd)` of the geometric Jacobian in one pass. Allocates nothing.
pub fn jacobian_and_dot<'w>(
    robot: &Robot,
    ws: &'w mut KinData,
    q: &[f64],
    qd: &[f64],
) -> Result<(&'w Matrix6xX<f64>, &'w Matrix6xX<f64>), KinError> {
    ws.check(robot);
    check_vec("q", ws.dof, q)?;
    check_vec("qd", ws.dof, qd)?;
    fill_jacobian(ws, q);
    let n = ws.dof;
    let mut w = Vector3::zeros();
    let mut v0 = Vector3::zeros();
    for (i, &qdi) in qd.iter().enumerate() {
        let ax = ws.axes[i];
        ws.zdot[i] = w.cross(&ax.z);
        ws.pdot[i] = v0 + w.cross(&ax.p);
        match ws.rows.joints[i].kind {
            JointKind::Revolute => {
                w += ax.z * qdi;
                v0 += ax.p.cross(&ax.z) * qdi;
            }
            JointKind::Prismatic => v0 += ax.z * qdi,
        }
    }
    let pe = ws.frames[n].translation.vector;
    let pedot = v0 + w.cross(&pe);
    for i in 0..n {
        let ax = ws.axes[i];
        let zd = ws.zdot[i];
        let mut col = ws.j6dot.column_mut(i);
        match ws.rows.joints[i].kind {
            JointKind::Revolute => {
                let v = zd.cross(&(pe - ax.p)) + ax.z.cross(&(pedot - ws.pdot[i]));
                col.fixed_rows_mut::<3>(0).copy_from(&v);
                col.fixed_rows_mut::<3>(3).copy_from(&zd);
            }
            JointKind::Prismatic => {
                col.fixed_rows_mut::<3>(0).copy_from(&zd);
                col.fixed_rows_mut::<3>(3).fill(0.0);
            }
        }
    }
    Ok((&ws.j6, &ws.j6dot))
}

/// `Jdot(q, qd)` of the planar task Jacobian (3 x dof), left in the `KinData` together
/// with `J(q)` ([`KinData::planar_jacobian`]). Allocates nothing.
///
/// For a task-space motion x(t) the joint accelerations follow from
/// `qdd = J⁻¹ (xddot − Jdot qd)`; see [`planar_joint_rates`](crate::planar_joint_rates).
///
/// ```
/// use rpr_kin::{KinData, planar_jacobian_dot};
/// let robot = rpr_dh::Robot::report_arm();
/// let mut ws = KinData::new(&robot);
/// let jd = planar_jacobian_dot(&robot, &mut ws, &[0.2, 2.0, 0.1], &[1.0, 0.0, 0.0]).unwrap();
/// assert_eq!(jd.row(2).iter().filter(|v| **v != 0.0).count(), 0); // phi is linear in q
/// ```
pub fn planar_jacobian_dot<'w>(
    robot: &Robot,
    ws: &'w mut KinData,
    q: &[f64],
    qd: &[f64],
) -> Result<&'w Matrix3xX<f64>, KinError> {
    Ok(planar_jacobian_and_dot(robot, ws, q, qd)?.1)
}

/// The planar `J(q)` and `Jdot(q, qd)` in one pass. Allocates nothing.
pub fn planar_jacobian_and_dot<'w>(
    robot: &Robot,
    ws: &'w mut KinData,
    q: &[f64],
    qd: &[f64],
) -> Result<(&'w Matrix3xX<f64>, &'w Matrix3xX<f64>), KinError> {
    ws.check(robot);
    check_vec("q", ws.dof, q)?;
    check_vec("qd", ws.dof, qd)?;
    let pose = fill_planar_jacobian(ws, q)?;
    let model = ws.planar.as_ref().map_err(|_| unreachable_planar())?;
    let (mut w, mut v0) = (0.0, [0.0, 0.0]);
    for (i, j) in model.joints.iter().enumerate() {
        let c = ws.pc[i];
        let pc = perp(c);
        // velocity of the centre (revolute) or derivative of the direction (prismatic)
        ws.pcdot[i] = match j.kind {
            JointKind::Revolute => [v0[0] + w * pc[0], v0[1] + w * pc[1]],
            JointKind::Prismatic => [w * pc[0], w * pc[1]],
        };
        match j.kind {
            JointKind::Revolute => {
                let r = j.s * qd[i];
                w += r;
                v0 = [v0[0] - r * pc[0], v0[1] - r * pc[1]];
            }
            JointKind::Prismatic => v0 = [v0[0] + qd[i] * c[0], v0[1] + qd[i] * c[1]],
        }
    }
    let pp = perp([pose.x, pose.y]);
    let pdot = [v0[0] + w * pp[0], v0[1] + w * pp[1]];
    for (i, j) in model.joints.iter().enumerate() {
        let d = ws.pcdot[i];
        let col = match j.kind {
            JointKind::Revolute => {
                let r = perp([pdot[0] - d[0], pdot[1] - d[1]]);
                [j.s * r[0], j.s * r[1]]
            }
            JointKind::Prismatic => d,
        };
        ws.jpdot[(0, i)] = col[0];
        ws.jpdot[(1, i)] = col[1];
        ws.jpdot[(2, i)] = 0.0;
    }
    Ok((&ws.jp, &ws.jpdot))
}

fn unreachable_planar() -> KinError {
    // fill_planar_jacobian has already checked the planar model.
    KinError::Robot("internal: planar model vanished".into())
}
