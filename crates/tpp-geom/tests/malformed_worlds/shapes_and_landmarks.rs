//! Boxes and polygons.

use super::support::*;

#[test]
fn bounds_min_above_max() {
    let text = with("min = [0.0, 0.0]", "min = [60.0, 0.0]");
    let e = expect_err(&text, Some(3), &["bounds min [60, 0] is not below max [50, 50] in x"]);
    assert!(matches!(e, WorldError::EmptyBox { axis: 'x', .. }), "{e:?}");
}

#[test]
fn bounds_of_zero_height() {
    let text = with("min = [0.0, 0.0]", "min = [0.0, 50.0]");
    let e = expect_err(&text, Some(3), &["in y"]);
    assert!(matches!(e, WorldError::EmptyBox { axis: 'y', .. }), "{e:?}");
}

#[test]
fn rect_obstacle_min_above_max() {
    let text = with("min = [10.0, 10.0]", "min = [10.0, 30.0]");
    let e = expect_err(
        &text,
        Some(line_of(&text, "shape = \"rect\"") - 1),
        &["obstacles[0] min [10, 30] is not below max [20, 20] in y"],
    );
    assert!(matches!(e, WorldError::EmptyBox { .. }), "{e:?}");
}

#[test]
fn polygon_with_two_points() {
    let text = with(
        "points = [[30.0, 5.0], [40.0, 5.0], [35.0, 12.0]]",
        "points = [[30.0, 5.0], [40.0, 5.0]]",
    );
    let e = expect_err(
        &text,
        Some(line_of(&text, "points")),
        &["obstacles[2].points is not a simple polygon", "needs at least 3"],
    );
    assert!(matches!(e, WorldError::BadPolygon { .. }), "{e:?}");
}

#[test]
fn self_intersecting_polygon() {
    let text = with(
        "points = [[30.0, 5.0], [40.0, 5.0], [35.0, 12.0]]",
        "points = [[30.0, 5.0], [40.0, 12.0], [40.0, 5.0], [30.0, 12.0]]",
    );
    let e = expect_err(
        &text,
        Some(line_of(&text, "points")),
        &["obstacles[2].points", "meets edge"],
    );
    assert!(matches!(e, WorldError::BadPolygon { .. }), "{e:?}");
}

#[test]
fn zero_area_polygon() {
    let text = with(
        "points = [[30.0, 5.0], [40.0, 5.0], [35.0, 12.0]]",
        "points = [[30.0, 5.0], [35.0, 5.0], [40.0, 5.0]]",
    );
    let e = expect_err(&text, Some(line_of(&text, "points")), &["enclose no area"]);
    assert!(matches!(e, WorldError::BadPolygon { .. }), "{e:?}");
}

#[test]
fn unknown_shape_name() {
    let text = with("shape = \"circle\"", "shape = \"circel\"");
    let e = expect_err(
        &text,
        Some(line_of(&text, "circel")),
        &["\"rect\", \"circle\" or \"polygon\"; did you mean \"circle\"?"],
    );
    assert!(matches!(e, WorldError::BadChoice { .. }), "{e:?}");
}

// ---- Landmarks ---------------------------------------------------------------------------------------

#[test]
fn landmark_outside_the_bounds() {
    let text = with("at = [45.0, 45.0]", "at = [60.0, 40.0]");
    let e = expect_err(&text, Some(line_of(&text, "[60.0")), &[]);
    assert!(matches!(e, WorldError::LandmarkOutside { index: 1, .. }), "{e:?}");
    let line = line_of(&text, "[60.0");
    assert_eq!(
        e.to_string(),
        format!("world.toml:{line}:6: landmarks[1] (\"shelf-a\") at [60, 40] is outside the bounds [0, 50] x [0, 50]")
    );
}

#[test]
fn landmark_inside_an_obstacle() {
    let text = with("at = [5.0, 5.0]", "at = [15.0, 15.0]");
    let e = expect_err(
        &text,
        Some(line_of(&text, "[15.0")),
        &["landmarks[0] (\"base\") at [15, 15] is inside obstacles[0] (rect)"],
    );
    assert!(matches!(e, WorldError::LandmarkNotFree { .. }), "{e:?}");
}

#[test]
fn landmark_inside_an_unknown_obstacle() {
    let text = with("at = [5.0, 5.0]", "at = [35.0, 7.0]");
    let e = expect_err(
        &text,
        Some(line_of(&text, "[35.0, 7.0]")),
        &["inside obstacles[2] (polygon, unknown)"],
    );
    assert!(matches!(e, WorldError::LandmarkNotFree { .. }), "{e:?}");
}

#[test]
fn landmark_closer_than_the_robot_radius_to_a_wall() {
    let text = with("at = [5.0, 5.0]", "at = [0.25, 5.0]");
    let e = expect_err(
        &text,
        Some(line_of(&text, "[0.25")),
        &["is 0.25 m from the wall, closer than the robot radius 0.5"],
    );
    assert!(matches!(e, WorldError::LandmarkNotFree { .. }), "{e:?}");
}

#[test]
fn landmark_on_the_boundary_is_not_free() {
    let text = with("at = [5.0, 5.0]", "at = [0.0, 5.0]");
    let e = expect_err(&text, None, &["is 0 m from the wall"]);
    assert!(matches!(e, WorldError::LandmarkNotFree { .. }), "{e:?}");
}

#[test]
fn landmark_closer_than_the_robot_radius_to_an_obstacle() {
    // The circle has radius 3 around (35, 35): (35, 38.25) is 0.25 m from it.
    let text = with("at = [45.0, 45.0]", "at = [35.0, 38.25]");
    let e = expect_err(
        &text,
        Some(line_of(&text, "38.25")),
        &["is 0.25 m from obstacles[1] (circle), closer than the robot radius 0.5"],
    );
    assert!(matches!(e, WorldError::LandmarkNotFree { .. }), "{e:?}");
}

#[test]
fn duplicate_landmark_names() {
    let text = with("name = \"shelf-a\"", "name = \"base\"");
    let e = expect_err(
        &text,
        Some(line_of(&text, "at = [45.0") - 1),
        &["landmarks[1] repeats the name \"base\" of landmarks[0]"],
    );
    assert!(
        matches!(e, WorldError::DuplicateLandmark { first: 0, index: 1, .. }),
        "{e:?}"
    );
}

#[test]
fn unknown_start() {
    let text = with("start = \"base\"", "start = \"bsae\"");
    let e = expect_err(
        &text,
        Some(line_of(&text, "start")),
        &["mission.start is \"bsae\", which is not a landmark; did you mean \"base\"?"],
    );
    assert!(matches!(e, WorldError::UnknownLandmark { .. }), "{e:?}");
}

#[test]
fn unknown_goal() {
    let text = with("goal = \"base\"", "goal = \"dock\"");
    let e = expect_err(
        &text,
        Some(line_of(&text, "goal")),
        &["mission.goal is \"dock\", which is not a landmark"],
    );
    assert!(
        matches!(&e, WorldError::UnknownLandmark { suggestion: None, .. }),
        "{e:?}"
    );
}

#[test]
fn no_landmarks() {
    let start = BASE.find("[[landmarks]]").unwrap();
    let end = BASE.find("[mission]").unwrap();
    let text = format!("{}{}", &BASE[..start], &BASE[end..]);
    let e = expect_err(&text, None, &["the world has no landmarks"]);
    assert!(matches!(e, WorldError::NoLandmarks { .. }), "{e:?}");
    let text = format!("landmarks = []\n{}{}", &BASE[..start], &BASE[end..]);
    let e = expect_err(&text, Some(1), &["no landmarks"]);
    assert!(matches!(e, WorldError::NoLandmarks { .. }), "{e:?}");
}

#[test]
fn empty_landmark_name() {
    let text = with("name = \"shelf-a\"", "name = \"  \"");
    let e = expect_err(&text, Some(line_of(&text, "\"  \"")), &["landmarks[1].name is empty"]);
    assert!(matches!(e, WorldError::EmptyName { .. }), "{e:?}");
}

/// "Tasks on nothing": a `tasks` entry that is not a list of non-empty strings, or the same task twice
/// at one landmark.
#[test]
fn tasks_on_nothing() {
    let text = with("tasks = [\"pick\"]", "tasks = \"pick\"");
    let e = expect_err(
        &text,
        Some(line_of(&text, "tasks")),
        &["landmarks[1].tasks must be an array of task names"],
    );
    assert!(matches!(e, WorldError::WrongType { .. }), "{e:?}");

    let text = with("tasks = [\"pick\"]", "tasks = [\"pick\", \"\"]");
    let e = expect_err(
        &text,
        Some(line_of(&text, "tasks")),
        &["landmarks[1].tasks[1] is empty"],
    );
    assert!(matches!(e, WorldError::EmptyName { .. }), "{e:?}");

    let text = with("tasks = [\"pick\"]", "tasks = [\"pick\", 3]");
    let e = expect_err(
        &text,
        Some(line_of(&text, "tasks")),
        &["landmarks[1].tasks[1] must be a string, found the integer 3"],
    );
    assert!(matches!(e, WorldError::WrongType { .. }), "{e:?}");

    let text = with("tasks = [\"pick\"]", "tasks = [\"pick\", \"drop\", \"pick\"]");
    let e = expect_err(
        &text,
        Some(line_of(&text, "tasks")),
        &["landmarks[1].tasks[2] repeats the task \"pick\" of landmark \"shelf-a\""],
    );
    assert!(matches!(e, WorldError::DuplicateTask { .. }), "{e:?}");
}

#[test]
fn empty_world_name() {
    let text = with("name = \"test\"", "name = \"\"");
    let e = expect_err(&text, Some(1), &["name is empty"]);
    assert!(matches!(e, WorldError::EmptyName { .. }), "{e:?}");
}
