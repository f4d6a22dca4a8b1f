//! Task -> joint space through rpr-kin and torques through rpr-dh: PHYSICS.md's torque table,
//! FK(q(t)) = x(t), exact qd and qdd against central differences, failures named by time.

use rpr_dh::Robot;
use rpr_kin::{KinData, RprBranch, planar_pose};
use rpr_traj::{
    Branch, JointEvaluator, Motion, Path, PathMotion, Plan, Profile, Sampler, Side, Space, TrajError,
    Trajectory, Via, Waypoint,
};
use std::f64::consts::FRAC_PI_2;

fn pick_place() -> Trajectory {
    let plan = Plan::through(
        &[
            Waypoint::new(0.0, [1.5, 2.0, FRAC_PI_2]),
            Waypoint::new(1.0, [2.5, 2.0, FRAC_PI_2]),
            Waypoint::new(2.0, [2.5, 2.5, FRAC_PI_2]),
        ],
        Profile::Cubic,
        &Via::Stop,
    )
    .unwrap();
    Trajectory::new(Motion::Plan(plan), Space::Task, 0.01).with_branch(Branch::Rpr(RprBranch::D2Plus))
}

fn circle() -> Trajectory {
    let path = Path::circle([1.5, 2.5], 0.3, 1.0, FRAC_PI_2).unwrap();
    Trajectory::new(
        Motion::Path(PathMotion::new(path, 0.0, 1.0, Profile::Linear).unwrap()),
        Space::Task,
        0.01,
    )
    .with_branch(Branch::Rpr(RprBranch::D2Plus))
}

/// (t, side, q, tau), a row of PHYSICS.md's table.
type Row = (f64, Option<Side>, [f64; 3], [f64; 3]);

#[test]
fn pick_place_torques_equal_physics_md() {
    let robot = Robot::report_arm();
    let traj = pick_place();
    // (t, side, q, tau) from PHYSICS.md.
    let table: [Row; 6] = [
        (0.0, None, [1.815985, 1.746425, -0.245189], [11.499579, 16.403652, -2.4]),
        (0.5, None, [1.761110, 2.190890, -0.190314], [38.533552, 3.711456, 0.0]),
        (1.0, Some(Side::Left), [1.725670, 2.655184, -0.154873], [65.319066, -8.829891, 2.4]),
        (1.0, Some(Side::Right), [1.725670, 2.655184, -0.154873], [63.682857, 3.952011, 0.0]),
        (1.5, None, [1.815907, 2.777139, -0.245111], [48.086243, 4.761068, 0.0]),
        (2.0, None, [1.900167, 2.915476, -0.329370], [32.573074, 4.405353, 0.0]),
    ];
    let mut seen = 0;
    let report = Sampler::new(&robot, &traj)
        .unwrap()
        .for_each(|s| {
            for (t, side, q, tau) in &table {
                if s.t == *t && s.side == *side {
                    seen += 1;
                    for i in 0..3 {
                        assert!((s.q[i] - q[i]).abs() < 1e-6, "q at t = {t} {side:?}: {:?}", s.q);
                        assert!((s.tau[i] - tau[i]).abs() < 1e-6, "tau at t = {t} {side:?}: {:?}", s.tau);
                    }
                }
            }
        })
        .unwrap();
    assert_eq!(seen, 6, "every row of the table is a sample");
    assert!(report.is_clean(), "{:?}", report.excesses().collect::<Vec<_>>());
}

/// FK(q(t)) = x(t) and qd, qdd equal central differences of q(t), qd(t).
fn check_exact_rates(traj: &Trajectory, skip_near: &[f64]) {
    let robot = Robot::report_arm();
    let ws = KinData::new(&robot);
    let mut ev = JointEvaluator::new(&robot, traj).unwrap();
    let reference = &traj.motion;
    let h = 1e-5;
    let (start, end) = (reference.start(), reference.end());
    let mut checked = 0;
    for k in 0..=100 {
        let t = start + (end - start) * k as f64 / 100.0;
        let s0 = ev.eval(t, None).unwrap().clone();
        let x = reference.eval(t, Side::Right).unwrap();
        let p = planar_pose(&robot, &ws, &s0.q).unwrap();
        assert!((p.x - x.pos[0]).abs() < 1e-12 && (p.y - x.pos[1]).abs() < 1e-12, "FK at t = {t}");
        assert!((p.phi - x.pos[2]).abs() < 1e-12, "phi at t = {t}: {} vs {}", p.phi, x.pos[2]);
        if t - h < start || t + h > end || skip_near.iter().any(|b| (t - b).abs() < 2.0 * h) {
            continue;
        }
        let sm = ev.eval(t - h, None).unwrap().clone();
        let sp = ev.eval(t + h, None).unwrap().clone();
        for i in 0..3 {
            let fd_v = (sp.q[i] - sm.q[i]) / (2.0 * h);
            let fd_a = (sp.qd[i] - sm.qd[i]) / (2.0 * h);
            assert!(
                (s0.qd[i] - fd_v).abs() < 1e-6 * (1.0 + fd_v.abs()),
                "qd{i} at t = {t}: {} vs {fd_v}",
                s0.qd[i]
            );
            assert!(
                (s0.qdd[i] - fd_a).abs() < 1e-6 * (1.0 + fd_a.abs()),
                "qdd{i} at t = {t}: {} vs {fd_a}",
                s0.qdd[i]
            );
        }
        checked += 1;
    }
    assert!(checked > 90);
}

#[test]
fn circle_rates_are_exact() {
    check_exact_rates(&circle(), &[]);
}

#[test]
fn pick_place_rates_are_exact() {
    check_exact_rates(&pick_place(), &[1.0]);
}

#[test]
fn circle_follows_the_report_equations() {
    let robot = Robot::report_arm();
    let traj = circle();
    let mut n = 0;
    Sampler::new(&robot, &traj)
        .unwrap()
        .for_each(|s| {
            let w = std::f64::consts::TAU;
            let (x, y) = (1.5 + 0.3 * (w * s.t).cos(), 2.5 + 0.3 * (w * s.t).sin());
            assert!((s.pose[0] - x).abs() < 1e-12 && (s.pose[1] - y).abs() < 1e-12);
            // Uniform speed 0.3 * 2 pi m/s.
            assert!((s.pose_vel[0].hypot(s.pose_vel[1]) - 0.3 * w).abs() < 1e-12);
            n += 1;
        })
        .unwrap();
    assert_eq!(n, 101);
}

#[test]
fn joint_space_sweep_gives_consistent_task_rates() {
    // The report's FK sweep: q1 = pi/3 t, d2 = 2 + 3t, q3 = pi/3 t.
    let robot = Robot::report_arm();
    let third = std::f64::consts::FRAC_PI_3;
    let plan = Plan::through(
        &[Waypoint::new(0.0, [0.0, 2.0, 0.0]), Waypoint::new(1.0, [third, 5.0, third])],
        Profile::Linear,
        &Via::Stop,
    )
    .unwrap();
    let traj = Trajectory::new(Motion::Plan(plan), Space::Joint, 0.01);
    let mut ev = JointEvaluator::new(&robot, &traj).unwrap();
    let h = 1e-5;
    for k in 1..100 {
        let t = k as f64 / 100.0;
        let s = ev.eval(t, None).unwrap().clone();
        assert!((s.q[0] - third * t).abs() < 1e-14 && (s.q[1] - 2.0 - 3.0 * t).abs() < 1e-13);
        assert!((s.det_j + s.q[1]).abs() < 1e-12, "det J = -d2");
        let (m, p) = (ev.eval(t - h, None).unwrap().clone(), ev.eval(t + h, None).unwrap().clone());
        for i in 0..3 {
            let fd_v = (p.pose[i] - m.pose[i]) / (2.0 * h);
            let fd_a = (p.pose_vel[i] - m.pose_vel[i]) / (2.0 * h);
            assert!((s.pose_vel[i] - fd_v).abs() < 1e-6 * (1.0 + fd_v.abs()));
            assert!((s.pose_acc[i] - fd_a).abs() < 1e-6 * (1.0 + fd_a.abs()));
        }
    }
    // FK at t = 0 is the report's (1.6, -2.0).
    let s = ev.eval(0.0, None).unwrap();
    assert!((s.pose[0] - 1.6).abs() < 1e-12 && (s.pose[1] + 2.0).abs() < 1e-12);
}

/// A line whose wrist point (x, y - 0.8) passes 0.4 m from the base, inside the 0.8 m hole:
/// d2 = sqrt(x^2 - 0.48) falls to 0 where the wrist point is 0.8 m away, then the pose is out
/// of reach (d2 falls like a square root, so dt = 0.01 s steps from d2 = 0.1 m into the hole).
fn through_the_hole(tol: f64) -> (Trajectory, f64) {
    let line = Path::line([2.0, 1.2, FRAC_PI_2], [-2.0, 1.2, FRAC_PI_2]).unwrap();
    let mut traj = Trajectory::new(
        Motion::Path(PathMotion::new(line, 0.0, 4.0, Profile::Linear).unwrap()),
        Space::Task,
        0.01,
    )
    .with_branch(Branch::Rpr(RprBranch::D2Plus));
    traj.singular_tolerance = tol;
    // x = 2 - t, x' = x, y' = 0.4: d2 = sqrt(x^2 + 0.16 - 0.64) = 0 at x = sqrt(0.48), t = 2 - sqrt(0.48).
    (traj, 2.0 - 0.48f64.sqrt())
}

#[test]
fn driving_d2_through_zero_fails_at_the_singularity_with_its_time() {
    // y = 1.6 puts the wrist point on the line y' = 0.8, tangent to the 0.8 m hole at x = 0:
    // d2 = |x| = |2 - t| reaches 0 at t = 2 while every pose stays reachable.
    let robot = Robot::report_arm();
    let line = Path::line([2.0, 1.6, FRAC_PI_2], [-2.0, 1.6, FRAC_PI_2]).unwrap();
    let traj = Trajectory::new(
        Motion::Path(PathMotion::new(line, 0.0, 4.0, Profile::Linear).unwrap()),
        Space::Task,
        0.01,
    )
    .with_branch(Branch::Rpr(RprBranch::D2Plus));
    let mut sampler = Sampler::new(&robot, &traj).unwrap();
    let mut last_ok = f64::NAN;
    let err = loop {
        match sampler.next_sample().expect("the motion must fail before its end") {
            Ok(s) => last_ok = s.t,
            Err(e) => break e,
        }
    };
    let TrajError::Singular { t, det, ref q, .. } = err else { panic!("expected a singularity, got {err}") };
    assert!((t - 2.0).abs() < 1e-9, "t = {t}");
    assert!(det.abs() < 1e-3 && q[1].abs() < 1e-3, "{err}");
    assert!((last_ok - 1.99).abs() < 1e-9);
    assert!(err.to_string().contains(&format!("t = {t} s")), "{err}");
    assert!(sampler.next_sample().is_none(), "the sampler stops after an error");
}

#[test]
fn leaving_the_workspace_fails_with_its_time() {
    let robot = Robot::report_arm();
    let (traj, t_zero) = through_the_hole(1e-3);
    let err = Sampler::new(&robot, &traj).unwrap().for_each(|_| {}).unwrap_err();
    let TrajError::Unreachable { t, .. } = err else { panic!("expected unreachable, got {err}") };
    assert!(t > t_zero && t <= t_zero + 0.01 + 1e-9, "t = {t}, boundary at {t_zero}");
    assert!(
        err.to_string().contains("unreachable") && err.to_string().contains(&format!("t = {t} s")),
        "{err}"
    );
}

#[test]
fn joint_limits_stop_the_plan_and_excesses_are_warnings() {
    let robot = Robot::report_arm();
    // d2 from 1 m to -1 m: below its lower limit 0 m halfway.
    let plan = Plan::through(
        &[Waypoint::new(0.0, [0.0, 1.0, 0.0]), Waypoint::new(1.0, [0.0, -1.0, 0.0])],
        Profile::Linear,
        &Via::Stop,
    )
    .unwrap();
    let traj = Trajectory::new(Motion::Plan(plan), Space::Joint, 0.01);
    let err = Sampler::new(&robot, &traj).unwrap().for_each(|_| {}).unwrap_err();
    let TrajError::JointLimit { t, joint, ref name, .. } = err else { panic!("{err}") };
    assert!((t - 0.51).abs() < 1e-9 && joint == 2 && name == "d2", "{err}");

    // theta1 through 2.5 rad in 0.5 s with a cubic: peak 7.5 rad/s > 3 rad/s, a warning.
    let plan = Plan::through(
        &[Waypoint::new(0.0, [0.0, 2.0, 0.0]), Waypoint::new(0.5, [2.5, 2.0, 0.0])],
        Profile::Cubic,
        &Via::Stop,
    )
    .unwrap();
    let traj = Trajectory::new(Motion::Plan(plan), Space::Joint, 0.01);
    let report = Sampler::new(&robot, &traj).unwrap().for_each(|_| {}).unwrap();
    let ex: Vec<_> = report.excesses().collect();
    assert!(!ex.is_empty());
    let v = ex.iter().find(|e| e.kind == rpr_traj::LimitKind::Velocity).unwrap();
    assert_eq!((v.joint, v.name.as_str()), (0, "theta1"));
    assert!((v.peak - 7.5).abs() < 1e-9 && (v.peak_t - 0.25).abs() < 1e-12, "{v}");
    assert!(v.first_t > 0.0 && v.last_t < 0.5 && v.samples > 10);
    assert!(v.to_string().contains("velocity limit of 3 rad/s"), "{v}");
}

#[test]
fn task_space_needs_a_planar_three_joint_arm() {
    let robot =
        Robot::from_toml_str("[[joint]]\nkind = \"revolute\"\n[[joint]]\nkind = \"revolute\"\n").unwrap();
    let (traj, _) = through_the_hole(1e-3);
    assert!(matches!(JointEvaluator::new(&robot, &traj), Err(TrajError::NotPlanar3 { dof: 2, .. })));
}

#[test]
fn planar_3r_arm_follows_a_circle_by_numeric_ik() {
    // configs/planar-3r-standard.toml has no closed form: rpr-kin's numeric IK, seeded with
    // the previous sample, follows the solution continuously.
    let file =
        std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../configs/planar-3r-standard.toml");
    let robot = Robot::from_toml_file(file).unwrap();
    let ws = KinData::new(&robot);
    let q0 = [0.3, 0.8, -0.6];
    let x0 = planar_pose(&robot, &ws, &q0).unwrap();
    let circle = Path::circle([x0.x - 0.1, x0.y], 0.1, 1.0, x0.phi).unwrap();
    let traj = Trajectory::new(
        Motion::Path(PathMotion::new(circle, 0.0, 2.0, Profile::Quintic).unwrap()),
        Space::Task,
        0.01,
    );
    let mut ev = JointEvaluator::new(&robot, &traj).unwrap();
    let h = 1e-3;
    let mut prev: Option<Vec<f64>> = None;
    for k in 0..=200 {
        let t = k as f64 * 0.01;
        let s = ev.eval(t, None).unwrap().clone();
        let x = traj.motion.eval(t, Side::Right).unwrap();
        let fk = planar_pose(&robot, &ws, &s.q).unwrap();
        assert!(
            (fk.x - x.pos[0]).abs() < 1e-9
                && (fk.y - x.pos[1]).abs() < 1e-9
                && (fk.phi - x.pos[2]).abs() < 1e-9
        );
        if let Some(p) = &prev {
            let step: f64 = s.q.iter().zip(p).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            assert!(step < 0.05, "the joint path jumps by {step} at t = {t}");
        }
        prev = Some(s.q.clone());
        if k % 20 == 10 {
            let m = ev.eval(t - h, None).unwrap().clone();
            let p = ev.eval(t + h, None).unwrap().clone();
            ev.eval(t, None).unwrap();
            for i in 0..3 {
                let fd_v = (p.q[i] - m.q[i]) / (2.0 * h);
                let fd_a = (p.qd[i] - m.qd[i]) / (2.0 * h);
                assert!((s.qd[i] - fd_v).abs() < 1e-5 * (1.0 + fd_v.abs()), "qd{i} {} vs {fd_v}", s.qd[i]);
                assert!((s.qdd[i] - fd_a).abs() < 1e-4 * (1.0 + fd_a.abs()), "qdd{i} {} vs {fd_a}", s.qdd[i]);
            }
        }
    }
    // A closed-form branch name makes no sense for this arm.
    let named = traj.clone().with_branch(Branch::Rpr(RprBranch::D2Plus));
    let e = JointEvaluator::new(&robot, &named).unwrap_err();
    assert!(matches!(e, TrajError::BranchNotApplicable { .. }) && e.to_string().contains("nearest"), "{e}");
}

#[test]
fn continuous_via_points_give_continuous_joint_accelerations_and_torques() {
    let robot = Robot::report_arm();
    let wps = [
        Waypoint::new(0.0, [1.5, 2.0, FRAC_PI_2]),
        Waypoint::new(1.0, [2.5, 2.0, FRAC_PI_2]),
        Waypoint::new(2.0, [2.5, 2.5, FRAC_PI_2]),
    ];
    for (via, smooth) in [(Via::continuous(), true), (Via::Stop, false)] {
        let plan = Plan::through(&wps, Profile::Cubic, &via).unwrap();
        let traj = Trajectory::new(Motion::Plan(plan), Space::Task, 0.01)
            .with_branch(Branch::Rpr(RprBranch::D2Plus));
        let mut ev = JointEvaluator::new(&robot, &traj).unwrap();
        let l = ev.eval(1.0, Some(Side::Left)).unwrap().clone();
        let r = ev.eval(1.0, Some(Side::Right)).unwrap().clone();
        let jump = l
            .qdd
            .iter()
            .zip(&r.qdd)
            .chain(l.tau.iter().zip(&r.tau))
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert_eq!(jump < 1e-9, smooth, "{via:?}: jump {jump}");
        let at_one = Sampler::new(&robot, &traj).unwrap().for_each(|_| {}).is_ok();
        assert!(at_one);
        let n = Sampler::new(&robot, &traj).unwrap().len();
        assert_eq!(n, if smooth { 201 } else { 202 });
    }
}
