//! `rpr ik --pose ... [--all]`: inverse kinematics.
//!
//! Planar arms take `--pose x,y,phi`; the closed form (rpr-kin, both branches
//! `d2+` and `d2-`) answers for RPR arms. Each solution carries its residual:
//! the largest of |x error| (m), |y error| (m) and |phi error| (rad, wrapped) of
//! forward kinematics at the solution against the target.

use serde_json::{Value, json};

use crate::Ctx;
use crate::cli::IkArgs;
use crate::error::{CliError, Result};
use crate::output::{emit, num, vec_json};
use crate::vector::parse_vector;

/// Maps a kinematics error to the command line's error (unreachable and malformed input exit 2).
pub fn kin_err(e: rpr_kin::KinError) -> CliError {
    use rpr_kin::KinError as K;
    match e {
        K::Unreachable { x, y, phi, .. } => CliError::Unreachable {
            pose: format!("(x = {x} m, y = {y} m, phi = {phi} rad)"),
            reason: e.to_string(),
        },
        K::Dimension { .. } | K::NotFinite { .. } | K::BadOption { .. } | K::InfiniteSolutions { .. } => {
            CliError::BadArgument(e.to_string())
        }
        K::NotPlanar { .. } => CliError::BadArgument(e.to_string()),
        other => CliError::Library(other.to_string()),
    }
}

/// One IK solution as JSON.
fn solution_json(q: &[f64], branch: &str, within_limits: bool, residual: f64) -> Value {
    json!({ "q": vec_json(q), "branch": branch, "within_limits": within_limits, "residual": num(residual) })
}

/// The JSON of `rpr ik --pose x,y,phi` on a planar RPR arm: every closed-form branch.
pub fn planar_ik_json(robot: &rpr_dh::Robot, target: [f64; 3], all: bool) -> Result<(Value, bool)> {
    let ws = rpr_kin::Workspace::new(robot);
    let pose = rpr_kin::PlanarPose::new(target[0], target[1], target[2]);
    let sols = rpr_kin::ik_closed_form(robot, &ws, pose).map_err(kin_err)?;
    let mut out = Vec::new();
    for s in sols.iter() {
        let reached = rpr_kin::planar_pose(robot, &ws, &s.q).map_err(kin_err)?;
        let residual = reached.max_error(&pose);
        out.push((solution_json(&s.q, s.branch.name(), s.within_limits, residual), s.within_limits));
    }
    let any_within = out.iter().any(|(_, w)| *w);
    let chosen: Vec<Value> = if all {
        out.into_iter().map(|(v, _)| v).collect()
    } else {
        // The first solution within the limits; the first one when none is.
        let pick = out.iter().position(|(_, w)| *w).unwrap_or(0);
        vec![out.swap_remove(pick).0]
    };
    Ok((json!({ "target": vec_json(&target), "solutions": chosen }), any_within))
}

/// Runs `rpr ik`.
pub fn run(ctx: &mut Ctx<'_>, a: &IkArgs) -> Result<()> {
    let robot = &ctx.robot;
    let planar = robot.is_planar();
    let (v, any_within) = match (&a.target.pose, &a.target.position) {
        (Some(p), _) => {
            let n = if planar { 3 } else { 6 };
            let what = if planar {
                "x, y (m) and phi (rad) of the planar arm's tool"
            } else {
                "x, y, z (m) and roll, pitch, yaw (rad) of the tool"
            };
            let pose = parse_vector("pose", p, Some(n), what)?;
            if !planar {
                return Err(CliError::NotAvailable {
                    command: "ik --pose x,y,z,roll,pitch,yaw",
                    needs: "a numeric inverse kinematics in rpr-kin",
                });
            }
            planar_ik_json(robot, [pose[0], pose[1], pose[2]], a.all)?
        }
        (None, Some(p)) => {
            let _ = parse_vector("position", p, Some(3), "x, y, z of the tool (m)")?;
            return Err(CliError::NotAvailable {
                command: "ik --position",
                needs: "a numeric (position-only) inverse kinematics in rpr-kin",
            });
        }
        (None, None) => return Err(CliError::BadArgument("give --pose or --position".into())),
    };
    if !any_within {
        ctx.err
            .write_all(b"rpr: warning: no solution is within the joint position limits\n")
            .map_err(CliError::output)?;
    }
    let qu = super::units_list(robot, "q");
    emit(&v, ctx.format, &[("q", &qu), ("target", "m, m, rad"), ("residual", "m or rad")], ctx.out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn report_ik_both_branches() {
        let (v, _) =
            planar_ik_json(&rpr_dh::Robot::report_arm(), [1.5, 2.0, std::f64::consts::FRAC_PI_2], true)
                .unwrap();
        let s = v["solutions"].as_array().unwrap();
        assert_eq!(s.len(), 2);
        assert_eq!(s[0]["branch"], "d2+");
        assert!((s[0]["q"][0].as_f64().unwrap() - 1.8159855).abs() < 1e-7);
        assert!((s[1]["q"][1].as_f64().unwrap() + 1.7464249).abs() < 1e-7);
        assert!(s[0]["residual"].as_f64().unwrap() < 1e-12);
    }

    #[test]
    fn unreachable_is_bad_input() {
        let e = planar_ik_json(&rpr_dh::Robot::report_arm(), [0.1, 0.1, 0.0], true).unwrap_err();
        assert_eq!(e.exit_code(), 2, "{e}");
    }
}
