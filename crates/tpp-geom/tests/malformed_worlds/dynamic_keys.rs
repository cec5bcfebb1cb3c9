//! Moving and transient obstacles, sensor cells and noise.

use super::support::*;

/// `BASE` with its unknown polygon made a mover (`route`, `speed`) and a transient rect added.
fn dynamic_base() -> String {
    with(
        "known = false\n",
        "known = false\nroute = [[30.0, 5.0], [30.0, 25.0]]\nspeed = 0.5\n\n[[obstacles]]\nshape = \"rect\"\nmin = [22.0, 40.0]\nmax = [24.0, 42.0]\nknown = false\npresent = [0.0, 60.0]\n",
    )
}

#[test]
fn present_route_speed_sensor_cell_and_noise_parse_and_round_trip() {
    let text = dynamic_base().replace("speed = 1.0\n", "speed = 1.0\nsensor_cell = 0.2\nsensor_noise = 0.01\n");
    let w = parse(&text).unwrap();
    assert_eq!((w.robot.sensor_cell, w.robot.sensor_noise), (0.2, 0.01));
    let mover = &w.obstacles[2];
    let route = mover.route.as_ref().unwrap();
    assert_eq!((route.points.len(), route.speed), (2, 0.5));
    assert_eq!(
        w.obstacles[3].present,
        Some(tpp_geom::Presence {
            from: 0.0,
            until: Some(60.0)
        })
    );
    let back = parse(&tpp_geom::world_to_toml(&w)).unwrap();
    assert_eq!(back, tpp_geom::io::as_written(&w));
    let open_ended = parse(&text.replace("present = [0.0, 60.0]", "present = [12]")).unwrap();
    assert_eq!(open_ended.obstacles[3].present.unwrap().until, None);
}

#[test]
fn mover_follows_its_route_back_and_forth() {
    let w = parse(&dynamic_base()).unwrap();
    let mover = &w.obstacles[2];
    // The anchor (first point) starts at (30, 5); 20 m of route at 0.5 m/s: the far end at t = 40, back at 80.
    let at = |t: f64| match mover.shape_at(t).unwrap() {
        Shape::Polygon { points } => points[0],
        s => panic!("{s:?}"),
    };
    assert_eq!(at(0.0), point(30.0, 5.0));
    assert!((at(20.0) - point(30.0, 15.0)).norm() < 1e-12);
    assert!((at(40.0) - point(30.0, 25.0)).norm() < 1e-12);
    assert!((at(60.0) - point(30.0, 15.0)).norm() < 1e-12);
    assert!((at(80.0) - point(30.0, 5.0)).norm() < 1e-12);
    let pallet = &w.obstacles[3];
    assert!(pallet.shape_at(59.9).is_some() && pallet.shape_at(60.0).is_none());
}

#[test]
fn route_on_a_known_obstacle() {
    let text = with(
        "radius = 3.0\n",
        "radius = 3.0\nroute = [[35.0, 35.0], [35.0, 20.0]]\nspeed = 1.0\n",
    );
    let e = expect_err(
        &text,
        Some(line_of(&text, "route = [[35.0")),
        &["obstacles[1].route", "known obstacle"],
    );
    assert!(matches!(e, WorldError::BadMotion { .. }), "{e:?}");
}

#[test]
fn route_with_one_point() {
    let text = dynamic_base().replace("route = [[30.0, 5.0], [30.0, 25.0]]", "route = [[30.0, 5.0]]");
    let e = expect_err(
        &text,
        Some(line_of(&text, "route =")),
        &["obstacles[2].route", "at least 2 points, found 1"],
    );
    assert!(matches!(e, WorldError::BadMotion { .. }), "{e:?}");
}

#[test]
fn route_outside_the_bounds() {
    let text = dynamic_base().replace("[30.0, 25.0]]", "[30.0, 55.0]]");
    let e = expect_err(
        &text,
        Some(line_of(&text, "route =")),
        &["obstacles[2].route[1]", "[30, 55]", "outside the bounds"],
    );
    assert!(matches!(e, WorldError::BadMotion { .. }), "{e:?}");
}

#[test]
fn route_without_speed_and_speed_without_route() {
    let text = dynamic_base().replace("speed = 0.5\n", "");
    let e = expect_err(
        &text,
        Some(line_of(&text, "route =")),
        &["missing field \"obstacles[2].speed\""],
    );
    assert!(matches!(e, WorldError::MissingField { .. }), "{e:?}");
    let text = dynamic_base().replace("route = [[30.0, 5.0], [30.0, 25.0]]\n", "");
    let e = expect_err(
        &text,
        Some(line_of(&text, "speed = 0.5")),
        &["obstacles[2].speed", "without a route"],
    );
    assert!(matches!(e, WorldError::BadMotion { .. }), "{e:?}");
}

#[test]
fn route_speed_not_positive() {
    let text = dynamic_base().replace("speed = 0.5", "speed = 0");
    let e = expect_err(
        &text,
        Some(line_of(&text, "speed = 0\n")),
        &["obstacles[2].speed must be > 0"],
    );
    assert!(matches!(e, WorldError::OutOfRange { .. }), "{e:?}");
}

#[test]
fn present_that_ends_before_it_starts_or_starts_before_zero() {
    let text = dynamic_base().replace("present = [0.0, 60.0]", "present = [60.0, 60.0]");
    let e = expect_err(
        &text,
        Some(line_of(&text, "present =")),
        &["obstacles[3].present", "t0 < t1"],
    );
    assert!(matches!(e, WorldError::BadMotion { .. }), "{e:?}");
    let text = dynamic_base().replace("present = [0.0, 60.0]", "present = [-1.0]");
    let e = expect_err(
        &text,
        Some(line_of(&text, "present =")),
        &["obstacles[3].present[0] must be >= 0"],
    );
    assert!(matches!(e, WorldError::OutOfRange { .. }), "{e:?}");
    let text = dynamic_base().replace("present = [0.0, 60.0]", "present = [1.0, 2.0, 3.0]");
    let e = expect_err(
        &text,
        Some(line_of(&text, "present =")),
        &["obstacles[3].present", "found 3 values"],
    );
    assert!(matches!(e, WorldError::BadMotion { .. }), "{e:?}");
    let text = dynamic_base().replace("present = [0.0, 60.0]", "present = [0.0, inf]");
    let e = expect_err(
        &text,
        Some(line_of(&text, "present =")),
        &["obstacles[3].present[1] must be a finite number"],
    );
    assert!(matches!(e, WorldError::NotFinite { .. }), "{e:?}");
    let text = dynamic_base().replace("present = [0.0, 60.0]", "present = 5.0");
    let e = expect_err(
        &text,
        Some(line_of(&text, "present =")),
        &["obstacles[3].present must be an array"],
    );
    assert!(matches!(e, WorldError::WrongType { .. }), "{e:?}");
}

#[test]
fn sensor_cell_and_noise_ranges() {
    let text = with("speed = 1.0\n", "speed = 1.0\nsensor_cell = 0\n");
    let e = expect_err(
        &text,
        Some(line_of(&text, "sensor_cell")),
        &["robot.sensor_cell must be > 0"],
    );
    assert!(matches!(e, WorldError::OutOfRange { .. }), "{e:?}");
    let text = with("speed = 1.0\n", "speed = 1.0\nsensor_noise = -0.1\n");
    let e = expect_err(
        &text,
        Some(line_of(&text, "sensor_noise")),
        &["robot.sensor_noise must be >= 0"],
    );
    assert!(matches!(e, WorldError::OutOfRange { .. }), "{e:?}");
}
