//! `da-tpp paths` through the real binary (`CONTRACTS.md` section 6): the JSON shape, every unordered pair in
//! file order, paths that run between the landmarks, are valid and carry their section-1 cost, reproducible
//! output except the time fields, the table, and bad input.

use std::path::Path;
use std::process::{Command, Output};

use serde_json::Value;
use tpp_geom::{point, ObstacleSet, Point, Space};

/// A wall with a gap at the top, a disc, and four landmarks; `island` sits in a box whose slot (0.6 m) is
/// narrower than the robot (0.8 m): no path. (With a 1 m slot there is one, 0.1 m of clearance wide, and
/// the bridge-test samples find it.)
const WORLD: &str = r#"
name = "gap"
[bounds]
min = [0.0, 0.0]
max = [30.0, 20.0]
[robot]
radius = 0.4
[planner]
seed = 7
[[obstacles]]
shape = "rect"
min = [14.0, 0.0]
max = [16.0, 17.0]
[[obstacles]]
shape = "circle"
center = [6.0, 10.0]
radius = 2.0
[[obstacles]]
shape = "polygon"
points = [[22.0, 2.0], [29.0, 2.0], [29.0, 9.0], [22.0, 9.0], [22.0, 5.6], [23.0, 5.6], [23.0, 8.0], [28.0, 8.0], [28.0, 3.0], [23.0, 3.0], [23.0, 5.0], [22.0, 5.0]]
[[landmarks]]
name = "base"
at = [2.0, 2.0]
[[landmarks]]
name = "east"
at = [20.0, 4.0]
tasks = ["pick"]
[[landmarks]]
name = "north"
at = [10.0, 17.5]
[[landmarks]]
name = "island"
at = [25.5, 5.5]
[mission]
start = "base"
"#;

fn run(dir: &Path, extra: &[&str]) -> Output {
    let world = dir.join("gap.toml");
    std::fs::write(&world, WORLD).unwrap();
    Command::new(env!("CARGO_BIN_EXE_da-tpp"))
        .arg("paths")
        .arg(&world)
        .args(extra)
        .output()
        .expect("da-tpp runs")
}

fn json(out: &Output) -> Value {
    assert_eq!(
        out.status.code(),
        Some(0),
        "stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("stdout is JSON")
}

fn without_time(mut v: Value) -> Value {
    let map = v.as_object_mut().unwrap();
    map.remove("time_to_connected_s");
    map.remove("time_to_all_pairs_s");
    v
}

fn pt(v: &Value) -> Point {
    point(v[0].as_f64().unwrap(), v[1].as_f64().unwrap())
}

#[test]
fn json_has_every_pair_with_exact_valid_paths() {
    let dir = tempfile::tempdir().unwrap();
    let out = json(&run(dir.path(), &["--json", "--iterations", "11000"]));
    let keys: Vec<&str> = out.as_object().unwrap().keys().map(String::as_str).collect();
    for k in [
        "world",
        "seed",
        "connected",
        "time_to_connected_s",
        "time_to_all_pairs_s",
        "iterations",
        "vertices",
        "pairs",
    ] {
        assert!(keys.contains(&k), "missing {k}");
    }
    assert_eq!(out["world"], "gap");
    assert_eq!(out["seed"], 7, "the seed defaults to planner.seed");
    assert_eq!(out["iterations_budget"], 11000);
    assert!(out.get("time_budget_s").is_none(), "--iterations sets no deadline");
    assert!(out["iterations"].as_u64().unwrap() > 0 && out["vertices"].as_u64().unwrap() > 4);
    // The island is walled in: the graph is not connected and its pairs are null.
    assert_eq!(out["connected"], false);
    assert!(out["time_to_connected_s"].is_null());

    let world = tpp_geom::load_world(&dir.path().join("gap.toml")).unwrap();
    let space = Space::from_world(&world, ObstacleSet::Known);
    let pairs = out["pairs"].as_array().unwrap();
    let names = ["base", "east", "north", "island"];
    let expected: Vec<(&str, &str)> = (0..4)
        .flat_map(|i| (i + 1..4).map(move |j| (names[i], names[j])))
        .collect();
    assert_eq!(pairs.len(), expected.len());
    for (p, (from, to)) in pairs.iter().zip(expected) {
        assert_eq!(
            (p["from"].as_str().unwrap(), p["to"].as_str().unwrap()),
            (from, to),
            "file order"
        );
        if to == "island" {
            assert!(p["cost"].is_null() && p["length"].is_null() && p["path"].is_null());
            continue;
        }
        let path: Vec<Point> = p["path"].as_array().expect("found").iter().map(pt).collect();
        assert_eq!(path[0], world.landmarks[world.landmark_id(from).unwrap().index()].at);
        assert_eq!(
            *path.last().unwrap(),
            world.landmarks[world.landmark_id(to).unwrap().index()].at
        );
        let score = space.score_path(&path);
        assert!(score.valid, "{from}-{to} is valid");
        let cost = p["cost"].as_f64().unwrap();
        assert!(
            (score.cost - cost).abs() <= 1e-9 * cost,
            "{from}-{to}: {cost} vs {}",
            score.cost
        );
        assert!((score.length - p["length"].as_f64().unwrap()).abs() <= 1e-9 * score.length);
    }
}

#[test]
fn same_seed_same_output_except_time() {
    let dir = tempfile::tempdir().unwrap();
    let a = json(&run(dir.path(), &["--json", "--iterations", "5500", "--seed", "3"]));
    let b = json(&run(dir.path(), &["--json", "--iterations", "5500", "--seed", "3"]));
    assert_eq!(a["seed"], 3);
    assert_eq!(without_time(a.clone()), without_time(b));
    let c = json(&run(dir.path(), &["--json", "--iterations", "5500", "--seed", "4"]));
    assert_ne!(
        without_time(a)["pairs"],
        without_time(c)["pairs"],
        "another seed, other trees"
    );
}

#[test]
fn connected_worlds_report_the_time_to_connect() {
    let dir = tempfile::tempdir().unwrap();
    let world = dir.path().join("open.toml");
    std::fs::write(&world, WORLD.replace("at = [25.5, 5.5]", "at = [25.5, 12.0]")).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_da-tpp"))
        .args(["paths", world.to_str().unwrap(), "--json", "--iterations", "11000"])
        .output()
        .unwrap();
    let out = json(&out);
    assert_eq!(out["connected"], true);
    let t = out["time_to_connected_s"].as_f64().expect("a number once connected");
    assert!(t > 0.0 && t.is_finite());
    // Every pair of this open world is found: the last of them no earlier than the graph was connected.
    assert!(out["pairs"].as_array().unwrap().iter().all(|p| !p["cost"].is_null()));
    let all = out["time_to_all_pairs_s"].as_f64().expect("every pair found");
    assert!(all >= t && all.is_finite(), "{all} < {t}");
}

#[test]
fn table_without_json() {
    let dir = tempfile::tempdir().unwrap();
    let out = run(dir.path(), &["--time", "0.05"]);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8(out.stdout).unwrap();
    let mut lines = text.lines();
    assert!(lines.next().unwrap().starts_with("gap: seed 7, budget 0.05 s,"));
    assert!(lines
        .next()
        .unwrap()
        .split_whitespace()
        .eq(["from", "to", "cost", "length", "points"]));
    assert_eq!(text.lines().count(), 2 + 6);
    assert!(text
        .lines()
        .any(|l| l.starts_with("base") && l.contains("island") && l.contains(" - ")));
}

#[test]
fn bad_input_exits_2() {
    let dir = tempfile::tempdir().unwrap();
    let out = run(dir.path(), &["--time=-1"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--time takes a number of seconds above 0"));
    assert!(out.stdout.is_empty(), "nothing partial on stdout");
    let missing = Command::new(env!("CARGO_BIN_EXE_da-tpp"))
        .args(["paths", dir.path().join("none.toml").to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(missing.status.code(), Some(2));
    let unknown_flag = run(dir.path(), &["--wall-clock"]);
    assert_eq!(unknown_flag.status.code(), Some(2));
}
