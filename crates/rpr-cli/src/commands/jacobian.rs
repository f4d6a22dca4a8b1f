//! `rpr jacobian --q ...`: planar and geometric Jacobians, det, manipulability.
//!
//! `J` is the planar task Jacobian d(x, y, phi)/dq (planar arms only, else `null`);
//! `J6` the geometric Jacobian (rows: linear velocity x, y, z in m/s, angular velocity
//! in rad/s, both in the base frame); `det` the determinant of the square task Jacobian
//! (planar J for planar arms, J6 for 6-joint arms, else `null`); `manipulability`
//! Yoshikawa's sqrt(det(J Jᵀ)) of the same task Jacobian; `singular` whether its smallest
//! singular value is below rpr_kin::SINGULAR_TOLERANCE times its largest.

use serde_json::{Value, json};

use super::ik::kin_err;
use crate::Ctx;
use crate::cli::QArgs;
use crate::error::Result;
use crate::output::{emit, mat_json, num, vec_json};

/// The JSON of `rpr jacobian`.
pub fn jacobian_json(robot: &rpr_dh::Robot, q: &[f64]) -> Result<Value> {
    let mut ws = rpr_kin::KinData::new(robot);
    let n = robot.dof();
    let j6 = rpr_kin::jacobian(robot, &mut ws, q).map_err(kin_err)?.clone();
    let j6_json = mat_json(6, n, |i, k| j6[(i, k)]);
    let mut v = json!({ "q": vec_json(q) });
    if robot.is_planar() {
        let jp = rpr_kin::planar_jacobian(robot, &mut ws, q).map_err(kin_err)?.clone();
        let s = rpr_kin::singularity(&jp);
        v["J"] = mat_json(3, n, |i, k| jp[(i, k)]);
        v["J6"] = j6_json;
        v["det"] = s.det.map(num).unwrap_or(Value::Null);
        v["manipulability"] = num(s.manipulability);
        v["singular"] = Value::Bool(s.singular);
    } else {
        let s = rpr_kin::singularity(&j6);
        v["J"] = Value::Null;
        v["J6"] = j6_json;
        v["det"] = s.det.map(num).unwrap_or(Value::Null);
        v["manipulability"] = num(s.manipulability);
        v["singular"] = Value::Bool(s.singular);
    }
    Ok(v)
}

/// Runs `rpr jacobian`.
pub fn run(ctx: &mut Ctx<'_>, a: &QArgs) -> Result<()> {
    let q = super::joint_vector(&ctx.robot, "q", &a.q)?;
    let v = jacobian_json(&ctx.robot, &q)?;
    let qu = super::units_list(&ctx.robot, "q");
    emit(
        &v,
        "rpr jacobian",
        ctx.format,
        &[("q", &qu), ("J", "rows x (m), y (m), phi (rad)"), ("J6", "rows v (m), w (rad)")],
        ctx.out,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn det_is_minus_d2() {
        let v = jacobian_json(&rpr_dh::Robot::report_arm(), &[0.3, 1.7, -0.4]).unwrap();
        assert!((v["det"].as_f64().unwrap() + 1.7).abs() < 1e-12);
        assert_eq!(v["singular"], false);
        let v = jacobian_json(&rpr_dh::Robot::report_arm(), &[0.3, 0.0, -0.4]).unwrap();
        assert_eq!(v["singular"], true);
        assert_eq!(v["J6"].as_array().unwrap().len(), 6);
    }
}
