//! Plan and simulate from Rust: the base planner on a small world (multi-tree T-RRT*, exact pair costs, the
//! native task planner), then the full DA-TPP in simulation. A 2 m box the map does not show sits on the
//! straight way; the laser finds it, local correction drives round it, and the run ends without a collision.
//!
//! Run it with `cargo run -p tpp-supervisor --example plan_and_simulate`.

use tpp_supervisor::base::{plan, BaseConfig, PlanBudget};
use tpp_supervisor::sim::{simulate, trace::EventKind, SimConfig};
use tpp_supervisor::solver::{TaskPlannerKind, TaskSolver};

const WORLD: &str = r#"
[bounds]
min = [0.0, 0.0]
max = [40.0, 12.0]

[[obstacles]]
shape = "rect"
min = [19.0, 5.0]
max = [21.0, 7.0]
known = false

[[landmarks]]
name = "base"
at = [3.0, 6.0]

[[landmarks]]
name = "a"
at = [37.0, 6.0]
tasks = ["inspect"]

[mission]
start = "base"
goal = "base"
"#;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let world = tpp_geom::parse_world(WORLD, std::path::Path::new("example.toml"))?;
    let solver = TaskSolver::new(TaskPlannerKind::Native, 1);
    let config = BaseConfig {
        budget: PlanBudget::Iterations(2000),
        seed: 1,
    };
    let planned = plan(&world, &config, &solver)?;
    println!(
        "base plan: feasible {}, {} moves",
        planned.sequence.is_feasible(),
        planned.sequence.moves().count()
    );
    for m in planned.sequence.moves() {
        println!("  move to landmark {} along {} points", m.to.index(), m.path.len());
    }
    let sim = SimConfig {
        iterations_per_second: 100,
        ..SimConfig::new(config)
    };
    let run = simulate(&world, &sim, &solver)?;
    println!(
        "simulation: completed {}, collisions {}, scans that changed the map {}, local corrections {}",
        run.trace.completed,
        run.trace.collisions,
        run.trace.events_of(EventKind::ObstacleDetected).count(),
        run.trace.events_of(EventKind::LocalCorrection).count()
    );
    Ok(())
}
