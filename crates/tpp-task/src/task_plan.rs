//! A task plan: the route as direct moves, where each task is done, its cost, and an independent checker.

use thiserror::Error;

use crate::ids::{Node, TaskId};
use crate::problem::TaskProblem;

/// The tasks done at one point of the route.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Visit {
    /// Position in [`TaskPlan::order`] where the robot is when it does them (0: before the first move).
    pub index: usize,
    /// The tasks, in the order they are done.
    pub tasks: Vec<TaskId>,
}

/// A plan for a [`TaskProblem`].
#[derive(Debug, Clone, PartialEq)]
pub struct TaskPlan {
    /// The nodes visited, direct moves only (a closed move through `b` lists `b`): it starts at the problem's
    /// origin and, when a reachable goal is set, ends there.
    pub order: Vec<Node>,
    /// Where each task is done, in route order. Every pending task of every landmark not in `unreachable`
    /// appears exactly once.
    pub visits: Vec<Visit>,
    /// Sum of the direct move costs along `order`, recomputed from the problem's matrix.
    pub move_cost: f64,
    /// Sum of the costs of the tasks done.
    pub task_cost: f64,
    /// True only when the solver proved that no plan has a lower cost.
    pub optimal: bool,
    /// Which solver made it (`native-exact`, `native-heuristic`, `lpg`, `enhsp`, `metric-ff`).
    pub solver: String,
    /// Task landmarks that no route serving the others can reach, and the goal when the origin cannot reach
    /// it; their tasks are left out. Node order.
    pub unreachable: Vec<Node>,
}

impl TaskPlan {
    /// Move cost plus task cost.
    pub fn total_cost(&self) -> f64 {
        self.move_cost + self.task_cost
    }

    /// True when every task landmark is served and the goal (if any) reached.
    pub fn is_feasible(&self) -> bool {
        self.unreachable.is_empty()
    }

    /// The landmarks where tasks are done, in route order (the stops a warm start can reuse).
    pub fn stops(&self) -> Vec<Node> {
        self.visits
            .iter()
            .filter_map(|v| self.order.get(v.index).copied())
            .collect()
    }

    /// Every task done, in order, with where it is done.
    pub fn task_sequence(&self) -> impl Iterator<Item = (TaskId, Node)> + '_ {
        self.visits.iter().flat_map(move |v| {
            let at = self.order.get(v.index).copied().unwrap_or(Node(u32::MAX));
            v.tasks.iter().map(move |&t| (t, at))
        })
    }

    /// Checks the plan against the problem, independently of how it was made: the route starts at the origin,
    /// uses only direct moves that exist, ends at the goal when one is set and reachable, does every pending task
    /// of every landmark not in `unreachable` exactly once where the robot is, and reports the costs that the
    /// matrix gives (within a relative 1e-9).
    ///
    /// # Errors
    /// The first violation found, as a [`PlanError`].
    pub fn check(&self, problem: &TaskProblem) -> Result<(), PlanError> {
        let origin = problem.origin();
        if self.order.first() != Some(&origin) {
            return Err(PlanError::WrongStart {
                expected: problem.name(origin).to_string(),
            });
        }
        let mut move_cost = 0.0;
        for pair in self.order.windows(2) {
            let c = problem.cost(pair[0], pair[1]);
            if !c.is_finite() {
                return Err(PlanError::NoMove {
                    from: problem.name(pair[0]).to_string(),
                    to: problem.name(pair[1]).to_string(),
                });
            }
            move_cost += c;
        }
        if let Some(goal) = problem.goal() {
            if !self.unreachable.contains(&goal) && self.order.last() != Some(&goal) {
                return Err(PlanError::WrongEnd {
                    expected: problem.name(goal).to_string(),
                });
            }
        }
        let mut done = vec![false; problem.tasks().len()];
        let mut task_cost = 0.0;
        let mut last_index = 0;
        for visit in &self.visits {
            let at = *self
                .order
                .get(visit.index)
                .ok_or(PlanError::VisitOutOfRoute { index: visit.index })?;
            if visit.index < last_index {
                return Err(PlanError::VisitOutOfRoute { index: visit.index });
            }
            last_index = visit.index;
            for &id in &visit.tasks {
                let task = problem.task(id).ok_or(PlanError::UnknownTask { id })?;
                let name = || (task.name.clone(), problem.name(task.at).to_string());
                if task.at != at {
                    let (task, landmark) = name();
                    return Err(PlanError::TaskElsewhere {
                        task,
                        landmark,
                        at: problem.name(at).to_string(),
                    });
                }
                if problem.is_done(id) || std::mem::replace(&mut done[id.index()], true) {
                    let (task, landmark) = name();
                    return Err(PlanError::TaskRepeated { task, landmark });
                }
                task_cost += task.cost;
            }
        }
        for id in problem.pending() {
            let task = &problem.tasks()[id.index()];
            if !done[id.index()] && !self.unreachable.contains(&task.at) {
                return Err(PlanError::TaskMissing {
                    task: task.name.clone(),
                    landmark: problem.name(task.at).to_string(),
                });
            }
        }
        for (what, reported, actual) in [("move", self.move_cost, move_cost), ("task", self.task_cost, task_cost)] {
            if (reported - actual).abs() > 1e-9 * actual.abs().max(1.0) {
                return Err(PlanError::CostMismatch { what, reported, actual });
            }
        }
        Ok(())
    }
}

/// Why [`TaskPlan::check`] rejected a plan.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum PlanError {
    /// The route does not start at the origin.
    #[error("the route must start at \"{expected}\", where the robot is")]
    WrongStart {
        /// The origin's name.
        expected: String,
    },
    /// The route does not end at the goal.
    #[error("the route must end at the goal \"{expected}\"")]
    WrongEnd {
        /// The goal's name.
        expected: String,
    },
    /// The route uses a move that does not exist.
    #[error("the route moves from \"{from}\" to \"{to}\", but there is no direct move between them")]
    NoMove {
        /// From.
        from: String,
        /// To.
        to: String,
    },
    /// A visit points outside the route or back in time.
    #[error("a visit refers to route position {index}, which is outside the route or before an earlier visit")]
    VisitOutOfRoute {
        /// The index.
        index: usize,
    },
    /// A visit names a task that does not exist.
    #[error("the plan does {id}, which the problem does not have")]
    UnknownTask {
        /// The task.
        id: TaskId,
    },
    /// A task is done away from its landmark.
    #[error("task \"{task}\" of \"{landmark}\" is done at \"{at}\"")]
    TaskElsewhere {
        /// The task.
        task: String,
        /// Its landmark.
        landmark: String,
        /// Where the plan does it.
        at: String,
    },
    /// A task is done twice, or was already done.
    #[error("task \"{task}\" at \"{landmark}\" is done more than once")]
    TaskRepeated {
        /// The task.
        task: String,
        /// Its landmark.
        landmark: String,
    },
    /// A pending task is not done.
    #[error("task \"{task}\" at \"{landmark}\" is never done")]
    TaskMissing {
        /// The task.
        task: String,
        /// Its landmark.
        landmark: String,
    },
    /// A reported cost differs from the recomputed one.
    #[error("the plan reports a {what} cost of {reported}, but its moves and tasks cost {actual}")]
    CostMismatch {
        /// `move` or `task`.
        what: &'static str,
        /// The reported cost.
        reported: f64,
        /// The recomputed cost.
        actual: f64,
    },
}
