//! `paths`, `plan`, `task`, `simulate` and `generate`: each builds the command line's own arguments and
//! answers through the function the command prints through, on a watched thread ([`crate::watched`]).

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use clap::{Parser, ValueEnum};
use pyo3::prelude::*;
use tpp_geom::{Space, World};
use tpp_supervisor::base::plan_in;
use tpp_supervisor::cli::planner_flags::{BudgetArgs, PlanningArgs, TaskPlannerArg};
use tpp_supervisor::cli::{
    generate as cli_gen, paths as cli_paths, plan as cli_plan, simulate as cli_sim, task as cli_task, CliError,
};
use tpp_supervisor::plan::PlanJson;
use tpp_supervisor::sim::{simulate_with, SimHooks};
use tpp_supervisor::solver::TaskSolver;
use tpp_trrt::watch::Watch;

use crate::errors;
use crate::trace::NativeTrace;
use crate::watched;
use crate::world::NativeWorld;

/// The budget flags, parsed by the command line's own parser (its checks and sentences).
#[derive(Parser)]
#[command(name = "da-tpp")]
struct Flags {
    #[command(flatten)]
    budget: BudgetArgs,
}

/// `--time` and `--iterations` as the command line would take them.
fn budget_args(py: Python<'_>, time: Option<f64>, iterations: Option<i128>) -> PyResult<BudgetArgs> {
    let mut argv = vec!["da-tpp".to_string()];
    if let Some(t) = time {
        argv.extend(["--time".to_string(), format!("{t}")]);
    }
    if let Some(n) = iterations {
        argv.extend(["--iterations".to_string(), n.to_string()]);
    }
    let flags = Flags::try_parse_from(argv).map_err(|e| {
        let why = std::error::Error::source(&e).map_or_else(|| e.to_string(), |s| s.to_string());
        errors::bad_input(py, why.replace("--time", "time").replace("--iterations", "iterations"))
    })?;
    // Both given is refused where the command line refuses it.
    flags.budget.budget().map_err(|e| errors::cli(py, e))?;
    Ok(flags.budget)
}

/// A seed as the command line takes it (a whole number >= 0).
fn seed_arg(py: Python<'_>, seed: Option<i128>) -> PyResult<Option<u64>> {
    seed.map(|s| {
        u64::try_from(s)
            .map_err(|_| errors::bad_input(py, format!("seed takes a whole number from 0 to {}, not {s}", u64::MAX)))
    })
    .transpose()
}

/// A value of a command-line enum by its name on the command line.
fn choice<T: ValueEnum>(py: Python<'_>, what: &str, name: &str) -> PyResult<T> {
    T::from_str(name, false).map_err(|_| {
        let names: Vec<String> = T::value_variants()
            .iter()
            .filter_map(|v| v.to_possible_value().map(|p| p.get_name().to_string()))
            .collect();
        errors::bad_input(py, format!("{what} must be one of {}, not {name:?}", names.join(", ")))
    })
}

fn planning_args(
    py: Python<'_>,
    time: Option<f64>,
    iterations: Option<i128>,
    seed: Option<i128>,
    task_planner: &str,
) -> PyResult<PlanningArgs> {
    Ok(PlanningArgs {
        budget: budget_args(py, time, iterations)?,
        seed: seed_arg(py, seed)?,
        task_planner: choice::<TaskPlannerArg>(py, "task_planner", task_planner)?,
    })
}

/// Runs `job` on a watched thread ([`watched::run`]) after the check `validate` adds, which builds the space of
/// the known obstacles the planners start from; the answer and whether `on_progress` stopped the growth.
fn on_world<T, F>(
    py: Python<'_>,
    world: &NativeWorld,
    on_progress: Option<Bound<'_, PyAny>>,
    job: F,
) -> PyResult<(T, bool)>
where
    T: Send + 'static,
    F: FnOnce(&Arc<World>, Space, &Watch) -> Result<T, CliError> + Send + 'static,
{
    let (w, file) = (Arc::clone(&world.world), world.file.clone());
    let out = watched::run(py, on_progress.as_ref(), move |watch| {
        let space = tpp_supervisor::cli::load::planner_can_start(&w, &file)?;
        job(&w, space, watch)
    })?;
    Ok((out.value.map_err(|e| errors::cli(py, e))?, out.stopped))
}

/// `da-tpp paths WORLD --json`: the JSON text of section 6, and whether `on_progress` stopped the growth.
#[pyfunction]
#[pyo3(signature = (world, time=None, iterations=None, seed=None, on_progress=None))]
pub fn paths(
    py: Python<'_>,
    world: &NativeWorld,
    time: Option<f64>,
    iterations: Option<i128>,
    seed: Option<i128>,
    on_progress: Option<Bound<'_, PyAny>>,
) -> PyResult<(String, bool)> {
    let start = Instant::now();
    let args = cli_paths::PathsArgs {
        world: world.file.clone(),
        budget: budget_args(py, time, iterations)?,
        seed: seed_arg(py, seed)?,
        json: true,
    };
    on_world(py, world, on_progress, move |w, space, _| {
        cli_paths::paths_output(w, space, &args, start)
    })
}

/// `da-tpp plan WORLD --json`: the JSON text of section 3 (with its newline), the exit code (0, 3 or 4)
/// and whether `on_progress` stopped the growth.
#[pyfunction]
#[pyo3(signature = (world, time=None, iterations=None, seed=None, task_planner="native".to_string(), on_progress=None))]
pub fn plan(
    py: Python<'_>,
    world: &NativeWorld,
    time: Option<f64>,
    iterations: Option<i128>,
    seed: Option<i128>,
    task_planner: String,
    on_progress: Option<Bound<'_, PyAny>>,
) -> PyResult<(String, u8, bool)> {
    let started = Instant::now();
    let args = planning_args(py, time, iterations, seed, &task_planner)?;
    let ((json, code), stopped) = on_world(py, world, on_progress, move |w, space, _| {
        let config = args.config(w)?;
        let solver = TaskSolver::new(args.task_planner.into(), config.seed);
        let out = plan_in(w, space, &config, &solver, started).map_err(|e| CliError::failure(e.to_string()))?;
        let json = PlanJson::new(w, &out.sequence, &out.meta);
        Ok((json.to_json_string(), cli_plan::exit_code(&json)))
    })?;
    Ok((json, code, stopped))
}

/// `da-tpp task PROBLEM.json`: the JSON line (without its newline) and the exit code (0 or 3). `problem` is
/// the problem's JSON text; `name` stands for its file in messages.
#[pyfunction]
#[pyo3(signature = (problem, name, solver="auto".to_string(), time=1.0, seed=1))]
pub fn task(
    py: Python<'_>,
    problem: String,
    name: String,
    solver: String,
    time: f64,
    seed: i128,
) -> PyResult<(String, u8)> {
    let budget = cli_task::budget(time).map_err(|e| errors::cli(py, e))?;
    let args = cli_task::TaskArgs {
        problem: PathBuf::from(&name),
        solver: choice(py, "solver", &solver)?,
        time,
        seed: seed_arg(py, Some(seed))?.unwrap_or(1),
    };
    let out = watched::run(py, None, move |_| cli_task::solve_text(&problem, &name, &args, &budget))?;
    out.value.map_err(|e| errors::cli(py, e))
}

/// `da-tpp simulate WORLD`: the run (trace, initial plan, recording when `record`).
#[pyfunction]
#[pyo3(signature = (world, time=None, iterations=None, seed=None, task_planner="native".to_string(), anytime_rate=400.0,
    anytime_period=None, realtime=false, record=true, on_progress=None))]
#[allow(clippy::too_many_arguments)]
pub fn simulate(
    py: Python<'_>,
    world: &NativeWorld,
    time: Option<f64>,
    iterations: Option<i128>,
    seed: Option<i128>,
    task_planner: String,
    anytime_rate: f64,
    anytime_period: Option<f64>,
    realtime: bool,
    record: bool,
    on_progress: Option<Bound<'_, PyAny>>,
) -> PyResult<(NativeTrace, bool)> {
    let args = cli_sim::SimulateArgs {
        world: world.file.clone(),
        planning: planning_args(py, time, iterations, seed, &task_planner)?,
        trace: None,
        svg: None,
        html: None,
        mcap: None,
        realtime,
        anytime_rate,
        anytime_period: anytime_period.unwrap_or(tpp_supervisor::defaults::ANYTIME_PERIOD_S),
    };
    let file = world.file.clone();
    on_world(py, world, on_progress, move |w, _, watch| {
        let (config, solver) = cli_sim::sim_config(&args, w)?;
        let stop = || watch.stopped();
        let hooks = SimHooks {
            should_stop: Some(&stop),
            record,
        };
        let run = simulate_with(w, &config, &solver, hooks).map_err(|e| CliError::failure(e.to_string()))?;
        Ok(NativeTrace::new(Arc::clone(w), file, run))
    })
}

/// `da-tpp generate KIND ...`: the world TOML it prints.
#[pyfunction]
#[pyo3(signature = (kind, size=100.0, landmarks=8, seed=1, layout=None, unknown=None, density=None, name=None,
    movers=0, transient=0))]
#[allow(clippy::too_many_arguments)]
pub fn generate(
    py: Python<'_>,
    kind: String,
    size: f64,
    landmarks: usize,
    seed: i128,
    layout: Option<String>,
    unknown: Option<f64>,
    density: Option<f64>,
    name: Option<String>,
    movers: usize,
    transient: usize,
) -> PyResult<String> {
    let args = cli_gen::GenerateArgs {
        kind: choice(py, "kind", &kind)?,
        size,
        landmarks,
        seed: seed_arg(py, Some(seed))?.unwrap_or(1),
        layout: layout.map(|l| choice(py, "layout", &l)).transpose()?,
        unknown,
        density,
        name,
        movers,
        transients: transient,
    };
    py.detach(|| cli_gen::world_text(&args)).map_err(|e| errors::cli(py, e))
}
