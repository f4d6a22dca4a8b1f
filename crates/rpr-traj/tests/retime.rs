//! Time-optimal path parameterisation (TOPP-RA): analytic cases, the pick-and-place path
//! on the report's arm (limits, simulation, comparison with uniform scaling, convergence),
//! infeasible cases; a counting allocator shows that evaluating the retimed motion at a
//! time allocates nothing.

use std::path::PathBuf;

use nalgebra::Vector3;
use rpr_dh::{Convention, DhRow, Joint, JointKind, Limits, Link, Robot};
use rpr_dyn::{Integrator, LimitPolicy, SimOptions};
use rpr_traj::Scenario;
use rpr_traj::retime::{
    ActiveConstraint, Discretization, GeometricPath, RetimeError, RetimeOptions, Spacing, retime,
    uniform_time_scaling,
};

/// One prismatic joint sliding a point mass `m` along z0, gravity along −y (perpendicular).
fn slider(m: f64, effort: f64, velocity: f64) -> Robot {
    let joint = Joint::new("slide", JointKind::Prismatic, DhRow::IDENTITY)
        .with_limits(Limits { lower: -10.0, upper: 10.0, velocity, effort })
        .with_link(Link::point_mass(m, Vector3::zeros()));
    Robot::new("slider", Convention::Modified, Vector3::new(0.0, -9.81, 0.0), vec![joint], DhRow::IDENTITY)
        .unwrap()
}

fn options(stages: usize) -> RetimeOptions {
    RetimeOptions { stages, dt: None, ..RetimeOptions::default() }
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn slider_force_limited_is_bang_bang() {
    let (m, f, l) = (2.0, 5.0, 1.5);
    let robot = slider(m, f, f64::INFINITY);
    let path = GeometricPath::joint_polyline(&[vec![0.0], vec![l]], Spacing::Length).unwrap();
    let r = retime(&robot, &path, &options(2000)).unwrap();
    let exact = 2.0 * (l * m / f).sqrt();
    assert!(rel(r.duration, exact) < 1e-3, "duration {} vs {exact}", r.duration);
    // Full force forward, then full force backward.
    let n = r.grid.len();
    assert_eq!(r.grid[10].active, ActiveConstraint::Effort { joint: 0, upper: true });
    assert_eq!(r.grid[n - 10].active, ActiveConstraint::Effort { joint: 0, upper: false });
    assert_eq!(r.grid[n - 1].active, ActiveConstraint::Rest);
    for g in &r.grid {
        assert!(g.tau[0].abs() <= f * (1.0 + 1e-9));
        // Peak speed sqrt(F L / m) at the middle.
        assert!(g.qd[0] <= (f * l / m).sqrt() * (1.0 + 1e-9));
    }
}

#[test]
fn slider_velocity_limited_holds_the_limit() {
    let (m, f, l, v) = (2.0, 4.0, 1.0, 0.5);
    let robot = slider(m, f, v);
    let path = GeometricPath::joint_polyline(&[vec![0.0], vec![l]], Spacing::Length).unwrap();
    let r = retime(&robot, &path, &options(2000)).unwrap();
    let exact = l / v + v * m / f;
    assert!(rel(r.duration, exact) < 1e-3, "duration {} vs {exact}", r.duration);
    let mid = &r.grid[r.grid.len() / 2];
    assert!(rel(mid.qd[0], v) < 1e-12);
    assert_eq!(mid.active, ActiveConstraint::Velocity { joint: 0 });
    assert!(rel(mid.sd_velocity, v / l) < 1e-12);
    // The same with the collocation scheme.
    let c = retime(
        &robot,
        &path,
        &RetimeOptions { discretization: Discretization::Collocation, ..options(2000) },
    )
    .unwrap();
    assert!(rel(c.duration, exact) < 1e-3);
}

#[test]
fn slider_acceleration_limited() {
    let (m, f, l, a): (f64, f64, f64, f64) = (1.0, 10.0, 2.0, 2.0);
    let robot = slider(m, f, f64::INFINITY);
    let path = GeometricPath::joint_polyline(&[vec![0.0], vec![l]], Spacing::Length).unwrap();
    let o = RetimeOptions { acceleration: Some(vec![a]), ..options(1000) };
    let r = retime(&robot, &path, &o).unwrap();
    assert!(rel(r.duration, 2.0 * (l / a).sqrt()) < 1e-3, "{}", r.duration);
    assert_eq!(r.grid[5].active, ActiveConstraint::Acceleration { joint: 0 });
    // Uniform samples: at rest at both ends, s increasing, the acceleration within the limit.
    let r = retime(&robot, &path, &RetimeOptions { dt: Some(0.01), ..o }).unwrap();
    let (first, last) = (&r.samples[0], r.samples.last().unwrap());
    assert_eq!(first.t, 0.0);
    assert!(first.qd[0].abs() < 1e-12 && last.qd[0].abs() < 1e-9 && (last.q[0] - l).abs() < 1e-12);
    assert!((last.t - r.duration).abs() < 1e-12);
    for w in r.samples.windows(2) {
        assert!(w[1].s >= w[0].s);
        assert!(w[0].qdd[0].abs() <= a * (1.0 + 1e-9));
    }
}

fn pick_place() -> Scenario {
    let file = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../configs/scenarios/pick-place.toml");
    Scenario::from_file(file).unwrap()
}

#[test]
fn pick_place_path_has_its_corner() {
    let sc = pick_place();
    let by_length = GeometricPath::from_scenario(&sc, Spacing::Length).unwrap();
    assert_eq!(by_length.junctions().len(), 1);
    assert!((by_length.junctions()[0] - 2.0 / 3.0).abs() < 1e-15); // 1 m then 0.5 m
    let equal = GeometricPath::from_scenario(&sc, Spacing::Equal).unwrap();
    assert_eq!(equal.junctions(), &[0.5]);
    // The optimum does not depend on how s is spread (grid aside).
    let a = retime(&sc.robot, &by_length, &options(600)).unwrap();
    let b = retime(&sc.robot, &equal, &options(600)).unwrap();
    assert!(rel(a.duration, b.duration) < 2e-3, "{} vs {}", a.duration, b.duration);
    // Stops at the corner: the junction appears twice, at rest, with one-sided q'.
    let j = a.pieces[1].first;
    assert_eq!(a.grid[j - 1].s, a.grid[j].s);
    assert_eq!(a.grid[j - 1].sd, 0.0);
    assert_eq!(a.grid[j].sd, 0.0);
    assert!(a.grid[j - 1].dq != a.grid[j].dq);
}

#[test]
fn every_shipped_scenario_and_a_continuous_plan_retime_within_limits() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../configs/scenarios");
    let mut cases = Vec::new();
    for file in ["pick-place.toml", "ik-circle.toml", "fk-sweep.toml"] {
        cases.push((file.to_string(), Scenario::from_file(root.join(file)).unwrap()));
    }
    // The pick-and-place waypoints as a C2 spline: curved, no corner, no stop.
    let mut continuous = pick_place();
    let waypoints: Vec<rpr_traj::Waypoint> = [[1.5, 2.0], [2.5, 2.0], [2.5, 2.5]]
        .iter()
        .enumerate()
        .map(|(k, p)| rpr_traj::Waypoint::new(k as f64, [p[0], p[1], std::f64::consts::FRAC_PI_2]))
        .collect();
    let plan =
        rpr_traj::Plan::through(&waypoints, rpr_traj::Profile::Cubic, &rpr_traj::Via::continuous()).unwrap();
    continuous.trajectory.motion = rpr_traj::Motion::Plan(plan);
    cases.push(("continuous spline".into(), continuous));
    for (name, sc) in &cases {
        let path = GeometricPath::from_scenario(sc, Spacing::Length).unwrap();
        let expected_junctions = usize::from(name == "pick-place.toml");
        assert_eq!(path.junctions().len(), expected_junctions, "{name}");
        let r = retime(&sc.robot, &path, &options(300)).unwrap();
        for g in &r.grid {
            for (i, joint) in sc.robot.joints().iter().enumerate() {
                assert!(g.tau[i].abs() <= joint.limits.effort * (1.0 + 1e-6), "{name}: s = {}", g.s);
                assert!(g.qd[i].abs() <= joint.limits.velocity * (1.0 + 1e-6), "{name}: s = {}", g.s);
            }
        }
        let uniform = uniform_time_scaling(&sc.robot, &sc.trajectory).unwrap();
        println!("{name}: time-optimal {:.6} s, best uniform scaling {:.6} s", r.duration, uniform.duration);
        assert!(r.duration < uniform.duration * 1.001, "{name}");
    }
}

/// The uniform time scaling by bisection on the original samples' torques:
/// tau_k = G + (tau - G) / k², qd_k = qd / k.
fn bisect_scaling(sc: &Scenario) -> f64 {
    let robot = &sc.robot;
    let mut samples = Vec::new();
    let sampler = rpr_traj::Sampler::new(robot, &sc.trajectory).unwrap();
    sampler.for_each(|s| samples.push((s.q.clone(), s.qd.clone(), s.tau.clone()))).unwrap();
    let gravity: Vec<Vec<f64>> =
        samples.iter().map(|(q, _, _)| rpr_dyn::gravity_alloc(robot, q).unwrap()).collect();
    let ok = |k: f64| {
        samples.iter().zip(&gravity).all(|((_, qd, tau), g)| {
            (0..3).all(|i| {
                let lim = robot.joint(i).limits;
                (g[i] + (tau[i] - g[i]) / (k * k)).abs() <= lim.effort && (qd[i] / k).abs() <= lim.velocity
            })
        })
    };
    let (mut lo, mut hi) = (0.01, 10.0);
    assert!(ok(hi) && !ok(lo));
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if ok(mid) { hi = mid } else { lo = mid }
    }
    hi
}

#[test]
fn pick_place_is_within_limits_faster_than_uniform_and_converges() {
    let sc = pick_place();
    let robot = &sc.robot;
    let path = GeometricPath::from_scenario(&sc, Spacing::Length).unwrap();
    let mut durations = Vec::new();
    for n in [100, 200, 400, 800] {
        let r = retime(robot, &path, &options(n)).unwrap();
        for g in &r.grid {
            for (i, joint) in robot.joints().iter().enumerate() {
                let l = joint.limits;
                assert!(
                    g.tau[i].abs() <= l.effort * (1.0 + 1e-6),
                    "N = {n}, s = {}, tau{} = {}",
                    g.s,
                    i + 1,
                    g.tau[i]
                );
                assert!(g.qd[i].abs() <= l.velocity * (1.0 + 1e-6));
            }
            // The profile lies in the controllable and reachable sets and under the MVC.
            let tol = 1e-9 * (1.0 + g.sd);
            assert!(g.sd <= g.sd_mvc + tol && g.sd <= g.sd_velocity + tol && g.sd <= g.sd_torque + tol);
            assert!(g.sd >= g.controllable[0] - tol && g.sd <= g.controllable[1] + tol, "{g:?}");
            assert!(g.sd >= g.reachable[0] - 1e-6 && g.sd <= g.reachable[1] + 1e-6, "{g:?}");
            // tau from the coefficients equals RNEA of the state.
            let rnea = rpr_dyn::rnea_alloc(robot, &g.q, &g.qd, &g.qdd).unwrap();
            assert!((0..3).all(|i| (rnea[i] - g.tau[i]).abs() < 1e-9 * (1.0 + rnea[i].abs())));
        }
        durations.push(r.duration);
    }
    println!("pick-and-place time-optimal durations, N = 100, 200, 400, 800: {durations:?}");
    // Converges: successive differences shrink, the finest two agree to 0.5 %.
    let d: Vec<f64> = durations.windows(2).map(|w| (w[1] - w[0]).abs()).collect();
    assert!(d[2] < d[0], "{durations:?}");
    assert!(rel(durations[3], durations[2]) < 5e-3, "{durations:?}");
    // Faster than the best uniform time scaling of the 2 s motion.
    let uniform = uniform_time_scaling(robot, &sc.trajectory).unwrap();
    let k = bisect_scaling(&sc);
    assert!(rel(uniform.k, k) < 1e-9, "closed form {} vs bisection {k}", uniform.k);
    println!("uniform scaling k = {k}, duration {} s; limited by {:?}", uniform.duration, uniform.limited_by);
    assert!(durations[3] < uniform.duration, "{} vs {}", durations[3], uniform.duration);
}

#[test]
fn pick_place_simulated_with_its_own_torques_stays_on_the_path() {
    let sc = pick_place();
    let robot = &sc.robot;
    let path = GeometricPath::from_scenario(&sc, Spacing::Length).unwrap();
    let r = retime(robot, &path, &RetimeOptions { stages: 400, dt: Some(0.01), ..RetimeOptions::default() })
        .unwrap();
    // Uniform samples: tau within the limits up to the grid's resolution.
    for s in &r.samples {
        for i in 0..3 {
            assert!(s.tau[i].abs() <= robot.joint(i).limits.effort * 1.05, "t = {}, tau = {:?}", s.t, s.tau);
        }
    }
    let mut ev = r.evaluator(robot).unwrap();
    let first = ev.eval(0.0).unwrap().clone();
    let dt = 2e-5;
    let sim = rpr_dyn::simulate(
        robot,
        &first.q,
        &first.qd,
        |t, _q, _qd, tau| tau.copy_from_slice(&ev.eval(t).unwrap().tau),
        &Integrator::Rk4 { dt },
        &SimOptions { t_end: r.duration, limits: LimitPolicy::Stop, record_every: 10 },
    )
    .unwrap();
    let mut ev = r.evaluator(robot).unwrap();
    let (mut dq_max, mut dx_max) = (0.0_f64, 0.0_f64);
    for s in &sim.samples {
        let want = ev.eval(s.t).unwrap();
        for i in 0..3 {
            dq_max = dq_max.max((s.q[i] - want.q[i]).abs());
        }
        let p = rpr_kin::planar_pose(robot, &rpr_kin::KinData::new(robot), &s.q).unwrap();
        dx_max = dx_max.max((p.x - want.pose[0]).hypot(p.y - want.pose[1]));
    }
    println!(
        "simulated retimed pick-and-place ({} s, RK4 dt = {dt} s): max |q - q_plan| = {dq_max:.3e}, max tool deviation = {dx_max:.3e} m",
        r.duration
    );
    assert!(dx_max < 1e-4 && dq_max < 1e-4, "{dq_max} {dx_max}");
}

fn with_limits(robot: &Robot, joint: usize, f: impl Fn(&mut Limits)) -> Robot {
    let mut joints = robot.joints().to_vec();
    f(&mut joints[joint].limits);
    robot.with_joints(joints).unwrap()
}

#[test]
fn gravity_above_the_effort_limit_is_named() {
    let sc = pick_place();
    let path = GeometricPath::from_scenario(&sc, Spacing::Length).unwrap();
    // At the start, G1 is about 28 N m: a 20 N m limit fails there, at rest.
    let weak = with_limits(&sc.robot, 0, |l| l.effort = 20.0);
    match retime(&weak, &path, &options(200)) {
        Err(e @ RetimeError::Infeasible { .. }) => {
            let msg = e.to_string();
            let RetimeError::Infeasible { s, joint, gravity, .. } = e else { unreachable!() };
            assert_eq!((s, joint), (0.0, 1));
            assert!(gravity.abs() > 20.0);
            assert!(
                msg.contains("s = 0 ") && msg.contains("theta1") && msg.contains("gravity alone"),
                "{msg}"
            );
        }
        other => panic!("{other:?}"),
    }
    // G1 is largest at the corner (about 48.4 N m; 47.8 at the end): a 48.1 N m limit fails
    // there, at s = 2/3 (the path must stop at the corner).
    let weak = with_limits(&sc.robot, 0, |l| l.effort = 48.1);
    match retime(&weak, &path, &options(200)) {
        Err(RetimeError::Infeasible { s, joint, gravity, .. }) => {
            assert!((s - 2.0 / 3.0).abs() < 1e-12, "s = {s}");
            assert_eq!(joint, 1);
            assert!(gravity.abs() > 48.1);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn interior_infeasibility_names_s_the_point_and_the_joint() {
    // theta1 swings from -1.2 to 2.0 rad with d2 = 0.5 m, theta3 = 0: G1 = g (2.4 c1 + s1) is
    // small at both ends (-0.6 and -0.9 N m) but peaks at 25.5 N m near theta1 = 0.39. With an
    // 8 N m limit no swing gets through (with 20 N m one does, braking through the peak).
    let arm = Robot::report_arm();
    let path =
        GeometricPath::joint_polyline(&[vec![-1.2, 0.5, 0.0], vec![2.0, 0.5, 0.0]], Spacing::Length).unwrap();
    let strong = with_limits(&arm, 0, |l| l.effort = 20.0);
    let r = retime(&strong, &path, &options(400)).unwrap();
    assert!(r.grid.iter().any(|g| g.tau[0] < rpr_dyn::gravity_alloc(&strong, &g.q).unwrap()[0] - 5.0));
    let weak = with_limits(&arm, 0, |l| l.effort = 8.0);
    let e = retime(&weak, &path, &options(400)).unwrap_err();
    let msg = e.to_string();
    let RetimeError::Infeasible { s, q, joint, gravity, effort, .. } = e else { panic!("{e:?}") };
    assert!(s > 0.2 && s < 0.8, "s = {s}");
    assert_eq!((joint, effort), (1, 8.0));
    assert!((rpr_dyn::gravity_alloc(&weak, &q).unwrap()[0] - gravity).abs() < 1e-12 && gravity > 8.0);
    assert!(msg.contains(&format!("s = {} ", rpr_dh::text::num(s))) && msg.contains("\"theta1\""), "{msg}");
}

#[test]
fn lifting_more_than_the_effort_fails_at_the_start() {
    // A slider lifting a mass along gravity with an effort below m g cannot even hold still.
    let m = 1.0;
    let joint = Joint::new("lift", JointKind::Prismatic, DhRow::IDENTITY)
        .with_limits(Limits { lower: -10.0, upper: 10.0, velocity: 1.0, effort: 9.0 })
        .with_link(Link::point_mass(m, Vector3::zeros()));
    let robot =
        Robot::new("lift", Convention::Modified, Vector3::new(0.0, 0.0, -9.81), vec![joint], DhRow::IDENTITY)
            .unwrap();
    let path = GeometricPath::joint_polyline(&[vec![0.0], vec![1.0]], Spacing::Length).unwrap();
    let e = retime(&robot, &path, &options(100)).unwrap_err();
    assert!(matches!(e, RetimeError::Infeasible { joint: 1, .. }), "{e}");
    assert!(e.to_string().contains("\"lift\""));
}

#[test]
fn zero_velocity_limit_is_named() {
    let sc = pick_place();
    let path = GeometricPath::from_scenario(&sc, Spacing::Length).unwrap();
    let stuck = with_limits(&sc.robot, 1, |l| l.velocity = 0.0);
    let e = retime(&stuck, &path, &options(100)).unwrap_err();
    let msg = e.to_string();
    match e {
        RetimeError::ZeroVelocity { s, joint, .. } => {
            assert_eq!(joint, 2);
            assert!((0.0..=1.0).contains(&s));
            assert!(msg.contains("\"d2\"") && msg.contains("velocity limit 0"), "{msg}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn bad_options_are_rejected() {
    let robot = slider(1.0, 1.0, 1.0);
    let path = GeometricPath::joint_polyline(&[vec![0.0], vec![1.0]], Spacing::Length).unwrap();
    assert!(matches!(retime(&robot, &path, &options(1)), Err(RetimeError::BadOption { name: "stages", .. })));
    let o = RetimeOptions { dt: Some(0.0), ..options(10) };
    assert!(matches!(retime(&robot, &path, &o), Err(RetimeError::BadOption { name: "dt", .. })));
    let o = RetimeOptions { acceleration: Some(vec![1.0, 2.0]), ..options(10) };
    assert!(matches!(retime(&robot, &path, &o), Err(RetimeError::BadOption { name: "acceleration", .. })));
    assert!(GeometricPath::joint_polyline(&[vec![1.0], vec![1.0]], Spacing::Length).is_err());
    // No limits at all: nothing bounds the speed.
    let free = slider(1.0, f64::INFINITY, f64::INFINITY);
    assert!(matches!(retime(&free, &path, &options(10)), Err(RetimeError::Unbounded { .. })));
}

mod random_robots {
    use proptest::prelude::*;
    use rpr_dh::strategy::any_robots as robots;
    use rpr_dh::{Limits, Robot};
    use rpr_traj::retime::{GeometricPath, RetimeOptions, Spacing, retime, uniform_time_scaling};
    use rpr_traj::{Motion, Plan, Profile, Space, Trajectory, Via, Waypoint};

    /// The robot with unbounded positions, the given velocity limits and effort limits of
    /// twice the largest gravity torque along the polyline (plus 1), so holding still is
    /// possible everywhere.
    fn limited(robot: &Robot, points: &[Vec<f64>], velocity: &[f64]) -> Robot {
        let n = robot.dof();
        let mut gmax = vec![0.0_f64; n];
        for w in points.windows(2) {
            for k in 0..=50 {
                let s = f64::from(k) / 50.0;
                let q: Vec<f64> = w[0].iter().zip(&w[1]).map(|(a, b)| a + s * (b - a)).collect();
                let g = rpr_dyn::gravity_alloc(robot, &q).unwrap();
                for (m, gi) in gmax.iter_mut().zip(&g) {
                    *m = m.max(gi.abs());
                }
            }
        }
        let mut joints = robot.joints().to_vec();
        for (i, j) in joints.iter_mut().enumerate() {
            j.limits = Limits { velocity: velocity[i], effort: 2.0 * gmax[i] + 1.0, ..Limits::UNBOUNDED };
        }
        robot.with_joints(joints).unwrap()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(32))]

        /// On random chains and joint-space polylines with a corner: the retimed motion keeps
        /// every limit at the grid points, its torques are RNEA's, the profile stays in the
        /// controllable set, and it is no slower than the best uniform scaling of the
        /// rest-to-rest cubic motion along the same path.
        #[test]
        fn retimed_motion_keeps_the_limits_and_beats_uniform_scaling(
            robot in robots(1..=5),
            raw in proptest::collection::vec(-1.5..1.5f64, 15),
            vraw in proptest::collection::vec(0.5..3.0f64, 5),
        ) {
            let n = robot.dof();
            let points: Vec<Vec<f64>> = (0..3).map(|k| raw[5 * k..5 * k + n].to_vec()).collect();
            prop_assume!(points.windows(2).all(|w| w[0].iter().zip(&w[1]).any(|(a, b)| (a - b).abs() > 0.1)));
            let robot = limited(&robot, &points, &vraw[..n]);
            let path = GeometricPath::joint_polyline(&points, Spacing::Length).unwrap();
            let r = retime(&robot, &path, &RetimeOptions { stages: 300, dt: None, ..RetimeOptions::default() }).unwrap();
            prop_assert!(r.duration.is_finite() && r.duration > 0.0);
            for g in &r.grid {
                let tau = rpr_dyn::rnea_alloc(&robot, &g.q, &g.qd, &g.qdd).unwrap();
                for (i, &rnea) in tau.iter().enumerate() {
                    let l = robot.joint(i).limits;
                    prop_assert!(g.tau[i].abs() <= l.effort * (1.0 + 1e-6), "tau{} = {} > {}", i, g.tau[i], l.effort);
                    prop_assert!(g.qd[i].abs() <= l.velocity * (1.0 + 1e-6));
                    prop_assert!((rnea - g.tau[i]).abs() <= 1e-8 * (1.0 + rnea.abs()));
                }
                prop_assert!(g.sd <= g.controllable[1] * (1.0 + 1e-9) + 1e-12);
            }
            let waypoints: Vec<Waypoint> =
                points.iter().enumerate().map(|(k, p)| Waypoint::new(k as f64, p.clone())).collect();
            let plan = Plan::through(&waypoints, Profile::Cubic, &Via::Stop).unwrap();
            let traj = Trajectory::new(Motion::Plan(plan), Space::Joint, 0.005);
            let uniform = uniform_time_scaling(&robot, &traj).unwrap();
            prop_assert!(r.duration <= uniform.duration * 1.01, "{} vs uniform {}", r.duration, uniform.duration);
        }
    }
}

mod alloc_count {
    use rpr_dh::alloc_count::{CountingAlloc, allocations};
    use rpr_traj::retime::{GeometricPath, RetimeOptions, Spacing, retime};

    #[global_allocator]
    static ALLOC: CountingAlloc = CountingAlloc;

    #[test]
    fn evaluating_the_retimed_motion_allocates_nothing() {
        let sc = super::pick_place();
        let path = GeometricPath::from_scenario(&sc, Spacing::Length).unwrap();
        let r =
            retime(&sc.robot, &path, &RetimeOptions { stages: 200, dt: None, ..RetimeOptions::default() })
                .unwrap();
        let mut ev = r.evaluator(&sc.robot).unwrap();
        let mut sum = ev.eval(0.0).unwrap().tau[0];
        let before = allocations();
        for k in 0..=10_000 {
            sum += ev.eval(r.duration * f64::from(k) / 10_000.0).unwrap().tau[0];
        }
        let n = allocations() - before;
        // The counter sees this thread's allocations.
        let probe = allocations();
        let v = std::hint::black_box(vec![sum]);
        assert_eq!(allocations(), probe + 1);
        assert!(v[0].is_finite());
        assert_eq!(n, 0, "{n} allocations in 10 001 evaluations");
    }
}

/// The slider with armature `Ia` and Coulomb friction `fc`: bang-bang with the accelerations
/// `(F - fc) / (m + Ia)` forward and `(F + fc) / (m + Ia)` braking (friction helps to brake);
/// viscous friction is refused, naming the joint.
#[test]
fn slider_with_armature_and_coulomb_friction_is_bang_bang() {
    let (m, f, l, ia, fc) = (2.0, 5.0, 1.5, 0.5, 1.0);
    let plain = slider(m, f, f64::INFINITY);
    let joint = plain.joint(0).clone().with_armature(ia).with_friction(rpr_dh::Friction::new(0.0, fc));
    let robot = plain.with_joints(vec![joint.clone()]).unwrap();
    let path = GeometricPath::joint_polyline(&[vec![0.0], vec![l]], Spacing::Length).unwrap();
    let r = retime(&robot, &path, &options(4000)).unwrap();
    let (a1, a2) = ((f - fc) / (m + ia), (f + fc) / (m + ia));
    let v = (2.0 * l * a1 * a2 / (a1 + a2)).sqrt();
    let exact = v / a1 + v / a2;
    assert!(rel(r.duration, exact) < 1e-3, "duration {} vs {exact}", r.duration);
    for g in &r.grid {
        assert!(g.tau[0].abs() <= f * (1.0 + 1e-6), "{}", g.tau[0]);
    }
    let viscous = plain.with_joints(vec![joint.with_friction(rpr_dh::Friction::new(0.2, fc))]).unwrap();
    let err = retime(&viscous, &path, &options(100)).unwrap_err().to_string();
    assert!(err.contains("viscous friction 0.2") && err.contains("slide"), "{err}");
}
