//! The base world, the contract's example world and the checks every case uses.

pub use std::path::{Path, PathBuf};

pub use tpp_geom::io::{load_world, parse_world, WorldError};
pub use tpp_geom::{point, ObstacleSource, Shape};

/// A valid world; the cases below break one thing in it.
pub const BASE: &str = r#"name = "test"

[bounds]
min = [0.0, 0.0]
max = [50.0, 50.0]

[robot]
radius = 0.5
speed = 1.0

[cost]
w_a = 1.0
w_b = 1.0
resolution = 0.5

[planner]
seed = 7
eta_a = 0.03

[[obstacles]]
shape = "rect"
min = [10.0, 10.0]
max = [20.0, 20.0]

[[obstacles]]
shape = "circle"
center = [35.0, 35.0]
radius = 3.0

[[obstacles]]
shape = "polygon"
points = [[30.0, 5.0], [40.0, 5.0], [35.0, 12.0]]
known = false

[[landmarks]]
name = "base"
at = [5.0, 5.0]

[[landmarks]]
name = "shelf-a"
at = [45.0, 45.0]
tasks = ["pick"]

[mission]
start = "base"
goal = "base"
"#;

/// The world file of `CONTRACTS.md` section 1, verbatim.
pub const CONTRACT_EXAMPLE: &str = r#"name = "warehouse"                    # optional; defaults to the file stem

[bounds]                              # required unless an occupancy map gives the extent
min = [0.0, 0.0]
max = [100.0, 100.0]

[robot]                               # optional section; these are the defaults
radius = 0.5                          # disc robot
speed = 1.0                           # m/s, used by the simulator
sensor_range = 30.0                   # laser range, m
sensor_rays = 360                     # beams per scan

[cost]                                # eq. (1) of the paper; optional section, these are the defaults
w_a = 1.0                             # weight of the integral cost c
w_b = 1.0                             # weight of length
resolution = 0.5                      # sampling step for eq. (1), see below

[planner]                             # optional; command-line flags override
seed = 1
eta_a = 0.03                          # anytime improvement threshold, eq. (2)
eta_d = 0.05                          # dynamic re-planning threshold, eq. (3)

[[obstacles]]                         # any number; shape is rect, circle or polygon
shape = "rect"                        # axis-aligned box
min = [10.0, 10.0]
max = [20.0, 15.0]

[[obstacles]]
shape = "circle"
center = [40.0, 40.0]
radius = 3.0

[[obstacles]]
shape = "polygon"                     # simple polygon, convex or concave (not self-intersecting), >= 3 points, either winding
points = [[50.0, 50.0], [60.0, 50.0], [55.0, 60.0]]
known = false                         # default true; false = not on the robot's map, found by its sensor while executing

[[occupancy]]                         # optional, any number: a ROS map_server map (YAML + PGM/PNG image)
map = "maps/office.yaml"              # path relative to the world file
known = true                          # default true

[[landmarks]]                         # at least one
name = "base"
at = [5.0, 5.0]

[[landmarks]]
name = "shelf-a"
at = [80.0, 20.0]
tasks = ["pick"]                      # optional; each name is one action to perform at this landmark

[mission]
start = "base"                        # required: the landmark where the robot starts
goal = "base"                         # optional: where it must end; absent = it may end anywhere
"#;

pub fn parse(text: &str) -> Result<tpp_geom::World, WorldError> {
    parse_world(text, Path::new("world.toml"))
}

/// `BASE` with `from` replaced by `to` (which must occur exactly once).
pub fn with(from: &str, to: &str) -> String {
    assert_eq!(BASE.matches(from).count(), 1, "{from:?} must occur once in BASE");
    BASE.replacen(from, to, 1)
}

/// The 1-based line of the first occurrence of `needle` in `text`.
pub fn line_of(text: &str, needle: &str) -> u32 {
    let at = text
        .find(needle)
        .unwrap_or_else(|| panic!("{needle:?} not in the text"));
    (text[..at].matches('\n').count() + 1) as u32
}

/// Parses `text`, expects an error, and checks the rules every message follows: it starts with the file
/// (and `:LINE:` when `line` is given), is one line, starts lowercase after the place, has no final
/// period, and contains every one of `parts`.
pub fn expect_err(text: &str, line: Option<u32>, parts: &[&str]) -> WorldError {
    let e = parse(text).expect_err("the world must be rejected");
    check_message(&e, "world.toml", line, parts);
    e
}

pub fn check_message(e: &WorldError, file: &str, line: Option<u32>, parts: &[&str]) {
    let m = e.to_string();
    let place = match line {
        Some(l) => {
            assert_eq!(e.place().line(), Some(l), "line of {m:?}");
            format!("{file}:{l}:")
        }
        None => format!("{file}:"),
    };
    let at = m.find(&place).unwrap_or_else(|| panic!("{m:?} must name {place:?}"));
    assert!(
        m[..at].is_empty() || m[..at].ends_with('/'),
        "{m:?} must start with the file"
    );
    let rest = m[at + place.len()..].trim_start_matches(|c: char| c.is_ascii_digit() || c == ':');
    let rest = rest
        .strip_prefix(' ')
        .unwrap_or_else(|| panic!("{m:?}: a space after the place"));
    assert!(
        rest.chars().next().is_some_and(|c| !c.is_uppercase()),
        "{m:?} must start lowercase"
    );
    assert!(!m.contains('\n'), "{m:?} must be one line");
    assert!(!m.ends_with('.'), "{m:?} must not end in a period");
    for p in parts {
        assert!(m.contains(p), "{m:?} must contain {p:?}");
    }
}
