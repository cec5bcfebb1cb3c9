//! The [`TaskPlanner`] trait and the native planners: [`Exact`], [`Heuristic`] and [`Auto`] (the default).
//!
//! A planner turns a [`TaskProblem`] into a [`TaskPlan`]. Every planner first reduces the problem (closure, the
//! task landmarks one route can serve; see [`PreparedProblem`]), so landmarks that cannot be served are
//! reported in [`TaskPlan::unreachable`] and the rest is still planned. A warm start (the previous plan's order)
//! speeds up re-planning after small cost changes; planners that cannot use one ignore it.

use thiserror::Error;

use crate::bnb::{branch_and_bound, MAX_INTERIOR};
use crate::budget::Budget;
use crate::exact::{held_karp, held_karp_memory_bytes, ExactConfig, ExactError, Route};
use crate::external::ExternalError;
use crate::heuristic::{rng_from_seed, solve_path, HeuristicConfig};
use crate::ids::Node;
use crate::prepared::PreparedProblem;
use crate::problem::TaskProblem;
use crate::task_plan::TaskPlan;

/// Why a planner gave no plan.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum TaskError {
    /// The exact solver refused or ran out of time.
    #[error(transparent)]
    Exact(#[from] ExactError),
    /// An external planner failed.
    #[error(transparent)]
    External(#[from] ExternalError),
    /// No route serves the task landmarks that the reduction kept (a solver failed to find one).
    #[error("{solver} found no finite route through the reachable task landmarks")]
    NoRoute {
        /// The solver.
        solver: String,
    },
}

/// A task planner: one interface for the native solvers and the external PDDL planners.
///
/// # Example
/// ```
/// use tpp_task::{Auto, Budget, CostMatrix, Node, TaskPlanner, TaskProblem};
/// let inf = f64::INFINITY;
/// let costs = CostMatrix::from_rows(vec![
///     vec![0.0, 3.0, inf, 4.0],
///     vec![3.0, 0.0, 2.0, 5.0],
///     vec![inf, 2.0, 0.0, 1.0],
///     vec![4.0, 5.0, 1.0, 0.0],
/// ]).unwrap();
/// let names = ["base", "a", "b", "c"].map(String::from).to_vec();
/// let mut problem = TaskProblem::new(names, costs, "base").unwrap();
/// problem.set_goal(Some("base")).unwrap();
/// problem.add_task("a", "pick", 0.0).unwrap();
/// problem.add_task("c", "drop", 0.0).unwrap();
/// let plan = Auto::default().solve(&problem, &Budget::unlimited()).unwrap();
/// assert_eq!(plan.order, vec![Node(0), Node(1), Node(2), Node(3), Node(0)]);
/// assert_eq!(plan.move_cost, 10.0);
/// assert!(plan.optimal);
/// plan.check(&problem).unwrap();
/// ```
pub trait TaskPlanner {
    /// The planner's name as plans report it (`native-exact`, `lpg`, ...).
    fn name(&self) -> &str;

    /// Plans from the problem's progress, starting from `warm_start` when given: a previous order of nodes
    /// (for example the last plan's [`TaskPlan::order`]); nodes that are no longer task landmarks are skipped
    /// and new ones inserted.
    ///
    /// # Errors
    /// A [`TaskError`] when the planner cannot produce a plan.
    fn solve_warm(
        &self,
        problem: &TaskProblem,
        budget: &Budget,
        warm_start: Option<&[Node]>,
    ) -> Result<TaskPlan, TaskError>;

    /// Plans from the problem's progress.
    ///
    /// # Errors
    /// As [`TaskPlanner::solve_warm`].
    fn solve(&self, problem: &TaskProblem, budget: &Budget) -> Result<TaskPlan, TaskError> {
        self.solve_warm(problem, budget, None)
    }
}

impl<T: TaskPlanner + ?Sized> TaskPlanner for Box<T> {
    fn name(&self) -> &str {
        (**self).name()
    }

    fn solve_warm(&self, problem: &TaskProblem, budget: &Budget, warm: Option<&[Node]>) -> Result<TaskPlan, TaskError> {
        (**self).solve_warm(problem, budget, warm)
    }
}

impl<T: TaskPlanner + ?Sized> TaskPlanner for &T {
    fn name(&self) -> &str {
        (**self).name()
    }

    fn solve_warm(&self, problem: &TaskProblem, budget: &Budget, warm: Option<&[Node]>) -> Result<TaskPlan, TaskError> {
        (**self).solve_warm(problem, budget, warm)
    }
}

/// The share of a solve's time left that the closure's Floyd-Warshall may take (it is O(n^3): about 1.3 s at
/// 1,000 nodes on a loaded machine); the solver gets the rest.
pub const CLOSURE_SHARE: f64 = 0.4;

/// The reduced problem, its closure given [`CLOSURE_SHARE`] of the budget.
fn prepare<'p>(problem: &'p TaskProblem, budget: &Budget) -> PreparedProblem<'p> {
    PreparedProblem::within(problem, &budget.share(CLOSURE_SHARE))
}

/// The proven optimal planner: Held-Karp over up to [`HELD_KARP_UP_TO`] task landmarks (see [`crate::exact`]),
/// branch and bound beyond, from the heuristic's route (see [`crate::bnb`]; up to [`MAX_INTERIOR`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Exact {
    /// Its settings.
    pub config: ExactConfig,
}

/// Name that [`Exact`] plans report.
pub const EXACT_NAME: &str = "native-exact";
/// Name that [`Heuristic`] plans report.
pub const HEURISTIC_NAME: &str = "native-heuristic";

impl TaskPlanner for Exact {
    fn name(&self) -> &str {
        EXACT_NAME
    }

    fn solve_warm(&self, problem: &TaskProblem, budget: &Budget, warm: Option<&[Node]>) -> Result<TaskPlan, TaskError> {
        let prepared = prepare(problem, budget);
        if !prepared.closure().is_complete() {
            return Err(ExactError::OutOfTime.into());
        }
        let route = exact_route(&prepared, &self.config, &HeuristicConfig::default(), budget, warm)?;
        finish(&prepared, route, true, EXACT_NAME)
    }
}

/// Held-Karp solves up to this many task landmarks (its table is small and it beats the search there);
/// branch and bound beyond.
pub const HELD_KARP_UP_TO: usize = 14;

/// The proven optimal route: Held-Karp when small, else branch and bound from the heuristic's route.
fn exact_route(
    prepared: &PreparedProblem<'_>,
    exact: &ExactConfig,
    heuristic: &HeuristicConfig,
    budget: &Budget,
    warm: Option<&[Node]>,
) -> Result<Option<Route>, ExactError> {
    let m = prepared.required().len();
    let instance = prepared.instance();
    if m <= HELD_KARP_UP_TO {
        return held_karp(&instance, exact, budget);
    }
    let upper = heuristic_route(prepared, heuristic, budget, warm);
    branch_and_bound(&instance, upper.as_ref(), budget)
}

/// The heuristic planner: construction plus chained Or-opt / 2-opt / Or-3opt local search (see
/// [`crate::heuristic`]). Deterministic for a seed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Heuristic {
    /// Its settings.
    pub config: HeuristicConfig,
}

impl TaskPlanner for Heuristic {
    fn name(&self) -> &str {
        HEURISTIC_NAME
    }

    fn solve_warm(&self, problem: &TaskProblem, budget: &Budget, warm: Option<&[Node]>) -> Result<TaskPlan, TaskError> {
        let prepared = prepare(problem, budget);
        heuristic_plan(&prepared, &self.config, budget, warm)
    }
}

fn heuristic_plan(
    prepared: &PreparedProblem<'_>,
    config: &HeuristicConfig,
    budget: &Budget,
    warm: Option<&[Node]>,
) -> Result<TaskPlan, TaskError> {
    let route = heuristic_route(prepared, config, budget, warm);
    // A route with no interior is optimal whatever solver found it.
    let optimal = prepared.required().is_empty();
    finish(prepared, route, optimal, HEURISTIC_NAME)
}

fn heuristic_route(
    prepared: &PreparedProblem<'_>,
    config: &HeuristicConfig,
    budget: &Budget,
    warm: Option<&[Node]>,
) -> Option<Route> {
    let instance = prepared.instance();
    let warm_route: Option<Vec<u32>> = warm.map(|nodes| {
        nodes
            .iter()
            .filter_map(|n| prepared.required().binary_search(n).ok())
            .map(|i| i as u32 + 1)
            .collect()
    });
    let mut rng = rng_from_seed(config.seed);
    solve_path(&instance, config, warm_route.as_deref(), &mut rng, budget)
}

fn finish(
    prepared: &PreparedProblem<'_>,
    route: Option<Route>,
    optimal: bool,
    solver: &str,
) -> Result<TaskPlan, TaskError> {
    let no_route = || TaskError::NoRoute {
        solver: solver.to_string(),
    };
    let route = route.ok_or_else(no_route)?;
    let stops = prepared.stops_from_route(&route.interior);
    prepared.plan(&stops, optimal, solver).ok_or_else(no_route)
}

/// Default of [`Auto::max_exact`].
pub const DEFAULT_MAX_EXACT: usize = 25;

/// The default planner: [`Exact`] when the task landmarks are few enough (at most `max_exact`), [`Heuristic`]
/// beyond, or when the exact solver runs out of time (then the heuristic's route, not proven).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Auto {
    /// Settings of the exact solver.
    pub exact: ExactConfig,
    /// Settings of the heuristic solver.
    pub heuristic: HeuristicConfig,
    /// The most task landmarks to try to solve exactly. Default [`DEFAULT_MAX_EXACT`] (25: Held-Karp up to
    /// [`HELD_KARP_UP_TO`], branch and bound beyond; see `docs/PERFORMANCE.md` for the times).
    pub max_exact: usize,
}

impl Default for Auto {
    fn default() -> Self {
        Self {
            exact: ExactConfig::default(),
            heuristic: HeuristicConfig::default(),
            max_exact: DEFAULT_MAX_EXACT,
        }
    }
}

impl TaskPlanner for Auto {
    fn name(&self) -> &str {
        "native"
    }

    fn solve_warm(&self, problem: &TaskProblem, budget: &Budget, warm: Option<&[Node]>) -> Result<TaskPlan, TaskError> {
        let prepared = prepare(problem, budget);
        let m = prepared.required().len();
        let fits = m <= MAX_INTERIOR || held_karp_memory_bytes(m) <= self.exact.memory_limit_bytes;
        // Costs of an interrupted closure are upper bounds: nothing can be proven on them.
        let fits = fits && prepared.closure().is_complete();
        if m <= self.max_exact && fits && m <= HELD_KARP_UP_TO {
            match held_karp(&prepared.instance(), &self.exact, budget) {
                Ok(route) => return finish(&prepared, route, true, EXACT_NAME),
                Err(ExactError::OutOfTime) => {
                    // Fall through: the heuristic always returns a route, checking the clock only between kicks.
                }
                Err(e) => return Err(e.into()),
            }
        } else if m <= self.max_exact && fits {
            // The heuristic's route is the search's incumbent, and the answer when time runs out.
            let upper = heuristic_route(&prepared, &self.heuristic, budget, warm);
            return match branch_and_bound(&prepared.instance(), upper.as_ref(), budget) {
                Ok(route) => finish(&prepared, route, true, EXACT_NAME),
                Err(ExactError::OutOfTime) => finish(&prepared, upper, false, HEURISTIC_NAME),
                Err(e) => Err(e.into()),
            };
        }
        heuristic_plan(&prepared, &self.heuristic, budget, warm)
    }
}
