//! The task problem: landmarks, the cost matrix, start, optional goal, tasks per landmark and the progress
//! so far. Everything is checked on the way in; a [`TaskProblem`] that exists is well formed.

use std::collections::BTreeMap;

use thiserror::Error;

use crate::ids::{Node, TaskId};
use crate::matrix::CostMatrix;

/// Why a task problem was rejected. Each message names the field (in the JSON vocabulary of
/// `da-tpp task`) and says what is allowed.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ProblemError {
    /// There are no landmarks.
    #[error("landmarks is empty; a problem needs at least one landmark")]
    NoLandmarks,
    /// The matrix does not have one row per landmark.
    #[error(
        "costs has {rows} rows but there are {landmarks} landmarks; costs needs one row and one column per landmark"
    )]
    NotSquare {
        /// Rows of the matrix.
        rows: usize,
        /// Number of landmarks.
        landmarks: usize,
    },
    /// A row of the matrix has the wrong length.
    #[error("costs[{row}] has {len} entries, expected {expected} (one per landmark)")]
    Ragged {
        /// The row.
        row: usize,
        /// Its length.
        len: usize,
        /// The length it should have.
        expected: usize,
    },
    /// An entry is NaN.
    #[error("costs[{row}][{col}] is NaN; a cost is a number >= 0, or infinite (null) for no direct move")]
    NanCost {
        /// Row (from).
        row: usize,
        /// Column (to).
        col: usize,
    },
    /// An entry is negative.
    #[error("costs[{row}][{col}] is {value}; a cost is a number >= 0, or infinite (null) for no direct move")]
    NegativeCost {
        /// Row (from).
        row: usize,
        /// Column (to).
        col: usize,
        /// The value.
        value: f64,
    },
    /// Two landmarks (or a landmark and the temporary landmark) share a name.
    #[error("landmark name \"{name}\" appears more than once; names must be unique")]
    DuplicateLandmark {
        /// The name.
        name: String,
    },
    /// A field names a landmark that does not exist.
    #[error("{field} names landmark \"{name}\", which is not in landmarks")]
    UnknownLandmark {
        /// The field (`start`, `goal`, `tasks`, `progress.at`).
        field: String,
        /// The name.
        name: String,
    },
    /// A landmark lists the same task twice.
    #[error("tasks of \"{landmark}\" list \"{task}\" more than once; task names are unique per landmark")]
    DuplicateTask {
        /// The landmark.
        landmark: String,
        /// The task.
        task: String,
    },
    /// A task cost is negative, NaN or infinite.
    #[error("task \"{task}\" at \"{landmark}\" has cost {value}; a task cost is a finite number >= 0")]
    BadTaskCost {
        /// The landmark.
        landmark: String,
        /// The task.
        task: String,
        /// The cost.
        value: f64,
    },
    /// A node index lies outside the problem.
    #[error("{field} refers to node {index}, but the problem has {len} nodes")]
    NodeOutOfRange {
        /// The field.
        field: &'static str,
        /// The index.
        index: usize,
        /// Number of nodes.
        len: usize,
    },
    /// `progress.done` refers to a task that does not exist.
    #[error("progress.done refers to task {index}, but the problem has {len} tasks")]
    UnknownTask {
        /// The task index.
        index: usize,
        /// Number of tasks.
        len: usize,
    },
    /// A cost row or column of the temporary landmark has the wrong length.
    #[error("temporary landmark \"{name}\": {field} has {len} entries, expected {expected} (one per landmark)")]
    TemporaryLength {
        /// The temporary landmark's name.
        name: String,
        /// `to` or `from`.
        field: &'static str,
        /// Its length.
        len: usize,
        /// The length it should have.
        expected: usize,
    },
    /// A cost of the temporary landmark is NaN or negative.
    #[error(
        "temporary landmark \"{name}\": {field}[{index}] is {value}; a cost is a number >= 0, or infinite for no move"
    )]
    TemporaryCost {
        /// The temporary landmark's name.
        name: String,
        /// `to` or `from`.
        field: &'static str,
        /// The entry.
        index: usize,
        /// The value.
        value: f64,
    },
}

/// One task: an action to perform once at a landmark.
#[derive(Debug, Clone, PartialEq)]
pub struct Task {
    /// The action's name (`"pick"`).
    pub name: String,
    /// Where it is done.
    pub at: Node,
    /// What doing it costs (added to the plan's task cost, never to its move cost). Default 0.
    pub cost: f64,
}

/// The robot's position between landmarks (for example mid-path after global re-planning), with the cost of
/// a move from it to every landmark and from every landmark to it.
#[derive(Debug, Clone, PartialEq)]
pub struct TemporaryLandmark {
    /// Its name, distinct from every landmark's.
    pub name: String,
    /// `to[i]`: cost of moving from the temporary landmark to landmark `i` (`f64::INFINITY`: no move).
    pub to: Vec<f64>,
    /// `from[i]`: cost of moving from landmark `i` to the temporary landmark (`f64::INFINITY`: no move).
    pub from: Vec<f64>,
}

/// Where the robot is when planning starts.
#[derive(Debug, Clone, PartialEq)]
pub enum Position {
    /// At a landmark.
    Landmark(Node),
    /// At a temporary landmark with its own cost row and column.
    Temporary(TemporaryLandmark),
}

/// The progress so far: tasks already done and where the robot is now.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Progress {
    /// Tasks already done (any order; duplicates are ignored).
    pub done: Vec<TaskId>,
    /// Where the robot is; `None` means at the start.
    pub at: Option<Position>,
}

/// A checked task problem.
///
/// # Example
/// ```
/// use tpp_task::{CostMatrix, Node, TaskProblem};
/// let inf = f64::INFINITY;
/// let costs = CostMatrix::from_rows(vec![
///     vec![0.0, 3.0, inf],
///     vec![3.0, 0.0, 2.0],
///     vec![inf, 2.0, 0.0],
/// ]).unwrap();
/// let mut problem = TaskProblem::new(vec!["base".into(), "a".into(), "b".into()], costs, "base").unwrap();
/// problem.set_goal(Some("base")).unwrap();
/// problem.add_task("b", "pick", 0.0).unwrap();
/// assert_eq!(problem.node("b"), Some(Node(2)));
/// assert!(problem.add_task("nowhere", "pick", 0.0).is_err());
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct TaskProblem {
    landmarks: Vec<String>,
    by_name: BTreeMap<String, Node>,
    costs: CostMatrix,
    start: Node,
    goal: Option<Node>,
    tasks: Vec<Task>,
    done: Vec<bool>,
    at: Option<Position>,
}

impl TaskProblem {
    /// A problem over `landmarks` (unique names) with `costs[i][j]` the cost of the direct move from landmark
    /// `i` to landmark `j`, starting at the landmark named `start`, with no goal and no tasks yet.
    ///
    /// # Errors
    /// [`ProblemError::NoLandmarks`], [`ProblemError::NotSquare`], [`ProblemError::DuplicateLandmark`] or
    /// [`ProblemError::UnknownLandmark`] for `start`.
    pub fn new(landmarks: Vec<String>, costs: CostMatrix, start: &str) -> Result<Self, ProblemError> {
        if landmarks.is_empty() {
            return Err(ProblemError::NoLandmarks);
        }
        if costs.len() != landmarks.len() {
            return Err(ProblemError::NotSquare {
                rows: costs.len(),
                landmarks: landmarks.len(),
            });
        }
        let mut by_name = BTreeMap::new();
        for (i, name) in landmarks.iter().enumerate() {
            if by_name.insert(name.clone(), Node::from_index(i)).is_some() {
                return Err(ProblemError::DuplicateLandmark { name: name.clone() });
            }
        }
        let start = lookup(&by_name, "start", start)?;
        Ok(Self {
            landmarks,
            by_name,
            costs,
            start,
            goal: None,
            tasks: Vec::new(),
            done: Vec::new(),
            at: None,
        })
    }

    /// Sets (or clears) the landmark where the robot must end.
    ///
    /// # Errors
    /// [`ProblemError::UnknownLandmark`] when no landmark has that name.
    pub fn set_goal(&mut self, goal: Option<&str>) -> Result<(), ProblemError> {
        self.goal = goal.map(|g| lookup(&self.by_name, "goal", g)).transpose()?;
        Ok(())
    }

    /// Adds the task `name` with cost `cost` at the landmark named `landmark`.
    ///
    /// # Errors
    /// [`ProblemError::UnknownLandmark`], [`ProblemError::DuplicateTask`] or [`ProblemError::BadTaskCost`].
    pub fn add_task(&mut self, landmark: &str, name: &str, cost: f64) -> Result<TaskId, ProblemError> {
        let at = lookup(&self.by_name, &format!("tasks[\"{landmark}\"]"), landmark)?;
        self.add_task_at(at, name, cost)
    }

    /// Adds the task `name` with cost `cost` at landmark `at`.
    ///
    /// # Errors
    /// [`ProblemError::NodeOutOfRange`] when `at` is not a landmark, [`ProblemError::DuplicateTask`] or
    /// [`ProblemError::BadTaskCost`].
    pub fn add_task_at(&mut self, at: Node, name: &str, cost: f64) -> Result<TaskId, ProblemError> {
        if at.index() >= self.landmarks.len() {
            return Err(ProblemError::NodeOutOfRange {
                field: "tasks",
                index: at.index(),
                len: self.landmarks.len(),
            });
        }
        let landmark = self.landmarks[at.index()].clone();
        if self.tasks.iter().any(|t| t.at == at && t.name == name) {
            return Err(ProblemError::DuplicateTask {
                landmark,
                task: name.to_string(),
            });
        }
        if !(cost.is_finite() && cost >= 0.0) {
            return Err(ProblemError::BadTaskCost {
                landmark,
                task: name.to_string(),
                value: cost,
            });
        }
        let id = TaskId(u32::try_from(self.tasks.len()).unwrap_or(u32::MAX));
        self.tasks.push(Task {
            name: name.to_string(),
            at,
            cost,
        });
        self.done.push(false);
        Ok(id)
    }

    /// Replaces the progress: which tasks are done and where the robot is.
    ///
    /// # Errors
    /// [`ProblemError::UnknownTask`], [`ProblemError::NodeOutOfRange`], or an error in the temporary
    /// landmark (name clash, wrong length, bad cost).
    pub fn set_progress(&mut self, progress: Progress) -> Result<(), ProblemError> {
        let mut done = vec![false; self.tasks.len()];
        for id in &progress.done {
            let slot = done.get_mut(id.index()).ok_or(ProblemError::UnknownTask {
                index: id.index(),
                len: self.tasks.len(),
            })?;
            *slot = true;
        }
        match &progress.at {
            None => {}
            Some(Position::Landmark(node)) if node.index() < self.landmarks.len() => {}
            Some(Position::Landmark(node)) => {
                return Err(ProblemError::NodeOutOfRange {
                    field: "progress.at",
                    index: node.index(),
                    len: self.landmarks.len(),
                })
            }
            Some(Position::Temporary(temp)) => self.check_temporary(temp)?,
        }
        self.done = done;
        self.at = progress.at;
        Ok(())
    }

    fn check_temporary(&self, temp: &TemporaryLandmark) -> Result<(), ProblemError> {
        if self.by_name.contains_key(&temp.name) {
            return Err(ProblemError::DuplicateLandmark {
                name: temp.name.clone(),
            });
        }
        let n = self.landmarks.len();
        for (field, row) in [("to", &temp.to), ("from", &temp.from)] {
            if row.len() != n {
                return Err(ProblemError::TemporaryLength {
                    name: temp.name.clone(),
                    field,
                    len: row.len(),
                    expected: n,
                });
            }
            if let Some((index, &value)) = row.iter().enumerate().find(|(_, c)| c.is_nan() || **c < 0.0) {
                return Err(ProblemError::TemporaryCost {
                    name: temp.name.clone(),
                    field,
                    index,
                    value,
                });
            }
        }
        Ok(())
    }

    /// Sets the cost of the direct move `from -> to` between two landmarks (the anytime loop calls this when
    /// a cheaper path is found).
    ///
    /// # Errors
    /// As [`CostMatrix::set`].
    pub fn set_cost(&mut self, from: Node, to: Node, cost: f64) -> Result<(), ProblemError> {
        self.costs.set(from, to, cost)
    }

    /// The landmark names, in node order.
    pub fn landmarks(&self) -> &[String] {
        &self.landmarks
    }

    /// The landmark-to-landmark costs.
    pub fn costs(&self) -> &CostMatrix {
        &self.costs
    }

    /// Number of nodes: the landmarks plus the temporary landmark when there is one.
    pub fn node_count(&self) -> usize {
        self.landmarks.len() + usize::from(self.temporary().is_some())
    }

    /// The node of the landmark (or temporary landmark) with this name.
    pub fn node(&self, name: &str) -> Option<Node> {
        match (self.by_name.get(name), self.temporary()) {
            (Some(&node), _) => Some(node),
            (None, Some((node, temp))) if temp.name == name => Some(node),
            _ => None,
        }
    }

    /// The name of a node (`"?"` for a node outside the problem).
    pub fn name(&self, node: Node) -> &str {
        match (self.landmarks.get(node.index()), self.temporary()) {
            (Some(name), _) => name,
            (None, Some((t, temp))) if t == node => &temp.name,
            _ => "?",
        }
    }

    /// The cost of the direct move `from -> to` between any two nodes, including the temporary landmark:
    /// 0 when `from == to`, `f64::INFINITY` when there is no such move.
    pub fn cost(&self, from: Node, to: Node) -> f64 {
        if from == to {
            return 0.0;
        }
        match self.temporary() {
            Some((t, temp)) if from == t => temp.to.get(to.index()).copied().unwrap_or(f64::INFINITY),
            Some((t, temp)) if to == t => temp.from.get(from.index()).copied().unwrap_or(f64::INFINITY),
            _ => self.costs.get(from, to),
        }
    }

    /// The mission start.
    pub fn start(&self) -> Node {
        self.start
    }

    /// The mission goal, if the robot must end somewhere.
    pub fn goal(&self) -> Option<Node> {
        self.goal
    }

    /// Where planning starts: the robot's position from the progress, else the start.
    pub fn origin(&self) -> Node {
        match &self.at {
            None => self.start,
            Some(Position::Landmark(node)) => *node,
            Some(Position::Temporary(_)) => Node::from_index(self.landmarks.len()),
        }
    }

    /// The temporary landmark and its node, when the robot is at one.
    pub fn temporary(&self) -> Option<(Node, &TemporaryLandmark)> {
        match &self.at {
            Some(Position::Temporary(temp)) => Some((Node::from_index(self.landmarks.len()), temp)),
            _ => None,
        }
    }

    /// Every task, in [`TaskId`] order.
    pub fn tasks(&self) -> &[Task] {
        &self.tasks
    }

    /// One task.
    pub fn task(&self, id: TaskId) -> Option<&Task> {
        self.tasks.get(id.index())
    }

    /// True when the progress says the task is done.
    pub fn is_done(&self, id: TaskId) -> bool {
        self.done.get(id.index()).copied().unwrap_or(false)
    }

    /// The tasks still to do at `node`, in id order.
    pub fn pending_at(&self, node: Node) -> Vec<TaskId> {
        self.pending().filter(|&id| self.tasks[id.index()].at == node).collect()
    }

    /// Every task still to do, in id order.
    pub fn pending(&self) -> impl Iterator<Item = TaskId> + '_ {
        (0..self.tasks.len())
            .filter(|&i| !self.done[i])
            .map(|i| TaskId(i as u32))
    }

    /// The landmarks with tasks still to do, in node order.
    pub fn pending_landmarks(&self) -> Vec<Node> {
        let mut nodes: Vec<Node> = self.pending().map(|id| self.tasks[id.index()].at).collect();
        nodes.sort_unstable();
        nodes.dedup();
        nodes
    }

    /// The progress (tasks done, robot position) as a value.
    pub fn progress(&self) -> Progress {
        let done = (0..self.tasks.len())
            .filter(|&i| self.done[i])
            .map(|i| TaskId(i as u32))
            .collect();
        Progress {
            done,
            at: self.at.clone(),
        }
    }
}

fn lookup(by_name: &BTreeMap<String, Node>, field: &str, name: &str) -> Result<Node, ProblemError> {
    by_name.get(name).copied().ok_or_else(|| ProblemError::UnknownLandmark {
        field: field.to_string(),
        name: name.to_string(),
    })
}

#[cfg(test)]
mod tests;
