//! A loop of one hot path, for counting instructions per call with callgrind (repeatable
//! on a shared machine, unlike wall time):
//!
//! ```sh
//! cargo build --release -p rpr-tests --example hot_loop
//! valgrind --tool=callgrind target/release/examples/hot_loop fk 100000 [ROBOT.toml]
//! ```
//!
//! WHAT is `rnea`, `crba`, `fd`, `fk` or `none` (the loop alone: subtract its count);
//! the report's arm unless a robot file is given. Per call = (total - none) / N.
use std::hint::black_box;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let what = args.get(1).map(String::as_str).unwrap_or("rnea");
    let n: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(100_000);
    let robot = match args.get(3) {
        Some(p) => rpr_dh::Robot::from_toml_file(p).unwrap(),
        None => rpr_dh::Robot::report_arm(),
    };
    let dof = robot.dof();
    let mut dws = rpr_dyn::DynData::new(&robot);
    let mut kws = rpr_kin::KinData::new(&robot);
    let qs: Vec<Vec<f64>> =
        (0..1024).map(|k| (0..dof).map(|i| 0.5 + 0.001 * k as f64 + 0.3 * i as f64).collect()).collect();
    let mut acc = 0.0;
    for k in 0..n {
        let q = black_box(&qs[k & 1023]);
        acc += match what {
            "rnea" => rpr_dyn::rnea(&robot, &mut dws, q, q, q).unwrap()[0],
            "crba" => rpr_dyn::crba(&robot, &mut dws, q).unwrap()[(0, 0)],
            "fd" => rpr_dyn::forward_dynamics(&robot, &mut dws, q, q, q).unwrap()[0],
            "fk" => rpr_kin::forward_kinematics(&robot, &mut kws, q).unwrap()[dof].translation.vector.x,
            "none" => q[0],
            _ => panic!("what?"),
        };
    }
    println!("{acc}");
}
