//! Validates robot files and prints what is wrong, or a one-line summary.
//!
//! `cargo run -p rpr-dh --example check -- configs/rpr.toml [more.toml ...]`

use std::process::ExitCode;

fn main() -> ExitCode {
    let mut status = ExitCode::SUCCESS;
    for path in std::env::args().skip(1) {
        match rpr_dh::Robot::from_toml_file(&path) {
            Ok(r) => println!(
                "{path}: {:?}, {} joints ({}), {} DH, {:.3} kg, gravity {:?} m/s^2",
                r.name(),
                r.dof(),
                r.joints().iter().map(|j| j.name.as_str()).collect::<Vec<_>>().join(", "),
                r.convention().as_str(),
                r.total_mass(),
                r.gravity().as_slice()
            ),
            Err(e) => {
                eprintln!("{e}");
                status = ExitCode::from(2);
            }
        }
    }
    status
}
