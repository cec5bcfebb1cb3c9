//! The one loading step of the subcommands: an input file read within the limits of `CONTRACTS.md` section 1
//! (`tpp_geom::io::limits`) and registered as an input, so no output overwrites it ([`load_world_arg`],
//! [`read_input_text`]), and for `plan`, `paths` and `simulate` the check that the planner can start on the
//! world ([`planner_can_start`], which `validate` runs too), so that they refuse (exit 2) exactly the worlds
//! `validate` refuses, before any work begins.

use std::path::Path;

use tpp_geom::{ClearanceField, ObstacleSet, Space, World};

use super::CliError;

/// Loads and checks the world file `path` (`CONTRACTS.md` section 1). Any problem (a missing or
/// unreadable file, broken TOML, a rule of the contract broken) is bad input: exit code 2, with the
/// one-sentence message of [`tpp_geom::WorldError`], which names the file, the field and its line.
/// The file, and the occupancy maps and images it names, are registered as inputs
/// ([`super::output::register_input`]): no output may overwrite them.
pub fn load_world_arg(path: &Path) -> Result<World, CliError> {
    super::output::register_input(path);
    let world = tpp_geom::load_world(path).map_err(|e| CliError::bad_input(e.to_string()))?;
    for file in tpp_geom::io::input_files(path) {
        super::output::register_input(&file);
    }
    Ok(world)
}

/// [`load_world_arg`], then the check `validate` adds (every landmark free in the planner's clearance
/// field, [`planner_can_start`]): what `plan`, `paths` and `simulate` load, so that
/// they refuse (exit 2) exactly the worlds `validate` refuses, instead of failing later (exit 1).
pub fn load_plannable_world(path: &Path) -> Result<World, CliError> {
    load_plannable_world_and_space(path).map(|(world, _)| world)
}

/// Like [`load_plannable_world`], with the space of the known obstacles that the check built (no
/// clearance field), so that `plan` does not build it again.
///
/// # Errors
/// As [`load_plannable_world`].
pub fn load_plannable_world_and_space(path: &Path) -> Result<(World, Space), CliError> {
    let world = load_world_arg(path)?;
    let space = planner_can_start(&world, path)?;
    Ok((world, space))
}

/// Reads a JSON (or other text) input file of a command: a regular file within the size limit of
/// [`tpp_geom::io::limits::read_file`], UTF-8. The file is registered as an input. `what` names it in
/// messages ("paths file", "plan").
///
/// # Errors
/// Bad input (exit 2) in one sentence naming the file.
pub fn read_input_text(path: &Path, what: &str) -> Result<String, CliError> {
    super::output::register_input(path);
    let shown = path.display();
    let bytes = tpp_geom::io::limits::read_file(path).map_err(|e| {
        CliError::bad_input(format!(
            "{shown}: cannot read the {what}: {}",
            tpp_geom::io::lowercase_first(&e.to_string())
        ))
    })?;
    String::from_utf8(bytes).map_err(|_| CliError::bad_input(format!("{shown}: the {what} is not UTF-8 text")))
}

/// Refuses a landmark that is not free in the planner's view of the known map (bad input, exit 2).
/// `plan`, `paths` and `simulate` run the same check after loading, so they refuse what `validate`
/// refuses, with the same sentence. Gives the space of the known obstacles it built (no field).
///
/// The field differs from the exact clearance by at most `spacing / sqrt(2)`, so the field's value is
/// computed (from the exact clearance at the four grid nodes around the landmark, bit for bit what the
/// built field gives) only for a landmark that close to an obstacle or wall.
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
