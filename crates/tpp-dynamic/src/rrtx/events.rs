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

use tpp_geom::{CostSpace, ObstacleId, PlacedShape, Point, Real, Shape, Space};
use tpp_trrt::{Tree, VertexId};

use super::{Focus, RepairStats, RobotTarget, Rrtx, UPDATE};
use crate::error::DynamicError;
use crate::graph::{is_stale, segment_meets_box, stale, Logged, UNKNOWN};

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

/// A change prepared for the edge scan.
struct Changed {
    kind: ChangeKind,
    placed: PlacedShape,
    /// The shape's bounding box grown by the robot radius: segments outside it keep their validity.
    reach: (Point, Point),
    /// The influence region joined with `reach`: segments outside it keep their cost.
    region: (Point, Point),
}

/// The tree's cost of every vertex below the tree edges `updates` will raise (NaN elsewhere), by id.
fn subtree_costs(tree: &Tree, updates: &[(VertexId, Real)]) -> Vec<Real> {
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

fn join((a_lo, a_hi): (Point, Point), (b_lo, b_hi): (Point, Point)) -> (Point, Point) {
    (
        tpp_geom::point(a_lo.x.min(b_lo.x), a_lo.y.min(b_lo.y)),
        tpp_geom::point(a_hi.x.max(b_hi.x), a_hi.y.max(b_hi.y)),
    )
}

impl Rrtx {
    /// Applies obstacle events to the tree: RRT^X `updateObstacles` (see the module docs), after which the
    /// tree is consistent over the neighbour graph in `space` (the space *with* the changes made). Fails only
    /// when the tree grew since the last [`Rrtx::sync`]. The root is never invalidated: a change that covers
    /// it leaves every other vertex unreachable (infinite costs), which is what the space says.
    ///
    /// Complexity: one radius query per change, a scan of the edges of the vertices near each change, and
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
        let rr = space.robot_radius();
        let changed: Vec<Changed> = changes
            .iter()
            .map(|c| {
                let (lo, hi) = c.shape.bounding_box();
                let reach = (
                    tpp_geom::point(lo.x - rr, lo.y - rr),
                    tpp_geom::point(hi.x + rr, hi.y + rr),
                );
                Changed {
                    kind: c.kind,
                    placed: PlacedShape::new(&c.shape),
                    reach,
                    region: join(c.region, reach),
                }
            })
            .collect();
        let tighten = changed.iter().all(|c| c.kind == ChangeKind::Added);
        let mut region = self.region_vertices(tree, &changed);
        // In id order, the order of the rows and side tables in memory: the scans below stream.
        region.sort_unstable();
        self.stats.region_vertices = region.len();

        // Vertices inside a new obstacle, and invalid vertices a removal freed.
        let blocks = |p: Point| {
            changed
                .iter()
                .any(|c| c.kind == ChangeKind::Added && c.placed.distance_to_point(p) <= rr)
        };
        let in_reach = |p: Point, kind: ChangeKind| {
            changed
                .iter()
                .any(|c| c.kind == kind && segment_meets_box(p, p, c.reach))
        };
        let newly_invalid: Vec<VertexId> = region
            .iter()
            .map(|&v| VertexId(v))
            .filter(|&v| v != VertexId::ROOT && in_reach(tree.point(v), ChangeKind::Added) && blocks(tree.point(v)))
            .filter(|&v| tighten || !space.segment_valid(tree.point(v), tree.point(v)))
            .collect();
        let freed: Vec<VertexId> = if tighten {
            Vec::new()
        } else {
            let candidates = self
                .invalid
                .iter()
                .copied()
                .filter(|&w| in_reach(tree.point(w), ChangeKind::Removed));
            candidates
                .filter(|&w| space.segment_valid(tree.point(w), tree.point(w)))
                .collect()
        };

        let mut orphan_roots: Vec<VertexId> = newly_invalid.iter().copied().filter(|&v| tree.is_attached(v)).collect();
        let mut updates: Vec<(VertexId, Real)> = Vec::new();
        let mut touched: Vec<u32> = Vec::new();
        if tighten && target.is_some() {
            // Other edges learn of the additions when they are next read (`graph.rs`): an early-stopped
            // repair reads a fraction of them. An exhaustive one reads most, and marking them in one
            // pass over the region's rows is cheaper than resolving them one read at a time.
            self.graph.log_additions(changed.iter().map(|c| Logged {
                epoch: 0,
                region: c.region,
                reach: c.reach,
                shape: c.placed.clone(),
                radius: rr,
            }));
            self.scan_tree_edges(tree, space, &changed, &region, &mut orphan_roots, &mut updates);
        } else {
            self.scan_edges(
                tree,
                space,
                &changed,
                &region,
                &mut orphan_roots,
                &mut updates,
                &mut touched,
            );
        }

        // Orphans first (so no edge update below walks a subtree about to be detached), then invalidation.
        self.propagate_descendants(tree, &orphan_roots);
        for &v in &newly_invalid {
            self.queue.remove(v.0);
            self.g[v.index()] = Real::INFINITY;
            self.flags[v.index()] = 0;
            self.invalid.push(v);
        }
        // One pass over the tree's index for all of them (the root is never among them).
        let done = tree.invalidate_many(&newly_invalid);
        debug_assert_eq!(
            done,
            newly_invalid.len(),
            "newly invalid vertices are distinct and valid"
        );
        self.stats.invalidated = newly_invalid.len();

        // With the early stop and additions only, raised vertices are queued under a lower bound of their
        // final cost instead of looking for a parent at once: costs before the change, taken here.
        let bound_keys = target.is_some() && tighten && self.config.epsilon == 0.0;
        let old_costs = if bound_keys {
            subtree_costs(tree, &updates)
        } else {
            Vec::new()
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
        if bound_keys {
            // Final costs only rise with additions, and were at least `min(old cost, k_old)` before
            // (`target.rs`): a key no higher than the vertex's final cost.
            for v in raised {
                let i = v.index();
                let lower = old_costs[i].min(k_old);
                debug_assert!(!old_costs[i].is_nan(), "every raised vertex is below a raised edge");
                self.push_key(tree, v.0, (lower.min(self.g[i]).min(tree.cost(v)), self.g[i]));
            }
        } else if target.is_some() {
            // The early stop needs every queued key to bound what its vertex can reach (`target.rs`): a
            // raised vertex looks for its best parent now instead of when popped.
            for v in raised {
                self.update_lmc(tree, v, space);
                self.push(tree, v.0);
            }
        }

        if !freed.is_empty() {
            self.invalid.retain(|w| !freed.contains(w));
            for &w in &freed {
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

        match target {
            Some(t) => self.reduce_toward(tree, space, t),
            None => self.reduce_inconsistency(tree, space),
        }
        self.low_keys = false;
        Ok(self.stats)
    }

    /// Commits the cost rises below the raised tree edges `roots`: every vertex of their subtrees whose cost
    /// rose gets `g = lmc`, and is queued to look for a better parent (`update_lmc`) when the rise exceeds
    /// `epsilon`. A rise may be committed without telling the neighbours (what they rely on,
    /// `cost(u) <= cost(v) + d(v, u)`, only gets weaker), and committing it means any later fall below the
    /// new `g` is propagated by `rewire_neighbors`, even a fall to a value still above the old one that a
    /// neighbour had already compared against. Returns the vertices queued for `update_lmc`.
    fn commit_raises(&mut self, tree: &Tree, mut stack: Vec<VertexId>) -> Vec<VertexId> {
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

    /// The valid vertices whose edges may have a sample in some change's region (the region padded by the
    /// longest edge), each once, marked in `self.marks`.
    fn region_vertices(&mut self, tree: &Tree, changed: &[Changed]) -> Vec<u32> {
        self.marks.clear();
        let pad = self.graph.max_length();
        let mut out = Vec::new();
        let mut inside = Vec::new();
        for c in changed {
            let (lo, hi) = c.region;
            let (lo, hi) = (
                tpp_geom::point(lo.x - pad, lo.y - pad),
                tpp_geom::point(hi.x + pad, hi.y + pad),
            );
            tree.within_box(lo, hi, &mut inside);
            for &v in &inside {
                if self.marks.insert(v.0) {
                    out.push(v.0);
                }
            }
        }
        out
    }

    /// The tree edges of the per-edge pass, for a batch of additions (whose other edges are resolved
    /// lazily): each region vertex's parent edge, which covers every tree edge meeting a change's region
    /// (both ends of such an edge are region vertices, the region being padded by the longest edge).
    fn scan_tree_edges(
        &mut self,
        tree: &Tree,
        space: &impl CostSpace,
        changed: &[Changed],
        region: &[u32],
        orphan_roots: &mut Vec<VertexId>,
        updates: &mut Vec<(VertexId, Real)>,
    ) {
        let rr = space.robot_radius();
        for &v in region {
            let vid = VertexId(v);
            let Some(p) = tree.parent(vid) else { continue };
            let (pv, pp) = (tree.point(vid), tree.point(p));
            if !changed.iter().any(|c| segment_meets_box(pv, pp, c.region)) {
                continue;
            }
            let blocked = changed
                .iter()
                .any(|c| segment_meets_box(pv, pp, c.reach) && c.placed.distance_to_segment(pv, pp) <= rr);
            let new = if blocked {
                Real::INFINITY
            } else {
                space.segment_cost(pv, pp)
            };
            let e = self.graph.find_edge(v, p.0);
            debug_assert!(e.is_some(), "every parent edge is in the graph");
            if let Some(e) = e {
                self.graph.set_cost(e, new);
            }
            self.stats.edges_evaluated += 1;
            if !new.is_finite() {
                orphan_roots.push(vid);
            } else if new != tree.edge_cost(vid) {
                updates.push((vid, new));
            }
        }
    }

    /// The per-edge pass of the module docs over the edges of `region` (each edge once), for a batch with a
    /// removal: every edge is updated at once.
    #[allow(clippy::too_many_arguments)]
    fn scan_edges(
        &mut self,
        tree: &Tree,
        space: &impl CostSpace,
        changed: &[Changed],
        region: &[u32],
        orphan_roots: &mut Vec<VertexId>,
        updates: &mut Vec<(VertexId, Real)>,
        touched: &mut Vec<u32>,
    ) {
        let rr = space.robot_radius();
        let tighten = changed.iter().all(|c| c.kind == ChangeKind::Added);
        for &v in region {
            let vid = VertexId(v);
            let pv = tree.point(vid);
            let parent_v = tree.parent(vid);
            for k in self.graph.entries(v) {
                let (u, e) = (VertexId(self.graph.id(k)), self.graph.entry_edge(k));
                if u.0 < v && self.marks.contains(u.0) {
                    continue;
                }
                let pu = tree.point(u);
                if !changed.iter().any(|c| segment_meets_box(pv, pu, c.region)) {
                    continue;
                }
                let near_added = changed
                    .iter()
                    .any(|c| c.kind == ChangeKind::Added && segment_meets_box(pv, pu, c.reach));
                let near_removed = changed
                    .iter()
                    .any(|c| c.kind == ChangeKind::Removed && segment_meets_box(pv, pu, c.reach));
                let blocked_by_new = || {
                    changed
                        .iter()
                        .any(|c| c.kind == ChangeKind::Added && c.placed.distance_to_segment(pv, pu) <= rr)
                };
                let child = if parent_v == Some(u) {
                    Some(vid)
                } else if tree.parent(u) == Some(vid) {
                    Some(u)
                } else {
                    None
                };
                let old = self.graph.entry_cost_at(k, || (pv, pu));
                if let Some(c) = child {
                    let new = if tighten {
                        if near_added && blocked_by_new() {
                            Real::INFINITY
                        } else {
                            space.segment_cost(pv, pu)
                        }
                    } else if near_added {
                        space.motion_cost(pv, pu)
                    } else {
                        space.segment_cost(pv, pu)
                    };
                    self.graph.set_cost(e, new);
                    self.stats.edges_evaluated += 1;
                    if !new.is_finite() {
                        orphan_roots.push(c);
                    } else if new != tree.edge_cost(c) {
                        updates.push((c, new));
                    }
                    if !tighten {
                        touched.push(v);
                        touched.push(u.0);
                    }
                    continue;
                }
                let new = if old == Real::INFINITY {
                    if !near_removed {
                        continue;
                    }
                    UNKNOWN
                } else if old == UNKNOWN {
                    if tighten && near_added && blocked_by_new() {
                        Real::INFINITY
                    } else {
                        UNKNOWN
                    }
                } else if tighten {
                    // Valid before (a cost, or stale with a bound): additions only raise its cost, so the
                    // cost before bounds the cost after.
                    if near_added && blocked_by_new() {
                        Real::INFINITY
                    } else if is_stale(old) {
                        old
                    } else {
                        stale(old)
                    }
                } else if near_added {
                    UNKNOWN
                } else {
                    // A removal may lower the cost: no bound but 0.
                    stale(0.0)
                };
                self.graph.set_cost(e, new);
                if !tighten {
                    touched.push(v);
                    touched.push(u.0);
                }
            }
        }
    }
}
