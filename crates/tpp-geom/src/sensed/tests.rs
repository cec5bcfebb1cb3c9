use std::collections::BTreeSet;
use std::path::Path;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::*;
use crate::laser::Laser;
use crate::space::ObstacleSet;
use crate::timed::TrueWorld;
use crate::world::World;

/// A hall with a known rack, an unknown box and a pallet that goes away at t = 60.
fn hall() -> World {
    let text = r#"
[bounds]
min = [0, 0]
max = [40, 30]
[robot]
sensor_range = 30.0
sensor_rays = 720
sensor_cell = 0.1
[[obstacles]]
shape = "rect"
min = [5, 20]
max = [15, 22]
[[obstacles]]
shape = "rect"
min = [25, 8]
max = [27, 12]
known = false
[[obstacles]]
shape = "circle"
center = [20, 20]
radius = 1.5
known = false
present = [0, 60]
[[landmarks]]
name = "a"
at = [10, 10]
[mission]
start = "a"
"#;
    crate::parse_world(text, Path::new("hall.toml")).unwrap()
}

struct Rig {
    world: World,
    truth: TrueWorld,
    laser: Laser,
    map: SensedMap,
    statics: Space,
}

fn rig(noise: Real) -> Rig {
    let mut world = hall();
    world.robot.sensor_noise = noise;
    Rig {
        truth: TrueWorld::new(&world),
        laser: Laser::of_robot(&world.robot),
        map: SensedMap::new(world.bounds, world.robot.sensor_cell),
        statics: Space::from_world(&world, ObstacleSet::Known),
        world,
    }
}

impl Rig {
    fn scan(&mut self, at: Point, t: Real, rng: &mut ChaCha8Rng) -> (Vec<Option<Real>>, MapChange) {
        let ranges = self.laser.scan(&self.truth, at, t, rng);
        let change = self
            .map
            .integrate(at, self.laser.directions(), &ranges, self.laser.range(), &self.statics);
        (ranges, change)
    }
}

#[test]
fn returns_mark_their_cells_and_pass_throughs_stay_free() {
    let mut rig = rig(0.0);
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let at = point(10.0, 10.0);
    let (ranges, change) = rig.scan(at, 0.0, &mut rng);
    assert!(change.added > 50, "the box and the pallet are seen: {change:?}");
    let diag = rig.map.cell() * std::f64::consts::SQRT_2;
    let mut hit_cells = BTreeSet::new();
    for (dir, r) in rig.laser.directions().iter().zip(&ranges) {
        let Some(r) = r else { continue };
        let p = at + dir * *r;
        let is_static = rig.world.bounds.wall_distance(p) <= diag || rig.statics.obstacle_within(p, diag);
        let c = rig.map.cell_of(p);
        if is_static {
            continue;
        }
        hit_cells.insert(c);
        assert!(rig.map.is_occupied(c.0, c.1), "the cell of {p} is marked");
    }
    // Static returns (the rack, the walls) mark nothing; every marked cell holds a return.
    let marked: BTreeSet<_> = rig.map.occupied_cells().into_iter().collect();
    assert_eq!(marked, hit_cells);
    // No cell a beam passes before its return is marked, unless another beam's return lies in it.
    for (dir, r) in rig.laser.directions().iter().zip(&ranges) {
        let end = at + dir * r.unwrap_or(30.0);
        let last = rig.map.cell_of(end);
        traverse(at, end, rig.world.bounds.min, rig.map.cell(), |i, j| {
            if (i, j) != last || r.is_none() {
                assert!(!rig.map.is_occupied(i, j) || hit_cells.contains(&(i, j)));
            }
        });
    }
}

#[test]
fn a_pallet_taken_away_is_cleared_and_the_static_map_never() {
    let mut rig = rig(0.0);
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let at = point(20.0, 12.0);
    let (_, first) = rig.scan(at, 10.0, &mut rng);
    let pallet = rig.map.cell_of(point(20.0, 18.5));
    assert!(
        rig.map.is_occupied(pallet.0, pallet.1),
        "the pallet's near face is marked"
    );
    assert!(first.added > 0);
    let box_cells = rig.map.occupied_count();
    let (_, later) = rig.scan(at, 70.0, &mut rng);
    assert!(
        !rig.map.is_occupied(pallet.0, pallet.1),
        "seen free once the pallet is gone"
    );
    assert!(later.removed > 0 && later.added == 0, "{later:?}");
    assert!(rig.map.occupied_count() < box_cells);
    // The rack is static: it is never marked, so never cleared; the static space is untouched.
    assert_eq!(rig.statics.obstacle_count(), 1);
    let rack = rig.map.cell_of(point(10.0, 19.99));
    assert!(!rig.map.is_occupied(rack.0, rack.1));
}

#[test]
fn same_seed_same_scans() {
    let run = |seed| {
        let mut rig = rig(0.03);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut out = Vec::new();
        for k in 0..5 {
            let (ranges, change) = rig.scan(point(8.0 + k as Real, 10.0), k as Real * 20.0, &mut rng);
            out.push((ranges, change));
        }
        (out, rig.map.occupied_cells())
    };
    assert_eq!(run(11), run(11));
    assert_ne!(run(11).1, run(12).1);
}

#[test]
fn applied_changes_keep_the_space_equal_to_static_plus_cover() {
    let mut rig = rig(0.02);
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut space = rig.statics.clone();
    space.build_field(0.5);
    let mut held = SensedObstacles::new();
    let stops = [
        (point(10.0, 10.0), 0.0),
        (point(18.0, 14.0), 30.0),
        (point(21.0, 14.0), 65.0),
        (point(30.0, 5.0), 90.0),
    ];
    for (at, t) in stops {
        let (_, change) = rig.scan(at, t, &mut rng);
        held.apply(&change, &rig.map, &mut space);
        let cover = rig.map.cover();
        assert_eq!(held.rects().copied().collect::<Vec<_>>(), cover);
        let cells: u64 = cover.iter().map(CellRect::cells).sum();
        assert_eq!(cells as usize, rig.map.occupied_count());
        let mut fresh = rig.statics.clone();
        for r in &cover {
            fresh.add_obstacle(&rig.map.rect_shape(r));
        }
        fresh.build_field(0.5);
        for k in 0..400 {
            let q = point(0.5 + (k % 20) as Real * 1.95, 0.5 + (k / 20) as Real * 1.45);
            assert_eq!(space.clearance(q), fresh.clearance(q), "exact clearance at {q}");
            assert!(
                (space.fast_clearance(q) - fresh.fast_clearance(q)).abs() < 1e-9,
                "field at {q}"
            );
        }
    }
    assert!(!held.is_empty());
}

proptest::proptest! {
    /// The tile-first walk finds exactly the occupied cells a plain cell-by-cell traversal of each beam finds
    /// (all but the cell of the return).
    #[test]
    fn tile_first_walk_equals_the_cell_walk(
        blobs in proptest::collection::vec((-60i64..60, -60i64..60, 1i64..12, 1i64..12), 0..25),
        ox in -3.0..3.0f64, oy in -3.0..3.0f64, rays in 1usize..200, range in 0.5..7.0f64,
        seed in 0u64..1000,
    ) {
        let bounds = Bounds::new(point(-10.0, -10.0), point(10.0, 10.0));
        let mut map = SensedMap::new(bounds, 0.1);
        for &(x, y, w, h) in &blobs {
            for i in x..x + w {
                for j in y..y + h {
                    let (t, cx, cy) = split(i, j);
                    map.tiles.entry(t).or_insert([0; 16])[cy] |= 1 << cx;
                }
            }
        }
        let origin = point(ox, oy);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let beams: Vec<(Point, bool)> = (0..rays)
            .map(|_| {
                use rand::Rng;
                let a: Real = rng.random::<Real>() * std::f64::consts::TAU;
                let r: Real = rng.random::<Real>() * range;
                (origin + Vector::new(a.cos(), a.sin()) * r, rng.random::<bool>())
            })
            .collect();
        let mut window = Window::default();
        let (ci, cj) = map.cell_of(origin);
        window.fill(&map.tiles, split(ci, cj).0, (range / 1.6).ceil() as i64 + 1);
        let mut want = BTreeSet::new();
        for &(b, returned) in &beams {
            map.seen_free.clear();
            map.pass_through(&window, origin, b, returned);
            let got: BTreeSet<(i64, i64)> = map.seen_free.iter().copied().collect();
            want.clear();
            let end = map.cell_of(b);
            traverse(origin, b, map.origin, map.cell, |i, j| {
                if map.is_occupied(i, j) && !(returned && (i, j) == end) {
                    want.insert((i, j));
                }
            });
            proptest::prop_assert_eq!(&got, &want, "beam to {}", b);
        }
    }
}
