//! The raw world file: every field as written, typed but not yet checked, each with its byte span.
//!
//! [`crate::io::reader`] fills these from the TOML tree (rejecting unknown keys, missing required keys and
//! wrong types); [`crate::io::check`] turns them into a checked [`crate::World`] (ranges, geometry, names).

use std::ops::Range;

use toml::Spanned;

/// A number as written: its value and its literal text (for messages such as "found 1e400").
#[derive(Clone, Debug)]
pub(crate) struct Num {
    pub value: f64,
    pub literal: String,
}

/// A whole number as written: integer literals, and floats with no fraction (`360.0`).
#[derive(Clone, Debug)]
pub(crate) struct Whole {
    /// The value, or `None` when the literal does not fit in an `i128`.
    pub value: Option<i128>,
    pub literal: String,
}

/// An `[x, y]` pair; the span covers the array.
#[derive(Clone, Debug)]
pub(crate) struct RawPoint {
    pub x: Spanned<Num>,
    pub y: Spanned<Num>,
}

/// The keys of the top level.
pub(crate) const TOP_KEYS: &[&str] = &[
    "name",
    "bounds",
    "robot",
    "cost",
    "planner",
    "obstacles",
    "occupancy",
    "landmarks",
    "mission",
];
/// The keys of `[bounds]`.
pub(crate) const BOUNDS_KEYS: &[&str] = &["min", "max"];
/// The keys of `[robot]`.
pub(crate) const ROBOT_KEYS: &[&str] = &[
    "radius",
    "speed",
    "sensor_range",
    "sensor_rays",
    "scan_rate",
    "sensor_cell",
    "sensor_noise",
    "braking",
    "kinematics",
    "max_turn_rate",
    "accel",
    "control_rate",
];
/// The keys of `[cost]`.
pub(crate) const COST_KEYS: &[&str] = &["w_a", "w_b", "resolution"];
/// The keys of `[planner]`.
pub(crate) const PLANNER_KEYS: &[&str] = &["seed", "eta_a", "eta_d"];
/// The keys of `[[occupancy]]`; `semantics` is our extension (see [`crate::io::ros::Semantics`]).
pub(crate) const OCCUPANCY_KEYS: &[&str] = &["map", "known", "semantics"];
/// The keys of `[[landmarks]]`.
pub(crate) const LANDMARK_KEYS: &[&str] = &["name", "at", "tasks"];
/// The keys of `[mission]`.
pub(crate) const MISSION_KEYS: &[&str] = &["start", "goal", "start_heading"];
/// The keys of a `shape = "rect"` obstacle.
pub(crate) const RECT_KEYS: &[&str] = &["shape", "known", "min", "max", "present", "route", "speed"];
/// The keys of a `shape = "circle"` obstacle.
pub(crate) const CIRCLE_KEYS: &[&str] = &["shape", "known", "center", "radius", "present", "route", "speed"];
/// The keys of a `shape = "polygon"` obstacle.
pub(crate) const POLYGON_KEYS: &[&str] = &["shape", "known", "points", "present", "route", "speed"];
/// The shape names of `[[obstacles]]`.
pub(crate) const SHAPES: &[&str] = &["rect", "circle", "polygon"];

/// The whole file.
#[derive(Clone, Debug)]
pub(crate) struct RawWorld {
    pub name: Option<Spanned<String>>,
    pub bounds: Option<Spanned<RawBounds>>,
    pub robot: RawRobot,
    pub cost: RawCost,
    /// The span of the `[cost]` header when the table is present.
    pub cost_span: Option<Range<usize>>,
    pub planner: RawPlanner,
    pub obstacles: Vec<Spanned<RawObstacle>>,
    pub occupancy: Vec<Spanned<RawOccupancy>>,
    /// The landmarks, and the span of the `landmarks` key when present.
    pub landmarks: Vec<Spanned<RawLandmark>>,
    pub landmarks_span: Option<Range<usize>>,
    pub mission: Spanned<RawMission>,
}

/// `[bounds]`.
#[derive(Clone, Debug)]
pub(crate) struct RawBounds {
    pub min: Spanned<RawPoint>,
    pub max: Spanned<RawPoint>,
}

/// `[robot]`; absent fields take the defaults.
#[derive(Clone, Debug, Default)]
pub(crate) struct RawRobot {
    pub radius: Option<Spanned<Num>>,
    pub speed: Option<Spanned<Num>>,
    pub sensor_range: Option<Spanned<Num>>,
    pub sensor_rays: Option<Spanned<Whole>>,
    pub sensor_cell: Option<Spanned<Num>>,
    pub sensor_noise: Option<Spanned<Num>>,
    pub scan_rate: Option<Spanned<Num>>,
    pub braking: Option<Spanned<Num>>,
    pub kinematics: Option<Spanned<String>>,
    pub max_turn_rate: Option<Spanned<Num>>,
    pub accel: Option<Spanned<Num>>,
    pub control_rate: Option<Spanned<Num>>,
}

/// `[cost]`; absent fields take the defaults.
#[derive(Clone, Debug, Default)]
pub(crate) struct RawCost {
    pub w_a: Option<Spanned<Num>>,
    pub w_b: Option<Spanned<Num>>,
    pub resolution: Option<Spanned<Num>>,
}

/// `[planner]`; absent fields take the defaults.
#[derive(Clone, Debug, Default)]
pub(crate) struct RawPlanner {
    pub seed: Option<Spanned<Whole>>,
    pub eta_a: Option<Spanned<Num>>,
    pub eta_d: Option<Spanned<Num>>,
}

/// One `[[obstacles]]` entry.
#[derive(Clone, Debug)]
pub(crate) struct RawObstacle {
    pub shape: RawShape,
    pub known: bool,
    /// The span of `known = true` when written, for "route on a known obstacle".
    pub known_span: Option<Range<usize>>,
    /// `present = [t0]` or `[t0, t1]`, as written.
    pub present: Option<Spanned<Vec<Spanned<Num>>>>,
    /// `route = [[x, y], ...]`.
    pub route: Option<Spanned<Vec<Spanned<RawPoint>>>>,
    /// `speed`, of a moving obstacle.
    pub speed: Option<Spanned<Num>>,
}

/// The geometry of an obstacle, by its `shape` key.
#[derive(Clone, Debug)]
pub(crate) enum RawShape {
    Rect {
        min: Spanned<RawPoint>,
        max: Spanned<RawPoint>,
    },
    Circle {
        center: Spanned<RawPoint>,
        radius: Spanned<Num>,
    },
    Polygon {
        points: Spanned<Vec<Spanned<RawPoint>>>,
    },
}

/// One `[[occupancy]]` entry.
#[derive(Clone, Debug)]
pub(crate) struct RawOccupancy {
    pub map: Spanned<String>,
    pub known: bool,
    pub semantics: Option<Spanned<String>>,
}

/// One `[[landmarks]]` entry.
#[derive(Clone, Debug)]
pub(crate) struct RawLandmark {
    pub name: Spanned<String>,
    pub at: Spanned<RawPoint>,
    pub tasks: Vec<Spanned<String>>,
}

/// `[mission]`.
#[derive(Clone, Debug)]
pub(crate) struct RawMission {
    pub start: Spanned<String>,
    pub goal: Option<Spanned<String>>,
    pub start_heading: Option<Spanned<Num>>,
}
