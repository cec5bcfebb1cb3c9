//! `da-tpp validate WORLD`: parse and check a world; print a one-line summary (exit 0), or the error on
//! stderr (exit 2).
//!
//! Beyond the rules of `CONTRACTS.md` section 1 (checked by [`tpp_geom::load_world`]), `validate` refuses
//! what `plan` would refuse: a landmark where the planner cannot root a tree, because its clearance in the
//! planner's clearance field (spacing [`tpp_trrt::field_spacing`], error up to `spacing / sqrt(2)`) is not
//! positive, as in a world a few millimetres wide. Whatever `validate` accepts, `plan` can start on.

use std::io::Write;
use std::path::{Path, PathBuf};

use clap::Args;
use tpp_geom::{ClearanceField, ObstacleSet, Space, World};

use super::common::load_world_arg;
use super::{CliError, CliResult, EXIT_OK};

/// Arguments of `da-tpp validate`.
#[derive(Debug, Args)]
pub struct ValidateArgs {
    /// The world file (TOML, `CONTRACTS.md` section 1).
    pub world: PathBuf,
}

/// Refuses a landmark that is not free in the planner's view of the known map (bad input, exit 2).
/// `plan`, `paths` and `simulate` run the same check after loading, so they refuse what `validate`
/// refuses, with the same sentence. Gives the space of the known obstacles it built (no field).
///
/// The field differs from the exact clearance by at most `spacing / sqrt(2)`, so the field's value is
/// computed (from the exact clearance at the four grid nodes around the landmark, bit for bit what the
/// built field gives) only for a landmark that close to an obstacle or wall.
///
/// # Errors
/// Bad input (exit 2) naming `file`, the landmark and its clearance.
pub fn planner_can_start(world: &World, file: &Path) -> Result<Space, CliError> {
    let space = Space::from_world(world, ObstacleSet::Known);
    let spacing = tpp_trrt::field_spacing(&world.bounds);
    let error_bound = spacing / std::f64::consts::SQRT_2;
    for (i, l) in world.landmarks.iter().enumerate() {
        if space.clearance(l.at) > error_bound {
            continue;
        }
        let clearance = ClearanceField::clearance_unbuilt(&space, spacing, l.at);
        if clearance.is_nan() || clearance <= 0.0 {
            return Err(CliError::bad_input(format!(
                "{}: landmarks[{i}] (\"{}\") at [{}, {}] is not free for the planner: its clearance in the \
                 planner's clearance field (spacing {spacing} m) is {clearance}; move it further from \
                 obstacles and walls, or make the world larger",
                file.display(),
                l.name,
                l.at.x,
                l.at.y
            )));
        }
    }
    Ok(space)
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
