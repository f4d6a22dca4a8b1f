//! Criterion benchmarks of the joint torque regressor `Y(q, qd, qdd)` (rigid body, n × 10n,
//! row-major, `rpr_dyn::regressor`), per state, on the report's arm, the UR5 and the Panda
//! (configs/), over 1024 pre-generated random states within the joint limits (one state
//! per call, cycling; setup outside the timing): `regressor/<arm>`; and the base
//! regressor `Y_b` of the report arm (`regressor/rpr/base`, Y then its independent
//! columns). Pinocchio's `computeJointTorqueRegressor` on the same URDF models is timed by
//! scripts/peers/pinocchio-urdf-bench.sh (row `regressor`).
//!
//! `cargo bench -p rpr-dyn --bench regressor -- --warm-up-time 1 --measurement-time 3`

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use rpr_dh::Robot;
use rpr_dyn::{BaseParameters, RegressorData, RegressorOptions, regressor};

#[path = "common/robots.rs"]
mod common;
use common::{ROBOTS, STATES, States};

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("regressor");
    let report = ("rpr", Robot::report_arm());
    let arms = ROBOTS.iter().map(|(name, text)| (*name, common::robot(name, text)));
    for (name, robot) in std::iter::once(report).chain(arms) {
        let st = States::new(&robot, 0x5eed_0000 ^ robot.dof() as u64);
        let mut ws = RegressorData::new(&robot);
        let n = robot.dof();
        let opts = RegressorOptions::RIGID;
        let p = opts.columns(n);
        let mut y = vec![0.0; n * p];
        let mut i = 0usize;
        g.bench_function(name, |b| {
            b.iter(|| {
                i = (i + 1) & (STATES - 1);
                let (q, qd, qdd) = st.get(i);
                regressor(&robot, &mut ws, opts, black_box(q), black_box(qd), black_box(qdd), &mut y)
                    .unwrap();
                black_box(y[p - 1])
            })
        });
        if name == "rpr" {
            let base = BaseParameters::of(&robot, opts).unwrap();
            let mut yb = vec![0.0; n * base.count()];
            g.bench_function("rpr/base", |b| {
                b.iter(|| {
                    i = (i + 1) & (STATES - 1);
                    let (q, qd, qdd) = st.get(i);
                    regressor(&robot, &mut ws, opts, black_box(q), black_box(qd), black_box(qdd), &mut y)
                        .unwrap();
                    base.base_regressor(&y, &mut yb).unwrap();
                    black_box(yb[0])
                })
            });
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
