//! [`Rrtx`]: the RRT^X repair state of one [`Tree`] of `tpp-trrt`, kept in side tables.
//!
//! # What it holds
//! Per vertex, indexed by [`VertexId`]: `g` (the cost last propagated to the neighbours), a flag byte, the
//! queue handle (its position in the heap of `queue.rs`), and the parent last seen by [`Rrtx::sync`];
//! per edge, the cost cache of the neighbour graph (`graph.rs`). The tree's own cost-to-root plays RRT^X's
//! `lmc`: `tpp-trrt` keeps it exact (`cost(v) = cost(parent) + edge_cost(v)`, re-propagated on every
//! re-parenting), so `lmc` is always the
//! true cost of the current tree path and never optimistic (I7). Nothing is added to the tree's vertices:
//! growth in `tpp-trrt` pays nothing for the repair layer.
//!
//! # The neighbour graph
//! All pairs of vertices within `radius` of each other, plus every tree edge and link the state was given
//! (RRT^X's `N0`: tree edges longer than the radius, made when the tree was small, stay usable). Edges are
//! costed by the search space's `motion_cost` (`+inf` when blocked) when they join the graph (RRT^X's way,
//! [`RrtxConfig::eager_costs`]) or on first use.
//!
//! # Procedures (Otte and Frazzoli 2016, numbered as `ALGORITHMS.md` section 4c)
//! - [`Rrtx::update_lmc`]: the best parent among the neighbours;
//! - [`Rrtx::rewire_neighbors`]: offer `v` as the parent of every neighbour it improves;
//! - [`Rrtx::propagate_descendants`]: orphan whole subtrees (all generations), detach them, and queue their
//!   non-orphan neighbours;
//! - [`Rrtx::reduce_inconsistency`]: pop the queue by key `(min(g, lmc), g)`; run `update_lmc` when the
//!   vertex's cost rose (a raise is committed to `g` at once and flagged), `rewire_neighbors` when it fell
//!   below `g`, queue the children whose cost moved, commit `g = lmc`; until the queue is empty (DA-TPP's
//!   "until no further improvements"). [`Rrtx::reduce_toward`] and [`Rrtx::apply_toward`] add RRT^X's
//!   early stop at the robot (`target.rs`), with the queue ordered A*-like toward the robot meanwhile,
//!   leaving the rest of the queue for a later reduction.
//!
//! With `epsilon = 0` the result of every repair is exact: each vertex's cost is its Dijkstra distance from
//! the root over the neighbour graph (proved by the Bellman argument in the crate docs, checked by
//! [`Rrtx::validate`] and the property tests).

mod batch;
mod bounded;
mod changes;
mod events;
mod named;
mod scan;
mod steps;
mod target;
mod validate;

pub use batch::add_obstacles;
pub use bounded::RepairProgress;
pub use events::{add_obstacle, remove_obstacle, ChangeKind, ObstacleChange};
pub use target::RobotTarget;
pub use validate::RrtxDefect;

use tpp_geom::{CostSpace, Point, Real};
use tpp_trrt::{Neighbour, Tree, VertexId};

use crate::cells::CellIndex;
use crate::config::RrtxConfig;
use crate::error::DynamicError;
use crate::graph::{radius_pairs, NeighbourGraph, UNKNOWN};
use crate::queue::Queue;

/// Flag: run `update_lmc` when the vertex is popped.
const UPDATE: u8 = 1;
/// Flag: run `rewire_neighbors` when the vertex is popped.
const REWIRE: u8 = 2;
/// New vertices above which [`Rrtx::extend_graph`] finds radius pairs by bucketing rather than by one
/// radius query each.
const BULK_PAIRS: usize = 256;
/// "No parent" in [`Rrtx::synced_parent`].
const NO_PARENT: u32 = u32::MAX;

/// What one repair (or sync) did: counts for benchmarks and diagnostics.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RepairStats {
    /// Vertices near a changed obstacle whose edges were re-examined.
    pub region_vertices: usize,
    /// Vertices found inside a new obstacle and invalidated.
    pub invalidated: usize,
    /// Invalid vertices freed by a removed obstacle.
    pub revalidated: usize,
    /// Vertices orphaned by `propagate_descendants`.
    pub orphans: usize,
    /// Tree edges whose cost rose (but stayed finite).
    pub raised: usize,
    /// Tree edges whose cost fell.
    pub lowered: usize,
    /// Vertices popped from the queue.
    pub popped: usize,
    /// Re-parentings made.
    pub rewired: usize,
    /// Edge costs evaluated in the space.
    pub edges_evaluated: usize,
}

impl RepairStats {
    /// The repair's work in units (`docs/CONTRACTS.md`, "Units of work"): one per vertex examined in the
    /// changed region, invalidated, revalidated or orphaned, one per queue pop and one per edge cost
    /// evaluated.
    pub fn work_units(&self) -> u64 {
        (self.region_vertices + self.invalidated + self.revalidated + self.orphans + self.popped + self.edges_evaluated)
            as u64
    }
}

/// Epoch-stamped marks over vertices (scratch, reused without clearing).
#[derive(Clone, Debug, Default)]
struct Marks {
    stamp: Vec<u32>,
    epoch: u32,
}

impl Marks {
    fn grow_to(&mut self, n: usize) {
        if n > self.stamp.len() {
            self.stamp.resize(n, 0);
        }
    }

    /// Starts a new, empty set.
    fn clear(&mut self) {
        self.epoch = self.epoch.wrapping_add(1);
        if self.epoch == 0 {
            self.stamp.iter_mut().for_each(|s| *s = 0);
            self.epoch = 1;
        }
    }

    /// Adds `i`; true when it was not in the set.
    fn insert(&mut self, i: u32) -> bool {
        let s = &mut self.stamp[i as usize];
        let new = *s != self.epoch;
        *s = self.epoch;
        new
    }

    fn contains(&self, i: u32) -> bool {
        self.stamp[i as usize] == self.epoch
    }
}

/// The RRT^X repair state of one tree; see the module docs.
#[derive(Clone, Debug)]
pub struct Rrtx {
    config: RrtxConfig,
    graph: NeighbourGraph,
    g: Vec<Real>,
    flags: Vec<u8>,
    queue: Queue,
    synced_parent: Vec<u32>,
    /// The invalid vertices, in the order they were invalidated.
    invalid: Vec<VertexId>,
    marks: Marks,
    near: Vec<Neighbour>,
    stats: RepairStats,
    /// While an early-stopped operation runs: re-queueing a queued vertex never raises its key (`target.rs`).
    low_keys: bool,
    /// The robot the queue's order is focused on (`target.rs`), or none for RRT^X's own order.
    focus: Option<Focus>,
    /// The vertices by cell, for finding the orphans' attached neighbours (`cells.rs`); rebuilt with the
    /// rows, `None` when the coordinates are out of its keys' range.
    cells: Option<CellIndex>,
    /// A bounded repair (`bounded.rs`) left work in the queue.
    unfinished: bool,
}

/// A lower bound of the cost from any point on to the robot, `per_metre * |p - point|`, that orders the
/// queue A*-like during an early-stopped reduction (`target.rs`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Focus {
    pub(crate) point: Point,
    pub(crate) per_metre: Real,
}

impl Focus {
    /// The bound at `p`.
    #[inline]
    pub(crate) fn at(&self, p: Point) -> Real {
        self.per_metre * (p - self.point).norm()
    }
}

impl Rrtx {
    /// The repair state of `tree`: builds the neighbour graph (radius pairs plus the tree's edges) and makes
    /// the tree consistent over it (a full `reduce_inconsistency`, which only lowers costs: the tree's edges
    /// are in the graph). The tree's edge costs must be `space`'s `motion_cost` ([`Tree::validate`]).
    pub fn new(tree: &mut Tree, config: RrtxConfig, space: &impl CostSpace) -> Result<Self, DynamicError> {
        Self::with_edges(tree, config, space, &[])
    }

    /// [`Rrtx::new`] with extra neighbour edges `(a, b, cost)` (RRT^X's `N0`: links between trees, edges of
    /// the trees `T_new` was assembled from), whose costs must be `space`'s `motion_cost`. Entries naming a
    /// vertex outside the tree, or a vertex twice, are ignored.
    pub fn with_edges(
        tree: &mut Tree,
        config: RrtxConfig,
        space: &impl CostSpace,
        extra: &[(VertexId, VertexId, Real)],
    ) -> Result<Self, DynamicError> {
        config.validate()?;
        let mut state = Self {
            config,
            graph: NeighbourGraph::default(),
            g: Vec::new(),
            flags: Vec::new(),
            queue: Queue::default(),
            synced_parent: Vec::new(),
            invalid: Vec::new(),
            marks: Marks::default(),
            near: Vec::new(),
            stats: RepairStats::default(),
            low_keys: false,
            focus: None,
            cells: None,
            unfinished: false,
        };
        // One rebuild of the rows for all of it: before it, every edge is pending and `set_known_edge`
        // queues the extra and parent edges after the radius pairs, which they replace.
        state.extend_graph(tree, space);
        for &(a, b, cost) in extra {
            if a != b && tree.contains(a) && tree.contains(b) {
                state.set_known_edge(tree, a.0, b.0, cost);
            }
        }
        state.sync_parents(tree);
        state.graph.rebuild(tree.len());
        state.rebuild_cells(tree);
        // Every attached vertex, the root too, rewires once (its `g` is +inf): each edge is then checked from
        // both ends.
        for v in tree.ids() {
            if tree.is_valid(v) && tree.is_attached(v) {
                state.g[v.index()] = Real::INFINITY;
                state.push(tree, v.0);
            }
        }
        state.reduce_inconsistency(tree, space);
        Ok(state)
    }

    /// Brings the state up to date after the tree grew or was rewired by `tpp-trrt` (new vertices get their
    /// radius edges, new parent edges join the graph) and makes it consistent again. Growth only lowers
    /// costs and adds vertices, so this is one `reduce_inconsistency` seeded with what changed.
    pub fn sync(&mut self, tree: &mut Tree, space: &impl CostSpace) -> RepairStats {
        self.stats = RepairStats::default();
        let old = self.g.len();
        self.extend_graph(tree, space);
        self.sync_parents(tree);
        self.graph.rebuild(tree.len());
        if !self.cells_current(tree) {
            self.rebuild_cells(tree);
        }
        for v in tree.ids() {
            let i = v.index();
            if !tree.is_valid(v) {
                continue;
            }
            let l = tree.cost(v);
            if i >= old {
                self.flags[i] |= UPDATE;
                self.push(tree, v.0);
            } else if self.g[i] != l {
                self.push(tree, v.0);
            }
        }
        self.reduce_inconsistency(tree, space);
        self.stats
    }

    /// Covers the tree's new vertices: side tables, and radius edges to every older vertex (valid ones
    /// through the tree's index, invalid ones from the invalid list, since the index omits them), queued
    /// for the caller's rebuild of the rows.
    fn extend_graph(&mut self, tree: &Tree, space: &impl CostSpace) {
        let old = self.g.len();
        let n = tree.len();
        if n <= old {
            return;
        }
        self.g.resize(n, Real::INFINITY);
        self.g[0] = 0.0;
        self.flags.resize(n, 0);
        self.synced_parent.resize(n, NO_PARENT);
        self.queue.grow_to(n);
        self.marks.grow_to(n);
        let r = self.config.radius;
        let eager = self.config.eager_costs;
        let cost = |a: Point, b: Point| if eager { space.motion_cost(a, b) } else { UNKNOWN };
        // Many new vertices (building the state): one bucketing pass finds the same pairs as a radius query
        // per vertex, several times faster.
        let bulk = n - old > BULK_PAIRS.max(old / 4);
        if bulk {
            let valid: Vec<(u32, Point)> = tree
                .ids()
                .filter(|&v| tree.is_valid(v))
                .map(|v| (v.0, tree.point(v)))
                .collect();
            let graph = &mut self.graph;
            let start = graph.pending_len();
            radius_pairs(&valid, old as u32, r, |v, u, d| graph.add_edge(v, u, d, UNKNOWN));
            if eager {
                // Millions of independent segment costs: on rayon's pool. A pending edge is `(u, v)` with
                // `u < v`; the cost is taken from the new vertex `v`, as one at a time would.
                graph.cost_pending_from(start, |u, v| {
                    space.motion_cost(tree.point(VertexId(v)), tree.point(VertexId(u)))
                });
            }
        }
        let mut near = std::mem::take(&mut self.near);
        for i in old..n {
            let v = VertexId(i as u32);
            if !tree.is_valid(v) {
                self.invalid.push(v);
                continue;
            }
            let p = tree.point(v);
            if !bulk {
                tree.within(p, r, &mut near);
                for nb in &near {
                    if nb.id.0 < v.0 {
                        self.graph
                            .add_edge(v.0, nb.id.0, nb.distance, cost(p, tree.point(nb.id)));
                    }
                }
            }
            for k in 0..self.invalid.len() {
                let w = self.invalid[k];
                let d = (tree.point(w) - p).norm();
                if w.0 < v.0 && d <= r {
                    self.graph.add_edge(v.0, w.0, d, cost(p, tree.point(w)));
                }
            }
        }
        self.near = near;
    }

    /// True when the cell index describes the tree's vertices and the graph's edges as they are.
    fn cells_current(&self, tree: &Tree) -> bool {
        self.cells
            .as_ref()
            .is_some_and(|c| c.covers(tree.len(), self.graph.edge_count()))
    }

    /// Buckets the tree's vertices and lists the graph's far edges (`cells.rs`).
    fn rebuild_cells(&mut self, tree: &Tree) {
        let points: Vec<Point> = tree.ids().map(|v| tree.point(v)).collect();
        let edges = self.graph.edges().iter().map(|e| (e.a, e.b));
        self.cells = CellIndex::build(&points, self.config.radius, edges);
    }

    /// Puts every parent edge that changed since the last look into the graph, with the tree's cost (the
    /// caller rebuilds the graph's rows afterwards).
    fn sync_parents(&mut self, tree: &Tree) {
        for v in tree.ids() {
            let p = tree.parent(v).map_or(NO_PARENT, |p| p.0);
            if p != self.synced_parent[v.index()] {
                if p != NO_PARENT {
                    self.set_known_edge(tree, v.0, p, tree.edge_cost(v));
                }
                self.synced_parent[v.index()] = p;
            }
        }
    }

    /// Records `cost` as the known cost of edge `a`-`b`, queueing the edge for the next rebuild of the rows
    /// when it is missing.
    fn set_known_edge(&mut self, tree: &Tree, a: u32, b: u32, cost: Real) {
        match self.graph.find_edge(a, b) {
            Some(e) => self.graph.set_cost(e, cost),
            None => {
                let length = (tree.point(VertexId(a)) - tree.point(VertexId(b))).norm();
                self.graph.add_edge(a, b, length, cost);
            }
        }
    }

    /// The configuration.
    pub fn config(&self) -> &RrtxConfig {
        &self.config
    }

    /// The neighbour radius, metres.
    pub fn radius(&self) -> Real {
        self.config.radius
    }

    /// Vertices covered by the side tables.
    pub fn len(&self) -> usize {
        self.g.len()
    }

    /// True when the state covers no vertex (never after construction: the root is covered).
    pub fn is_empty(&self) -> bool {
        self.g.is_empty()
    }

    /// Undirected edges of the neighbour graph.
    pub fn edge_count(&self) -> usize {
        self.graph.edge_count()
    }

    /// Every edge of the neighbour graph as `(a, b)` with `a < b`, in the order they were added.
    pub fn edges(&self) -> impl Iterator<Item = (VertexId, VertexId)> + '_ {
        self.graph.edges().iter().map(|e| (VertexId(e.a), VertexId(e.b)))
    }

    /// The neighbours of `v` in the graph. Panics when `v` is not covered.
    pub fn neighbours(&self, v: VertexId) -> impl Iterator<Item = VertexId> + '_ {
        self.graph.neighbour_ids(v.0).iter().map(|&u| VertexId(u))
    }

    /// RRT^X's `g` of `v`: the cost last propagated to its neighbours (equal to the tree's cost after every
    /// repair when `epsilon = 0`). Panics when `v` is not covered.
    pub fn g(&self, v: VertexId) -> Real {
        self.g[v.index()]
    }

    /// Vertices currently invalid (inside an obstacle), in the order they were invalidated.
    pub fn invalid_vertices(&self) -> &[VertexId] {
        &self.invalid
    }

    /// What the last repair or sync did.
    pub fn stats(&self) -> RepairStats {
        self.stats
    }

    /// Bytes held by the side tables and the graph.
    pub fn memory_bytes(&self) -> usize {
        self.graph.memory_bytes()
            + self.g.capacity() * 8
            + self.flags.capacity()
            + self.queue.memory_bytes()
            + self.synced_parent.capacity() * 4
            + self.invalid.capacity() * 4
            + self.marks.stamp.capacity() * 4
            + self.cells.as_ref().map_or(0, CellIndex::memory_bytes)
    }

    /// Fails unless the state covers exactly the tree's vertices.
    fn check_sync(&self, tree: &Tree) -> Result<(), DynamicError> {
        if tree.len() == self.g.len() {
            Ok(())
        } else {
            Err(DynamicError::OutOfSync {
                tree: tree.len(),
                state: self.g.len(),
            })
        }
    }

    /// Queues `v` under its current key `(min(g, lmc), g)` (RRT^X's `verrifyQueue`).
    fn push(&mut self, tree: &Tree, v: u32) {
        let g = self.g[v as usize];
        let lmc = tree.cost(VertexId(v));
        self.push_key(tree, v, (g.min(lmc), g));
    }

    /// Queues `v` under `key`, or under its current key if that is lower and an early-stopped operation runs.
    fn push_key(&mut self, tree: &Tree, v: u32, key: (Real, Real)) {
        let key = match self.queue.key_of(v) {
            Some(old) if self.low_keys && old.0 < key.0 => old,
            _ => key,
        };
        let priority = match self.focus {
            Some(f) => key.0 + f.at(tree.point(VertexId(v))),
            None => key.0,
        };
        self.queue.push(v, key, priority);
    }

    /// Orders the queue by `focus` from now on (none: by the key alone), re-ordering what is queued when it
    /// changes.
    fn set_focus(&mut self, tree: &Tree, focus: Option<Focus>) {
        if self.focus == focus {
            return;
        }
        self.focus = focus;
        match focus {
            Some(f) => self
                .queue
                .reprioritize(|id, key| key.0 + f.at(tree.point(VertexId(id)))),
            None => self.queue.reprioritize(|_, key| key.0),
        }
    }
}

#[cfg(test)]
mod tests;
