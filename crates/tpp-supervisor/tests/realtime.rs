//! Real-time execution (`CONTRACTS.md` sections 2 and 5): the robot brakes before what its map shows and
//! never drives into it, a run under an iteration budget replays byte for byte (wall-clock fields aside),
//! a landmark sealed off is given up once and excused, and a bad `--anytime-rate` is refused.

mod common;

use common::{da_tpp, fixture, load, strip_time_fields, validate_trace};
use proptest::prelude::*;
use tpp_geom::{ObstacleSet, Point, Real, Shape, Space, World};
use tpp_supervisor::base::{BaseConfig, PlanBudget};
use tpp_supervisor::sim::trace::{EventKind, Trace};
use tpp_supervisor::sim::{simulate_with, RunLog, SimConfig, SimHooks};
use tpp_supervisor::solver::{TaskPlannerKind, TaskSolver};

fn parse(text: &str) -> World {
    tpp_geom::parse_world(text, std::path::Path::new("inline.toml")).unwrap()
}

fn run(world: &World, seed: u64, initial: u64) -> Trace {
    run_logged(world, seed, initial).0
}

/// [`run`] with the run's log.
fn run_logged(world: &World, seed: u64, initial: u64) -> (Trace, RunLog) {
    let base = BaseConfig {
        budget: PlanBudget::Iterations(initial),
        seed,
    };
    let config = SimConfig {
        iterations_per_second: 100,
        anytime_period_s: 30.0,
        ..SimConfig::new(base)
    };
    let hooks = SimHooks {
        record: true,
        ..SimHooks::default()
    };
    let out = simulate_with(world, &config, &TaskSolver::new(TaskPlannerKind::Native, seed), hooks)
        .expect("the simulation runs");
    (out.trace, out.log.expect("recorded"))
}

/// A corridor with an unknown obstacle `[x0, x1] x [y0, y1]`; the laser reaches `range` metres.
fn corridor(range: Real, obstacle: (Real, Real, Real, Real)) -> World {
    let (x0, x1, y0, y1) = obstacle;
    parse(&format!(
        r#"
[bounds]
min = [0.0, 0.0]
max = [40.0, 10.0]
[robot]
sensor_range = {range}
sensor_rays = 180
braking = 1.0
scan_rate = 5.0
[[obstacles]]
shape = "rect"
min = [{x0}, {y0}]
max = [{x1}, {y1}]
known = false
[[landmarks]]
name = "base"
at = [3.0, 5.0]
[[landmarks]]
name = "target"
at = [37.0, 5.0]
tasks = ["inspect"]
[mission]
start = "base"
goal = "target"
"#
    ))
}

/// Checks that every driven point is free in the robot's map of its moment (the static map and the sensed
/// rectangles of the map changes strictly before it), rebuilt from the run's log.
fn never_enters_the_map(world: &World, trace: &Trace, log: &RunLog) {
    let mut map = Space::from_world(world, ObstacleSet::Known);
    let mut held: Vec<((Point, Point), tpp_geom::ObstacleId)> = Vec::new();
    let mut next = 0;
    for row in &trace.executed_path {
        while next < log.map_changes.len() && log.map_changes[next].t < row[0] {
            let change = &log.map_changes[next];
            for r in &change.removed {
                if let Some(i) = held.iter().position(|(h, _)| h == r) {
                    map.remove_obstacle(held.swap_remove(i).1);
                }
            }
            for &(min, max) in &change.added {
                held.push(((min, max), map.add_obstacle(&Shape::Rect { min, max })));
            }
            next += 1;
        }
        let q = tpp_geom::point(row[1], row[2]);
        assert!(
            map.is_free(q),
            "the robot stands at {q:?} at t = {}, in its map's obstacle",
            row[0]
        );
    }
}

#[test]
fn the_robot_brakes_before_a_wall_it_finds_late_and_never_touches_it() {
    // The wall seals the corridor; the laser sees 3 m ahead: farther than one stopping distance (0.5 m) plus
    // one scan period of travel (0.2 m).
    let world = corridor(3.0, (20.0, 21.0, 0.0, 10.0));
    let (trace, log) = run_logged(&world, 1, 5000);
    assert_eq!(trace.collisions, 0);
    assert!(!trace.completed, "the goal is sealed off");
    assert!(trace.end_reason.is_some());
    let furthest = trace.executed_path.iter().map(|r| r[1]).fold(0.0, Real::max);
    assert!(
        furthest <= 20.0 - 0.5,
        "stopped before the wall: reached x = {furthest}"
    );
    assert!(trace.stopped_s > 1.0, "it stood waiting: {}", trace.stopped_s);
    never_enters_the_map(&world, &trace, &log);
    let json: serde_json::Value = serde_json::from_str(&trace.to_json_string()).unwrap();
    validate_trace(&world, &json, Some(&log)).unwrap();
}

#[test]
fn a_run_under_an_iteration_budget_replays_byte_for_byte() {
    let world = load(&fixture("small-obstacle.toml"));
    let text = |t: &Trace| {
        let mut v: serde_json::Value = serde_json::from_str(&t.to_json_string()).unwrap();
        strip_time_fields(&mut v);
        v.to_string()
    };
    let (a, b) = (run(&world, 2, 5000), run(&world, 2, 5000));
    assert_eq!(text(&a), text(&b));
    assert!(a
        .events_of(EventKind::LocalCorrection)
        .all(|e| e.reaction_s.is_some_and(|r| r > 0.0)));
    // Simulated time is charged: the initial plan's 5000 units at 110,000 per second.
    let first = a.events.first().unwrap();
    assert_eq!(first.kind, EventKind::InitialPlan);
    assert!(first.t >= 5000.0 / 110_000.0 - 1e-12);
    assert!(a.stopped_s >= first.t);
}

#[test]
fn a_landmark_sealed_off_is_given_up_once_and_the_mission_goes_on() {
    let world = parse(
        r#"
[bounds]
min = [0.0, 0.0]
max = [40.0, 20.0]
[[obstacles]]
shape = "polygon"
points = [[32.0, 12.0], [40.0, 12.0], [40.0, 13.0], [33.0, 13.0], [33.0, 20.0], [32.0, 20.0]]
known = false
[[landmarks]]
name = "base"
at = [3.0, 10.0]
[[landmarks]]
name = "pocket"
at = [36.0, 16.0]
tasks = ["pick"]
[[landmarks]]
name = "open"
at = [20.0, 3.0]
tasks = ["drop"]
[mission]
start = "base"
goal = "base"
"#,
    );
    let trace = run(&world, 1, 20_000);
    let sealed: Vec<_> = trace.events_of(EventKind::LandmarkSealed).collect();
    assert_eq!(sealed.len(), 1, "given up once");
    assert_eq!(sealed[0].landmark.as_deref(), Some("pocket"));
    assert!(trace.completed, "excused: {:?}", trace.end_reason);
    assert!(trace.goal_reached);
    assert_eq!(trace.unreachable, vec!["pocket".to_string()]);
    assert_eq!(trace.collisions, 0);
    // The pocket's walls are learned face by face (each global re-plan follows a scan that showed more of
    // them), but it must not loop.
    let replans = trace.events_of(EventKind::GlobalReplan).count();
    assert!(replans <= 6, "no re-plan loop: {replans}");
}

#[test]
fn bad_anytime_rate_is_refused() {
    let world = fixture("small-obstacle.toml");
    for bad in ["-1", "abc", "1.5", "nan", "1e99"] {
        let out = da_tpp(&["simulate", world.to_str().unwrap(), "--anytime-rate", bad]);
        assert_eq!(out.status.code(), Some(2), "--anytime-rate {bad}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("anytime-rate"), "{err}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 4, ..ProptestConfig::default() })]

    #[test]
    fn the_robot_never_enters_what_its_map_shows(x in 10.0f64..28.0, y in 2.0f64..7.0, seed in 1u64..100) {
        let world = corridor(6.0, (x, x + 1.5, y, y + 1.5));
        let (trace, log) = run_logged(&world, seed, 5000);
        prop_assert_eq!(trace.collisions, 0);
        never_enters_the_map(&world, &trace, &log);
    }
}
