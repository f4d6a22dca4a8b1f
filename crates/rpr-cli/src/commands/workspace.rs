//! `rpr workspace`: the reachable workspace as numbers and an SVG.

use crate::Ctx;
use crate::cli::WorkspaceArgs;
use crate::error::{CliError, Result};

/// Runs `rpr workspace`.
pub fn run(_ctx: &mut Ctx<'_>, _a: &WorkspaceArgs) -> Result<()> {
    Err(CliError::NotAvailable { command: "workspace", needs: "the rpr-kin workspace" })
}
