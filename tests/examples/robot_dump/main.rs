//! Dumps rpr's values for any robot file at random states, for the peer comparison of
//! imported URDFs (`scripts/check-peers.sh --erd`, `scripts/peers/erd.py`): the tool pose
//! (FK), the geometric Jacobian J (6 x dof, linear rows first, then angular, world frame),
//! RNEA torques, the mass matrix M (CRBA), gravity G, the joint torque regressor Y
//! (dof x 10 dof, `rpr_dyn::regressor`, parameters in the link frames) and the world poses
//! of the link frames (4 x 4 each) that Y's parameters are expressed in.
//!
//! `cargo run -p rpr-tests --example robot_dump -- --robot ARM.toml --out ARM.json [--states 20] [--seed 452]`
//!
//! States: q uniform within each joint's position limits clipped to [-3, 3] (rad or m;
//! the whole limit range when it lies outside that window), qd and qdd uniform in [-2, 2].

use std::process::ExitCode;

use rpr_dh::Robot;
use rpr_tests::SplitMix64;
use serde_json::{Value, json};

fn rows(m: impl Fn(usize, usize) -> f64, r: usize, c: usize) -> Value {
    json!((0..r).map(|i| (0..c).map(|j| m(i, j)).collect::<Vec<_>>()).collect::<Vec<_>>())
}

fn finite_or_null(x: f64) -> Value {
    if x.is_finite() { json!(x) } else { Value::Null }
}

fn dump(robot: &Robot, states: usize, seed: u64) -> Result<Value, String> {
    let n = robot.dof();
    let mut rng = SplitMix64::new(seed);
    let mut kin = rpr_kin::KinData::new(robot);
    let mut dy = rpr_dyn::DynData::new(robot);
    let mut rw = rpr_dyn::RegressorData::new(robot);
    let p = rpr_dyn::RegressorOptions::RIGID.columns(n);
    let mut y = vec![0.0; n * p];
    let mut out = Vec::with_capacity(states);
    for _ in 0..states {
        let q: Vec<f64> = robot
            .joints()
            .iter()
            .map(|j| {
                let (lo, hi) = (j.limits.lower.max(-3.0), j.limits.upper.min(3.0));
                if lo <= hi { rng.range(lo, hi) } else { rng.range(j.limits.lower, j.limits.upper) }
            })
            .collect();
        let qd: Vec<f64> = (0..n).map(|_| rng.range(-2.0, 2.0)).collect();
        let qdd: Vec<f64> = (0..n).map(|_| rng.range(-2.0, 2.0)).collect();
        let tool = rpr_kin::tool_pose(robot, &mut kin, &q).map_err(|e| e.to_string())?.to_homogeneous();
        let jac = rpr_kin::jacobian(robot, &mut kin, &q).map_err(|e| e.to_string())?;
        let j = rows(|r, c| jac[(r, c)], 6, n);
        let tau = rpr_dyn::rnea(robot, &mut dy, &q, &qd, &qdd).map_err(|e| e.to_string())?.to_vec();
        let g = rpr_dyn::gravity(robot, &mut dy, &q).map_err(|e| e.to_string())?.to_vec();
        let m = rpr_dyn::crba(robot, &mut dy, &q).map_err(|e| e.to_string())?;
        let m = rows(|r, c| m[(r, c)], n, n);
        rpr_dyn::regressor(robot, &mut rw, rpr_dyn::RegressorOptions::RIGID, &q, &qd, &qdd, &mut y)
            .map_err(|e| e.to_string())?;
        let yv = rows(|r, c| y[r * p + c], n, p);
        let frames = rpr_kin::forward_kinematics(robot, &mut kin, &q).map_err(|e| e.to_string())?;
        let frames: Vec<Value> = frames[..n]
            .iter()
            .map(|f| {
                let h = f.to_homogeneous();
                rows(|r, c| h[(r, c)], 4, 4)
            })
            .collect();
        out.push(json!({
            "q": q, "qd": qd, "qdd": qdd,
            "tool": rows(|r, c| tool[(r, c)], 4, 4), "J": j, "tau": tau, "M": m, "G": g,
            "Y": yv, "frames": frames,
        }));
    }
    Ok(json!({
        "robot": robot.name(),
        "dof": n,
        "joints": robot.joints().iter().map(|j| j.name.clone()).collect::<Vec<_>>(),
        "kinds": robot.joints().iter().map(|j| j.kind.as_str()).collect::<Vec<_>>(),
        "lower": robot.joints().iter().map(|j| finite_or_null(j.limits.lower)).collect::<Vec<_>>(),
        "upper": robot.joints().iter().map(|j| finite_or_null(j.limits.upper)).collect::<Vec<_>>(),
        "gravity": robot.gravity().as_slice(),
        "warnings": robot.warnings(),
        "states": out,
    }))
}

fn main() -> ExitCode {
    let (mut robot, mut out, mut states, mut seed) = (None, None, 20usize, 452u64);
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut it = args.iter();
    while let Some(flag) = it.next() {
        let value = it.next();
        let parsed = match (flag.as_str(), value) {
            ("--robot", Some(v)) => {
                robot = Some(v.clone());
                Ok(())
            }
            ("--out", Some(v)) => {
                out = Some(v.clone());
                Ok(())
            }
            ("--states", Some(v)) => v.parse().map(|n| states = n).map_err(|e| format!("--states {v}: {e}")),
            ("--seed", Some(v)) => v.parse().map(|n| seed = n).map_err(|e| format!("--seed {v}: {e}")),
            _ => Err(format!("unknown or incomplete argument {flag:?}")),
        };
        if let Err(e) = parsed {
            eprintln!("robot_dump: {e}");
            return ExitCode::from(2);
        }
    }
    let (Some(robot), Some(out)) = (robot, out) else {
        eprintln!("usage: robot_dump --robot ARM.toml --out ARM.json [--states N] [--seed S]");
        return ExitCode::from(2);
    };
    let result = Robot::from_toml_file(&robot)
        .map_err(|e| e.to_string())
        .and_then(|r| dump(&r, states, seed))
        .and_then(|doc| serde_json::to_string(&doc).map_err(|e| e.to_string()))
        .and_then(|text| std::fs::write(&out, text).map_err(|e| format!("cannot write {out}: {e}")));
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("robot_dump: {robot}: {e}");
            ExitCode::FAILURE
        }
    }
}
