//! The landmark freeness rule of `CONTRACTS.md` section 1 without an R-tree of the obstacles.
//!
//! A map can bring a million obstacles and a world at most [`crate::io::limits::MAX_LANDMARKS`]
//! landmarks, so the index is built over the landmarks instead: each obstacle's box, grown by the
//! robot radius, is looked up among them, and only the landmarks it holds are tested by the exact
//! point-to-shape distance. The verdict is that of [`crate::Space::is_free`] on a space of every
//! obstacle: a landmark is blocked when the wall or an obstacle is within the robot radius.

use rstar::primitives::GeomWithData;
use rstar::{RTree, AABB};

use crate::math::Real;
use crate::shape::PlacedShape;
use crate::world::World;

/// What blocks the first landmark (in index order) that is not free.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Blocked {
    /// The landmark's index.
    pub landmark: usize,
    /// The nearest obstacle within the robot radius (lowest index on ties), when nearer than the wall.
    pub obstacle: Option<usize>,
    /// The distance from the landmark to that obstacle, or to the wall.
    pub distance: Real,
}

/// The first landmark of `world` that the robot disc cannot stand on, with its blocker.
pub(crate) fn first_blocked(world: &World) -> Option<Blocked> {
    let r = world.robot.radius;
    let points: Vec<GeomWithData<[Real; 2], usize>> = world
        .landmarks
        .iter()
        .enumerate()
        .map(|(i, l)| GeomWithData::new([l.at.x, l.at.y], i))
        .collect();
    let index = RTree::bulk_load(points);
    // The nearest obstacle within the radius of each landmark: (distance, obstacle index).
    let mut nearest: Vec<Option<(Real, usize)>> = vec![None; world.landmarks.len()];
    // The box only selects candidates (the exact distance decides), so it may be a little larger.
    let grow = r * (1.0 + 1e-9) + 1e-9;
    for (k, o) in world.obstacles.iter().enumerate() {
        let (lo, hi) = o.shape.bounding_box();
        let env = AABB::from_corners([lo.x - grow, lo.y - grow], [hi.x + grow, hi.y + grow]);
        let mut hits = index.locate_in_envelope_intersecting(&env).peekable();
        if hits.peek().is_none() {
            continue;
        }
        let placed = PlacedShape::new(&o.shape);
        for hit in hits {
            let i = hit.data;
            let d = placed.distance_to_point(world.landmarks[i].at);
            // Obstacles come in index order, so a strictly smaller distance keeps the lowest index on ties.
            if d <= r && nearest[i].is_none_or(|(best, _)| d < best) {
                nearest[i] = Some((d, k));
            }
        }
    }
    world.landmarks.iter().enumerate().find_map(|(i, l)| {
        let wall = world.bounds.wall_distance(l.at);
        match nearest[i] {
            Some((d, k)) if d <= wall => Some(Blocked {
                landmark: i,
                obstacle: Some(k),
                distance: d,
            }),
            _ if wall <= r || nearest[i].is_some() => Some(Blocked {
                landmark: i,
                obstacle: None,
                distance: wall,
            }),
            _ => None,
        }
    })
}
