//! One module per command; each builds a JSON value with the documented keys and
//! hands it to `crate::output::emit`.

pub(crate) mod derive;
pub mod dynamics;
pub(crate) mod excite;
pub(crate) mod fk;
pub(crate) mod identify;
pub mod ik;
pub(crate) mod interop;
pub(crate) mod jacobian;
pub mod retime;
pub(crate) mod samples;
pub(crate) mod simulate;
pub mod traj;
pub(crate) mod workspace;

use crate::Ctx;
use crate::cli::Command;
use crate::error::Result;
use crate::vector::parse_vector;

/// Runs one command.
pub(crate) fn dispatch(ctx: &mut Ctx<'_>, command: Command) -> Result<()> {
    match command {
        Command::Fk(a) => fk::run(ctx, &a),
        Command::Ik(a) => ik::run(ctx, &a),
        Command::Jacobian(a) => jacobian::run(ctx, &a),
        Command::Dynamics(a) => dynamics::run_inverse(ctx, &a),
        Command::Forward(a) => dynamics::run_forward(ctx, &a),
        Command::Traj(a) => traj::run(ctx, &a),
        Command::Simulate(a) => simulate::run(ctx, &a),
        Command::Workspace(a) => workspace::run(ctx, &a),
        Command::Report(a) => crate::report::run(ctx, &a),
        Command::Export(a) => interop::run_export(ctx, &a),
        Command::Import(a) => interop::run_import(ctx, &a),
        Command::Retime(a) => retime::run(ctx, &a),
        Command::Derive(a) => derive::run(ctx, &a),
        Command::Identify(a) => identify::run(ctx, &a),
        Command::Excite(a) => excite::run(ctx, &a),
    }
}

/// Parses a joint-space vector flag: one value per joint of the robot.
pub(crate) fn joint_vector(robot: &rpr_dh::Robot, flag: &str, text: &str) -> Result<Vec<f64>> {
    let n = robot.dof();
    let what = format!(
        "one per joint of the {n}-joint arm {}: {}",
        rpr_dh::text::quote(robot.name()),
        robot
            .joints()
            .iter()
            .map(|j| format!("{} ({})", rpr_dh::text::cut(&j.name), unit_of(j.kind, flag)))
            .collect::<Vec<_>>()
            .join(", ")
    );
    parse_vector(flag, text, Some(n), &what)
}

/// An optional joint-space vector flag (zeros when absent).
pub(crate) fn joint_vector_or_zeros(
    robot: &rpr_dh::Robot,
    flag: &str,
    text: Option<&str>,
) -> Result<Vec<f64>> {
    match text {
        Some(t) => joint_vector(robot, flag, t),
        None => Ok(vec![0.0; robot.dof()]),
    }
}

/// The unit of a joint quantity named by its flag (`q`, `qd`, `qdd`, `tau`).
pub(crate) fn unit_of(kind: rpr_dh::JointKind, flag: &str) -> &'static str {
    let revolute = kind == rpr_dh::JointKind::Revolute;
    match (flag, revolute) {
        ("qd", true) => "rad/s",
        ("qd", false) => "m/s",
        ("qdd", true) => "rad/s^2",
        ("qdd", false) => "m/s^2",
        ("tau", true) => "N m",
        ("tau", false) => "N",
        (_, true) => "rad",
        (_, false) => "m",
    }
}

/// The joint units of a robot for a quantity, e.g. "rad, m, rad".
pub(crate) fn units_list(robot: &rpr_dh::Robot, flag: &str) -> String {
    robot.joints().iter().map(|j| unit_of(j.kind, flag)).collect::<Vec<_>>().join(", ")
}
