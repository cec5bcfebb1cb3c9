//! `world_to_toml` round trips: writing a world and parsing the text gives an equal world, for fixed
//! worlds, for worlds with occupancy maps (whose cells come back as plain rect obstacles) and for random
//! worlds (proptest: awkward floats, names that need escaping, large seeds, unknown obstacles).

use std::path::Path;

use proptest::prelude::*;
use tpp_geom::io::{as_written, load_world, parse_world, summary, world_to_toml};
use tpp_geom::{
    point, Bounds, CostParams, Kinematics, Landmark, LandmarkId, Mission, Obstacle, ObstacleSource, PlannerParams,
    Robot, Shape, World,
};

const WORLD: &str = r#"
[bounds]
min = [-10, 0]
max = [40.5, 30]

[robot]
radius = 0.3
sensor_rays = 90

[planner]
seed = 18446744073709551615
eta_d = 0.0

[[obstacles]]
shape = "polygon"
points = [[10.0, 10.0], [20.0, 10.0], [20.0, 20.0], [15.0, 12.0], [10.0, 20.0]]

[[obstacles]]
shape = "circle"
center = [30.0, 5.0]
radius = 0.1
known = false

[[landmarks]]
name = "dock \"north\""
at = [0.1, 0.35]
tasks = ["charge", "scan"]

[[landmarks]]
name = "b"
at = [35, 25]

[mission]
start = "b"
"#;

fn reparse(w: &World) -> World {
    let text = world_to_toml(w);
    parse_world(&text, Path::new("rt.toml")).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

#[test]
fn a_hand_written_world_round_trips() {
    let w = parse_world(WORLD, Path::new("hand.toml")).unwrap();
    assert_eq!(w.planner.seed, u64::MAX);
    let back = reparse(&w);
    assert_eq!(back, w);
    // Writing is deterministic and a fixed point.
    assert_eq!(world_to_toml(&back), world_to_toml(&w));
}

#[test]
fn occupancy_obstacles_are_written_as_rects() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("m.pgm"), b"P2 3 2 255\n0 254 0\n0 254 205\n").unwrap();
    std::fs::write(
        dir.path().join("m.yaml"),
        "image: m.pgm\nresolution: 2.0\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
    )
    .unwrap();
    let text = "[[occupancy]]\nmap = \"m.yaml\"\nknown = false\n[[landmarks]]\nname = \"a\"\nat = [3.0, 2.0]\n\
                [mission]\nstart = \"a\"\n";
    let path = dir.path().join("w.toml");
    std::fs::write(&path, text).unwrap();
    let w = load_world(&path).unwrap();
    assert!(w
        .obstacles
        .iter()
        .all(|o| o.source == ObstacleSource::Occupancy(0) && !o.known));
    let written = world_to_toml(&w);
    assert!(
        !written.contains("occupancy") && written.contains("shape = \"rect\""),
        "{written}"
    );
    let back = reparse(&w);
    assert_ne!(back, w, "the sources change from Occupancy to Listed");
    assert_eq!(back, as_written(&w));
    assert_eq!(summary(&back), summary(&w));
}

fn coordinate() -> impl Strategy<Value = f64> {
    // Any finite float in a range, so the written digits matter (0.1 + 0.2, 1e-9, ...).
    prop_oneof![
        0.0..50.0f64,
        (0u32..500).prop_map(|k| f64::from(k) / 10.0),
        Just(1e-9),
        Just(0.1 + 0.2)
    ]
}

fn name() -> impl Strategy<Value = String> {
    prop_oneof![
        "[a-z][a-z0-9_-]{0,8}",
        "[ -~]{1,6}",
        Just("tab\there \"q\" \\ é ✓".to_string())
    ]
    .prop_filter("names must not be blank", |s: &String| !s.trim().is_empty())
}

fn shape() -> impl Strategy<Value = Shape> {
    // Obstacles stay in x < 50; landmarks live in x > 60, so they are always free.
    prop_oneof![
        (coordinate(), coordinate(), 0.01..10.0f64, 0.01..10.0f64).prop_map(|(x, y, w, h)| Shape::Rect {
            min: point(x, y),
            max: point(x + w, y + h)
        }),
        (coordinate(), coordinate(), 0.01..5.0f64).prop_map(|(x, y, r)| Shape::Circle {
            center: point(x, y),
            radius: r
        }),
        (coordinate(), coordinate(), 0.5..5.0f64).prop_map(|(x, y, s)| Shape::Polygon {
            points: vec![point(x, y), point(x + s, y), point(x + s * 0.5, y + s * 0.75)]
        }),
    ]
}

prop_compose! {
    fn world()(
        name in name(),
        radius in 0.01..1.0f64,
        speed in 0.1..3.0f64,
        sensor_range in 1.0..100.0f64,
        sensor_rays in 1u32..2000,
        w_a in 0.0..5.0f64,
        w_b in 0.001..5.0f64,
        resolution in 0.01..2.0f64,
        seed in any::<u64>(),
        eta_a in 0.0..1.0f64,
        eta_d in 0.0..1.0f64,
        shapes in proptest::collection::vec((shape(), any::<bool>()), 0..6),
        landmark_names in proptest::collection::btree_set(name(), 1..5),
        tasks in proptest::collection::vec(proptest::collection::btree_set("[a-z]{1,5}", 0..3), 5),
        goal in proptest::option::of(0usize..5),
        unicycle in proptest::option::of((0.1..5.0f64, 0.1..5.0f64, 1.0..200.0f64)),
        start_heading in proptest::option::of(-4.0..4.0f64),
    ) -> World {
        let landmarks: Vec<Landmark> = landmark_names
            .into_iter()
            .enumerate()
            .map(|(i, n)| Landmark {
                name: n,
                at: point(62.0 + 7.0 * i as f64 + 0.1, 50.0 + i as f64 / 3.0),
                tasks: tasks[i].iter().cloned().collect(),
            })
            .collect();
        let goal = goal.filter(|&g| g < landmarks.len()).map(LandmarkId::from_index);
        World {
            name,
            bounds: Bounds::new(point(-1.0, -2.0), point(100.0, 100.0)),
            robot: match unicycle {
                None => Robot { radius, speed, sensor_range, sensor_rays, ..Robot::default() },
                Some((max_turn_rate, accel, control_rate)) => Robot {
                    radius,
                    speed,
                    sensor_range,
                    sensor_rays,
                    kinematics: Kinematics::Unicycle,
                    max_turn_rate,
                    accel,
                    control_rate,
                    ..Robot::default()
                },
            },
            cost: CostParams { w_a, w_b, resolution },
            planner: PlannerParams { seed, eta_a, eta_d },
            obstacles: shapes
                .into_iter()
                .enumerate()
                .map(|(i, (shape, known))| Obstacle::fixed(shape, known, ObstacleSource::Listed(i)))
                .collect(),
            landmarks,
            mission: Mission { start: LandmarkId::from_index(0), goal, start_heading },
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn random_worlds_round_trip(w in world()) {
        prop_assert_eq!(reparse(&w), w);
    }

    #[test]
    fn generated_sources_become_listed(w in world()) {
        let mut g = w.clone();
        for o in &mut g.obstacles {
            o.source = ObstacleSource::Generated;
        }
        prop_assert_eq!(reparse(&g), as_written(&g));
        prop_assert_eq!(as_written(&g), w);
    }
}
