//! `rpr export urdf|mjcf` and `rpr import urdf FILE`: the robot file to and from
//! URDF (ROS, Pinocchio) and MJCF (MuJoCo), through `rpr_dh::interop` (see docs/interop.md).

use std::path::Path;

use crate::Ctx;
use crate::atomic::write_atomic;
use crate::cli::{ExportArgs, ExportFormat, ImportArgs};
use crate::error::{CliError, Result};

/// Writes `text` atomically to `out`, or to standard output when `out` is `None`.
pub fn write_text(ctx: &mut Ctx<'_>, out: Option<&Path>, text: &str) -> Result<()> {
    match out {
        Some(path) => write_atomic(path, text.as_bytes()),
        None => {
            ctx.out.write_all(text.as_bytes()).map_err(CliError::output)?;
            ctx.out.flush().map_err(CliError::output)
        }
    }
}

/// The exported document of `robot` in `format`.
///
/// ```
/// use rpr_cli::{cli::ExportFormat, commands::interop::export_text};
/// let urdf = export_text(&rpr_dh::Robot::report_arm(), ExportFormat::Urdf);
/// assert!(urdf.contains("<robot"));
/// assert!(export_text(&rpr_dh::Robot::report_arm(), ExportFormat::Mjcf).contains("<mujoco"));
/// ```
pub fn export_text(robot: &rpr_dh::Robot, format: ExportFormat) -> String {
    match format {
        ExportFormat::Urdf => rpr_dh::to_urdf(robot),
        ExportFormat::Mjcf => rpr_dh::to_mjcf(robot),
    }
}

/// Runs `rpr export`.
pub fn run_export(ctx: &mut Ctx<'_>, a: &ExportArgs) -> Result<()> {
    let text = export_text(&ctx.robot, a.model);
    write_text(ctx, a.out.as_deref(), &text)
}

/// Runs `rpr import urdf FILE`: the robot file (TOML) of a serial-chain URDF.
pub fn run_import(ctx: &mut Ctx<'_>, a: &ImportArgs) -> Result<()> {
    let text = std::fs::read_to_string(&a.file).map_err(|source| CliError::ReadFile {
        what: "URDF file",
        path: a.file.clone(),
        source,
    })?;
    let robot = rpr_dh::from_urdf_str(&text, &a.file.display().to_string())
        .map_err(|e| CliError::BadArgument(e.to_string()))?;
    for w in robot.warnings() {
        let _ = writeln!(ctx.err, "rpr: {w}");
    }
    let toml = robot.to_toml_string();
    write_text(ctx, a.out.as_deref(), &toml)
}
