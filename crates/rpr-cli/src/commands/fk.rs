//! `rpr fk --q ...`: the tool pose and every joint frame.

use serde_json::{Value, json};

use crate::Ctx;
use crate::cli::FkArgs;
use crate::error::Result;
use crate::output::{emit, iso_json, num, vec_json};

/// URDF roll, pitch, yaw of a rotation (R = Rz(yaw) Ry(pitch) Rx(roll)), rad.
pub fn rpy(t: &nalgebra::Isometry3<f64>) -> [f64; 3] {
    let (r, p, y) = t.rotation.euler_angles();
    [r, p, y]
}

/// The JSON of `rpr fk`: `q`, `position`, `phi` (planar arms), `rpy`, `T`, `frames`.
pub fn fk_json(robot: &rpr_dh::Robot, q: &[f64]) -> Result<Value> {
    let frames: Vec<nalgebra::Isometry3<f64>> = rpr_kin::forward_kinematics_alloc(robot, q)
        .map_err(super::ik::kin_err)?
        .iter()
        .map(rpr_kin::to_isometry)
        .collect();
    let tool = frames[robot.dof()];
    let p = tool.translation.vector;
    let mut v = json!({
        "q": vec_json(q),
        "position": vec_json(&[p.x, p.y, p.z]),
    });
    if robot.is_planar() {
        // rpr-kin's planar pose: phi continuous in q (not wrapped), e.g. theta1 + theta3.
        let ws = rpr_kin::KinData::new(robot);
        let pose = rpr_kin::planar_pose(robot, &ws, q).map_err(super::ik::kin_err)?;
        v["phi"] = num(pose.phi);
    }
    v["rpy"] = vec_json(&rpy(&tool));
    v["T"] = iso_json(&tool);
    v["frames"] = Value::Array(frames[..robot.dof()].iter().map(iso_json).collect());
    Ok(v)
}

/// Runs `rpr fk`.
pub fn run(ctx: &mut Ctx<'_>, a: &FkArgs) -> Result<()> {
    let q = super::joint_vector(&ctx.robot, "q", &a.q)?;
    let v = fk_json(&ctx.robot, &q)?;
    let qu = super::units_list(&ctx.robot, "q");
    emit(
        &v,
        "rpr fk",
        ctx.format,
        &[("q", &qu), ("position", "m"), ("phi", "rad"), ("rpy", "rad"), ("T", "m")],
        ctx.out,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn report_fk() {
        let v = fk_json(&rpr_dh::Robot::report_arm(), &[0.0, 2.0, 0.0]).unwrap();
        assert!((v["position"][0].as_f64().unwrap() - 1.6).abs() < 1e-12);
        assert!((v["position"][1].as_f64().unwrap() + 2.0).abs() < 1e-12);
        assert!(v["phi"].as_f64().unwrap().abs() < 1e-12);
        assert_eq!(v["frames"].as_array().unwrap().len(), 3);
        assert_eq!(v["T"][3][3].as_f64().unwrap(), 1.0);
    }
}
