//! A loop of `rpr_dyn::regressor` calls on one of the benchmarked arms, for counting
//! instructions per call with callgrind (repeatable on a shared machine, unlike wall time)
//! and for a load-robust timing (the best of many short runs):
//!
//! ```sh
//! cargo build --release -p rpr-dyn --example regressor_loop
//! valgrind --tool=callgrind --callgrind-out-file=cg.out target/release/examples/regressor_loop ur5 count 10000
//! valgrind --tool=callgrind --callgrind-out-file=cg0.out target/release/examples/regressor_loop ur5 none 10000
//! target/release/examples/regressor_loop ur5 time
//! ```
//!
//! ARM is `rpr` (the report's arm), `ur5` or `panda` (configs/); `count N` makes N calls
//! (`none N` the same loop without the call: per call = (count − none) / N, from the two
//! runs' `Collected` totals); `time` prints the best per-call time of 200 runs of 2000
//! calls. The states are the bench's (1024 random states within the joint limits).

use std::hint::black_box;
use std::time::Instant;

use rpr_dh::Robot;
use rpr_dyn::{RegressorData, RegressorOptions, regressor};

#[path = "../benches/common/robots.rs"]
mod common;
use common::{ROBOTS, STATES, States};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let arm = args.get(1).map(String::as_str).unwrap_or("rpr");
    let what = args.get(2).map(String::as_str).unwrap_or("time");
    let calls: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(10_000);
    let robot = match arm {
        "rpr" => Robot::report_arm(),
        _ => {
            let (name, text) = ROBOTS.iter().find(|(name, _)| *name == arm).expect("arm: rpr, ur5 or panda");
            common::robot(name, text)
        }
    };
    let st = States::new(&robot, 0x5eed_0000 ^ robot.dof() as u64);
    let mut ws = RegressorData::new(&robot);
    let opts = RegressorOptions::RIGID;
    let p = opts.columns(robot.dof());
    let mut y = vec![0.0; robot.dof() * p];
    let mut call = |i: usize| {
        let (q, qd, qdd) = st.get(i & (STATES - 1));
        regressor(&robot, &mut ws, opts, black_box(q), black_box(qd), black_box(qdd), &mut y).unwrap();
        black_box(y[p - 1])
    };
    let mut acc = 0.0;
    match what {
        "count" => (0..calls).for_each(|i| acc += call(i)),
        "none" => (0..calls).for_each(|i| acc += black_box(st.get(i & (STATES - 1)).0[0])),
        "time" => {
            let mut best = f64::INFINITY;
            for _ in 0..200 {
                let t0 = Instant::now();
                (0..2000).for_each(|i| acc += call(i));
                best = best.min(t0.elapsed().as_secs_f64() * 1e9 / 2000.0);
            }
            println!("{arm}: regressor best {best:.1} ns per call");
        }
        _ => panic!("what: count, none or time"),
    }
    black_box(acc);
}
