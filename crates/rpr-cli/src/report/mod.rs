//! `rpr report`: the ME-452 case study, figures, animations, index.html and summary.md.

use crate::Ctx;
use crate::cli::ReportArgs;
use crate::error::{CliError, Result};

/// Runs `rpr report`.
pub fn run(_ctx: &mut Ctx<'_>, _a: &ReportArgs) -> Result<()> {
    Err(CliError::NotAvailable { command: "report", needs: "rpr-kin, rpr-dyn and rpr-traj" })
}
