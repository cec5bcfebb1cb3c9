//! # tpp-task
//!
//! The task layer of DA-TPP (Wong, Yang, Yan and Gu): given the cost of moving between landmarks, find the
//! order in which a robot visits the landmarks that have tasks, starting where it is and ending at the goal.
//! It needs no geometry: anyone with a cost matrix can use it.
//!
//! - [`TaskProblem`]: landmarks, a [`CostMatrix`] (`f64::INFINITY` for no direct move, asymmetric allowed), a
//!   start, an optional goal, tasks per landmark (each with an optional cost), and the [`Progress`] so far
//!   (tasks done; the robot at a landmark or at a [`TemporaryLandmark`] with its own costs). Bad input is a
//!   typed [`ProblemError`].
//! - [`Closure`]: all-pairs shortest paths, so a move may pass other landmarks, and the expansion of a closed
//!   move back into direct moves. Plans always list direct moves.
//! - Solvers behind one [`TaskPlanner`] trait: [`Exact`] (proven optimal: Held-Karp for few task landmarks,
//!   branch and bound with the Held-Karp Lagrangian bound (symmetric) or the assignment bound (asymmetric)
//!   beyond; see [`bnb`]), [`Heuristic`] (construction plus chained Or-opt / 2-opt / Or-3opt, all correct for
//!   asymmetric costs, with neighbour lists and don't-look bits beyond 30 task landmarks, deterministic for a
//!   seed), [`Auto`] (the default: exact up to 25 task landmarks while the budget lasts, heuristic beyond), and the external PDDL planners [`Lpg`] (the paper's LPG-td), [`Enhsp`] and [`MetricFf`].
//!   Re-planning starts from a warm start ([`TaskPlanner::solve_warm`]).
//! - [`pddl`]: the paper's encoding (typing, numeric fluents, `:metric minimize (total-cost)`), parsers for
//!   the three planners' outputs, and the checked way back to a [`TaskPlan`].
//!
//! A task landmark that no route can reach is listed in [`TaskPlan::unreachable`] and the rest is still
//! planned. Every plan can be checked independently with [`TaskPlan::check`].
//!
//! # Example
//! ```
//! use tpp_task::{Auto, Budget, CostMatrix, Node, TaskPlanner, TaskProblem};
//! let inf = f64::INFINITY;
//! let costs = CostMatrix::from_rows(vec![
//!     vec![0.0, 3.0, inf, 4.0],
//!     vec![3.0, 0.0, 2.0, 5.0],
//!     vec![inf, 2.0, 0.0, 1.0],
//!     vec![4.0, 5.0, 1.0, 0.0],
//! ])?;
//! let names = ["base", "a", "b", "c"].map(String::from).to_vec();
//! let mut problem = TaskProblem::new(names, costs, "base")?;
//! problem.set_goal(Some("base"))?;
//! problem.add_task("a", "pick", 0.0)?;
//! problem.add_task("c", "drop", 0.0)?;
//! let plan = Auto::default().solve(&problem, &Budget::unlimited())?;
//! // a -> c is cheaper through b (2 + 1) than direct (5), and the plan lists b.
//! assert_eq!(plan.order, vec![Node(0), Node(1), Node(2), Node(3), Node(0)]);
//! assert_eq!(plan.move_cost, 10.0);
//! assert!(plan.optimal);
//! plan.check(&problem)?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! # External planners
//!
//! [`Lpg`], [`Enhsp`] and [`MetricFf`] find their executables from `TPP_LPG`, `TPP_ENHSP_JAR` (run with `java`,
//! or `TPP_JAVA`) and `TPP_METRIC_FF`, else inside the installed Python packages `up-lpg` and `up-enhsp`
//! (`pip install up-lpg up-enhsp`), else on `PATH` (see [`external::locate`]). The crate's integration tests
//! run the real LPG-td and ENHSP and **fail** when they cannot be found, unless `TPP_SKIP_EXTERNAL=1` is set;
//! the real Metric-FF test runs only when `TPP_METRIC_FF` is set (Metric-FF is on no registry).
//!
//! # References
//! - Wong, Yang, Yan and Gu, DA-TPP (the paper this project implements): the task layer hands path costs to
//!   LPG-td through PDDL with fluents.
//! - Held and Karp, "A dynamic programming approach to sequencing problems", J. SIAM 10(1), 1962.
//! - Or, "Traveling salesman-type combinatorial problems and their relation to the logistics of regional
//!   blood banking", PhD thesis, Northwestern University, 1976.
//! - Held and Karp, "The traveling-salesman problem and minimum spanning trees", Operations Research 18, 1970.
//! - Martin, Otto and Felten, "Large-step Markov chains for the traveling salesman problem", Complex Systems
//!   5(3), 1991.
//!
//! Runnable example: `examples/order_from_matrix.rs`, a task order from a cost matrix
//! (`cargo run -p tpp-task --example order_from_matrix`).

mod augment;
pub mod bnb;
pub mod budget;
pub mod closure;
pub mod exact;
pub mod external;
pub mod generate;
pub mod heuristic;
mod ids;
mod matrix;
pub mod oracle;
pub mod pddl;
pub mod planner;
mod prepared;
mod problem;
mod reach;
mod task_plan;

pub use budget::{Budget, Termination};
pub use closure::Closure;
pub use exact::ExactConfig;
pub use external::{Enhsp, EnhspConfig, ExternalError, Invocation, Lpg, LpgConfig, LpgMode, MetricFf, MetricFfConfig};
pub use heuristic::HeuristicConfig;
pub use ids::{Node, TaskId};
pub use matrix::CostMatrix;
pub use planner::{Auto, Exact, Heuristic, TaskError, TaskPlanner};
pub use prepared::{PathInstance, PreparedProblem};
pub use problem::{Position, ProblemError, Progress, Task, TaskProblem, TemporaryLandmark};
pub use task_plan::{PlanError, TaskPlan, Visit};
