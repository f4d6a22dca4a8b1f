//! `trajectory/plan_and_sample`: plan the report's pick-and-place motion (cubic, stop at the
//! via point) and stream 10^5 joint-space samples through it: closed-form IK, planar
//! Jacobian and Jdot, exact qd and qdd, RNEA torques, limit checks. The robot is loaded
//! outside the timing; planning and the sampler's buffers (a constant few allocations,
//! independent of the sample count) are inside it.
//!
//! `trajectory/sample_serial` and `trajectory/sample_parallel`: the same 10^5 samples of the
//! planned motion through `Sampler::for_each` and `Sampler::for_each_par` (rayon's global
//! pool, one thread per core); per-sample times (`Throughput::Elements`). The two produce
//! the same samples bit for bit (tests/parallel.rs).

use std::f64::consts::FRAC_PI_2;
use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use rpr_kin::RprBranch;
use rpr_traj::{Branch, Motion, Plan, Profile, Sampler, Space, Trajectory, Via, Waypoint};

/// The report's pick-and-place waypoints (x, y, phi).
fn pick_place_waypoints() -> [Waypoint; 3] {
    [
        Waypoint::new(0.0, [1.5, 2.0, FRAC_PI_2]),
        Waypoint::new(1.0, [2.5, 2.0, FRAC_PI_2]),
        Waypoint::new(2.0, [2.5, 2.5, FRAC_PI_2]),
    ]
}

fn plan_and_sample(c: &mut Criterion) {
    let robot = rpr_dh::Robot::report_arm();
    let waypoints = pick_place_waypoints();
    let dt = 2.0e-5; // 100 001 grid points + the second sample at the via point
    let mut group = c.benchmark_group("trajectory");
    group.sample_size(20);
    group.bench_function("plan_and_sample", |b| {
        b.iter(|| {
            let plan = Plan::through(black_box(&waypoints), Profile::Cubic, &Via::Stop).unwrap();
            let traj = Trajectory::new(Motion::Plan(plan), Space::Task, dt)
                .with_branch(Branch::Rpr(RprBranch::D2Plus));
            let mut sampler = Sampler::new(&robot, &traj).unwrap();
            assert_eq!(sampler.len(), 100_002);
            let mut sum = 0.0;
            while let Some(s) = sampler.next_sample() {
                let s = s.unwrap();
                sum += s.tau[0] + s.tau[1] + s.tau[2];
            }
            black_box(sum)
        })
    });
    group.finish();
}

fn sample_serial_vs_parallel(c: &mut Criterion) {
    let robot = rpr_dh::Robot::report_arm();
    let waypoints = pick_place_waypoints();
    let plan = Plan::through(&waypoints, Profile::Cubic, &Via::Stop).unwrap();
    let traj =
        Trajectory::new(Motion::Plan(plan), Space::Task, 2.0e-5).with_branch(Branch::Rpr(RprBranch::D2Plus));
    let count = Sampler::new(&robot, &traj).unwrap().len();
    let mut group = c.benchmark_group("trajectory");
    group.sample_size(20);
    group.throughput(Throughput::Elements(count as u64));
    group.bench_function("sample_serial", |b| {
        b.iter(|| {
            let mut sum = 0.0;
            let sampler = Sampler::new(&robot, black_box(&traj)).unwrap();
            sampler.for_each(|s| sum += s.tau[0] + s.tau[1] + s.tau[2]).unwrap();
            black_box(sum)
        })
    });
    group.bench_function("sample_parallel", |b| {
        b.iter(|| {
            let mut sum = 0.0;
            let sampler = Sampler::new(&robot, black_box(&traj)).unwrap();
            sampler.for_each_par(|s| sum += s.tau[0] + s.tau[1] + s.tau[2]).unwrap();
            black_box(sum)
        })
    });
    group.finish();
}

criterion_group!(benches, plan_and_sample, sample_serial_vs_parallel);
criterion_main!(benches);
