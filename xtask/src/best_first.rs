//! [`BestFirst`]: the one best-first search over numbered nodes that xtask's grid searches share: A* for
//! Basic Theta* (`baselines/theta_star.rs`) and Dijkstra (no heuristic) for the fine-grid optimum
//! (`grid_optimum.rs`). Each caller expands its own nodes (8 corner moves with line of sight, 16 costed
//! moves); the queue, the costs, the closed set and the tie-breaking live here.
//!
//! The queue pops the smallest `f`, ties toward the larger `g` (deeper nodes first, A*'s usual choice),
//! then toward the smaller node id, so a search is deterministic. Scratch arrays are stamped with an epoch,
//! so a search on the same grid reuses them without clearing.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use tpp_geom::Real;

/// An entry of the open queue.
#[derive(Copy, Clone, PartialEq)]
struct Open {
    f: Real,
    g: Real,
    node: u32,
}

impl Eq for Open {}

impl Ord for Open {
    fn cmp(&self, other: &Self) -> Ordering {
        // A max-heap: the smallest f is the greatest; ties toward larger g, then the smaller id.
        other
            .f
            .total_cmp(&self.f)
            .then(self.g.total_cmp(&other.g))
            .then(other.node.cmp(&self.node))
    }
}

impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// The state of best-first searches over nodes `0..n`, reusable from one search to the next.
pub struct BestFirst {
    g: Vec<Real>,
    stamp: Vec<u32>,
    closed: Vec<u32>,
    epoch: u32,
    open: BinaryHeap<Open>,
}

impl BestFirst {
    /// Scratch for searches over `n` nodes.
    pub fn new(n: usize) -> Self {
        Self {
            g: vec![0.0; n],
            stamp: vec![0; n],
            closed: vec![0; n],
            epoch: 0,
            open: BinaryHeap::new(),
        }
    }

    /// Starts a new search: every node unreached and open, the queue empty.
    pub fn start(&mut self) {
        self.epoch += 1;
        self.open.clear();
    }

    /// The cost reached at `node` in this search (`+inf` when unreached).
    pub fn g(&self, node: u32) -> Real {
        if self.stamp[node as usize] == self.epoch {
            self.g[node as usize]
        } else {
            Real::INFINITY
        }
    }

    /// True when `node` was expanded in this search.
    pub fn is_closed(&self, node: u32) -> bool {
        self.closed[node as usize] == self.epoch
    }

    /// Offers `node` the cost `g` (and queue priority `f`, `g` plus the heuristic): taken, and queued, when
    /// it is below the cost reached so far. Returns whether it was taken.
    pub fn offer(&mut self, node: u32, g: Real, f: Real) -> bool {
        if g < self.g(node) {
            self.stamp[node as usize] = self.epoch;
            self.g[node as usize] = g;
            self.open.push(Open { f, g, node });
            true
        } else {
            false
        }
    }

    /// The next node to expand with its cost, closed from now on; `None` when the queue is empty. Entries
    /// made stale by a later, cheaper offer are skipped.
    pub fn pop(&mut self) -> Option<(u32, Real)> {
        while let Some(Open { g, node, .. }) = self.open.pop() {
            if self.is_closed(node) || g > self.g(node) {
                continue;
            }
            self.closed[node as usize] = self.epoch;
            return Some((node, g));
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Dijkstra on a small weighted digraph, against hand-computed distances.
    #[test]
    fn dijkstra_on_a_small_graph() {
        let edges: [&[(u32, Real)]; 4] = [&[(1, 4.0), (2, 1.0)], &[(3, 1.0)], &[(1, 2.0), (3, 5.0)], &[]];
        let mut search = BestFirst::new(4);
        for _ in 0..2 {
            search.start();
            search.offer(0, 0.0, 0.0);
            let mut order = Vec::new();
            while let Some((u, g)) = search.pop() {
                order.push(u);
                for &(v, c) in edges[u as usize] {
                    if !search.is_closed(v) {
                        search.offer(v, g + c, g + c);
                    }
                }
            }
            assert_eq!(order, [0, 2, 1, 3]);
            assert_eq!((0..4).map(|v| search.g(v)).collect::<Vec<_>>(), [0.0, 3.0, 1.0, 4.0]);
        }
        search.start();
        assert_eq!(search.g(3), Real::INFINITY, "a new search forgets the last one");
        assert!(!search.offer(3, Real::INFINITY, 0.0), "an infinite cost is never taken");
    }

    #[test]
    fn ties_pop_the_deeper_then_the_smaller_id() {
        let mut search = BestFirst::new(3);
        search.start();
        search.offer(2, 1.0, 5.0);
        search.offer(1, 1.0, 5.0);
        search.offer(0, 3.0, 5.0);
        let popped: Vec<u32> = std::iter::from_fn(|| search.pop().map(|(n, _)| n)).collect();
        assert_eq!(popped, [0, 1, 2]);
    }
}
