//! The rooms-and-corridors layout: buildings of rooms between a grid of corridors.
//!
//! The bounds are cut into buildings by corridors (`corridor_width` wide, about every
//! `building_size + corridor_width` metres, positions jittered). A building's sides that face a corridor are
//! walls with doorways; sides on the bounds need no wall. Inside, a binary space partition splits the
//! building into rooms: a wall perpendicular to the longer side, one doorway in it, recursively, until rooms
//! are at most `room_size[1]` (and, at random, earlier). A split never lands on a doorway of the walls it
//! meets, so every room is joined to every other: the rooms of a building form a tree of doorways, every
//! building has a doorway onto a corridor when it has one, and the corridors are joined. Small clutter
//! (furniture) is then scattered inside rooms, kept clear of doorways.

use rand::Rng;
use rand_chacha::ChaCha8Rng;

use super::cluttered::random_shape;
use super::{snap_decimetre, GeneratorConfig, StructureParams};
use crate::math::{point, Point, Real};
use crate::shape::{PlacedShape, Shape};
use crate::world::Bounds;

/// Clear distance between a doorway and a wall that meets its wall.
const DOOR_MARGIN: Real = 0.3;
/// Random positions tried for one split before the room is kept whole.
const SPLIT_TRIES: usize = 16;
/// Chance that a room small enough to keep is kept rather than split further.
const STOP_CHANCE: f64 = 0.4;

/// A doorway: the interval it opens along its wall.
type Door = (Real, Real);

/// An axis-aligned rectangle as per-axis intervals: `lo[a]..hi[a]` along axis `a` (0 = x, 1 = y).
#[derive(Clone, Copy, Debug)]
struct Rect {
    lo: [Real; 2],
    hi: [Real; 2],
}

impl Rect {
    fn len(&self, axis: usize) -> Real {
        self.hi[axis] - self.lo[axis]
    }
}

/// Output of the layout: walls (pieces between doorways), rooms and doorway centres.
#[derive(Default)]
struct Plan {
    walls: Vec<Shape>,
    rooms: Vec<Rect>,
    doors: Vec<Point>,
}

/// A box spanning `a_span` along axis `a` and `b_span` along the other axis.
fn boxed(a: usize, a_span: (Real, Real), b_span: (Real, Real)) -> Shape {
    let (x, y) = if a == 0 { (a_span, b_span) } else { (b_span, a_span) };
    Shape::Rect {
        min: point(x.0, y.0),
        max: point(x.1, y.1),
    }
}

/// The centre of a doorway spanning `door` along axis `b` in a wall at `c` along the other axis.
fn door_centre(b: usize, door: Door, c: Real) -> Point {
    let m = 0.5 * (door.0 + door.1);
    if b == 0 {
        point(m, c)
    } else {
        point(c, m)
    }
}

/// Wall pieces along axis `b` from `from` to `to` at `span` across, leaving the `doors` open.
fn wall_with_doors(plan: &mut Plan, b: usize, (from, to): (Real, Real), span: (Real, Real), doors: &[Door]) {
    let mut sorted = doors.to_vec();
    sorted.sort_by(|p, q| p.0.total_cmp(&q.0));
    let mut start = from;
    for &(d0, d1) in &sorted {
        if d0 > start {
            plan.walls.push(boxed(b, (start, d0), span));
        }
        start = start.max(d1);
        plan.doors.push(door_centre(b, (d0, d1), 0.5 * (span.0 + span.1)));
    }
    if to > start {
        plan.walls.push(boxed(b, (start, to), span));
    }
}

/// Draws the walls and clutter of a rooms-and-corridors world.
pub(super) fn obstacles(config: &GeneratorConfig, bounds: Bounds, rng: &mut ChaCha8Rng) -> Vec<Shape> {
    let p = &config.structure;
    let xs = buildings_along(bounds.min.x, bounds.max.x, p, rng);
    let ys = buildings_along(bounds.min.y, bounds.max.y, p, rng);
    let mut plan = Plan::default();
    for &(y0, y1) in &ys {
        for &(x0, x1) in &xs {
            building(
                Rect {
                    lo: [x0, y0],
                    hi: [x1, y1],
                },
                bounds,
                p,
                rng,
                &mut plan,
            );
        }
    }
    let mut shapes: Vec<Shape> = plan.walls.iter().map(super::snap_shape).collect();
    shapes.extend(furnish(config, &plan, rng));
    shapes
}

/// The building intervals along one axis from `lo` to `hi`, between jittered corridors.
fn buildings_along(lo: Real, hi: Real, p: &StructureParams, rng: &mut ChaCha8Rng) -> Vec<(Real, Real)> {
    let length = hi - lo;
    let n = ((length + p.corridor_width) / (p.building_size + p.corridor_width))
        .round()
        .max(1.0) as usize;
    let pitch = length / n as Real;
    let mut edges = vec![lo];
    for k in 1..n {
        let centre = snap_decimetre(lo + pitch * (k as Real + rng.random_range(-0.15..0.15)));
        edges.push(centre - 0.5 * p.corridor_width);
        edges.push(centre + 0.5 * p.corridor_width);
    }
    edges.push(hi);
    // `edges` is lo, then pairs of corridor sides, then hi: an even count, read two at a time.
    edges
        .chunks(2)
        .map(|e| (e[0], e[1]))
        .filter(|(a, b)| b - a >= p.room_size[0])
        .collect()
}

/// Walls one building: outer walls with doorways where it faces a corridor, then rooms inside.
fn building(outer: Rect, bounds: Bounds, p: &StructureParams, rng: &mut ChaCha8Rng, plan: &mut Plan) {
    let t = p.wall_thickness;
    let world = Rect {
        lo: [bounds.min.x, bounds.min.y],
        hi: [bounds.max.x, bounds.max.y],
    };
    // walled[a][s]: the side at lo (s = 0) or hi (s = 1) of axis a faces a corridor.
    let walled: [[bool; 2]; 2] =
        std::array::from_fn(|a| [outer.lo[a] > world.lo[a] + 1e-9, outer.hi[a] < world.hi[a] - 1e-9]);
    let mut inner = outer;
    for (a, sides) in walled.iter().enumerate() {
        if sides[0] {
            inner.lo[a] += t;
        }
        if sides[1] {
            inner.hi[a] -= t;
        }
    }
    let mut doors: [[Vec<Door>; 2]; 2] = Default::default();
    for a in 0..2 {
        let b = 1 - a;
        for s in 0..2 {
            if !walled[a][s] {
                continue;
            }
            let wanted = rng.random_range(1..=((inner.len(b) / 12.0).floor() as usize).max(1));
            let side_doors = place_doors(inner.lo[b], inner.hi[b], wanted, p.door_width, rng);
            let span = if s == 0 {
                (outer.lo[a], outer.lo[a] + t)
            } else {
                (outer.hi[a] - t, outer.hi[a])
            };
            wall_with_doors(plan, b, (outer.lo[b], outer.hi[b]), span, &side_doors);
            doors[a][s] = side_doors;
        }
    }
    split(inner, doors, p, rng, plan);
}

/// Up to `wanted` non-overlapping doorways of `width` within `lo..hi`, clear of the ends by the margin.
fn place_doors(lo: Real, hi: Real, wanted: usize, width: Real, rng: &mut ChaCha8Rng) -> Vec<Door> {
    let (first, last) = (lo + DOOR_MARGIN, hi - DOOR_MARGIN - width);
    let mut doors: Vec<Door> = Vec::new();
    if last < first {
        return doors;
    }
    for _ in 0..wanted * 8 {
        if doors.len() == wanted {
            break;
        }
        let d0 = snap_decimetre(rng.random_range(first..=last)).clamp(first, last);
        let d = (d0, d0 + width);
        if doors.iter().all(|o| d.1 + 1.0 <= o.0 || o.1 + 1.0 <= d.0) {
            doors.push(d);
        }
    }
    doors
}

/// Binary space partition of `room` (free inside, walled or bounded around) into rooms; `doors[a][s]` are
/// the doorways on its sides, as intervals along the side.
fn split(room: Rect, doors: [[Vec<Door>; 2]; 2], p: &StructureParams, rng: &mut ChaCha8Rng, plan: &mut Plan) {
    let (t, min, max) = (p.wall_thickness, p.room_size[0], p.room_size[1]);
    let can = [room.len(0) >= 2.0 * min + t, room.len(1) >= 2.0 * min + t];
    let must = room.len(0) > max || room.len(1) > max;
    if !(can[0] || can[1]) || (!must && rng.random_bool(STOP_CHANCE)) {
        plan.rooms.push(room);
        return;
    }
    // Split across the longer side when it can be split.
    let a = if can[0] && (room.len(0) >= room.len(1) || !can[1]) {
        0
    } else {
        1
    };
    let b = 1 - a;
    let Some(c) = split_position(&room, a, &doors[b], p, rng) else {
        plan.rooms.push(room);
        return;
    };
    let wall = (c - 0.5 * t, c + 0.5 * t);
    let Some(&door) = place_doors(room.lo[b], room.hi[b], 1, p.door_width, rng).first() else {
        plan.rooms.push(room);
        return;
    };
    wall_with_doors(plan, b, (room.lo[b], room.hi[b]), wall, &[door]);
    let mut low = room;
    low.hi[a] = wall.0;
    let mut high = room;
    high.lo[a] = wall.1;
    let keep = |side: &[Door], r: &Rect| -> Vec<Door> {
        side.iter()
            .copied()
            .filter(|d| 0.5 * (d.0 + d.1) > r.lo[a] && 0.5 * (d.0 + d.1) < r.hi[a])
            .collect()
    };
    let mut low_doors: [[Vec<Door>; 2]; 2] = Default::default();
    let mut high_doors: [[Vec<Door>; 2]; 2] = Default::default();
    low_doors[a] = [doors[a][0].clone(), vec![door]];
    high_doors[a] = [vec![door], doors[a][1].clone()];
    for s in 0..2 {
        low_doors[b][s] = keep(&doors[b][s], &low);
        high_doors[b][s] = keep(&doors[b][s], &high);
    }
    split(low, low_doors, p, rng, plan);
    split(high, high_doors, p, rng, plan);
}

/// A position along axis `a` for a wall across `room` that leaves both parts at least the minimum room size
/// and keeps clear of the doorways `side_doors` (on the two sides the wall meets).
fn split_position(
    room: &Rect,
    a: usize,
    side_doors: &[Vec<Door>; 2],
    p: &StructureParams,
    rng: &mut ChaCha8Rng,
) -> Option<Real> {
    let (t, min) = (p.wall_thickness, p.room_size[0]);
    let (first, last) = (room.lo[a] + min + 0.5 * t, room.hi[a] - min - 0.5 * t);
    if last < first {
        return None;
    }
    (0..SPLIT_TRIES).find_map(|_| {
        let c = snap_decimetre(rng.random_range(first..=last)).clamp(first, last);
        let (w0, w1) = (c - 0.5 * t - DOOR_MARGIN, c + 0.5 * t + DOOR_MARGIN);
        let clear = side_doors.iter().flatten().all(|d| d.1 <= w0 || d.0 >= w1);
        clear.then_some(c)
    })
}

/// Scatters small clutter inside rooms until it covers `obstacle_density` of the bounds, never within a
/// doorway's width of a doorway centre.
fn furnish(config: &GeneratorConfig, plan: &Plan, rng: &mut ChaCha8Rng) -> Vec<Shape> {
    let target = config.obstacle_density * config.size * config.size;
    let mut covered = 0.0;
    let mut out = Vec::new();
    if plan.rooms.is_empty() || target <= 0.0 {
        return out;
    }
    let keep_clear = config.structure.door_width;
    let budget = 50 + 20 * (target / config.obstacle_size[0].powi(2)).ceil() as usize;
    for _ in 0..budget {
        if covered >= target || out.len() >= super::defaults::OBSTACLES_MAX {
            break;
        }
        let room = plan.rooms[rng.random_range(0..plan.rooms.len())];
        let inside = Bounds::new(point(room.lo[0], room.lo[1]), point(room.hi[0], room.hi[1]));
        let size = [
            config.obstacle_size[0],
            config.obstacle_size[1].min(0.5 * room.len(0).min(room.len(1))),
        ];
        if size[1] < size[0] {
            continue;
        }
        let shape = random_shape(size, inside, rng);
        let placed = PlacedShape::new(&shape);
        if plan.doors.iter().all(|d| placed.distance_to_point(*d) >= keep_clear) {
            covered += shape.area();
            out.push(shape);
        }
    }
    out
}
