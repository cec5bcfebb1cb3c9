//! The task planner of a run, chosen on the command line (`--task-planner native|lpg|enhsp|metric-ff`), and
//! the rule that an external planner's failure never loses the plan: the native solver answers instead and
//! the failure is kept as a note (`task_planner_note` in the plan JSON).

use std::time::Duration;

use tpp_task::pddl::{PddlOptions, PddlTask, PddlWriter};
use tpp_task::{
    Auto, Budget, Enhsp, EnhspConfig, HeuristicConfig, Lpg, LpgConfig, MetricFf, MetricFfConfig, Node, PreparedProblem,
    TaskError, TaskPlan, TaskPlanner, TaskProblem,
};

use crate::defaults::EXTERNAL_PLANNER_TIME_LIMIT_S;

/// The task planners a run may use.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord)]
pub enum TaskPlannerKind {
    /// `tpp-task`'s [`Auto`]: Held-Karp when small enough, else the chained local search. The default.
    #[default]
    Native,
    /// LPG-td, the paper's planner (`up-lpg`).
    Lpg,
    /// ENHSP (`up-enhsp`), in its anytime mode.
    Enhsp,
    /// Metric-FF (`TPP_METRIC_FF`).
    MetricFf,
}

impl TaskPlannerKind {
    /// The command-line name: `native`, `lpg`, `enhsp` or `metric-ff`.
    pub fn name(self) -> &'static str {
        match self {
            TaskPlannerKind::Native => "native",
            TaskPlannerKind::Lpg => "lpg",
            TaskPlannerKind::Enhsp => "enhsp",
            TaskPlannerKind::MetricFf => "metric-ff",
        }
    }

    /// The kind named `name` on the command line.
    pub fn from_name(name: &str) -> Option<Self> {
        [Self::Native, Self::Lpg, Self::Enhsp, Self::MetricFf]
            .into_iter()
            .find(|k| k.name() == name)
    }
}

/// A task planner set up for a run.
#[derive(Debug)]
pub struct TaskSolver {
    kind: TaskPlannerKind,
    native: Auto,
    external: Option<Box<dyn ExternalPlanner>>,
}

/// The external planners behind one object type; `Send + Sync`, so that a [`TaskSolver`] (and the planning
/// half that holds it, [`crate::planning::Planning`]) can work on another thread.
trait ExternalPlanner: TaskPlanner + std::fmt::Debug + Send + Sync {}
impl<T: TaskPlanner + std::fmt::Debug + Send + Sync> ExternalPlanner for T {}

/// A solved task problem: the plan, who made it, and why the requested planner did not when it failed.
#[derive(Clone, Debug, PartialEq)]
pub struct Solved {
    /// The plan.
    pub plan: TaskPlan,
    /// The command-line name of the planner that produced it.
    pub planner: &'static str,
    /// The requested planner's failure, when the native solver had to answer instead.
    pub note: Option<String>,
}

impl TaskSolver {
    /// The planner `kind`, with `seed` for the heuristic's kicks and LPG-td's `-seed`.
    pub fn new(kind: TaskPlannerKind, seed: u64) -> Self {
        let limit = Duration::from_secs_f64(EXTERNAL_PLANNER_TIME_LIMIT_S);
        let native = Auto {
            heuristic: HeuristicConfig {
                seed,
                ..HeuristicConfig::default()
            },
            ..Auto::default()
        };
        let external: Option<Box<dyn ExternalPlanner>> = match kind {
            TaskPlannerKind::Native => None,
            TaskPlannerKind::Lpg => Some(Box::new(Lpg::new(LpgConfig {
                seed,
                time_limit: limit,
                ..LpgConfig::default()
            }))),
            // Anytime mode: ENHSP's default greedy search stops at its first plan, often far from the best
            // (498 against 266 on the warehouse); anytime keeps improving until it proves the last plan
            // optimal or its own time flag (90% of the limit) runs out.
            TaskPlannerKind::Enhsp => Some(Box::new(Enhsp::new(EnhspConfig {
                anytime: true,
                time_limit: limit,
                ..EnhspConfig::default()
            }))),
            TaskPlannerKind::MetricFf => Some(Box::new(MetricFf::new(MetricFfConfig {
                time_limit: limit,
                ..MetricFfConfig::default()
            }))),
        };
        Self { kind, native, external }
    }

    /// The planner requested.
    pub fn kind(&self) -> TaskPlannerKind {
        self.kind
    }

    /// Solves `problem`, warm-started from `warm` when given. An external planner that fails is replaced by
    /// the native solver, and its failure becomes [`Solved::note`].
    ///
    /// # Errors
    /// The native solver's [`TaskError`] (it fails only when no finite route serves the reachable tasks).
    pub fn solve(&self, problem: &TaskProblem, warm: Option<&[Node]>) -> Result<Solved, TaskError> {
        self.solve_by(problem, warm, None)
    }

    /// [`TaskSolver::solve`] with the native solver stopped at `deadline` when one is given (it then
    /// answers with the best order found so far; without one it runs on its iteration budgets alone and
    /// stays reproducible).
    ///
    /// # Errors
    /// As [`TaskSolver::solve`].
    pub fn solve_by(
        &self,
        problem: &TaskProblem,
        warm: Option<&[Node]>,
        deadline: Option<std::time::Instant>,
    ) -> Result<Solved, TaskError> {
        let mut note = None;
        if let Some(external) = &self.external {
            match external.solve_warm(problem, &Budget::unlimited(), warm) {
                Ok(plan) => {
                    return Ok(Solved {
                        plan,
                        planner: self.kind.name(),
                        note: None,
                    })
                }
                Err(e) => note = Some(format!("{} failed: {e}", self.kind.name())),
            }
        }
        // The native solvers stop on their own iteration budgets, so no time limit keeps them reproducible.
        let budget = match deadline {
            Some(d) => Budget::with_time_limit(d.saturating_duration_since(std::time::Instant::now())),
            None => Budget::unlimited(),
        };
        let plan = self.native.solve_warm(problem, &budget, warm)?;
        Ok(Solved {
            plan,
            planner: TaskPlannerKind::Native.name(),
            note,
        })
    }

    /// The PDDL domain and problem this planner is given for `problem` (what `--pddl DIR` writes).
    pub fn pddl(&self, problem: &TaskProblem) -> PddlTask {
        PddlWriter::new(PddlOptions::default()).write(&PreparedProblem::new(problem))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for kind in [
            TaskPlannerKind::Native,
            TaskPlannerKind::Lpg,
            TaskPlannerKind::Enhsp,
            TaskPlannerKind::MetricFf,
        ] {
            assert_eq!(TaskPlannerKind::from_name(kind.name()), Some(kind));
        }
        assert_eq!(TaskPlannerKind::from_name("ff"), None);
    }
}
