//! The dynamic fixtures (`fixtures/doors.toml`, `forklift-aisle.toml`, `person-corridor.toml`,
//! `pallet-removed.toml`): each loads and validates, its true world does at time `t` what its comments say,
//! and the robot's perception (laser + sensed cells) sees it happen.

use std::path::{Path, PathBuf};

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use tpp_geom::{point, ObstacleSet, Point, Space, TrueWorld, Vector, World};
use tpp_supervisor::sensor::Perception;

fn fixture(name: &str) -> World {
    let path: PathBuf = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures").join(name);
    tpp_geom::load_world(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// The range of the beam from `from` toward `to`, at time `t`, when within 60 m.
fn beam(truth: &TrueWorld, from: Point, to: Point, t: f64) -> Option<f64> {
    let d = to - from;
    truth.cast_ray(from, d / d.norm(), 60.0, t)
}

#[test]
fn doors_close_and_open_on_time() {
    let w = fixture("doors.toml");
    let truth = TrueWorld::new(&w);
    let (south, middle) = (
        (point(5.0, 5.5), point(45.0, 5.5)),
        (point(5.0, 14.5), point(45.0, 14.5)),
    );
    // The south door is open until t = 15: the beam runs to the far wall (50 m away); then it stops at the door.
    assert_eq!(beam(&truth, south.0, south.1, 10.0), Some(45.0));
    assert!((beam(&truth, south.0, south.1, 15.0).unwrap() - 19.2).abs() < 1e-9);
    assert!(
        beam(&truth, south.0, south.1, 1000.0).unwrap() < 20.0,
        "it stays closed"
    );
    // The middle door is closed until t = 45, then open.
    assert!((beam(&truth, middle.0, middle.1, 0.0).unwrap() - 19.2).abs() < 1e-9);
    assert_eq!(beam(&truth, middle.0, middle.1, 45.0), Some(45.0));
    // The north doorway is always open.
    for t in [0.0, 20.0, 50.0] {
        assert_eq!(beam(&truth, point(5.0, 25.5), point(45.0, 25.5), t), Some(45.0));
    }
}

#[test]
fn forklift_shuttles_across_the_main_aisle() {
    let w = fixture("forklift-aisle.toml");
    let truth = TrueWorld::new(&w);
    let racks = Space::from_world(&w, ObstacleSet::Known);
    let mut crossed = 0;
    for k in 0..400 {
        let t = k as f64 * 0.1;
        let c = truth.mover_positions(t)[0].expect("always present");
        assert!((c.x - 30.0).abs() < 1e-9 && (5.0..=25.0).contains(&c.y), "t = {t}: {c}");
        // The 1.2 x 2 m box stays in the cross-aisle, clear of the racks.
        assert!(racks.obstacle_distance(c) >= 1.0, "t = {t}: {c}");
        if truth.disc_hits(point(30.0, 15.0), 0.5, t) {
            crossed += 1;
        }
    }
    // 20 m at 1.5 m/s: the far end at t = 13.3, back at t = 26.7; it blocks the aisle centre twice a trip.
    assert!(crossed > 10 && crossed < 200, "{crossed}");
    assert!(truth.mover_positions(40.0 / 3.0)[0].unwrap().y > 24.99);
}

#[test]
fn person_walks_the_corridor() {
    let w = fixture("person-corridor.toml");
    let truth = TrueWorld::new(&w);
    let walls = Space::from_world(&w, ObstacleSet::Known);
    // 30 m at 0.8 m/s: from x = 40 to x = 10 by t = 37.5, back by t = 75.
    let x = |t: f64| truth.mover_positions(t)[0].unwrap().x;
    assert!((x(0.0) - 40.0).abs() < 1e-9 && (x(37.5) - 10.0).abs() < 1e-9 && (x(75.0) - 40.0).abs() < 1e-9);
    for k in 0..750 {
        let t = k as f64 * 0.1;
        let c = truth.mover_positions(t)[0].unwrap();
        assert!(
            walls.obstacle_distance(c) > 0.3 && (4.0..8.0).contains(&c.y),
            "in the corridor at t = {t}"
        );
    }
    // The robot's way along the corridor's centre is blocked where the person stands, free elsewhere.
    assert!(truth.disc_hits(point(30.0, 6.0), 0.5, (40.0 - 30.0) / 0.8));
    assert!(!truth.disc_hits(point(30.0, 6.0), 0.5, 0.0));
}

#[test]
fn pallet_taken_away_is_seen_through_and_the_straight_aisle_reopens() {
    let w = fixture("pallet-removed.toml");
    let mut perception = Perception::new(&w);
    let mut map = Space::from_world(&w, ObstacleSet::Known);
    map.build_field(0.5);
    let mut rng = ChaCha8Rng::seed_from_u64(w.planner.seed);
    let (at, shelf) = (point(20.0, 4.0), point(46.0, 4.0));
    assert!(map.segment_valid(at, shelf), "the map does not know the pallet");
    let seen = perception.scan(10.0, at, &mut rng);
    assert!(seen.changed() && seen.added > 0 && seen.blocks(&[at, shelf], w.robot.radius));
    perception.apply(&seen, &mut map);
    assert!(
        !map.segment_valid(at, shelf),
        "the sensed face of the pallet blocks the aisle"
    );
    // Still there at t = 59: nothing new.
    let still = perception.scan(59.0, at, &mut rng);
    assert!(!still.changed(), "{still:?}");
    // Taken away at t = 60: the next scan sees through its place and clears every cell it marked.
    let gone = perception.scan(60.2, at, &mut rng);
    assert_eq!((gone.added, gone.removed), (0, seen.added));
    perception.apply(&gone, &mut map);
    assert!(map.segment_valid(at, shelf), "the straight aisle is open again");
    assert_eq!(perception.mapper().map().occupied_count(), 0);
    // The rectangles left the map entirely: it equals the static map again.
    let fresh = Space::from_world(&w, ObstacleSet::Known);
    let q = point(24.5, 4.0);
    assert_eq!(map.clearance(q), fresh.clearance(q));
    let east = Vector::new(1.0, 0.0);
    assert_eq!(perception.truth().cast_ray(at, east, 30.0, 61.0), Some(30.0));
}

#[test]
fn pallet_removed_mission_runs_on_sensed_cells_without_collision() {
    use tpp_supervisor::base::{BaseConfig, PlanBudget};
    use tpp_supervisor::sim::trace::EventKind;
    use tpp_supervisor::sim::{simulate_with, SimConfig, SimHooks};
    use tpp_supervisor::solver::{TaskPlannerKind, TaskSolver};

    let w = fixture("pallet-removed.toml");
    let seed = 1;
    let base = BaseConfig {
        budget: PlanBudget::Iterations(20_000),
        seed,
    };
    let config = SimConfig {
        iterations_per_second: 100,
        anytime_period_s: 10.0,
        ..SimConfig::new(base)
    };
    let hooks = SimHooks {
        record: true,
        ..SimHooks::default()
    };
    let solver = TaskSolver::new(TaskPlannerKind::Native, seed);
    let out = simulate_with(&w, &config, &solver, hooks).expect("the simulation runs");
    let trace = &out.trace;
    assert_eq!(trace.collisions, 0);
    assert!(trace.completed, "{:?}", trace.end_reason);
    let detected: Vec<_> = trace.events_of(EventKind::ObstacleDetected).collect();
    assert!(
        detected
            .iter()
            .any(|e| e.added > Some(0) && e.blocks_path == Some(true)),
        "the pallet's face is sensed across the planned aisle"
    );
    // The shelf sees the pallet's place after t = 60: the scans clear its cells.
    assert!(
        detected.iter().any(|e| e.t >= 60.0 && e.removed > Some(0)),
        "the pallet's cells are cleared once it is gone"
    );
    // The way back begins after t = 60, once the scans have seen through the pallet's place: the freed aisle
    // goes back into the trees and the robot drives it, at the cost of the planned way back (within 10%).
    let back = trace
        .events_of(EventKind::ActionDone)
        .filter(|e| e.action.as_deref() == Some("move"))
        .last()
        .and_then(|e| e.cost_after)
        .expect("the way back is driven");
    let planned_back = out.initial.moves().last().expect("a planned way back").cost;
    assert!(back <= 1.1 * planned_back, "drove {back} back, planned {planned_back}");
    let json = trace.to_json_string();
    assert!(!json.contains("\"discovered\"") && !json.contains("\"obstacle\""));
    // The recording holds every scan's ranges and the rectangles of every map change.
    let log = out.log.expect("recorded");
    assert_eq!(log.map_changes.len(), detected.len());
    assert!(log.map_changes.iter().any(|c| !c.removed.is_empty()));
    assert!(log.scans.iter().all(|s| s.ranges.len() == w.robot.sensor_rays as usize));
}
