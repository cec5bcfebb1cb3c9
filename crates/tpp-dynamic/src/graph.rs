//! [`NeighbourGraph`]: the neighbour edges RRT^X rewires over, with a lazily filled cost cache.
//!
//! # Layout
//! Compressed sparse rows: vertex `v`'s entries are `offsets[v]..offsets[v + 1]` of three flat arrays, the
//! neighbour ids, the cached costs and the edge indices. Every undirected edge has one record naming its
//! two entries, and both entries carry the same cost, so the lists are symmetric by construction: RRT^X's
//! `N0+`/`N0-` and `Nr+`/`Nr-` collapse into one list because eq. (1) costs are symmetric and this repair
//! never culls (pitfall 7 of `ALGORITHMS.md`: asymmetric culling is the classic bug; with a fixed radius
//! there is nothing to cull). A repair scans lists far more often than it reads costs (most neighbours are
//! rejected on their tree cost alone), so ids sit in their own array: a scan of 40 neighbours reads three
//! cache lines. Edges are only added when the state is built or synced with a grown tree; the rows are then
//! rebuilt in one pass (edge indices stay, entry positions move).
//!
//! # Cached costs
//! - a number `> 0`: the search cost of the segment, known;
//! - `+inf`: the segment is blocked (known);
//! - [`STALE`] (NaN): the segment is known to be valid but its cost must be recomputed (an obstacle changed
//!   the clearance field nearby);
//! - [`UNKNOWN`] (negative): neither is known; the first use evaluates `CostSpace::motion_cost`.

use std::collections::BTreeMap;
use std::ops::Range;

use tpp_geom::Real;

/// Cached cost of an edge whose segment is valid but whose cost is out of date.
pub(crate) const STALE: Real = Real::NAN;

/// Cached cost of an edge about which nothing is known.
pub(crate) const UNKNOWN: Real = -1.0;

/// One entry of a vertex's row, gathered from the flat arrays (for code off the hot paths).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Adjacent {
    /// The neighbouring vertex.
    pub(crate) vertex: u32,
    /// Index of the shared edge record.
    pub(crate) edge: u32,
}

/// One undirected edge: its ends (`a < b`) and the positions of its two entries.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Edge {
    pub(crate) a: u32,
    pub(crate) b: u32,
    at_a: u32,
    at_b: u32,
}

/// The neighbour graph of one tree; see the module docs.
#[derive(Clone, Debug)]
pub(crate) struct NeighbourGraph {
    offsets: Vec<u32>,
    ids: Vec<u32>,
    costs: Vec<Real>,
    entry_edges: Vec<u32>,
    edges: Vec<Edge>,
    /// Edges waiting for the next rebuild: `(a, b) -> (length, cost)`.
    pending: BTreeMap<(u32, u32), (Real, Real)>,
    /// The longest edge ever added, metres.
    max_length: Real,
}

impl Default for NeighbourGraph {
    fn default() -> Self {
        Self {
            offsets: vec![0],
            ids: Vec::new(),
            costs: Vec::new(),
            entry_edges: Vec::new(),
            edges: Vec::new(),
            pending: BTreeMap::new(),
            max_length: 0.0,
        }
    }
}

impl NeighbourGraph {
    /// Vertices covered (ids `0..len()`).
    pub(crate) fn len(&self) -> usize {
        self.offsets.len() - 1
    }

    /// Number of undirected edges (not counting pending ones).
    pub(crate) fn edge_count(&self) -> usize {
        self.edges.len()
    }

    /// The longest edge, metres (0 without edges).
    pub(crate) fn max_length(&self) -> Real {
        self.max_length
    }

    /// Queues the edge `a`-`b` (`a != b`) of length `length` with cached cost `cost` for the next
    /// [`NeighbourGraph::rebuild`]; the caller makes sure it is not in the graph yet. A second call for the
    /// same pair replaces the first.
    pub(crate) fn add_edge(&mut self, a: u32, b: u32, length: Real, cost: Real) {
        debug_assert!(a != b);
        self.pending.insert((a.min(b), a.max(b)), (length, cost));
    }

    /// Covers vertices `0..n` and puts the pending edges into the rows (one pass over every edge).
    pub(crate) fn rebuild(&mut self, n: usize) {
        let n = n.max(self.len());
        if n == self.len() && self.pending.is_empty() {
            return;
        }
        let mut costs: Vec<Real> = self.edges.iter().map(|e| self.costs[e.at_a as usize]).collect();
        for (&(a, b), &(length, cost)) in &self.pending {
            self.edges.push(Edge { a, b, at_a: 0, at_b: 0 });
            costs.push(cost);
            self.max_length = self.max_length.max(length);
        }
        self.pending.clear();
        let mut degree = vec![0u32; n + 1];
        for e in &self.edges {
            degree[e.a as usize] += 1;
            degree[e.b as usize] += 1;
        }
        self.offsets.clear();
        self.offsets.push(0);
        let mut total = 0u32;
        for &d in &degree[..n] {
            total += d;
            self.offsets.push(total);
        }
        let m = total as usize;
        self.ids = vec![0; m];
        self.costs = vec![0.0; m];
        self.entry_edges = vec![0; m];
        let mut fill: Vec<u32> = self.offsets[..n].to_vec();
        for (k, e) in self.edges.iter_mut().enumerate() {
            let (at_a, at_b) = (fill[e.a as usize], fill[e.b as usize]);
            fill[e.a as usize] += 1;
            fill[e.b as usize] += 1;
            e.at_a = at_a;
            e.at_b = at_b;
            for (at, other) in [(at_a, e.b), (at_b, e.a)] {
                self.ids[at as usize] = other;
                self.costs[at as usize] = costs[k];
                self.entry_edges[at as usize] = k as u32;
            }
        }
    }

    /// The edge `a`-`b`, if present in the rows (a scan of `a`'s ids).
    pub(crate) fn find_edge(&self, a: u32, b: u32) -> Option<u32> {
        self.entries(a).find(|&k| self.ids[k] == b).map(|k| self.entry_edges[k])
    }

    /// The entry positions of `v`'s row.
    #[inline]
    pub(crate) fn entries(&self, v: u32) -> Range<usize> {
        self.offsets[v as usize] as usize..self.offsets[v as usize + 1] as usize
    }

    /// The neighbour at entry `k`.
    #[inline]
    pub(crate) fn id(&self, k: usize) -> u32 {
        self.ids[k]
    }

    /// The cached cost at entry `k` (see the module docs for its states).
    #[inline]
    pub(crate) fn entry_cost(&self, k: usize) -> Real {
        self.costs[k]
    }

    /// The edge of entry `k`.
    #[inline]
    pub(crate) fn entry_edge(&self, k: usize) -> u32 {
        self.entry_edges[k]
    }

    /// The entries of `v`'s row.
    pub(crate) fn neighbours(&self, v: u32) -> impl Iterator<Item = Adjacent> + '_ {
        self.entries(v).map(|k| Adjacent {
            vertex: self.ids[k],
            edge: self.entry_edges[k],
        })
    }

    /// The neighbour ids of `v`.
    #[inline]
    pub(crate) fn neighbour_ids(&self, v: u32) -> &[u32] {
        &self.ids[self.entries(v)]
    }

    /// The cached cost of edge `e`.
    #[inline]
    pub(crate) fn cost(&self, e: u32) -> Real {
        self.costs[self.edges[e as usize].at_a as usize]
    }

    /// Sets the cached cost of edge `e` (in both of its entries).
    #[inline]
    pub(crate) fn set_cost(&mut self, e: u32, cost: Real) {
        let r = self.edges[e as usize];
        self.costs[r.at_a as usize] = cost;
        self.costs[r.at_b as usize] = cost;
    }

    /// True when the two entries of edge `e` sit in the rows of its ends, name each other, and carry the
    /// same cost.
    pub(crate) fn entries_agree(&self, e: u32) -> bool {
        let r = self.edges[e as usize];
        let (x, y) = (r.at_a as usize, r.at_b as usize);
        self.entries(r.a).contains(&x)
            && self.entries(r.b).contains(&y)
            && self.ids[x] == r.b
            && self.ids[y] == r.a
            && self.entry_edges[x] == e
            && self.entry_edges[y] == e
            && self.costs[x].to_bits() == self.costs[y].to_bits()
    }

    /// Every edge record, in insertion order.
    pub(crate) fn edges(&self) -> &[Edge] {
        &self.edges
    }

    /// Bytes held by the rows and edge records.
    pub(crate) fn memory_bytes(&self) -> usize {
        self.offsets.capacity() * 4
            + self.ids.capacity() * 4
            + self.costs.capacity() * 8
            + self.entry_edges.capacity() * 4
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
    fn edges_are_shared_by_both_ends_and_survive_rebuilds() {
        let mut g = NeighbourGraph::default();
        g.add_edge(2, 0, 1.5, UNKNOWN);
        g.add_edge(1, 2, 0.5, 3.0);
        g.rebuild(3);
        let e = g.find_edge(0, 2).unwrap();
        assert_eq!(g.find_edge(2, 0), Some(e));
        assert_eq!(g.find_edge(0, 1), None);
        assert_eq!(g.neighbour_ids(2).len(), 2);
        assert_eq!((g.edges()[e as usize].a, g.edges()[e as usize].b), (0, 2));
        assert_eq!(g.max_length(), 1.5);
        assert!(!is_known(g.cost(e)) && !is_known(STALE) && is_known(Real::INFINITY));
        g.set_cost(e, 2.0);
        assert_eq!(g.cost(e), 2.0);
        // More vertices and an edge later: costs and indices stay.
        g.add_edge(3, 0, 1.0, 4.0);
        g.rebuild(4);
        assert_eq!(g.len(), 4);
        assert_eq!(g.cost(e), 2.0);
        assert_eq!(g.find_edge(2, 0), Some(e));
        assert_eq!(g.cost(g.find_edge(0, 3).unwrap()), 4.0);
        assert!((0..g.edge_count() as u32).all(|k| g.entries_agree(k)));
        assert_eq!(g.edge_count(), 3);
        assert!(g.memory_bytes() > 0);
        let k = g.entries(1).start;
        assert_eq!((g.id(k), g.entry_cost(k), g.entry_edge(k)), (2, 3.0, 1));
    }
}
