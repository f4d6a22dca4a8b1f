//! `retime/pick_place/{200,1000}`: TOPP-RA on the report's pick-and-place path
//! (configs/scenarios/pick-place.toml, the corner at the via point) with N stages: the path
//! coefficients (IK, J, Jdot, three RNEA passes per grid point), the backward and forward
//! passes, reachable sets and limit curves. Loading the scenario and building the
//! geometric path are outside the timing; uniform resampling is off (`dt: None`).

use std::hint::black_box;
use std::path::PathBuf;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use rpr_traj::Scenario;
use rpr_traj::retime::{GeometricPath, RetimeOptions, Spacing, retime};

fn pick_place(c: &mut Criterion) {
    let file = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../configs/scenarios/pick-place.toml");
    let scenario = Scenario::from_file(file).unwrap();
    let path = GeometricPath::from_scenario(&scenario, Spacing::Length).unwrap();
    let mut group = c.benchmark_group("retime/pick_place");
    for stages in [200usize, 1000] {
        let options = RetimeOptions { stages, dt: None, ..RetimeOptions::default() };
        group.bench_with_input(BenchmarkId::from_parameter(stages), &options, |b, o| {
            b.iter(|| black_box(retime(&scenario.robot, black_box(&path), o).unwrap().duration))
        });
    }
    group.finish();
}

criterion_group!(benches, pick_place);
criterion_main!(benches);
