//! ENHSP, the Expressive Numeric Heuristic Search Planner (Scala, "Landmarks for numeric planning problems",
//! IJCAI 2017; Scala et al., "Interval-based relaxation for general numeric planning", ECAI 2016).
//!
//! Run as `java -jar enhsp.jar -o domain.pddl -f problem.pddl -sp plan.txt [-planner P] [-anytime -timeout S]`.
//! The plan is read from the last `Found Plan:` block of stdout (anytime runs print one per improvement), else
//! from the `-sp` file. `Problem unsolvable` with no plan block means no plan exists; the exit code is 0 either
//! way.

use std::ffi::OsString;
use std::path::Path;
use std::sync::OnceLock;
use std::time::Duration;

use crate::budget::Budget;
use crate::external::locate::{locate_enhsp, process_env};
use crate::external::run::RunOutput;
use crate::external::{own_time_flag, solve_external, ExternalError, Invocation, Job, DEFAULT_TIME_LIMIT};
use crate::ids::Node;
use crate::pddl::parse::{parse_bare_plan, parse_enhsp_stdout, ParseError, PlannerOutput};
use crate::pddl::PddlOptions;
use crate::planner::{TaskError, TaskPlanner};
use crate::problem::TaskProblem;
use crate::task_plan::TaskPlan;

/// Settings of [`Enhsp`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct EnhspConfig {
    /// `-planner` (for example `sat-hadd`, `opt-hrmax`); `None` keeps ENHSP's default (greedy best-first).
    pub planner: Option<String>,
    /// `-anytime`: keep improving until the time limit (passed as `-timeout`). Default false.
    pub anytime: bool,
    /// Longest run; the budget may shorten it. Default [`DEFAULT_TIME_LIMIT`].
    pub time_limit: Duration,
    /// The encoding. Default closure moves, tasks grouped per landmark.
    pub pddl: PddlOptions,
}

impl Default for EnhspConfig {
    fn default() -> Self {
        Self {
            planner: None,
            anytime: false,
            time_limit: DEFAULT_TIME_LIMIT,
            pddl: PddlOptions::default(),
        }
    }
}

/// ENHSP as a task planner.
#[derive(Debug, Clone, Default)]
pub struct Enhsp {
    /// Its settings.
    pub config: EnhspConfig,
    invocation: OnceLock<Result<Invocation, ExternalError>>,
}

impl Enhsp {
    /// ENHSP found as [`locate_enhsp`] describes (on first use).
    pub fn new(config: EnhspConfig) -> Self {
        Self {
            config,
            invocation: OnceLock::new(),
        }
    }

    /// ENHSP run through `invocation` (for example `java -jar /path/enhsp.jar`).
    pub fn with_invocation(config: EnhspConfig, invocation: Invocation) -> Self {
        Self {
            config,
            invocation: OnceLock::from(Ok(invocation)),
        }
    }

    fn args(&self, limit: Duration) -> Vec<OsString> {
        let mut args: Vec<OsString> = ["-o", "domain.pddl", "-f", "problem.pddl", "-sp", "plan.txt"]
            .map(OsString::from)
            .to_vec();
        if let Some(p) = &self.config.planner {
            args.extend(["-planner".into(), p.into()]);
        }
        if self.config.anytime {
            args.extend(["-anytime".into(), "-timeout".into(), own_time_flag(limit).into()]);
        }
        args
    }
}

/// Reads ENHSP's result from stdout, falling back to the `-sp` file.
pub(crate) fn read_enhsp(dir: &Path, out: &RunOutput) -> Result<PlannerOutput, ParseError> {
    // A run killed at its limit may stop inside a plan block: keep only the complete ones.
    let complete = match out.stdout.rfind("Plan-Length:") {
        Some(at) if out.timed_out => &out.stdout[..at + out.stdout[at..].find('\n').unwrap_or(out.stdout.len() - at)],
        _ => out.stdout.as_str(),
    };
    match parse_enhsp_stdout(complete) {
        Ok(result) => Ok(result),
        Err(e) => match std::fs::read_to_string(dir.join("plan.txt")) {
            Ok(text) => parse_bare_plan(&text).map(PlannerOutput::Plan),
            Err(_) => Err(e),
        },
    }
}

impl TaskPlanner for Enhsp {
    fn name(&self) -> &str {
        "enhsp"
    }

    fn solve_warm(&self, problem: &TaskProblem, budget: &Budget, _: Option<&[Node]>) -> Result<TaskPlan, TaskError> {
        let locate = || self.invocation.get_or_init(|| locate_enhsp(&process_env)).clone();
        let args = |limit| self.args(limit);
        let job = Job {
            planner: "ENHSP",
            solver: "enhsp",
            pddl: self.config.pddl,
            time_limit: self.config.time_limit,
            anytime: self.config.anytime,
            locate: &locate,
            args: &args,
            read: &read_enhsp,
        };
        solve_external(&job, problem, budget)
    }
}
