//! The `rpr` command line (skeleton until the CLI issue lands).

use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let robot = rpr_dh::Robot::report_arm();
    match args.first().map(String::as_str) {
        Some("report") => {
            eprintln!(
                "rpr report: not implemented yet (the CLI issue builds it); built-in robot {:?} with {} joints loaded",
                robot.name(),
                robot.dof()
            );
            ExitCode::SUCCESS
        }
        _ => {
            eprintln!("usage: rpr report   (the other commands come with the CLI issue)");
            ExitCode::from(2)
        }
    }
}
