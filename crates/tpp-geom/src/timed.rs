//! [`TrueWorld`]: where everything truly is at time `t` (`CONTRACTS.md` section 1), for the simulator's laser
//! and its collision checks.
//!
//! The true world at time `t` holds every obstacle present at `t` (`present`), each moving one at its place on
//! its route (arc length `speed * t`, reflected at the ends), known and unknown alike, and the walls. Standing
//! obstacles (always there, or there for a while) sit in one R-tree, each with its presence interval, so a query
//! at `t` is a query of the tree that skips the absent ones; the few movers are kept apart, each as its shape at
//! the route's origin plus a translation at `t` (a query moves the probe, not the shape, so nothing is rebuilt).
//!
//! ```
//! use std::path::Path;
//! use tpp_geom::{point, TrueWorld, Vector};
//!
//! let world = tpp_geom::parse_world(r#"
//! [bounds]
//! min = [0, 0]
//! max = [20, 10]
//! [[obstacles]]
//! shape = "rect"
//! min = [10, 0]
//! max = [11, 10]
//! known = false
//! present = [0, 30]
//! [[landmarks]]
//! name = "a"
//! at = [2, 5]
//! [mission]
//! start = "a"
//! "#, Path::new("door.toml")).unwrap();
//! let truth = TrueWorld::new(&world);
//! let east = Vector::new(1.0, 0.0);
//! // The door is there until t = 30, then the beam runs on to the east wall.
//! assert_eq!(truth.cast_ray(point(2.0, 5.0), east, 30.0, 10.0), Some(8.0));
//! assert_eq!(truth.cast_ray(point(2.0, 5.0), east, 30.0, 30.0), Some(18.0));
//! ```

mod fan;

use rstar::{RTree, RTreeObject, AABB};

use crate::math::{point, Point, Real, Vector};
use crate::shape::{PlacedShape, Shape};
use crate::space::Space;
use crate::world::{fold_arc, Bounds, CostParams, Presence, World};

/// The length of the pieces a ray is walked in: each piece queries the R-tree for its own box, so a long
/// diagonal ray does not fetch every obstacle of its (large) bounding box, and the walk stops at the first
/// piece that holds a hit.
const RAY_PIECE: Real = 8.0;

/// A standing obstacle in the R-tree, with when it exists.
#[derive(Clone, Debug)]
struct Standing {
    shape: PlacedShape,
    present: Option<Presence>,
}

impl Standing {
    fn there(&self, t: Real) -> bool {
        self.present.is_none_or(|p| p.contains(t))
    }
}

impl RTreeObject for Standing {
    type Envelope = AABB<[Real; 2]>;
    fn envelope(&self) -> Self::Envelope {
        let b = self.shape.aabb();
        AABB::from_corners([b.mins.x, b.mins.y], [b.maxs.x, b.maxs.y])
    }
}

/// A moving obstacle: its shape where the world file put it, and the route its anchor follows.
#[derive(Clone, Debug)]
struct Mover {
    shape: PlacedShape,
    anchor: Point,
    points: Vec<Point>,
    /// Arc length at each point of the route.
    arcs: Vec<Real>,
    speed: Real,
    present: Option<Presence>,
}

impl Mover {
    /// The translation from the shape as written to the shape at `t`, or `None` when it is not there.
    fn offset_at(&self, t: Real) -> Option<Vector> {
        if self.present.is_some_and(|p| !p.contains(t)) {
            return None;
        }
        let len = *self.arcs.last().unwrap_or(&0.0);
        let s = fold_arc(self.speed * t.max(0.0), len);
        let k = self.arcs.partition_point(|&a| a <= s).clamp(1, self.points.len() - 1);
        let (a, b) = (self.points[k - 1], self.points[k]);
        let l = self.arcs[k] - self.arcs[k - 1];
        let at = if l > 0.0 {
            a + (b - a) * ((s - self.arcs[k - 1]) / l).clamp(0.0, 1.0)
        } else {
            a
        };
        Some(at - self.anchor)
    }
}

/// The true world at any time; see the module docs.
#[derive(Clone, Debug)]
pub struct TrueWorld {
    bounds: Bounds,
    /// The standing obstacles that `known` does not hold.
    index: RTree<Standing>,
    /// The static map's space, shared (see [`TrueWorld::sharing`]): its obstacles are part of the true world,
    /// those listed in `known_transient` aside.
    known: Option<Space>,
    /// Ids (sorted) of `known`'s obstacles that come and go: `index` holds them with their presence.
    known_transient: Vec<usize>,
    movers: Vec<Mover>,
}

impl TrueWorld {
    /// The true world of `world`: every obstacle, known or not, with its presence and route.
    pub fn new(world: &World) -> Self {
        Self::build(world, None)
    }

    /// Like [`TrueWorld::new`], sharing the obstacles of `statics`, which must be
    /// `Space::from_world(world, ObstacleSet::Known)` (or a space that shares its R-tree): the static map is
    /// not indexed a second time, which on a map of half a million obstacles saves some 300 MB. A `statics`
    /// whose obstacle count does not match `world`'s known obstacles is not shared.
    pub fn sharing(world: &World, statics: &Space) -> Self {
        let known = world.obstacles.iter().filter(|o| o.known).count();
        let shared = (statics.obstacle_count() == known).then(|| statics.without_field());
        Self::build(world, shared)
    }

    fn build(world: &World, known: Option<Space>) -> Self {
        let mut standing = Vec::new();
        let mut movers = Vec::new();
        let mut known_transient = Vec::new();
        let mut known_id = 0;
        for o in &world.obstacles {
            if known.is_some() && o.known {
                known_id += 1;
                if o.is_static() {
                    continue;
                }
                known_transient.push(known_id - 1);
            }
            let shape = PlacedShape::new(&o.shape);
            match &o.route {
                None => standing.push(Standing {
                    shape,
                    present: o.present,
                }),
                Some(r) => {
                    let mut arcs = vec![0.0];
                    for w in r.points.windows(2) {
                        arcs.push(arcs[arcs.len() - 1] + (w[1] - w[0]).norm());
                    }
                    movers.push(Mover {
                        shape,
                        anchor: o.anchor(),
                        points: r.points.clone(),
                        arcs,
                        speed: r.speed,
                        present: o.present,
                    });
                }
            }
        }
        Self {
            bounds: world.bounds,
            index: RTree::bulk_load(standing),
            known,
            known_transient,
            movers,
        }
    }

    /// The standing obstacles present at `t` whose bounding box meets `env`, in no particular order.
    fn standing_in(&self, env: AABB<[Real; 2]>, t: Real) -> impl Iterator<Item = &PlacedShape> {
        let own = self
            .index
            .locate_in_envelope_intersecting(&env)
            .filter(move |e| e.there(t))
            .map(|e| &e.shape);
        let [lo, hi] = [env.lower(), env.upper()];
        let shared = self.known.iter().flat_map(move |s| {
            s.entries_in_box(point(lo[0], lo[1]), point(hi[0], hi[1]))
                .filter(|(id, _)| self.known_transient.binary_search(&id.index()).is_err())
                .map(|(_, shape)| shape)
        });
        own.chain(shared)
    }

    /// The walls.
    pub fn bounds(&self) -> Bounds {
        self.bounds
    }

    /// Number of moving obstacles.
    pub fn mover_count(&self) -> usize {
        self.movers.len()
    }

    /// Every obstacle present at `t`, placed where it is then: standing ones in R-tree order (the shared static
    /// map's after the others), then movers.
    pub fn shapes_at(&self, t: Real) -> Vec<Shape> {
        let mut out: Vec<Shape> = self
            .index
            .iter()
            .filter(|e| e.there(t))
            .map(|e| e.shape.shape().clone())
            .collect();
        if let Some(s) = &self.known {
            let statics = s
                .obstacles()
                .filter(|(id, _)| self.known_transient.binary_search(&id.index()).is_err());
            out.extend(statics.map(|(_, shape)| shape.shape().clone()));
        }
        out.extend(
            self.movers
                .iter()
                .filter_map(|m| m.offset_at(t).map(|v| m.shape.shape().translated(v))),
        );
        out
    }

    /// Where each mover is at `t` (its anchor), `None` for one that is not present then, in world order.
    pub fn mover_positions(&self, t: Real) -> Vec<Option<Point>> {
        self.movers
            .iter()
            .map(|m| m.offset_at(t).map(|v| m.anchor + v))
            .collect()
    }

    /// A [`Space`] of the true world frozen at `t` (built from scratch: for tests and evaluation, not per scan).
    pub fn space_at(&self, t: Real, robot_radius: Real, params: CostParams) -> Space {
        let mut space = Space::new(self.bounds, robot_radius, params);
        for s in self.shapes_at(t) {
            space.add_obstacle(&s);
        }
        space
    }

    /// True when the closed disc of `radius` around `center` touches an obstacle present at `t` or a wall:
    /// the collision test of the true robot disc.
    pub fn disc_hits(&self, center: Point, radius: Real, t: Real) -> bool {
        if self.bounds.wall_distance(center) <= radius {
            return true;
        }
        let env = AABB::from_corners(
            [center.x - radius, center.y - radius],
            [center.x + radius, center.y + radius],
        );
        let standing = self
            .standing_in(env, t)
            .any(|shape| shape.distance_to_point(center) <= radius);
        standing
            || self.movers.iter().any(|m| {
                m.offset_at(t)
                    .is_some_and(|v| m.shape.distance_to_point(center - v) <= radius)
            })
    }

    /// The range from `origin` along the unit vector `dir` to the nearest obstacle present at `t` or wall,
    /// when it is within `max_range`. An origin inside an obstacle or outside the bounds gives 0.
    pub fn cast_ray(&self, origin: Point, dir: Vector, max_range: Real, t: Real) -> Option<Real> {
        let wall = self.wall_range(origin, dir);
        let mut best = self.cast_standing(origin, dir, max_range.min(wall), t);
        for m in &self.movers {
            let Some(v) = m.offset_at(t) else { continue };
            // Nothing beyond the wall is seen, a mover's part outside the bounds included.
            let reach = best.unwrap_or(max_range.min(wall));
            if let Some(r) = m.shape.cast_ray(origin - v, dir, reach) {
                best = Some(best.map_or(r, |b: Real| b.min(r)));
            }
        }
        best.or((wall <= max_range).then_some(wall))
    }

    /// Distance along the ray to the walls (0 when `origin` is not strictly inside the bounds).
    fn wall_range(&self, origin: Point, dir: Vector) -> Real {
        let b = self.bounds;
        if !(origin.x > b.min.x && origin.x < b.max.x && origin.y > b.min.y && origin.y < b.max.y) {
            return 0.0;
        }
        let axis = |o: Real, d: Real, lo: Real, hi: Real| {
            if d > 0.0 {
                (hi - o) / d
            } else if d < 0.0 {
                (lo - o) / d
            } else {
                Real::INFINITY
            }
        };
        axis(origin.x, dir.x, b.min.x, b.max.x).min(axis(origin.y, dir.y, b.min.y, b.max.y))
    }

    /// The nearest standing obstacle present at `t` along the ray within `range`, walked in pieces of
    /// [`RAY_PIECE`]: a hit point lies in the piece that holds it, so the first piece with a hit within its
    /// end has the nearest one (any nearer hit would lie in an earlier piece).
    fn cast_standing(&self, origin: Point, dir: Vector, range: Real, t: Real) -> Option<Real> {
        let mut start = 0.0;
        while start < range {
            let end = (start + RAY_PIECE).min(range);
            let (a, b) = (origin + dir * start, origin + dir * end);
            let env = AABB::from_corners([a.x.min(b.x), a.y.min(b.y)], [a.x.max(b.x), a.y.max(b.y)]);
            let mut best: Option<Real> = None;
            for shape in self.standing_in(env, t) {
                if let Some(r) = shape.cast_ray(origin, dir, end) {
                    best = Some(best.map_or(r, |b| b.min(r)));
                }
            }
            if best.is_some() {
                return best;
            }
            start = end;
        }
        None
    }
}

/// The point at distance `range` along the ray.
pub fn ray_point(origin: Point, dir: Vector, range: Real) -> Point {
    point(origin.x + dir.x * range, origin.y + dir.y * range)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::{Obstacle, ObstacleSource, Route};

    /// A 40 x 20 m world with one landmark and `obstacles` (shared with `fan.rs`'s tests).
    pub(super) fn world(obstacles: Vec<Obstacle>) -> World {
        let text = "[bounds]\nmin = [0, 0]\nmax = [40, 20]\n[[landmarks]]\nname = \"a\"\nat = [1, 1]\n[mission]\nstart = \"a\"\n";
        let mut w = crate::parse_world(text, std::path::Path::new("t.toml")).unwrap();
        w.obstacles = obstacles;
        w
    }

    #[test]
    fn rays_see_walls_standing_transient_and_moving_obstacles() {
        let mut door = Obstacle::fixed(
            Shape::Rect {
                min: point(20.0, 0.0),
                max: point(21.0, 20.0),
            },
            false,
            ObstacleSource::Generated,
        );
        door.present = Some(Presence {
            from: 10.0,
            until: Some(20.0),
        });
        let mut person = Obstacle::fixed(
            Shape::Circle {
                center: point(10.0, 2.0),
                radius: 0.5,
            },
            false,
            ObstacleSource::Generated,
        );
        person.route = Some(Route {
            points: vec![point(10.0, 2.0), point(10.0, 18.0)],
            speed: 1.0,
        });
        let truth = TrueWorld::new(&world(vec![door, person]));
        let east = Vector::new(1.0, 0.0);
        let o = point(2.0, 10.0);
        // t = 0: the person is at y = 2 (off the beam), no door: the east wall at 38 m, beyond a 30 m range.
        assert_eq!(truth.cast_ray(o, east, 30.0, 0.0), None);
        assert_eq!(truth.cast_ray(o, east, 50.0, 0.0), Some(38.0));
        // t = 8: the person's centre is at y = 10, on the beam: hit at x = 9.5.
        assert!((truth.cast_ray(o, east, 30.0, 8.0).unwrap() - 7.5).abs() < 1e-9);
        // t = 12: the person has passed (y = 14), the door is closed.
        assert_eq!(truth.cast_ray(o, east, 30.0, 12.0), Some(18.0));
        // The person turns at t = 16 (y = 18) and walks back: at t = 24 it is at y = 10 again.
        assert!((truth.cast_ray(o, east, 30.0, 24.0).unwrap() - 7.5).abs() < 1e-9);
        assert!(truth.disc_hits(point(10.0, 10.0), 0.5, 24.0));
        assert!(!truth.disc_hits(point(10.0, 10.0), 0.5, 30.0));
        assert_eq!(truth.shapes_at(15.0).len(), 2);
        assert_eq!(truth.shapes_at(25.0).len(), 1);
    }

    #[test]
    fn piecewise_ray_walk_agrees_with_a_full_scan() {
        let shapes: Vec<Obstacle> = (0..60)
            .map(|k| {
                let x = 1.0 + (k * 7 % 37) as Real;
                let y = 1.0 + (k * 11 % 17) as Real;
                Obstacle::fixed(
                    Shape::Circle {
                        center: point(x + 0.3, y + 0.2),
                        radius: 0.2 + (k % 3) as Real * 0.15,
                    },
                    false,
                    ObstacleSource::Generated,
                )
            })
            .collect();
        let truth = TrueWorld::new(&world(shapes.clone()));
        let placed: Vec<PlacedShape> = shapes.iter().map(|o| PlacedShape::new(&o.shape)).collect();
        let o = point(20.05, 9.93);
        for k in 0..720 {
            let a = std::f64::consts::TAU * k as Real / 720.0;
            let dir = Vector::new(a.cos(), a.sin());
            let brute = placed
                .iter()
                .filter_map(|s| s.cast_ray(o, dir, 30.0))
                .fold(truth.wall_range(o, dir), Real::min);
            let got = truth.cast_ray(o, dir, 30.0, 0.0).unwrap_or(Real::INFINITY);
            let want = if brute <= 30.0 { brute } else { Real::INFINITY };
            assert!(got == want || (got - want).abs() < 1e-9, "beam {k}: {got} vs {want}");
        }
    }

    #[test]
    fn a_beam_stops_at_the_wall_before_a_mover_beyond_it() {
        // A mover whose shape reaches past the top wall (y = 20): the beam meets the wall first. The mover
        // was cast up to the laser's range, not the wall's, and seen through the wall (found by the fan's
        // proptest).
        let mut cart = Obstacle::fixed(
            Shape::Rect {
                min: point(12.3, 19.0),
                max: point(14.0, 21.0),
            },
            false,
            ObstacleSource::Generated,
        );
        cart.route = Some(Route {
            points: vec![cart.anchor(), point(30.0, 19.5)],
            speed: 1.0,
        });
        let truth = TrueWorld::new(&world(vec![cart]));
        // From (10.5, 10), the beam at 80 degrees meets y = 20 at x = 12.26, left of the cart, and the cart's
        // left face x = 12.3 only beyond the wall, at y = 20.2.
        let o = point(10.5, 10.0);
        let a = 80.0f64.to_radians();
        let dir = Vector::new(a.cos(), a.sin());
        let wall = 10.0 / a.sin();
        let got = truth.cast_ray(o, dir, 30.0, 0.0).expect("the wall");
        assert!((got - wall).abs() < 1e-9, "{got} vs the wall at {wall}");
    }

    #[test]
    fn sharing_the_static_map_sees_the_same_world() {
        // Known static, known transient (a door the map shows), unknown static and unknown transient obstacles:
        // the true world that shares the static map's space answers every query as the one that indexes all.
        let obstacles: Vec<Obstacle> = (0..80)
            .map(|k| {
                let (x, y) = (1.0 + (k * 7 % 37) as Real, 1.0 + (k * 11 % 17) as Real);
                let mut o = Obstacle::fixed(
                    Shape::Rect {
                        min: point(x, y),
                        max: point(x + 0.4 + (k % 3) as Real * 0.3, y + 0.5),
                    },
                    k % 2 == 0,
                    ObstacleSource::Generated,
                );
                if k % 5 == 0 {
                    o.present = Some(Presence {
                        from: 0.0,
                        until: Some(20.0),
                    });
                }
                o
            })
            .collect();
        let w = world(obstacles);
        let statics = Space::from_world(&w, crate::space::ObstacleSet::Known);
        let (alone, shared) = (TrueWorld::new(&w), TrueWorld::sharing(&w, &statics));
        assert!(shared.known.is_some());
        assert_eq!(
            shared.index.size() + statics.obstacle_count() - shared.known_transient.len(),
            80
        );
        let dirs: Vec<Vector> = (0..360)
            .map(|k| Vector::new((k as Real).to_radians().cos(), (k as Real).to_radians().sin()))
            .collect();
        let (mut a, mut b) = (Vec::new(), Vec::new());
        for t in [0.0, 30.0] {
            assert_eq!(alone.shapes_at(t).len(), shared.shapes_at(t).len());
            for o in [point(20.05, 9.93), point(3.3, 2.2), point(33.0, 15.5)] {
                alone.cast_fan(o, &dirs, 30.0, t, &mut a);
                shared.cast_fan(o, &dirs, 30.0, t, &mut b);
                assert_eq!(a, b);
                for &d in &dirs {
                    assert_eq!(alone.cast_ray(o, d, 30.0, t), shared.cast_ray(o, d, 30.0, t));
                }
            }
            for i in 0..400 {
                let c = point(0.1 * (i % 40) as Real * 9.7, 0.05 * (i / 40) as Real * 37.0);
                assert_eq!(alone.disc_hits(c, 0.4, t), shared.disc_hits(c, 0.4, t), "{c} at {t}");
            }
        }
    }
}
