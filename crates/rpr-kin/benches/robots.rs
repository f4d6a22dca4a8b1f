//! Criterion benchmark of forward kinematics on real arms: the UR5 and the Panda of
//! configs/ur5.toml and configs/panda.toml (imported from example-robot-data's URDFs),
//! `robots/<arm>/fk` (every link frame and the tool pose, as `kinematics/fk`), over 1024
//! pre-generated random states within the joint limits (the states of rpr-dyn's `robots`
//! bench, from the same shared module).
//!
//! `cargo bench -p rpr-kin --bench robots -- --warm-up-time 1 --measurement-time 3`

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use rpr_kin::{KinData, forward_kinematics};

#[path = "../../rpr-dyn/benches/common/robots.rs"]
#[allow(dead_code)]
mod common;
use common::{ROBOTS, STATES, States};

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("robots");
    for (name, text) in ROBOTS {
        let robot = common::robot(name, text);
        let st = States::new(&robot, 0x5eed_0000 ^ robot.dof() as u64);
        let mut ws = KinData::new(&robot);
        let n = robot.dof();
        let mut i = 0usize;
        g.bench_function(format!("{name}/fk"), |b| {
            b.iter(|| {
                i = (i + 1) & (STATES - 1);
                black_box(
                    forward_kinematics(&robot, &mut ws, black_box(st.get(i).0)).unwrap()[n].translation.x,
                )
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
