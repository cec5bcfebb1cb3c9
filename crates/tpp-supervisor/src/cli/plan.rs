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
use tpp_geom::{LandmarkId, World};

use super::load::load_plannable_world_and_space;
use super::planner_flags::{print_stdout, write_output, PlanningArgs, EXIT_UNCONNECTED};
use super::watchdog::{self, Watchdog};
use super::{CliError, CliResult, EXIT_NO_PLAN, EXIT_OK};
use crate::base::{plan_in, BasePlan};
use crate::plan::{Action, ActionSequence, PlanJson, PlanMeta, TaskAction};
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
    let (world, space) = load_plannable_world_and_space(&args.world)?;
    let config = args.planning.config(&world)?;
    let solver = TaskSolver::new(args.planning.task_planner.into(), config.seed);
    let _watchdog = args.planning.budget.time_s().map(|time_s| {
        let (json, code) = fallback(&world, config.seed);
        let as_json = args.json;
        Watchdog::arm(
            started,
            time_s,
            move || {
                let mut json = json;
                json.planning_time_s = started.elapsed().as_secs_f64();
                if as_json {
                    json.to_json_string()
                } else {
                    summary_head(&json, 0) + &summary_tail(&json)
                }
            },
            code,
        )
    });
    let progress = args
        .planning
        .budget
        .time_s()
        .map(|s| crate::progress::Reporter::deadline("plan", s));
    let out = plan_in(&world, space, &config, &solver, started);
    // From here on this command answers, not the watchdog (an error is an answer too).
    let _answer = watchdog::answer();
    let out = out.map_err(|e| CliError::failure(e.to_string()))?;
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
    let code = exit_code(&json);
    // A map of a million obstacles takes a second to free; the process ends now anyway.
    std::mem::forget(out);
    std::mem::forget(world);
    Ok(code)
}

/// The exit code of a plan: 0 feasible, 3 when a landmark is proven unreachable, else 4.
pub fn exit_code(json: &PlanJson) -> u8 {
    if json.feasible {
        EXIT_OK
    } else if json.unreachable.is_empty() {
        EXIT_UNCONNECTED
    } else {
        EXIT_NO_PLAN
    }
}

/// The answer of a plan that connected nothing within the deadline, with its exit code: the start's own
/// tasks (done where the robot stands, in the native solver's trivial order), every other task landmark and
/// the goal listed as not connected.
fn fallback(world: &World, seed: u64) -> (PlanJson, u8) {
    let start = world.mission.start;
    let steps = world.landmark(start).tasks.iter().enumerate();
    let steps = steps.map(|(index, name)| {
        Action::Task(TaskAction {
            name: name.clone(),
            at: start,
            index,
        })
    });
    let mut unconnected: Vec<LandmarkId> = (0..world.landmarks.len())
        .map(LandmarkId::from_index)
        .filter(|&id| id != start && !world.landmark(id).tasks.is_empty())
        .collect();
    unconnected.extend(world.mission.goal.filter(|&g| g != start));
    let sequence = ActionSequence {
        steps: steps.collect(),
        unreachable: unconnected.clone(),
        solver: "native-exact".into(),
        optimal: true,
    };
    let meta = PlanMeta {
        seed,
        task_planner: "native".into(),
        task_planner_note: None,
        planning_time_s: 0.0,
        iterations: 0,
        vertices: 0,
        unconnected,
    };
    let json = PlanJson::new(world, &sequence, &meta);
    let code = exit_code(&json);
    (json, code)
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
    let mut s = summary_head(json, out.sequence.moves().count());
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
    s + &summary_tail(json)
}

/// The summary's first two lines: verdict, cost and planner.
fn summary_head(json: &PlanJson, moves: usize) -> String {
    let mut s = String::new();
    let status = if json.feasible { "feasible" } else { "NOT feasible" };
    let optimal = if json.task_optimal { ", optimal order" } else { "" };
    let _ = writeln!(
        s,
        "plan for \"{}\" (seed {}): {status}, cost {:.3}, length {:.3} m, {moves} moves",
        json.world, json.seed, json.total_cost, json.total_length,
    );
    let _ = writeln!(
        s,
        "task planner {} ({}{optimal}); path layer {} iterations, {} vertices; planned in {:.3} s",
        json.task_planner, json.task_solver, json.iterations, json.vertices, json.planning_time_s
    );
    s
}

/// The summary's last lines: what was not reached.
fn summary_tail(json: &PlanJson) -> String {
    let mut s = String::new();
    if !json.unreachable.is_empty() {
        let _ = writeln!(s, "unreachable: {}", json.unreachable.join(", "));
    }
    if !json.unconnected.is_empty() {
        let _ = writeln!(s, "not connected within the budget: {}", json.unconnected.join(", "));
    }
    s
}
