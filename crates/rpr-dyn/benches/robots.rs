//! Criterion benchmarks of the dynamics of real arms: the UR5 and the Panda of
//! configs/ur5.toml and configs/panda.toml (imported from example-robot-data's URDFs with
//! `rpr import urdf --tip`), per call, over 1024 pre-generated random states within the
//! joint limits (one state per call, cycling; setup outside the timing):
//! `robots/<arm>/rnea`, `robots/<arm>/crba` and `robots/<arm>/forward` (forward dynamics,
//! tau = RNEA of the state). FK is in rpr-kin's `robots` bench. The Pinocchio rows they are
//! compared with come from scripts/peers/pinocchio-urdf-bench.sh (the same URDFs).
//!
//! `cargo bench -p rpr-dyn --bench robots -- --warm-up-time 1 --measurement-time 3`

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use rpr_dyn::{DynData, crba, forward_dynamics, rnea};

#[path = "common/robots.rs"]
mod common;
use common::{ROBOTS, STATES, States};

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("robots");
    for (name, text) in ROBOTS {
        let robot = common::robot(name, text);
        let st = States::new(&robot, 0x5eed_0000 ^ robot.dof() as u64);
        let mut ws = DynData::new(&robot);
        let n = robot.dof();
        let taus: Vec<f64> = (0..STATES)
            .flat_map(|i| {
                let (q, qd, qdd) = st.get(i);
                rnea(&robot, &mut ws, q, qd, qdd).unwrap().to_vec()
            })
            .collect();
        let mut i = 0usize;
        g.bench_function(format!("{name}/rnea"), |b| {
            b.iter(|| {
                i = (i + 1) & (STATES - 1);
                let (q, qd, qdd) = st.get(i);
                black_box(rnea(&robot, &mut ws, black_box(q), black_box(qd), black_box(qdd)).unwrap()[0])
            })
        });
        g.bench_function(format!("{name}/crba"), |b| {
            b.iter(|| {
                i = (i + 1) & (STATES - 1);
                black_box(crba(&robot, &mut ws, black_box(st.get(i).0)).unwrap()[(0, 0)])
            })
        });
        g.bench_function(format!("{name}/forward"), |b| {
            b.iter(|| {
                i = (i + 1) & (STATES - 1);
                let (q, qd, _) = st.get(i);
                let tau = &taus[i * n..(i + 1) * n];
                black_box(
                    forward_dynamics(&robot, &mut ws, black_box(q), black_box(qd), black_box(tau)).unwrap()
                        [0],
                )
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
