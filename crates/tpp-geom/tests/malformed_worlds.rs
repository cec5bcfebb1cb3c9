//! A catalogue of malformed worlds, each with the error it must give: the variant, the file, the field,
//! the line where TOML gives one, and the key words of the message. Plus the positive cases: the world of
//! `CONTRACTS.md` section 1 parses with the right values and defaults.

use std::path::{Path, PathBuf};

use tpp_geom::io::{load_world, parse_world, WorldError};
use tpp_geom::{point, ObstacleSource, Shape};

/// A valid world; the cases below break one thing in it.
const BASE: &str = r#"name = "test"

[bounds]
min = [0.0, 0.0]
max = [50.0, 50.0]

[robot]
radius = 0.5
speed = 1.0

[cost]
w_a = 1.0
w_b = 1.0
resolution = 0.5

[planner]
seed = 7
eta_a = 0.03

[[obstacles]]
shape = "rect"
min = [10.0, 10.0]
max = [20.0, 20.0]

[[obstacles]]
shape = "circle"
center = [35.0, 35.0]
radius = 3.0

[[obstacles]]
shape = "polygon"
points = [[30.0, 5.0], [40.0, 5.0], [35.0, 12.0]]
known = false

[[landmarks]]
name = "base"
at = [5.0, 5.0]

[[landmarks]]
name = "shelf-a"
at = [45.0, 45.0]
tasks = ["pick"]

[mission]
start = "base"
goal = "base"
"#;

/// The world file of `CONTRACTS.md` section 1, verbatim.
const CONTRACT_EXAMPLE: &str = r#"name = "warehouse"                    # optional; defaults to the file stem

[bounds]                              # required unless an occupancy map gives the extent
min = [0.0, 0.0]
max = [100.0, 100.0]

[robot]                               # optional section; these are the defaults
radius = 0.5                          # disc robot
speed = 1.0                           # m/s, used by the simulator
sensor_range = 30.0                   # laser range, m
sensor_rays = 360                     # beams per scan

[cost]                                # eq. (1) of the paper; optional section, these are the defaults
w_a = 1.0                             # weight of the integral cost c
w_b = 1.0                             # weight of length
resolution = 0.5                      # sampling step for eq. (1), see below

[planner]                             # optional; command-line flags override
seed = 1
eta_a = 0.03                          # anytime improvement threshold, eq. (2)
eta_d = 0.05                          # dynamic re-planning threshold, eq. (3)

[[obstacles]]                         # any number; shape is rect, circle or polygon
shape = "rect"                        # axis-aligned box
min = [10.0, 10.0]
max = [20.0, 15.0]

[[obstacles]]
shape = "circle"
center = [40.0, 40.0]
radius = 3.0

[[obstacles]]
shape = "polygon"                     # simple polygon, convex or concave (not self-intersecting), >= 3 points, either winding
points = [[50.0, 50.0], [60.0, 50.0], [55.0, 60.0]]
known = false                         # default true; false = not on the robot's map, found by its sensor while executing

[[occupancy]]                         # optional, any number: a ROS map_server map (YAML + PGM/PNG image)
map = "maps/office.yaml"              # path relative to the world file
known = true                          # default true

[[landmarks]]                         # at least one
name = "base"
at = [5.0, 5.0]

[[landmarks]]
name = "shelf-a"
at = [80.0, 20.0]
tasks = ["pick"]                      # optional; each name is one action to perform at this landmark

[mission]
start = "base"                        # required: the landmark where the robot starts
goal = "base"                         # optional: where it must end; absent = it may end anywhere
"#;

fn parse(text: &str) -> Result<tpp_geom::World, WorldError> {
    parse_world(text, Path::new("world.toml"))
}

/// `BASE` with `from` replaced by `to` (which must occur exactly once).
fn with(from: &str, to: &str) -> String {
    assert_eq!(BASE.matches(from).count(), 1, "{from:?} must occur once in BASE");
    BASE.replacen(from, to, 1)
}

/// The 1-based line of the first occurrence of `needle` in `text`.
fn line_of(text: &str, needle: &str) -> u32 {
    let at = text
        .find(needle)
        .unwrap_or_else(|| panic!("{needle:?} not in the text"));
    (text[..at].matches('\n').count() + 1) as u32
}

/// Parses `text`, expects an error, and checks the rules every message follows: it starts with the file
/// (and `:LINE:` when `line` is given), is one line, starts lowercase after the place, has no final
/// period, and contains every one of `parts`.
fn expect_err(text: &str, line: Option<u32>, parts: &[&str]) -> WorldError {
    let e = parse(text).expect_err("the world must be rejected");
    check_message(&e, "world.toml", line, parts);
    e
}

fn check_message(e: &WorldError, file: &str, line: Option<u32>, parts: &[&str]) {
    let m = e.to_string();
    let place = match line {
        Some(l) => {
            assert_eq!(e.place().line(), Some(l), "line of {m:?}");
            format!("{file}:{l}:")
        }
        None => format!("{file}:"),
    };
    let at = m.find(&place).unwrap_or_else(|| panic!("{m:?} must name {place:?}"));
    assert!(
        m[..at].is_empty() || m[..at].ends_with('/'),
        "{m:?} must start with the file"
    );
    let rest = m[at + place.len()..].trim_start_matches(|c: char| c.is_ascii_digit() || c == ':');
    let rest = rest
        .strip_prefix(' ')
        .unwrap_or_else(|| panic!("{m:?}: a space after the place"));
    assert!(
        rest.chars().next().is_some_and(|c| !c.is_uppercase()),
        "{m:?} must start lowercase"
    );
    assert!(!m.contains('\n'), "{m:?} must be one line");
    assert!(!m.ends_with('.'), "{m:?} must not end in a period");
    for p in parts {
        assert!(m.contains(p), "{m:?} must contain {p:?}");
    }
}

// ---- Positive cases ----------------------------------------------------------------------------------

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

// ---- TOML syntax -------------------------------------------------------------------------------------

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

// ---- Wrong types -------------------------------------------------------------------------------------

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

// ---- Boxes and polygons ------------------------------------------------------------------------------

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

// ---- Files and occupancy maps ------------------------------------------------------------------------

fn world_with_map(dir: &Path, map_entry: &str) -> PathBuf {
    let text = with(
        "[[landmarks]]\nname = \"base\"",
        &format!("{map_entry}\n[[landmarks]]\nname = \"base\""),
    );
    let path = dir.join("world.toml");
    std::fs::write(&path, text).unwrap();
    path
}

const YAML: &str =
    "image: m.pgm\nresolution: 0.5\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";

#[test]
fn missing_world_file() {
    let e = load_world(Path::new("no/such/world.toml")).unwrap_err();
    assert!(matches!(e, WorldError::Read { .. }), "{e:?}");
    check_message(
        &e,
        "no/such/world.toml",
        None,
        &["cannot read the world file", "no such file"],
    );
}

#[test]
fn world_file_not_utf8() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("world.toml");
    std::fs::write(&path, b"name = \"\xff\"\n").unwrap();
    let e = load_world(&path).unwrap_err();
    assert!(matches!(e, WorldError::Syntax { .. }), "{e:?}");
    check_message(&e, "world.toml", None, &["not UTF-8", "line 1"]);
}

#[test]
fn occupancy_yaml_missing() {
    let dir = tempfile::tempdir().unwrap();
    let path = world_with_map(dir.path(), "[[occupancy]]\nmap = \"maps/none.yaml\"");
    let e = load_world(&path).unwrap_err();
    let line = line_of(&std::fs::read_to_string(&path).unwrap(), "map = ");
    check_message(
        &e,
        "world.toml",
        Some(line),
        &["occupancy[0]: ", "maps/none.yaml: cannot read the file"],
    );
    assert!(matches!(e, WorldError::Occupancy { index: 0, .. }), "{e:?}");
}

#[test]
fn occupancy_yaml_unreadable() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("m.yaml"), "image: [unclosed\n").unwrap();
    let path = world_with_map(dir.path(), "[[occupancy]]\nmap = \"m.yaml\"");
    let e = load_world(&path).unwrap_err();
    check_message(&e, "world.toml", None, &["occupancy[0]", "m.yaml", "invalid yaml"]);
    assert!(matches!(e, WorldError::Occupancy { .. }), "{e:?}");
}

#[test]
fn occupancy_yaml_without_resolution() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("m.yaml"), YAML.replace("resolution: 0.5\n", "")).unwrap();
    let path = world_with_map(dir.path(), "[[occupancy]]\nmap = \"m.yaml\"");
    let e = load_world(&path).unwrap_err();
    check_message(&e, "world.toml", None, &["m.yaml: missing key \"resolution\""]);
}

#[test]
fn occupancy_pointing_at_a_bad_image() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("m.yaml"), YAML).unwrap();
    std::fs::write(dir.path().join("m.pgm"), b"GIF89a not a map").unwrap();
    let path = world_with_map(dir.path(), "[[occupancy]]\nmap = \"m.yaml\"");
    let e = load_world(&path).unwrap_err();
    check_message(
        &e,
        "world.toml",
        None,
        &["occupancy[0]", "m.pgm: not a PGM, PPM or PNG image"],
    );
    // A truncated PGM is bad too.
    std::fs::write(dir.path().join("m.pgm"), b"P5 4 4 255\n\x00\x00").unwrap();
    let e = load_world(&path).unwrap_err();
    check_message(&e, "world.toml", None, &["m.pgm: the pixel data is truncated"]);
}

#[test]
fn occupancy_pointing_at_a_missing_image() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("m.yaml"), YAML).unwrap();
    let path = world_with_map(dir.path(), "[[occupancy]]\nmap = \"m.yaml\"");
    let e = load_world(&path).unwrap_err();
    check_message(&e, "world.toml", None, &["m.pgm: cannot read the file"]);
}

#[test]
fn occupancy_with_unknown_semantics() {
    let dir = tempfile::tempdir().unwrap();
    let path = world_with_map(dir.path(), "[[occupancy]]\nmap = \"m.yaml\"\nsemantics = \"nav3\"");
    let e = load_world(&path).unwrap_err();
    check_message(
        &e,
        "world.toml",
        None,
        &[
            "occupancy[0].semantics is \"nav3\"",
            "\"ros1\", \"nav2\" or \"nav2-2025\"",
        ],
    );
    assert!(matches!(e, WorldError::BadChoice { .. }), "{e:?}");
}

#[test]
fn landmark_on_an_occupied_map_cell() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("m.yaml"), YAML).unwrap();
    // 4 x 4 cells of 0.5 m: only the bottom-left cell (image row 3, column 0) is occupied.
    std::fs::write(
        dir.path().join("m.pgm"),
        b"P2 4 4 255\n254 254 254 254\n254 254 254 254\n254 254 254 254\n0 254 254 254\n",
    )
    .unwrap();
    let text = std::fs::read_to_string(world_with_map(dir.path(), "[[occupancy]]\nmap = \"m.yaml\"")).unwrap();
    let text = text
        .replace("at = [5.0, 5.0]", "at = [0.25, 0.25]")
        .replace("min = [0.0, 0.0]", "min = [-5.0, -5.0]");
    let e = parse_world(&text, &dir.path().join("world.toml")).unwrap_err();
    check_message(
        &e,
        "world.toml",
        None,
        &["inside an occupied cell of occupancy[0] (\"m.yaml\")"],
    );
}

// ---- No panic on any input ---------------------------------------------------------------------------

mod never_panics {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]

        /// Cutting, repeating or replacing a slice of a valid world gives a world or a one-line error.
        #[test]
        fn mutated_worlds(start in 0usize..BASE.len(), len in 0usize..40, insert in "[\\[\\]a-z0-9=\".,\\n -]{0,12}") {
            let start = (0..=start).rev().find(|&i| BASE.is_char_boundary(i)).unwrap_or(0);
            let end = (start + len).min(BASE.len());
            let end = (end..=BASE.len()).find(|&i| BASE.is_char_boundary(i)).unwrap_or(BASE.len());
            let text = format!("{}{}{}", &BASE[..start], insert, &BASE[end..]);
            if let Err(e) = parse(&text) {
                let m = e.to_string();
                prop_assert!(m.starts_with("world.toml"), "{}", m);
                prop_assert!(!m.contains('\n'), "{}", m);
            }
        }

        /// Arbitrary numbers in every numeric field.
        #[test]
        fn any_numbers(x in proptest::num::f64::ANY, k in any::<i64>()) {
            let lit = if x.is_nan() { "nan".to_string() } else if x.is_infinite() { format!("{}inf", if x > 0.0 { "+" } else { "-" }) } else { format!("{x:?}") };
            for field in ["radius = 0.5", "speed = 1.0", "w_a = 1.0", "resolution = 0.5", "eta_a = 0.03", "radius = 3.0"] {
                let key = field.split(" = ").next().unwrap();
                let _ = parse(&with(field, &format!("{key} = {lit}")));
                let _ = parse(&with(field, &format!("{key} = {k}")));
            }
            let _ = parse(&with("seed = 7", &format!("seed = {k}")));
            let _ = parse(&with("seed = 7", &format!("seed = {lit}")));
            let _ = parse(&with("at = [5.0, 5.0]", &format!("at = [{lit}, {k}]")));
        }
    }
}

// ---- Moving and transient obstacles, sensor cells and noise ------------------------------------------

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
