//! `da-tpp plan WORLD [--time SECS | --iterations N] [--seed K] [--task-planner native|lpg|enhsp|metric-ff]
//! [--json] [--svg FILE] [--pddl DIR]`: the base planner (`CONTRACTS.md` sections 2 and 3).
//!
//! Without `--json` it prints a readable summary; with it, the JSON of section 3. `--svg FILE` draws the plan
//! over the world; `--pddl DIR` writes `domain.pddl` and `problem.pddl`, the task problem as the PDDL planners
//! are given it. When a task landmark (or the goal) cannot be reached the rest is planned, the landmark is
//! listed in `unreachable` when that is proven (exit 3), else in `unconnected` (exit 4); `feasible` is then
//! false. `--time` is a deadline from the start of the command (loading included). An external task planner that fails
//! is reported on stderr in one sentence and the native solver answers instead (`task_planner_note`).

use std::fmt::Write as _;
use std::path::PathBuf;

use clap::Args;
use tpp_geom::World;

use super::common::load_plannable_world;
use super::planning::{print_stdout, write_output, PlanningArgs, EXIT_UNCONNECTED};
use super::{CliError, CliResult, EXIT_NO_PLAN, EXIT_OK};
use crate::base::{plan_from, BasePlan};
use crate::plan::{Action, ActionSequence, PlanJson};
use crate::solver::TaskSolver;
use crate::svg::plan::{draw_moves, MovePath};
use crate::svg::{render_world, RenderOptions};

/// Arguments of `da-tpp plan`.
#[derive(Debug, Args)]
pub struct PlanArgs {
    /// The world file (TOML).
    pub world: PathBuf,
    /// Budget, seed and task planner.
    #[command(flatten)]
    pub planning: PlanningArgs,
    /// Print the plan as JSON (CONTRACTS.md section 3) instead of a summary.
    #[arg(long)]
    pub json: bool,
    /// Draw the plan over the world into this SVG file.
    #[arg(long, value_name = "FILE")]
    pub svg: Option<PathBuf>,
    /// Write the PDDL domain and problem of the task problem that was solved into this directory.
    #[arg(long, value_name = "DIR")]
    pub pddl: Option<PathBuf>,
}

/// Runs `da-tpp plan`.
pub fn run(args: &PlanArgs) -> CliResult {
    let started = std::time::Instant::now();
    let world = load_plannable_world(&args.world)?;
    let config = args.planning.config(&world)?;
    let solver = TaskSolver::new(args.planning.task_planner.into(), config.seed);
    let progress = args
        .planning
        .budget
        .time_s()
        .map(|s| crate::progress::Reporter::deadline("plan", s));
    let out = plan_from(&world, &config, &solver, started).map_err(|e| CliError::failure(e.to_string()))?;
    drop(progress);
    if let Some(note) = &out.meta.task_planner_note {
        eprintln!("da-tpp: {note}; the native solver planned the tasks instead");
    }
    if let Some(dir) = &args.pddl {
        write_pddl(dir, &solver, &out)?;
    }
    if let Some(file) = &args.svg {
        write_output(file, &plan_svg(&world, &out.sequence), "SVG")?;
    }
    let json = PlanJson::new(&world, &out.sequence, &out.meta);
    let text = if args.json {
        json.to_json_string()
    } else {
        summary(&world, &out, &json)
    };
    print_stdout(&text)?;
    Ok(if out.sequence.is_feasible() {
        EXIT_OK
    } else if json.unreachable.is_empty() {
        EXIT_UNCONNECTED
    } else {
        EXIT_NO_PLAN
    })
}

fn write_pddl(dir: &std::path::Path, solver: &TaskSolver, out: &BasePlan) -> Result<(), CliError> {
    std::fs::create_dir_all(dir)
        .map_err(|e| CliError::failure(format!("cannot create the PDDL directory {}: {e}", dir.display())))?;
    let task = solver.pddl(&out.problem);
    write_output(&dir.join("domain.pddl"), &task.domain, "PDDL domain")?;
    write_output(&dir.join("problem.pddl"), &task.problem, "PDDL problem")
}

/// The SVG of `sequence` drawn over `world`.
pub fn plan_svg(world: &World, sequence: &ActionSequence) -> String {
    let mut scene = render_world(world, &RenderOptions::default());
    let moves: Vec<MovePath> = sequence
        .moves()
        .map(|m| MovePath {
            from: m.from.name(world).to_string(),
            to: world.landmark(m.to).name.clone(),
            path: m.path.clone(),
        })
        .collect();
    draw_moves(&mut scene, &moves, "plan", Some("planned move (badge = order)"));
    scene.to_string()
}

/// The readable summary of a plan.
fn summary(world: &World, out: &BasePlan, json: &PlanJson) -> String {
    let mut s = String::new();
    let status = if json.feasible { "feasible" } else { "NOT feasible" };
    let optimal = if json.task_optimal { ", optimal order" } else { "" };
    let _ = writeln!(
        s,
        "plan for \"{}\" (seed {}): {status}, cost {:.3}, length {:.3} m, {} moves",
        json.world,
        json.seed,
        json.total_cost,
        json.total_length,
        out.sequence.moves().count()
    );
    let _ = writeln!(
        s,
        "task planner {} ({}{optimal}); path layer {} iterations, {} vertices; planned in {:.3} s",
        json.task_planner, json.task_solver, json.iterations, json.vertices, json.planning_time_s
    );
    for (i, step) in out.sequence.steps.iter().enumerate() {
        match step {
            Action::Move(m) => {
                let _ = writeln!(
                    s,
                    "{:>4}. move {} -> {}: cost {:.3}, length {:.3} m, {} points",
                    i + 1,
                    m.from.name(world),
                    world.landmark(m.to).name,
                    m.cost,
                    m.length,
                    m.path.len()
                );
            }
            Action::Task(t) => {
                let _ = writeln!(s, "{:>4}. {} at {}", i + 1, t.name, world.landmark(t.at).name);
            }
        }
    }
    if !json.unreachable.is_empty() {
        let _ = writeln!(s, "unreachable: {}", json.unreachable.join(", "));
    }
    if !json.unconnected.is_empty() {
        let _ = writeln!(s, "not connected within the budget: {}", json.unconnected.join(", "));
    }
    s
}
