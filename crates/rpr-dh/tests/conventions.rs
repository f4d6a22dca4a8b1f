//! Standard and modified DH describe the same arms.

use std::f64::consts::PI;

use nalgebra::Vector3;
use proptest::prelude::*;
use rpr_dh::strategy::reference_tool_pose;
use rpr_dh::{Convention, DhRow, Joint, JointKind, Robot};

/// A standard-DH chain with rows (theta_i, d_i, a_i, alpha_i) is the modified-DH chain with
/// rows shifted by one: modified row i = (alpha_{i-1}, a_{i-1}, d_i, theta_i) (alpha_0 = a_0 = 0),
/// and tool (alpha_n, a_n, 0, 0). Both give the same tool pose for every q.
fn standard_to_modified(std_rows: &[(JointKind, DhRow)]) -> (Vec<Joint>, Vec<Joint>, DhRow) {
    let standard: Vec<Joint> =
        std_rows.iter().enumerate().map(|(i, (k, r))| Joint::new(format!("j{i}"), *k, *r)).collect();
    let mut modified = Vec::new();
    let (mut prev_alpha, mut prev_a) = (0.0, 0.0);
    for (i, (k, r)) in std_rows.iter().enumerate() {
        modified.push(Joint::new(format!("j{i}"), *k, DhRow::new(prev_alpha, prev_a, r.d, r.theta)));
        prev_alpha = r.alpha;
        prev_a = r.a;
    }
    (standard, modified, DhRow::new(prev_alpha, prev_a, 0.0, 0.0))
}

#[test]
fn planar_3r_textbook_arm() {
    // Spong's planar 3R (standard) against Craig's (modified): x = a1 c1 + a2 c12 + a3 c123.
    let (a1, a2, a3) = (1.0, 0.8, 0.5);
    let rows = [
        (JointKind::Revolute, DhRow::new(0.0, a1, 0.0, 0.0)),
        (JointKind::Revolute, DhRow::new(0.0, a2, 0.0, 0.0)),
        (JointKind::Revolute, DhRow::new(0.0, a3, 0.0, 0.0)),
    ];
    let (standard, modified, tool) = standard_to_modified(&rows);
    let g = Vector3::new(0.0, -9.81, 0.0);
    let s = Robot::new("s", Convention::Standard, g, standard, DhRow::IDENTITY).unwrap();
    let m = Robot::new("m", Convention::Modified, g, modified, tool).unwrap();
    for q in [[0.3, -0.7, 1.1], [PI, PI / 2.0, -PI / 3.0], [0.0, 0.0, 0.0]] {
        let ts = reference_tool_pose(&s, &q).unwrap();
        let tm = reference_tool_pose(&m, &q).unwrap();
        let want = Vector3::new(
            a1 * q[0].cos() + a2 * (q[0] + q[1]).cos() + a3 * (q[0] + q[1] + q[2]).cos(),
            a1 * q[0].sin() + a2 * (q[0] + q[1]).sin() + a3 * (q[0] + q[1] + q[2]).sin(),
            0.0,
        );
        assert!((ts.translation.vector - want).norm() < 1e-12);
        assert!((tm.translation.vector - want).norm() < 1e-12);
        assert!(ts.rotation.angle_to(&tm.rotation) < 1e-12);
    }
    // and the shipped standard-DH example is that arm
    let file =
        Robot::from_toml_file(concat!(env!("CARGO_MANIFEST_DIR"), "/../../configs/planar-3r-standard.toml"))
            .unwrap();
    assert_eq!(file.convention(), Convention::Standard);
    assert!(file.is_planar());
    let q = [0.3, -0.7, 1.1];
    assert!(
        (reference_tool_pose(&file, &q).unwrap().translation.vector
            - reference_tool_pose(&s, &q).unwrap().translation.vector)
            .norm()
            < 1e-12
    );
}

#[test]
fn puma_like_spatial_arm() {
    // A spatial 3-joint arm with twists: standard rows (theta, d, a, alpha).
    let rows = [
        (JointKind::Revolute, DhRow::new(PI / 2.0, 0.0, 0.66, 0.0)),
        (JointKind::Revolute, DhRow::new(0.0, 0.43, 0.0, 0.0)),
        (JointKind::Prismatic, DhRow::new(-PI / 2.0, 0.02, 0.15, 0.3)),
    ];
    let (standard, modified, tool) = standard_to_modified(&rows);
    let g = Vector3::new(0.0, 0.0, -9.81);
    let s = Robot::new("s", Convention::Standard, g, standard, DhRow::IDENTITY).unwrap();
    let m = Robot::new("m", Convention::Modified, g, modified, tool).unwrap();
    assert!(!s.is_planar());
    let q = [0.4, -1.2, 0.25];
    let (ts, tm) = (reference_tool_pose(&s, &q).unwrap(), reference_tool_pose(&m, &q).unwrap());
    assert!((ts.translation.vector - tm.translation.vector).norm() < 1e-12);
    assert!(ts.rotation.angle_to(&tm.rotation) < 1e-12);
}

fn std_rows() -> impl Strategy<Value = Vec<(JointKind, DhRow)>> {
    prop::collection::vec(
        (
            prop_oneof![Just(JointKind::Revolute), Just(JointKind::Prismatic)],
            -PI..PI,
            -1.0f64..1.0,
            -1.0f64..1.0,
            -PI..PI,
        )
            .prop_map(|(k, alpha, a, d, theta)| (k, DhRow::new(alpha, a, d, theta))),
        1..=7,
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn shifted_rows_give_the_same_tool_pose(rows in std_rows(), seed in prop::collection::vec(-3.0f64..3.0, 7)) {
        let (standard, modified, tool) = standard_to_modified(&rows);
        let g = Vector3::new(0.0, 0.0, -9.81);
        let s = Robot::new("s", Convention::Standard, g, standard, DhRow::IDENTITY).unwrap();
        let m = Robot::new("m", Convention::Modified, g, modified, tool).unwrap();
        let q = &seed[..rows.len()];
        let (ts, tm) = (reference_tool_pose(&s, q).unwrap(), reference_tool_pose(&m, q).unwrap());
        prop_assert!((ts.translation.vector - tm.translation.vector).norm() < 1e-12);
        prop_assert!(ts.rotation.angle_to(&tm.rotation) < 1e-12);
    }

    #[test]
    fn placement_split_equals_the_row(robot in rpr_dh::strategy::robots(1..=7), q in -3.0f64..3.0) {
        for (i, j) in robot.joints().iter().enumerate() {
            let direct = j.dh().unwrap().joint_transform(robot.convention(), j.kind, q);
            let split = robot.joint_transform(i, q);
            prop_assert!((direct.to_homogeneous() - split.to_homogeneous()).abs().max() < 1e-13);
        }
    }
}
