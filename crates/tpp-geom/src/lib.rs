//! # tpp-geom
//!
//! The geometric ground of DA-TPP (Wong, Yang, Yan and Gu, "Dynamic, Anytime Task and Path Planning for
//! Mobile Robots"): the world model, its loading from TOML and ROS map_server maps, exact clearance
//! `delta(q)`, the cost map `c(q) = 1/delta^2`, continuous validity of segments for a disc robot, and the
//! path cost of eq. (1) made additive, exactly as the project's `CONTRACTS.md` section 1 fixes it.
//!
//! Use it alone when you need any of these for a 2-D disc robot; the planners of `tpp-trrt` and
//! `tpp-dynamic` see geometry only through its [`CostSpace`] trait.
//!
//! - [`World`]: checked world data (bounds, robot, cost weights, obstacles, landmarks, mission).
//! - [`Space`]: the obstacles in one R-tree (parry2d shapes) with exact queries, obstacles added and
//!   removed at run time; [`ClearanceField`] a fast interpolated clearance with a proven error bound.
//! - [`TrueWorld`]: where everything truly is at time `t` (transient and moving obstacles), with ray casts.
//! - [`laser`] and [`sensed`]: the simulated laser and the robot's sparse map of sensed cells.
//! - [`cost`]: eq. (1) for segments and paths.
//! - [`io`]: world files in and out ([`load_world`], [`parse_world`], [`world_to_toml`]) with errors that name
//!   the file, the field and its line ([`WorldError`]), and ROS map_server import ([`io::ros`]).
//! - [`order`]: Hilbert-curve orders of points, for numbering vertices so that neighbours share memory.
//!
//! ```
//! use tpp_geom::{point, Bounds, CostParams, CostSpace, Shape, Space};
//!
//! let bounds = Bounds::new(point(0.0, 0.0), point(20.0, 10.0));
//! let mut space = Space::new(bounds, 0.5, CostParams::default());
//! space.add_obstacle(&Shape::Rect { min: point(8.0, 0.0), max: point(12.0, 6.0) });
//!
//! // The robot centre at (10, 8) is 2 m from the box and 2 m from the top wall: clearance 2 - 0.5.
//! assert_eq!(space.clearance(point(10.0, 8.0)), 1.5);
//! // A segment straight through the box is invalid; one above it is valid.
//! assert!(!space.segment_valid(point(2.0, 3.0), point(18.0, 3.0)));
//! assert!(space.segment_valid(point(2.0, 8.0), point(18.0, 8.0)));
//! // Eq. (1) cost of the valid segment (exact clearance, midpoint samples every 0.5 m).
//! let cost = space.segment_cost(point(2.0, 8.0), point(18.0, 8.0));
//! assert!(cost > 16.0 && cost.is_finite());
//! ```
//!
//! References: C. Wong et al., "Dynamic, Anytime Task and Path Planning for Mobile Robots" (eq. 1);
//! ROS `map_server` for the occupancy-map semantics.
//!
//! Runnable example: `examples/ros_map_queries.rs`, clearance and eq. (1) queries on the ROS-map office fixture
//! (`cargo run -p tpp-geom --example ros_map_queries`).

pub mod cost;
mod ear_clip;
pub mod field;
pub mod generate;
pub mod ids;
pub mod io;
pub mod laser;
pub mod math;
pub mod order;
pub mod seal;
pub mod sensed;
pub mod shape;
mod simplicity;
pub mod space;
pub mod timed;
pub mod world;

pub use field::ClearanceField;
pub use ids::{LandmarkId, ObstacleId};
pub use io::{load_world, parse_world, world_to_toml, WorldError};
pub use laser::Laser;
pub use math::{point, Point, Real, Vector};
pub use seal::sealed_targets;
pub use sensed::{CellRect, MapChange, SensedMap, SensedObstacles};
pub use shape::{PlacedShape, Shape};
pub use space::{CostSpace, FastSpace, ObstacleSet, PathScore, Space};
pub use timed::TrueWorld;
pub use world::{
    Bounds, CostParams, Kinematics, Landmark, Mission, Obstacle, ObstacleSource, PlannerParams, Presence, Robot, Route,
    World,
};
