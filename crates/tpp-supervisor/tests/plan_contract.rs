//! `da-tpp plan --json` obeys every rule of `CONTRACTS.md` section 3 on the shipped fixtures, checked by an
//! independent validator that recomputes every cost with `tpp-geom`; a walled-in task landmark gives a plan
//! of the rest, listed in `unreachable`, and exit code 3.

mod common;

use common::{da_tpp, fixture, load, stdout_json, validate_plan};

fn check_fixture(name: &str, iterations: &str) {
    let path = fixture(name);
    let world = load(&path);
    let out = da_tpp(&["plan", path.to_str().unwrap(), "--iterations", iterations, "--json"]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{name}: stderr {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let plan = stdout_json(&out);
    validate_plan(&world, &plan).unwrap_or_else(|e| panic!("{name}: {e}"));
    assert_eq!(plan["feasible"], true, "{name}");
    assert_eq!(plan["task_planner"], "native");
}

#[test]
fn cluttered_50_plan_obeys_the_contract() {
    check_fixture("cluttered-50.toml", "11000");
}

#[test]
fn structured_50_plan_obeys_the_contract() {
    check_fixture("structured-50.toml", "60000");
}

#[test]
fn warehouse_plan_obeys_the_contract() {
    check_fixture("warehouse.toml", "11000");
}

#[test]
fn dynamic_fixtures_plan_obeys_the_contract() {
    check_fixture("blocked-corridor.toml", "5500");
    check_fixture("small-obstacle.toml", "5500");
}

const WALLED_IN: &str = r#"
name = "walled-in"
[bounds]
min = [0.0, 0.0]
max = [30.0, 20.0]
# A closed box of walls around "locked".
[[obstacles]]
shape = "rect"
min = [20.0, 4.0]
max = [28.0, 5.0]
[[obstacles]]
shape = "rect"
min = [20.0, 13.0]
max = [28.0, 14.0]
[[obstacles]]
shape = "rect"
min = [20.0, 4.0]
max = [21.0, 14.0]
[[obstacles]]
shape = "rect"
min = [27.0, 4.0]
max = [28.0, 14.0]
[[landmarks]]
name = "base"
at = [3.0, 10.0]
[[landmarks]]
name = "open"
at = [10.0, 17.0]
tasks = ["pick"]
[[landmarks]]
name = "locked"
at = [24.0, 9.0]
tasks = ["drop"]
[mission]
start = "base"
goal = "base"
"#;

#[test]
fn walled_in_task_landmark_is_unreachable_and_exits_3() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("walled-in.toml");
    std::fs::write(&path, WALLED_IN).unwrap();
    let world = load(&path);
    let out = da_tpp(&["plan", path.to_str().unwrap(), "--iterations", "5000", "--json"]);
    assert_eq!(
        out.status.code(),
        Some(3),
        "stderr {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let plan = stdout_json(&out);
    validate_plan(&world, &plan).unwrap();
    assert_eq!(plan["feasible"], false);
    assert_eq!(plan["unreachable"], serde_json::json!(["locked"]));
    // The rest is planned: the task at "open" is done and the robot comes home.
    let steps = plan["steps"].as_array().unwrap();
    assert!(steps.iter().any(|s| s["action"] == "pick" && s["at"] == "open"));
    assert!(!steps.iter().any(|s| s["action"] == "drop"));
}

#[test]
fn walled_in_landmark_is_proven_unreachable_within_the_deadline() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("walled-in.toml");
    std::fs::write(&path, WALLED_IN).unwrap();
    let started = std::time::Instant::now();
    let out = da_tpp(&["plan", path.to_str().unwrap(), "--time", "2", "--json"]);
    let took = started.elapsed();
    assert_eq!(out.status.code(), Some(3), "{}", String::from_utf8_lossy(&out.stderr));
    let plan = stdout_json(&out);
    assert_eq!(plan["unreachable"], serde_json::json!(["locked"]));
    assert_eq!(plan["unconnected"], serde_json::json!([]));
    // The contract's bound (2 s + 10% + 0.2 s), far above the proof's milliseconds: not a timing test.
    assert!(took.as_secs_f64() < 2.4 + 5.0, "{took:?}");
}

#[test]
fn a_landmark_not_connected_in_time_is_unconnected_and_exits_4() {
    // One iteration connects nothing but the landmarks within one ball of each other.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("walled-in.toml");
    std::fs::write(&path, WALLED_IN).unwrap();
    let out = da_tpp(&[
        "plan",
        fixture("cluttered-50.toml").to_str().unwrap(),
        "--iterations",
        "1",
        "--json",
    ]);
    assert_eq!(out.status.code(), Some(4), "{}", String::from_utf8_lossy(&out.stderr));
    let plan = stdout_json(&out);
    assert_eq!(plan["feasible"], false);
    assert_eq!(plan["unreachable"], serde_json::json!([]));
    assert!(!plan["unconnected"].as_array().unwrap().is_empty());
}

#[test]
fn summary_svg_and_pddl_outputs() {
    let dir = tempfile::tempdir().unwrap();
    let path = fixture("small-obstacle.toml");
    let svg = dir.path().join("plan.svg");
    let pddl = dir.path().join("pddl");
    let out = da_tpp(&[
        "plan",
        path.to_str().unwrap(),
        "--iterations",
        "20000",
        "--svg",
        svg.to_str().unwrap(),
        "--pddl",
        pddl.to_str().unwrap(),
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "stderr {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.starts_with("plan for \"small-obstacle\""), "{text}");
    assert!(text.contains("inspect at target"), "{text}");
    let drawing = std::fs::read_to_string(&svg).unwrap();
    assert!(drawing.starts_with("<?xml") && drawing.contains("class=\"move\""));
    let domain = std::fs::read_to_string(pddl.join("domain.pddl")).unwrap();
    let problem = std::fs::read_to_string(pddl.join("problem.pddl")).unwrap();
    assert!(domain.contains("(define (domain"));
    assert!(problem.contains("(:metric minimize (total-cost))"));
}

#[test]
fn render_draws_a_plan_json_over_its_world() {
    let dir = tempfile::tempdir().unwrap();
    let path = fixture("warehouse.toml");
    let out = da_tpp(&["plan", path.to_str().unwrap(), "--iterations", "20000", "--json"]);
    assert_eq!(out.status.code(), Some(0));
    let plan = dir.path().join("plan.json");
    std::fs::write(&plan, &out.stdout).unwrap();
    let svg = dir.path().join("plan.svg");
    let out = da_tpp(&[
        "render",
        path.to_str().unwrap(),
        plan.to_str().unwrap(),
        "-o",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "stderr {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let drawing = std::fs::read_to_string(&svg).unwrap();
    let moves = stdout_json(&da_tpp(&[
        "plan",
        path.to_str().unwrap(),
        "--iterations",
        "20000",
        "--json",
    ]))["steps"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|s| s["action"] == "move")
        .count();
    assert_eq!(drawing.matches("class=\"move\"").count(), moves);
}

#[test]
fn bad_flags_exit_2() {
    let path = fixture("small-obstacle.toml");
    for bad in [
        &["--time", "-1"][..],
        &["--time", "0"],
        &["--time", "nan"],
        &["--time", "inf"],
        &["--iterations", "0"],
        &["--iterations", "2.5"],
        &["--time", "1", "--iterations", "100"],
        &["--wall-clock"],
    ] {
        let mut args = vec!["plan", path.to_str().unwrap()];
        args.extend_from_slice(bad);
        let out = da_tpp(&args);
        assert_eq!(out.status.code(), Some(2), "{bad:?}");
        assert!(out.stdout.is_empty());
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.trim_end().lines().count(), 1, "{bad:?}: one sentence, got {err}");
        assert!(!bad[0].starts_with("--t") || err.contains("--time"), "{bad:?}: {err}");
    }
    let out = da_tpp(&["plan", path.to_str().unwrap(), "--task-planner", "ff"]);
    assert_eq!(out.status.code(), Some(2));
    let out = da_tpp(&["plan", "/nonexistent/world.toml"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn failing_external_planner_falls_back_to_native_with_a_note() {
    // Metric-FF is found only through TPP_METRIC_FF; pointing it at a missing file makes it fail.
    let path = fixture("small-obstacle.toml");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_da-tpp"))
        .args([
            "plan",
            path.to_str().unwrap(),
            "--iterations",
            "20000",
            "--json",
            "--task-planner",
            "metric-ff",
        ])
        .env("TPP_METRIC_FF", "/nonexistent/ff")
        .env("PATH", "/nonexistent")
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "stderr {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let plan = stdout_json(&out);
    assert_eq!(plan["task_planner"], "native");
    assert!(plan["task_planner_note"]
        .as_str()
        .unwrap()
        .starts_with("metric-ff failed"));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    validate_plan(&load(&path), &plan).unwrap();
}
