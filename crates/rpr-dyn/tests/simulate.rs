//! Simulation: energy conservation, agreement of the two integrators, joint limits.

use rpr_dh::{Limits, Robot};
use rpr_dyn::*;

/// The report's arm with unbounded joint limits.
fn unbounded_arm() -> Robot {
    let r = Robot::report_arm();
    let joints = r.joints().iter().cloned().map(|j| j.with_limits(Limits::UNBOUNDED)).collect();
    r.with_joints(joints).unwrap()
}

fn zero(_: f64, _: &[f64], _: &[f64], tau: &mut [f64]) {
    tau.fill(0.0);
}

fn energy_drift(sim: &Simulation) -> f64 {
    let e0 = sim.samples[0].energy.total;
    let scale =
        sim.samples.iter().map(|s| s.energy.kinetic.abs() + s.energy.potential.abs()).fold(0.0, f64::max);
    sim.samples.iter().map(|s| (s.energy.total - e0).abs()).fold(0.0, f64::max) / scale
}

#[test]
fn rk4_conserves_energy_with_zero_torque() {
    let robot = unbounded_arm();
    let opts = SimOptions { t_end: 2.0, limits: LimitPolicy::Stop, record_every: 1 };
    let sim =
        simulate(&robot, &[0.4, 2.0, -0.3], &[0.5, 0.0, -1.0], zero, &Integrator::Rk4 { dt: 1e-3 }, &opts)
            .unwrap();
    assert_eq!(sim.steps, 2000);
    assert_eq!(sim.samples.len(), 2001);
    assert!((sim.samples.last().unwrap().t - 2.0).abs() < 1e-15);
    // The arm really moves (falls and swings).
    let moved = (sim.samples.last().unwrap().q[0] - 0.4).abs();
    assert!(moved > 0.1, "moved {moved}");
    let drift = energy_drift(&sim);
    eprintln!("RK4 dt = 1e-3, 2 s, tau = 0: relative energy drift {drift:e}");
    assert!(drift < 1e-9, "relative energy drift {drift}");
}

#[test]
fn dormand_prince_agrees_with_rk4_and_conserves_energy() {
    let robot = unbounded_arm();
    let opts = SimOptions { t_end: 1.0, limits: LimitPolicy::Stop, record_every: 1 };
    let q0 = [0.4, 2.0, -0.3];
    let qd0 = [0.5, 0.0, -1.0];
    let rk = simulate(&robot, &q0, &qd0, zero, &Integrator::Rk4 { dt: 1e-4 }, &opts).unwrap();
    let dp = simulate(&robot, &q0, &qd0, zero, &Integrator::dormand_prince(1e-10, 1e-10), &opts).unwrap();
    let (a, b) = (rk.samples.last().unwrap(), dp.samples.last().unwrap());
    assert_eq!(b.t, 1.0);
    for i in 0..3 {
        assert!((a.q[i] - b.q[i]).abs() < 1e-7, "q{}: {} vs {}", i + 1, a.q[i], b.q[i]);
        assert!((a.qd[i] - b.qd[i]).abs() < 1e-6, "qd{}: {} vs {}", i + 1, a.qd[i], b.qd[i]);
    }
    assert!(dp.steps < rk.steps / 5, "adaptive took {} steps", dp.steps);
    assert!(energy_drift(&dp) < 1e-8);
    // Looser tolerances take fewer steps.
    let loose = simulate(&robot, &q0, &qd0, zero, &Integrator::dormand_prince(1e-5, 1e-5), &opts).unwrap();
    assert!(loose.steps < dp.steps);
}

#[test]
fn holding_torque_keeps_the_arm_still() {
    let robot = Robot::report_arm();
    let q0 = [1.0, 3.0, 0.5];
    let g = gravity_alloc(&robot, &q0).unwrap();
    let opts = SimOptions { t_end: 1.0, limits: LimitPolicy::Stop, record_every: 100 };
    let sim = simulate(
        &robot,
        &q0,
        &[0.0; 3],
        |_, _, _, tau| tau.copy_from_slice(&g),
        &Integrator::Rk4 { dt: 1e-3 },
        &opts,
    )
    .unwrap();
    assert_eq!(sim.samples.len(), 11);
    let last = sim.samples.last().unwrap();
    assert!((0..3).all(|i| (last.q[i] - q0[i]).abs() < 1e-10 && last.qd[i].abs() < 1e-10));
}

#[test]
fn power_equals_rate_of_energy() {
    // dE/dt = tau . qd along a driven motion.
    let robot = unbounded_arm();
    let torque = |t: f64, _: &[f64], _: &[f64], tau: &mut [f64]| {
        tau[0] = 5.0 * t.sin();
        tau[1] = -3.0;
        tau[2] = 0.5;
    };
    let opts = SimOptions { t_end: 0.5, limits: LimitPolicy::Stop, record_every: 1 };
    let sim =
        simulate(&robot, &[0.4, 2.0, -0.3], &[0.0; 3], torque, &Integrator::Rk4 { dt: 1e-4 }, &opts).unwrap();
    let k = 2500;
    let (a, b, c) = (&sim.samples[k - 1], &sim.samples[k], &sim.samples[k + 1]);
    let dedt = (c.energy.total - a.energy.total) / (c.t - a.t);
    let mut tau = [0.0; 3];
    torque(b.t, &b.q, &b.qd, &mut tau);
    let p = power(&tau, &b.qd).unwrap();
    assert!((dedt - p).abs() < 1e-5 * (1.0 + p.abs()), "dE/dt {dedt} vs power {p}");
}

#[test]
fn stop_policy_names_joint_time_and_value() {
    // From rest at theta1 = -pi/2 the arm swings down and the slide d2 runs out to its
    // upper limit 6 m after about 1.09 s.
    let robot = Robot::report_arm();
    let opts = SimOptions { t_end: 3.0, limits: LimitPolicy::Stop, record_every: 1 };
    let err = simulate(
        &robot,
        &[-std::f64::consts::FRAC_PI_2, 0.5, 0.0],
        &[0.0; 3],
        zero,
        &Integrator::Rk4 { dt: 1e-3 },
        &opts,
    )
    .unwrap_err();
    match &err {
        DynError::JointLimit { index, joint, time, value, lower, upper } => {
            assert_eq!((*index, joint.as_str(), *lower, *upper), (2, "d2", 0.0, 6.0), "{err}");
            assert!(*value > 6.0 && *value < 6.1 && *time > 1.0 && *time < 1.2, "{err}");
        }
        other => panic!("expected a joint-limit error, got {other}"),
    }
    let msg = err.to_string();
    assert!(msg.contains("joint 2 (\"d2\")") && msg.contains("outside its limits [0, 6]"), "{msg}");
    // Starting outside the limits fails at t = 0.
    let err = simulate(&robot, &[0.0, -1.0, 0.0], &[0.0; 3], zero, &Integrator::Rk4 { dt: 1e-3 }, &opts)
        .unwrap_err();
    assert!(matches!(err, DynError::JointLimit { time: 0.0, .. }), "{err}");
    // The adaptive method stops too.
    let err = simulate(
        &robot,
        &[-std::f64::consts::FRAC_PI_2, 0.5, 0.0],
        &[0.0; 3],
        zero,
        &Integrator::dormand_prince(1e-8, 1e-8),
        &opts,
    )
    .unwrap_err();
    assert!(matches!(err, DynError::JointLimit { index: 2, .. }), "{err}");
}

#[test]
fn clamp_policy_holds_the_joint_at_its_limit() {
    let robot = Robot::report_arm();
    let opts = SimOptions { t_end: 1.5, limits: LimitPolicy::Clamp, record_every: 1 };
    for integ in [Integrator::Rk4 { dt: 1e-3 }, Integrator::dormand_prince(1e-8, 1e-8)] {
        let sim = simulate(&robot, &[-std::f64::consts::FRAC_PI_2, 0.5, 0.0], &[0.0; 3], zero, &integ, &opts)
            .unwrap();
        assert!(!sim.clamps.is_empty());
        assert_eq!(sim.clamps[0].joint, 1);
        assert_eq!(sim.clamps[0].limit, 6.0);
        assert!(sim.clamps[0].value > 6.0);
        for s in &sim.samples {
            assert!(robot.first_out_of_limits(&s.q).is_none(), "t = {}: q = {:?}", s.t, s.q);
        }
        assert_eq!(sim.samples.last().unwrap().t, 1.5);
    }
}

#[test]
fn bad_options_and_inputs_are_errors() {
    let robot = Robot::report_arm();
    let opts = SimOptions { t_end: 1.0, limits: LimitPolicy::Stop, record_every: 1 };
    let q0 = [0.0, 1.0, 0.0];
    let e = simulate(&robot, &q0, &[0.0; 3], zero, &Integrator::Rk4 { dt: 0.0 }, &opts).unwrap_err();
    assert!(e.to_string().contains("`dt` = 0"), "{e}");
    let e =
        simulate(&robot, &q0, &[0.0; 3], zero, &Integrator::dormand_prince(-1.0, 1e-6), &opts).unwrap_err();
    assert!(e.to_string().contains("`rtol`"), "{e}");
    let e = simulate(&robot, &q0, &[0.0; 2], zero, &Integrator::Rk4 { dt: 1e-3 }, &opts).unwrap_err();
    assert!(e.to_string().contains("qd0 has 2 entries"), "{e}");
    let nan = |_: f64, _: &[f64], _: &[f64], tau: &mut [f64]| tau.fill(f64::NAN);
    let e = simulate(&robot, &q0, &[0.0; 3], nan, &Integrator::Rk4 { dt: 1e-3 }, &opts).unwrap_err();
    assert!(matches!(e, DynError::NonFinite { what: "tau", .. }), "{e}");
}

mod random {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(16))]

        /// Free motion conserves energy on random robots of both conventions (exercises forward
        /// dynamics and energy everywhere, not only on the report's arm).
        #[test]
        fn free_motion_conserves_energy(robot in rpr_dh::strategy::any_robots(1..=5), v in proptest::collection::vec(-1.0f64..1.0, 5)) {
            let joints = robot.joints().iter().cloned().map(|j| j.with_limits(Limits::UNBOUNDED)).collect();
            let robot = robot.with_joints(joints).unwrap();
            let n = robot.dof();
            let opts = SimOptions { t_end: 0.3, limits: LimitPolicy::Stop, record_every: 1 };
            let sim = simulate(&robot, &vec![0.2; n], &v[..n], zero, &Integrator::dormand_prince(1e-10, 1e-12), &opts).unwrap();
            let drift = energy_drift(&sim);
            prop_assert!(drift < 1e-6, "relative drift {drift} over {} steps", sim.steps);
        }
    }
}
