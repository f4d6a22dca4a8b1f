//! Criterion benchmarks of RNEA and CRBA on random chains of 3, 6, 12 and 24 joints
//! (`scaling/rnea/N`, `scaling/crba/N`): RNEA grows linearly with the joint count, CRBA
//! quadratically (its inward sweep fills the N(N+1)/2 entries of M).
//!
//! The chains are drawn deterministically: mixed revolute and prismatic joints, random
//! modified-DH rows, random links (mass 0.1..5 kg, COM within 0.5 m, a rotated box's
//! inertia) from `rpr_dh::strategy` with a fixed proptest seed; 256 random states per
//! chain, one state per call, cycling.
//!
//! `cargo bench -p rpr-dyn --bench scaling -- --warm-up-time 1 --measurement-time 3`

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use proptest::strategy::{Strategy, ValueTree};
use proptest::test_runner::TestRunner;
use rpr_dh::{Convention, DhRow, JointKind, Robot};
use rpr_dyn::{DynData, crba, rnea};

const STATES: usize = 256;

/// A random chain of `dof` joints, the same on every run; it has both joint kinds.
fn chain(dof: usize) -> Robot {
    let mut runner = TestRunner::deterministic();
    loop {
        let joints = rpr_dh::strategy::robots(dof..=dof)
            .new_tree(&mut runner)
            .expect("the strategy draws robots")
            .current()
            .joints()
            .to_vec();
        let revolute = joints.iter().filter(|j| j.kind == JointKind::Revolute).count();
        if revolute > 0 && revolute < dof {
            return Robot::new(
                format!("random {dof}-joint chain"),
                Convention::Modified,
                nalgebra::Vector3::new(0.0, 0.0, -9.81),
                joints,
                DhRow::IDENTITY,
            )
            .expect("a valid chain");
        }
    }
}

fn states(dof: usize) -> Vec<[Vec<f64>; 3]> {
    let mut g = rpr_dh::test_rng::Lcg(0x9e37_79b9_7f4a_7c15 ^ dof as u64);
    let mut next = move || g.symmetric();
    (0..STATES)
        .map(|_| {
            let mut v = || (0..dof).map(|_| 2.0 * next()).collect::<Vec<f64>>();
            [v(), v(), v()]
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("scaling");
    for dof in [3, 6, 12, 24] {
        let robot = chain(dof);
        let st = states(dof);
        let mut ws = DynData::new(&robot);
        let mut i = 0usize;
        group.bench_function(BenchmarkId::new("rnea", dof), |b| {
            b.iter(|| {
                i = (i + 1) % STATES;
                let [q, qd, qdd] = &st[i];
                black_box(rnea(&robot, &mut ws, black_box(q), black_box(qd), black_box(qdd)).unwrap()[0])
            })
        });
        group.bench_function(BenchmarkId::new("crba", dof), |b| {
            b.iter(|| {
                i = (i + 1) % STATES;
                black_box(crba(&robot, &mut ws, black_box(&st[i][0])).unwrap()[(0, 0)])
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
