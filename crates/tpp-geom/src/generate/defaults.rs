//! Named defaults of the world generators, in one place.
//!
//! Lengths are metres. Structural dimensions of the structured layouts scale with the world size through
//! [`structure_scale`], so a 300 m world has larger rooms and blocks rather than thousands of tiny ones.

use crate::math::Real;
use crate::world::Robot;

/// Number of landmarks, the base included.
pub const LANDMARKS: usize = 8;
/// The task of every landmark but the base.
pub const TASK: &str = "inspect";
/// Minimum clearance `delta` (distance to the nearest obstacle or wall minus the robot radius) at a landmark.
pub const LANDMARK_CLEARANCE: Real = 1.0;
/// The default landmark spacing is this fraction of `size / sqrt(landmarks)`.
pub const LANDMARK_SPACING_FACTOR: Real = 0.4;
/// The default landmark spacing never drops below this.
pub const LANDMARK_SPACING_MIN: Real = 2.0;
/// Worlds tried (each with its own derived stream of random numbers) before giving up.
pub const MAX_ATTEMPTS: u32 = 20;
/// Random candidate cells tried per landmark before an attempt gives up.
pub const LANDMARK_TRIES: usize = 4000;

/// Cell size of the reachability grid.
pub const REACH_CELL: Real = 0.25;
/// Coordinates of generated shapes are rounded to multiples of `1 / SNAP_PER_METRE` metres (centimetres), so
/// world files stay readable.
pub const SNAP_PER_METRE: Real = 100.0;

/// Smallest world side accepted.
pub const SIZE_MIN: Real = 5.0;
/// Largest world side accepted (the reachability grid then holds 16 million cells).
pub const SIZE_MAX: Real = 1000.0;
/// Most landmarks accepted.
pub const LANDMARKS_MAX: usize = 10_000;
/// Most obstacles one world may hold; a configuration expected to exceed it is rejected.
pub const OBSTACLES_MAX: usize = 200_000;
/// Densities (covered fraction of the area) at or above this are rejected outright.
pub const DENSITY_LIMIT: Real = 0.9;

/// Covered fraction of a cluttered world.
pub const CLUTTERED_DENSITY: Real = 0.12;
/// Extent range (smallest and largest side or diameter) of cluttered obstacles.
pub const CLUTTERED_SIZE: [Real; 2] = [1.5, 6.0];
/// Covered fraction of the small clutter (furniture, pallets, parked cars) of a structured world.
pub const STRUCTURED_DENSITY: Real = 0.01;
/// Extent range of the small clutter of a structured world.
pub const STRUCTURED_CLUTTER_SIZE: [Real; 2] = [0.6, 2.0];

/// Radius of the posts of a posts world (a fence post, a pole).
pub const POST_RADIUS: Real = 0.075;
/// Range of the gaps between neighbouring posts of a posts world, in robot diameters.
pub const POST_PASSAGE: [Real; 2] = [1.5, 2.5];
/// Largest passage of a posts world accepted, in robot diameters.
pub const POST_PASSAGE_MAX: Real = 20.0;
/// Cell size of the reachability grid of a posts world: fine enough to prove passages of 1.5 diameters.
pub const POSTS_REACH_CELL: Real = 0.1;
/// Landmark clearance of a posts world: its corridors leave about this much on their mid-lines.
pub const POSTS_LANDMARK_CLEARANCE: Real = 0.25;

/// The robot of a posts world: the default disc at 2 m/s with a 720-beam laser at 10 Hz and 0.05 m cells,
/// so that posts 0.15 m wide show up in its map (issue 22's worlds with no prior map).
pub fn posts_robot() -> Robot {
    Robot {
        speed: 2.0,
        sensor_rays: 720,
        scan_rate: 10.0,
        sensor_cell: 0.05,
        ..Robot::default()
    }
}

/// Wall thickness of the rooms layout.
pub const WALL_THICKNESS: Real = 0.3;
/// Doorway width of the rooms layout.
pub const DOOR_WIDTH: Real = 2.0;
/// Corridor width of the rooms layout, at scale 1.
pub const CORRIDOR_WIDTH: Real = 3.0;
/// Target side of a building between corridors, at scale 1.
pub const BUILDING_SIZE: Real = 20.0;
/// Room side range of the rooms layout, at scale 1: rooms larger than the upper value are always split.
pub const ROOM_SIZE: [Real; 2] = [6.0, 15.0];
/// Block side range of the blocks layout, at scale 1.
pub const BLOCK_SIZE: [Real; 2] = [6.0, 14.0];
/// Street (aisle) width range of the blocks layout, at scale 1.
pub const STREET_WIDTH: [Real; 2] = [3.0, 6.0];

/// The factor structural dimensions are multiplied by for a world of side `size`: `sqrt(size / 100)`,
/// clamped to [0.5, 3].
pub fn structure_scale(size: Real) -> Real {
    (size / 100.0).sqrt().clamp(0.5, 3.0)
}
