//! `rpr traj SCENARIO`: streamed trajectory samples with torques.

use crate::Ctx;
use crate::cli::TrajArgs;
use crate::error::{CliError, Result};

/// Runs `rpr traj`.
pub fn run(_ctx: &mut Ctx<'_>, _a: &TrajArgs) -> Result<()> {
    Err(CliError::NotAvailable { command: "traj", needs: "the rpr-traj scenario loader" })
}
