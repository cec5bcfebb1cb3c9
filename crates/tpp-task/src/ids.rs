//! Index newtypes: [`Node`] names a landmark (or the robot's temporary landmark) and [`TaskId`] a task,
//! both by their position in a [`TaskProblem`](crate::TaskProblem).

use serde::{Deserialize, Serialize};

/// A node of a task problem: landmark `i` is `Node(i)` in the order the landmarks were given; the robot's
/// temporary landmark, when the progress has one, is the node right after the last landmark.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub struct Node(pub u32);

impl Node {
    /// The node's position as an index into rows and columns of the cost matrix.
    pub fn index(self) -> usize {
        self.0 as usize
    }

    /// The node at position `index`.
    ///
    /// # Panics
    /// When `index` does not fit in a `u32`; problems are far smaller (a cost matrix of `u32::MAX` rows
    /// would not fit in memory).
    pub fn from_index(index: usize) -> Self {
        // Problems hold an n x n matrix in memory, so n is far below u32::MAX.
        Node(u32::try_from(index).expect("node index fits in u32"))
    }
}

impl std::fmt::Display for Node {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "node {}", self.0)
    }
}

/// A task of a task problem, by the order in which the tasks were added.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub struct TaskId(pub u32);

impl TaskId {
    /// The task's position in [`TaskProblem::tasks`](crate::TaskProblem::tasks).
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

impl std::fmt::Display for TaskId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "task {}", self.0)
    }
}
