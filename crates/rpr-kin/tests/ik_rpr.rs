//! Closed-form RPR inverse kinematics: PHYSICS.md's reference values, round trips on
//! random RPR arms (with and without offsets), the report's errors, and error cases.

mod common;

use std::f64::consts::{FRAC_PI_2, PI};

use common::*;
use proptest::prelude::*;
use rpr_dh::Robot;
use rpr_dh::strategy::{robots, rpr_arms};
use rpr_kin::*;

#[test]
fn physics_md_reference_values() {
    let robot = Robot::report_arm();
    let ws = KinData::new(&robot);
    let [plus, minus] = ik_closed_form(&robot, &ws, PlanarPose::new(1.5, 2.0, FRAC_PI_2)).unwrap();
    let want_plus = [1.8159855, 1.7464249, -0.2451891];
    let want_minus = [-0.4665036, -1.7464249, 2.0372999];
    for k in 0..3 {
        assert!((plus.q[k] - want_plus[k]).abs() < 1e-7, "{:?}", plus.q);
        assert!((minus.q[k] - want_minus[k]).abs() < 1e-7, "{:?}", minus.q);
    }
    assert_eq!((plus.branch, minus.branch), (RprBranch::D2Plus, RprBranch::D2Minus));
    assert_eq!((plus.branch.to_string().as_str(), minus.branch.name()), ("d2+", "d2-"));
    assert!(plus.within_limits);
    assert!(!minus.within_limits, "d2 < 0 is below the report arm's lower limit 0");
    assert_eq!("d2-".parse::<RprBranch>().unwrap(), RprBranch::D2Minus);
    assert!("d3+".parse::<RprBranch>().is_err());
}

/// Regression: the report's Table 3 answer does not reach its target.
#[test]
fn report_table3_answer_misses_the_target() {
    let robot = Robot::report_arm();
    let ws = KinData::new(&robot);
    let p = planar_pose(&robot, &ws, &[1.5017, 1.7464, 0.0691]).unwrap();
    assert!((p.x - 1.7975).abs() < 1e-4 && (p.y - 1.4776).abs() < 1e-4, "{p}");
    assert!((p.x - 1.5).abs() > 0.29 && (p.y - 2.0).abs() > 0.5);
}

/// The report's printed IK (eq. 8-9 with its discriminant d2² − l1² − x'²), verbatim.
fn report_printed_ik(x: f64, y: f64, phi: f64, l1: f64, l3: f64) -> [f64; 3] {
    let xp = x - l3 * phi.cos();
    let yp = y - l3 * phi.sin();
    let d2 = (xp * xp + yp * yp - l1 * l1).sqrt();
    let t1 = 2.0 * ((d2 + (d2 * d2 - l1 * l1 - xp * xp).sqrt()) / (l1 + xp)).atan();
    [t1, d2, phi - t1]
}

#[test]
fn report_printed_formula_is_nan_where_ours_solves() {
    let robot = Robot::report_arm();
    let ws = KinData::new(&robot);
    let target = PlanarPose::new(1.5, 1.0, FRAC_PI_2);
    let printed = report_printed_ik(target.x, target.y, target.phi, 0.8, 0.8);
    assert!(printed[0].is_nan(), "{printed:?}");
    let sols = ik_closed_form(&robot, &ws, target).unwrap();
    for s in sols {
        assert!(s.q.iter().all(|v| v.is_finite()));
        assert!(planar_pose(&robot, &ws, &s.q).unwrap().max_error(&target) < 1e-12);
    }
}

#[test]
fn unreachable_pose_says_how_far_short() {
    let robot = Robot::report_arm();
    let ws = KinData::new(&robot);
    // wrist point (0.3, 0.0): 0.5 m short of l1 = 0.8
    let err = ik_closed_form(&robot, &ws, PlanarPose::new(1.1, 0.0, 0.0)).unwrap_err();
    match &err {
        KinError::Unreachable { short, minimum, .. } => {
            assert!((short - 0.5).abs() < 1e-12 && (minimum - 0.8).abs() < 1e-15)
        }
        e => panic!("{e}"),
    }
    assert!(err.to_string().contains("short"), "{err}");
    let nan = ik_closed_form(&robot, &ws, PlanarPose::new(f64::NAN, 0.0, 0.0)).unwrap_err();
    assert!(matches!(nan, KinError::NotFinite { index: 0, .. }));
}

#[test]
fn boundary_pose_gives_the_double_root() {
    // d2 = 0 is the singular configuration: both branches coincide and are exact.
    let robot = Robot::report_arm();
    let ws = KinData::new(&robot);
    let q = [0.7, 0.0, -0.3];
    let target = planar_pose(&robot, &ws, &q).unwrap();
    let [a, b] = ik_closed_form(&robot, &ws, target).unwrap();
    assert!(a.q[1].abs() < 1e-7 && b.q[1].abs() < 1e-7);
    assert!(same_angle(a.q[0], 0.7, 1e-7) && same_angle(a.q[2], -0.3, 1e-7));
}

#[test]
fn standard_dh_rpr_arms_are_recognised() {
    use proptest::strategy::ValueTree;
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    for _ in 0..16 {
        let robot = rpr_standard_arms().new_tree(&mut runner).unwrap().current();
        let ws = KinData::new(&robot);
        assert!(ws.is_planar() && ws.rpr_arm().is_some(), "{:?}", ws.rpr_rejection());
    }
}

#[test]
fn other_structures_are_rejected_with_the_reason() {
    use nalgebra::Vector3;
    use rpr_dh::{Convention, DhRow, Joint, JointKind};
    let mk = |kinds: &[JointKind]| {
        let joints = kinds
            .iter()
            .enumerate()
            .map(|(i, &k)| {
                let alpha = if k == JointKind::Prismatic { FRAC_PI_2 } else { 0.0 };
                Joint::new(format!("j{i}"), k, DhRow::new(alpha, 0.5, 0.0, 0.0))
            })
            .collect();
        Robot::new("other", Convention::Modified, Vector3::zeros(), joints, DhRow::new(0.0, 0.3, 0.0, 0.0))
            .unwrap()
    };
    use JointKind::{Prismatic as P, Revolute as R};
    let cases: [(&[JointKind], &str); 3] =
        [(&[R, R], "2 joints"), (&[R, R, R], "revolute, revolute, revolute"), (&[R, P, R], "not planar")];
    for (kinds, why) in cases {
        let robot = mk(kinds);
        let ws = KinData::new(&robot);
        let err = ik_closed_form(&robot, &ws, PlanarPose::new(1.0, 1.0, 0.0)).unwrap_err();
        assert!(matches!(err, KinError::NotRpr { .. }), "{err}");
        assert!(err.to_string().contains(why), "{err}");
        assert!(ws.rpr_rejection().is_some());
    }
}

fn arm_and_q() -> impl Strategy<Value = (Robot, [f64; 3])> {
    (
        prop_oneof![Just(Robot::report_arm()), rpr_arms(), rpr_offset_arms()],
        prop::array::uniform3(0.0f64..1.0),
    )
        .prop_map(|(r, u)| {
            let q = q_in_limits_full(&r, &u);
            (r, q)
        })
}

/// Uniform inside the limits ([-pi, pi] and the prismatic range), staying 1e-6 clear of them.
fn q_in_limits_full(r: &Robot, u: &[f64; 3]) -> [f64; 3] {
    let mut q = [0.0; 3];
    for i in 0..3 {
        let l = r.joint(i).limits;
        q[i] = l.lower + 1e-6 + (l.upper - l.lower - 2e-6) * u[i];
    }
    q
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn fk_of_every_branch_is_the_target((robot, q) in arm_and_q(), dx in -3.0f64..3.0, dy in -3.0f64..3.0, phi in -PI..PI) {
        let ws = KinData::new(&robot);
        // targets: the FK of a random q, and a random reachable-or-not pose
        let t_fk = planar_pose(&robot, &ws, &q).unwrap();
        for target in [t_fk, PlanarPose::new(dx, dy, phi)] {
            match ik_closed_form(&robot, &ws, target) {
                Ok(sols) => for s in sols {
                    let p = planar_pose(&robot, &ws, &s.q).unwrap();
                    prop_assert!(p.max_error(&target) < 1e-9, "{} -> {:?} -> {}", target, s.q, p);
                    prop_assert!(s.q[0] > -PI && s.q[0] <= PI && s.q[2] > -PI && s.q[2] <= PI);
                    let lim = robot.joints().iter().zip(s.q).all(|(j, v)| j.limits.contains(v));
                    prop_assert_eq!(lim, s.within_limits);
                },
                Err(KinError::Unreachable { short, .. }) => prop_assert!(short > 0.0),
                Err(e) => prop_assert!(false, "{e}"),
            }
        }
    }

    #[test]
    fn ik_of_fk_contains_q((robot, q) in arm_and_q()) {
        let ws = KinData::new(&robot);
        let t = planar_pose(&robot, &ws, &q).unwrap();
        let sols = ik_closed_form(&robot, &ws, t).unwrap();
        let found = sols.iter().any(|s| {
            same_angle(s.q[0], q[0], 1e-7) && (s.q[1] - q[1]).abs() < 1e-7 && same_angle(s.q[2], q[2], 1e-7)
        });
        prop_assert!(found, "q = {:?}, solutions {:?}", q, sols);
        // and the solution equal to q is flagged within limits
        let s = sols.iter().find(|s| (s.q[1] - q[1]).abs() < 1e-7).unwrap();
        prop_assert!(s.within_limits, "{:?}", s);
    }

    #[test]
    fn non_rpr_robots_are_rejected_or_solved_exactly(robot in robots(1..=4)) {
        let ws = KinData::new(&robot);
        match ws.rpr_arm() {
            None => {
                let r = ik_closed_form(&robot, &ws, PlanarPose::new(0.5, 0.5, 0.0));
                let rejected = matches!(r, Err(KinError::NotRpr { .. }));
                prop_assert!(rejected, "{:?}", r);
            }
            Some(_) => prop_assert!(ws.is_planar()),
        }
    }
}

/// A target whose squared distance overflows f64 is a typed error, not a solution with NaN
/// or infinity in it (`rpr ik --pose 1e155,1e155,0` printed `null` for d2).
#[test]
fn far_targets_overflow_as_an_error() {
    let robot = rpr_dh::Robot::report_arm();
    let arm = rpr_kin::RprArm::recognise(&robot).unwrap();
    for (x, y) in [(1e155, 1e155), (-1e200, 0.0), (0.0, f64::MAX)] {
        match arm.solve(rpr_kin::PlanarPose::new(x, y, 0.0)) {
            Err(e @ rpr_kin::KinError::Overflow { .. }) => {
                let m = e.to_string();
                assert!(m.contains("too far away") && !m.contains("NaN") && m.len() < 300, "{m}");
            }
            other => panic!("({x}, {y}): {other:?}"),
        }
    }
    // Far but representable: finite solutions.
    let sols = arm.solve(rpr_kin::PlanarPose::new(1e150, 1e150, 0.0)).unwrap();
    assert!(sols.iter().all(|s| s.q.iter().all(|v| v.is_finite())));
}
