//! The robot's perception (`CONTRACTS.md` section 1): [`Perception`] scans the true world at time `t` with the
//! laser of `tpp_geom::laser` and folds the returns into the sparse map of sensed cells of `tpp_geom::sensed`;
//! each scan's changes come out as one [`ScanUpdate`] (cell counts and the rectangles to remove from and add to
//! the robot's map), which [`Perception::apply`] makes in a `Space` (and its clearance field). Nothing here
//! tells the robot which obstacle a return came from, or its shape.
//!
//! The executive holds only the [`Mapper`] (the robot's side); the simulator's laser scans the true world and
//! hands it the ranges. [`Laser`] below is the old whole-shape oracle (a beam that touches an unknown obstacle
//! puts its true shape in the map), kept for the tests that compare against it.

use rand_chacha::ChaCha8Rng;
use tpp_geom::{
    CellRect, Laser as Scanner, MapChange, ObstacleId, Point, Real, SensedMap, SensedObstacles, Shape, Space,
    TrueWorld, Vector, World,
};

/// What one scan did: the measured ranges and the changes to the robot's map.
#[derive(Clone, Debug, PartialEq)]
pub struct ScanUpdate {
    /// Time of the scan, simulated seconds.
    pub t: Real,
    /// Where the scan was taken.
    pub origin: Point,
    /// Per beam (beam `k` at angle `2 pi k / rays`), the measured range, `None` for no return.
    pub ranges: Vec<Option<Real>>,
    /// Rect obstacles to add to the robot's map.
    pub added_rects: Vec<Shape>,
    /// Rect obstacles (added by earlier scans) to remove from it.
    pub removed_rects: Vec<Shape>,
    /// Sensed cells newly occupied.
    pub added: usize,
    /// Sensed cells cleared.
    pub removed: usize,
    /// The same changes in cell units, for [`Perception::apply`].
    pub change: MapChange,
}

impl ScanUpdate {
    /// True when the scan changed the robot's map (then the trace gets one `obstacle_detected` event).
    pub fn changed(&self) -> bool {
        !self.change.is_empty()
    }

    /// True when an added rectangle comes within `radius` of the polyline `path` (`blocks_path`).
    pub fn blocks(&self, path: &[Point], radius: Real) -> bool {
        self.added_rects.iter().any(|s| {
            let placed = tpp_geom::PlacedShape::new(s);
            path.windows(2)
                .any(|w| placed.distance_to_segment(w[0], w[1]) <= radius)
                || (path.len() == 1 && placed.distance_to_point(path[0]) <= radius)
        })
    }
}

/// The robot's laser and its map of sensed cells, scanning a true world: the simulator's laser (the true
/// world, the scanner) and the robot's [`Mapper`] in one, for tests and tools that want both.
#[derive(Clone, Debug)]
pub struct Perception {
    truth: TrueWorld,
    scanner: Scanner,
    mapper: Mapper,
}

impl Perception {
    /// Perception in `world`: its true world, the robot's laser (`sensor_rays`, `sensor_range`,
    /// `sensor_noise`), cells of `sensor_cell`, and the static map (the known obstacles).
    pub fn new(world: &World) -> Self {
        Self::with_statics(world, Space::from_world(world, tpp_geom::ObstacleSet::Known))
    }

    /// Like [`Perception::new`], with `statics`, the space of `world`'s known obstacles already built (the
    /// simulator shares the path layer's: on a map of half a million obstacles a copy is 100 MB or more).
    pub fn with_statics(world: &World, statics: Space) -> Self {
        Self {
            truth: TrueWorld::sharing(world, &statics),
            scanner: Scanner::of_robot(&world.robot),
            mapper: Mapper::new(world, statics),
        }
    }

    /// The true world being scanned (for collision checks of the simulator, never for the robot's map).
    pub fn truth(&self) -> &TrueWorld {
        &self.truth
    }

    /// The robot's side: the sensed cells and what is held of them in its map.
    pub fn mapper(&self) -> &Mapper {
        &self.mapper
    }

    /// One scan at time `t` from `pose` (the robot centre; the laser turns a full circle, so heading does not
    /// matter): ranges with noise from `rng`, sensed cells marked and cleared, the changes as one batch.
    pub fn scan(&mut self, t: Real, pose: Point, rng: &mut ChaCha8Rng) -> ScanUpdate {
        let ranges = self.scanner.scan(&self.truth, pose, t, rng);
        self.mapper
            .integrate(t, pose, self.scanner.directions(), ranges, self.scanner.range())
    }

    /// Makes `update` in the robot's map `space` ([`Mapper::apply`]).
    pub fn apply(&mut self, update: &ScanUpdate, space: &mut Space) -> (Vec<ObstacleId>, Vec<ObstacleId>) {
        self.mapper.apply(update, space)
    }
}

/// The robot's side of perception: it folds each scan's returns into the sparse map of sensed cells and
/// keeps the rectangles that cover them in the robot's map. It never sees the true world.
#[derive(Clone, Debug)]
pub struct Mapper {
    statics: Space,
    map: SensedMap,
    held: SensedObstacles,
}

impl Mapper {
    /// The mapper of `world`'s robot (cells of `sensor_cell`, `sensor_noise` for the cells' evidence) over
    /// `statics`, the static map.
    pub fn new(world: &World, statics: Space) -> Self {
        Self {
            statics,
            map: SensedMap::new(world.bounds, world.robot.sensor_cell).with_noise(world.robot.sensor_noise),
            held: SensedObstacles::new(),
        }
    }

    /// The sensed cells.
    pub fn map(&self) -> &SensedMap {
        &self.map
    }

    /// The static map (the known obstacles) the sensed cells are folded against.
    pub fn statics(&self) -> &Space {
        &self.statics
    }

    /// Drops the motion tags of `cells` in the sensed map (they are believed standing from now on).
    pub fn forget_motion(&mut self, cells: &[(i64, i64)]) {
        self.map.forget_motion(cells);
    }

    /// The sensed cells now, as the rect shapes that cover them (the rectangles held in the robot's map).
    pub fn sensed_shapes(&self) -> Vec<Shape> {
        self.map.cover().iter().map(|r| self.map.rect_shape(r)).collect()
    }

    /// Folds one scan taken at `t` from `origin` into the sensed cells: beam `k` along `directions[k]` with
    /// range `ranges[k]` (`None`: no return within `range`). Cells are marked and cleared, and the changes
    /// come out as one batch.
    pub fn integrate(
        &mut self,
        t: Real,
        origin: Point,
        directions: &[Vector],
        ranges: Vec<Option<Real>>,
        range: Real,
    ) -> ScanUpdate {
        let change = self.map.integrate(origin, directions, &ranges, range, &self.statics);
        let shapes = |rects: &[CellRect]| rects.iter().map(|r| self.map.rect_shape(r)).collect();
        ScanUpdate {
            t,
            origin,
            added_rects: shapes(&change.added_rects),
            removed_rects: shapes(&change.removed_rects),
            added: change.added,
            removed: change.removed,
            ranges,
            change,
        }
    }

    /// Makes `update` in the robot's map `space` (and its clearance field when built): the removed rectangles'
    /// obstacles go, the added ones come. Returns the obstacle ids removed and added, for RRT^X's one
    /// remove/add event.
    pub fn apply(&mut self, update: &ScanUpdate, space: &mut Space) -> (Vec<ObstacleId>, Vec<ObstacleId>) {
        self.held.apply(&update.change, &self.map, space)
    }
}

/// The old whole-shape oracle scanner (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Laser {
    /// Beams per scan (>= 1).
    pub rays: u32,
    /// Range in metres (> 0).
    pub range: Real,
}

/// One beam that hit an obstacle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Beam angle in radians, counter-clockwise from +x.
    pub angle: Real,
    /// Distance from the sensor to the hit point.
    pub distance: Real,
    /// The obstacle hit, as an id of the true-world space (the index into `World::obstacles` when that space
    /// was built with `ObstacleSet::All`).
    pub obstacle: ObstacleId,
}

impl Laser {
    /// Casts every beam from `origin` against `truth` and returns the hits in beam order.
    pub fn scan(&self, truth: &Space, origin: Point) -> Vec<Hit> {
        let rays = self.rays.max(1);
        let mut hits = Vec::new();
        for k in 0..rays {
            let angle = std::f64::consts::TAU * k as Real / rays as Real;
            let dir = Vector::new(angle.cos(), angle.sin());
            if let Some((distance, obstacle)) = truth.cast_ray(origin, dir, self.range) {
                hits.push(Hit {
                    angle,
                    distance,
                    obstacle,
                });
            }
        }
        hits
    }

    /// The distinct obstacles a scan from `origin` sees, in id order.
    pub fn seen_obstacles(&self, truth: &Space, origin: Point) -> Vec<ObstacleId> {
        let mut ids: Vec<ObstacleId> = self.scan(truth, origin).into_iter().map(|h| h.obstacle).collect();
        ids.sort_unstable();
        ids.dedup();
        ids
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use tpp_geom::{point, Bounds, CostParams};

    #[test]
    fn perception_marks_what_it_sees_and_clears_a_pallet_once_gone() {
        let text = "[bounds]\nmin = [0, 0]\nmax = [40, 20]\n[[obstacles]]\nshape = \"rect\"\nmin = [20, 8]\nmax = [22, 12]\nknown = false\npresent = [0, 60]\n[[landmarks]]\nname = \"a\"\nat = [10, 10]\n[mission]\nstart = \"a\"\n";
        let world = tpp_geom::parse_world(text, std::path::Path::new("p.toml")).unwrap();
        let mut p = Perception::new(&world);
        let mut space = Space::from_world(&world, tpp_geom::ObstacleSet::Known);
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let first = p.scan(0.0, point(10.0, 10.0), &mut rng);
        assert!(first.changed() && first.added > 0 && first.removed == 0);
        assert!(first.blocks(&[point(10.0, 10.0), point(30.0, 10.0)], 0.5));
        assert!(!first.blocks(&[point(10.0, 2.0), point(30.0, 2.0)], 0.5));
        p.apply(&first, &mut space);
        assert!(!space.segment_valid(point(10.0, 10.0), point(30.0, 10.0)));
        let again = p.scan(1.0, point(10.0, 10.0), &mut rng);
        assert!(!again.changed(), "nothing new: {again:?}");
        let gone = p.scan(61.0, point(10.0, 10.0), &mut rng);
        assert_eq!(gone.removed, first.added);
        p.apply(&gone, &mut space);
        assert!(space.segment_valid(point(10.0, 10.0), point(30.0, 10.0)));
        assert_eq!(space.obstacle_count(), 0);
    }

    #[test]
    fn sees_what_is_in_range_and_not_what_is_hidden() {
        let mut truth = Space::new(
            Bounds::new(point(0.0, 0.0), point(100.0, 100.0)),
            0.5,
            CostParams::default(),
        );
        let near = truth.add_obstacle(&Shape::Rect {
            min: point(20.0, 8.0),
            max: point(22.0, 12.0),
        });
        let hidden = truth.add_obstacle(&Shape::Circle {
            center: point(30.0, 10.0),
            radius: 1.0,
        });
        let far = truth.add_obstacle(&Shape::Circle {
            center: point(10.0, 80.0),
            radius: 2.0,
        });
        let laser = Laser { rays: 360, range: 30.0 };
        let seen = laser.seen_obstacles(&truth, point(10.0, 10.0));
        assert_eq!(
            seen,
            vec![near],
            "the circle behind the box and the far one are not seen"
        );
        let hits = laser.scan(&truth, point(10.0, 10.0));
        let straight = hits
            .iter()
            .find(|h| h.angle == 0.0)
            .expect("the beam along +x hits the box");
        assert!((straight.distance - 10.0).abs() < 1e-9);
        assert!(!seen.contains(&hidden) && !seen.contains(&far));
    }
}
