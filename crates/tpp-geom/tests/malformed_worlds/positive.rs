//! Positive cases.

use super::support::*;

#[test]
fn base_world_parses() {
    let w = parse(BASE).unwrap();
    assert_eq!(w.name, "test");
    assert_eq!(w.obstacles.len(), 3);
    assert_eq!(w.unknown_obstacles().count(), 1);
    assert_eq!(w.planner.seed, 7);
    assert_eq!(w.landmark(w.mission.start).name, "base");
}

/// The world of `CONTRACTS.md` section 1, with its map written into a temporary directory.
#[test]
fn contract_example_parses_with_the_right_values_and_defaults() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("maps")).unwrap();
    // A 4 x 2 map at 1 m per cell, origin (90, 90): one occupied cell (top-left pixel) and one unknown.
    std::fs::write(
        dir.path().join("maps/office.pgm"),
        b"P2\n4 2\n255\n0 254 254 205\n254 254 254 254\n",
    )
    .unwrap();
    std::fs::write(
        dir.path().join("maps/office.yaml"),
        "image: office.pgm\nresolution: 1.0\norigin: [90.0, 90.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
    )
    .unwrap();
    let path = dir.path().join("warehouse-file.toml");
    std::fs::write(&path, CONTRACT_EXAMPLE).unwrap();
    let w = load_world(&path).unwrap();
    assert_eq!(w.name, "warehouse");
    assert_eq!((w.bounds.min, w.bounds.max), (point(0.0, 0.0), point(100.0, 100.0)));
    assert_eq!(
        (w.robot.radius, w.robot.speed, w.robot.sensor_range, w.robot.sensor_rays),
        (0.5, 1.0, 30.0, 360)
    );
    assert_eq!((w.cost.w_a, w.cost.w_b, w.cost.resolution), (1.0, 1.0, 0.5));
    assert_eq!((w.planner.seed, w.planner.eta_a, w.planner.eta_d), (1, 0.03, 0.05));
    assert_eq!(
        w.obstacles[0].shape,
        Shape::Rect {
            min: point(10.0, 10.0),
            max: point(20.0, 15.0)
        }
    );
    assert_eq!(
        w.obstacles[1].shape,
        Shape::Circle {
            center: point(40.0, 40.0),
            radius: 3.0
        }
    );
    assert!(!w.obstacles[2].known && w.obstacles[0].known && w.obstacles[1].known);
    // Row 0 of the image is the top: the occupied pixel is cell (0, 1), the unknown one cell (3, 1).
    let from_map: Vec<&Shape> = w
        .obstacles
        .iter()
        .filter(|o| o.source == ObstacleSource::Occupancy(0))
        .map(|o| &o.shape)
        .collect();
    assert_eq!(
        from_map,
        vec![
            &Shape::Rect {
                min: point(90.0, 91.0),
                max: point(91.0, 92.0)
            },
            &Shape::Rect {
                min: point(93.0, 91.0),
                max: point(94.0, 92.0)
            },
        ]
    );
    assert_eq!(w.landmarks[1].tasks, vec!["pick".to_string()]);
    assert_eq!(w.mission.goal, Some(w.mission.start));
}

#[test]
fn defaults_apply_and_name_is_the_file_stem() {
    let text =
        "[bounds]\nmin = [0, 0]\nmax = [10, 10]\n[[landmarks]]\nname = \"a\"\nat = [5, 5]\n[mission]\nstart = \"a\"\n";
    let w = parse_world(text, Path::new("dir/my-world.toml")).unwrap();
    assert_eq!(w.name, "my-world");
    assert_eq!(w.robot, tpp_geom::Robot::default());
    assert_eq!(w.cost, tpp_geom::CostParams::default());
    assert_eq!(w.planner, tpp_geom::PlannerParams::default());
    assert_eq!(w.mission.goal, None);
    assert!(w.obstacles.is_empty());
}

#[test]
fn integers_where_floats_are_expected_and_whole_floats_where_integers_are() {
    let text = with("radius = 0.5", "radius = 1").replace("seed = 7", "seed = 7.0");
    let text = text.replace("speed = 1.0", "speed = 2\nsensor_rays = 90.0");
    let w = parse(&text).unwrap();
    assert_eq!(
        (w.robot.radius, w.robot.speed, w.robot.sensor_rays, w.planner.seed),
        (1.0, 2.0, 90, 7)
    );
}
