//! `da-tpp cost` against closed-form cases of `CONTRACTS.md` section 1, through the real binary.

use std::path::Path;
use std::process::Command;

const WORLD: &str = r#"
name = "corridor"
[bounds]
min = [0.0, 0.0]
max = [100.0, 20.0]
[robot]
radius = 0.5
[[obstacles]]
shape = "rect"
min = [30.0, 8.0]
max = [40.0, 12.0]
[[obstacles]]
shape = "circle"
center = [70.0, 10.0]
radius = 2.0
known = false
[[landmarks]]
name = "base"
at = [5.0, 5.0]
[mission]
start = "base"
"#;

fn run_cost(dir: &Path, paths: &str) -> (i32, serde_json::Value, String) {
    std::fs::write(dir.join("world.toml"), WORLD).unwrap();
    std::fs::write(dir.join("paths.json"), paths).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_da-tpp"))
        .arg("cost")
        .arg(dir.join("world.toml"))
        .arg(dir.join("paths.json"))
        .output()
        .expect("da-tpp runs");
    let code = out.status.code().expect("exits normally");
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    let json = if code == 0 {
        serde_json::from_slice(&out.stdout).expect("stdout is JSON")
    } else {
        serde_json::Value::Null
    };
    (code, json, stderr)
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * b.abs().max(1.0)
}

#[test]
fn closed_form_costs() {
    let dir = tempfile::tempdir().unwrap();
    let paths = r#"[
        [[10.0, 5.0], [20.0, 5.0]],
        [[30.0, 14.0], [40.0, 14.0]],
        [[10.0, 5.0], [20.0, 5.0], [20.0, 5.0]],
        [[25.0, 13.0], [45.0, 7.0]],
        [[60.0, 10.0], [80.0, 10.0]],
        [[50.0, 10.0]]
    ]"#;
    let (code, json, stderr) = run_cost(dir.path(), paths);
    assert_eq!(code, 0, "{stderr}");
    let rows = json.as_array().expect("a list");
    assert_eq!(rows.len(), 6);

    // Parallel to the bottom wall at 5 m (every other wall and the box farther): delta = 4.5 everywhere.
    let expected = 10.0 * (1.0 / (4.5 * 4.5) + 1.0);
    assert_eq!(rows[0]["valid"], true);
    assert!(close(rows[0]["cost"].as_f64().unwrap(), expected), "{}", rows[0]);
    assert!(close(rows[0]["length"].as_f64().unwrap(), 10.0));
    assert!(close(rows[0]["min_clearance"].as_f64().unwrap(), 4.5));

    // Parallel to the box's top at 2 m: delta = 1.5 along the whole segment.
    let expected = 10.0 * (1.0 / 2.25 + 1.0);
    assert!(close(rows[1]["cost"].as_f64().unwrap(), expected), "{}", rows[1]);
    assert!(close(rows[1]["min_clearance"].as_f64().unwrap(), 1.5));

    // A repeated point adds a zero-length segment of zero cost.
    assert_eq!(rows[2]["cost"], rows[0]["cost"]);

    // Straight through the box: invalid, and a sample inside it makes the cost infinite (null).
    assert_eq!(rows[3]["valid"], false);
    assert!(rows[3]["cost"].is_null());
    assert!(rows[3]["min_clearance"].as_f64().unwrap() < 0.0);

    // Unknown obstacles are not on the map: the path through the unknown circle scores as free.
    assert_eq!(rows[4]["valid"], true);
    let expected = 20.0 * (1.0 / (9.5 * 9.5) + 1.0);
    assert!(close(rows[4]["cost"].as_f64().unwrap(), expected), "{}", rows[4]);

    // A single point: valid when free, length and cost 0.
    assert_eq!(rows[5]["valid"], true);
    assert_eq!(rows[5]["cost"].as_f64(), Some(0.0));
}

#[test]
fn bad_paths_file_exits_2_with_one_sentence() {
    let dir = tempfile::tempdir().unwrap();
    for bad in ["not json", "[[[1, 2], [3]]]", "[[]]", "{}"] {
        let (code, _, stderr) = run_cost(dir.path(), bad);
        assert_eq!(code, 2, "{bad}: {stderr}");
        assert_eq!(stderr.trim().lines().count(), 1, "one line: {stderr}");
        assert!(stderr.contains("paths.json"), "names the file: {stderr}");
    }
}
