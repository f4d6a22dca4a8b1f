//! Forward kinematics, Jacobians and Jdot: reference values and cross-checks against
//! rpr-dh's frames and central differences, on the report's arm and random robots.

mod common;

use common::*;
use nalgebra::{Matrix3xX, Matrix6xX, Vector3};
use proptest::prelude::*;
use rpr_dh::Robot;
use rpr_dh::strategy::{any_robots as robots, rpr_arms};
use rpr_kin::*;

#[test]
fn report_arm_fk_reference() {
    let robot = Robot::report_arm();
    let mut ws = KinData::new(&robot);
    let f = forward_kinematics(&robot, &mut ws, &[0.0, 2.0, 0.0]).unwrap();
    let p = f[3].translation.vector;
    assert!((p - Vector3::new(1.6, -2.0, 0.0)).norm() < 1e-12, "{p}");
    let pp = planar_pose(&robot, &ws, &[0.0, 2.0, 0.0]).unwrap();
    assert!((pp.x - 1.6).abs() < 1e-12 && (pp.y + 2.0).abs() < 1e-12 && pp.phi == 0.0, "{pp}");
    // PHYSICS.md closed form: px = l3 c13 + l1 c1 + d2 s1, py = l3 s13 + l1 s1 - d2 c1, phi = t1 + t3.
    for q in [[0.3, 1.2, -0.7], [-2.0, 4.0, 3.0], [1.0, 0.0, 0.5]] {
        let (t1, d2, t3) = (q[0], q[1], q[2]);
        let p = planar_pose(&robot, &ws, &q).unwrap();
        let px = 0.8 * (t1 + t3).cos() + 0.8 * t1.cos() + d2 * t1.sin();
        let py = 0.8 * (t1 + t3).sin() + 0.8 * t1.sin() - d2 * t1.cos();
        assert!((p.x - px).abs() < 1e-12 && (p.y - py).abs() < 1e-12 && (p.phi - (t1 + t3)).abs() < 1e-15);
    }
}

#[test]
fn wrong_inputs_are_errors() {
    let robot = Robot::report_arm();
    let mut ws = KinData::new(&robot);
    assert!(matches!(
        forward_kinematics(&robot, &mut ws, &[0.0, 1.0]),
        Err(KinError::Dimension { what: "q", expected: 3, got: 2 })
    ));
    assert!(matches!(
        planar_pose(&robot, &ws, &[0.0, f64::NAN, 0.0]),
        Err(KinError::NotFinite { index: 1, .. })
    ));
    assert!(forward_kinematics_alloc(&robot, &[0.0; 4]).is_err());
    assert!(tool_pose(&robot, &mut ws, &[0.0, f64::INFINITY, 0.0]).is_err());
    assert!(jacobian_dot(&robot, &mut ws, &[0.0; 3], &[0.0; 4]).is_err());
}

#[test]
fn non_planar_arm_has_no_planar_jacobian() {
    use rpr_dh::{Convention, DhRow, Joint, JointKind};
    let joints = vec![
        Joint::new("a", JointKind::Revolute, DhRow::IDENTITY),
        Joint::new("b", JointKind::Revolute, DhRow::new(std::f64::consts::FRAC_PI_2, 0.5, 0.0, 0.0)),
    ];
    let robot =
        Robot::new("spatial", Convention::Modified, Vector3::zeros(), joints, DhRow::new(0.0, 0.4, 0.0, 0.0))
            .unwrap();
    let mut ws = KinData::new(&robot);
    assert!(!ws.is_planar());
    let err = planar_jacobian(&robot, &mut ws, &[0.1, 0.2]).unwrap_err();
    assert!(matches!(err, KinError::NotPlanar { .. }));
    assert!(err.to_string().contains("joint 2"), "{err}");
    assert!(planar_jacobian_dot(&robot, &mut ws, &[0.1, 0.2], &[1.0, 1.0]).is_err());
    assert!(planar_pose(&robot, &ws, &[0.1, 0.2]).is_err());
    // The geometric Jacobian still works.
    assert!(jacobian(&robot, &mut ws, &[0.1, 0.2]).is_ok());
}

/// Central differences of the tool pose: 6 x n, [dp/dq; omega].
fn fd_jacobian(robot: &Robot, q: &[f64], h: f64) -> Matrix6xX<f64> {
    let n = q.len();
    let mut j = Matrix6xX::zeros(n);
    for i in 0..n {
        let (mut qp, mut qm) = (q.to_vec(), q.to_vec());
        qp[i] += h;
        qm[i] -= h;
        let (tp, tm) = (tool_pose_alloc(robot, &qp).unwrap(), tool_pose_alloc(robot, &qm).unwrap());
        let v = (tp.translation.vector - tm.translation.vector) / (2.0 * h);
        // vee of the skew part of R+ R-^T = exp([w] 2h): sin(|w| 2h) ~ |w| 2h to O(h^3).
        let d = (tp.rotation * tm.rotation.inverse()).into_inner();
        let w = Vector3::new(d[(2, 1)] - d[(1, 2)], d[(0, 2)] - d[(2, 0)], d[(1, 0)] - d[(0, 1)]) / (4.0 * h);
        j.fixed_view_mut::<3, 1>(0, i).copy_from(&v);
        j.fixed_view_mut::<3, 1>(3, i).copy_from(&w);
    }
    j
}

fn fd_planar_jacobian(robot: &Robot, ws: &KinData, q: &[f64], h: f64) -> Matrix3xX<f64> {
    let n = q.len();
    let mut j = Matrix3xX::zeros(n);
    for i in 0..n {
        let (mut qp, mut qm) = (q.to_vec(), q.to_vec());
        qp[i] += h;
        qm[i] -= h;
        let (a, b) = (planar_pose(robot, ws, &qp).unwrap(), planar_pose(robot, ws, &qm).unwrap());
        j[(0, i)] = (a.x - b.x) / (2.0 * h);
        j[(1, i)] = (a.y - b.y) / (2.0 * h);
        j[(2, i)] = (a.phi - b.phi) / (2.0 * h);
    }
    j
}

fn unit_vec(n: usize) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(0.0f64..1.0, n)
}

fn robot_and_states() -> impl Strategy<Value = (Robot, Vec<f64>, Vec<f64>)> {
    robots(1..=7).prop_flat_map(|r| {
        let n = r.dof();
        (Just(r), unit_vec(n), prop::collection::vec(-2.0f64..2.0, n))
    })
}

fn planar_and_states() -> impl Strategy<Value = (Robot, Vec<f64>, Vec<f64>)> {
    prop_oneof![planar_robots(), rpr_arms(), rpr_offset_arms(), rpr_standard_arms()].prop_flat_map(|r| {
        let n = r.dof();
        (Just(r), unit_vec(n), prop::collection::vec(-2.0f64..2.0, n))
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn frames_match_rpr_dh((robot, u, _) in robot_and_states()) {
        let q = q_in_limits(&robot, &u);
        let want = rpr_dh::strategy::reference_frames(&robot, &q).unwrap();
        let mut ws = KinData::new(&robot);
        let got = forward_kinematics(&robot, &mut ws, &q).unwrap().to_vec();
        let once = forward_kinematics_alloc(&robot, &q).unwrap();
        prop_assert_eq!(&got, &once);
        for (g, w) in got.iter().zip(&want) {
            let w = from_isometry(w);
            prop_assert!((g.to_homogeneous() - w.to_homogeneous()).abs().max() < 1e-12);
        }
        let t = tool_pose_alloc(&robot, &q).unwrap();
        prop_assert!((t.to_homogeneous() - got[robot.dof()].to_homogeneous()).abs().max() < 1e-12);
        let t2 = tool_pose(&robot, &mut ws, &q).unwrap();
        prop_assert!((t.to_homogeneous() - t2.to_homogeneous()).abs().max() < 1e-12);
    }

    #[test]
    fn geometric_jacobian_is_central_difference_of_fk((robot, u, _) in robot_and_states()) {
        let q = q_in_limits(&robot, &u);
        let mut ws = KinData::new(&robot);
        let j = jacobian(&robot, &mut ws, &q).unwrap().clone();
        let fd = fd_jacobian(&robot, &q, 1e-5);
        let err = (&j - &fd).abs().max();
        prop_assert!(err < 1e-6, "max |J - FD| = {err:e}\nJ = {j}\nFD = {fd}");
    }

    #[test]
    fn jdot_is_central_difference_of_j_along_a_motion((robot, u, qd) in robot_and_states()) {
        let q = q_in_limits(&robot, &u);
        let mut ws = KinData::new(&robot);
        let jd = jacobian_dot(&robot, &mut ws, &q, &qd).unwrap().clone();
        let h = 1e-5;
        let qp: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a + h * b).collect();
        let qm: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a - h * b).collect();
        let jp = jacobian(&robot, &mut ws, &qp).unwrap().clone();
        let jm = jacobian(&robot, &mut ws, &qm).unwrap().clone();
        let fd = (jp - jm) / (2.0 * h);
        let err = (&jd - &fd).abs().max();
        prop_assert!(err < 1e-6, "max |Jdot - FD| = {err:e}");
    }

    #[test]
    fn planar_pose_matches_spatial_fk((robot, u, _) in planar_and_states()) {
        let q = q_in_limits(&robot, &u);
        let ws = KinData::new(&robot);
        let p = planar_pose(&robot, &ws, &q).unwrap();
        let t = tool_pose_alloc(&robot, &q).unwrap();
        prop_assert!((p.x - t.translation.vector.x).abs() < 1e-12);
        prop_assert!((p.y - t.translation.vector.y).abs() < 1e-12);
        let r = t.rotation.matrix();
        let phi = r[(1, 0)].atan2(r[(0, 0)]);
        prop_assert!(same_angle(p.phi, phi, 1e-9), "phi {} vs {}", p.phi, phi);
    }

    #[test]
    fn planar_jacobian_is_central_difference_and_rows_of_j6((robot, u, _) in planar_and_states()) {
        let q = q_in_limits(&robot, &u);
        let mut ws = KinData::new(&robot);
        let jp = planar_jacobian(&robot, &mut ws, &q).unwrap().clone();
        let fd = fd_planar_jacobian(&robot, &ws, &q, 1e-5);
        prop_assert!((&jp - &fd).abs().max() < 1e-6, "J = {jp}\nFD = {fd}");
        let j6 = jacobian(&robot, &mut ws, &q).unwrap().clone();
        for c in 0..robot.dof() {
            for (r, r6) in [(0, 0), (1, 1), (2, 5)] {
                prop_assert!((jp[(r, c)] - j6[(r6, c)]).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn planar_jdot_is_central_difference((robot, u, qd) in planar_and_states()) {
        let q = q_in_limits(&robot, &u);
        let mut ws = KinData::new(&robot);
        let (j0, jd) = planar_jacobian_and_dot(&robot, &mut ws, &q, &qd).unwrap();
        let (j0, jd) = (j0.clone(), jd.clone());
        let h = 1e-5;
        let qp: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a + h * b).collect();
        let qm: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a - h * b).collect();
        let jp = planar_jacobian(&robot, &mut ws, &qp).unwrap().clone();
        let jm = planar_jacobian(&robot, &mut ws, &qm).unwrap().clone();
        prop_assert!((&jd - (jp - jm) / (2.0 * h)).abs().max() < 1e-6);
        let j = planar_jacobian(&robot, &mut ws, &q).unwrap();
        prop_assert!((j - j0).abs().max() < 1e-15);
    }

    #[test]
    fn report_arm_det_is_minus_d2(t1 in -3.0f64..3.0, d2 in -5.0f64..5.0, t3 in -3.0f64..3.0) {
        let robot = Robot::report_arm();
        let mut ws = KinData::new(&robot);
        let j = planar_jacobian(&robot, &mut ws, &[t1, d2, t3]).unwrap();
        let det = j.fixed_view::<3, 3>(0, 0).determinant();
        prop_assert!((det + d2).abs() < 1e-12, "det {det} d2 {d2}");
    }

    #[test]
    fn joint_rates_invert_the_jacobian(t1 in -3.0f64..3.0, d2 in 0.5f64..5.0, t3 in -3.0f64..3.0,
                                       xd in prop::array::uniform3(-1.0f64..1.0),
                                       xdd in prop::array::uniform3(-1.0f64..1.0)) {
        let robot = Robot::report_arm();
        let mut ws = KinData::new(&robot);
        let q = [t1, d2, t3];
        let r = planar_joint_rates(&robot, &mut ws, &q, xd, xdd).unwrap();
        let (j, jd) = planar_jacobian_and_dot(&robot, &mut ws, &q, &r.qd).unwrap();
        let (j, jd) = (j.clone(), jd.clone());
        let qd = nalgebra::DVector::from_row_slice(&r.qd);
        let qdd = nalgebra::DVector::from_row_slice(&r.qdd);
        let v = &j * &qd;
        let a = &j * &qdd + &jd * &qd;
        for k in 0..3 {
            prop_assert!((v[k] - xd[k]).abs() < 1e-9 && (a[k] - xdd[k]).abs() < 1e-9);
        }
    }
}

#[test]
fn singular_rates_and_measures() {
    let robot = Robot::report_arm();
    let mut ws = KinData::new(&robot);
    let err = planar_joint_rates(&robot, &mut ws, &[0.5, 0.0, 0.2], [0.1, 0.0, 0.0], [0.0; 3]).unwrap_err();
    assert!(matches!(err, KinError::Singular { .. }), "{err}");
    let s = planar_singularity(&robot, &mut ws, &[0.5, 2.0, 0.2]).unwrap();
    assert!(!s.singular && (s.det.unwrap() + 2.0).abs() < 1e-12);
    assert!((s.manipulability - 2.0).abs() < 1e-9, "{s:?}"); // |det| for a square J
    assert!(s.condition_number.is_finite() && s.condition_number >= 1.0);
    let s0 = planar_singularity(&robot, &mut ws, &[0.5, 1e-12, 0.2]).unwrap();
    assert!(s0.singular && s0.condition_number > 1e9);
    let s6 = spatial_singularity(&robot, &mut ws, &[0.5, 2.0, 0.2]).unwrap();
    assert_eq!(s6.singular_values.len(), 3);
    assert!((manipulability(ws.jacobian()) - s6.manipulability).abs() < 1e-12);
    assert!(condition_number(ws.jacobian()) >= 1.0);
}

#[test]
fn allocating_twins_agree() {
    let robot = Robot::report_arm();
    let mut ws = KinData::new(&robot);
    let (q, qd) = ([0.3, 1.5, -0.2], [0.4, -0.1, 0.7]);
    assert_eq!(planar_pose_alloc(&robot, &q).unwrap(), planar_pose(&robot, &ws, &q).unwrap());
    assert_eq!(&jacobian_alloc(&robot, &q).unwrap(), jacobian(&robot, &mut ws, &q).unwrap());
    assert_eq!(
        &jacobian_dot_alloc(&robot, &q, &qd).unwrap(),
        jacobian_dot(&robot, &mut ws, &q, &qd).unwrap()
    );
    assert_eq!(&planar_jacobian_alloc(&robot, &q).unwrap(), planar_jacobian(&robot, &mut ws, &q).unwrap());
    let pj = planar_jacobian_dot_alloc(&robot, &q, &qd).unwrap();
    assert_eq!(&pj, planar_jacobian_dot(&robot, &mut ws, &q, &qd).unwrap());
    assert_eq!(
        forward_kinematics_alloc(&robot, &q).unwrap(),
        forward_kinematics(&robot, &mut ws, &q).unwrap()
    );
    let t = PlanarPose::new(1.5, 2.0, 1.0);
    assert_eq!(ik_closed_form_alloc(&robot, t).unwrap(), ik_closed_form(&robot, &ws, t).unwrap());
}
