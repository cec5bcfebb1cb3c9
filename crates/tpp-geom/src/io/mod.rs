//! Loading, checking and writing world files (`CONTRACTS.md` section 1), and ROS map_server import.
//!
//! This module is the only part of `tpp-geom` that touches the file system (architecture invariant 4).
//! It reads no clock, no environment variable and prints nothing.
//!
//! - [`load_world`] / [`parse_world`]: TOML to a checked [`World`], or a [`WorldError`] that names the
//!   file, the field (with line and column) and what is allowed. Unknown keys are errors with the nearest
//!   valid name suggested.
//! - [`world_to_toml`]: a world back to TOML that parses to an equal world ([`as_written`]).
//! - [`summary`]: the one-line description `da-tpp validate` prints.
//! - [`ros`]: ROS map_server YAML + PGM/PNG maps, turned into rectangle obstacles.
//! - [`limits`]: the numeric limits of section 1 (file size, pixels, obstacle, vertex, landmark and task
//!   counts, `sensor_rays`, the smallest `cost.resolution`) and [`limits::read_file`], the one way files
//!   are read (regular files only, size-capped).
//!
//! Decisions the contract leaves open:
//! - Array indices in messages count from 0, in file order (`landmarks[0]` is the first landmark).
//! - `tasks` must be an array of strings; an empty (or blank) task name, or the same task twice at one
//!   landmark, is an error ("tasks on nothing"). Names of the world and of landmarks must not be blank.
//! - Whole-number fields (`robot.sensor_rays`, `planner.seed`) take TOML integers and floats without a
//!   fraction (`360.0`); `2.5` is a type error. Number fields take integers (`radius = 1`).
//! - Coordinates, `robot.radius`, `robot.speed`, `robot.sensor_range`, `cost.resolution` and circle radii
//!   must lie within 1e6 in magnitude; the weights `w_a`, `w_b` only need to be finite and >= 0.
//! - `[[occupancy]]` takes an optional `semantics = "ros1" | "nav2" | "nav2-2025"` (default `ros1`), see
//!   [`ros::Semantics`]. Where `[bounds]` is absent the bounds are the union of the maps' extents.
//! - A landmark must be free against every obstacle, known or unknown, and the walls.
//!
//! ```
//! use std::path::Path;
//! use tpp_geom::io::{parse_world, summary, world_to_toml};
//!
//! let text = r#"
//! [bounds]
//! min = [0, 0]
//! max = [50, 50]
//!
//! [[obstacles]]
//! shape = "circle"
//! center = [25, 25]
//! radius = 5
//!
//! [[landmarks]]
//! name = "base"
//! at = [5, 5]
//!
//! [[landmarks]]
//! name = "shelf"
//! at = [45, 45]
//! tasks = ["pick"]
//!
//! [mission]
//! start = "base"
//! goal = "base"
//! "#;
//! let world = parse_world(text, Path::new("demo.toml")).unwrap();
//! assert_eq!(world.name, "demo");
//! assert_eq!(world.robot.radius, 0.5); // the default
//! assert_eq!(parse_world(&world_to_toml(&world), Path::new("demo.toml")).unwrap(), world);
//! assert!(summary(&world).starts_with("demo: "));
//!
//! let bad = text.replace("radius = 5", "radiu = 5");
//! let err = parse_world(&bad, Path::new("demo.toml")).unwrap_err();
//! assert_eq!(
//!     err.to_string(),
//!     "demo.toml:9:1: unknown field \"radiu\" in obstacles[0]; did you mean \"radius\"?"
//! );
//! ```

mod check;
mod errors;
pub mod limits;
mod reader;
pub mod ros;
mod schema;
mod write;

use std::path::Path;

pub use check::MAX_MAGNITUDE;
pub use errors::{lowercase_first, Place, WorldError};
pub use write::{as_written, world_to_toml};

use crate::world::World;

/// Reads and checks the world file at `path`.
pub fn load_world(path: &Path) -> Result<World, WorldError> {
    let bytes = limits::read_file(path).map_err(|source| WorldError::Read {
        file: path.to_path_buf(),
        source,
    })?;
    let text = String::from_utf8(bytes).map_err(|e| {
        let lines_before = e.as_bytes()[..e.utf8_error().valid_up_to()]
            .iter()
            .filter(|&&b| b == b'\n')
            .count();
        WorldError::Syntax {
            at: Place::file(path),
            message: format!(
                "the file is not UTF-8 text (first bad byte on line {})",
                lines_before + 1
            ),
        }
    })?;
    parse_world(&text, path)
}

/// The files that loading the world file at `path` reads: the world file itself, then each
/// `[[occupancy]]` map YAML and its image, in file order. Best effort, for callers that must not write
/// over an input: what cannot be read or parsed is left out (loading reports it).
pub fn input_files(path: &Path) -> Vec<std::path::PathBuf> {
    let mut files = vec![path.to_path_buf()];
    let Some(table) = limits::read_file(path)
        .ok()
        .and_then(|b| String::from_utf8(b).ok())
        .and_then(|t| t.parse::<toml::Table>().ok())
    else {
        return files;
    };
    let dir = path.parent().unwrap_or(Path::new(""));
    let maps = table.get("occupancy").and_then(toml::Value::as_array);
    for entry in maps.into_iter().flatten() {
        let Some(map) = entry.get("map").and_then(toml::Value::as_str) else {
            continue;
        };
        let yaml = dir.join(map);
        if let Ok(meta) = ros::read_metadata(&yaml, ros::Semantics::Ros1) {
            files.push(yaml);
            files.push(meta.image);
        } else {
            files.push(yaml);
        }
    }
    files
}

/// Parses and checks world `text`. `origin` is the file it came from: messages name it, the default
/// world name is its stem, and `[[occupancy]]` map paths are relative to its directory.
pub fn parse_world(text: &str, origin: &Path) -> Result<World, WorldError> {
    let lines = errors::LineIndex::new(text, origin);
    let raw = reader::read(text, &lines)?;
    check::check(&raw, origin, &lines)
}

/// One line describing `world`, for `da-tpp validate`: name, bounds, obstacle counts (known and
/// unknown), landmark and task counts, start and goal.
pub fn summary(world: &World) -> String {
    let known = world.known_obstacles().count();
    let unknown = world.obstacles.len() - known;
    let plural = |n: usize, word: &str| format!("{n} {word}{}", if n == 1 { "" } else { "s" });
    let name_of = |id: crate::ids::LandmarkId| world.landmarks.get(id.index()).map_or("?", |l| l.name.as_str());
    let goal = match world.mission.goal {
        Some(g) => format!("goal \"{}\"", name_of(g)),
        None => "no goal".to_string(),
    };
    format!(
        "{}: bounds {} ({} x {} m), {} ({known} known, {unknown} unknown), {}, {}, start \"{}\", {goal}",
        world.name,
        errors::fmt_bounds(&world.bounds),
        errors::fmt_num(world.bounds.width()),
        errors::fmt_num(world.bounds.height()),
        plural(world.obstacles.len(), "obstacle"),
        plural(world.landmarks.len(), "landmark"),
        plural(world.task_count(), "task"),
        name_of(world.mission.start),
    )
}
