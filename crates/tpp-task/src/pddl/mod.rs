//! PDDL: the domain and problem writer ([`PddlWriter`]), parsers for what LPG-td, ENHSP and Metric-FF print
//! ([`parse`]), and the way back from a parsed plan to a checked [`TaskPlan`](crate::TaskPlan) ([`decode()`](decode())).

pub mod decode;
pub mod names;
pub mod parse;
pub mod write;

pub use decode::{decode, DecodeError};
pub use names::NameMap;
pub use parse::{ParseError, PlannerOutput, RawAction};
pub use write::{MoveGraph, PddlOptions, PddlTask, PddlWriter, TaskGrouping};
