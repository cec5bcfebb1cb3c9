//! Movers end to end (issue 12): on the forklift and person fixtures, over three seeds, the robot never
//! drives into anything, completes the mission, and its driven cost (each step against the map of its
//! moment, `CONTRACTS.md` section 5) stays finite and near the plan's.

use std::path::{Path, PathBuf};

use tpp_geom::World;
use tpp_supervisor::base::{BaseConfig, PlanBudget};
use tpp_supervisor::sim::{simulate, SimConfig};
use tpp_supervisor::solver::{TaskPlannerKind, TaskSolver};

fn fixture(name: &str) -> World {
    let path: PathBuf = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures").join(name);
    tpp_geom::load_world(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// Runs `world` at seeds 1 to 3 (initial plan 20,000 iterations, the CLI's defaults otherwise) and checks
/// every run; returns the seconds stood still per run.
fn three_seeds(world: &World) -> Vec<f64> {
    let mut stopped = Vec::new();
    for seed in 1..=3 {
        let base = BaseConfig {
            budget: PlanBudget::Iterations(20_000),
            seed,
        };
        let solver = TaskSolver::new(TaskPlannerKind::Native, seed);
        let out = simulate(world, &SimConfig::new(base), &solver).expect("the simulation runs");
        let t = &out.trace;
        let name = &world.name;
        assert_eq!(t.collisions, 0, "{name} seed {seed}: collisions");
        assert!(t.completed, "{name} seed {seed}: {:?}", t.end_reason);
        let planned = out.initial.total_cost();
        // A step driven into cells its map shows (a mover that reached the moving robot) costs infinity.
        assert!(
            t.executed_cost.is_finite(),
            "{name} seed {seed}: executed cost {}",
            t.executed_cost
        );
        assert!(
            t.executed_cost <= 1.5 * planned,
            "{name} seed {seed}: drove {} for a plan of {planned}",
            t.executed_cost
        );
        stopped.push(t.stopped_s);
    }
    stopped
}

#[test]
fn the_forklift_crosses_and_the_robot_never_meets_it() {
    three_seeds(&fixture("forklift-aisle.toml"));
}

#[test]
fn the_person_walks_the_corridor_and_the_robot_yields() {
    let stopped = three_seeds(&fixture("person-corridor.toml"));
    // The person walks toward the robot along the corridor: the robot waits for it rather than squeezing by.
    assert!(stopped.iter().all(|&s| s > 2.0), "stood {stopped:?}");
}

/// A person paces across the south corridor for ever; the north corridor is the way around.
const PACING: &str = r#"
name = "pacing"
[bounds]
min = [0.0, 0.0]
max = [30.0, 14.0]
[[obstacles]]
shape = "rect"
min = [5.0, 4.0]
max = [25.0, 10.0]
[[obstacles]]
shape = "circle"
center = [15.0, 0.5]
radius = 0.3
known = false
route = [[15.0, 0.5], [15.0, 3.5]]
speed = 0.5
[[landmarks]]
name = "base"
at = [2.0, 2.0]
[[landmarks]]
name = "end"
at = [28.0, 2.0]
tasks = ["inspect"]
[mission]
start = "base"
goal = "base"
"#;

#[test]
fn a_yield_to_a_person_who_never_leaves_times_out() {
    let world = tpp_geom::parse_world(PACING, Path::new("pacing.toml")).unwrap();
    for seed in 1..=2 {
        let base = BaseConfig {
            budget: PlanBudget::Iterations(20_000),
            seed,
        };
        let solver = TaskSolver::new(TaskPlannerKind::Native, seed);
        let out = simulate(&world, &SimConfig::new(base), &solver).expect("the simulation runs");
        let t = &out.trace;
        assert_eq!(t.collisions, 0, "seed {seed}");
        // Without the yield's time-out the robot would stand before the pacing person until the time limit.
        assert!(t.completed, "seed {seed}: {:?}", t.end_reason);
        // The person paces *into* the corridor the robot drives: after the yield's time-out the eased guard
        // must still hold the robot while the person walks at it, or the robot brakes into the person's cells
        // (seed 2 did, when the time-out stood the guard down: 0.7 s of braking steps through cells of its
        // map, which eq. (1) scores as infinite).
        assert!(
            t.executed_cost.is_finite(),
            "seed {seed}: executed cost {}",
            t.executed_cost
        );
    }
}
