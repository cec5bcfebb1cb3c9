//! [`NeighbourGraph`]: the neighbour edges RRT^X rewires over, with a lazily filled cost cache.
//!
//! Every vertex keeps one list of `(neighbour, edge)` entries and every undirected edge is stored once, so
//! the two directions share one cost and the lists stay symmetric by construction: RRT^X's `N0+`/`N0-` and
//! `Nr+`/`Nr-` collapse into one list because eq. (1) costs are symmetric and this repair never culls
//! (pitfall 7 of `ALGORITHMS.md`: asymmetric culling is the classic bug; with a fixed radius there is
//! nothing to cull).
//!
//! An edge's cached cost is in one of four states:
//! - a number `> 0`: the search cost of the segment, known;
//! - `+inf`: the segment is blocked (known);
//! - [`STALE`] (NaN): the segment is known to be valid but its cost must be recomputed (an obstacle changed
//!   the clearance field nearby);
//! - [`UNKNOWN`] (negative): neither is known; the first use evaluates `CostSpace::motion_cost`.
//!
//! Costs are filled in on first use, so edges that no repair ever looks at are never evaluated.

use tpp_geom::Real;

/// Cached cost of an edge whose segment is valid but whose cost is out of date.
pub(crate) const STALE: Real = Real::NAN;

/// Cached cost of an edge about which nothing is known.
pub(crate) const UNKNOWN: Real = -1.0;

/// One entry of a vertex's neighbour list.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Adjacent {
    /// The neighbouring vertex.
    pub(crate) vertex: u32,
    /// Index of the shared edge record.
    pub(crate) edge: u32,
}

/// One undirected edge: its ends (`a < b`) and cached cost.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Edge {
    pub(crate) a: u32,
    pub(crate) b: u32,
    pub(crate) cost: Real,
}

/// The neighbour graph of one tree; see the module docs.
#[derive(Clone, Debug, Default)]
pub(crate) struct NeighbourGraph {
    adjacency: Vec<Vec<Adjacent>>,
    edges: Vec<Edge>,
    /// The longest edge ever added, metres.
    max_length: Real,
}

impl NeighbourGraph {
    /// Vertices covered (ids `0..len()`).
    pub(crate) fn len(&self) -> usize {
        self.adjacency.len()
    }

    /// Number of undirected edges.
    pub(crate) fn edge_count(&self) -> usize {
        self.edges.len()
    }

    /// Covers vertices `0..n` (new ones without edges).
    pub(crate) fn grow_to(&mut self, n: usize) {
        if n > self.adjacency.len() {
            self.adjacency.resize_with(n, Vec::new);
        }
    }

    /// The longest edge, metres (0 without edges).
    pub(crate) fn max_length(&self) -> Real {
        self.max_length
    }

    /// Adds the edge `a`-`b` of length `length` with cached cost `cost`; the caller makes sure it is new and
    /// that `a != b`.
    pub(crate) fn add_edge(&mut self, a: u32, b: u32, length: Real, cost: Real) -> u32 {
        debug_assert!(a != b && self.find_edge(a, b).is_none());
        let edge = u32::try_from(self.edges.len()).unwrap_or(u32::MAX);
        self.edges.push(Edge {
            a: a.min(b),
            b: a.max(b),
            cost,
        });
        self.adjacency[a as usize].push(Adjacent { vertex: b, edge });
        self.adjacency[b as usize].push(Adjacent { vertex: a, edge });
        self.max_length = self.max_length.max(length);
        edge
    }

    /// The edge `a`-`b`, if present (a scan of `a`'s list).
    pub(crate) fn find_edge(&self, a: u32, b: u32) -> Option<u32> {
        self.adjacency[a as usize]
            .iter()
            .find(|n| n.vertex == b)
            .map(|n| n.edge)
    }

    /// The neighbour list of `v`.
    #[inline]
    pub(crate) fn neighbours(&self, v: u32) -> &[Adjacent] {
        &self.adjacency[v as usize]
    }

    /// The cached cost of edge `e` (see the module docs for its states).
    #[inline]
    pub(crate) fn cost(&self, e: u32) -> Real {
        self.edges[e as usize].cost
    }

    /// Sets the cached cost of edge `e`.
    #[inline]
    pub(crate) fn set_cost(&mut self, e: u32, cost: Real) {
        self.edges[e as usize].cost = cost;
    }

    /// Every edge record, in insertion order.
    pub(crate) fn edges(&self) -> &[Edge] {
        &self.edges
    }

    /// Bytes held by the lists and edge records.
    pub(crate) fn memory_bytes(&self) -> usize {
        self.adjacency.capacity() * std::mem::size_of::<Vec<Adjacent>>()
            + self
                .adjacency
                .iter()
                .map(|l| l.capacity() * std::mem::size_of::<Adjacent>())
                .sum::<usize>()
            + self.edges.capacity() * std::mem::size_of::<Edge>()
    }
}

/// True when the cached cost `c` is usable as it is (known, possibly `+inf`).
#[inline]
pub(crate) fn is_known(c: Real) -> bool {
    c >= 0.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edges_are_shared_by_both_ends() {
        let mut g = NeighbourGraph::default();
        g.grow_to(3);
        let e = g.add_edge(2, 0, 1.5, UNKNOWN);
        g.add_edge(1, 2, 0.5, 3.0);
        assert_eq!(g.find_edge(0, 2), Some(e));
        assert_eq!(g.find_edge(2, 0), Some(e));
        assert_eq!(g.find_edge(0, 1), None);
        assert_eq!(g.neighbours(2).len(), 2);
        assert_eq!((g.edges()[0].a, g.edges()[0].b), (0, 2));
        assert_eq!(g.max_length(), 1.5);
        assert!(!is_known(g.cost(e)) && !is_known(STALE) && is_known(Real::INFINITY));
        g.set_cost(e, 2.0);
        assert_eq!(g.cost(e), 2.0);
        assert_eq!(g.edge_count(), 2);
        assert!(g.memory_bytes() > 0);
    }
}
