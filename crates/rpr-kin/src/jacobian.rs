//! Jacobians: the geometric 6xN Jacobian of any chain and the 3xN planar task Jacobian.
//!
//! **Geometric Jacobian** (base frame; Siciliano et al., *Robotics*, sec. 3.1.3). With
//! `z_i` the unit axis of joint i and `p_i` a point on it (the origin of its axis frame
//! `T(0, i-1) · pre_i`, see [`forward`](crate::forward_kinematics)) and `p_e` the tool point:
//!
//! ```text
//! revolute:  J_i = [ z_i × (p_e − p_i) ;  z_i ]      prismatic:  J_i = [ z_i ; 0 ]
//! ```
//!
//! Rows 0..3 are the linear velocity of the tool point (m/s per unit joint rate), rows
//! 3..6 the angular velocity of the tool (rad/s), so `[v; ω] = J(q) qd`. This is the same
//! for both DH conventions because the axis frame is taken from the joint's [`Placement`](rpr_dh::Placement).
//!
//! **Planar Jacobian** of (x, y, phi) for planar arms: with the current joint centres
//! `c_i(q)` and directions `u_i(q)` of the planar model ([`planar_pose`](crate::planar_pose)),
//!
//! ```text
//! revolute:  J_i = [ s_i · z × (p − c_i) ;  s_i ]     prismatic:  J_i = [ u_i ; 0 ]
//! ```
//!
//! which equals rows (0, 1, 5) of the geometric Jacobian. For the report's arm
//! `det J = −d2` (PHYSICS.md).

use nalgebra::{Matrix3xX, Matrix6xX};
use rpr_dh::{JointKind, Robot};

use crate::data::KinData;
use crate::error::{KinError, check_vec};
use crate::planar::perp;

/// The geometric Jacobian at `q` (6 x dof, rows `[v; ω]` of the tool in the base frame,
/// see the module docs), left in the `KinData`. Allocates nothing.
///
/// ```
/// use rpr_kin::{KinData, jacobian};
/// let robot = rpr_dh::Robot::report_arm();
/// let mut ws = KinData::new(&robot);
/// let j = jacobian(&robot, &mut ws, &[0.0, 2.0, 0.0]).unwrap();
/// // The prismatic joint slides the tool along -y at theta1 = 0.
/// assert!((j[(1, 1)] + 1.0).abs() < 1e-12);
/// ```
pub fn jacobian<'w>(robot: &Robot, ws: &'w mut KinData, q: &[f64]) -> Result<&'w Matrix6xX<f64>, KinError> {
    ws.check(robot);
    check_vec("q", ws.dof, q)?;
    fill_jacobian(ws, q);
    Ok(&ws.j6)
}

/// FK with axes, then the columns of J into `ws.j6`.
pub(crate) fn fill_jacobian(ws: &mut KinData, q: &[f64]) {
    ws.run_fk(q, true);
    let pe = ws.frames[ws.dof].translation.vector;
    for i in 0..ws.dof {
        let ax = ws.axes[i];
        let mut col = ws.j6.column_mut(i);
        match ws.rows.joints[i].kind {
            JointKind::Revolute => {
                let v = ax.z.cross(&(pe - ax.p));
                col.fixed_rows_mut::<3>(0).copy_from(&v);
                col.fixed_rows_mut::<3>(3).copy_from(&ax.z);
            }
            JointKind::Prismatic => {
                col.fixed_rows_mut::<3>(0).copy_from(&ax.z);
                col.fixed_rows_mut::<3>(3).fill(0.0);
            }
        }
    }
}

/// The planar task Jacobian `d(x, y, phi)/dq` (3 x dof) at `q`, left in the `KinData`.
/// Allocates nothing.
///
/// Errors: [`KinError::NotPlanar`] for an arm that is not planar (never a wrong answer),
/// [`KinError::Dimension`], [`KinError::NotFinite`].
///
/// ```
/// use rpr_kin::{KinData, planar_jacobian};
/// let robot = rpr_dh::Robot::report_arm();
/// let mut ws = KinData::new(&robot);
/// let j = planar_jacobian(&robot, &mut ws, &[0.3, 1.7, -0.4]).unwrap();
/// let det = j.fixed_view::<3, 3>(0, 0).determinant();
/// assert!((det + 1.7).abs() < 1e-12); // det J = -d2
/// ```
pub fn planar_jacobian<'w>(
    robot: &Robot,
    ws: &'w mut KinData,
    q: &[f64],
) -> Result<&'w Matrix3xX<f64>, KinError> {
    ws.check(robot);
    check_vec("q", ws.dof, q)?;
    fill_planar_jacobian(ws, q)?;
    Ok(&ws.jp)
}

/// The planar pose and Jacobian into `ws.jp`, current centres into `ws.pc`.
pub(crate) fn fill_planar_jacobian(ws: &mut KinData, q: &[f64]) -> Result<crate::PlanarPose, KinError> {
    let model = match &ws.planar {
        Ok(m) => m,
        Err(reason) => return Err(KinError::NotPlanar { robot: ws.name.clone(), reason: reason.clone() }),
    };
    let pose = model.eval(q, Some(&mut ws.pc));
    let p = [pose.x, pose.y];
    for (i, j) in model.joints.iter().enumerate() {
        let c = ws.pc[i];
        let col = match j.kind {
            JointKind::Revolute => {
                let r = perp([p[0] - c[0], p[1] - c[1]]);
                [j.s * r[0], j.s * r[1], j.s]
            }
            JointKind::Prismatic => [c[0], c[1], 0.0],
        };
        ws.jp[(0, i)] = col[0];
        ws.jp[(1, i)] = col[1];
        ws.jp[(2, i)] = col[2];
    }
    Ok(pose)
}
