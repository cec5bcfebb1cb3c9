//! Bounded, resumable repair ([`Rrtx::begin_repair`], [`Rrtx::repair_step`]): the same repair as
//! [`Rrtx::apply`], cut into pieces of at most a given amount of work, so that a caller can repair in the
//! background as obstacles are sensed, a little per look, instead of in one batch when a global re-plan
//! needs the trees (issue 24).
//!
//! `begin_repair` runs every step of the event but the final `reduce_inconsistency` (the scan, the cull, the
//! propagation of the changed tree-edge costs, the rewiring around freed space: bounded by the vertices
//! and edges near the changes); `repair_step` pops the queue in RRT^X's own order until the step's work
//! reaches its budget. More changes may begin while work is left: the queue then holds both, as a repair
//! of the two batches one after the other would before its reduction. Once the queue is empty the tree is
//! exactly what [`Rrtx::apply`] of the same changes gives (every vertex's cost its Dijkstra distance over the
//! neighbour graph with `epsilon = 0`: the reduction's result does not depend on where it pauses, since
//! between pops nothing but the queue changes hands).
//!
//! Between steps the tree is valid (every tree edge's cost is the space's, no vertex inside an obstacle has a
//! finite cost) but not yet optimal, and its costs may still rise. [`Rrtx::apply`], [`Rrtx::apply_toward`]
//! and [`Rrtx::sync`] first finish what is left (the early stop relies on bounds that a cut exhaustive
//! reduction does not keep), so none of them ever sees a half-done queue.

use tpp_geom::CostSpace;
use tpp_trrt::{Tree, VertexId};

use super::{ObstacleChange, RepairStats, Rrtx};
use crate::error::DynamicError;

/// What one piece of a bounded repair did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RepairProgress {
    /// This piece's counts (its work in [`RepairStats::work_units`]).
    pub stats: RepairStats,
    /// Vertices left in the queue.
    pub queued: usize,
    /// True when the repair is complete (nothing queued).
    pub done: bool,
}

impl Rrtx {
    /// Begins the repair of `changes` (already made in `space`) without reducing the queue; see the module
    /// docs. Fails only when the tree grew since the last [`Rrtx::sync`].
    pub fn begin_repair(
        &mut self,
        tree: &mut Tree,
        space: &impl CostSpace,
        changes: &[ObstacleChange],
    ) -> Result<RepairProgress, DynamicError> {
        self.check_sync(tree)?;
        self.stats = RepairStats::default();
        let k_old = self.queue.min_key();
        self.set_focus(tree, None);
        self.low_keys = false;
        if !changes.is_empty() {
            self.stage(tree, space, changes, None, k_old);
        }
        self.unfinished = self.queue.len() > 0;
        Ok(self.progress())
    }

    /// Works the queue of a begun repair until this step's work reaches `budget` units (at least one vertex
    /// is processed when any is queued, so every step makes progress) or the queue is empty.
    pub fn repair_step(&mut self, tree: &mut Tree, space: &impl CostSpace, budget: u64) -> RepairProgress {
        self.stats = RepairStats::default();
        self.set_focus(tree, None);
        while self.stats.work_units() < budget.max(1) {
            let Some(v) = self.queue.pop() else { break };
            self.process(tree, VertexId(v), space);
        }
        self.unfinished = self.queue.len() > 0;
        self.progress()
    }

    /// Finishes whatever a bounded repair left (nothing when none is left).
    pub(super) fn finish(&mut self, tree: &mut Tree, space: &impl CostSpace) {
        self.reduce_inconsistency(tree, space);
    }

    /// True when a bounded repair has work left.
    pub fn repair_unfinished(&self) -> bool {
        self.unfinished
    }

    fn progress(&self) -> RepairProgress {
        RepairProgress {
            stats: self.stats,
            queued: self.queue.len(),
            done: self.queue.len() == 0,
        }
    }
}
