//! Criterion benchmarks of the dynamics of the report's arm, per call, over 1024
//! pre-generated random states (one state per call, cycling; setup outside the timing).
//!
//! `cargo bench -p rpr-dyn --bench dynamics -- --warm-up-time 1 --measurement-time 3`

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Vector3;
use rpr_dh::Robot;
use rpr_dyn::*;

const N: usize = 1024;

struct State {
    q: [f64; 3],
    qd: [f64; 3],
    qdd: [f64; 3],
}

fn states() -> Vec<State> {
    let mut g = rpr_dh::test_rng::Lcg(0x9e37_79b9_7f4a_7c15);
    let mut next = move || g.symmetric();
    (0..N)
        .map(|_| State {
            q: [3.0 * next(), 1.0 + 2.0 * next().abs(), 3.0 * next()],
            qd: [2.0 * next(), 2.0 * next(), 2.0 * next()],
            qdd: [5.0 * next(), 5.0 * next(), 5.0 * next()],
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let robot = Robot::report_arm();
    let st = states();
    let mut ws = DynData::new(&robot);
    let cf = RprClosedForm::from_robot(&robot).unwrap();
    let taus: Vec<[f64; 3]> = st
        .iter()
        .map(|s| {
            let t = rnea(&robot, &mut ws, &s.q, &s.qd, &s.qdd).unwrap();
            [t[0], t[1], t[2]]
        })
        .collect();
    let fixed: Vec<(Vector3<f64>, Vector3<f64>, Vector3<f64>)> =
        st.iter().map(|s| (Vector3::from(s.q), Vector3::from(s.qd), Vector3::from(s.qdd))).collect();

    let mut i = 0usize;
    c.bench_function("torque/closed_form", |b| {
        b.iter(|| {
            i = (i + 1) & (N - 1);
            let (q, qd, qdd) = &fixed[i];
            black_box(cf.tau(black_box(q), black_box(qd), black_box(qdd)))
        })
    });
    c.bench_function("torque/rnea", |b| {
        b.iter(|| {
            i = (i + 1) & (N - 1);
            let s = &st[i];
            black_box(rnea(&robot, &mut ws, black_box(&s.q), black_box(&s.qd), black_box(&s.qdd)).unwrap()[0])
        })
    });
    c.bench_function("mass_matrix/crba", |b| {
        b.iter(|| {
            i = (i + 1) & (N - 1);
            black_box(crba(&robot, &mut ws, black_box(&st[i].q)).unwrap()[(0, 0)])
        })
    });
    c.bench_function("coriolis/matrix", |b| {
        b.iter(|| {
            i = (i + 1) & (N - 1);
            let s = &st[i];
            black_box(coriolis_matrix(&robot, &mut ws, black_box(&s.q), black_box(&s.qd)).unwrap()[(0, 0)])
        })
    });
    c.bench_function("gravity/rnea", |b| {
        b.iter(|| {
            i = (i + 1) & (N - 1);
            black_box(gravity(&robot, &mut ws, black_box(&st[i].q)).unwrap()[0])
        })
    });
    c.bench_function("forward/fd", |b| {
        b.iter(|| {
            i = (i + 1) & (N - 1);
            let s = &st[i];
            black_box(
                forward_dynamics(&robot, &mut ws, black_box(&s.q), black_box(&s.qd), black_box(&taus[i]))
                    .unwrap()[0],
            )
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
