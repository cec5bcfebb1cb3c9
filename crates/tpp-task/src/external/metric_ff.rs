//! Metric-FF (Hoffmann, "The Metric-FF planning system: translating 'ignoring delete lists' to numeric state
//! variables", JAIR 20, 2003), which the paper names as the slower, globally minded alternative.
//!
//! Run as `ff -o domain.pddl -f problem.pddl [-s S] [-w W]`. Metric-FF has no time-limit flag (the wall-clock
//! kill is the only limit) and prints the plan to stdout only; see [`parse_metric_ff_stdout`] for the format.
//! It is on no package registry: point `TPP_METRIC_FF` at a build.

use std::ffi::OsString;
use std::path::Path;
use std::sync::OnceLock;
use std::time::Duration;

use crate::budget::Budget;
use crate::external::locate::{locate_metric_ff, process_env};
use crate::external::run::RunOutput;
use crate::external::{solve_external, ExternalError, Invocation, Job, DEFAULT_TIME_LIMIT};
use crate::ids::Node;
use crate::pddl::parse::{parse_metric_ff_stdout, ParseError, PlannerOutput};
use crate::pddl::PddlOptions;
use crate::planner::{TaskError, TaskPlanner};
use crate::problem::TaskProblem;
use crate::task_plan::TaskPlan;

/// Settings of [`MetricFf`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MetricFfConfig {
    /// `-s` search configuration (0 to 5; Metric-FF 2.1's default 5 is enforced hill-climbing then A*epsilon);
    /// `None` keeps the default.
    pub search: Option<u8>,
    /// `-w` heuristic weight for searches 3 to 5; `None` keeps the default (5).
    pub weight: Option<f64>,
    /// Longest run; the budget may shorten it. Default [`DEFAULT_TIME_LIMIT`].
    pub time_limit: Duration,
    /// The encoding. Default closure moves, tasks grouped per landmark.
    pub pddl: PddlOptions,
}

impl Default for MetricFfConfig {
    fn default() -> Self {
        Self {
            search: None,
            weight: None,
            time_limit: DEFAULT_TIME_LIMIT,
            pddl: PddlOptions::default(),
        }
    }
}

/// Metric-FF as a task planner.
#[derive(Debug, Clone, Default)]
pub struct MetricFf {
    /// Its settings.
    pub config: MetricFfConfig,
    invocation: OnceLock<Result<Invocation, ExternalError>>,
}

impl MetricFf {
    /// Metric-FF found as [`locate_metric_ff`] describes (on first use).
    pub fn new(config: MetricFfConfig) -> Self {
        Self {
            config,
            invocation: OnceLock::new(),
        }
    }

    /// Metric-FF run through `invocation`.
    pub fn with_invocation(config: MetricFfConfig, invocation: Invocation) -> Self {
        Self {
            config,
            invocation: OnceLock::from(Ok(invocation)),
        }
    }

    fn args(&self) -> Vec<OsString> {
        let mut args: Vec<OsString> = ["-o", "domain.pddl", "-f", "problem.pddl"].map(OsString::from).to_vec();
        if let Some(s) = self.config.search {
            args.extend(["-s".into(), s.to_string().into()]);
        }
        if let Some(w) = self.config.weight {
            args.extend(["-w".into(), w.to_string().into()]);
        }
        args
    }
}

fn read_metric_ff(_: &Path, out: &RunOutput) -> Result<PlannerOutput, ParseError> {
    parse_metric_ff_stdout(&out.stdout)
}

impl TaskPlanner for MetricFf {
    fn name(&self) -> &str {
        "metric-ff"
    }

    fn solve_warm(&self, problem: &TaskProblem, budget: &Budget, _: Option<&[Node]>) -> Result<TaskPlan, TaskError> {
        let locate = || self.invocation.get_or_init(|| locate_metric_ff(&process_env)).clone();
        let args = |_| self.args();
        let job = Job {
            planner: "Metric-FF",
            solver: "metric-ff",
            pddl: self.config.pddl,
            time_limit: self.config.time_limit,
            anytime: false,
            locate: &locate,
            args: &args,
            read: &read_metric_ff,
        };
        solve_external(&job, problem, budget)
    }
}
