//! Property tests on random robots (rpr_dh::strategy): the task-to-joint conversion on random
//! RPR arms, joint-space sampling on random chains.

use proptest::prelude::*;
use rpr_dh::strategy::{any_robots as robots, rpr_params};
use rpr_kin::{KinData, planar_pose};
use rpr_traj::{
    Branch, JointEvaluator, Motion, Path, PathMotion, Plan, Profile, Sampler, Side, Space, Trajectory, Via,
    Waypoint,
};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// A small circle through FK(q0) on a random RPR arm: FK(q(t)) = x(t), and qd, qdd equal
    /// central differences of q(t), qd(t).
    #[test]
    fn task_space_conversion_is_exact_on_random_rpr_arms(
        p in rpr_params(),
        th1 in -2.0..2.0f64, d2 in 0.5..3.0f64, th3 in -2.0..2.0f64,
        turns in prop_oneof![Just(1.0), Just(-1.0), Just(0.4)],
        duration in 0.5..3.0f64,
        profile in prop_oneof![Just(Profile::Linear), Just(Profile::Quintic), Just(Profile::Cubic)],
    ) {
        let robot = p.robot();
        let ws = KinData::new(&robot);
        let q0 = [th1, d2, th3];
        let x0 = planar_pose(&robot, &ws, &q0).unwrap();
        // The wrist point stays at least 3/4 of its margin outside the l1 hole.
        let margin = (p.l1 * p.l1 + d2 * d2).sqrt() - p.l1;
        let r = 0.25 * margin.min(1.0);
        let circle = Path::circle([x0.x - r, x0.y], r, turns, x0.phi).unwrap();
        let traj = Trajectory::new(Motion::Path(PathMotion::new(circle, 0.0, duration, profile).unwrap()), Space::Task, 0.01)
            .with_branch(Branch::Nearest);
        let mut ev = JointEvaluator::new(&robot, &traj).unwrap();
        let first = ev.eval(0.0, None).unwrap().clone();
        for i in 0..3 {
            prop_assert!((first.q[i] - q0[i]).abs() < 1e-9, "q(0) = {:?}, q0 = {:?}", first.q, q0);
        }
        let h = 1e-5;
        for k in 1..20 {
            let t = duration * k as f64 / 20.0;
            let s = ev.eval(t, None).unwrap().clone();
            let x = traj.motion.eval(t, Side::Right).unwrap();
            let fk = planar_pose(&robot, &ws, &s.q).unwrap();
            prop_assert!((fk.x - x.pos[0]).abs() < 1e-9 && (fk.y - x.pos[1]).abs() < 1e-9);
            prop_assert!((fk.phi - x.pos[2]).abs() < 1e-9);
            let m = ev.eval(t - h, None).unwrap().clone();
            let pl = ev.eval(t + h, None).unwrap().clone();
            for i in 0..3 {
                let fd_v = (pl.q[i] - m.q[i]) / (2.0 * h);
                let fd_a = (pl.qd[i] - m.qd[i]) / (2.0 * h);
                prop_assert!((s.qd[i] - fd_v).abs() < 1e-5 * (1.0 + fd_v.abs()), "qd{} {} vs {}", i, s.qd[i], fd_v);
                prop_assert!((s.qdd[i] - fd_a).abs() < 1e-5 * (1.0 + fd_a.abs()), "qdd{} {} vs {}", i, s.qdd[i], fd_a);
            }
            let tau = rpr_dyn::rnea_alloc(&robot, &s.q, &s.qd, &s.qdd).unwrap();
            prop_assert_eq!(&s.tau, &tau);
        }
    }

    /// Joint-space plans on random chains (1..6 joints, both conventions): the samples carry
    /// the plan's q, qd, qdd and RNEA's torques, and the schedule is complete.
    #[test]
    fn joint_space_sampling_on_random_robots(
        robot in robots(1..=6),
        fractions in proptest::collection::vec(proptest::collection::vec(0.0..1.0f64, 6), 3),
        profile in prop_oneof![Just(Profile::Cubic), Just(Profile::Quintic), Just(Profile::Trapezoid { blend: 0.3 })],
    ) {
        let n = robot.dof();
        let at = |k: usize| -> Vec<f64> {
            robot.joints().iter().enumerate().map(|(i, j)| {
                let (lo, hi) = (j.limits.lower.max(-3.0), j.limits.upper.min(3.0));
                lo + fractions[k][i] * (hi - lo)
            }).collect()
        };
        let wps: Vec<Waypoint> = (0..3).map(|k| Waypoint::new(0.5 * k as f64, at(k))).collect();
        // Rest-to-rest segments are monotone per axis: the plan stays within the limits.
        let plan = Plan::through(&wps, profile, &Via::Stop).unwrap();
        let traj = Trajectory::new(Motion::Plan(plan.clone()), Space::Joint, 0.05);
        let mut sampler = Sampler::new(&robot, &traj).unwrap();
        let expected = sampler.len();
        let mut count = 0;
        while let Some(s) = sampler.next_sample() {
            let s = s.unwrap();
            let d = plan.eval(s.t, s.side.unwrap_or(Side::Right)).unwrap();
            prop_assert_eq!(&s.q, &d.pos);
            prop_assert_eq!(&s.qd, &d.vel);
            prop_assert_eq!(&s.qdd, &d.acc);
            let tau = rpr_dyn::rnea_alloc(&robot, &s.q, &s.qd, &s.qdd).unwrap();
            prop_assert_eq!(&s.tau, &tau);
            prop_assert_eq!(s.q.len(), n);
            count += 1;
        }
        prop_assert_eq!(count, expected);
    }
}
