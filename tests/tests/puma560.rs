//! The Puma 560 of configs/puma560.toml against the Robotics Toolbox for Python.
//!
//! tests/fixtures/puma560_rtb.json was written by scripts/puma560-fixture.py
//! (roboticstoolbox-python's `models.DH.Puma560()` with friction and motor inertia removed:
//! RNE torques, `inertia(q)`, `gravload(q)`, `fkine(q)` and `jacob0(q)` at 8 states). This
//! test needs no Python: it checks that the robot file holds the toolbox's parameters, then
//! compares rpr's RNEA, CRBA, gravity, forward kinematics and geometric Jacobian with the
//! toolbox's values to 1e-9 of each quantity's scale.

use rpr_dh::{JointKind, Robot};
use rpr_dyn::{DynData, crba, gravity, rnea};
use serde_json::Value;

const TOL: f64 = 1e-9;

fn load() -> (Robot, Value) {
    let root = rpr_tests::workspace_root();
    let robot = Robot::from_toml_file(root.join("configs/puma560.toml")).unwrap();
    let text = std::fs::read_to_string(root.join("tests/fixtures/puma560_rtb.json")).unwrap();
    (robot, serde_json::from_str(&text).unwrap())
}

fn vec_of(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

fn mat_of(v: &Value) -> Vec<Vec<f64>> {
    v.as_array().unwrap().iter().map(vec_of).collect()
}

fn close(a: f64, b: f64) -> bool {
    // JSON text to f64 may land one ulp away; the file's numbers are the toolbox's to that.
    (a - b).abs() <= 1e-15 * a.abs().max(b.abs())
}

/// Largest |got - want| over the entries, relative to the largest |want|.
fn rel_err(got: &[f64], want: &[f64]) -> f64 {
    assert_eq!(got.len(), want.len());
    let scale = want.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    assert!(scale > 0.0, "a reference quantity is all zeros");
    got.iter().zip(want).fold(0.0f64, |m, (g, w)| m.max((g - w).abs())) / scale
}

struct Errors {
    tau: f64,
    m: f64,
    g: f64,
    fk: f64,
    j: f64,
}

/// rpr's dynamics of `robot` against every state of the fixture: the worst relative errors.
fn compare(robot: &Robot, fixture: &Value) -> Errors {
    let n = robot.dof();
    let mut ws = DynData::new(robot);
    let mut kin = rpr_kin::KinData::new(robot);
    let mut worst = Errors { tau: 0.0, m: 0.0, g: 0.0, fk: 0.0, j: 0.0 };
    for s in fixture["states"].as_array().unwrap() {
        let (q, qd, qdd) = (vec_of(&s["q"]), vec_of(&s["qd"]), vec_of(&s["qdd"]));
        let tau = rnea(robot, &mut ws, &q, &qd, &qdd).unwrap().to_vec();
        worst.tau = worst.tau.max(rel_err(&tau, &vec_of(&s["tau"])));
        let g = gravity(robot, &mut ws, &q).unwrap().to_vec();
        worst.g = worst.g.max(rel_err(&g, &vec_of(&s["G"])));
        let m = crba(robot, &mut ws, &q).unwrap();
        let got: Vec<f64> =
            (0..n).flat_map(|r| (0..n).map(move |c| (r, c))).map(|(r, c)| m[(r, c)]).collect();
        let want: Vec<f64> = mat_of(&s["M"]).into_iter().flatten().collect();
        worst.m = worst.m.max(rel_err(&got, &want));
        let t = rpr_kin::tool_pose(robot, &mut kin, &q).unwrap().to_homogeneous();
        let got: Vec<f64> =
            (0..4).flat_map(|r| (0..4).map(move |c| (r, c))).map(|(r, c)| t[(r, c)]).collect();
        let want: Vec<f64> = mat_of(&s["T"]).into_iter().flatten().collect();
        worst.fk = worst.fk.max(rel_err(&got, &want));
        let jac = rpr_kin::jacobian(robot, &mut kin, &q).unwrap();
        let got: Vec<f64> =
            (0..6).flat_map(|r| (0..n).map(move |c| (r, c))).map(|(r, c)| jac[(r, c)]).collect();
        let want: Vec<f64> = mat_of(&s["J"]).into_iter().flatten().collect();
        worst.j = worst.j.max(rel_err(&got, &want));
    }
    worst
}

#[test]
fn fixture_is_what_the_script_writes() {
    let (_, fx) = load();
    assert_eq!(fx["generator"], "scripts/puma560-fixture.py");
    assert_eq!(fx["mdh"], false, "the toolbox's Puma560 is standard DH");
    assert_eq!(vec_of(&fx["gravity"]), vec![0.0, 0.0, -9.81]);
    // The motor inertia was really removed (the script checks it; keep its word here).
    assert!(fx["armature_removed"]["max_error"].as_f64().unwrap() < 1e-12);
    let states = fx["states"].as_array().unwrap();
    assert!(states.len() >= 6);
    let labels: Vec<&str> = states.iter().map(|s| s["label"].as_str().unwrap()).collect();
    for want in ["qz at rest", "qr", "qs", "qn", "random 0"] {
        assert!(labels.contains(&want), "no state {want:?} in {labels:?}");
    }
}

#[test]
fn robot_file_holds_the_toolbox_parameters() {
    let (robot, fx) = load();
    let links = fx["links"].as_array().unwrap();
    assert_eq!(robot.dof(), links.len());
    assert_eq!(robot.convention(), rpr_dh::Convention::Standard);
    assert_eq!(robot.gravity().as_slice(), &[0.0, 0.0, -9.81]);
    assert!(robot.base().is_identity() && robot.tool().is_identity());
    for (i, (j, l)) in robot.joints().iter().zip(links).enumerate() {
        let row = j.dh().unwrap_or_else(|| panic!("joint {} is not a DH row", i + 1));
        assert_eq!(j.kind, JointKind::Revolute);
        assert!(l["revolute"].as_bool().unwrap());
        let field = |k: &str| l[k].as_f64().unwrap();
        for (name, got, want) in [
            ("a", row.a, field("a")),
            ("d", row.d, field("d")),
            ("alpha", row.alpha, field("alpha")),
            ("theta (offset)", row.theta, field("offset")),
            ("mass", j.link.mass, field("m")),
            ("lower", j.limits.lower, vec_of(&l["qlim"])[0]),
            ("upper", j.limits.upper, vec_of(&l["qlim"])[1]),
        ] {
            assert!(close(got, want), "joint {}: {name} = {got:e}, toolbox {want:e}", i + 1);
        }
        let r = vec_of(&l["r"]);
        let inertia = mat_of(&l["I"]);
        for (a, row) in inertia.iter().enumerate() {
            assert!(close(j.link.com[a], r[a]), "joint {}: com[{a}]", i + 1);
            for (b, &want) in row.iter().enumerate() {
                assert!(close(j.link.inertia[(a, b)], want), "joint {}: I[{a}][{b}]", i + 1);
            }
        }
    }
}

#[test]
fn loads_with_the_two_triangle_inequality_warnings() {
    let (robot, _) = load();
    let w = robot.warnings();
    assert_eq!(w.len(), 2, "{w:#?}");
    assert!(w[0].contains("joint 1 (\"q1\")") && w[0].contains("link.inertia"), "{}", w[0]);
    assert!(w[1].contains("joint 3 (\"q3\")") && w[1].contains("link.inertia"), "{}", w[1]);
    assert!(w.iter().all(|s| s.contains("puma560.toml")), "{w:#?}");
}

#[test]
fn rnea_crba_gravity_fk_jacobian_match_the_robotics_toolbox() {
    let (robot, fx) = load();
    let e = compare(&robot, &fx);
    println!(
        "Puma 560 vs roboticstoolbox {}: worst relative error tau {:.1e}, M {:.1e}, G {:.1e}, FK {:.1e}, J {:.1e}",
        fx["roboticstoolbox"], e.tau, e.m, e.g, e.fk, e.j
    );
    assert!(e.tau <= TOL, "tau: {:e}", e.tau);
    assert!(e.m <= TOL, "M: {:e}", e.m);
    assert!(e.g <= TOL, "G: {:e}", e.g);
    assert!(e.fk <= TOL, "FK: {:e}", e.fk);
    assert!(e.j <= TOL, "J: {:e}", e.j);
}

/// The comparison can fail: a robot whose link 3 is 0.1% heavier, whose link 1 loses the
/// inertia that breaks the triangle inequality, or whose d3 is 0.1 mm shorter, disagrees
/// far beyond the tolerance.
#[test]
fn comparison_detects_a_wrong_parameter() {
    let (robot, fx) = load();
    let mut heavier = robot.joints().to_vec();
    heavier[2].link.mass *= 1.001;
    let e = compare(&robot.with_joints(heavier).unwrap(), &fx);
    assert!(
        e.tau > 100.0 * TOL && e.m > 100.0 * TOL && e.g > 100.0 * TOL,
        "tau {:e}, M {:e}, G {:e}",
        e.tau,
        e.m,
        e.g
    );
    let mut no_i1 = robot.joints().to_vec();
    no_i1[0].link.inertia[(1, 1)] = 0.0;
    let e = compare(&robot.with_joints(no_i1).unwrap(), &fx);
    assert!(e.tau > 100.0 * TOL && e.m > 100.0 * TOL, "tau {:e}, M {:e}", e.tau, e.m);
    let mut short = robot.joints().to_vec();
    short[2].dh_mut().unwrap().d -= 1e-4;
    let e = compare(&robot.with_joints(short).unwrap(), &fx);
    assert!(e.fk > 100.0 * TOL && e.j > 100.0 * TOL, "FK {:e}, J {:e}", e.fk, e.j);
}
