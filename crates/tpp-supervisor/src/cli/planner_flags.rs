//! Flags shared by `da-tpp plan`, `da-tpp paths` and `da-tpp simulate` (`--time`, `--iterations`, `--seed`,
//! `--task-planner`), their checks, the exit code of a plan not found in time, and writing results to files.

use std::io::Write as _;
use std::path::Path;

use clap::{Args, ValueEnum};
use tpp_geom::World;

use super::CliError;
use crate::base::{BaseConfig, PlanBudget};
use crate::defaults::{DEFAULT_TIME_S, MAX_TIME_S};
use crate::solver::TaskPlannerKind;

/// Exit code when no plan was found within the deadline: a task landmark (or the goal) is neither reached
/// nor proven unreachable (`unconnected`, `CONTRACTS.md` section 2).
pub const EXIT_UNCONNECTED: u8 = 4;

/// The task planners on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum TaskPlannerArg {
    /// The native solver (exact when small enough, else heuristic). The default.
    Native,
    /// LPG-td, the paper's planner (Python package `up-lpg`, or `TPP_LPG`).
    Lpg,
    /// ENHSP (Python package `up-enhsp`, or `TPP_ENHSP_JAR`).
    Enhsp,
    /// Metric-FF (`TPP_METRIC_FF`).
    MetricFf,
}

impl From<TaskPlannerArg> for TaskPlannerKind {
    fn from(arg: TaskPlannerArg) -> Self {
        match arg {
            TaskPlannerArg::Native => TaskPlannerKind::Native,
            TaskPlannerArg::Lpg => TaskPlannerKind::Lpg,
            TaskPlannerArg::Enhsp => TaskPlannerKind::Enhsp,
            TaskPlannerArg::MetricFf => TaskPlannerKind::MetricFf,
        }
    }
}

/// The budget flags of `plan`, `paths` and `simulate`: `--time SECS` (a wall-clock deadline) or
/// `--iterations N` (a fixed amount of work, reproducible), never both (`CONTRACTS.md` section 2).
#[derive(Debug, Clone, Args)]
pub struct BudgetArgs {
    /// Wall-clock deadline in seconds, counted from the start of the command (loading, growth,
    /// post-processing and the task planner all count); default 1. The output may differ run to run.
    #[arg(long, value_name = "SECS", value_parser = parse_time, allow_negative_numbers = true)]
    pub time: Option<f64>,
    /// A fixed amount of work instead of time: this many tree-growth iterations (a whole number, at least
    /// 1). The same world, flags and seed then give the same output, byte for byte (time fields aside).
    #[arg(long, value_name = "N", value_parser = parse_iterations, allow_negative_numbers = true)]
    pub iterations: Option<u64>,
}

impl BudgetArgs {
    /// The budget the flags ask for: `--iterations N`, else `--time SECS` (default [`DEFAULT_TIME_S`]).
    ///
    /// # Errors
    /// Bad input (exit 2) when both are given.
    pub fn budget(&self) -> Result<PlanBudget, CliError> {
        match (self.time, self.iterations) {
            (Some(_), Some(_)) => Err(CliError::bad_input(
                "--time and --iterations cannot be used together: give a wall-clock deadline or a fixed amount \
                 of work, not both",
            )),
            (None, Some(n)) => Ok(PlanBudget::Iterations(n)),
            (time, None) => Ok(PlanBudget::from_secs(time.unwrap_or(DEFAULT_TIME_S))),
        }
    }

    /// The `--time` in seconds when the budget is a deadline (the default one included), else `None`.
    pub fn time_s(&self) -> Option<f64> {
        match self.iterations {
            Some(_) => None,
            None => Some(self.time.unwrap_or(DEFAULT_TIME_S)),
        }
    }
}

/// Parses `--time`: a finite number of seconds above 0 and at most [`MAX_TIME_S`].
fn parse_time(text: &str) -> Result<f64, String> {
    let allowed = || format!("--time takes a number of seconds above 0 and at most {MAX_TIME_S}, not {text}");
    let secs: f64 = text.trim().parse().map_err(|_| allowed())?;
    if secs.is_finite() && secs > 0.0 && secs <= MAX_TIME_S {
        Ok(secs)
    } else {
        Err(allowed())
    }
}

/// Parses `--iterations`: a whole number of at least 1.
fn parse_iterations(text: &str) -> Result<u64, String> {
    match text.trim().parse::<u64>() {
        Ok(n) if n >= 1 => Ok(n),
        _ => Err(format!("--iterations takes a whole number of at least 1, not {text}")),
    }
}

/// How the base planner runs.
#[derive(Debug, Clone, Args)]
pub struct PlanningArgs {
    /// `--time` or `--iterations`.
    #[command(flatten)]
    pub budget: BudgetArgs,
    /// Seed of every random choice (default: the world's planner.seed).
    #[arg(long, value_name = "K")]
    pub seed: Option<u64>,
    /// The task planner; an external one that fails is replaced by the native solver (with a note).
    #[arg(long, value_enum, value_name = "PLANNER", default_value = "native")]
    pub task_planner: TaskPlannerArg,
}

impl PlanningArgs {
    /// The base planner's settings for `world`.
    ///
    /// # Errors
    /// Bad input (exit 2) when both `--time` and `--iterations` are given.
    pub fn config(&self, world: &World) -> Result<BaseConfig, CliError> {
        let seed = self.seed.unwrap_or(world.planner.seed);
        Ok(BaseConfig {
            budget: self.budget.budget()?,
            seed,
        })
    }
}

/// Writes `text` to `path` (`-` for stdout).
///
/// # Errors
/// A failure (exit 1) naming the file when it cannot be written.
pub fn write_output(path: &Path, text: &str, what: &str) -> Result<(), CliError> {
    // Whole or not at all, never over an input (see `cli::output`).
    super::output::write_atomic(path, text.as_bytes()).map_err(|e| CliError {
        message: format!("{what}: {}", e.message),
        ..e
    })
}

/// Prints `text` on stdout.
///
/// # Errors
/// A failure (exit 1) when stdout is closed.
pub fn print_stdout(text: &str) -> Result<(), CliError> {
    std::io::stdout()
        .lock()
        .write_all(text.as_bytes())
        .map_err(|e| CliError::failure(format!("cannot write to stdout: {e}")))
}
