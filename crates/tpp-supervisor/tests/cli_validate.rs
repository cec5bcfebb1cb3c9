//! `da-tpp validate WORLD`, run as a process: a good world exits 0 with one summary line on stdout; a bad
//! one exits 2 with one sentence on stderr and nothing on stdout; never a panic (exit 101).

use std::path::Path;
use std::process::{Command, Output};

const GOOD: &str = r#"name = "warehouse"

[bounds]
min = [0.0, 0.0]
max = [100.0, 100.0]

[[obstacles]]
shape = "rect"
min = [10.0, 10.0]
max = [20.0, 15.0]

[[obstacles]]
shape = "circle"
center = [40.0, 40.0]
radius = 3.0
known = false

[[landmarks]]
name = "base"
at = [5.0, 5.0]

[[landmarks]]
name = "shelf-a"
at = [80.0, 20.0]
tasks = ["pick", "scan"]

[mission]
start = "base"
goal = "base"
"#;

fn validate(path: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_da-tpp"))
        .arg("validate")
        .arg(path)
        .output()
        .expect("the binary runs")
}

fn write(dir: &Path, name: &str, text: &str) -> std::path::PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn good_world_prints_one_summary_line() {
    let dir = tempfile::tempdir().unwrap();
    let out = validate(&write(dir.path(), "good.toml", GOOD));
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert_eq!(stdout.lines().count(), 1, "{stdout:?}");
    assert!(stdout.ends_with('\n'));
    assert_eq!(
        stdout.trim_end(),
        "warehouse: bounds [0, 100] x [0, 100] (100 x 100 m), 2 obstacles (1 known, 1 unknown), 2 landmarks, \
         2 tasks, start \"base\", goal \"base\""
    );
    assert!(out.stderr.is_empty());
}

#[test]
fn bad_worlds_exit_2_with_one_line_on_stderr() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        (
            "typo.toml",
            GOOD.replace("radius = 3.0", "radiu = 3.0"),
            "typo.toml:15:1: unknown field \"radiu\" in obstacles[1]",
        ),
        (
            "syntax.toml",
            GOOD.replace("max = [20.0, 15.0]", "max = [20.0, 15.0"),
            "syntax.toml:",
        ),
        (
            "nan.toml",
            GOOD.replace("radius = 3.0", "radius = nan"),
            "must be a finite number, found nan",
        ),
        (
            "outside.toml",
            GOOD.replace("at = [80.0, 20.0]", "at = [180.0, 20.0]"),
            "is outside the bounds",
        ),
        (
            "start.toml",
            GOOD.replace("start = \"base\"", "start = \"nowhere\""),
            "mission.start is \"nowhere\"",
        ),
        (
            "blocked.toml",
            GOOD.replace("at = [5.0, 5.0]", "at = [15.0, 12.0]"),
            "inside obstacles[0] (rect)",
        ),
        ("empty.toml", String::new(), "missing field \"mission\""),
        (
            "map.toml",
            format!("{GOOD}\n[[occupancy]]\nmap = \"nowhere.yaml\"\n"),
            "occupancy[0]: ",
        ),
    ];
    for (name, text, needle) in cases {
        let out = validate(&write(dir.path(), name, &text));
        assert_eq!(out.status.code(), Some(2), "{name}: {out:?}");
        assert!(out.stdout.is_empty(), "{name}: nothing on stdout");
        let stderr = String::from_utf8(out.stderr).unwrap();
        assert_eq!(stderr.lines().count(), 1, "{name}: {stderr:?}");
        assert!(stderr.starts_with("da-tpp: "), "{name}: {stderr:?}");
        assert!(stderr.contains(needle), "{name}: {stderr:?} must contain {needle:?}");
    }
}

#[test]
fn missing_and_unreadable_files_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    for path in [dir.path().join("missing.toml"), dir.path().to_path_buf()] {
        let out = validate(&path);
        assert_eq!(out.status.code(), Some(2), "{out:?}");
        let stderr = String::from_utf8(out.stderr).unwrap();
        assert_eq!(stderr.lines().count(), 1, "{stderr:?}");
        assert!(stderr.contains("cannot read the world file"), "{stderr:?}");
    }
    let binary = write(dir.path(), "binary.toml", "");
    std::fs::write(&binary, [0xffu8, 0xfe, 0x00, 0x12]).unwrap();
    let out = validate(&binary);
    assert_eq!(out.status.code(), Some(2), "{out:?}");
}

#[test]
fn garbage_never_panics() {
    let dir = tempfile::tempdir().unwrap();
    let garbage = [
        "[[[",
        "mission = 3",
        "landmarks = [1, 2]",
        "[mission]\nstart = 1",
        "[bounds]\nmin = [\"a\", 0]\nmax = [1, 1]",
        "[robot]\nsensor_rays = 1e300",
        "[planner]\nseed = 999999999999999999999999999999999",
        "[[obstacles]]\nshape = \"polygon\"\npoints = []",
        "[[occupancy]]\nmap = \"\"",
        "[[occupancy]]\nmap = \".\"",
        "\u{0}\u{1}\u{2}",
    ];
    for (k, text) in garbage.iter().enumerate() {
        let out = validate(&write(dir.path(), &format!("g{k}.toml"), text));
        assert_eq!(out.status.code(), Some(2), "{text:?}: {out:?}");
        assert_eq!(String::from_utf8(out.stderr).unwrap().lines().count(), 1, "{text:?}");
    }
}

#[test]
fn missing_argument_is_bad_input() {
    let out = Command::new(env!("CARGO_BIN_EXE_da-tpp"))
        .arg("validate")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2), "{out:?}");
}
