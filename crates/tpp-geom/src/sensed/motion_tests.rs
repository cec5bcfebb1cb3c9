//! Motion tags on scans of a true world: a walking person is tagged, standing boxes are not.

use std::path::Path;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::super::SensedMap;
use super::*;
use crate::laser::Laser;
use crate::math::point;
use crate::space::{ObstacleSet, Space};
use crate::timed::TrueWorld;
use crate::world::World;

/// A hall with an unknown standing box and a person walking east along y = 15 at 1 m/s.
fn hall(noise: Real) -> World {
    let text = format!(
        r#"
[bounds]
min = [0, 0]
max = [40, 30]
[robot]
sensor_range = 30.0
sensor_rays = 720
sensor_cell = 0.1
sensor_noise = {noise}
[[obstacles]]
shape = "rect"
min = [25, 4]
max = [27, 8]
known = false
[[obstacles]]
shape = "circle"
center = [5, 15]
radius = 0.3
known = false
route = [[5, 15], [35, 15]]
speed = 1.0
[[landmarks]]
name = "a"
at = [20, 10]
[mission]
start = "a"
"#
    );
    crate::parse_world(&text, Path::new("hall.toml")).unwrap()
}

/// Scans from `at` at times `times`; returns the map.
fn scans(world: &World, at: &[(Point, Real)], seed: u64) -> SensedMap {
    let truth = TrueWorld::new(world);
    let laser = Laser::of_robot(&world.robot);
    let statics = Space::from_world(world, ObstacleSet::Known);
    let mut map = SensedMap::new(world.bounds, world.robot.sensor_cell).with_noise(world.robot.sensor_noise);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for &(q, t) in at {
        let ranges = laser.scan(&truth, q, t, &mut rng);
        map.integrate(q, laser.directions(), &ranges, laser.range(), &statics);
    }
    map
}

/// The cells of `map` within `r` of `c`.
fn cells_near(map: &SensedMap, c: Point, r: Real) -> Vec<(i64, i64)> {
    let near = |&(i, j): &(i64, i64)| (map.cell_center(i, j) - c).norm() <= r;
    map.occupied_cells().into_iter().filter(near).collect()
}

#[test]
fn a_walking_person_is_tagged_and_a_standing_box_is_not() {
    for noise in [0.0, 0.02] {
        let world = hall(noise);
        let at = point(20.0, 10.0);
        let times: Vec<(Point, Real)> = (0..20).map(|k| (at, 5.0 + 0.2 * k as Real)).collect();
        let map = scans(&world, &times, 7);
        let motion = map.motion();
        assert_eq!(motion.scans(), 20);
        // At t = 8.8 the person's centre is at x = 13.8.
        let person = cells_near(&map, point(13.8, 15.0), 0.5);
        assert!(!person.is_empty(), "the person's face is marked (noise {noise})");
        assert!(
            person.iter().all(|&(i, j)| motion.is_moving(i, j)),
            "every cell of the person is tagged moving (noise {noise})"
        );
        let boxed = cells_near(&map, point(26.0, 6.0), 1.6);
        assert!(!boxed.is_empty(), "the box's faces are marked");
        assert!(
            boxed.iter().all(|&(i, j)| !motion.is_moving(i, j)),
            "no cell of the standing box moves (noise {noise})"
        );
        // Where the person walked before, nothing is left: its old cells were cleared with their tags.
        assert!(cells_near(&map, point(8.0, 15.0), 2.0).is_empty());
        let tagged = motion.moving_since(0);
        assert!(
            tagged.iter().all(|&(i, j)| map.is_occupied(i, j)),
            "tags only on occupied cells"
        );
        assert!(motion.moving_since(19).len() <= tagged.len());
    }
}

#[test]
fn a_robot_driving_past_standing_boxes_tags_nothing() {
    for noise in [0.0, 0.02] {
        let mut world = hall(noise);
        world.obstacles.retain(|o| o.route.is_none());
        let times: Vec<(Point, Real)> = (0..40)
            .map(|k| (point(10.0 + 0.1 * k as Real, 10.0 + 0.05 * k as Real), 0.2 * k as Real))
            .collect();
        let map = scans(&world, &times, 3);
        assert!(map.occupied_count() > 20, "the box is seen");
        let tagged = map.motion().moving_since(0);
        assert!(tagged.is_empty(), "noise {noise}: {tagged:?}");
    }
}

#[test]
fn the_first_scan_tags_nothing_and_tolerance_grows_with_noise() {
    let world = hall(0.0);
    let map = scans(&world, &[(point(20.0, 10.0), 5.0)], 1);
    assert!(map.occupied_count() > 0);
    assert!(
        map.motion().moving_since(0).is_empty(),
        "a lone scan has nothing to compare with"
    );
    assert!((Motion::new(0.1, 0.0).tolerance() - 0.025).abs() < 1e-12);
    assert!((Motion::new(0.1, 0.02).tolerance() - 0.085).abs() < 1e-12);
}

/// Three stretches the robot drove in a generated 100 m rooms world (seed 1, a fifth of the obstacles
/// unknown, nothing moves), one scan every 0.2 s: the old cell-centre test tagged standing faces seen from
/// each new angle, and the robot yielded to them for 8 s at the end of each stretch.
const DRIVEN: [[(Real, Real); 10]; 3] = [
    [
        (34.76, 66.42),
        (35.13, 66.59),
        (35.49, 66.75),
        (35.86, 66.91),
        (36.22, 67.08),
        (36.59, 67.24),
        (36.95, 67.40),
        (37.32, 67.57),
        (38.05, 67.89),
        (39.48, 68.19),
    ],
    [
        (55.87, 82.71),
        (55.92, 82.31),
        (55.97, 81.92),
        (56.01, 81.52),
        (56.06, 81.12),
        (56.10, 80.73),
        (56.15, 80.33),
        (56.20, 79.93),
        (56.41, 78.14),
        (56.49, 77.45),
    ],
    [
        (93.08, 55.80),
        (92.69, 55.87),
        (92.29, 55.90),
        (91.89, 55.93),
        (91.50, 55.85),
        (91.12, 55.73),
        (90.77, 55.55),
        (90.43, 55.34),
        (89.92, 54.72),
        (89.34, 53.13),
    ],
];

#[test]
fn a_robot_driving_through_standing_rooms_tags_nothing() {
    use crate::generate::{generate, GeneratorConfig, Layout, WorldKind};
    let mut config = GeneratorConfig::for_size(WorldKind::Structured(Layout::Rooms), 100.0);
    config.unknown_fraction = 0.2;
    config.seed = 1;
    let world = generate(&config).unwrap();
    for (k, stretch) in DRIVEN.iter().enumerate() {
        // Ten more points between each two of the stretch: a scan every 0.2 s at up to 1 m/s.
        let mut at = Vec::new();
        for w in stretch.windows(2) {
            let (a, b) = (point(w[0].0, w[0].1), point(w[1].0, w[1].1));
            let n = ((b - a).norm() / 0.2).ceil().max(1.0) as usize;
            at.extend((0..n).map(|s| a + (b - a) * (s as Real / n as Real)));
        }
        let times: Vec<(Point, Real)> = at.iter().enumerate().map(|(s, &q)| (q, 0.2 * s as Real)).collect();
        let map = scans(&world, &times, 1);
        assert!(map.occupied_count() > 50, "stretch {k}: the unknown faces are seen");
        let tagged = map.motion().moving_since(0);
        assert!(tagged.is_empty(), "stretch {k}: {} cells tagged", tagged.len());
    }
}
