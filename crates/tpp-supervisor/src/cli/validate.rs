//! `da-tpp validate WORLD`: parse and check a world; print a one-line summary (exit 0), or the error on
//! stderr (exit 2).

use std::io::Write;
use std::path::PathBuf;

use clap::Args;

use super::common::load_world_arg;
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
    // Names come from the file: escape control characters so that the line stays one line.
    let line = super::common::escape_control(&tpp_geom::io::summary(&world));
    // `println!` would panic on a closed stdout (a broken pipe); report it as a failure instead.
    writeln!(std::io::stdout().lock(), "{line}")
        .map_err(|e| CliError::failure(format!("cannot write the summary to stdout: {e}")))?;
    Ok(EXIT_OK)
}
