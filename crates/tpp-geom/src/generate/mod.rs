//! World generators for the benchmark of section V of the paper: cluttered and structured worlds of any
//! size, seeded and deterministic.
//!
//! - [`WorldKind::Cluttered`]: random boxes, discs and convex polygons; the count grows with the area
//!   (see `cluttered.rs`).
//! - [`WorldKind::Structured`] with [`Layout::Rooms`]: buildings of rooms with doorways between corridors;
//!   with [`Layout::Blocks`]: a grid of blocks (warehouse shelves, town blocks) between aisles or streets.
//! - [`WorldKind::Posts`]: corridors of thin posts (discs of 0.075 m) with passages of 1.5 to 2.5 robot
//!   diameters, every post unknown and a robot with a fine laser by default (see `posts.rs`).
//!
//! Every generated world holds `landmarks` landmarks: the first, `"base"`, is the mission's start and goal;
//! the others, `"l1"`, `"l2"`, ..., carry one task each. Every landmark has clearance at least
//! `landmark_clearance` against every obstacle (known or unknown) and the walls, keeps the landmark spacing
//! from the others, and is reachable from the base through the free space of *all* obstacles: the generator
//! proves it on a conservative grid ([`FreeGrid`], 0.25 m cells, 0.1 m in posts worlds, obstacles inflated
//! by the robot radius plus half a cell), so the world stays solvable once the robot has found the unknown obstacles. When an attempt
//! cannot place every landmark, the next attempt draws a new world from the next stream of the seeded
//! generator; after `max_attempts` the error says why.
//!
//! What the seed controls: everything. `generate` seeds `ChaCha8Rng::seed_from_u64(seed)` and uses stream
//! `k` for attempt `k`, so the same configuration gives the same world, byte for byte, on every run. Across
//! platforms only the polygons' `sin`/`cos` could differ (by an ulp, before coordinates are rounded to
//! centimetres), so worlds agree there too unless a value falls exactly on a rounding boundary.
//!
//! ```
//! use tpp_geom::generate::{generate, GeneratorConfig, Layout, WorldKind};
//!
//! let mut config = GeneratorConfig::for_size(WorldKind::Cluttered, 40.0);
//! config.landmarks = 5;
//! config.seed = 7;
//! let world = generate(&config).expect("a 40 m cluttered world with 5 landmarks is easy");
//! assert_eq!(world.landmarks.len(), 5);
//! assert_eq!(world.landmarks[0].name, "base");
//! assert_eq!(world.landmarks[1].tasks, vec!["inspect".to_string()]);
//! assert_eq!(generate(&config).unwrap(), world, "same seed, same world");
//!
//! let rooms = GeneratorConfig::for_size(WorldKind::Structured(Layout::Rooms), 40.0);
//! assert!(generate(&rooms).unwrap().obstacles.len() > 4);
//! ```

mod blocks;
mod cluttered;
pub mod defaults;
mod dynamic;
mod grid;
mod landmarks;
mod posts;
mod rooms;
mod validate;

use rand::seq::index;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

pub use grid::{Cell, FreeGrid};
pub use posts::PostParams;

use crate::ids::LandmarkId;
use crate::math::{point, Point, Real};
use crate::shape::Shape;
use crate::space::Space;
use crate::world::{Bounds, CostParams, Landmark, Mission, Obstacle, ObstacleSource, PlannerParams, Robot, World};

/// The structured layouts.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Layout {
    /// Rooms with doorways, in buildings between corridors.
    Rooms,
    /// A grid of solid blocks between aisles or streets (a warehouse, a town).
    Blocks,
}

impl Layout {
    /// Both layouts.
    pub const ALL: [Layout; 2] = [Layout::Rooms, Layout::Blocks];

    /// Lower-case name: `rooms` or `blocks`.
    pub fn name(self) -> &'static str {
        match self {
            Layout::Rooms => "rooms",
            Layout::Blocks => "blocks",
        }
    }
}

/// The paper's kinds of world.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum WorldKind {
    /// Random boxes, discs and convex polygons.
    Cluttered,
    /// Walls and blocks in the given layout.
    Structured(Layout),
    /// Rows of thin posts with corridors between them (issue 22's worlds with no prior map).
    Posts,
}

impl WorldKind {
    /// Lower-case name: `cluttered`, `structured-rooms`, `structured-blocks` or `posts`.
    pub fn name(self) -> String {
        match self {
            WorldKind::Cluttered => "cluttered".to_string(),
            WorldKind::Structured(layout) => format!("structured-{}", layout.name()),
            WorldKind::Posts => "posts".to_string(),
        }
    }
}

/// Dimensions of the structured layouts, in metres. [`StructureParams::for_size`] scales them with the world.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StructureParams {
    /// Wall thickness (rooms).
    pub wall_thickness: Real,
    /// Doorway width (rooms); more than `2 * robot.radius + 0.25` so the robot fits through.
    pub door_width: Real,
    /// Corridor width between buildings (rooms); more than `2 * robot.radius + 0.25`.
    pub corridor_width: Real,
    /// Target side of a building between corridors (rooms).
    pub building_size: Real,
    /// Smallest and largest room side (rooms): rooms are split until no side exceeds the largest.
    pub room_size: [Real; 2],
    /// Range of block sides (blocks).
    pub block_size: [Real; 2],
    /// Range of street widths (blocks); the smallest more than `2 * robot.radius + 0.25`.
    pub street_width: [Real; 2],
}

impl StructureParams {
    /// The defaults of [`defaults`] for a world of side `size`, scaled by [`defaults::structure_scale`] and
    /// rounded to decimetres. Walls and doorways do not scale.
    pub fn for_size(size: Real) -> Self {
        let k = defaults::structure_scale(size);
        let scaled = |v: Real| snap_decimetre(v * k);
        Self {
            wall_thickness: defaults::WALL_THICKNESS,
            door_width: defaults::DOOR_WIDTH,
            corridor_width: scaled(defaults::CORRIDOR_WIDTH),
            building_size: scaled(defaults::BUILDING_SIZE),
            room_size: defaults::ROOM_SIZE.map(scaled),
            block_size: defaults::BLOCK_SIZE.map(scaled),
            street_width: defaults::STREET_WIDTH.map(scaled),
        }
    }
}

/// Everything a generated world depends on. Build it with [`GeneratorConfig::for_size`] and change fields.
#[derive(Clone, Debug, PartialEq)]
pub struct GeneratorConfig {
    /// Cluttered or structured (and the layout).
    pub kind: WorldKind,
    /// Side of the square bounds `[0, size] x [0, size]`, in metres, within [5, 1000].
    pub size: Real,
    /// Number of landmarks, the base included, within [1, 10000]. Default 8.
    pub landmarks: usize,
    /// Seed of every random choice. Default 1.
    pub seed: u64,
    /// Fraction of the area covered by obstacles, in [0, 0.9): all obstacles of a cluttered world
    /// (default 0.12), the small clutter of a structured one (default 0.01). Overlaps count twice. Unused by
    /// posts worlds (default 0), whose passages set the count.
    pub obstacle_density: Real,
    /// Smallest and largest side or diameter of the random obstacles (cluttered: default [1.5, 6]) or of the
    /// clutter (structured: default [0.6, 2]), in metres; at least 0.1 and at most `size / 2`. Unused by
    /// posts worlds (see `posts`).
    pub obstacle_size: [Real; 2],
    /// Fraction of the obstacles marked `known = false` (found only by the sensor), in [0, 1]. Default 0;
    /// 1 for posts worlds (no prior map).
    pub unknown_fraction: Real,
    /// The robot written into the world (its radius also sets the reachability check). Default
    /// [`Robot::default`]; for posts worlds [`defaults::posts_robot`] (2 m/s, a 720-beam laser at 10 Hz,
    /// 0.05 m cells).
    pub robot: Robot,
    /// Smallest clearance `delta` at a landmark, in metres (>= 0). Default 1; 0.25 for posts worlds (the
    /// corridors leave no more).
    pub landmark_clearance: Real,
    /// Smallest distance between two landmarks, in metres; `None` for the default
    /// `max(2, 0.4 * size / sqrt(landmarks))`.
    pub landmark_spacing: Option<Real>,
    /// The task of every landmark but the base. Default `"inspect"`.
    pub task: String,
    /// Worlds tried before giving up (>= 1). Default 20.
    pub max_attempts: u32,
    /// Dimensions of the structured layouts.
    pub structure: StructureParams,
    /// Dimensions of posts worlds.
    pub posts: PostParams,
    /// The world's name; `None` for `KIND-SIZE-seedSEED`, for example `cluttered-100-seed1`.
    pub name: Option<String>,
    /// Moving obstacles (people and forklifts on routes; see `dynamic.rs`), at most 10,000. Default 0.
    pub movers: usize,
    /// Transient obstacles (pallets and doors with `present` intervals), at most 10,000. Default 0.
    pub transients: usize,
}

impl GeneratorConfig {
    /// The defaults for a world of `kind` and side `size` metres (see each field).
    pub fn for_size(kind: WorldKind, size: Real) -> Self {
        let (obstacle_density, obstacle_size) = match kind {
            WorldKind::Cluttered => (defaults::CLUTTERED_DENSITY, defaults::CLUTTERED_SIZE),
            WorldKind::Structured(_) => (defaults::STRUCTURED_DENSITY, defaults::STRUCTURED_CLUTTER_SIZE),
            WorldKind::Posts => (0.0, [2.0 * defaults::POST_RADIUS; 2]),
        };
        let posts = kind == WorldKind::Posts;
        Self {
            kind,
            size,
            landmarks: defaults::LANDMARKS,
            seed: 1,
            obstacle_density,
            obstacle_size,
            unknown_fraction: if posts { 1.0 } else { 0.0 },
            robot: if posts {
                defaults::posts_robot()
            } else {
                Robot::default()
            },
            landmark_clearance: if posts {
                defaults::POSTS_LANDMARK_CLEARANCE
            } else {
                defaults::LANDMARK_CLEARANCE
            },
            landmark_spacing: None,
            task: defaults::TASK.to_string(),
            max_attempts: defaults::MAX_ATTEMPTS,
            structure: StructureParams::for_size(size),
            posts: PostParams::default(),
            name: None,
            movers: 0,
            transients: 0,
        }
    }

    /// The landmark spacing in use: `landmark_spacing`, or its default.
    pub fn effective_landmark_spacing(&self) -> Real {
        self.landmark_spacing.unwrap_or_else(|| {
            (defaults::LANDMARK_SPACING_FACTOR * self.size / (self.landmarks.max(1) as Real).sqrt())
                .max(defaults::LANDMARK_SPACING_MIN)
        })
    }

    /// The world's name in use: `name`, or `KIND-SIZE-seedSEED`.
    pub fn effective_name(&self) -> String {
        self.name
            .clone()
            .unwrap_or_else(|| format!("{}-{}-seed{}", self.kind.name(), self.size, self.seed))
    }
}

/// Why one attempt at a world failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Shortfall {
    /// The obstacles leave no cell free for the robot.
    #[error("the obstacles leave no free space for the robot")]
    NoFreeSpace,
    /// Not every landmark found a free, spaced, reachable place.
    #[error(
        "only {placed} of {wanted} landmarks found a place reachable from the base with clearance {} m and spacing {} m",
        short(*.clearance),
        short(*.spacing)
    )]
    Landmarks {
        /// Landmarks placed.
        placed: usize,
        /// Landmarks asked for.
        wanted: usize,
        /// The clearance asked for, in metres.
        clearance: Real,
        /// The spacing in use, in metres.
        spacing: Real,
    },
}

impl Shortfall {
    /// Landmarks placed (0 when there was no free space).
    fn placed(&self) -> usize {
        match self {
            Shortfall::NoFreeSpace => 0,
            Shortfall::Landmarks { placed, .. } => *placed,
        }
    }
}

/// Why no world was generated.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GenerateError {
    /// A configuration value is out of range.
    #[error("generator setting `{field}` is {value}: allowed {allowed}")]
    InvalidConfig {
        /// The field of [`GeneratorConfig`] (dotted for nested ones, like `structure.door_width`).
        field: &'static str,
        /// The value given.
        value: String,
        /// What is allowed.
        allowed: String,
    },
    /// So many landmarks cannot keep the spacing inside the bounds, whatever the obstacles.
    #[error("{landmarks} landmarks spaced {} m apart cannot fit in a {size} x {size} m world", short(*.spacing))]
    TooManyLandmarks {
        /// Landmarks asked for.
        landmarks: usize,
        /// The spacing in use, in metres.
        spacing: Real,
        /// The world side, in metres.
        size: Real,
    },
    /// The density and obstacle sizes would need more obstacles than the generator makes.
    #[error("density {density} with obstacles of {min_size} m and more needs about {estimate} obstacles, more than the limit of {limit}")]
    TooManyObstacles {
        /// The density asked for.
        density: Real,
        /// The smallest obstacle extent, in metres.
        min_size: Real,
        /// The estimated count.
        estimate: usize,
        /// The limit, [`defaults::OBSTACLES_MAX`].
        limit: usize,
    },
    /// Every attempt failed; `reason` is the best of them (most landmarks placed).
    #[error("no valid world after {attempts} attempts: {reason}")]
    NoValidWorld {
        /// Attempts made.
        attempts: u32,
        /// Why the best attempt failed.
        reason: Shortfall,
    },
}

/// Generates the world `config` describes; see the module docs.
///
/// Complexity: about `(size / 0.25)^2` grid cells per attempt plus the inflated area of the obstacles; a
/// 300 m world takes a fraction of a second in release builds.
///
/// # Errors
/// [`GenerateError::InvalidConfig`], [`GenerateError::TooManyLandmarks`] and
/// [`GenerateError::TooManyObstacles`] before any work; [`GenerateError::NoValidWorld`] when
/// `max_attempts` attempts all failed.
pub fn generate(config: &GeneratorConfig) -> Result<World, GenerateError> {
    validate::validate(config)?;
    let mut best = Shortfall::NoFreeSpace;
    for attempt in 0..config.max_attempts {
        let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
        rng.set_stream(u64::from(attempt));
        match attempt_world(config, &mut rng) {
            Ok(world) => return Ok(world),
            Err(why) => {
                if attempt == 0 || why.placed() > best.placed() {
                    best = why;
                }
            }
        }
    }
    Err(GenerateError::NoValidWorld {
        attempts: config.max_attempts,
        reason: best,
    })
}

/// One attempt: obstacles, unknown marks, the reachability grid, landmarks.
fn attempt_world(config: &GeneratorConfig, rng: &mut ChaCha8Rng) -> Result<World, Shortfall> {
    let bounds = Bounds::new(point(0.0, 0.0), point(config.size, config.size));
    let shapes = match config.kind {
        WorldKind::Cluttered => cluttered::obstacles(config, bounds, rng),
        WorldKind::Structured(Layout::Rooms) => rooms::obstacles(config, bounds, rng),
        WorldKind::Structured(Layout::Blocks) => blocks::obstacles(config, bounds, rng),
        WorldKind::Posts => posts::obstacles(config, bounds, rng),
    };
    let unknown_count = ((config.unknown_fraction * shapes.len() as Real).round() as usize).min(shapes.len());
    let mut known = vec![true; shapes.len()];
    for i in index::sample(rng, shapes.len(), unknown_count) {
        known[i] = false;
    }
    let cell = match config.kind {
        WorldKind::Posts => defaults::POSTS_REACH_CELL,
        _ => defaults::REACH_CELL,
    };
    let grid = FreeGrid::new(bounds, &shapes, config.robot.radius, cell);
    let mut space = Space::new(bounds, config.robot.radius, CostParams::default());
    for shape in &shapes {
        space.add_obstacle(shape);
    }
    let points = landmarks::place(config, &grid, &space, rng)?;
    let dynamic = dynamic::obstacles(config, bounds, &shapes, &points);
    let mut obstacles: Vec<Obstacle> = shapes
        .into_iter()
        .zip(known)
        .map(|(shape, known)| Obstacle::fixed(shape, known, ObstacleSource::Generated))
        .collect();
    obstacles.extend(dynamic);
    let landmarks = points
        .into_iter()
        .enumerate()
        .map(|(i, at)| match i {
            0 => Landmark {
                name: "base".to_string(),
                at,
                tasks: Vec::new(),
            },
            _ => Landmark {
                name: format!("l{i}"),
                at,
                tasks: vec![config.task.clone()],
            },
        })
        .collect();
    let base = LandmarkId::from_index(0);
    Ok(World {
        name: config.effective_name(),
        bounds,
        robot: config.robot,
        cost: CostParams::default(),
        planner: PlannerParams::default(),
        obstacles,
        landmarks,
        mission: Mission {
            start: base,
            goal: Some(base),
            start_heading: None,
        },
    })
}

/// A length for messages: rounded to centimetres, shortest form.
pub(crate) fn short(v: Real) -> Real {
    snap(v)
}

/// Rounds to centimetres (the nearest `f64` to the decimal, so files print it short).
pub(crate) fn snap(v: Real) -> Real {
    (v * defaults::SNAP_PER_METRE).round() / defaults::SNAP_PER_METRE
}

/// Rounds to decimetres.
pub(crate) fn snap_decimetre(v: Real) -> Real {
    (v * 10.0).round() / 10.0
}

/// Rounds both coordinates to centimetres.
pub(crate) fn snap_point(p: Point) -> Point {
    point(snap(p.x), snap(p.y))
}

/// Rounds every coordinate of a shape to centimetres.
pub(crate) fn snap_shape(shape: &Shape) -> Shape {
    match shape {
        Shape::Rect { min, max } => Shape::Rect {
            min: snap_point(*min),
            max: snap_point(*max),
        },
        Shape::Circle { center, radius } => Shape::Circle {
            center: snap_point(*center),
            radius: snap(*radius),
        },
        Shape::Polygon { points } => Shape::Polygon {
            points: points.iter().map(|p| snap_point(*p)).collect(),
        },
    }
}
