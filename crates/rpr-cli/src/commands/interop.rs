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

/// Runs `rpr import urdf FILE [--tip LINK]`: the robot file (TOML) of the URDF's chain from
/// the root link to the tip. A one-line summary (the chain, the form, what was locked or
/// dropped) and the load warnings go to stderr.
pub fn run_import(ctx: &mut Ctx<'_>, a: &ImportArgs) -> Result<()> {
    let text = rpr_dh::input::read_text(&a.file).map_err(|source| CliError::ReadFile {
        what: "URDF file",
        path: a.file.clone(),
        source,
    })?;
    let import = rpr_dh::import_urdf(&text, &a.file.display().to_string(), a.tip.as_deref())
        .map_err(|e| CliError::BadArgument(e.to_string()))?;
    let _ = writeln!(ctx.err, "rpr: {}", import_summary(&import));
    for w in import.robot.warnings() {
        let _ = writeln!(ctx.err, "rpr: {w}");
    }
    let toml = import.robot.to_toml_string();
    write_text(ctx, a.out.as_deref(), &toml)
}

/// One line on what an import took from the URDF.
pub fn import_summary(import: &rpr_dh::UrdfImport) -> String {
    let n = import.robot.dof();
    let mut s = format!(
        "imported the chain from link {:?} to link {:?}: {n} joint{}, as {}",
        import.root,
        import.tip,
        if n == 1 { "" } else { "s" },
        if import.dh { "DH rows" } else { "origin/axis joints (the chain is not a DH chain)" }
    );
    let list = |names: &[String]| {
        let shown: Vec<String> = names.iter().take(10).map(|n| format!("{n:?}")).collect();
        let more = names.len().saturating_sub(10);
        if more > 0 { format!("{} and {more} more", shown.join(", ")) } else { shown.join(", ") }
    };
    if !import.locked.is_empty() {
        s += &format!("; locked at 0 off the chain: {}", list(&import.locked));
    }
    if !import.dropped.is_empty() {
        s += &format!("; dropped (fixed to the root, they never move): {}", list(&import.dropped));
    }
    s
}

/// The examples that were doctests of items private to the crate.
#[cfg(test)]
mod examples {
    #[test]
    fn export_text() {
        use crate::{cli::ExportFormat, commands::interop::export_text};
        let urdf = export_text(&rpr_dh::Robot::report_arm(), ExportFormat::Urdf);
        assert!(urdf.contains("<robot"));
        assert!(export_text(&rpr_dh::Robot::report_arm(), ExportFormat::Mjcf).contains("<mujoco"));
    }

    #[test]
    fn import_summary() {
        let urdf = r#"<robot name="r"><link name="a"/><link name="b"/>
          <joint name="j" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint></robot>"#;
        let import = rpr_dh::import_urdf(urdf, "r.urdf", None).unwrap();
        assert_eq!(
            crate::commands::interop::import_summary(&import),
            "imported the chain from link \"a\" to link \"b\": 1 joint, as DH rows"
        );
    }
}
