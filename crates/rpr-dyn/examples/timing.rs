//! Load-robust per-call timings of the dynamics of the report's arm: the best of many short
//! runs (about 0.5 ms each) over 1024 pre-generated random states, so that runs a busy
//! machine interrupted are discarded. A companion to the criterion bench
//! (`benches/dynamics.rs`), whose medians on a shared machine include the interruptions.
//!
//! `cargo run --release -p rpr-dyn --example timing`

use std::hint::black_box;
use std::time::Instant;

use nalgebra::Vector3;
use rpr_dh::Robot;
use rpr_dyn::*;

const N: usize = 1024;

/// Best per-call time (ns) of `runs` runs of `calls` calls each.
fn best(runs: usize, calls: usize, mut f: impl FnMut(usize) -> f64) -> f64 {
    let mut best = f64::INFINITY;
    let mut acc = 0.0;
    for _ in 0..runs {
        let t0 = Instant::now();
        for i in 0..calls {
            acc += f(i & (N - 1));
        }
        best = best.min(t0.elapsed().as_secs_f64() * 1e9 / calls as f64);
    }
    black_box(acc);
    best
}

fn main() -> Result<(), DynError> {
    let robot = Robot::report_arm();
    let mut g = rpr_dh::test_rng::Lcg(0x9e37_79b9_7f4a_7c15);
    let mut next = move || g.symmetric();
    let st: Vec<[[f64; 3]; 3]> = (0..N)
        .map(|_| {
            [
                [3.0 * next(), 1.0 + 2.0 * next().abs(), 3.0 * next()],
                [2.0 * next(), 2.0 * next(), 2.0 * next()],
                [5.0 * next(), 5.0 * next(), 5.0 * next()],
            ]
        })
        .collect();
    let mut ws = DynData::new(&robot);
    let cf = RprClosedForm::from_robot(&robot)?;
    let fixed: Vec<_> =
        st.iter().map(|s| (Vector3::from(s[0]), Vector3::from(s[1]), Vector3::from(s[2]))).collect();
    let mut taus = Vec::with_capacity(N);
    for s in &st {
        taus.push(rnea(&robot, &mut ws, &s[0], &s[1], &s[2])?.to_vec());
    }
    let (runs, calls) = (400, 5000);
    let rows: [(&str, f64); 6] = [
        (
            "torque/closed_form",
            best(runs, calls, |i| {
                let (q, qd, qdd) = &fixed[i];
                cf.tau(black_box(q), black_box(qd), black_box(qdd)).x
            }),
        ),
        (
            "torque/rnea",
            best(runs, calls, |i| {
                let s = &st[i];
                rnea(&robot, &mut ws, black_box(&s[0]), black_box(&s[1]), black_box(&s[2]))
                    .map_or(f64::NAN, |t| t[0])
            }),
        ),
        (
            "mass_matrix/crba",
            best(runs, calls, |i| {
                crba(&robot, &mut ws, black_box(&st[i][0])).map_or(f64::NAN, |m| m[(0, 0)])
            }),
        ),
        (
            "coriolis/matrix",
            best(runs, calls / 4, |i| {
                let s = &st[i];
                coriolis_matrix(&robot, &mut ws, black_box(&s[0]), black_box(&s[1]))
                    .map_or(f64::NAN, |c| c[(0, 0)])
            }),
        ),
        (
            "gravity/rnea",
            best(runs, calls, |i| gravity(&robot, &mut ws, black_box(&st[i][0])).map_or(f64::NAN, |g| g[0])),
        ),
        (
            "forward/fd",
            best(runs, calls, |i| {
                let s = &st[i];
                forward_dynamics(&robot, &mut ws, black_box(&s[0]), black_box(&s[1]), black_box(&taus[i]))
                    .map_or(f64::NAN, |a| a[0])
            }),
        ),
    ];
    for (name, ns) in rows {
        println!("{name:20} {ns:7.1} ns/call (best of {runs} runs)");
    }
    Ok(())
}
