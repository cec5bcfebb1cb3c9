//! External PDDL planners as [`TaskPlanner`](crate::TaskPlanner)s: [`Lpg`] (LPG-td, the paper's choice),
//! [`Enhsp`] and [`MetricFf`].
//!
//! Each solve writes the domain and problem ([`crate::pddl::PddlWriter`]) into a private temporary directory,
//! runs the planner there with a wall-clock limit (the budget's remaining time, capped by the planner's own
//! `time_limit`), kills its whole process group when the limit passes (an anytime mode then keeps the best
//! plan it had written, any other mode fails with [`ExternalError::TimedOut`]), reads the plan from its output and
//! files, simulates the plan against the problem and recomputes its cost from the matrix; the planner's own
//! printed cost is never used. A problem with nothing to plan (no task landmark to visit, no goal to reach) is
//! answered without starting the planner. Failures are typed ([`ExternalError`]).
//!
//! Where the executables come from: [`locate`].

pub mod enhsp;
pub mod locate;
pub mod lpg;
pub mod metric_ff;
mod run;

use std::ffi::OsString;
use std::path::Path;
use std::time::Duration;

use thiserror::Error;

pub use enhsp::{Enhsp, EnhspConfig};
pub use lpg::{Lpg, LpgConfig, LpgMode};
pub use metric_ff::{MetricFf, MetricFfConfig};
pub use run::Invocation;

use crate::budget::Budget;
use crate::pddl::parse::{ParseError, PlannerOutput};
use crate::pddl::{decode, PddlOptions, PddlWriter};
use crate::planner::TaskError;
use crate::prepared::PreparedProblem;
use crate::problem::TaskProblem;
use crate::task_plan::TaskPlan;
use run::{run, tail, RunOutput};

/// Default [`LpgConfig::time_limit`] (and the others'): the longest a planner may run when the budget sets no
/// limit.
pub const DEFAULT_TIME_LIMIT: Duration = Duration::from_secs(60);

/// Why an external planner gave no plan.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ExternalError {
    /// The executable was not found.
    #[error("{planner} was not found (tried: {tried})")]
    NotFound {
        /// The planner.
        planner: &'static str,
        /// What was tried.
        tried: String,
    },
    /// The executable could not be started, or its working directory could not be written.
    #[error("could not run {planner} ({program}): {message}")]
    Io {
        /// The planner.
        planner: &'static str,
        /// The executable.
        program: String,
        /// The operating system's message.
        message: String,
    },
    /// The planner ran past its time limit and was killed.
    #[error("{planner} did not finish within its limit of {limit_s} s and was killed")]
    TimedOut {
        /// The planner.
        planner: &'static str,
        /// The limit in seconds.
        limit_s: f64,
    },
    /// The planner failed without printing a plan.
    #[error(
        "{planner} crashed ({status}) without printing a plan; {}",
        last_words(stderr_tail, stdout_tail)
    )]
    Crashed {
        /// The planner.
        planner: &'static str,
        /// Its exit status.
        status: String,
        /// The last lines of its standard error.
        stderr_tail: String,
        /// The last lines of its standard output (LPG-td reports its own limits there).
        stdout_tail: String,
    },
    /// The planner's output could not be read.
    #[error("{planner} printed output that is not a plan: {reason}")]
    Unparsable {
        /// The planner.
        planner: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// The planner's plan does not solve the problem.
    #[error("{planner} returned a plan that does not solve the problem: {reason}")]
    PlanInvalid {
        /// The planner.
        planner: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// The planner reports that no plan exists.
    #[error("{planner} reports that the problem has no plan")]
    Unsolvable {
        /// The planner.
        planner: &'static str,
    },
}

/// The end of stderr, or of stdout when stderr is empty, for [`ExternalError::Crashed`].
fn last_words(stderr_tail: &str, stdout_tail: &str) -> String {
    if stderr_tail.is_empty() {
        format!("stderr is empty; end of its stdout: {stdout_tail:?}")
    } else {
        format!("end of its stderr: {stderr_tail:?}")
    }
}

/// One external solve: who, with what, and how to read the result.
pub(crate) struct Job<'a> {
    /// The planner's display name (`LPG-td`).
    pub planner: &'static str,
    /// Name reported in plans (`lpg`).
    pub solver: &'static str,
    /// The encoding.
    pub pddl: PddlOptions,
    /// Cap on the run time.
    pub time_limit: Duration,
    /// True for anytime modes (LPG-td `-n`, ENHSP `-anytime`): when the limit kills the planner, the best plan
    /// it wrote so far is used.
    pub anytime: bool,
    /// Where the executable is.
    pub locate: &'a dyn Fn() -> Result<Invocation, ExternalError>,
    /// The planner's arguments, given the run's time limit; files are `domain.pddl` and `problem.pddl` in the
    /// working directory.
    pub args: &'a dyn Fn(Duration) -> Vec<OsString>,
    /// Reads the outcome from the output and the working directory.
    pub read: &'a dyn Fn(&Path, &RunOutput) -> Result<PlannerOutput, ParseError>,
}

/// Runs a job on a problem.
pub(crate) fn solve_external(job: &Job<'_>, problem: &TaskProblem, budget: &Budget) -> Result<TaskPlan, TaskError> {
    let prepared = PreparedProblem::new(problem);
    let origin = prepared.origin();
    if prepared.required().is_empty() && prepared.goal().is_none_or(|g| g == origin) {
        // Nothing to plan: the origin's own tasks, no move.
        return prepared.plan(&[], true, job.solver).ok_or(TaskError::NoRoute {
            solver: job.solver.to_string(),
        });
    }
    let invocation = (job.locate)()?;
    let io = |e: std::io::Error| ExternalError::Io {
        planner: job.planner,
        program: invocation.program.display().to_string(),
        message: e.to_string(),
    };
    let task = PddlWriter::new(job.pddl).write(&prepared);
    let dir = tempfile::Builder::new().prefix("tpp-task-").tempdir().map_err(io)?;
    std::fs::write(dir.path().join("domain.pddl"), &task.domain).map_err(io)?;
    std::fs::write(dir.path().join("problem.pddl"), &task.problem).map_err(io)?;
    let limit = budget.remaining().map_or(job.time_limit, |r| r.min(job.time_limit));
    let out = run(&invocation, &(job.args)(limit), dir.path(), limit).map_err(io)?;
    let timed_out = || {
        ExternalError::TimedOut {
            planner: job.planner,
            limit_s: limit.as_secs_f64(),
        }
        .into()
    };
    let read = (job.read)(dir.path(), &out);
    if out.timed_out && !(job.anytime && matches!(read, Ok(PlannerOutput::Plan(_)))) {
        return Err(timed_out());
    }
    let invalid = |reason: String| ExternalError::PlanInvalid {
        planner: job.planner,
        reason,
    };
    match read {
        Ok(PlannerOutput::Plan(actions)) => {
            let plan = decode(&prepared, &task, &actions, job.solver).map_err(|e| invalid(e.to_string()))?;
            plan.check(problem).map_err(|e| invalid(e.to_string()))?;
            Ok(plan)
        }
        Ok(PlannerOutput::Unsolvable) => Err(ExternalError::Unsolvable { planner: job.planner }.into()),
        Err(parse) => match out.status {
            Some(status) if status.success() => Err(ExternalError::Unparsable {
                planner: job.planner,
                reason: parse.to_string(),
            }
            .into()),
            status => Err(ExternalError::Crashed {
                planner: job.planner,
                status: status.map_or_else(|| "killed".to_string(), |s| s.to_string()),
                stderr_tail: tail(&out.stderr, 10, 1000),
                stdout_tail: tail(&out.stdout, 5, 500),
            }
            .into()),
        },
    }
}

/// Whole seconds for a planner's own time flag: half the run's wall-clock limit (the planner counts CPU time
/// or starts its clock late, and must stop before it is killed), at least 1.
pub(crate) fn own_time_flag(limit: Duration) -> String {
    ((limit.as_secs_f64() * 0.5).floor() as u64).max(1).to_string()
}
