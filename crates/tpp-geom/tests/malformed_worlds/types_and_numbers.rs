//! Wrong types.

use super::support::*;

#[test]
fn string_where_a_number_is_expected() {
    let text = with("radius = 0.5", "radius = \"big\"");
    let e = expect_err(
        &text,
        Some(8),
        &["robot.radius must be a number, found the string \"big\""],
    );
    assert!(matches!(e, WorldError::WrongType { .. }), "{e:?}");
}

#[test]
fn point_with_one_coordinate() {
    let text = with("at = [5.0, 5.0]", "at = [5.0]");
    let e = expect_err(
        &text,
        Some(line_of(&text, "at = [5.0]")),
        &["landmarks[0].at must be an [x, y] pair"],
    );
    assert!(matches!(e, WorldError::WrongType { .. }), "{e:?}");
}

#[test]
fn section_that_is_not_a_table() {
    let text =
        with("[robot]\nradius = 0.5\nspeed = 1.0\n", "").replacen("name = \"test\"", "name = \"test\"\nrobot = 5", 1);
    let e = expect_err(&text, Some(line_of(&text, "robot = 5")), &["robot must be a table"]);
    assert!(matches!(e, WorldError::WrongType { .. }), "{e:?}");
}

#[test]
fn single_table_where_an_array_of_tables_is_expected() {
    let text = BASE.replacen("[[landmarks]]\nname = \"base\"", "[landmarks]\nname = \"base\"", 1);
    let text = text.replacen(
        "[[landmarks]]\nname = \"shelf-a\"\nat = [45.0, 45.0]\ntasks = [\"pick\"]\n",
        "",
        1,
    );
    let e = expect_err(
        &text,
        Some(line_of(&text, "[landmarks]")),
        &["landmarks must be an array of tables"],
    );
    assert!(matches!(e, WorldError::WrongType { .. }), "{e:?}");
}

#[test]
fn boolean_known_given_as_string() {
    let text = with("known = false", "known = \"no\"");
    let e = expect_err(
        &text,
        Some(line_of(&text, "known")),
        &["obstacles[2].known must be true or false"],
    );
    assert!(matches!(e, WorldError::WrongType { .. }), "{e:?}");
}

#[test]
fn fractional_sensor_rays() {
    let text = with("speed = 1.0", "speed = 1.0\nsensor_rays = 2.5");
    let e = expect_err(
        &text,
        Some(line_of(&text, "sensor_rays")),
        &["robot.sensor_rays must be a whole number, found 2.5"],
    );
    assert!(matches!(e, WorldError::WrongType { .. }), "{e:?}");
}

#[test]
fn zero_and_negative_sensor_rays() {
    for v in ["0", "-3", "99999999999"] {
        let text = with("speed = 1.0", &format!("speed = 1.0\nsensor_rays = {v}"));
        let e = expect_err(
            &text,
            Some(line_of(&text, "sensor_rays")),
            &["robot.sensor_rays must be a whole number in [1,", v],
        );
        assert!(matches!(e, WorldError::OutOfRange { .. }), "{e:?}");
    }
}

#[test]
fn negative_seed() {
    let text = with("seed = 7", "seed = -1");
    let e = expect_err(&text, Some(line_of(&text, "seed")), &["planner.seed", "found -1"]);
    assert!(matches!(e, WorldError::OutOfRange { .. }), "{e:?}");
}

#[test]
fn date_time_where_a_number_is_expected() {
    let text = with("eta_a = 0.03", "eta_a = 1979-05-27");
    let e = expect_err(
        &text,
        Some(line_of(&text, "eta_a")),
        &["planner.eta_a must be a number, found the date-time"],
    );
    assert!(matches!(e, WorldError::WrongType { .. }), "{e:?}");
}

// ---- Numbers: finite, bounded, in range --------------------------------------------------------------

#[test]
fn nan_speed() {
    let text = with("speed = 1.0", "speed = nan");
    let e = expect_err(
        &text,
        Some(line_of(&text, "speed")),
        &["robot.speed must be a finite number, found nan"],
    );
    assert!(matches!(e, WorldError::NotFinite { .. }), "{e:?}");
}

#[test]
fn infinite_coordinate() {
    let text = with("max = [50.0, 50.0]", "max = [50.0, -inf]");
    let e = expect_err(
        &text,
        Some(line_of(&text, "-inf")),
        &["bounds.max[1] must be a finite number, found -inf"],
    );
    assert!(matches!(e, WorldError::NotFinite { .. }), "{e:?}");
}

#[test]
fn overflowing_float_literal() {
    let text = with("radius = 3.0", "radius = 1e400");
    let e = expect_err(&text, Some(line_of(&text, "1e400")), &["obstacles[1].radius", "1e400"]);
    assert!(matches!(e, WorldError::NotFinite { .. }), "{e:?}");
}

#[test]
fn absurdly_large_coordinate() {
    let text = with("center = [35.0, 35.0]", "center = [35.0, 1e7]");
    let e = expect_err(
        &text,
        Some(line_of(&text, "1e7")),
        &["obstacles[1].center[1] must be within 1e6 in magnitude, found 1e7"],
    );
    assert!(matches!(e, WorldError::OutOfRange { .. }), "{e:?}");
}

#[test]
fn zero_and_negative_robot_radius() {
    for v in ["0.0", "-0.5", "0"] {
        let text = with("radius = 0.5", &format!("radius = {v}"));
        let e = expect_err(&text, Some(8), &["robot.radius must be > 0", v]);
        assert!(matches!(e, WorldError::OutOfRange { .. }), "{e:?}");
    }
}

#[test]
fn negative_circle_radius() {
    let text = with("radius = 3.0", "radius = -3.0");
    let e = expect_err(
        &text,
        Some(line_of(&text, "-3.0")),
        &["obstacles[1].radius must be > 0, found -3.0"],
    );
    assert!(matches!(e, WorldError::OutOfRange { .. }), "{e:?}");
}

#[test]
fn resolution_not_positive() {
    for v in ["0.0", "-1"] {
        let text = with("resolution = 0.5", &format!("resolution = {v}"));
        let e = expect_err(
            &text,
            Some(line_of(&text, "resolution")),
            &["cost.resolution must be > 0"],
        );
        assert!(matches!(e, WorldError::OutOfRange { .. }), "{e:?}");
    }
}

#[test]
fn negative_weight() {
    let text = with("w_b = 1.0", "w_b = -0.1");
    let e = expect_err(
        &text,
        Some(line_of(&text, "w_b")),
        &["cost.w_b must be >= 0, found -0.1"],
    );
    assert!(matches!(e, WorldError::OutOfRange { .. }), "{e:?}");
}

#[test]
fn both_weights_zero() {
    let text = with("w_a = 1.0\nw_b = 1.0", "w_a = 0.0\nw_b = 0");
    let e = expect_err(
        &text,
        Some(line_of(&text, "[cost]")),
        &["cost.w_a and cost.w_b are both 0"],
    );
    assert!(matches!(e, WorldError::ZeroWeights { .. }), "{e:?}");
}

#[test]
fn eta_outside_unit_interval() {
    for v in ["1.0", "-0.01", "3"] {
        let text = with("eta_a = 0.03", &format!("eta_a = {v}"));
        let e = expect_err(
            &text,
            Some(line_of(&text, "eta_a")),
            &["planner.eta_a must be in [0, 1)"],
        );
        assert!(matches!(e, WorldError::OutOfRange { .. }), "{e:?}");
    }
}
