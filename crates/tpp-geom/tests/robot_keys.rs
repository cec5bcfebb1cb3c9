//! `robot.scan_rate` and `robot.braking` (CONTRACTS.md section 1): parsed, defaulted and range-checked.

use std::path::Path;

fn world(robot: &str) -> Result<tpp_geom::World, String> {
    let text = format!(
        "[bounds]\nmin = [0.0, 0.0]\nmax = [10.0, 10.0]\n[robot]\n{robot}\n[[landmarks]]\nname = \"a\"\nat = [2.0, 2.0]\n\
         [mission]\nstart = \"a\"\n"
    );
    tpp_geom::parse_world(&text, Path::new("w.toml")).map_err(|e| e.to_string())
}

#[test]
fn scan_rate_and_braking_parse_with_defaults() {
    let w = world("radius = 0.5").unwrap();
    assert_eq!((w.robot.scan_rate, w.robot.braking), (5.0, 1.0));
    let w = world("scan_rate = 100\nbraking = 2.5").unwrap();
    assert_eq!((w.robot.scan_rate, w.robot.braking), (100.0, 2.5));
}

#[test]
fn bad_scan_rate_or_braking_names_the_field() {
    for (text, field) in [
        ("scan_rate = 0", "robot.scan_rate"),
        ("scan_rate = 100.5", "robot.scan_rate"),
        ("scan_rate = -1", "robot.scan_rate"),
        ("braking = 0", "robot.braking"),
        ("braking = -2", "robot.braking"),
    ] {
        let err = world(text).unwrap_err();
        assert!(err.contains(field), "{text}: {err}");
    }
}
