//! LPG-td (Gerevini, Saetti and Serina, "LPG-TD: a fully automated planner for PDDL2.2 domains", IPC 2004),
//! the planner the paper uses.
//!
//! Run as `lpg -o domain.pddl -f problem.pddl {-quality | -speed | -n N -cputime S} -seed K -out plan`. With
//! `-quality` / `-speed` the plan is in `plan.SOL` (and `plan`); with `-n` every improved plan goes to
//! `plan_k.SOL` and the highest `k` is the best. Stdout claims other file names, so the directory is trusted.
//! An unsolvable problem gives exit code 0, a stdout line `The problem is unsolvable ...` and a `.SOL` with no
//! actions.

use std::ffi::OsString;
use std::path::Path;
use std::sync::OnceLock;
use std::time::Duration;

use crate::budget::Budget;
use crate::external::locate::{locate_lpg, process_env};
use crate::external::run::RunOutput;
use crate::external::{own_time_flag, solve_external, ExternalError, Invocation, Job, DEFAULT_TIME_LIMIT};
use crate::ids::Node;
use crate::pddl::parse::{lpg_says_unsolvable, parse_lpg_plan, ParseError, PlannerOutput};
use crate::pddl::PddlOptions;
use crate::planner::{TaskError, TaskPlanner};
use crate::problem::TaskProblem;
use crate::task_plan::TaskPlan;

/// LPG-td's search mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LpgMode {
    /// `-quality`: spend effort on plan cost (the paper's setting).
    #[default]
    Quality,
    /// `-speed`: the first plan found.
    Speed,
    /// `-n N`: up to `N` improving plans, stopping at half the time limit (passed as `-cputime`); on small
    /// problems LPG-td rarely finds `N` improvements and runs until then.
    Incremental {
        /// Plans to look for.
        plans: u32,
    },
}

/// Settings of [`Lpg`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LpgConfig {
    /// Search mode. Default [`LpgMode::Quality`].
    pub mode: LpgMode,
    /// `-seed`. Default 1.
    pub seed: u64,
    /// Longest run; the budget may shorten it. Default [`DEFAULT_TIME_LIMIT`].
    pub time_limit: Duration,
    /// The encoding. Default closure moves, tasks grouped per landmark.
    pub pddl: PddlOptions,
}

impl Default for LpgConfig {
    fn default() -> Self {
        Self {
            mode: LpgMode::Quality,
            seed: 1,
            time_limit: DEFAULT_TIME_LIMIT,
            pddl: PddlOptions::default(),
        }
    }
}

/// LPG-td as a task planner.
#[derive(Debug, Clone, Default)]
pub struct Lpg {
    /// Its settings.
    pub config: LpgConfig,
    invocation: OnceLock<Result<Invocation, ExternalError>>,
}

impl Lpg {
    /// LPG-td found as [`locate_lpg`] describes (on first use).
    pub fn new(config: LpgConfig) -> Self {
        Self {
            config,
            invocation: OnceLock::new(),
        }
    }

    /// LPG-td run through `invocation`.
    pub fn with_invocation(config: LpgConfig, invocation: Invocation) -> Self {
        Self {
            config,
            invocation: OnceLock::from(Ok(invocation)),
        }
    }

    fn args(&self, limit: Duration) -> Vec<OsString> {
        let mut args: Vec<OsString> = ["-o", "domain.pddl", "-f", "problem.pddl"].map(OsString::from).to_vec();
        match self.config.mode {
            LpgMode::Quality => args.push("-quality".into()),
            LpgMode::Speed => args.push("-speed".into()),
            LpgMode::Incremental { plans } => {
                args.extend(["-n".into(), plans.max(1).to_string().into()]);
                args.extend(["-cputime".into(), own_time_flag(limit).into()]);
            }
        }
        args.extend([
            "-seed".into(),
            self.config.seed.to_string().into(),
            "-out".into(),
            "plan".into(),
        ]);
        args
    }
}

/// Reads LPG-td's result from its working directory and stdout.
pub(crate) fn read_lpg(dir: &Path, out: &RunOutput) -> Result<PlannerOutput, ParseError> {
    let unsolvable = lpg_says_unsolvable(&out.stdout);
    let mut best: Option<(u64, std::path::PathBuf)> = None;
    if let Ok(entries) = std::fs::read_dir(dir) {
        for entry in entries.flatten() {
            let name = entry.file_name().to_string_lossy().into_owned();
            let k = name
                .strip_prefix("plan_")
                .and_then(|r| r.strip_suffix(".SOL"))
                .and_then(|k| k.parse().ok());
            if let Some(k) = k {
                if best.as_ref().is_none_or(|(b, _)| k > *b) {
                    best = Some((k, entry.path()));
                }
            }
        }
    }
    let file = best
        .map(|(_, p)| p)
        .or_else(|| ["plan.SOL", "plan"].iter().map(|f| dir.join(f)).find(|p| p.is_file()));
    match file {
        Some(path) => {
            let text = std::fs::read(&path)
                .map(|b| String::from_utf8_lossy(&b).into_owned())
                .unwrap_or_default();
            match parse_lpg_plan(&text)? {
                PlannerOutput::Plan(actions) if actions.is_empty() && unsolvable => Ok(PlannerOutput::Unsolvable),
                other => Ok(other),
            }
        }
        None if unsolvable => Ok(PlannerOutput::Unsolvable),
        None => Err(ParseError {
            what: "LPG-td output",
            reason: "no plan file was written".to_string(),
        }),
    }
}

impl TaskPlanner for Lpg {
    fn name(&self) -> &str {
        "lpg"
    }

    fn solve_warm(&self, problem: &TaskProblem, budget: &Budget, _: Option<&[Node]>) -> Result<TaskPlan, TaskError> {
        let locate = || self.invocation.get_or_init(|| locate_lpg(&process_env)).clone();
        let args = |limit| self.args(limit);
        let job = Job {
            planner: "LPG-td",
            solver: "lpg",
            pddl: self.config.pddl,
            time_limit: self.config.time_limit,
            anytime: matches!(self.config.mode, LpgMode::Incremental { .. }),
            locate: &locate,
            args: &args,
            read: &read_lpg,
        };
        solve_external(&job, problem, budget)
    }
}
