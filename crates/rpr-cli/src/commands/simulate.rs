//! `rpr simulate SCENARIO`: forward-dynamics simulation of a scenario.

use crate::Ctx;
use crate::cli::SimulateArgs;
use crate::error::{CliError, Result};

/// Runs `rpr simulate`.
pub fn run(_ctx: &mut Ctx<'_>, _a: &SimulateArgs) -> Result<()> {
    Err(CliError::NotAvailable {
        command: "simulate",
        needs: "the rpr-dyn simulation and rpr-traj scenarios",
    })
}
