//! One joint model for DH rows and URDF-style origins: a DH robot and the same robot
//! written with `origin`/`axis` joints (and a base and tool offset) give the same tool
//! pose, Jacobian and dynamics; the RPR closed forms recognise the report's arm in either
//! form; and robot files with the new fields mean what they say.

use nalgebra::{DVector, Isometry3, Vector3};
use proptest::prelude::*;
use rpr_dh::strategy::{as_placed, placed_robots, robots};
use rpr_dh::strategy::{reference_frames, reference_tool_pose};
use rpr_dh::{Offset, Robot};
use rpr_dyn::{DynData, RprClosedForm, crba, gravity, rnea};
use rpr_kin::{KinData, RprArm, forward_kinematics, jacobian, to_isometry};

fn lcg(seed: u64) -> impl FnMut() -> f64 {
    let mut g = rpr_dh::test_rng::Lcg::stepped(seed);
    move || g.symmetric()
}

fn state(n: usize, seed: u64) -> [Vec<f64>; 3] {
    let mut next = lcg(seed);
    [
        (0..n).map(|_| 2.0 * next()).collect(),
        (0..n).map(|_| 2.0 * next()).collect(),
        (0..n).map(|_| 3.0 * next()).collect(),
    ]
}

fn pose_gap(a: &Isometry3<f64>, b: &Isometry3<f64>) -> f64 {
    let dp = (a.translation.vector - b.translation.vector).norm();
    let dr =
        (a.rotation.to_rotation_matrix().matrix() - b.rotation.to_rotation_matrix().matrix()).abs().max();
    dp.max(dr)
}

fn gap(a: &[f64], b: &[f64]) -> f64 {
    let scale = 1.0 + a.iter().chain(b).fold(0.0f64, |m, x| m.max(x.abs()));
    a.iter().zip(b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs())) / scale
}

/// Tool pose, Jacobian, tau, M and G.
type Everything = (Isometry3<f64>, Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>);

/// Tool pose, Jacobian, tau, M and G of a robot at a state.
fn everything(robot: &Robot, [q, qd, qdd]: &[Vec<f64>; 3]) -> Everything {
    let mut kw = KinData::new(robot);
    let tool = to_isometry(&forward_kinematics(robot, &mut kw, q).unwrap()[robot.dof()]);
    let j = jacobian(robot, &mut kw, q).unwrap().as_slice().to_vec();
    let mut dw = DynData::new(robot);
    let tau = rnea(robot, &mut dw, q, qd, qdd).unwrap().to_vec();
    let m = crba(robot, &mut dw, q).unwrap().as_slice().to_vec();
    let g = gravity(robot, &mut dw, q).unwrap().to_vec();
    (tool, j, tau, m, g)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// A DH robot (either convention) and the same robot written with origin/axis joints,
    /// base and tool offsets give the same FK and dynamics to 1e-12.
    #[test]
    fn dh_and_origin_forms_agree(robot in robots(1..=7), seed in any::<u64>()) {
        let placed = as_placed(&robot);
        prop_assert!(placed.joints().iter().all(|j| j.dh().is_none()));
        let s = state(robot.dof(), seed);
        let (t1, j1, tau1, m1, g1) = everything(&robot, &s);
        let (t2, j2, tau2, m2, g2) = everything(&placed, &s);
        prop_assert!(pose_gap(&t1, &t2) < 1e-12, "tool {t1} vs {t2}");
        prop_assert!(gap(&j1, &j2) < 1e-12, "J");
        prop_assert!(gap(&tau1, &tau2) < 1e-12, "tau {tau1:?} vs {tau2:?}");
        prop_assert!(gap(&m1, &m2) < 1e-12, "M");
        prop_assert!(gap(&g1, &g2) < 1e-12, "G");
    }

    /// The fast FK (rpr-kin, on the compiled motion chain) equals the reference products
    /// of placements (rpr-dh) for every frame of robots placed the URDF way.
    #[test]
    fn fast_fk_equals_placement_products(robot in placed_robots(1..=7), seed in any::<u64>()) {
        let [q, _, _] = state(robot.dof(), seed);
        let reference = reference_frames(&robot, &q).unwrap();
        let mut ws = KinData::new(&robot);
        let fast = forward_kinematics(&robot, &mut ws, &q).unwrap();
        for (i, (a, b)) in reference.iter().zip(fast).enumerate() {
            let b = to_isometry(b);
            prop_assert!(pose_gap(a, &b) < 1e-12, "frame {i}: {a} vs {b}");
        }
    }

    /// A base offset moves every frame rigidly and leaves the joint torques unchanged when
    /// gravity turns with it (the arm does not know where the world is).
    #[test]
    fn a_base_moves_frames_not_torques(robot in placed_robots(1..=6), base in rpr_dh::strategy::offset(), seed in any::<u64>()) {
        let s = state(robot.dof(), seed);
        let b = base.transform();
        let moved = robot
            .with_base(Offset::from_transform(&(b * robot.base_transform())))
            .and_then(|r| r.with_gravity(b.rotation * robot.gravity()))
            .unwrap();
        let (t1, _, tau1, m1, g1) = everything(&robot, &s);
        let (t2, _, tau2, m2, g2) = everything(&moved, &s);
        prop_assert!(pose_gap(&(b * t1), &t2) < 1e-11, "tool");
        prop_assert!(gap(&tau1, &tau2) < 1e-11 && gap(&m1, &m2) < 1e-11 && gap(&g1, &g2) < 1e-11);
    }
}

/// The report's arm written with origin/axis joints (what a URDF import of it would give
/// without the DH factoring) is still recognised by both closed forms, with the same numbers.
#[test]
fn closed_forms_recognise_the_report_arm_in_origin_form() {
    let arm = Robot::report_arm();
    let placed = as_placed(&arm);
    let ik = RprArm::recognise(&placed).expect("closed-form IK recognises the placed arm");
    assert!((ik.l1() - 0.8).abs() < 1e-12 && (ik.l3() - 0.8).abs() < 1e-12);
    let cf = RprClosedForm::from_robot(&placed).expect("closed-form dynamics recognises the placed arm");
    let want = RprClosedForm::from_robot(&arm).unwrap();
    let q = Vector3::new(0.3, 1.7, -0.4);
    let (qd, qdd) = (Vector3::new(0.2, -0.5, 0.9), Vector3::new(-1.0, 0.4, 0.3));
    assert!((cf.tau(&q, &qd, &qdd) - want.tau(&q, &qd, &qdd)).norm() < 1e-12);
}

/// A robot file with `[base]`, origin/axis joints and a tool offset: FK by hand.
#[test]
fn origin_axis_base_and_tool_fields_mean_what_they_say() {
    let text = r#"
        name = "two joints the URDF way"
        gravity = [0.0, 0.0, -9.81]
        [base]
        xyz = [1.0, 0.0, 0.5]
        rpy = [0.0, 0.0, "pi/2"]          # base turned a quarter about world z
        [[joint]]
        name = "shoulder"
        kind = "revolute"
        origin = { xyz = [0.0, 0.0, 0.3] }
        axis = [0.0, 1.0, 0.0]            # about y of the joint frame
        [[joint]]
        name = "slide"
        kind = "prismatic"
        origin = { xyz = [0.4, 0.0, 0.0], rpy = ["pi/2", 0.0, 0.0] }
        axis = [1.0, 0.0, 0.0]
        [tool]
        xyz = [0.0, 0.0, 0.1]
    "#;
    let robot = Robot::from_toml_str(text).unwrap();
    // q = (pi/2, 0.2): the shoulder turns x onto -z (about y); the slide sits 0.4 along that
    // direction and slides 0.2 further along it; its frame's z is along y of frame 1 (roll
    // pi/2 turns z onto -y... ) so the tool's 0.1 along z goes along -y of frame 1 = -y of
    // frame 0.
    //   frame 1 (in frame 0): origin (0, 0, 0.3), R = Ry(pi/2): x -> -z, z -> x.
    //   joint 2 origin: (0, 0, 0.3) + R (0.4, 0, 0) = (0, 0, -0.1); slide 0.2 along R Rx x = -z: (0, 0, -0.3).
    //   tool: + R Rx(pi/2) (0, 0, 0.1) = R (0, -0.1, 0) = (0, -0.1, 0): tool at (0, -0.1, -0.3) in frame 0.
    //   world: base Rz(pi/2) (x, y, z) = (-y, x, z), plus (1, 0, 0.5): (1.1, 0, 0.2).
    let q = [std::f64::consts::FRAC_PI_2, 0.2];
    let tool = reference_tool_pose(&robot, &q).unwrap().translation.vector;
    assert!((tool - Vector3::new(1.1, 0.0, 0.2)).norm() < 1e-12, "{tool}");
    let mut ws = KinData::new(&robot);
    let fast = forward_kinematics(&robot, &mut ws, &q).unwrap()[2].translation.vector;
    assert!((fast - tool).norm() < 1e-12);
    // Round trip through the robot file keeps the meaning.
    let again = Robot::from_toml_str(&robot.to_toml_string()).unwrap();
    assert_eq!(again, robot);
    // Massless links: no torque anywhere.
    let mut dw = DynData::new(&robot);
    assert!(
        DVector::from_column_slice(rnea(&robot, &mut dw, &q, &[0.0; 2], &[0.0; 2]).unwrap()).norm() == 0.0
    );
}

/// Wrong uses of the new fields are errors naming the line and field.
#[test]
fn conflicting_and_degenerate_fields_are_errors() {
    let cases = [
        (
            "[[joint]]\nkind = \"revolute\"\nalpha = 0.1\norigin = { xyz = [0, 0, 1] }\n",
            ":3:",
            "alpha",
            "not both",
        ),
        ("[[joint]]\nkind = \"revolute\"\naxis = [1, 0, 0]\n", ":3:", "axis", "needs `origin`"),
        ("[[joint]]\nkind = \"revolute\"\norigin = {}\naxis = [0, 0, 0]\n", ":4:", "axis", "nonzero"),
        ("[[joint]]\nkind = \"revolute\"\n[tool]\na = 1\nxyz = [0, 0, 1]\n", ":3:", "tool", "not both"),
        ("[base]\nxyz = [0, 0]\n[[joint]]\nkind = \"revolute\"\n", ":2:", "base.xyz", "3"),
        (
            "[base]\nrpy = [0, \"pi/x\", 0]\n[[joint]]\nkind = \"revolute\"\n",
            ":2:",
            "base.rpy[1]",
            "does not parse",
        ),
    ];
    for (text, line, field, words) in cases {
        let e = Robot::from_toml_str(text).unwrap_err().to_string();
        assert!(e.contains(line) && e.contains(field) && e.contains(words), "{text}\n=> {e}");
    }
}
