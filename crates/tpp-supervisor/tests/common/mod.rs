//! Shared helpers of the integration tests: running the `da-tpp` binary, and an independent validator of
//! the plan JSON (`CONTRACTS.md` section 3) and the trace JSON (section 5) that recomputes every cost with
//! `tpp-geom`.

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;
use tpp_geom::math::polyline_length;
use tpp_geom::{point, ObstacleSet, Point, Real, Space, World};
use tpp_supervisor::sim::RunLog;

pub mod netns;

/// The workspace's `fixtures/` directory.
pub fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures").join(name)
}

/// Loads a world file.
pub fn load(path: &Path) -> World {
    tpp_geom::load_world(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Runs `da-tpp` with `args`.
pub fn da_tpp(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_da-tpp"))
        .args(args)
        .output()
        .expect("the da-tpp binary runs")
}

/// The JSON on stdout of a run.
pub fn stdout_json(out: &Output) -> Value {
    let text = String::from_utf8_lossy(&out.stdout);
    serde_json::from_str(&text).unwrap_or_else(|e| {
        panic!(
            "stdout is not JSON ({e}): {text}\nstderr: {}",
            String::from_utf8_lossy(&out.stderr)
        )
    })
}

/// Removes every field that measures wall time (`*_time_s`, `latency_s`, `time_to_*`), recursively.
pub fn strip_time_fields(v: &mut Value) {
    match v {
        Value::Object(map) => {
            map.retain(|k, _| !(k.ends_with("time_s") || k == "latency_s" || k.starts_with("time_to_")));
            for x in map.values_mut() {
                strip_time_fields(x);
            }
        }
        Value::Array(items) => items.iter_mut().for_each(strip_time_fields),
        _ => {}
    }
}

fn num(v: &Value, what: &str) -> Result<Real, String> {
    v.as_f64().ok_or_else(|| format!("{what} is not a number: {v}"))
}

fn text<'a>(v: &'a Value, what: &str) -> Result<&'a str, String> {
    v.as_str().ok_or_else(|| format!("{what} is not a string: {v}"))
}

fn close(a: Real, b: Real) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
}

/// A polyline of `[x, y]` pairs.
pub fn points(v: &Value, what: &str) -> Result<Vec<Point>, String> {
    let items = v.as_array().ok_or_else(|| format!("{what} is not a list"))?;
    items
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let xy = p
                .as_array()
                .filter(|a| a.len() == 2)
                .ok_or_else(|| format!("{what}[{i}] is not [x, y]"))?;
            Ok(point(num(&xy[0], what)?, num(&xy[1], what)?))
        })
        .collect()
}

/// Checks a plan JSON against every rule of `CONTRACTS.md` section 3 for `world`, recomputing every cost and
/// length with `tpp-geom` on the known obstacles. Returns the first broken rule.
pub fn validate_plan(world: &World, plan: &Value) -> Result<(), String> {
    let exact = Space::from_world(world, ObstacleSet::Known);
    let unreachable = plan_header(world, plan)?;
    let steps = plan["steps"].as_array().ok_or("steps is not a list")?;
    let start = world.landmark(world.mission.start);
    let mut here = start.name.clone();
    let mut done: Vec<(String, String)> = Vec::new();
    let (mut total_cost, mut total_length) = (0.0, 0.0);
    let mut moves = 0;
    for (i, step) in steps.iter().enumerate() {
        let action = text(&step["action"], &format!("steps[{i}].action"))?;
        if action == "move" {
            moves += 1;
            let (to, cost, length) = plan_move(world, &exact, i, step, &here)?;
            total_cost += cost;
            total_length += length;
            here = to;
        } else {
            let at = text(&step["at"], &format!("steps[{i}].at"))?;
            if at != here {
                return Err(format!("steps[{i}] does {action} at {at} but the robot is at {here}"));
            }
            let lm = world.landmark(world.landmark_id(at).ok_or_else(|| format!("steps[{i}].at {at}?"))?);
            if !lm.tasks.iter().any(|t| t == action) {
                return Err(format!("steps[{i}]: {at} has no task {action}"));
            }
            let key = (action.to_string(), at.to_string());
            if done.contains(&key) {
                return Err(format!("task {action} at {at} appears twice"));
            }
            done.push(key);
        }
    }
    plan_covers_tasks(world, &done, &unreachable, &here)?;
    let reported_cost = num(&plan["total_cost"], "total_cost")?;
    let reported_length = num(&plan["total_length"], "total_length")?;
    if !close(reported_cost, total_cost) || !close(reported_length, total_length) {
        return Err(format!(
            "totals {reported_cost} / {reported_length} but the moves sum to {total_cost} / {total_length}"
        ));
    }
    if moves == 0 && world.landmarks.len() > 1 && !done.is_empty() && here != start.name {
        return Err("no move, yet the robot ends away from the start".into());
    }
    Ok(())
}

/// The plan's top-level fields; returns `unreachable`, checked against `feasible` and the landmark names.
fn plan_header<'a>(world: &World, plan: &'a Value) -> Result<Vec<&'a str>, String> {
    if text(&plan["world"], "world")? != world.name {
        return Err(format!(
            "world is {} but the world is named {}",
            plan["world"], world.name
        ));
    }
    plan["seed"].as_u64().ok_or("seed is not a whole number")?;
    text(&plan["task_planner"], "task_planner")?;
    num(&plan["planning_time_s"], "planning_time_s")?;
    let feasible = plan["feasible"].as_bool().ok_or("feasible is not a boolean")?;
    let unreachable: Vec<&str> = plan["unreachable"]
        .as_array()
        .ok_or("unreachable is not a list")?
        .iter()
        .map(|u| text(u, "unreachable[]"))
        .collect::<Result<_, _>>()?;
    if feasible != unreachable.is_empty() {
        return Err(format!("feasible is {feasible} but unreachable is {unreachable:?}"));
    }
    for u in &unreachable {
        world
            .landmark_id(u)
            .ok_or_else(|| format!("unreachable names {u}, which is not a landmark"))?;
    }
    Ok(unreachable)
}

/// One move step: it starts where the robot is, its path runs exactly between the landmarks' points, is valid
/// against the known obstacles, and its `cost` and `length` are the path's. Returns where it ends, its cost
/// and its length.
fn plan_move(world: &World, exact: &Space, i: usize, step: &Value, here: &str) -> Result<(String, f64, f64), String> {
    let from = text(&step["from"], &format!("steps[{i}].from"))?;
    let to = text(&step["to"], &format!("steps[{i}].to"))?;
    if from != here {
        return Err(format!("steps[{i}] moves from {from} but the robot is at {here}"));
    }
    let from_lm = world.landmark(
        world
            .landmark_id(from)
            .ok_or_else(|| format!("steps[{i}].from {from}?"))?,
    );
    let to_lm = world.landmark(world.landmark_id(to).ok_or_else(|| format!("steps[{i}].to {to}?"))?);
    let path = points(&step["path"], &format!("steps[{i}].path"))?;
    if path.len() < 2 || path[0] != from_lm.at || *path.last().unwrap() != to_lm.at {
        return Err(format!(
            "steps[{i}].path does not run from {from}'s point to {to}'s point exactly"
        ));
    }
    let score = exact.score_path(&path);
    if !score.valid {
        return Err(format!(
            "steps[{i}].path ({from} -> {to}) is not valid against the known obstacles"
        ));
    }
    let cost = num(&step["cost"], &format!("steps[{i}].cost"))?;
    let length = num(&step["length"], &format!("steps[{i}].length"))?;
    if !close(cost, score.cost) {
        return Err(format!("steps[{i}].cost is {cost} but the path costs {}", score.cost));
    }
    if !close(length, polyline_length(&path)) {
        return Err(format!(
            "steps[{i}].length is {length} but the path is {} long",
            polyline_length(&path)
        ));
    }
    Ok((to.to_string(), cost, length))
}

/// Every task of a landmark not listed unreachable is done, none of an unreachable one; the plan ends at the
/// goal unless the goal is unreachable.
fn plan_covers_tasks(world: &World, done: &[(String, String)], unreachable: &[&str], here: &str) -> Result<(), String> {
    for lm in &world.landmarks {
        for task in &lm.tasks {
            let key = (task.clone(), lm.name.clone());
            let listed = done.contains(&key);
            let lost = unreachable.contains(&lm.name.as_str());
            if listed == lost {
                return Err(format!(
                    "task {task} at {} listed: {listed}, its landmark unreachable: {lost}",
                    lm.name
                ));
            }
        }
    }
    if let Some(goal) = world.mission.goal {
        let goal = &world.landmark(goal).name;
        if !unreachable.contains(&goal.as_str()) && here != goal {
            return Err(format!("the plan ends at {here}, not at the goal {goal}"));
        }
    }
    Ok(())
}

/// Checks a trace JSON (`CONTRACTS.md` section 5) for `world`: the fields exist, no collision, the executed
/// path is continuous in time and valid against every true obstacle, and `executed_cost` /
/// `executed_length` are its section-1 cost and length against the map of each moment (rebuilt from the
/// run's `log` when given: the static map plus the sensed rectangles), and `obstacle_detected` events carry
/// cell counts and never an obstacle's identity.
pub fn validate_trace(world: &World, trace: &Value, log: Option<&RunLog>) -> Result<(), String> {
    if text(&trace["world"], "world")? != world.name {
        return Err("world name differs".into());
    }
    trace["seed"].as_u64().ok_or("seed is not a whole number")?;
    trace["completed"].as_bool().ok_or("completed is not a boolean")?;
    let collisions = trace["collisions"].as_u64().ok_or("collisions is not a whole number")?;
    if collisions != 0 {
        return Err(format!("{collisions} collisions"));
    }
    let path = trace_path(world, trace)?;
    let events = trace["events"].as_array().ok_or("events is not a list")?;
    if trace.get("discovered").is_some() {
        return Err("the trace names true obstacles (discovered)".into());
    }
    let detections = trace_events(events)?;
    trace_completion(world, trace, events, &path)?;
    let Some(log) = log else {
        let length = num(&trace["executed_length"], "executed_length")?;
        if !close(length, polyline_length(&path)) {
            return Err(format!(
                "executed_length {length} but the path is {} long",
                polyline_length(&path)
            ));
        }
        return Ok(());
    };
    if log.map_changes.len() != detections {
        return Err("one obstacle_detected event per map change of the log".into());
    }
    trace_cost_against_log(world, trace, log, &path)
}

/// The trace's `executed_path` as points: rows `[t, x, y]` (`[t, x, y, theta]` for a unicycle), never back in
/// time, from the mission start, every segment valid against the true obstacles.
fn trace_path(world: &World, trace: &Value) -> Result<Vec<Point>, String> {
    let rows = trace["executed_path"].as_array().ok_or("executed_path is not a list")?;
    let columns = if world.robot.kinematics == tpp_geom::Kinematics::Unicycle {
        4
    } else {
        3
    };
    let mut path = Vec::new();
    let mut last_t = Real::NEG_INFINITY;
    for (i, row) in rows.iter().enumerate() {
        let r = row
            .as_array()
            .filter(|r| r.len() == columns)
            .ok_or_else(|| format!("executed_path[{i}] has not {columns} columns"))?;
        let t = num(&r[0], "t")?;
        if t < last_t {
            return Err(format!("executed_path[{i}] goes back in time"));
        }
        last_t = t;
        path.push(point(num(&r[1], "x")?, num(&r[2], "y")?));
    }
    if path.first() != Some(&world.landmark(world.mission.start).at) {
        return Err("the executed path does not start at the mission start".into());
    }
    let truth = Space::from_world(world, ObstacleSet::All);
    for (i, w) in path.windows(2).enumerate() {
        if !truth.segment_valid(w[0], w[1]) {
            return Err(format!("executed segment {i} overlaps a true obstacle"));
        }
    }
    Ok(path)
}

/// The events are of section 5's kinds, in time order, and every `obstacle_detected` carries cell counts of
/// a real change and no obstacle's identity. Returns the number of `obstacle_detected` events.
fn trace_events(events: &[Value]) -> Result<usize, String> {
    let kinds = [
        "initial_plan",
        "anytime_improvement",
        "task_replan",
        "obstacle_detected",
        "local_correction",
        "global_replan",
        "landmark_sealed",
        "action_done",
        "goal_reached",
    ];
    let mut detections = 0;
    let mut last_t = Real::NEG_INFINITY;
    for (i, e) in events.iter().enumerate() {
        let kind = text(&e["kind"], &format!("events[{i}].kind"))?;
        if !kinds.contains(&kind) {
            return Err(format!("events[{i}].kind {kind} is not one of section 5"));
        }
        let t = num(&e["t"], &format!("events[{i}].t"))?;
        if t < last_t {
            return Err(format!("events[{i}] goes back in time"));
        }
        last_t = t;
        if kind == "obstacle_detected" {
            let added = e["added"].as_u64().ok_or("obstacle_detected without added")?;
            let removed = e["removed"].as_u64().ok_or("obstacle_detected without removed")?;
            e["blocks_path"]
                .as_bool()
                .ok_or("obstacle_detected without blocks_path")?;
            if e.get("obstacle").is_some() || added + removed == 0 {
                return Err(format!("events[{i}]: an obstacle's identity, or no change"));
            }
            detections += 1;
        }
    }
    Ok(detections)
}

/// A completed trace ends with `goal_reached`, at the goal when the mission has one.
fn trace_completion(world: &World, trace: &Value, events: &[Value], path: &[Point]) -> Result<(), String> {
    if trace["completed"].as_bool() != Some(true) {
        return Ok(());
    }
    if events.last().and_then(|e| e["kind"].as_str()) != Some("goal_reached") {
        return Err("a completed trace must end with goal_reached".into());
    }
    if let Some(goal) = world.mission.goal {
        // A point body ends on the goal exactly; a unicycle stands within the follower's stop tolerance.
        let tolerance = match world.robot.kinematics {
            tpp_geom::Kinematics::Point => 0.0,
            tpp_geom::Kinematics::Unicycle => tpp_supervisor::executive::follower::STOP_TOLERANCE,
        };
        if path
            .last()
            .is_none_or(|p| (p - world.landmark(goal).at).norm() > tolerance)
        {
            return Err("a completed trace must end at the goal".into());
        }
    }
    Ok(())
}

/// `executed_cost` and `executed_length` against the map of each moment, rebuilt from the run's log: each
/// step is scored with the sensed rectangles of the changes strictly before its end.
fn trace_cost_against_log(world: &World, trace: &Value, log: &RunLog, path: &[Point]) -> Result<(), String> {
    // The log's poses are the driven path's exact points (the JSON's decimals may differ in the last bit,
    // which matters where the path runs close by a sensed cell). (The start, at t = 0, is not a logged pose.)
    if log.poses.len() + 1 != path.len()
        || log
            .poses
            .iter()
            .zip(&path[1..])
            .any(|(&(_, p), &q)| (p - q).norm() > 1e-9)
    {
        return Err("the log's poses are not the executed path".into());
    }
    let times: Vec<Real> = std::iter::once(0.0).chain(log.poses.iter().map(|&(t, _)| t)).collect();
    let path: Vec<Point> = std::iter::once(path[0])
        .chain(log.poses.iter().map(|&(_, p)| p))
        .collect();
    let mut map = Space::from_world(world, ObstacleSet::Known);
    let mut held: Vec<((Point, Point), tpp_geom::ObstacleId)> = Vec::new();
    let (mut next, mut expected) = (0, 0.0);
    for (i, w) in path.windows(2).enumerate() {
        while next < log.map_changes.len() && log.map_changes[next].t < times[i + 1] {
            let change = &log.map_changes[next];
            for r in &change.removed {
                let k = held
                    .iter()
                    .position(|(h, _)| h == r)
                    .ok_or("a removed rectangle was never added")?;
                map.remove_obstacle(held.swap_remove(k).1);
            }
            for &(min, max) in &change.added {
                held.push(((min, max), map.add_obstacle(&tpp_geom::Shape::Rect { min, max })));
            }
            next += 1;
        }
        if w[0] != w[1] {
            expected += map.segment_cost(w[0], w[1]);
        }
    }
    let score = tpp_geom::PathScore {
        cost: expected,
        ..map.score_path(&path)
    };
    // `null` (JSON has no infinity) only where the recomputed cost is infinite too: a step driven while the
    // map of its moment touched the robot's disc (an obstacle found within the stopping distance, braking at
    // the limit), which eq. (1) scores as infinite.
    let cost = match &trace["executed_cost"] {
        Value::Null if !score.cost.is_finite() => score.cost,
        v => num(v, "executed_cost")?,
    };
    let length = num(&trace["executed_length"], "executed_length")?;
    if !close(length, score.length) {
        return Err(format!(
            "executed_length {length} but the path is {} long",
            score.length
        ));
    }
    if !(cost == score.cost || close(cost, score.cost)) {
        return Err(format!("executed_cost {cost} but the path costs {}", score.cost));
    }
    Ok(())
}
