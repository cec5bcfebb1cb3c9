//! [`DynamicError`]: the ways a repair call can be misused. "No path" is an outcome, never an error.

use tpp_geom::Real;

/// A misuse of the repair layer's API; the state is unchanged when one is returned.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DynamicError {
    /// A configuration field is out of its documented range.
    #[error("config field `{field}` is {value}: it must be {allowed}")]
    Config {
        /// The field's name.
        field: &'static str,
        /// Its value.
        value: Real,
        /// What is allowed.
        allowed: &'static str,
    },
    /// The tree has vertices the repair state does not know (it grew since the last [`crate::Rrtx::sync`]).
    #[error("the tree has {tree} vertices but the repair state covers {state}: call `sync` after growing the tree")]
    OutOfSync {
        /// Vertices in the tree.
        tree: usize,
        /// Vertices in the side tables.
        state: usize,
    },
    /// A landmark index beyond the planner's landmarks.
    #[error("landmark {index} does not exist: the planner has {count} landmarks")]
    UnknownLandmark {
        /// The index asked for.
        index: u32,
        /// Landmarks in the planner.
        count: usize,
    },
}
