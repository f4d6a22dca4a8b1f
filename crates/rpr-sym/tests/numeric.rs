//! The derived, printed and re-read equations agree with rpr-dyn's RNEA, CRBA, Coriolis
//! matrix and gravity on random states of random robots, with and without the joints'
//! armature and friction (and with rates exactly zero, where `sign(qd) = 0`).

use std::collections::HashMap;

use proptest::prelude::*;
use rpr_dh::{JointKind, Robot};
use rpr_sym::print::Printer;
use rpr_sym::{Derivation, Poly, Var};

/// Relative agreement: |a − b| <= tol · max(1, |b|, scale).
fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= 1e-10 * scale.max(1.0).max(b.abs())
}

#[derive(Debug, Clone)]
struct State {
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
}

fn value<'a>(d: &'a Derivation, s: &'a State) -> impl Fn(Var) -> f64 + 'a {
    move |v| match v {
        Var::Param(k) => d.robot.params.list[k as usize].value,
        Var::Pos(i) => s.q[i as usize],
        Var::Sin(i) => s.q[i as usize].sin(),
        Var::Cos(i) => s.q[i as usize].cos(),
        Var::Vel(i) => s.qd[i as usize],
        Var::Acc(i) => s.qdd[i as usize],
        Var::Sign(i) => rpr_dh::Friction::sign(s.qd[i as usize]),
    }
}

/// The infix text of `p`, read back and evaluated by the crate's own evaluator.
fn eval_text(d: &Derivation, p: &Poly, s: &State) -> f64 {
    let text = Printer::new(&d.robot, false).infix(p);
    let ast = rpr_sym::parse(&text).unwrap_or_else(|e| panic!("{text}: {e}"));
    let mut vars: HashMap<String, f64> = HashMap::new();
    for prm in &d.robot.params.list {
        vars.insert(prm.name.clone(), prm.value);
    }
    for i in 0..s.q.len() {
        vars.insert(format!("q{}", i + 1), s.q[i]);
        vars.insert(format!("qd{}", i + 1), s.qd[i]);
        vars.insert(format!("qdd{}", i + 1), s.qdd[i]);
    }
    rpr_sym::parse::eval(&ast, &|n| vars.get(n).copied()).unwrap_or_else(|e| panic!("{text}: {e}"))
}

fn check(robot: &Robot, s: &State) {
    let d = Derivation::new(robot, None, "<random>").expect("derivation");
    let n = robot.dof();
    let f = value(&d, s);
    let m = rpr_dyn::crba_alloc(robot, &s.q).unwrap();
    let c = rpr_dyn::coriolis_matrix_alloc(robot, &s.q, &s.qd).unwrap();
    let g = rpr_dyn::gravity_alloc(robot, &s.q).unwrap();
    let tau = rpr_dyn::rnea_alloc(robot, &s.q, &s.qd, &s.qdd).unwrap();
    let v = rpr_dyn::velocity_terms_alloc(robot, &s.q, &s.qd).unwrap();
    let vscale = v.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    let mscale = m.abs().max();
    let cscale = c.abs().max();
    for a in 0..n {
        for b in 0..n {
            let x = d.dynamics.m[a][b].eval(&f);
            assert!(close(x, m[(a, b)], mscale), "M{a}{b}: {x} vs {}", m[(a, b)]);
            let x = d.dynamics.c[a][b].eval(&f);
            assert!(close(x, c[(a, b)], cscale), "C{a}{b}: {x} vs {}", c[(a, b)]);
        }
        let x = d.dynamics.g[a].eval(&f);
        assert!(close(x, g[a], 1.0), "G{a}: {x} vs {}", g[a]);
        let x = d.dynamics.v[a].eval(&f);
        assert!(close(x, v[a], vscale), "V{a}: {x} vs {}", v[a]);
        let x = d.dynamics.tau[a].eval(&f);
        let tscale = tau.iter().fold(0.0f64, |s, t| s.max(t.abs()));
        assert!(close(x, tau[a], tscale), "tau{a}: {x} vs {}", tau[a]);
        // the printed text, read back, has the same value
        let t = eval_text(&d, &d.dynamics.tau[a], s);
        assert!(close(t, tau[a], tscale), "printed tau{a}: {t} vs {}", tau[a]);
        let t = eval_text(&d, &d.dynamics.g[a], s);
        assert!(close(t, g[a], 1.0), "printed G{a}: {t} vs {}", g[a]);
        for b in 0..n {
            let t = eval_text(&d, &d.dynamics.m[a][b], s);
            assert!(close(t, m[(a, b)], mscale), "printed M{a}{b}: {t} vs {}", m[(a, b)]);
        }
    }
    // forward kinematics of the tool
    let pose = rpr_dh::strategy::reference_tool_pose(robot, &s.q).unwrap();
    let rot = pose.rotation.to_rotation_matrix();
    let t = &d.kinematics.tool;
    for i in 0..3 {
        assert!(close(t.p[i].eval(&f), pose.translation.vector[i], 1.0), "tool p{i}");
        for j in 0..3 {
            assert!(close(t.r[i][j].eval(&f), rot[(i, j)], 1.0), "tool R{i}{j}");
        }
    }
}

/// A random state; a rate is exactly 0 with probability 1/4 (the Coulomb term's
/// `sign(0) = 0`).
fn state(n: usize) -> impl Strategy<Value = State> {
    let rate = prop_oneof![1 => Just(0.0), 3 => -2.0f64..2.0];
    (
        proptest::collection::vec(-2.0f64..2.0, n),
        proptest::collection::vec(rate, n),
        proptest::collection::vec(-2.0f64..2.0, n),
    )
        .prop_map(|(q, qd, qdd)| State { q, qd, qdd })
}

/// Random robots with random armature and friction (each term zero on a third of the
/// joints, so robots without any are drawn too), and a random state.
fn robot_and_state(dof: std::ops::RangeInclusive<usize>) -> impl Strategy<Value = (Robot, State)> {
    rpr_dh::strategy::any_robots_with_drives(dof).prop_flat_map(|r| {
        let n = r.dof();
        (Just(r), state(n))
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn derived_dynamics_match_rnea_crba_coriolis_gravity((robot, s) in robot_and_state(2..=3)) {
        check(&robot, &s);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4))]

    #[test]
    fn four_joint_arms_match((robot, s) in robot_and_state(4..=4)) {
        check(&robot, &s);
    }
}

#[test]
fn report_arm_matches() {
    let robot = Robot::report_arm();
    let spec = rpr_sym::SymbolSpec::from_robot_toml(rpr_dh::REPORT_ARM_TOML, "rpr.toml").unwrap();
    let d = Derivation::new(&robot, spec.as_ref(), "rpr.toml").unwrap();
    let s = State { q: vec![0.3, 1.7, -0.4], qd: vec![0.5, -0.2, 1.1], qdd: vec![0.1, 0.3, -0.7] };
    let f = value(&d, &s);
    let m = rpr_dyn::crba_alloc(&robot, &s.q).unwrap();
    for a in 0..3 {
        for b in 0..3 {
            assert!(close(d.dynamics.m[a][b].eval(&f), m[(a, b)], 1.0));
        }
    }
    assert!(robot.joints().iter().any(|j| j.kind == JointKind::Prismatic));
    check(&robot, &s);
}

/// The report arm with armature and friction on its joints: M holds the armature, tau the
/// friction (also at rest, where the Coulomb term is 0), C and G stay the rigid bodies'.
#[test]
fn report_arm_with_drive_terms_matches() {
    let robot = Robot::report_arm();
    let terms = [(0.1, 0.3, 0.7), (0.2, 0.6, 1.4), (0.3, 0.9, 2.1)];
    let joints = robot
        .joints()
        .iter()
        .zip(terms)
        .map(|(j, (ia, b, fc))| j.clone().with_armature(ia).with_friction(rpr_dh::Friction::new(b, fc)));
    let joints: Vec<rpr_dh::Joint> = joints.collect();
    let robot = robot.with_joints(joints).unwrap();
    let spec = rpr_sym::SymbolSpec::from_robot_toml(rpr_dh::REPORT_ARM_TOML, "rpr.toml").unwrap();
    let d = Derivation::new(&robot, spec.as_ref(), "rpr.toml").unwrap();
    for name in ["Ia1", "fv2", "fc3"] {
        assert!(d.robot.params.find(name).is_some(), "{name}");
    }
    assert_eq!(d.infix(&d.dynamics.f[1]), "fv2*qd2 + fc2*sign(qd2)");
    assert_eq!(d.latex(&d.dynamics.f[1]), r"f_{v2} \dot{d}_{2} + f_{c2} \operatorname{sign}(\dot{d}_{2})");
    let p = Printer::new(&d.robot, true);
    assert_eq!(p.infix(&d.dynamics.f[1]), "0.6*qd2 + 1.4*sign(qd2)", "--numeric substitutes");
    let mathml = p.render(&p.expr(&d.dynamics.f[1]), rpr_sym::print::Style::MathMl);
    assert!(mathml.contains("<mi>sign</mi><mo>&#x2061;</mo>"), "{mathml}");
    // C, V and G stay the rigid bodies': no drive parameter in them
    let drive: Vec<u32> = (0..d.robot.params.list.len() as u32)
        .filter(|&k| {
            let kind = d.robot.params.list[k as usize].kind;
            kind == rpr_sym::ParamKind::Armature || kind == rpr_sym::ParamKind::Friction
        })
        .collect();
    assert_eq!(drive.len(), 9);
    let mentions = |p: &Poly| p.mentions(&|v| matches!(v, Var::Param(k) if drive.contains(&k)));
    for a in 0..3 {
        assert!(!mentions(&d.dynamics.v[a]) && !mentions(&d.dynamics.g[a]));
        assert!(d.dynamics.c[a].iter().all(|e| !mentions(e)));
        assert!(mentions(&d.dynamics.m[a][a]), "Ia{} on the diagonal", a + 1);
    }
    for qd in [vec![0.5, -0.2, 1.1], vec![0.0, -0.2, 0.0], vec![0.0; 3]] {
        check(&robot, &State { q: vec![0.3, 1.7, -0.4], qd, qdd: vec![0.1, 0.3, -0.7] });
    }
}

#[test]
fn puma560_and_ur5_match() {
    for file in ["puma560.toml", "ur5.toml"] {
        let path = format!("{}/../../configs/{file}", env!("CARGO_MANIFEST_DIR"));
        let robot = Robot::from_toml_file(&path).unwrap();
        let s = State {
            q: vec![0.3, -0.7, 1.1, 0.4, -0.9, 0.2],
            qd: vec![0.5, -0.2, 1.1, 0.3, -0.6, 0.8],
            qdd: vec![0.1, 0.3, -0.7, 0.2, 0.4, -0.5],
        };
        check(&robot, &s);
    }
}
