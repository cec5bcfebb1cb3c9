//! The steps of one obstacle event ([`Rrtx::apply`], `events.rs`), in the order the event runs them: which
//! vertices a change invalidates or frees ([`Rrtx::classify`]), the per-edge scan (`scan.rs`), the cull of
//! orphans and invalid vertices ([`Rrtx::cull`]), the propagation of changed tree-edge costs
//! ([`Rrtx::propagate_edge_costs`]), and the rewiring around freed space ([`Rrtx::revalidate`],
//! [`Rrtx::requeue`]); `reduce_inconsistency` (or its early-stopped form) ends the event.

use tpp_geom::{CostSpace, Point, Real};
use tpp_trrt::{Tree, VertexId};

use super::changes::Changes;
use super::events::{subtree_costs, ChangeKind};
use super::{Rrtx, UPDATE};
use crate::graph::{Logged, UNKNOWN};

/// What the per-edge scan found.
pub(super) struct Scan {
    /// Children whose tree edge the change blocks: roots of subtrees to orphan.
    pub orphan_roots: Vec<VertexId>,
    /// Tree edges `(child, new cost)` whose cost changed.
    pub updates: Vec<(VertexId, Real)>,
    /// Vertices an edge of a batch with a removal touched (they look for a better parent).
    pub touched: Vec<u32>,
}

/// How raised vertices are queued after the tree-edge costs changed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum RaiseMode {
    /// The exhaustive repair: raised vertices are queued as their rise is committed.
    Exhaustive,
    /// Early stop, additions only, no epsilon: raised vertices queued under a lower bound of their final
    /// cost (`min(old cost, k_old)`), with `k_old` the queue's smallest key before the changes.
    BoundKeys(Real),
    /// Early stop otherwise: a raised vertex looks for its best parent at once.
    ParentNow,
}

impl Rrtx {
    /// The region's vertices that a new obstacle covers (`newly_invalid`), and the invalid vertices a
    /// removal frees (`freed`); `tighten` says the batch holds additions only.
    pub(super) fn classify(
        &self,
        tree: &Tree,
        space: &impl CostSpace,
        changed: &Changes,
        region: &[u32],
        tighten: bool,
    ) -> (Vec<VertexId>, Vec<VertexId>) {
        // A point is the segment from it to itself.
        let blocks = |p: Point| changed.blocks(p, p);
        let in_reach = |p: Point, kind: ChangeKind| changed.meets_reach(p, p, kind);
        let newly_invalid: Vec<VertexId> = region
            .iter()
            .map(|&v| VertexId(v))
            .filter(|&v| v != VertexId::ROOT && in_reach(tree.point(v), ChangeKind::Added) && blocks(tree.point(v)))
            .filter(|&v| tighten || !space.segment_valid(tree.point(v), tree.point(v)))
            .collect();
        if tighten {
            return (newly_invalid, Vec::new());
        }
        let freed = self
            .invalid
            .iter()
            .copied()
            .filter(|&w| in_reach(tree.point(w), ChangeKind::Removed))
            .filter(|&w| space.segment_valid(tree.point(w), tree.point(w)))
            .collect();
        (newly_invalid, freed)
    }

    /// The per-edge pass of the module docs. `lazy`: an early-stopped batch of additions, whose non-tree
    /// edges learn of the additions when they are next read (`graph.rs`): such a repair reads a fraction of
    /// them, while an exhaustive one reads most, and marking them in one pass over the region's rows is
    /// cheaper than resolving them one read at a time.
    pub(super) fn scan(
        &mut self,
        tree: &Tree,
        space: &impl CostSpace,
        changed: &Changes,
        region: &[u32],
        newly_invalid: &[VertexId],
        lazy: bool,
    ) -> Scan {
        let mut scan = Scan {
            orphan_roots: newly_invalid.iter().copied().filter(|&v| tree.is_attached(v)).collect(),
            updates: Vec::new(),
            touched: Vec::new(),
        };
        if lazy {
            let rr = space.robot_radius();
            self.graph.log_additions(changed.list.iter().map(|c| Logged {
                region: c.region,
                reach: c.reach,
                shape: c.placed.clone(),
                radius: rr,
            }));
            self.scan_tree_edges(tree, space, changed, region, &mut scan);
        } else {
            self.scan_edges(tree, space, changed, region, &mut scan);
        }
        scan
    }

    /// Cull: orphans the subtrees below `orphan_roots` (`propagateDescendants`), then takes the vertices a
    /// new obstacle covers out of the tree's index and the queue for good.
    pub(super) fn cull(&mut self, tree: &mut Tree, orphan_roots: &[VertexId], newly_invalid: &[VertexId]) {
        self.propagate_descendants(tree, orphan_roots);
        for &v in newly_invalid {
            self.queue.remove(v.0);
            self.g[v.index()] = Real::INFINITY;
            self.flags[v.index()] = 0;
            self.invalid.push(v);
        }
        // One pass over the tree's index for all of them (the root is never among them).
        let done = tree.invalidate_many(newly_invalid);
        debug_assert_eq!(
            done,
            newly_invalid.len(),
            "newly invalid vertices are distinct and valid"
        );
        self.stats.invalidated = newly_invalid.len();
    }

    /// Sets the new tree-edge costs `updates`: a lowered edge queues its child to rewire its neighbours, a
    /// raised one commits the rise in the child's subtree and queues the raised vertices as `mode` says.
    pub(super) fn propagate_edge_costs(
        &mut self,
        tree: &mut Tree,
        space: &impl CostSpace,
        updates: Vec<(VertexId, Real)>,
        mode: RaiseMode,
    ) {
        // Costs before the change, taken before any edge is set: the lower bounds of `BoundKeys`.
        let old_costs = match mode {
            RaiseMode::BoundKeys(_) => subtree_costs(tree, &updates),
            _ => Vec::new(),
        };
        let mut raised = Vec::new();
        for (c, new) in updates {
            let old = tree.edge_cost(c);
            // Orphaned children have no parent edge left; their edge is costed again when re-attached.
            if tree.parent(c).is_some() && tree.set_edge_cost(c, new).is_ok() {
                if new > old {
                    self.stats.raised += 1;
                    raised.push(c);
                } else {
                    self.stats.lowered += 1;
                    self.push(tree, c.0);
                }
            }
        }
        let raised = self.commit_raises(tree, raised);
        match mode {
            RaiseMode::Exhaustive => {}
            RaiseMode::BoundKeys(k_old) => {
                // Final costs only rise with additions, and were at least `min(old cost, k_old)` before
                // (`target.rs`): a key no higher than the vertex's final cost.
                for v in raised {
                    let i = v.index();
                    let lower = old_costs[i].min(k_old);
                    debug_assert!(!old_costs[i].is_nan(), "every raised vertex is below a raised edge");
                    self.push_key(tree, v.0, (lower.min(self.g[i]).min(tree.cost(v)), self.g[i]));
                }
            }
            RaiseMode::ParentNow => {
                // The early stop needs every queued key to bound what its vertex can reach (`target.rs`): a
                // raised vertex looks for its best parent now instead of when popped.
                for v in raised {
                    self.update_lmc(tree, v, space);
                    self.push(tree, v.0);
                }
            }
        }
    }

    /// Revalidates the vertices a removal freed; their edges' costs become unknown, and they and their
    /// neighbours join `touched`.
    pub(super) fn revalidate(&mut self, tree: &mut Tree, freed: &[VertexId], touched: &mut Vec<u32>) {
        if freed.is_empty() {
            return;
        }
        self.invalid.retain(|w| !freed.contains(w));
        for &w in freed {
            let done = tree.revalidate(w);
            debug_assert!(done.is_ok(), "an invalid vertex of the tree can be revalidated");
            for k in self.graph.entries(w.0) {
                self.graph.set_cost(self.graph.entry_edge(k), UNKNOWN);
                touched.push(self.graph.id(k));
            }
            touched.push(w.0);
        }
        self.stats.revalidated = freed.len();
    }

    /// Every valid vertex of `touched` looks for its best parent and is queued (RRT^X `removeObstacle`).
    pub(super) fn requeue(&mut self, tree: &mut Tree, space: &impl CostSpace, mut touched: Vec<u32>) {
        touched.sort_unstable();
        touched.dedup();
        for &v in &touched {
            let vid = VertexId(v);
            if tree.is_valid(vid) {
                self.update_lmc(tree, vid, space);
                self.flags[v as usize] |= UPDATE;
                self.push(tree, v);
            }
        }
    }
}
