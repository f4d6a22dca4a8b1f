//! The parallel sampler equals the serial one bit for bit: every sample (t, side, pose and
//! its rates, q, qd, qdd, tau, det J), the chunks handed out, the limit report and the first
//! error with the samples before it; on 1, 2 and 3 threads; on the report's scenarios, a
//! motion whose revolute angles wind by many turns (chunk starts must be recomputed), a
//! numeric-IK arm (serial fallback), random robots in joint space, and failing motions.

use proptest::prelude::*;
use rpr_dh::Robot;
use rpr_kin::RprBranch;
use rpr_traj::{
    Branch, Motion, Path, PathMotion, Plan, Profile, SAMPLE_CHUNK, Sample, Sampler, Scenario, Space,
    Trajectory, Via, Waypoint,
};

/// Every field of a sample as bits (NaN-safe, -0.0 distinct from 0.0).
fn bits(s: &Sample) -> Vec<u64> {
    let side = match s.side {
        None => 0,
        Some(rpr_traj::Side::Left) => 1,
        Some(rpr_traj::Side::Right) => 2,
    };
    let mut v = vec![s.t.to_bits(), side, s.det_j.to_bits()];
    for x in s.pose.iter().chain(&s.pose_vel).chain(&s.pose_acc) {
        v.push(x.to_bits());
    }
    for x in s.q.iter().chain(&s.qd).chain(&s.qdd).chain(&s.tau) {
        v.push(x.to_bits());
    }
    v
}

/// What a run hands out: the samples, the report (Debug text: NaN-safe) or the error text.
#[derive(Debug, PartialEq)]
struct Run {
    samples: Vec<Vec<u64>>,
    outcome: Result<String, String>,
}

fn serial(robot: &Robot, traj: &Trajectory) -> Run {
    let mut samples = Vec::new();
    let outcome = Sampler::new(robot, traj).unwrap().for_each(|s| samples.push(bits(s)));
    Run { samples, outcome: outcome.map(|r| format!("{r:?}")).map_err(|e| e.to_string()) }
}

fn parallel(robot: &Robot, traj: &Trajectory, threads: usize) -> Run {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    pool.install(|| {
        let mut samples = Vec::new();
        let outcome = Sampler::new(robot, traj).unwrap().for_each_par(|s| samples.push(bits(s)));
        Run { samples, outcome: outcome.map(|r| format!("{r:?}")).map_err(|e| e.to_string()) }
    })
}

fn assert_same(robot: &Robot, traj: &Trajectory, what: &str) -> Run {
    let want = serial(robot, traj);
    for threads in [1, 2, 3] {
        let got = parallel(robot, traj, threads);
        assert_eq!(got.samples.len(), want.samples.len(), "{what}, {threads} threads: sample count");
        assert!(got == want, "{what}, {threads} threads: parallel differs from serial");
    }
    want
}

fn scenario(file: &str) -> Scenario {
    let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../configs/scenarios");
    Scenario::from_file(root.join(file)).unwrap()
}

#[test]
fn report_scenarios_equal_serial() {
    for file in ["pick-place.toml", "ik-circle.toml", "fk-sweep.toml"] {
        let s = scenario(file);
        let mut traj = s.trajectory.clone();
        traj.dt = 1e-4; // 10^4 to 2 10^4 samples: many chunks and blocks
        let run = assert_same(&s.robot, &traj, file);
        assert!(run.outcome.is_ok() && run.samples.len() > 2 * SAMPLE_CHUNK, "{file}: {:?}", run.outcome);
        // And the scenario's own dt: a single chunk.
        assert_same(&s.robot, &s.trajectory, file);
    }
}

#[test]
fn collect_and_fold_equal_serial() {
    let s = scenario("pick-place.toml");
    let mut traj = s.trajectory.clone();
    traj.dt = 2e-4;
    let want = serial(&s.robot, &traj);
    let (samples, report) = Sampler::new(&s.robot, &traj).unwrap().collect_par().unwrap();
    assert_eq!(samples.iter().map(bits).collect::<Vec<_>>(), want.samples);
    assert_eq!(Ok(format!("{report:?}")), want.outcome);
    // fold_chunks_par: chunks of SAMPLE_CHUNK consecutive samples, indices in order.
    let mut chunks: Vec<Vec<u64>> = Vec::new();
    Sampler::new(&s.robot, &traj)
        .unwrap()
        .fold_chunks_par(
            Vec::new,
            |v: &mut Vec<u64>, k, _| v.push(k),
            |v| {
                chunks.push(std::mem::take(v));
                std::ops::ControlFlow::Continue(())
            },
        )
        .unwrap();
    let total = want.samples.len() as u64;
    assert_eq!(chunks.len() as u64, total.div_ceil(SAMPLE_CHUNK as u64));
    let flat: Vec<u64> = chunks.iter().flatten().copied().collect();
    assert_eq!(flat, (0..total).collect::<Vec<_>>());
    assert!(chunks[..chunks.len() - 1].iter().all(|c| c.len() == SAMPLE_CHUNK));
}

#[test]
fn consume_can_stop_early() {
    let s = scenario("pick-place.toml");
    let mut traj = s.trajectory.clone();
    traj.dt = 1e-4;
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        let (mut chunks, mut folded) = (0, 0);
        let counted = std::sync::atomic::AtomicUsize::new(0);
        pool.install(|| {
            Sampler::new(&s.robot, &traj)
                .unwrap()
                .fold_chunks_par(
                    || 0usize,
                    |n, _, _| {
                        *n += 1;
                        counted.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    },
                    |n| {
                        chunks += 1;
                        folded += std::mem::take(n);
                        if chunks == 3 {
                            std::ops::ControlFlow::Break(())
                        } else {
                            std::ops::ControlFlow::Continue(())
                        }
                    },
                )
                .unwrap();
        });
        assert_eq!((chunks, folded), (3, 3 * SAMPLE_CHUNK), "{threads} threads");
        // At most the first two blocks were computed (one handed out, the next in flight).
        let computed = counted.into_inner();
        assert!(computed <= 2 * rpr_traj::BLOCK_CHUNKS * SAMPLE_CHUNK, "{computed} samples computed");
    }
}

#[test]
fn continuing_a_started_sampler_equals_serial() {
    let s = scenario("ik-circle.toml");
    let mut traj = s.trajectory.clone();
    traj.dt = 1e-4;
    let want = serial(&s.robot, &traj);
    let mut sampler = Sampler::new(&s.robot, &traj).unwrap();
    let mut got: Vec<Vec<u64>> = (0..700).map(|_| bits(sampler.next_sample().unwrap().unwrap())).collect();
    let report = sampler.for_each_par(|s| got.push(bits(s))).unwrap();
    assert_eq!(got, want.samples);
    assert_eq!(Ok(format!("{report:?}")), want.outcome);
}

/// The report's arm with theta1 and theta3 unbounded, driven around a circle that encloses
/// the base 20 times: both angles wind by 40 pi, about a turn per chunk, so the guessed
/// start of most chunks is off by 2 pi and the chunk is recomputed from the exact state.
#[test]
fn winding_angles_equal_serial() {
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../configs/rpr.toml")).unwrap();
    let unbounded = text.replace("lower = \"-pi\", upper = \"pi\", ", "");
    assert_ne!(unbounded, text);
    let robot = Robot::from_toml_str(&unbounded).unwrap();
    let path = Path::circle([0.0, 0.0], 2.5, 20.0, 0.3).unwrap();
    for branch in [Branch::Rpr(RprBranch::D2Plus), Branch::Nearest] {
        let motion = Motion::Path(PathMotion::new(path, 0.0, 1.0, Profile::Linear).unwrap());
        let traj = Trajectory::new(motion, Space::Task, 1e-4).with_branch(branch);
        let run = assert_same(&robot, &traj, "winding circle");
        assert!(run.outcome.is_ok(), "{:?}", run.outcome);
        // theta1 went round 20 times: the serial sampler unwrapped it continuously.
        let q1_last = f64::from_bits(run.samples.last().unwrap()[12]);
        assert!(q1_last.abs() > 39.0 * std::f64::consts::PI, "q1 at the end {q1_last}");
    }
}

#[test]
fn numeric_ik_arm_falls_back_to_serial_with_equal_results() {
    let robot =
        Robot::from_toml_file(concat!(env!("CARGO_MANIFEST_DIR"), "/../../configs/planar-3r-standard.toml"))
            .unwrap();
    let ws = rpr_kin::KinData::new(&robot);
    let p = rpr_kin::planar_pose(&robot, &ws, &[0.3, 0.6, -0.4]).unwrap();
    let path = Path::circle([p.x - 0.05, p.y], 0.05, 1.0, p.phi).unwrap();
    let motion = Motion::Path(PathMotion::new(path, 0.0, 1.0, Profile::Quintic).unwrap());
    let traj = Trajectory::new(motion, Space::Task, 1e-3);
    let run = assert_same(&robot, &traj, "numeric IK circle");
    assert!(run.outcome.is_ok() && run.samples.len() > SAMPLE_CHUNK, "{:?}", run.outcome);
}

/// A line that leaves the workspace (the wrist point enters the l1 hole) after many chunks:
/// the same samples before it and the same error.
#[test]
fn first_error_and_the_samples_before_it_equal_serial() {
    let robot = Robot::report_arm();
    let phi = std::f64::consts::FRAC_PI_2;
    let path = Path::line([2.5, 2.0, phi], [0.0, 0.8, phi]).unwrap();
    let motion = Motion::Path(PathMotion::new(path, 0.0, 1.0, Profile::Linear).unwrap());
    let traj = Trajectory::new(motion, Space::Task, 5e-5).with_branch(Branch::Rpr(RprBranch::D2Plus));
    let run = assert_same(&robot, &traj, "line out of reach");
    let err = run.outcome.unwrap_err();
    assert!(run.samples.len() > 4 * SAMPLE_CHUNK, "{} samples before: {err}", run.samples.len());
    // A joint-space motion past a position limit.
    let plan = Plan::through(
        &[Waypoint::new(0.0, [0.0, 1.0, 0.0]), Waypoint::new(1.0, [4.0, 2.0, 0.0])],
        Profile::Cubic,
        &Via::Stop,
    )
    .unwrap();
    let traj = Trajectory::new(Motion::Plan(plan), Space::Joint, 1e-4);
    let run = assert_same(&robot, &traj, "joint limit");
    assert!(run.outcome.unwrap_err().contains("limit"));
    assert!(run.samples.len() > SAMPLE_CHUNK);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    /// Joint-space quintic motions on random chains of 1 to 7 joints.
    #[test]
    fn random_robots_in_joint_space_equal_serial(
        robot in rpr_dh::strategy::any_robots(1..=7),
        seed in 0u64..1000,
    ) {
        let n = robot.dof();
        let a: Vec<f64> = (0..n).map(|i| ((seed + 7 * i as u64) % 13) as f64 * 0.05 - 0.3).collect();
        let b: Vec<f64> = a.iter().map(|x| -0.5 * x + 0.1).collect();
        let clamp = |q: &[f64]| -> Vec<f64> {
            q.iter().enumerate().map(|(i, &x)| {
                let l = robot.joint(i).limits;
                let (lo, hi) = (l.lower.max(-1e3), l.upper.min(1e3));
                if lo <= hi { 0.5 * (lo + hi) + 0.25 * (hi - lo).min(1.0) * x } else { x }
            }).collect()
        };
        let plan = Plan::through(
            &[Waypoint::new(0.0, clamp(&a)), Waypoint::new(0.5, clamp(&b)), Waypoint::new(1.0, clamp(&a))],
            Profile::Quintic,
            &Via::Stop,
        ).unwrap();
        let traj = Trajectory::new(Motion::Plan(plan), Space::Joint, 4e-4);
        let want = serial(&robot, &traj);
        let got = parallel(&robot, &traj, 2);
        prop_assert!(got == want);
    }
}
