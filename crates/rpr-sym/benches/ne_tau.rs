//! Generated `tau` against the generic algorithms on the same robot, in one sitting:
//!
//! - `puma560/*`, `ur5/*`: the customised Newton–Euler module (`benches/generated/*_ne.rs`,
//!   `rpr --robot configs/ROBOT.toml derive --form newton-euler --format rust`) against
//!   rpr-dyn's RNEA;
//! - `rpr/*`: the report arm's expanded module (`rpr_expanded.rs`, `rpr derive --format rust`)
//!   and its Newton–Euler module (`rpr_ne.rs`) against rpr-dyn's hand-written closed form
//!   (the `torque/closed_form` bench of rpr-dyn) and RNEA.
//!
//! Each call takes the next of 1024 random states (as rpr-dyn's `dynamics` bench). The test
//! `bench_modules` keeps the included modules equal to the generator's output.
//!
//! `cargo bench -p rpr-sym --bench ne_tau -- --warm-up-time 1 --measurement-time 3`

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Vector3;

#[rustfmt::skip]
#[path = "generated/puma560_ne.rs"]
mod puma560_ne;
#[rustfmt::skip]
#[path = "generated/ur5_ne.rs"]
mod ur5_ne;
#[rustfmt::skip]
#[path = "generated/rpr_expanded.rs"]
mod rpr_expanded;
#[rustfmt::skip]
#[path = "generated/rpr_ne.rs"]
mod rpr_ne;

const N: usize = 1024;

type State<const D: usize> = ([f64; D], [f64; D], [f64; D]);

/// 1024 states with q, qd in (-2, 2) and qdd in (-5, 5) (prismatic joints of the report
/// arm: d2 in (0.2, 1.8)).
fn states<const D: usize>(prismatic: &[usize]) -> Vec<State<D>> {
    let mut s: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut next = move || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    (0..N)
        .map(|_| {
            let mut q = std::array::from_fn(|_| 2.0 * next());
            for &j in prismatic {
                q[j] = 1.0 + 0.8 * next();
            }
            (q, std::array::from_fn(|_| 2.0 * next()), std::array::from_fn(|_| 5.0 * next()))
        })
        .collect()
}

fn robot(name: &str) -> rpr_dh::Robot {
    let path = format!("{}/../../configs/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    rpr_dh::Robot::from_toml_file(path).unwrap()
}

/// `gen` against rpr-dyn's RNEA on `robot` (checked equal first), as `{tag}/tau_generated_ne`
/// and `{tag}/tau_rnea`.
fn against_rnea<const D: usize>(
    c: &mut Criterion,
    tag: &str,
    robot: &rpr_dh::Robot,
    generated: impl Fn(&[f64; D], &[f64; D], &[f64; D]) -> [f64; D],
) {
    let st = states::<D>(&[]);
    let mut ws = rpr_dyn::DynData::new(robot);
    for (q, qd, qdd) in &st[..16] {
        let t = rpr_dyn::rnea(robot, &mut ws, q, qd, qdd).unwrap().to_vec();
        let g = generated(q, qd, qdd);
        for i in 0..D {
            assert!((t[i] - g[i]).abs() <= 1e-9 * t[i].abs().max(1.0), "{tag} tau{i}: {} vs {}", g[i], t[i]);
        }
    }
    let mut i = 0usize;
    c.bench_function(&format!("{tag}/tau_generated_ne"), |b| {
        b.iter(|| {
            i = (i + 1) & (N - 1);
            let (q, qd, qdd) = &st[i];
            black_box(generated(black_box(q), black_box(qd), black_box(qdd)))
        })
    });
    c.bench_function(&format!("{tag}/tau_rnea"), |b| {
        b.iter(|| {
            i = (i + 1) & (N - 1);
            let (q, qd, qdd) = &st[i];
            black_box(rpr_dyn::rnea(robot, &mut ws, black_box(q), black_box(qd), black_box(qdd)).unwrap()[0])
        })
    });
}

fn industrial(c: &mut Criterion) {
    against_rnea::<6>(c, "puma560", &robot("puma560"), puma560_ne::tau);
    against_rnea::<6>(c, "ur5", &robot("ur5"), ur5_ne::tau);
}

fn report_arm(c: &mut Criterion) {
    let robot = rpr_dh::Robot::report_arm();
    let cf = rpr_dyn::RprClosedForm::from_robot(&robot).unwrap();
    let st = states::<3>(&[1]);
    let v: Vec<(Vector3<f64>, Vector3<f64>, Vector3<f64>)> =
        st.iter().map(|(q, qd, qdd)| (Vector3::from(*q), Vector3::from(*qd), Vector3::from(*qdd))).collect();
    for ((q, qd, qdd), (vq, vqd, vqdd)) in st.iter().zip(&v).take(16) {
        let t = cf.tau(vq, vqd, vqdd);
        for g in [rpr_expanded::tau(q, qd, qdd), rpr_ne::tau(q, qd, qdd)] {
            for k in 0..3 {
                assert!(
                    (t[k] - g[k]).abs() <= 1e-9 * t[k].abs().max(1.0),
                    "rpr tau{k}: {} vs {}",
                    g[k],
                    t[k]
                );
            }
        }
    }
    let mut i = 0usize;
    c.bench_function("rpr/tau_closed_form", |b| {
        b.iter(|| {
            i = (i + 1) & (N - 1);
            let (q, qd, qdd) = &v[i];
            black_box(cf.tau(black_box(q), black_box(qd), black_box(qdd)))
        })
    });
    c.bench_function("rpr/tau_generated", |b| {
        b.iter(|| {
            i = (i + 1) & (N - 1);
            let (q, qd, qdd) = &st[i];
            black_box(rpr_expanded::tau(black_box(q), black_box(qd), black_box(qdd)))
        })
    });
    c.bench_function("rpr/tau_generated_ne", |b| {
        b.iter(|| {
            i = (i + 1) & (N - 1);
            let (q, qd, qdd) = &st[i];
            black_box(rpr_ne::tau(black_box(q), black_box(qd), black_box(qdd)))
        })
    });
    let mut ws = rpr_dyn::DynData::new(&robot);
    c.bench_function("rpr/tau_rnea", |b| {
        b.iter(|| {
            i = (i + 1) & (N - 1);
            let (q, qd, qdd) = &st[i];
            black_box(rpr_dyn::rnea(&robot, &mut ws, black_box(q), black_box(qd), black_box(qdd)).unwrap()[0])
        })
    });
}

criterion_group!(benches, report_arm, industrial);
criterion_main!(benches);
