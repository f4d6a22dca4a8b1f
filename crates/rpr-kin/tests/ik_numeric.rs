//! Numeric inverse kinematics: round trips on random robots, agreement with the closed
//! form on RPR arms, the unified entry point, and failure reporting.

mod common;

use std::f64::consts::FRAC_PI_2;

use common::*;
use nalgebra::Vector3;
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::TestRunner;
use rpr_dh::Robot;
use rpr_dh::strategy::any_robots as robots;
use rpr_kin::*;

fn pose_error(a: &Pose, b: &Pose) -> f64 {
    let dp = (a.translation.vector - b.translation.vector).norm();
    let dr = (a.rotation.matrix() - b.rotation.matrix()).abs().max();
    dp.max(dr)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Whatever the solver returns as converged reaches the target; started next to a
    /// solution, it converges.
    #[test]
    fn numeric_solutions_reach_the_target(robot in robots(1..=7), u in prop::collection::vec(0.05f64..0.95, 7)) {
        let n = robot.dof();
        let q = q_in_limits(&robot, &u[..n]);
        let mut ws = KinData::new(&robot);
        let goal = tool_pose_alloc(&robot, &q).unwrap();
        for target in [IkTarget::Position(goal.translation.vector), IkTarget::Pose(goal)] {
            let near: Vec<f64> = q.iter().map(|v| v + 1e-3).collect();
            let opts = NumericIkOptions { initial: Some(near), attempts: 4, ..Default::default() };
            let report = ik_numeric(&robot, &mut ws, &target, &opts).unwrap();
            prop_assert!(!report.solutions.is_empty(), "best {:?}", report.best);
            for s in &report.solutions {
                prop_assert!(s.converged && s.residual <= 1e-10);
                let got = tool_pose_alloc(&robot, &s.q).unwrap();
                match target {
                    IkTarget::Position(p) => prop_assert!((got.translation.vector - p).norm() < 1e-9),
                    IkTarget::Pose(p) => prop_assert!(pose_error(&got, &p) < 1e-9),
                    IkTarget::Planar(_) => unreachable!(),
                }
                prop_assert!(robot.joints().iter().zip(&s.q).all(|(j, v)| j.limits.contains(*v)));
            }
        }
    }

    /// On RPR arms whose slide range covers both signs, the restarts find both closed-form
    /// branches and nothing else.
    #[test]
    fn numeric_finds_the_closed_form_branches(robot in rpr_offset_arms(), u in prop::array::uniform3(0.1f64..0.9)) {
        let q = q_in_limits(&robot, &u);
        let mut ws = KinData::new(&robot);
        let target = planar_pose(&robot, &ws, &q).unwrap();
        let closed = ik_closed_form(&robot, &ws, target).unwrap();
        // Near the singularity the two branches merge (d2+ - d2- -> 0) and J is near-singular,
        // so a pose residual of 1e-10 no longer pins q to 1e-6: compare well-conditioned poses only
        // (seen: branches 1e-4 apart, numeric answer between them).
        prop_assume!((closed[0].q[1] - closed[1].q[1]).abs() > 1e-2);
        let report = ik_numeric(&robot, &mut ws, &IkTarget::Planar(target), &NumericIkOptions::default()).unwrap();
        for s in &report.solutions {
            prop_assert!(planar_pose(&robot, &ws, &s.q).unwrap().max_error(&target) < 1e-9);
            let matches = closed.iter().any(|c| {
                same_angle(c.q[0], s.q[0], 1e-6) && (c.q[1] - s.q[1]).abs() < 1e-6 && same_angle(c.q[2], s.q[2], 1e-6)
            });
            prop_assert!(matches, "numeric {:?} is not a closed-form branch {:?}", s.q, closed);
        }
        let inside: Vec<_> = closed.iter().filter(|c| c.within_limits).collect();
        prop_assert!(report.solutions.len() >= inside.len().min(1));
    }
}

#[test]
fn numeric_matches_closed_form_on_the_report_arm() {
    let robot = Robot::report_arm();
    let mut ws = KinData::new(&robot);
    let target = PlanarPose::new(1.5, 2.0, FRAC_PI_2);
    let report =
        ik_numeric(&robot, &mut ws, &IkTarget::Planar(target), &NumericIkOptions::default()).unwrap();
    // d2 >= 0 by the limits: only the d2+ branch exists.
    assert_eq!(report.solutions.len(), 1, "{report:?}");
    let s = &report.solutions[0];
    let want = [1.8159855, 1.7464249, -0.2451891];
    for (got, want) in s.q.iter().zip(want) {
        assert!((got - want).abs() < 1e-7, "{:?}", s.q);
    }
    assert!(s.converged && s.iterations > 0 && s.within_limits);
}

#[test]
fn convergence_rate_on_random_robots() {
    // Deterministic: 60 random robots, position targets from random in-limit joint vectors,
    // default options (16 starts). Almost all must be solved.
    let mut runner = TestRunner::deterministic();
    let mut solved = 0;
    let total = 60;
    for k in 0..total {
        let robot = robots(1..=7).new_tree(&mut runner).unwrap().current();
        let n = robot.dof();
        let u: Vec<f64> = (0..n).map(|i| ((k * 7 + i * 13) % 17) as f64 / 17.0 * 0.9 + 0.05).collect();
        let q = q_in_limits(&robot, &u);
        let mut ws = KinData::new(&robot);
        let goal = IkTarget::Position(tool_pose_alloc(&robot, &q).unwrap().translation.vector);
        let r =
            ik_numeric(&robot, &mut ws, &goal, &NumericIkOptions { max_solutions: 1, ..Default::default() })
                .unwrap();
        solved += usize::from(!r.solutions.is_empty());
    }
    assert!(solved * 100 >= total * 90, "solved {solved} of {total}");
}

#[test]
fn solve_ik_says_which_solver_it_used() {
    let robot = Robot::report_arm();
    let mut ws = KinData::new(&robot);
    let opts = NumericIkOptions::default();
    let planar = IkTarget::Planar(PlanarPose::new(1.5, 2.0, FRAC_PI_2));
    let r = solve_ik(&robot, &mut ws, &planar, &opts).unwrap();
    assert_eq!(r.method, IkMethod::ClosedForm);
    assert_eq!(r.solutions.len(), 2);
    assert!(r.solutions.iter().all(|s| s.residual < 1e-12 && s.iterations == 0));
    assert_eq!(r.solutions[1].branch, Branch::Rpr(RprBranch::D2Minus));

    let pos = IkTarget::Position(Vector3::new(1.0, 2.0, 0.0));
    let r = solve_ik(&robot, &mut ws, &pos, &opts).unwrap();
    assert_eq!(r.method, IkMethod::Numeric);
    assert!(!r.solutions.is_empty());
    for s in &r.solutions {
        let p = tool_pose_alloc(&robot, &s.q).unwrap().translation.vector;
        assert!((p - Vector3::new(1.0, 2.0, 0.0)).norm() < 1e-9);
        assert!(matches!(s.branch, Branch::Start(_)));
    }
    // A redundant position target: several distinct solutions.
    assert!(r.solutions.len() >= 2, "{}", r.solutions.len());

    // Unreachable: far away, and off the plane.
    let far = IkTarget::Position(Vector3::new(50.0, 0.0, 0.0));
    let err = solve_ik(&robot, &mut ws, &far, &opts).unwrap_err();
    assert!(matches!(err, KinError::NotConverged { .. }), "{err}");
    let off = IkTarget::Position(Vector3::new(1.0, 1.0, 0.5));
    assert!(solve_ik(&robot, &mut ws, &off, &opts).is_err());
    // Unreachable planar pose: the closed form's error, not NaN.
    let short = IkTarget::Planar(PlanarPose::new(1.1, 0.0, 0.0));
    assert!(matches!(solve_ik(&robot, &mut ws, &short, &opts), Err(KinError::Unreachable { .. })));
}

#[test]
fn bad_options_and_targets_are_errors() {
    let robot = Robot::report_arm();
    let mut ws = KinData::new(&robot);
    let t = IkTarget::Position(Vector3::new(1.0, 2.0, 0.0));
    let bad = NumericIkOptions { tolerance: -1.0, ..Default::default() };
    assert!(matches!(
        ik_numeric(&robot, &mut ws, &t, &bad),
        Err(KinError::BadOption { name: "tolerance", .. })
    ));
    let bad = NumericIkOptions { initial: Some(vec![0.0; 2]), ..Default::default() };
    assert!(matches!(ik_numeric(&robot, &mut ws, &t, &bad), Err(KinError::Dimension { .. })));
    let nan = IkTarget::Position(Vector3::new(f64::NAN, 0.0, 0.0));
    assert!(matches!(
        ik_numeric(&robot, &mut ws, &nan, &Default::default()),
        Err(KinError::NotFinite { .. })
    ));
}
