//! TOML syntax.

use super::support::*;

#[test]
fn broken_toml() {
    let text = with("radius = 0.5", "radius = ");
    let e = expect_err(&text, Some(line_of(&text, "radius =")), &["invalid toml"]);
    assert!(matches!(e, WorldError::Syntax { .. }), "{e:?}");
}

#[test]
fn duplicate_key_is_a_syntax_error() {
    let text = with("speed = 1.0", "speed = 1.0\nspeed = 2.0");
    let e = expect_err(&text, Some(line_of(&text, "speed = 2.0")), &["duplicate key"]);
    assert!(matches!(e, WorldError::Syntax { .. }), "{e:?}");
}

#[test]
fn unclosed_array_is_a_syntax_error() {
    let text = with("at = [45.0, 45.0]", "at = [45.0, 45.0");
    let e = expect_err(&text, None, &["invalid toml"]);
    assert!(matches!(e, WorldError::Syntax { .. }), "{e:?}");
}

// ---- Unknown and missing fields ----------------------------------------------------------------------

#[test]
fn unknown_field_with_suggestion() {
    let text = with("radius = 0.5", "radiu = 0.5");
    let e = expect_err(
        &text,
        Some(8),
        &["unknown field \"radiu\" in [robot]; did you mean \"radius\"?"],
    );
    assert!(
        matches!(&e, WorldError::UnknownField { suggestion: Some(s), .. } if *s == "radius"),
        "{e:?}"
    );
    assert_eq!(
        e.to_string(),
        "world.toml:8:1: unknown field \"radiu\" in [robot]; did you mean \"radius\"?"
    );
}

#[test]
fn unknown_top_level_section_with_suggestion() {
    let text = with("[mission]", "[missions]");
    let e = expect_err(
        &text,
        Some(line_of(&text, "[missions]")),
        &["unknown field \"missions\"", "\"mission\""],
    );
    assert!(matches!(e, WorldError::UnknownField { .. }), "{e:?}");
}

#[test]
fn unknown_field_without_a_close_name_lists_the_allowed_ones() {
    let text = with("name = \"base\"", "name = \"base\"\ncolour = \"red\"");
    let e = expect_err(
        &text,
        Some(line_of(&text, "colour")),
        &["\"colour\" in landmarks[0]", "\"name\", \"at\" and \"tasks\""],
    );
    assert!(matches!(e, WorldError::UnknownField { suggestion: None, .. }), "{e:?}");
}

#[test]
fn key_of_another_shape_is_unknown() {
    let text = with("max = [20.0, 20.0]", "max = [20.0, 20.0]\nradius = 2.0");
    let e = expect_err(
        &text,
        Some(line_of(&text, "radius = 2.0")),
        &["unknown field \"radius\" in obstacles[0]"],
    );
    assert!(matches!(e, WorldError::UnknownField { .. }), "{e:?}");
}

#[test]
fn missing_mission() {
    let text = BASE[..BASE.find("[mission]").unwrap()].to_string();
    let e = expect_err(&text, None, &["missing field \"mission\""]);
    assert!(
        matches!(&e, WorldError::MissingField { field, .. } if field == "mission"),
        "{e:?}"
    );
}

#[test]
fn missing_mission_start() {
    let text = with("start = \"base\"\n", "");
    let e = expect_err(
        &text,
        Some(line_of(&text, "[mission]")),
        &["missing field \"mission.start\""],
    );
    assert!(matches!(e, WorldError::MissingField { .. }), "{e:?}");
}

#[test]
fn missing_landmark_position() {
    let text = with("at = [45.0, 45.0]\n", "");
    let e = expect_err(
        &text,
        Some(line_of(&text, "[[landmarks]]\nname = \"shelf-a\"")),
        &["\"landmarks[1].at\""],
    );
    assert!(matches!(e, WorldError::MissingField { .. }), "{e:?}");
}

#[test]
fn missing_bounds_without_occupancy() {
    let text = with("[bounds]\nmin = [0.0, 0.0]\nmax = [50.0, 50.0]\n", "");
    let e = expect_err(&text, None, &["missing field \"bounds\"", "occupancy"]);
    assert!(matches!(e, WorldError::MissingField { .. }), "{e:?}");
}

#[test]
fn missing_shape() {
    let text = with("shape = \"circle\"\n", "");
    let e = expect_err(&text, Some(line_of(&text, "center") - 1), &["\"obstacles[1].shape\""]);
    assert!(matches!(e, WorldError::MissingField { .. }), "{e:?}");
}
