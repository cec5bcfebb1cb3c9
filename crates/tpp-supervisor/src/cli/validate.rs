//! `da-tpp validate WORLD`: parse and check a world; print a one-line summary (exit 0), or the error on
//! stderr (exit 2).
//!
//! Beyond the rules of `CONTRACTS.md` section 1 (checked by [`tpp_geom::load_world`]), `validate` refuses
//! what `plan` would refuse: a landmark where the planner cannot root a tree, because its clearance in the
//! planner's clearance field (spacing [`tpp_trrt::field_spacing`], error up to `spacing / sqrt(2)`) is not
//! positive, as in a world a few millimetres wide. Whatever `validate` accepts, `plan` can start on.

use std::io::Write;
use std::path::PathBuf;

use clap::Args;

use super::load::{load_world_arg, planner_can_start};
use super::{CliError, CliResult, EXIT_OK};

/// Arguments of `da-tpp validate`.
#[derive(Debug, Args)]
pub struct ValidateArgs {
    /// The world file (TOML, `CONTRACTS.md` section 1).
    pub world: PathBuf,
}

/// Runs `da-tpp validate`: the summary goes to stdout only once the whole world has been checked.
pub fn run(args: &ValidateArgs) -> CliResult {
    let world = load_world_arg(&args.world)?;
    let space = planner_can_start(&world, &args.world)?;
    // A map of a million obstacles takes a second to free; the process ends now anyway.
    std::mem::forget(space);
    // Names come from the file: escape control characters so that the line stays one line.
    let line = super::common::escape_control(&tpp_geom::io::summary(&world));
    // `println!` would panic on a closed stdout (a broken pipe); report it as a failure instead.
    writeln!(std::io::stdout().lock(), "{line}")
        .map_err(|e| CliError::failure(format!("cannot write the summary to stdout: {e}")))?;
    Ok(EXIT_OK)
}
