//! # tpp-supervisor
//!
//! DA-TPP itself, as Fig. 1 and Fig. 2 of Wong et al. draw it, and the `da-tpp` command line.
//!
//! - [`base`]: the base planner (Fig. 1): the multi-tree T-RRT* of `tpp-trrt` until the landmarks are
//!   connected and the budget is spent, the matrix of exact pair costs, the task planner of `tpp-task`
//!   ([`solver`]: native by default, or LPG-td / ENHSP / Metric-FF with a native fallback), and the
//!   action-motion sequence with the real paths ([`mission`], [`plan`]: the JSON of `da-tpp plan`).
//! - [`anytime`]: eq. (2): the trees keep growing while the robot drives; the tasks are re-planned from the
//!   state after the current action when a path gets cheaper than `(1 - eta_a)` of what the plan assumed.
//! - [`dynamic_loop`]: eq. (3): local correction of the current path (`tpp-dynamic`'s `T_new`), and global
//!   re-planning from a temporary landmark at the robot when the correction costs more than
//!   `(1 + eta_d)` of the rest of the original path.
//! - [`sim`]: the simulator, one robot behind the executive's interface: a disc in the true world with a
//!   laser, a point or unicycle body ([`sim::body`]) and collision accounting; [`svg`] draws worlds, plans
//!   and runs; [`views`] writes a run as a self-contained HTML replay and as an MCAP file for Foxglove.
//! - [`planning`]: the planning half of Fig. 2 behind one interface (path layer, repair states, pair paths,
//!   anytime monitor, task planner): a global re-plan is one request in and one answer out.
//! - [`executive`]: the executive of Fig. 2 apart from any one robot: it drives a robot through the
//!   [`executive::robot::Robot`] interface (a path to a body that follows paths, the velocity commands of its
//!   regulated pure pursuit [`executive::follower`] to one that does not), folds scans into the robot's map
//!   ([`sensor::Mapper`]) and reports to a recorder (the trace JSON of `da-tpp simulate`).
//! - [`cli`]: the `da-tpp` subcommands, one module each, and the output files they write; [`interrupt`]:
//!   SIGINT and SIGTERM (exit 130, never a half-written file).
//! - [`progress`]: progress bars on stderr for long commands, only when it is a terminal.
//! - [`defaults`]: the run-wide defaults, among them the work-based budget that makes runs reproducible (the
//!   base planner's budget shares are in `base/budget.rs`, the mover guard's constants beside it in the
//!   simulator).
//!
//! # Example
//! ```
//! use tpp_supervisor::base::{plan, BaseConfig, PlanBudget};
//! use tpp_supervisor::sim::{simulate, trace::EventKind, SimConfig};
//! use tpp_supervisor::solver::{TaskPlannerKind, TaskSolver};
//!
//! // A 2 m box the map does not show sits on the straight way from "base" to "a".
//! let world = tpp_geom::parse_world(r#"
//!     [bounds]
//!     min = [0.0, 0.0]
//!     max = [40.0, 12.0]
//!     [[obstacles]]
//!     shape = "rect"
//!     min = [19.0, 5.0]
//!     max = [21.0, 7.0]
//!     known = false
//!     [[landmarks]]
//!     name = "base"
//!     at = [3.0, 6.0]
//!     [[landmarks]]
//!     name = "a"
//!     at = [37.0, 6.0]
//!     tasks = ["inspect"]
//!     [mission]
//!     start = "base"
//!     goal = "base"
//! "#, std::path::Path::new("example.toml"))?;
//! let solver = TaskSolver::new(TaskPlannerKind::Native, 1);
//! let config = BaseConfig { budget: PlanBudget::Iterations(2000), seed: 1 };
//!
//! // The base planner: out to "a", inspect, back home, every cost exact.
//! let planned = plan(&world, &config, &solver)?;
//! assert!(planned.sequence.is_feasible());
//! assert_eq!(planned.sequence.moves().count(), 2);
//!
//! // The full DA-TPP: the laser finds the box and the robot drives round it, without a collision.
//! let sim = SimConfig { iterations_per_second: 100, ..SimConfig::new(config) };
//! let run = simulate(&world, &sim, &solver)?;
//! assert!(run.trace.completed);
//! assert_eq!(run.trace.collisions, 0);
//! assert!(run.trace.events_of(EventKind::ObstacleDetected).count() >= 1);
//! assert!(run.trace.events_of(EventKind::LocalCorrection).count() >= 1);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! References: C. Wong, E. Yang, X.-T. Yan and D. Gu, "Dynamic, Anytime Task and Path Planning for Mobile
//! Robots" (the paper); M. Otte and E. Frazzoli, "RRT^X", IJRR 2016 (the repair behind the dynamic loop);
//! D. Ferguson and A. Stentz, "Anytime RRTs", IROS 2006 (the bound of eq. 2).
//!
//! Runnable example: `examples/plan_and_simulate.rs`, the base plan and a DA-TPP simulation from Rust
//! (`cargo run -p tpp-supervisor --example plan_and_simulate`).

pub mod anytime;
pub mod base;
pub mod cli;
pub mod defaults;
pub mod dynamic_loop;
pub mod executive;
pub mod interrupt;
pub mod mission;
pub mod plan;
pub mod planning;
pub mod progress;
#[cfg(feature = "ros2")]
pub mod ros2;
pub mod sensor;
pub mod sim;
pub mod solver;
pub mod svg;
pub mod views;

#[cfg(test)]
mod test_support;
