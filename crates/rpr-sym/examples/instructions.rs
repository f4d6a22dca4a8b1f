//! Instructions per call of the generated `tau` (the bench's modules) and of rpr-dyn's RNEA
//! and closed form, counted by callgrind (not timed: the count does not depend on the load
//! of a shared machine):
//!
//! ```sh
//! cargo build --release -p rpr-sym --example instructions
//! valgrind --tool=callgrind --callgrind-out-file=cg.out target/release/examples/instructions
//! callgrind_annotate --inclusive=yes cg.out | grep 'instructions::run_'
//! ```
//!
//! Each `run_*` makes [`CALLS`] calls on distinct states: its inclusive count divided by
//! `CALLS` is the instructions per call. `--summary` prints that division for the counts
//! given on standard input (`callgrind_annotate ... | instructions --summary`).

use std::hint::black_box;
use std::io::BufRead;

#[rustfmt::skip]
#[path = "../benches/generated/puma560_ne.rs"]
mod puma560_ne;
#[rustfmt::skip]
#[path = "../benches/generated/ur5_ne.rs"]
mod ur5_ne;
#[rustfmt::skip]
#[path = "../benches/generated/rpr_expanded.rs"]
mod rpr_expanded;
#[rustfmt::skip]
#[path = "../benches/generated/rpr_ne.rs"]
mod rpr_ne;

/// Calls per `run_*`.
const CALLS: usize = 10_000;

type State<const D: usize> = ([f64; D], [f64; D], [f64; D]);

/// `CALLS` distinct states, made before the counted functions run.
fn states<const D: usize>() -> Vec<State<D>> {
    (0..CALLS)
        .map(|k| {
            let f =
                |o: f64| std::array::from_fn(|i| ((i as f64 + 1.0) * 0.7 + k as f64 * 0.013 + o).sin() * 1.5);
            let mut q: [f64; D] = f(0.0);
            if D == 3 {
                q[1] = 1.0 + 0.5 * q[1] / 1.5; // the report arm's d2
            }
            (q, f(0.4), f(0.9))
        })
        .collect()
}

#[inline(always)]
fn generated_loop<const D: usize>(
    st: &[State<D>],
    tau: impl Fn(&[f64; D], &[f64; D], &[f64; D]) -> [f64; D],
) -> f64 {
    st.iter().map(|(q, qd, qdd)| tau(black_box(q), black_box(qd), black_box(qdd))[0]).sum()
}

#[inline(always)]
fn rnea_loop<const D: usize>(st: &[State<D>], robot: &rpr_dh::Robot) -> f64 {
    let mut ws = rpr_dyn::DynData::new(robot);
    st.iter()
        .map(|(q, qd, qdd)| {
            rpr_dyn::rnea(robot, &mut ws, black_box(q), black_box(qd), black_box(qdd)).unwrap()[0]
        })
        .sum()
}

#[inline(always)]
fn closed_form_loop(st: &[State<3>], cf: &rpr_dyn::RprClosedForm) -> f64 {
    let v = |a: &[f64; 3]| nalgebra::Vector3::from(*a);
    st.iter().map(|(q, qd, qdd)| cf.tau(black_box(&v(q)), black_box(&v(qd)), black_box(&v(qdd)))[0]).sum()
}

/// The robots and states the runs use.
struct Setup {
    puma: rpr_dh::Robot,
    ur5: rpr_dh::Robot,
    rpr: rpr_dh::Robot,
    s6: Vec<State<6>>,
    s3: Vec<State<3>>,
}

/// One function per measured thing, so that callgrind names each.
macro_rules! runs {
    ($($name:ident: |$s:ident| $body:expr;)*) => {
        $(
            #[inline(never)]
            fn $name($s: &Setup) -> f64 {
                $body
            }
        )*
    };
}

runs! {
    run_puma560_generated_ne: |s| generated_loop::<6>(&s.s6, puma560_ne::tau);
    run_puma560_rnea: |s| rnea_loop::<6>(&s.s6, &s.puma);
    run_ur5_generated_ne: |s| generated_loop::<6>(&s.s6, ur5_ne::tau);
    run_ur5_rnea: |s| rnea_loop::<6>(&s.s6, &s.ur5);
    run_rpr_generated: |s| generated_loop::<3>(&s.s3, rpr_expanded::tau);
    run_rpr_generated_ne: |s| generated_loop::<3>(&s.s3, rpr_ne::tau);
    run_rpr_closed_form: |s| closed_form_loop(&s.s3, &rpr_dyn::RprClosedForm::from_robot(&s.rpr).unwrap());
    run_rpr_rnea: |s| rnea_loop::<3>(&s.s3, &s.rpr);
    // what the modules' trig cost before they carried their own sin_cos: five of std's
    run_std_sin_cos_x5: |s| s.s6.iter().map(|(q, _, _)| (1..6).map(|j| black_box(q[j]).sin_cos().0).sum::<f64>()).sum();
}

fn robot(name: &str) -> rpr_dh::Robot {
    rpr_dh::Robot::from_toml_file(format!("{}/../../configs/{name}.toml", env!("CARGO_MANIFEST_DIR")))
        .unwrap()
}

fn main() {
    if std::env::args().any(|a| a == "--summary") {
        for line in std::io::stdin().lock().lines().map_while(Result::ok) {
            let count = line.split_whitespace().next().map(|c| c.replace(',', ""));
            if let (Some(c), Some(name)) =
                (count.and_then(|c| c.parse::<f64>().ok()), line.split("run_").nth(1))
            {
                println!("{:>10.0}  run_{}", c / CALLS as f64, name.trim());
            }
        }
        return;
    }
    let s = Setup {
        puma: robot("puma560"),
        ur5: robot("ur5"),
        rpr: rpr_dh::Robot::report_arm(),
        s6: states::<6>(),
        s3: states::<3>(),
    };
    let mut acc = 0.0;
    for run in [
        run_puma560_generated_ne,
        run_puma560_rnea,
        run_ur5_generated_ne,
        run_ur5_rnea,
        run_rpr_generated,
        run_rpr_generated_ne,
        run_rpr_closed_form,
        run_rpr_rnea,
        run_std_sin_cos_x5,
    ] {
        acc += run(&s);
    }
    println!("{acc}");
}
