//! Obstacle events on a tree: [`ObstacleChange`] and [`Rrtx::apply`], RRT^X's `updateObstacles` with the
//! cost-field changes of eq. (1) (`ALGORITHMS.md` section 4d [P]).
//!
//! # Which edges change
//! With `c = 1/delta^2` a new obstacle raises the cost of every edge whose samples it comes closest to, not
//! only of the edges it blocks. [`tpp_geom::Space::influence_region`] bounds the points whose clearance
//! (exact or field) changes, so an edge can change only when its bounding box meets that region. The
//! vertices whose edges can do so are found with one radius query of the tree's index per change (the
//! region padded by the longest neighbour edge); then, per edge:
//!
//! - a **tree edge** is recomputed at once (its cost is part of the tree's costs). Blocked: the child is an
//!   orphan root (`propagateDescendants`). Raised (LPA*'s underconsistent case): the new cost is set, and
//!   every vertex of the child's subtree, whose cost rose with it, commits the rise (`g = lmc`) and is queued
//!   for `update_lmc` (a better parent may exist now); committing means any later fall is propagated by
//!   `rewire_neighbors`. This is cheaper than RRT^X's "treat it as blocked" (orphaning the subtree), which
//!   throws away paths that are still valid. Lowered (a removal): the child is queued to rewire its
//!   neighbours (`removeObstacle`);
//! - any **other edge** only has its cached cost marked stale (or blocked, when the new shape meets it;
//!   exact continuous test against that shape alone) and is recomputed if a later step looks at it. For a
//!   batch of additions even the marking is deferred: the batch is logged in the graph and each entry is
//!   resolved against the log when it is next read (`graph.rs`), so a repair pays only for the edges it
//!   reads. After an addition costs only rise, so non-tree edges cannot break consistency. After a removal
//!   they may fall: both ends run `update_lmc` (RRT^X `removeObstacle`: "updateLMC(v); if lmc(v) != g(v),
//!   verrifyQueue"); a batch with a removal marks every edge at once.
//!
//! Vertices inside a new obstacle are invalidated (never parents again, out of the tree's index); those
//! freed by a removal are revalidated and look for a parent. Then `reduce_inconsistency` runs until the
//! queue is empty ([`Rrtx::apply`]), or until the robot's connection cost is final ([`Rrtx::apply_toward`],
//! `target.rs`).
//!
//! Additions only lower clearance (the exact clearance is a minimum over obstacles, and the field is patched
//! with the same minimum), removals only raise it; a batch mixing both is handled without relying on that.

use tpp_geom::{CostSpace, ObstacleId, Point, Real, Shape, Space};
use tpp_trrt::{Tree, VertexId};

use super::changes::Changes;
use super::steps::RaiseMode;
use super::{Focus, RepairStats, RobotTarget, Rrtx, UPDATE};
use crate::error::DynamicError;

/// Whether an obstacle appeared or went away.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ChangeKind {
    /// The obstacle is new in the space.
    Added,
    /// The obstacle was removed from the space.
    Removed,
}

/// One obstacle event, as [`Rrtx::apply`] takes it: the shape and the box outside which the space's
/// clearance did not change.
#[derive(Clone, Debug, PartialEq)]
pub struct ObstacleChange {
    /// Added or removed.
    pub kind: ChangeKind,
    /// The obstacle.
    pub shape: Shape,
    /// Corners `(min, max)` of a box holding every point whose clearance changed: the space's
    /// `influence_region` of the shape, taken on the space *without* the shape.
    pub region: (Point, Point),
}

impl ObstacleChange {
    /// The change of adding `shape` to `space_before` (call it before adding the shape).
    pub fn added(space_before: &Space, shape: &Shape) -> Self {
        Self {
            kind: ChangeKind::Added,
            shape: shape.clone(),
            region: space_before.influence_region(shape),
        }
    }

    /// The change of removing `shape` from a space, given that space after the removal.
    pub fn removed(space_after: &Space, shape: &Shape) -> Self {
        Self {
            kind: ChangeKind::Removed,
            shape: shape.clone(),
            region: space_after.influence_region(shape),
        }
    }
}

/// Adds `shape` to `space` and returns its id with the change to hand to [`Rrtx::apply`] (the influence
/// region is taken before the addition, as it must be).
pub fn add_obstacle(space: &mut Space, shape: &Shape) -> (ObstacleId, ObstacleChange) {
    let change = ObstacleChange::added(space, shape);
    (space.add_obstacle(shape), change)
}

/// Removes obstacle `id` from `space` and returns the change to hand to [`Rrtx::apply`]; `None` when the
/// obstacle is not there.
pub fn remove_obstacle(space: &mut Space, id: ObstacleId) -> Option<ObstacleChange> {
    let shape = space.obstacle(id)?.shape().clone();
    space.remove_obstacle(id);
    Some(ObstacleChange::removed(space, &shape))
}

/// The tree's cost of every vertex below the tree edges `updates` will raise (NaN elsewhere), by id.
pub(super) fn subtree_costs(tree: &Tree, updates: &[(VertexId, Real)]) -> Vec<Real> {
    let mut out = vec![Real::NAN; tree.len()];
    let mut stack: Vec<VertexId> = updates
        .iter()
        .filter(|&&(c, new)| tree.parent(c).is_some() && new > tree.edge_cost(c))
        .map(|&(c, _)| c)
        .collect();
    while let Some(x) = stack.pop() {
        if out[x.index()].is_nan() {
            out[x.index()] = tree.cost(x);
            stack.extend(tree.children(x));
        }
    }
    out
}

impl Rrtx {
    /// Applies obstacle events to the tree: RRT^X `updateObstacles` (see the module docs), after which the
    /// tree is consistent over the neighbour graph in `space` (the space *with* the changes made). Fails only
    /// when the tree grew since the last [`Rrtx::sync`]. The root is never invalidated: a change that covers
    /// it leaves every other vertex unreachable (infinite costs), which is what the space says.
    ///
    /// Complexity: one box query of the tree's index per distinct region of the changes, a scan of the edges
    /// of the vertices near the changes (each edge asking the batch's cell grids, `changes.rs`, not every
    /// change), and
    /// `reduce_inconsistency` over the vertices whose cost moved (each scans its neighbour list once or
    /// twice), `O(k log k)` for `k` such vertices.
    pub fn apply(
        &mut self,
        tree: &mut Tree,
        space: &impl CostSpace,
        changes: &[ObstacleChange],
    ) -> Result<RepairStats, DynamicError> {
        self.apply_with(tree, space, changes, None)
    }

    /// [`Rrtx::apply`] with the robot-targeted early stop ([`Rrtx::reduce_toward`]): afterwards the robot's
    /// connection cost within `target.radius` is the one [`Rrtx::apply`] gives, and vertices the robot does
    /// not need may stay queued ([`Rrtx::queued`]) until a later reduction. With no change it still runs the
    /// early-stopped reduction (finishing what a previous call left, as far as the robot needs).
    pub fn apply_toward(
        &mut self,
        tree: &mut Tree,
        space: &impl CostSpace,
        changes: &[ObstacleChange],
        target: &RobotTarget,
    ) -> Result<RepairStats, DynamicError> {
        self.apply_with(tree, space, changes, Some(target))
    }

    fn apply_with(
        &mut self,
        tree: &mut Tree,
        space: &impl CostSpace,
        changes: &[ObstacleChange],
        target: Option<&RobotTarget>,
    ) -> Result<RepairStats, DynamicError> {
        self.check_sync(tree)?;
        self.stats = RepairStats::default();
        if self.unfinished {
            // A bounded repair left its queue part-way (`bounded.rs`): its keys are not the early stop's
            // bounds, so it is finished first, as RRT^X's own order would.
            self.finish(tree, space);
        }
        // The smallest key before the changes (over the whole queue: a focus may order it otherwise): every
        // vertex whose cost is wrong now has a correct cost at least this (`target.rs`). Then the queue is
        // ordered for this operation: toward the robot, or by key alone.
        let k_old = self.queue.min_key();
        self.set_focus(tree, target.map(|t| Focus::of(t, space)));
        self.low_keys = target.is_some();
        if changes.is_empty() {
            if let Some(t) = target {
                self.reduce_toward(tree, space, t);
            }
            self.low_keys = false;
            return Ok(self.stats);
        }
        self.stage(tree, space, changes, target, k_old);
        // Reduce inconsistency.
        match target {
            Some(t) => self.reduce_toward(tree, space, t),
            None => self.reduce_inconsistency(tree, space),
        }
        self.low_keys = false;
        Ok(self.stats)
    }

    /// Every step of an obstacle event but the final reduction: the scan, the cull, the propagation of the
    /// changed tree-edge costs and the rewiring around freed space, leaving the queue to reduce. `k_old` is
    /// the queue's smallest key before the changes.
    pub(super) fn stage(
        &mut self,
        tree: &mut Tree,
        space: &impl CostSpace,
        changes: &[ObstacleChange],
        target: Option<&RobotTarget>,
        k_old: Real,
    ) {
        let changed = Changes::new(changes, space.robot_radius());
        let tighten = changed.all_added();
        let mut region = self.region_vertices(tree, &changed);
        // In id order, the order of the rows and side tables in memory: the scans below stream.
        region.sort_unstable();
        self.stats.region_vertices = region.len();
        let (newly_invalid, freed) = self.classify(tree, space, &changed, &region, tighten);
        let scan = self.scan(
            tree,
            space,
            &changed,
            &region,
            &newly_invalid,
            tighten && target.is_some(),
        );
        // Cull: orphans first (so no edge update below walks a subtree about to be detached), then
        // invalidation.
        self.cull(tree, &scan.orphan_roots, &newly_invalid);
        // Propagate the changed edge costs.
        let mode = if target.is_none() {
            RaiseMode::Exhaustive
        } else if tighten && self.config.epsilon == 0.0 {
            RaiseMode::BoundKeys(k_old)
        } else {
            RaiseMode::ParentNow
        };
        self.propagate_edge_costs(tree, space, scan.updates, mode);
        // Rewire around what a removal freed, and every vertex an edge of a removal batch touched.
        let mut touched = scan.touched;
        self.revalidate(tree, &freed, &mut touched);
        self.requeue(tree, space, touched);
    }

    /// Commits the cost rises below the raised tree edges `roots`: every vertex of their subtrees whose cost
    /// rose gets `g = lmc`, and is queued to look for a better parent (`update_lmc`) when the rise exceeds
    /// `epsilon`. A rise may be committed without telling the neighbours (what they rely on,
    /// `cost(u) <= cost(v) + d(v, u)`, only gets weaker), and committing it means any later fall below the
    /// new `g` is propagated by `rewire_neighbors`, even a fall to a value still above the old one that a
    /// neighbour had already compared against. Returns the vertices queued for `update_lmc`.
    pub(super) fn commit_raises(&mut self, tree: &Tree, mut stack: Vec<VertexId>) -> Vec<VertexId> {
        let eps = self.config.epsilon;
        self.marks.clear();
        let mut queued = Vec::new();
        while let Some(x) = stack.pop() {
            let i = x.index();
            let lmc = tree.cost(x);
            if !self.marks.insert(x.0) {
                continue;
            }
            if lmc > self.g[i] + eps {
                self.flags[i] |= UPDATE;
                self.g[i] = lmc;
                self.push(tree, x.0);
                queued.push(x);
            } else if lmc > self.g[i] {
                self.g[i] = lmc;
            } else if eps == 0.0 && lmc.is_finite() {
                // Every vertex below a raised edge rose; this one still had a fall pending (`g > lmc`: an
                // early stop left the ancestor that lowered it queued), so it rose from below `g` and must
                // look for a better parent too. With `epsilon > 0` no early stop runs, and `g >= lmc` here
                // is a fall within `epsilon`, left as it was.
                self.flags[i] |= UPDATE;
                self.push(tree, x.0);
                queued.push(x);
            } else {
                continue;
            }
            stack.extend(tree.children(x));
        }
        queued
    }
}
