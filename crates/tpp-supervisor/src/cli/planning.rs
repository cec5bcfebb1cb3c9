//! Flags shared by `da-tpp plan` and `da-tpp simulate` (`--time`, `--seed`, `--task-planner`,
//! `--wall-clock`), their checks, and writing results to files.

use std::io::Write as _;
use std::path::Path;

use clap::{Args, ValueEnum};
use tpp_geom::World;

use super::CliError;
use crate::base::{BaseConfig, PlanBudget};
use crate::defaults::{DEFAULT_TIME_S, MAX_TIME_S};
use crate::solver::TaskPlannerKind;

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

/// How the base planner runs.
#[derive(Debug, Clone, Args)]
pub struct PlanningArgs {
    /// Path-planning budget in seconds. By default it buys a fixed amount of work (multi-tree iterations at
    /// the nominal rate of docs/PERFORMANCE.md), so runs are reproducible; see --wall-clock. The planner goes
    /// on past it until the landmarks are connected, up to 20 times the budget.
    #[arg(long, value_name = "SECS", default_value_t = DEFAULT_TIME_S)]
    pub time: f64,
    /// Seed of every random choice (default: the world's planner.seed).
    #[arg(long, value_name = "K")]
    pub seed: Option<u64>,
    /// The task planner; an external one that fails is replaced by the native solver (with a note).
    #[arg(long, value_enum, value_name = "PLANNER", default_value = "native")]
    pub task_planner: TaskPlannerArg,
    /// Spend --time in wall-clock seconds instead of a fixed amount of work (NOT reproducible).
    #[arg(long)]
    pub wall_clock: bool,
}

impl PlanningArgs {
    /// The base planner's settings for `world`.
    ///
    /// # Errors
    /// Bad input (exit 2) when `--time` is not a number of seconds in [0, 86400].
    pub fn config(&self, world: &World) -> Result<BaseConfig, CliError> {
        if !(self.time.is_finite() && (0.0..=MAX_TIME_S).contains(&self.time)) {
            return Err(CliError::bad_input(format!(
                "--time {} is out of range: allowed 0 to {MAX_TIME_S} seconds",
                self.time
            )));
        }
        let seed = self.seed.unwrap_or(world.planner.seed);
        Ok(BaseConfig {
            budget: PlanBudget::from_secs(self.time, self.wall_clock),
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
