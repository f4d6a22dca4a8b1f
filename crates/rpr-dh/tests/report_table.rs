//! The report's DH table: matrices (1)–(4) of the ME-452 report and their product T04.

use nalgebra::{Matrix4, Vector3};
use proptest::prelude::*;
use rpr_dh::Robot;
use rpr_dh::strategy::{reference_frames, reference_tool_pose};

fn report_t01(t1: f64) -> Matrix4<f64> {
    let (s1, c1) = t1.sin_cos();
    Matrix4::new(c1, -s1, 0.0, 0.0, s1, c1, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0)
}

fn report_t12(l1: f64, d2: f64) -> Matrix4<f64> {
    Matrix4::new(1.0, 0.0, 0.0, l1, 0.0, 0.0, -1.0, -d2, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0)
}

fn report_t23(t3: f64) -> Matrix4<f64> {
    let (s3, c3) = t3.sin_cos();
    Matrix4::new(c3, -s3, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, -s3, -c3, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0)
}

fn report_t34(l3: f64) -> Matrix4<f64> {
    Matrix4::new(1.0, 0.0, 0.0, l3, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0)
}

/// The report's printed T04 (its FK equations (5)–(6)).
fn report_t04(l1: f64, l3: f64, t1: f64, d2: f64, t3: f64) -> Matrix4<f64> {
    let (s1, c1) = t1.sin_cos();
    let (s3, c3) = t3.sin_cos();
    let c13 = c1 * c3 - s1 * s3;
    let s13 = c1 * s3 + c3 * s1;
    Matrix4::new(
        c13,
        -s13,
        0.0,
        l3 * c13 + l1 * c1 + d2 * s1,
        s13,
        c13,
        0.0,
        l3 * s13 + l1 * s1 - d2 * c1,
        0.0,
        0.0,
        1.0,
        0.0,
        0.0,
        0.0,
        0.0,
        1.0,
    )
}

fn max_diff(a: &Matrix4<f64>, b: &Matrix4<f64>) -> f64 {
    (a - b).abs().max()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn each_row_is_the_reports_matrix(t1 in -4.0f64..4.0, d2 in -6.0f64..6.0, t3 in -4.0f64..4.0) {
        let robot = Robot::report_arm();
        let (l1, l3) = (0.8, 0.8);
        prop_assert!(max_diff(&robot.joint_transform(0, t1).to_homogeneous(), &report_t01(t1)) < 1e-14);
        prop_assert!(max_diff(&robot.joint_transform(1, d2).to_homogeneous(), &report_t12(l1, d2)) < 1e-14);
        prop_assert!(max_diff(&robot.joint_transform(2, t3).to_homogeneous(), &report_t23(t3)) < 1e-14);
        prop_assert!(max_diff(&robot.tool_transform().to_homogeneous(), &report_t34(l3)) < 1e-15);
        let t04 = reference_tool_pose(&robot, &[t1, d2, t3]).unwrap().to_homogeneous();
        prop_assert!(max_diff(&t04, &report_t04(l1, l3, t1, d2, t3)) < 1e-12);
        let product = report_t01(t1) * report_t12(l1, d2) * report_t23(t3) * report_t34(l3);
        prop_assert!(max_diff(&t04, &product) < 1e-12);
    }
}

#[test]
fn t04_at_the_reports_home_pose() {
    // q = (0, 2, 0): the report's Fig. 2, position (1.6, -2.0), phi = 0.
    let robot = Robot::report_arm();
    let frames = reference_frames(&robot, &[0.0, 2.0, 0.0]).unwrap();
    assert_eq!(frames.len(), 4);
    let p = frames[3].translation.vector;
    assert!((p - Vector3::new(1.6, -2.0, 0.0)).norm() < 1e-12, "{p}");
    let x_axis = frames[3].rotation * Vector3::x();
    assert!((x_axis - Vector3::x()).norm() < 1e-12);
    // the intermediate frames: frame 2 sits at the end of the prismatic stroke (0.8, -2, 0)
    let p2 = frames[1].translation.vector;
    assert!((p2 - Vector3::new(0.8, -2.0, 0.0)).norm() < 1e-12, "{p2}");
}

#[test]
fn report_arm_is_planar_and_structured_as_the_report() {
    let robot = Robot::report_arm();
    assert!(robot.is_planar());
    assert_eq!(robot.gravity(), Vector3::new(0.0, -9.81, 0.0));
    assert_eq!(robot.total_mass(), 3.0);
    let names: Vec<&str> = robot.joints().iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, ["theta1", "d2", "theta3"]);
    // rod inertia m l^2/12 about the COM
    assert!((robot.joint(0).link.inertia[(2, 2)] - 0.64 / 12.0).abs() < 1e-15);
    // the FK sweep runs d2 from 2 to 5 m: inside the limits
    assert!(robot.joint(1).limits.contains(2.0) && robot.joint(1).limits.contains(5.0));
}
