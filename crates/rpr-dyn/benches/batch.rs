//! Criterion benchmarks of batch evaluation on the report's arm over 100,000 pre-generated
//! random states (the C++ peer bench's count and ranges), reported per state
//! (`Throughput::Elements`): `batch/closed_form` (vectorised, one core),
//! `batch/closed_form_parallel` (rayon, all cores), `batch/closed_form_scalar` (the scalar
//! `RprClosedForm::tau` in a loop, for reference), `batch/rnea` (lane-parallel RNEA),
//! `batch/rnea_loop` (`rnea` state by state) and `batch/rnea_parallel`.
//!
//! `cargo bench -p rpr-dyn --bench batch -- --warm-up-time 1 --measurement-time 3`

use std::f64::consts::PI;
use std::hint::black_box;

use criterion::{Criterion, SamplingMode, Throughput, criterion_group, criterion_main};
use nalgebra::Vector3;
use rpr_dh::Robot;
use rpr_dyn::batch::{BatchData, RprBatch, rnea_batch, rnea_batch_loop, rnea_batch_par};

const N: usize = 100_000;

/// Joint-major states: theta in [-pi, pi), d2 in [0.2, 3), qd and qdd in [-2, 2).
fn states() -> [Vec<f64>; 3] {
    let mut g = rpr_dh::test_rng::Lcg(0x2545_f491_4f6c_dd1d);
    let mut next = move || g.unit();
    let mut q = vec![0.0; 3 * N];
    let mut qd = vec![0.0; 3 * N];
    let mut qdd = vec![0.0; 3 * N];
    for i in 0..N {
        q[i] = PI * (2.0 * next() - 1.0);
        q[N + i] = 0.2 + 2.8 * next();
        q[2 * N + i] = PI * (2.0 * next() - 1.0);
        for j in 0..3 {
            qd[j * N + i] = 4.0 * next() - 2.0;
            qdd[j * N + i] = 4.0 * next() - 2.0;
        }
    }
    [q, qd, qdd]
}

fn split(v: &[f64]) -> [&[f64]; 3] {
    let (a, rest) = v.split_at(N);
    let (b, c) = rest.split_at(N);
    [a, b, c]
}

fn split_mut(v: &mut [f64]) -> [&mut [f64]; 3] {
    let (a, rest) = v.split_at_mut(N);
    let (b, c) = rest.split_at_mut(N);
    [a, b, c]
}

fn bench(c: &mut Criterion) {
    let robot = Robot::report_arm();
    let batch = RprBatch::from_robot(&robot).unwrap();
    let [q, qd, qdd] = states();
    let mut tau = vec![0.0; 3 * N];
    let mut group = c.benchmark_group("batch");
    group.throughput(Throughput::Elements(N as u64));
    // One iteration is a whole batch (0.3-40 ms): flat sampling with 20 samples keeps each
    // bench within its measurement time.
    group.sampling_mode(SamplingMode::Flat).sample_size(20);
    group.bench_function("closed_form", |b| {
        b.iter(|| {
            batch.tau(split(black_box(&q)), split(&qd), split(&qdd), split_mut(&mut tau)).unwrap();
            black_box(tau[7])
        })
    });
    group.bench_function("closed_form_parallel", |b| {
        b.iter(|| {
            batch.tau_par(split(black_box(&q)), split(&qd), split(&qdd), split_mut(&mut tau)).unwrap();
            black_box(tau[7])
        })
    });
    let cf = *batch.scalar();
    let fixed: Vec<[Vector3<f64>; 3]> = (0..N)
        .map(|i| {
            let at = |v: &[f64]| Vector3::new(v[i], v[N + i], v[2 * N + i]);
            [at(&q), at(&qd), at(&qdd)]
        })
        .collect();
    group.bench_function("closed_form_scalar", |b| {
        b.iter(|| {
            for (i, [q, qd, qdd]) in fixed.iter().enumerate() {
                let t = cf.tau(black_box(q), qd, qdd);
                tau[i] = t.x;
                tau[N + i] = t.y;
                tau[2 * N + i] = t.z;
            }
            black_box(tau[7])
        })
    });
    let mut ws = BatchData::new(&robot);
    group.bench_function("rnea", |b| {
        b.iter(|| {
            rnea_batch(&robot, &mut ws, black_box(&q), &qd, &qdd, &mut tau).unwrap();
            black_box(tau[7])
        })
    });
    group.bench_function("rnea_loop", |b| {
        b.iter(|| {
            rnea_batch_loop(&robot, &mut ws, black_box(&q), &qd, &qdd, &mut tau).unwrap();
            black_box(tau[7])
        })
    });
    group.bench_function("rnea_parallel", |b| {
        b.iter(|| {
            rnea_batch_par(&robot, black_box(&q), &qd, &qdd, &mut tau).unwrap();
            black_box(tau[7])
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
