//! Every default of the repair layer in one place, with its unit and where it comes from.

use tpp_geom::Real;

/// RRT^X's change threshold `epsilon` (cost units): a vertex whose cost moved by at most this much is not
/// propagated to its neighbours. 0 makes every repair exact (the repaired costs equal Dijkstra's over the
/// neighbour graph); OMPL's `RRTXstatic` uses the same default.
pub const EPSILON: Real = 0.0;

/// Vertices closer than this (metres) are one vertex when trees are merged into `T_new` (the path layer
/// rejects samples this close too, so zero-length edges never arise; pitfall 6 of `ALGORITHMS.md`).
pub const MIN_SEPARATION: Real = 1e-9;

/// Relative tolerance of every cost comparison in the invariant checkers (`ALGORITHMS.md` section 9).
pub const COST_TOLERANCE: Real = 1e-9;

/// Neighbour edges are costed when they join the graph, as RRT^X does, so repairs evaluate only the edges
/// an obstacle changed.
pub const EAGER_COSTS: bool = true;
