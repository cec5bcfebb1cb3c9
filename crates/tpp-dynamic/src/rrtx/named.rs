//! The paper's named steps of RRT^X on a tree (`ALGORITHMS.md` section 4): `update_lmc` (the best parent
//! among the neighbours), `rewire_neighbors` (a lowered cost offered to the neighbours),
//! `propagate_descendants` (a blocked subtree orphaned), and `reduce_inconsistency` (the queue worked
//! until consistent), with the cached edge costs they read.

use tpp_geom::{CostSpace, Point, Real};
use tpp_trrt::{Tree, VertexId};

use super::{Rrtx, REWIRE, UPDATE};
use crate::graph::{is_known, is_stale, stale_bound};

impl Rrtx {
    /// The search cost of edge `e` between the points `a` and `b`, evaluated and cached when not known.
    pub(super) fn edge_cost(&mut self, e: u32, a: Point, b: Point, space: &impl CostSpace) -> Real {
        let c = self.graph.cost_at(e, || (a, b));
        if is_known(c) {
            return c;
        }
        // A stale edge is known to be valid: only its cost changed.
        let d = if is_stale(c) {
            space.segment_cost(a, b)
        } else {
            space.motion_cost(a, b)
        };
        self.graph.set_cost(e, d);
        self.stats.edges_evaluated += 1;
        d
    }

    /// Makes `parent` the parent of `v` over an edge of cost `d`. Callers only offer strict improvements,
    /// `cost(parent) + d < cost(v)`, so `parent` cannot descend from `v` (descendants cost at least as much
    /// as `v`, edge costs being positive) and the tree accepts the change.
    pub(super) fn reparent(&mut self, tree: &mut Tree, v: u32, parent: VertexId, d: Real) {
        let done = tree.reparent_improving(VertexId(v), parent, d);
        debug_assert!(done.is_ok(), "a strict improvement is a valid re-parenting: {done:?}");
        if done.is_ok() {
            self.stats.rewired += 1;
        }
    }

    /// RRT^X `updateLMC(v)`: re-parents `v` to the neighbour `u` minimising `cost(u) + d(u, v)` when that is
    /// below `v`'s cost. Candidates are pruned by the lower bound `cost(u) + max(w_b |u - v|, stale bound)` before an unknown
    /// edge is evaluated. Never for the root.
    pub fn update_lmc(&mut self, tree: &mut Tree, v: VertexId, space: &impl CostSpace) {
        if v == VertexId::ROOT || !tree.is_valid(v) {
            return;
        }
        let w_b = space.cost_params().w_b;
        let pv = tree.point(v);
        let mut best = tree.cost(v);
        let mut choice = None;
        for k in self.graph.entries(v.0) {
            let u = VertexId(self.graph.id(k));
            // Invalid and orphaned vertices have an infinite cost and fail this test (costs are never NaN).
            let lu = tree.cost(u);
            if lu >= best {
                continue;
            }
            let c = self.graph.entry_cost_at(k, || (tree.point(u), pv));
            let d = if is_known(c) {
                c
            } else {
                let pu = tree.point(u);
                if lu + (w_b * (pu - pv).norm()).max(stale_bound(c)) >= best {
                    continue;
                }
                self.edge_cost(self.graph.entry_edge(k), pu, pv, space)
            };
            if lu + d < best {
                best = lu + d;
                choice = Some((u, d));
            }
        }
        if let Some((u, d)) = choice {
            self.reparent(tree, v.0, u, d);
        }
    }

    /// RRT^X `rewireNeighbors(v)`: every neighbour `u` (not `v`'s parent) with `cost(v) + d(v, u) < cost(u)`
    /// is re-parented to `v` and queued.
    pub fn rewire_neighbors(&mut self, tree: &mut Tree, v: VertexId, space: &impl CostSpace) {
        let lv = tree.cost(v);
        if !lv.is_finite() || !tree.is_valid(v) {
            return;
        }
        let w_b = space.cost_params().w_b;
        let pv = tree.point(v);
        let parent = tree.parent(v);
        for k in self.graph.entries(v.0) {
            let u = VertexId(self.graph.id(k));
            // The cost test first: it rejects most neighbours with one read (the root costs 0).
            let lu = tree.cost(u);
            if lv >= lu || Some(u) == parent || !tree.is_valid(u) {
                continue;
            }
            let c = self.graph.entry_cost_at(k, || (tree.point(u), pv));
            let d = if is_known(c) {
                c
            } else {
                let pu = tree.point(u);
                if lv + (w_b * (pu - pv).norm()).max(stale_bound(c)) >= lu {
                    continue;
                }
                self.edge_cost(self.graph.entry_edge(k), pv, pu, space)
            };
            if lv + d < lu {
                self.reparent(tree, u.0, v, d);
                self.push(tree, u.0);
            }
        }
    }

    /// RRT^X `propagateDescendants`, for the orphan roots `roots`: (1) every root and every vertex below it,
    /// all generations, is detached and left alone (`Tree::dissolve`), out of the queue, with `g = lmc =
    /// +inf`; (2) every valid, attached neighbour of an orphan is queued for rewiring. Returns the orphans
    /// found.
    pub fn propagate_descendants(&mut self, tree: &mut Tree, roots: &[VertexId]) -> usize {
        self.marks.clear();
        let mut orphans: Vec<VertexId> = Vec::new();
        for &r in roots {
            // A root below an earlier one was dissolved with it.
            if r == VertexId::ROOT || !tree.contains(r) || self.marks.contains(r.0) {
                continue;
            }
            let from = orphans.len();
            let done = tree.dissolve(r, &mut orphans);
            debug_assert!(done.is_ok(), "orphan roots are non-root vertices of the tree");
            for &o in &orphans[from..] {
                self.marks.insert(o.0);
            }
        }
        for &o in &orphans {
            let i = o.index();
            self.queue.remove(o.0);
            self.g[i] = Real::INFINITY;
            self.flags[i] = 0;
        }
        // The attached neighbours of orphans (orphans are detached now, so never among them) rewire.
        let count = orphans.len();
        let boundary = self.attached_neighbours(tree, &mut orphans);
        for u in boundary {
            if self.flags[u as usize] & REWIRE == 0 {
                self.flags[u as usize] |= REWIRE;
                self.push(tree, u);
            }
        }
        self.stats.orphans += count;
        count
    }

    /// The attached neighbours of `orphans` (marked in `self.marks`, detached), each at most once per cell
    /// visit. With the cell index: the members of the cells around the orphans' cells that have an orphan in
    /// their row, and the orphans' far neighbours; that reads the rows of the vertices along the orphans'
    /// boundary instead of those of every orphan. Without it: every orphan's row, in id order (the rows'
    /// order in memory, so the scan streams).
    pub(super) fn attached_neighbours(&self, tree: &Tree, orphans: &mut [VertexId]) -> Vec<u32> {
        let mut out = Vec::new();
        let attached = |u: u32| !self.marks.contains(u) && tree.is_attached(VertexId(u));
        let cells = self.cells.as_ref().filter(|_| self.cells_current(tree));
        match cells {
            Some(cells) => {
                // Each orphan's cell once, then each cell of the blocks around them once, in the order
                // found.
                let mut seen = vec![0u8; cells.cell_count()];
                const ORPHANS: u8 = 1;
                const LISTED: u8 = 2;
                let mut near: Vec<usize> = Vec::new();
                for &o in orphans.iter() {
                    let s = cells.slot(o.0);
                    if seen[s] & ORPHANS == 0 {
                        seen[s] |= ORPHANS;
                        for c in cells.around(s) {
                            if seen[c] & LISTED == 0 {
                                seen[c] |= LISTED;
                                near.push(c);
                            }
                        }
                    }
                }
                for c in near {
                    for &u in cells.members(c) {
                        if attached(u) && self.graph.neighbour_ids(u).iter().any(|&w| self.marks.contains(w)) {
                            out.push(u);
                        }
                    }
                }
                for &o in orphans.iter() {
                    out.extend(cells.far_neighbours(o.0).iter().copied().filter(|&u| attached(u)));
                }
            }
            None => {
                orphans.sort_unstable();
                for &o in orphans.iter() {
                    out.extend(self.graph.neighbour_ids(o.0).iter().copied().filter(|&u| attached(u)));
                }
            }
        }
        out
    }

    /// RRT^X `reduceInconsistency`, run until the queue is empty; see the module docs.
    pub fn reduce_inconsistency(&mut self, tree: &mut Tree, space: &impl CostSpace) {
        self.set_focus(tree, None);
        while let Some(v) = self.queue.pop() {
            self.process(tree, VertexId(v), space);
        }
        self.unfinished = false;
    }

    /// One popped vertex: `update_lmc` if its cost rose above `g + epsilon` (or it was flagged),
    /// `rewire_neighbors` if it fell below `g - epsilon` (or it was flagged), children whose cost moved are
    /// queued, then `g = lmc`.
    pub(super) fn process(&mut self, tree: &mut Tree, v: VertexId, space: &impl CostSpace) {
        let i = v.index();
        let flags = std::mem::take(&mut self.flags[i]);
        if !tree.is_valid(v) {
            return;
        }
        self.stats.popped += 1;
        let eps = self.config.epsilon;
        if flags & UPDATE != 0 || tree.cost(v) > self.g[i] + eps {
            self.update_lmc(tree, v, space);
        }
        let lmc = tree.cost(v);
        if flags & REWIRE != 0 || self.g[i] > lmc + eps {
            self.rewire_neighbors(tree, v, space);
        }
        // Every child whose cost moved is popped too (it commits its new cost and, past `epsilon`, rewires),
        // so no vertex is left with `g != lmc` once the queue is empty.
        let t: &Tree = tree;
        for child in t.children(v) {
            if self.g[child.index()] != t.cost(child) {
                self.push(t, child.0);
            }
        }
        self.g[i] = lmc;
    }
}
