//! Helpers shared by the subcommands.

use std::path::Path;

use tpp_geom::World;

use super::CliError;

/// Loads and checks the world file `path` (`CONTRACTS.md` section 1). Any problem (a missing or
/// unreadable file, broken TOML, a rule of the contract broken) is bad input: exit code 2, with the
/// one-sentence message of [`tpp_geom::WorldError`], which names the file, the field and its line.
pub fn load_world_arg(path: &Path) -> Result<World, CliError> {
    tpp_geom::load_world(path).map_err(|e| CliError::bad_input(e.to_string()))
}
