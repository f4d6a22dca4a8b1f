//! Kinematics benchmarks on pre-generated random states of the report's arm.
//!
//! `cargo bench -p rpr-kin --bench kinematics -- --warm-up-time 1 --measurement-time 3`

use std::f64::consts::PI;
use std::hint::black_box;

use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, Criterion, criterion_group, criterion_main};
use rpr_dh::Robot;
use rpr_kin::*;

const N: usize = 1024;

/// The states, drawn from a fixed seed so every run times the same ones.
fn states() -> (Vec<[f64; 3]>, Vec<[f64; 3]>) {
    let mut rng = rpr_dh::rng::SplitMix64::new(452);
    let q = (0..N).map(|_| [rng.range(-PI, PI), rng.range(0.5, 5.5), rng.range(-PI, PI)]).collect();
    let qd = (0..N).map(|_| [rng.range(-2.0, 2.0), rng.range(-2.0, 2.0), rng.range(-2.0, 2.0)]).collect();
    (q, qd)
}

fn kinematics(c: &mut Criterion) {
    let robot = Robot::report_arm();
    let mut ws = KinData::new(&robot);
    let (qs, qds) = states();
    let targets: Vec<PlanarPose> = qs.iter().map(|q| planar_pose(&robot, &ws, q).unwrap()).collect();
    let mut g = c.benchmark_group("kinematics");
    // One index into the states, carried from bench to bench.
    let mut i = 0;
    forward(&mut g, &robot, &mut ws, (&qs, &qds), &mut i);
    inverse(&mut g, &robot, &mut ws, &targets, &mut i);
    g.finish();
    workspace(c, &robot);
}

type Group<'a> = BenchmarkGroup<'a, WallTime>;

/// FK, the tool pose, the Jacobians and their rates, at state after state.
fn forward(
    g: &mut Group,
    robot: &Robot,
    ws: &mut KinData,
    (qs, qds): (&[[f64; 3]], &[[f64; 3]]),
    i: &mut usize,
) {
    g.bench_function("fk", |b| {
        b.iter(|| {
            *i = (*i + 1) & (N - 1);
            black_box(forward_kinematics(robot, ws, black_box(&qs[*i])).unwrap()[3].translation.x)
        })
    });
    g.bench_function("tool_pose", |b| {
        b.iter(|| {
            *i = (*i + 1) & (N - 1);
            black_box(tool_pose(robot, ws, black_box(&qs[*i])).unwrap().translation.x)
        })
    });
    g.bench_function("planar_pose", |b| {
        b.iter(|| {
            *i = (*i + 1) & (N - 1);
            black_box(planar_pose(robot, ws, black_box(&qs[*i])).unwrap())
        })
    });
    g.bench_function("jacobian", |b| {
        b.iter(|| {
            *i = (*i + 1) & (N - 1);
            black_box(jacobian(robot, ws, black_box(&qs[*i])).unwrap()[(0, 0)])
        })
    });
    g.bench_function("planar_jacobian", |b| {
        b.iter(|| {
            *i = (*i + 1) & (N - 1);
            black_box(planar_jacobian(robot, ws, black_box(&qs[*i])).unwrap()[(0, 0)])
        })
    });
    g.bench_function("jacobian_dot", |b| {
        b.iter(|| {
            *i = (*i + 1) & (N - 1);
            black_box(jacobian_dot(robot, ws, black_box(&qs[*i]), black_box(&qds[*i])).unwrap()[(0, 0)])
        })
    });
    g.bench_function("planar_jacobian_dot", |b| {
        b.iter(|| {
            *i = (*i + 1) & (N - 1);
            black_box(
                planar_jacobian_dot(robot, ws, black_box(&qs[*i]), black_box(&qds[*i])).unwrap()[(0, 0)],
            )
        })
    });
}

/// Closed-form IK (one call, and eight independent calls) and numeric IK of reachable poses.
fn inverse(g: &mut Group, robot: &Robot, ws: &mut KinData, targets: &[PlanarPose], i: &mut usize) {
    g.bench_function("ik_closed_form", |b| {
        b.iter(|| {
            *i = (*i + 1) & (N - 1);
            black_box(ik_closed_form(robot, ws, black_box(targets[*i])).unwrap())
        })
    });
    // Eight independent solves per iteration: the throughput when calls can overlap (one
    // call alone is bound by its dependency chain sin_cos -> sqrt -> atan2).
    g.bench_function("ik_closed_form_batch8", |b| {
        b.iter(|| {
            *i = (*i + 8) & (N - 8);
            let mut acc = 0.0;
            for t in &targets[*i..*i + 8] {
                acc += ik_closed_form(robot, ws, black_box(*t)).unwrap()[0].q[0];
            }
            black_box(acc)
        })
    });
    let opts = NumericIkOptions { attempts: 1, max_solutions: 1, ..Default::default() };
    g.bench_function("ik_numeric", |b| {
        b.iter(|| {
            *i = (*i + 1) & (N - 1);
            let r = ik_numeric(robot, ws, &IkTarget::Planar(black_box(targets[*i])), &opts).unwrap();
            black_box(r.best.residual)
        })
    });
}

/// The reachable-set analysis: the default, as `rpr workspace` computes it (serial and
/// parallel), and the general sweep.
fn workspace(c: &mut Criterion, robot: &Robot) {
    let mut g = c.benchmark_group("workspace");
    g.sample_size(10);
    g.bench_function("reachable_default", |b| {
        b.iter(|| {
            black_box(workspace_analysis(robot, &[], &WorkspaceOptions::default()).unwrap().reachable.area)
        })
    });
    // As `rpr workspace` computes it (eight tool angles k pi/4, resolution 256), serially and
    // on rayon's global pool; then the general sweep without the symmetry shortcut
    // (resolution 128, about 2 10^6 joint samples). Parallel results equal serial ones
    // exactly (tests/workspace.rs).
    let phis: Vec<f64> =
        (0..8).map(|k| k as f64 * std::f64::consts::FRAC_PI_4 - 0.75 * std::f64::consts::PI).collect();
    for (name, parallel) in [("reachable_serial", false), ("reachable_parallel", true)] {
        let opts = WorkspaceOptions { parallel, ..WorkspaceOptions::default() };
        g.bench_function(name, |b| {
            b.iter(|| black_box(workspace_analysis(robot, black_box(&phis), &opts).unwrap().reachable.area))
        });
    }
    for (name, parallel) in [("full_sweep_serial", false), ("full_sweep_parallel", true)] {
        let opts = WorkspaceOptions {
            parallel,
            exploit_symmetry: false,
            resolution: 128,
            ..WorkspaceOptions::default()
        };
        g.bench_function(name, |b| {
            b.iter(|| black_box(workspace_analysis(robot, &[], &opts).unwrap().reachable.area))
        });
    }
    g.finish();
}

criterion_group!(benches, kinematics);
criterion_main!(benches);
