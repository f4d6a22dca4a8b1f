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
use rpr_dh::text::num as num_text;

/// Maps a kinematics error to the command line's error (unreachable and malformed input exit 2).
pub fn kin_err(e: rpr_kin::KinError) -> CliError {
    use rpr_kin::KinError as K;
    match e {
        K::Unreachable { x, y, phi, .. } => CliError::Unreachable {
            pose: format!("(x = {} m, y = {} m, phi = {} rad)", num_text(x), num_text(y), num_text(phi)),
            reason: e.to_string(),
        },
        K::Overflow { .. } => CliError::Unreachable { pose: String::new(), reason: e.to_string() },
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

/// The JSON of `rpr ik --pose x,y,phi` on a planar arm (closed form for RPR arms).
pub(crate) fn planar_ik_json(robot: &rpr_dh::Robot, target: [f64; 3], all: bool) -> Result<(Value, bool)> {
    let t = rpr_kin::IkTarget::Planar(rpr_kin::PlanarPose::new(target[0], target[1], target[2]));
    ik_json(robot, &t, vec_json(&target), all, None)
}

/// The JSON of `rpr ik` for any target, through rpr-kin's `solve_ik` (the closed form
/// when the robot is an RPR arm and the target planar, the numeric solver otherwise).
/// Returns the JSON and whether any solution is within the limits.
pub fn ik_json(
    robot: &rpr_dh::Robot,
    target: &rpr_kin::IkTarget,
    target_json: Value,
    all: bool,
    seed: Option<Vec<f64>>,
) -> Result<(Value, bool)> {
    let mut ws = rpr_kin::KinData::new(robot);
    let options = rpr_kin::NumericIkOptions { initial: seed, ..rpr_kin::NumericIkOptions::default() };
    let result = rpr_kin::solve_ik(robot, &mut ws, target, &options).map_err(|e| match e {
        rpr_kin::KinError::NotConverged { .. } => CliError::Unreachable {
            pose: target_json.to_string(),
            reason: format!("no joint vector reaches the target {target_json}: {e}"),
        },
        other => kin_err(other),
    })?;
    let mut out: Vec<(Value, bool)> = result
        .solutions
        .iter()
        .map(|s| (solution_json(&s.q, &s.branch.to_string(), s.within_limits, s.residual), s.within_limits))
        .collect();
    let any_within = out.iter().any(|(_, w)| *w);
    let chosen: Vec<Value> = if all || out.is_empty() {
        out.into_iter().map(|(v, _)| v).collect()
    } else {
        // The first solution within the limits; the first one when none is.
        let pick = out.iter().position(|(_, w)| *w).unwrap_or(0);
        vec![out.swap_remove(pick).0]
    };
    Ok((json!({ "target": target_json, "method": result.method.name(), "solutions": chosen }), any_within))
}

/// The error for a target that only joint vectors outside the position limits reach: names
/// the target, the first solution's branch, and its first joint outside the limits.
pub fn outside_limits(robot: &rpr_dh::Robot, target: &Value, v: &Value) -> CliError {
    let first = &v["solutions"][0];
    let q: Vec<f64> =
        first["q"].as_array().map(|a| a.iter().filter_map(Value::as_f64).collect()).unwrap_or_default();
    let joint = robot.joints().iter().zip(&q).enumerate().find(|(_, (j, x))| !j.limits.contains(**x));
    let why = match joint {
        Some((i, (j, x))) => format!(
            "; its {} solution needs joint {} ({:?}) = {x} {}, outside its limits [{}, {}]",
            first["branch"].as_str().unwrap_or("first"),
            i + 1,
            j.name,
            super::unit_of(j.kind, "q"),
            j.limits.lower,
            j.limits.upper
        ),
        None => String::new(),
    };
    CliError::Unreachable {
        pose: target.to_string(),
        reason: format!(
            "target {target} is reachable only outside the joint position limits{why} (--all prints every solution anyway)"
        ),
    }
}

/// Runs `rpr ik`.
pub(crate) fn run(ctx: &mut Ctx<'_>, a: &IkArgs) -> Result<()> {
    let robot = &ctx.robot;
    let planar = robot.is_planar();
    let seed = match &a.seed {
        Some(s) => Some(super::joint_vector(robot, "seed", s)?),
        None => None,
    };
    let (target, tj) = match (&a.target.pose, &a.target.position) {
        (Some(p), _) => {
            let v = parse_vector("pose", p, None, "")?;
            match (v.len(), planar) {
                (3, true) => {
                    (rpr_kin::IkTarget::Planar(rpr_kin::PlanarPose::new(v[0], v[1], v[2])), vec_json(&v))
                }
                (6, _) => {
                    // URDF rpy: R = Rz(yaw) Ry(pitch) Rx(roll).
                    let iso = nalgebra::Isometry3::from_parts(
                        nalgebra::Translation3::new(v[0], v[1], v[2]),
                        nalgebra::UnitQuaternion::from_euler_angles(v[3], v[4], v[5]),
                    );
                    (rpr_kin::IkTarget::Pose(rpr_kin::from_isometry(&iso)), vec_json(&v))
                }
                (got, _) => {
                    return Err(CliError::WrongLength {
                        flag: "pose".into(),
                        expected: if planar { 3 } else { 6 },
                        got,
                        what: if planar {
                            "x, y (m) and phi (rad) of the planar arm's tool, or x, y, z, roll, pitch, yaw"
                                .into()
                        } else {
                            "x, y, z (m) and roll, pitch, yaw (rad) of the tool".into()
                        },
                    });
                }
            }
        }
        (None, Some(p)) => {
            let v = parse_vector("position", p, Some(3), "x, y, z of the tool (m)")?;
            (rpr_kin::IkTarget::Position(nalgebra::Vector3::new(v[0], v[1], v[2])), vec_json(&v))
        }
        (None, None) => return Err(CliError::BadArgument("give --pose or --position".into())),
    };
    let (v, any_within) = ik_json(robot, &target, tj.clone(), a.all, seed)?;
    // The gate before anything reads the solutions back (the limits message below).
    crate::output::gate(&v, "rpr ik")?;
    if !any_within && !a.all {
        return Err(outside_limits(robot, &tj, &v));
    }
    if !any_within {
        ctx.err
            .write_all(b"rpr: warning: no solution is within the joint position limits\n")
            .map_err(CliError::output)?;
    }
    let qu = super::units_list(robot, "q");
    emit(&v, "rpr ik", ctx.format, &[("q", &qu), ("target", "m, rad"), ("residual", "m and rad")], ctx.out)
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
    fn position_only_is_numeric() {
        let t = rpr_kin::IkTarget::Position(nalgebra::Vector3::new(1.5, 2.0, 0.0));
        let (v, _) = ik_json(&rpr_dh::Robot::report_arm(), &t, Value::Null, true, None).unwrap();
        assert_eq!(v["method"], "numeric");
        assert!(!v["solutions"].as_array().unwrap().is_empty());
    }

    #[test]
    fn unreachable_is_bad_input() {
        let e = planar_ik_json(&rpr_dh::Robot::report_arm(), [0.1, 0.1, 0.0], true).unwrap_err();
        assert_eq!(e.exit_code(), 2, "{e}");
    }
}
