//! `da-tpp task PROBLEM.json` end to end (CONTRACTS.md section 4): the built binary on temporary files.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

const CONTRACT_EXAMPLE: &str = r#"{
  "landmarks": ["base", "a", "b", "c"],
  "costs": [[0, 3.0, null, 4.0], [3.0, 0, 2.0, 5.0], [null, 2.0, 0, 1.0], [4.0, 5.0, 1.0, 0]],
  "start": "base",
  "goal": "base",
  "tasks": {"a": ["pick"], "c": ["drop"]}
}"#;

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

fn da_tpp(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_da-tpp")).args(args).output().unwrap()
}

fn task(file: &Path, extra: &[&str]) -> Output {
    let mut args = vec!["task", file.to_str().unwrap()];
    args.extend_from_slice(extra);
    da_tpp(&args)
}

fn json(out: &Output) -> Value {
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&out.stdout)))
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

#[test]
fn contract_example_is_solved_optimally() {
    let dir = tempfile::tempdir().unwrap();
    let file = write(dir.path(), "problem.json", CONTRACT_EXAMPLE);
    let out = task(&file, &[]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let v = json(&out);
    assert_eq!(v["order"], serde_json::json!(["base", "a", "b", "c", "base"]));
    assert_eq!(v["cost"], 10.0);
    assert_eq!(v["optimal"], true);
    assert_eq!(v["solver"], "native-exact");
    assert!(v["solve_time_s"].as_f64().unwrap() >= 0.0);
    assert_eq!(
        v["tasks"],
        serde_json::json!([{"action": "pick", "at": "a"}, {"action": "drop", "at": "c"}])
    );
    assert_eq!(v["feasible"], true);
    assert_eq!(v["unreachable"], serde_json::json!([]));

    for solver in ["exact", "heuristic", "auto"] {
        let out = task(&file, &["--solver", solver, "--time", "5"]);
        assert_eq!(out.status.code(), Some(0), "{solver}: {}", stderr(&out));
        assert_eq!(json(&out)["cost"], 10.0, "{solver}");
    }
    // Same input, same output, except the time.
    let (mut a, mut b) = (json(&task(&file, &[])), json(&task(&file, &[])));
    a["solve_time_s"] = Value::Null;
    b["solve_time_s"] = Value::Null;
    assert_eq!(a, b);
}

/// Malformed problems: file name, text, and what the one-sentence error must name.
const BAD_PROBLEMS: [(&str, &str, &str); 13] = [
    ("malformed.json", "{\"landmarks\": [\"a\",", "invalid JSON"),
    (
        "ragged.json",
        r#"{"landmarks": ["a", "b"], "costs": [[0, 1], [1]], "start": "a"}"#,
        "costs[1]",
    ),
    (
        "unknown.json",
        r#"{"landmarks": ["a", "b"], "costs": [[0, 1], [1, 0]], "start": "a", "goal": "zz"}"#,
        "\"zz\"",
    ),
    (
        "task.json",
        r#"{"landmarks": ["a", "b"], "costs": [[0, 1], [1, 0]], "start": "a", "tasks": {"q": ["t"]}}"#,
        "tasks[\"q\"]",
    ),
    (
        "string.json",
        r#"{"landmarks": ["a", "b"], "costs": [[0, "x"], [1, 0]], "start": "a"}"#,
        "costs[0][1]",
    ),
    (
        "nan.json",
        r#"{"landmarks": ["a", "b", "c"], "costs": [[0, 1, 1], [1, 0, 1], [1, NaN, 0]], "start": "a"}"#,
        "costs[2][1]",
    ),
    (
        "infinity.json",
        r#"{"landmarks": ["a", "b"], "costs": [[0, Infinity], [1, 0]], "start": "a"}"#,
        "costs[0][1]",
    ),
    (
        "negative.json",
        r#"{"landmarks": ["a", "b"], "costs": [[0, 1], [-0.5, 0]], "start": "a"}"#,
        "costs[1][0]",
    ),
    (
        "long_row.json",
        r#"{"landmarks": ["a", "b"], "costs": [[0, 1, 2], [1, 0]], "start": "a"}"#,
        "costs[0]",
    ),
    (
        "not_square.json",
        r#"{"landmarks": ["a", "b", "c"], "costs": [[0, 1, 1], [1, 0, 1]], "start": "a"}"#,
        "\"costs\" has 2 rows",
    ),
    (
        "duplicate.json",
        r#"{"landmarks": ["a", "b", "a"], "costs": [[0, 1, 1], [1, 0, 1], [1, 1, 0]], "start": "a"}"#,
        "landmarks[2]",
    ),
    (
        "start.json",
        r#"{"landmarks": ["a", "b"], "costs": [[0, 1], [1, 0]], "start": "nowhere"}"#,
        "start names landmark \"nowhere\"",
    ),
    (
        "goal.json",
        r#"{"landmarks": ["a", "b"], "costs": [[0, 1], [1, 0]], "start": "a", "goal": "nowhere"}"#,
        "goal names landmark \"nowhere\"",
    ),
];

#[test]
fn bad_input_exits_2_naming_the_file_and_field() {
    let dir = tempfile::tempdir().unwrap();
    for (name, text, want) in BAD_PROBLEMS {
        let file = write(dir.path(), name, text);
        let out = task(&file, &[]);
        assert_eq!(out.status.code(), Some(2), "{name}");
        assert!(out.stdout.is_empty(), "{name}: stdout must stay empty");
        let err = stderr(&out);
        assert!(err.contains(name) && err.contains(want), "{name}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{name}: one sentence: {err}");
    }
    let missing = task(&dir.path().join("absent.json"), &[]);
    assert_eq!(missing.status.code(), Some(2));
}

#[test]
fn bad_flags_exit_2_naming_the_flag() {
    let dir = tempfile::tempdir().unwrap();
    let file = write(dir.path(), "ok.json", CONTRACT_EXAMPLE);
    for bad in ["0", "-1", "nan", "inf"] {
        let out = task(&file, &["--time", bad]);
        assert_eq!(out.status.code(), Some(2), "--time {bad}");
        let err = stderr(&out);
        assert!(err.contains("--time"), "--time {bad}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "--time {bad}: one sentence: {err}");
    }
    assert_eq!(task(&file, &["--solver", "magic"]).status.code(), Some(2));
}

#[test]
fn asymmetric_costs_are_valid() {
    let dir = tempfile::tempdir().unwrap();
    let text = r#"{"landmarks": ["a", "b", "c"], "costs": [[0, 1, 9], [9, 0, 1], [1, 9, 0]],
        "start": "a", "goal": "a", "tasks": {"b": ["x"], "c": ["y"]}}"#;
    let file = write(dir.path(), "asym.json", text);
    let out = task(&file, &[]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let v = json(&out);
    assert_eq!(v["order"], serde_json::json!(["a", "b", "c", "a"]));
    assert_eq!(v["cost"], 3.0);
    assert_eq!(v["optimal"], true);
}

/// 1,000 landmarks uniform in a 1 km square, Euclidean costs, a task at each: an answer at the default
/// deadline (1 s), where the old heuristic did not answer within 60 s. The bound allows for a debug build on a
/// loaded machine, since timing assertions must not be flaky; `cargo xtask task-bench` measures the figure.
#[test]
fn a_thousand_landmarks_answer_within_the_deadline() {
    let n = 1000;
    let mut seed = 5u64;
    let mut next = || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64 * 1000.0
    };
    let pts: Vec<(f64, f64)> = (0..n).map(|_| (next(), next())).collect();
    let names: Vec<String> = (0..n).map(|i| format!("L{i}")).collect();
    let costs: Vec<Vec<f64>> = pts
        .iter()
        .map(|a| {
            pts.iter()
                .map(|b| ((a.0 - b.0).hypot(a.1 - b.1) * 1000.0).round() / 1000.0)
                .collect()
        })
        .collect();
    let tasks: serde_json::Map<String, Value> = names[1..]
        .iter()
        .map(|l| (l.clone(), serde_json::json!(["visit"])))
        .collect();
    let problem = serde_json::json!({"landmarks": names, "costs": costs, "start": "L0", "goal": "L0", "tasks": tasks});
    let dir = tempfile::tempdir().unwrap();
    let file = write(dir.path(), "big.json", &problem.to_string());
    let started = std::time::Instant::now();
    let out = task(&file, &[]);
    let wall = started.elapsed().as_secs_f64();
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let v = json(&out);
    assert_eq!(v["optimal"], false);
    assert!(wall < 30.0, "took {wall} s with --time 1");
    // The cost is the sum along the order.
    let index = |name: &Value| name.as_str().unwrap()[1..].parse::<usize>().unwrap();
    let order: Vec<usize> = v["order"].as_array().unwrap().iter().map(index).collect();
    // Rounded costs may break the triangle inequality, so a leg may pass another landmark.
    let mut seen = order.clone();
    seen.sort_unstable();
    seen.dedup();
    assert_eq!(seen.len(), n);
    assert_eq!((order[0], order[order.len() - 1]), (0, 0));
    let sum: f64 = order.windows(2).map(|w| costs[w[0]][w[1]]).sum();
    assert!((sum - v["cost"].as_f64().unwrap()).abs() < 1e-6 * sum);
}

#[test]
fn unreachable_landmark_exits_3_with_the_rest_planned() {
    let dir = tempfile::tempdir().unwrap();
    let text = r#"{
      "landmarks": ["base", "a", "island"],
      "costs": [[0, 2, null], [2, 0, null], [null, null, 0]],
      "start": "base", "goal": "base",
      "tasks": {"a": ["pick"], "island": ["drop"]}
    }"#;
    let file = write(dir.path(), "island.json", text);
    let out = task(&file, &[]);
    assert_eq!(out.status.code(), Some(3), "{}", stderr(&out));
    let v = json(&out);
    assert_eq!(v["feasible"], false);
    assert_eq!(v["unreachable"], serde_json::json!(["island"]));
    assert_eq!(v["order"], serde_json::json!(["base", "a", "base"]));
    assert_eq!(v["cost"], 4.0);
    assert_eq!(v["tasks"], serde_json::json!([{"action": "pick", "at": "a"}]));
}

#[test]
fn lpg_through_the_command_line() {
    if std::env::var("TPP_SKIP_EXTERNAL").is_ok_and(|v| v == "1") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let file = write(dir.path(), "problem.json", CONTRACT_EXAMPLE);
    let out = task(&file, &["--solver", "lpg", "--time", "60"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let v = json(&out);
    assert_eq!(v["solver"], "lpg");
    assert_eq!(v["optimal"], false);
    assert!(v["cost"].as_f64().unwrap() >= 10.0);
    assert_eq!(v["order"][0], "base");
}
