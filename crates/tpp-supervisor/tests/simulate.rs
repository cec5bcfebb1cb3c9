//! The full DA-TPP in simulation: every dynamic fixture finishes with 0 collisions over 20 seeds and a trace
//! that obeys `CONTRACTS.md` section 5 (checked independently, costs recomputed with `tpp-geom`); an unknown
//! wall across the corridor the plan uses forces a global re-plan; a small unknown obstacle is handled by
//! local correction alone; the anytime loop re-plans only on guaranteed improvements and the robot always
//! commits to its current move. Budgets are small (debug builds, 2 cores): the initial plan of the 20-seed
//! runs gets 0.05 s of nominal work, the anytime loop 100 iterations per simulated second and a look every
//! 30 simulated seconds.

mod common;

use common::{da_tpp, fixture, load, validate_trace};
use tpp_geom::World;
use tpp_supervisor::base::{BaseConfig, PlanBudget};
use tpp_supervisor::defaults::NOMINAL_ITERATIONS_PER_SECOND;
use tpp_supervisor::sim::trace::{EventKind, Trace};
use tpp_supervisor::sim::{simulate_with, RunLog, SimConfig, SimHooks};
use tpp_supervisor::solver::{TaskPlannerKind, TaskSolver};

const SEEDS: std::ops::RangeInclusive<u64> = 1..=20;

/// A run with `initial` iterations for the initial plan, `rate` per simulated second after it, and a look of
/// the anytime loop every `period` simulated seconds.
fn run_with(world: &World, seed: u64, initial: u64, rate: u64, period: f64) -> Trace {
    run_logged(world, seed, initial, rate, period).0
}

/// [`run_with`] with the run's log.
fn run_logged(world: &World, seed: u64, initial: u64, rate: u64, period: f64) -> (Trace, RunLog) {
    let base = BaseConfig {
        budget: PlanBudget::Iterations(initial),
        seed,
    };
    let config = SimConfig {
        iterations_per_second: rate,
        anytime_period_s: period,
        ..SimConfig::new(base)
    };
    let hooks = SimHooks {
        record: true,
        ..SimHooks::default()
    };
    let solver = TaskSolver::new(TaskPlannerKind::Native, seed);
    let out = simulate_with(world, &config, &solver, hooks).expect("the simulation runs");
    (out.trace, out.log.expect("recorded"))
}

fn run(world: &World, seed: u64) -> Trace {
    run_with(world, seed, NOMINAL_ITERATIONS_PER_SECOND / 20, 100, 30.0)
}

/// Runs every seed, checks each trace, and returns them.
fn over_seeds(world: &World) -> Vec<Trace> {
    over_seeds_at(world, 100)
}

/// [`over_seeds`] with the anytime growth at `rate` iterations per simulated second.
fn over_seeds_at(world: &World, rate: u64) -> Vec<Trace> {
    SEEDS
        .map(|seed| {
            let (trace, log) = run_logged(world, seed, NOMINAL_ITERATIONS_PER_SECOND / 20, rate, 30.0);
            let json: serde_json::Value = serde_json::from_str(&trace.to_json_string()).unwrap();
            validate_trace(world, &json, Some(&log)).unwrap_or_else(|e| panic!("{} seed {seed}: {e}", world.name));
            assert_eq!(trace.collisions, 0, "{} seed {seed}", world.name);
            assert!(trace.completed, "{} seed {seed}: not completed", world.name);
            assert_eq!(trace.tasks_done, trace.tasks_total, "{} seed {seed}", world.name);
            trace
        })
        .collect()
}

fn count(trace: &Trace, kind: EventKind) -> usize {
    trace.events_of(kind).count()
}

#[test]
fn warehouse_runs_without_collision_over_20_seeds() {
    let world = load(&fixture("warehouse.toml"));
    let traces = over_seeds(&world);
    // The laser finds every unknown obstacle the robot drives past; the aisle barrier blocks a planned path.
    assert!(traces.iter().all(|t| count(t, EventKind::ObstacleDetected) > 0));
    assert!(traces.iter().any(|t| count(t, EventKind::GlobalReplan) > 0));
}

/// The warehouse with a differential-drive body: the follower steers it round the same obstacles, every
/// trace obeys section 5 with the heading column, no collision, every task done.
#[test]
fn warehouse_as_a_unicycle_runs_without_collision() {
    let mut world = load(&fixture("warehouse.toml"));
    world.robot.kinematics = tpp_geom::Kinematics::Unicycle;
    for seed in 1..=3 {
        let (trace, log) = run_logged(&world, seed, NOMINAL_ITERATIONS_PER_SECOND / 20, 100, 30.0);
        let json: serde_json::Value = serde_json::from_str(&trace.to_json_string()).unwrap();
        validate_trace(&world, &json, Some(&log)).unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        assert_eq!(trace.collisions, 0, "seed {seed}");
        assert!(trace.completed, "seed {seed}: {:?}", trace.end_reason);
        assert!(trace.executed_path.iter().all(|row| row.len() == 4));
    }
}

#[test]
fn blocked_corridor_runs_without_collision_over_20_seeds() {
    // The robot waits at the base while the trees grow around the wall: at the default anytime rate.
    over_seeds_at(
        &load(&fixture("blocked-corridor.toml")),
        tpp_supervisor::defaults::SIM_ITERATIONS_PER_SECOND,
    );
}

#[test]
fn small_obstacle_runs_without_collision_over_20_seeds() {
    over_seeds(&load(&fixture("small-obstacle.toml")));
}

/// The same kind of sealed corridor, 24 m long, seen only from 8 m away: the robot is inside the corridor
/// when it finds the wall.
const SEALED_LONG_CORRIDOR: &str = r#"
name = "sealed-long-corridor"
[bounds]
min = [0.0, 0.0]
max = [40.0, 30.0]
[robot]
sensor_range = 8.0
[[obstacles]]
shape = "rect"
min = [8.0, 3.0]
max = [32.0, 13.0]
[[obstacles]]
shape = "rect"
min = [8.0, 17.0]
max = [32.0, 30.0]
[[obstacles]]
shape = "rect"
min = [19.5, 13.0]
max = [20.5, 17.0]
known = false
[[landmarks]]
name = "base"
at = [3.0, 15.0]
[[landmarks]]
name = "target"
at = [37.0, 15.0]
tasks = ["inspect"]
[mission]
start = "base"
goal = "base"
"#;

fn parse(text: &str) -> World {
    tpp_geom::parse_world(text, std::path::Path::new("inline.toml")).unwrap()
}

#[test]
fn unknown_wall_across_the_corridor_forces_a_global_replan() {
    let world = load(&fixture("blocked-corridor.toml"));
    for seed in 1..=5 {
        // Trees that have grown round the block, so the detour is known when the wall is found.
        let trace = run_with(&world, seed, 20_000, 100, 10.0);
        assert!(trace.completed && trace.collisions == 0, "seed {seed}");
        let local = trace
            .events_of(EventKind::LocalCorrection)
            .next()
            .expect("the wall is corrected for first");
        let global = trace
            .events_of(EventKind::GlobalReplan)
            .next()
            .expect("then re-planned globally");
        // Eq. (3): the detour costs more than (1 + eta_d) times the rest of the corridor path.
        assert!(local.cost_after.unwrap_or(f64::INFINITY) > local.threshold.unwrap());
        assert!(
            global.obstacles.as_ref().is_some_and(|o| !o.is_empty()),
            "sensed rectangles made permanent"
        );
        assert!(trace
            .events_of(EventKind::TaskReplan)
            .any(|e| e.reason == Some("global")));
        // The robot went round below the block.
        assert!(trace.executed_path.iter().any(|p| p[2] < 3.0), "seed {seed}");
    }
}

#[test]
fn global_replan_part_way_through_a_move_starts_from_a_temporary_landmark() {
    let world = parse(SEALED_LONG_CORRIDOR);
    let trace = run_with(&world, 1, 20_000, 100, 10.0);
    assert!(trace.completed && trace.collisions == 0);
    let global = trace
        .events_of(EventKind::GlobalReplan)
        .next()
        .expect("the wall forces a global re-plan");
    let [x, _] = global.position.unwrap();
    assert!(
        x > 8.0 && x < 19.0,
        "the robot is inside the corridor when it re-plans, at x = {x}"
    );
    let replan = trace
        .events_of(EventKind::TaskReplan)
        .find(|e| e.reason == Some("global"))
        .unwrap();
    let order = replan.order.as_ref().unwrap();
    assert_eq!(
        order.first().map(String::as_str),
        Some("robot"),
        "the new plan leaves from the robot"
    );
    assert_eq!(order.last().map(String::as_str), Some("base"));
    // The abandoned move is never reported done: the next move done leaves from the temporary landmark.
    let first_done = trace
        .events_of(EventKind::ActionDone)
        .find(|e| e.action.as_deref() == Some("move"))
        .expect("a move is done");
    assert_eq!(first_done.from.as_deref(), Some("robot"));
}

#[test]
fn small_unknown_obstacle_needs_only_local_correction() {
    let world = load(&fixture("small-obstacle.toml"));
    for seed in 1..=5 {
        let trace = run(&world, seed);
        assert!(trace.completed && trace.collisions == 0, "seed {seed}");
        assert_eq!(count(&trace, EventKind::GlobalReplan), 0, "seed {seed}");
        let corrections: Vec<_> = trace.events_of(EventKind::LocalCorrection).collect();
        // Met on the way out and corrected again on the way back: corrections are per move.
        assert_eq!(corrections.len(), 2, "seed {seed}");
        for c in corrections {
            assert!(c.cost_after.unwrap() <= c.threshold.unwrap());
        }
        assert!(count(&trace, EventKind::ObstacleDetected) > 0, "seed {seed}");
    }
}

#[test]
fn anytime_replans_only_on_guaranteed_improvements_and_commits_to_the_current_move() {
    let world = load(&fixture("cluttered-50.toml"));
    let mut replans = 0;
    for seed in 1..=3 {
        let trace = run_with(&world, seed, 1_000, 400, 2.0);
        assert!(trace.completed && trace.collisions == 0, "seed {seed}");
        for (i, e) in trace.events.iter().enumerate() {
            if e.kind != EventKind::TaskReplan || e.reason != Some("anytime") {
                continue;
            }
            replans += 1;
            // Eq. (2): at least one pair beat its bound at that moment (I17).
            let triggered = trace.events[..i]
                .iter()
                .rev()
                .take_while(|p| p.t == e.t)
                .any(|p| p.kind == EventKind::AnytimeImprovement && p.cost_after.unwrap() < p.threshold.unwrap());
            assert!(
                triggered,
                "seed {seed}: task re-plan at t = {} without an improvement",
                e.t
            );
            // The new plan starts where the current move ends, and the robot finishes that move first.
            let start = &e.order.as_ref().unwrap()[0];
            let next_move = trace.events[i..]
                .iter()
                .find(|d| d.kind == EventKind::ActionDone && d.action.as_deref() == Some("move"))
                .expect("a move ends after the re-plan");
            assert_eq!(next_move.to.as_ref(), Some(start), "seed {seed}");
        }
        for e in trace.events_of(EventKind::AnytimeImprovement) {
            assert!(e.cost_after.unwrap() < e.cost_before.unwrap_or(f64::INFINITY));
        }
    }
    assert!(replans > 0, "a 1000-iteration initial plan leaves room for improvement");
}

/// The targets of the moves done in `events`, in order, up to the first task re-plan.
fn moves_until_replan(events: &[tpp_supervisor::sim::trace::Event]) -> Vec<String> {
    events
        .iter()
        .take_while(|e| e.kind != EventKind::TaskReplan)
        .filter(|e| e.kind == EventKind::ActionDone && e.action.as_deref() == Some("move"))
        .filter_map(|e| e.to.clone())
        .collect()
}

#[test]
fn an_anytime_task_order_is_followed_from_the_next_landmark_on() {
    let world = load(&fixture("cluttered-50.toml"));
    let mut adopted = 0;
    for seed in 1..=3 {
        let trace = run_with(&world, seed, 1_000, 400, 2.0);
        for (i, e) in trace.events.iter().enumerate() {
            if e.kind != EventKind::TaskReplan || e.reason != Some("anytime") {
                continue;
            }
            let order = e.order.as_ref().unwrap();
            // The move in progress ends first (at the order's start); a re-plan before that supersedes this one.
            let rest = &trace.events[i + 1..];
            let Some(end) = rest
                .iter()
                .position(|d| d.kind == EventKind::ActionDone && d.action.as_deref() == Some("move"))
            else {
                continue;
            };
            if rest[..end].iter().any(|d| d.kind == EventKind::TaskReplan) {
                continue;
            }
            assert_eq!(rest[end].to.as_ref(), Some(&order[0]), "seed {seed}");
            let done = moves_until_replan(&rest[end + 1..]);
            let replanned_later = rest[end + 1..].iter().any(|d| d.kind == EventKind::TaskReplan);
            assert!(done.len() < order.len(), "seed {seed}: more moves than the order has");
            assert_eq!(
                done[..],
                order[1..1 + done.len()],
                "seed {seed}: the moves follow the new order"
            );
            if !replanned_later {
                assert_eq!(done[..], order[1..], "seed {seed}: the whole new order is driven");
            }
            adopted += 1;
        }
    }
    assert!(adopted > 0, "some anytime order was adopted at a landmark");
}

#[test]
fn cli_writes_the_trace_and_the_run_svg() {
    let dir = tempfile::tempdir().unwrap();
    let world_path = fixture("warehouse.toml");
    let trace_path = dir.path().join("trace.json");
    let svg_path = dir.path().join("run.svg");
    let out = da_tpp(&[
        "simulate",
        world_path.to_str().unwrap(),
        "--iterations",
        "20000",
        "--anytime-rate",
        "100",
        "--seed",
        "3",
        "--trace",
        trace_path.to_str().unwrap(),
        "--svg",
        svg_path.to_str().unwrap(),
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "stderr {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary = String::from_utf8(out.stdout).unwrap();
    assert!(
        summary.starts_with("simulated \"warehouse\" (seed 3): completed"),
        "{summary}"
    );
    let trace: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&trace_path).unwrap()).unwrap();
    validate_trace(&load(&world_path), &trace, None).unwrap();
    let kinds: Vec<&str> = trace["events"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["kind"].as_str().unwrap())
        .collect();
    assert_eq!(kinds.first(), Some(&"initial_plan"));
    assert_eq!(kinds.last(), Some(&"goal_reached"));
    for kind in ["obstacle_detected", "local_correction", "action_done"] {
        assert!(kinds.contains(&kind), "{kind} missing from {kinds:?}");
    }
    let svg = std::fs::read_to_string(&svg_path).unwrap();
    for class in [
        "class=\"planned\"",
        "class=\"executed\"",
        "obstacle-unknown",
        "local-correction",
    ] {
        assert!(svg.contains(class), "{class} missing from the SVG");
    }
}
