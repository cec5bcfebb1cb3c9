//! `da-tpp task PROBLEM.json`: the task layer alone on a cost matrix (`CONTRACTS.md` section 4).
//!
//! Input: `landmarks` (names), `costs` (`costs[i][j]` from landmark i to j, `null` for no direct move),
//! `start`, optional `goal`, optional `tasks` (`{"landmark": ["task", ...]}`; a task may also be
//! `{"name": "task", "cost": 2.5}`), and, as an extension, optional `progress`
//! (`{"done": [{"action": "task", "at": "landmark"}], "at": "landmark"}`). Other keys are errors.
//!
//! Output: one JSON object with `order` (direct moves only), `cost` (the sum of `costs` along `order`),
//! `optimal`, `solver`, `solve_time_s` and `tasks` as the contract fixes them, plus `feasible`,
//! `unreachable` and `task_cost`. Exit 0 on success, 3 when a task landmark (or the goal) is unreachable (the
//! JSON is still printed, with `"feasible": false`), 2 for bad input, 1 for a solver failure.

use std::path::PathBuf;
use std::time::Instant;

use clap::{Args, ValueEnum};
use serde::Serialize;
use serde_json::Value;
use tpp_task::{
    Auto, Budget, CostMatrix, Enhsp, EnhspConfig, Exact, Heuristic, HeuristicConfig, Lpg, LpgConfig, MetricFf,
    MetricFfConfig, Position, Progress, TaskPlan, TaskPlanner, TaskProblem,
};

use super::{CliError, CliResult, EXIT_NO_PLAN, EXIT_OK};

/// Which task planner `da-tpp task` uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SolverChoice {
    /// Exact when it fits (proven optimal up to 25 task landmarks while the deadline allows: Held-Karp, then
    /// branch and bound), heuristic beyond.
    Auto,
    /// Held-Karp, proven optimal.
    Exact,
    /// Construction plus chained local search.
    Heuristic,
    /// LPG-td (`-quality`), through PDDL.
    Lpg,
    /// ENHSP, through PDDL.
    Enhsp,
    /// Metric-FF, through PDDL.
    MetricFf,
}

/// Arguments of `da-tpp task`.
#[derive(Debug, Clone, Args)]
pub struct TaskArgs {
    /// The problem file (JSON, CONTRACTS.md section 4).
    pub problem: PathBuf,
    /// The task planner.
    #[arg(long, value_enum, default_value_t = SolverChoice::Auto)]
    pub solver: SolverChoice,
    /// Deadline in seconds from the start of the command (reading the file, the closure and the solver all
    /// count); a positive finite number. The exact solver proves what it can within it, the heuristic stops.
    #[arg(long, value_name = "SECS", default_value_t = DEFAULT_TIME_S, allow_hyphen_values = true)]
    pub time: f64,
    /// Seed of the heuristic solver.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

/// Default of `--time`, in seconds (CONTRACTS.md section 2).
pub const DEFAULT_TIME_S: f64 = 1.0;

/// Runs `da-tpp task`.
pub fn run(args: TaskArgs) -> CliResult {
    let file = args.problem.display().to_string();
    let budget = budget(args.time)?;
    let text = std::fs::read_to_string(&args.problem)
        .map_err(|e| CliError::bad_input(format!("{file}: cannot read the problem file: {e}")))?;
    let (json, code) = solve_text(&text, &file, &args, &budget)?;
    println!("{json}");
    Ok(code)
}

/// The deadline of `--time SECS`, from now.
///
/// # Errors
/// Bad input (exit 2) unless `time_s` is a positive finite number.
pub fn budget(time_s: f64) -> Result<Budget, CliError> {
    Budget::from_secs_f64(time_s).ok_or_else(|| {
        CliError::bad_input(format!(
            "--time must be a positive finite number of seconds, got {time_s}"
        ))
    })
}

/// Solves the problem `text` (read from `file`, which messages name) with the solver and seed of `args`
/// (`args.problem` and `args.time` are not read) within `budget`: the JSON line `da-tpp task` prints
/// (without its newline) and the exit code, 0 or 3. The Python bindings solve through this too.
///
/// # Errors
/// Bad input (exit 2) for a malformed problem; a failure (exit 1) when the solver fails.
pub fn solve_text(text: &str, file: &str, args: &TaskArgs, budget: &Budget) -> Result<(String, u8), CliError> {
    let problem = parse_problem(text).map_err(|e| CliError::bad_input(format!("{file}: {e}")))?;
    let planner = planner(args.solver, args.seed);
    let started = Instant::now();
    let plan = planner
        .solve(&problem, budget)
        .map_err(|e| CliError::failure(e.to_string()))?;
    let solve_time_s = started.elapsed().as_secs_f64();
    let json = serde_json::to_string(&TaskOutput::new(&problem, &plan, solve_time_s))
        .map_err(|e| CliError::failure(format!("cannot write the plan as JSON: {e}")))?;
    Ok((json, if plan.is_feasible() { EXIT_OK } else { EXIT_NO_PLAN }))
}

fn planner(choice: SolverChoice, seed: u64) -> Box<dyn TaskPlanner> {
    let heuristic = HeuristicConfig {
        seed,
        ..HeuristicConfig::default()
    };
    match choice {
        SolverChoice::Auto => Box::new(Auto {
            heuristic,
            ..Auto::default()
        }),
        SolverChoice::Exact => Box::new(Exact::default()),
        SolverChoice::Heuristic => Box::new(Heuristic { config: heuristic }),
        SolverChoice::Lpg => Box::new(Lpg::new(LpgConfig::default())),
        SolverChoice::Enhsp => Box::new(Enhsp::new(EnhspConfig::default())),
        SolverChoice::MetricFf => Box::new(MetricFf::new(MetricFfConfig::default())),
    }
}

/// The JSON answer: the contract's fields in its order, then the extensions.
#[derive(Debug, Serialize)]
struct TaskOutput<'a> {
    order: Vec<&'a str>,
    cost: f64,
    optimal: bool,
    solver: &'a str,
    solve_time_s: f64,
    tasks: Vec<TaskStep<'a>>,
    feasible: bool,
    unreachable: Vec<&'a str>,
    task_cost: f64,
}

#[derive(Debug, Serialize)]
struct TaskStep<'a> {
    action: &'a str,
    at: &'a str,
}

impl<'a> TaskOutput<'a> {
    fn new(problem: &'a TaskProblem, plan: &'a TaskPlan, solve_time_s: f64) -> Self {
        let tasks = plan
            .task_sequence()
            .filter_map(|(id, at)| {
                problem.task(id).map(|t| TaskStep {
                    action: &t.name,
                    at: problem.name(at),
                })
            })
            .collect();
        Self {
            order: plan.order.iter().map(|&n| problem.name(n)).collect(),
            cost: plan.move_cost,
            optimal: plan.optimal,
            solver: &plan.solver,
            solve_time_s,
            tasks,
            feasible: plan.is_feasible(),
            unreachable: plan.unreachable.iter().map(|&n| problem.name(n)).collect(),
            task_cost: plan.task_cost,
        }
    }
}

/// A JSON stand-in for the non-standard literals `NaN`, `Infinity` and `-Infinity`, so that a cost written that
/// way is refused naming its field instead of as invalid JSON.
const NON_FINITE: &str = "\u{1}non-finite:";

/// Reads a problem; the error is one sentence naming the field.
pub fn parse_problem(text: &str) -> Result<TaskProblem, String> {
    let text = quote_non_finite(text);
    let value: Value = serde_json::from_str(&text).map_err(|e| {
        format!(
            "invalid JSON at line {} column {}: {}",
            e.line(),
            e.column(),
            strip_position(&e.to_string())
        )
    })?;
    let obj = value.as_object().ok_or("the problem must be a JSON object")?;
    const KEYS: [&str; 6] = ["landmarks", "costs", "start", "goal", "tasks", "progress"];
    if let Some(k) = obj.keys().find(|k| !KEYS.contains(&k.as_str())) {
        return Err(format!("unknown field \"{k}\"; the fields are {}", KEYS.join(", ")));
    }
    let landmarks = parse_landmarks(obj.get("landmarks"))?;
    let rows = parse_costs(obj.get("costs"), landmarks.len())?;
    let costs = CostMatrix::from_rows(rows).map_err(|e| e.to_string())?;
    let start = string(obj.get("start").ok_or("missing field \"start\"")?, "start")?;
    let mut problem = TaskProblem::new(landmarks, costs, start).map_err(|e| e.to_string())?;
    match obj.get("goal") {
        None | Some(Value::Null) => {}
        Some(g) => problem.set_goal(Some(string(g, "goal")?)).map_err(|e| e.to_string())?,
    }
    if let Some(tasks) = obj.get("tasks") {
        let tasks = tasks
            .as_object()
            .ok_or("field \"tasks\" must be an object mapping landmark names to task lists")?;
        for (landmark, list) in tasks {
            let field = format!("tasks[\"{landmark}\"]");
            for (i, t) in array(Some(list), &field)?.iter().enumerate() {
                let (name, cost) = task_entry(t, &format!("{field}[{i}]"))?;
                problem.add_task(landmark, name, cost).map_err(|e| e.to_string())?;
            }
        }
    }
    if let Some(progress) = obj.get("progress") {
        let progress = parse_progress(&problem, progress)?;
        problem.set_progress(progress).map_err(|e| e.to_string())?;
    }
    Ok(problem)
}

/// `landmarks`: distinct strings.
fn parse_landmarks(value: Option<&Value>) -> Result<Vec<String>, String> {
    let mut seen = std::collections::BTreeMap::new();
    let mut names = Vec::new();
    for (i, v) in array(value, "landmarks")?.iter().enumerate() {
        let name = string(v, &format!("landmarks[{i}]"))?;
        if let Some(first) = seen.insert(name, i) {
            return Err(format!(
                "field \"landmarks[{i}]\" repeats the name \"{name}\" of landmarks[{first}]; names must be unique"
            ));
        }
        names.push(name.to_string());
    }
    Ok(names)
}

/// `costs`: one row per landmark, each with one number >= 0 or null per landmark.
fn parse_costs(value: Option<&Value>, landmarks: usize) -> Result<Vec<Vec<f64>>, String> {
    let rows = array(value, "costs")?;
    if rows.len() != landmarks {
        return Err(format!(
            "field \"costs\" has {} rows, expected {landmarks} (one per landmark)",
            rows.len()
        ));
    }
    rows.iter()
        .enumerate()
        .map(|(i, row)| {
            let row = row
                .as_array()
                .ok_or_else(|| format!("field \"costs[{i}]\" must be an array of numbers or null"))?;
            if row.len() != landmarks {
                return Err(format!(
                    "field \"costs[{i}]\" has {} entries, expected {landmarks} (one per landmark)",
                    row.len()
                ));
            }
            row.iter().enumerate().map(|(j, c)| cost_entry(c, i, j)).collect()
        })
        .collect()
}

fn cost_entry(c: &Value, i: usize, j: usize) -> Result<f64, String> {
    match c {
        Value::Null => Ok(f64::INFINITY),
        Value::Number(n) => match n.as_f64() {
            Some(x) if x < 0.0 => Err(format!(
                "field \"costs[{i}][{j}]\" is {x}; a cost is a number >= 0, or null for no direct move"
            )),
            Some(x) => Ok(x),
            None => Err(format!("field \"costs[{i}][{j}]\" is not a number")),
        },
        Value::String(s) if s.starts_with(NON_FINITE) => Err(format!(
            "field \"costs[{i}][{j}]\" is {}; a cost is a number >= 0, or null for no direct move",
            &s[NON_FINITE.len()..]
        )),
        _ => Err(format!("field \"costs[{i}][{j}]\" must be a number or null, found {c}")),
    }
}

/// Replaces the bare literals `NaN`, `Infinity` and `-Infinity` outside strings by [`NON_FINITE`] strings.
fn quote_non_finite(text: &str) -> std::borrow::Cow<'_, str> {
    const WORDS: [&str; 3] = ["-Infinity", "Infinity", "NaN"];
    if !WORDS.iter().any(|w| text.contains(w)) {
        return std::borrow::Cow::Borrowed(text);
    }
    let mut out = String::with_capacity(text.len() + 16);
    let (mut in_string, mut escaped) = (false, false);
    let mut rest = text;
    while let Some(ch) = rest.chars().next() {
        if !in_string {
            if let Some(w) = WORDS.iter().find(|w| rest.starts_with(**w)) {
                // The JSON escape of NON_FINITE's first character.
                out.push_str("\"\\u0001");
                out.push_str(&NON_FINITE[1..]);
                out.push_str(w);
                out.push('"');
                rest = &rest[w.len()..];
                continue;
            }
        }
        if in_string {
            if escaped {
                escaped = false;
            } else if ch == '\\' {
                escaped = true;
            } else if ch == '"' {
                in_string = false;
            }
        } else if ch == '"' {
            in_string = true;
        }
        out.push(ch);
        rest = &rest[ch.len_utf8()..];
    }
    std::borrow::Cow::Owned(out)
}

fn parse_progress(problem: &TaskProblem, value: &Value) -> Result<Progress, String> {
    let obj = value
        .as_object()
        .ok_or("field \"progress\" must be an object with \"done\" and \"at\"")?;
    if let Some(k) = obj.keys().find(|k| *k != "done" && *k != "at") {
        return Err(format!("unknown field \"progress.{k}\"; the fields are done, at"));
    }
    let mut done = Vec::new();
    if let Some(list) = obj.get("done") {
        for (i, entry) in array(Some(list), "progress.done")?.iter().enumerate() {
            let field = format!("progress.done[{i}]");
            let action = string(
                entry
                    .get("action")
                    .ok_or(format!("field \"{field}\" needs \"action\""))?,
                &field,
            )?;
            let at = string(
                entry.get("at").ok_or(format!("field \"{field}\" needs \"at\""))?,
                &field,
            )?;
            let id = (0..problem.tasks().len())
                .find(|&t| problem.tasks()[t].name == action && problem.name(problem.tasks()[t].at) == at)
                .ok_or_else(|| {
                    format!("field \"{field}\" names task \"{action}\" at \"{at}\", which the problem does not have")
                })?;
            done.push(tpp_task::TaskId(id as u32));
        }
    }
    let at = match obj.get("at") {
        None | Some(Value::Null) => None,
        Some(v) => {
            let name = string(v, "progress.at")?;
            let node = problem
                .node(name)
                .ok_or_else(|| format!("field \"progress.at\" names landmark \"{name}\", which is not in landmarks"))?;
            Some(Position::Landmark(node))
        }
    };
    Ok(Progress { done, at })
}

fn task_entry<'v>(value: &'v Value, field: &str) -> Result<(&'v str, f64), String> {
    match value {
        Value::String(s) => Ok((s, 0.0)),
        Value::Object(o) => {
            if let Some(k) = o.keys().find(|k| *k != "name" && *k != "cost") {
                return Err(format!("unknown field \"{field}.{k}\"; a task has name and cost"));
            }
            let name = string(
                o.get("name").ok_or(format!("field \"{field}\" needs \"name\""))?,
                &format!("{field}.name"),
            )?;
            let cost = match o.get("cost") {
                None | Some(Value::Null) => 0.0,
                Some(c) => c.as_f64().ok_or(format!("field \"{field}.cost\" must be a number"))?,
            };
            Ok((name, cost))
        }
        _ => Err(format!(
            "field \"{field}\" must be a task name or {{\"name\": ..., \"cost\": ...}}"
        )),
    }
}

fn array<'v>(value: Option<&'v Value>, field: &str) -> Result<&'v Vec<Value>, String> {
    match value {
        None => Err(format!("missing field \"{field}\"")),
        Some(v) => v
            .as_array()
            .ok_or_else(|| format!("field \"{field}\" must be an array")),
    }
}

fn string<'v>(value: &'v Value, field: &str) -> Result<&'v str, String> {
    value
        .as_str()
        .ok_or_else(|| format!("field \"{field}\" must be a string, found {value}"))
}

/// serde_json appends " at line L column C"; the message names the position already.
fn strip_position(message: &str) -> &str {
    message.rfind(" at line ").map_or(message, |at| &message[..at])
}

#[cfg(test)]
mod tests {
    use super::*;

    const CONTRACT: &str = r#"{
      "landmarks": ["base", "a", "b", "c"],
      "costs": [[0, 3.0, null, 4.0], [3.0, 0, 2.0, 5.0], [null, 2.0, 0, 1.0], [4.0, 5.0, 1.0, 0]],
      "start": "base",
      "goal": "base",
      "tasks": {"a": ["pick"], "c": ["drop"]}
    }"#;

    #[test]
    fn contract_example() {
        let p = parse_problem(CONTRACT).unwrap();
        let plan = Auto::default().solve(&p, &Budget::unlimited()).unwrap();
        let out = serde_json::to_value(TaskOutput::new(&p, &plan, 0.0)).unwrap();
        assert_eq!(out["order"], serde_json::json!(["base", "a", "b", "c", "base"]));
        assert_eq!(out["cost"], 10.0);
        assert_eq!(out["optimal"], true);
        assert_eq!(out["solver"], "native-exact");
        assert_eq!(
            out["tasks"],
            serde_json::json!([{"action": "pick", "at": "a"}, {"action": "drop", "at": "c"}])
        );
        assert_eq!(out["feasible"], true);
    }

    #[test]
    fn errors_name_the_field() {
        let cases = [
            ("[1]", "must be a JSON object"),
            (
                r#"{"landmarks": ["a"], "costs": [[0]], "start": "a", "gaol": "a"}"#,
                "unknown field \"gaol\"",
            ),
            (
                r#"{"landmarks": ["a", "b"], "costs": [[0, 1], [1]], "start": "a"}"#,
                "\"costs[1]\" has 1 entries",
            ),
            (r#"{"landmarks": ["a"], "costs": [["x"]], "start": "a"}"#, "costs[0][0]"),
            (
                r#"{"landmarks": ["a"], "costs": [[0]], "start": "z"}"#,
                "start names landmark \"z\"",
            ),
            (
                r#"{"landmarks": ["a"], "costs": [[0]], "start": "a", "tasks": {"q": ["t"]}}"#,
                "tasks[\"q\"]",
            ),
            (
                r#"{"landmarks": ["a", "b"], "costs": [[0, -1], [1, 0]], "start": "a"}"#,
                "\"costs[0][1]\" is -1",
            ),
            (r#"{"landmarks": ["a"], "costs": [[0]]}"#, "missing field \"start\""),
            (
                r#"{"landmarks": ["a", "b"], "costs": [[0, NaN], [1, 0]], "start": "a"}"#,
                "\"costs[0][1]\" is NaN",
            ),
            (
                r#"{"landmarks": ["a", "a"], "costs": [[0, 1], [1, 0]], "start": "a"}"#,
                "\"landmarks[1]\" repeats",
            ),
            (
                r#"{"landmarks": ["a", "b"], "costs": [[0, 1]], "start": "a"}"#,
                "\"costs\" has 1 rows",
            ),
            (
                r#"{"landmarks": ["a"], "costs": [[0]], "start": "a", "tasks": {"a": [{"name": "t", "cost": -2}]}}"#,
                "has cost -2",
            ),
            (
                r#"{"landmarks": ["a"], "costs": [[0]], "start": "a", "progress": {"done": [{"action": "t", "at": "a"}]}}"#,
                "progress.done[0]",
            ),
        ];
        for (text, want) in cases {
            let err = parse_problem(text).unwrap_err();
            assert!(err.contains(want), "{text}: {err}");
        }
        // NaN inside a string is a string, not a cost literal.
        let quoted = r#"{"landmarks": ["NaN", "b"], "costs": [[0, 1], [1, 0]], "start": "NaN"}"#;
        assert_eq!(parse_problem(quoted).unwrap().name(tpp_task::Node(0)), "NaN");
        let err = parse_problem("{\"landmarks\": [").unwrap_err();
        assert!(err.starts_with("invalid JSON at line 1"), "{err}");
    }

    #[test]
    fn task_costs_and_progress() {
        let text = r#"{"landmarks": ["a", "b"], "costs": [[0, 1], [2, 0]], "start": "a",
            "tasks": {"b": [{"name": "t", "cost": 2.5}, "u"]}, "progress": {"done": [{"action": "u", "at": "b"}], "at": "b"}}"#;
        let p = parse_problem(text).unwrap();
        let plan = Exact::default().solve(&p, &Budget::unlimited()).unwrap();
        let out = serde_json::to_value(TaskOutput::new(&p, &plan, 0.0)).unwrap();
        assert_eq!(out["order"], serde_json::json!(["b"]));
        assert_eq!(out["task_cost"], 2.5);
        assert_eq!(out["tasks"], serde_json::json!([{"action": "t", "at": "b"}]));
    }
}
