//! [`Tree`]: an arena of vertices (point, parent, children, cost-to-root, edge cost) with a spatial index.
//!
//! The tree is the data structure every planner of this crate grows, and the one `tpp-dynamic` repairs with
//! RRT^X. It knows nothing of sampling or temperatures: it stores vertices, keeps costs additive
//! (`cost(v) = cost(parent) + edge_cost(v)`, re-propagated to all descendants on every change), and answers
//! nearest, k-nearest and radius queries exactly.
//!
//! # Layout
//! A vertex is 44 bytes of arena: its point, cost-to-root, the cost of its parent edge, the parent id and its
//! children as an intrusive first-child / next-sibling list, stored as a structure of arrays. Validity is a
//! separate bit set. Ids are dense (`VertexId(0)` is the root) and
//! never reused: a vertex found inside a new obstacle is *invalidated*, not removed, so side tables indexed by
//! [`VertexId`] (RRT^X's `g`/`lmc` values, neighbour sets) stay aligned. The spatial index holds the valid
//! vertices only (see [`index`](self) docs in the source: `f32` candidates, exact `f64` answers).
//!
//! # States of a vertex
//! - *attached*: a finite cost, reached from the root through valid edges;
//! - *detached*: no parent (or an ancestor without one) and an infinite cost: an RRT^X orphan, still a
//!   candidate parent-to-be once re-attached;
//! - *invalid*: inside an obstacle; no parent, no children, not in the index, never a parent again until
//!   [`Tree::revalidate`].
//!
//! [`Tree::validate`] checks every structural and cost invariant (after parry's `assert_well_formed`).

mod index;
mod order;
mod queries;
pub(crate) mod validate;
mod validity;

pub use validate::TreeDefect;

use index::PointIndex;
use tpp_geom::{Point, Real};

/// Sentinel for "no vertex" in the intrusive lists.
const NONE: u32 = u32::MAX;

/// A vertex of one [`Tree`]: its index in the arena. Ids are dense, start at the root (`VertexId(0)`) and are
/// never reused.
#[derive(Copy, Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct VertexId(pub u32);

impl VertexId {
    /// The root of every tree.
    pub const ROOT: VertexId = VertexId(0);

    /// The id as an index into per-vertex side tables.
    #[inline]
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

impl std::fmt::Display for VertexId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.0)
    }
}

/// A vertex returned by a proximity query, with its exact distance to the query point.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Neighbour {
    /// The vertex.
    pub id: VertexId,
    /// Euclidean distance from the query point, metres.
    pub distance: Real,
}

/// A misuse of the tree's mutators; the tree is unchanged when one is returned.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum TreeError {
    /// The id is not a vertex of this tree.
    #[error("vertex {0} does not exist in this tree")]
    UnknownVertex(VertexId),
    /// The root has no parent edge and cannot be detached or invalidated.
    #[error("vertex 0 is the root: it has no parent edge and cannot be detached, re-parented or invalidated")]
    Root,
    /// An invalid vertex cannot be a parent or get an edge.
    #[error("vertex {0} is invalid (inside an obstacle) and cannot take part in an edge")]
    Invalid(VertexId),
    /// The vertex has no parent edge to change.
    #[error("vertex {0} has no parent edge")]
    NoParent(VertexId),
    /// The new parent lies in the vertex's own subtree.
    #[error("making {parent} the parent of {vertex} would close a cycle: {parent} descends from {vertex}")]
    Cycle {
        /// The vertex being re-parented.
        vertex: VertexId,
        /// The proposed parent.
        parent: VertexId,
    },
    /// Edge costs are positive (or infinite for a blocked edge).
    #[error("edge cost {0} is not allowed: it must be > 0 (or +inf) and not NaN")]
    BadEdgeCost(String),
}

/// The links of one vertex: parent, first child, next sibling (`NONE` where absent).
#[derive(Clone, Copy, Debug)]
struct Links {
    parent: u32,
    first_child: u32,
    next_sibling: u32,
}

/// A rooted tree of robot positions; see the module docs.
///
/// The arena is a structure of arrays (44 bytes per vertex, no padding): points, costs-to-root, parent-edge
/// costs and the intrusive links, each indexed by [`VertexId`].
#[derive(Clone, Debug)]
pub struct Tree {
    points: Vec<Point>,
    costs: Vec<Real>,
    edge_costs: Vec<Real>,
    links: Vec<Links>,
    /// Bit `v` set: vertex `v` is invalid.
    invalid: Vec<u64>,
    invalid_count: usize,
    index: PointIndex,
    /// Incremented whenever the cost of an existing vertex changes.
    cost_epoch: u64,
    /// Scratch stack for propagation, kept to avoid allocating on every rewire.
    stack: Vec<u32>,
}

impl Tree {
    /// Bytes of arena per vertex: point, cost, edge cost and three links.
    pub const VERTEX_BYTES: usize =
        std::mem::size_of::<Point>() + 2 * std::mem::size_of::<Real>() + std::mem::size_of::<Links>();

    /// A tree holding only its root at `root`, with cost 0.
    pub fn new(root: Point) -> Self {
        let mut tree = Self {
            points: Vec::new(),
            costs: Vec::new(),
            edge_costs: Vec::new(),
            links: Vec::new(),
            invalid: Vec::new(),
            invalid_count: 0,
            index: PointIndex::new(root),
            cost_epoch: 0,
            stack: Vec::new(),
        };
        tree.push(
            root,
            0.0,
            0.0,
            Links {
                parent: NONE,
                first_child: NONE,
                next_sibling: NONE,
            },
        );
        tree
    }

    /// A tree holding its root at `root` and the detached vertices `points` (ids `1..=points.len()` in that
    /// order, infinite costs), as [`Tree::new`] and [`Tree::insert_detached`] per point would give, with the
    /// spatial index built in one pass: for assembling a large tree from others' vertices at once.
    pub fn with_detached(root: Point, points: &[Point]) -> Self {
        let mut tree = Self::new(root);
        let n = points.len() + 1;
        tree.points.reserve_exact(points.len());
        tree.costs.reserve_exact(points.len());
        tree.edge_costs.reserve_exact(points.len());
        tree.links.reserve_exact(points.len());
        tree.points.extend_from_slice(points);
        tree.costs.resize(n, Real::INFINITY);
        tree.edge_costs.resize(n, Real::INFINITY);
        tree.links.resize(
            n,
            Links {
                parent: NONE,
                first_child: NONE,
                next_sibling: NONE,
            },
        );
        tree.invalid.resize(n.div_ceil(64), 0);
        tree.index = PointIndex::bulk(root, tree.points.iter().enumerate().map(|(i, &p)| (i as u32, p)));
        tree
    }

    /// The root, `VertexId(0)`.
    pub fn root(&self) -> VertexId {
        VertexId::ROOT
    }

    /// Number of vertices ever added (valid or not); ids run over `0..len()`.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Always false: a tree has its root.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Number of valid vertices (those in the spatial index).
    pub fn valid_count(&self) -> usize {
        self.points.len() - self.invalid_count
    }

    /// Every vertex id, in id order.
    pub fn ids(&self) -> impl Iterator<Item = VertexId> + '_ {
        (0..self.points.len() as u32).map(VertexId)
    }

    /// True when `v` is a vertex of this tree.
    pub fn contains(&self, v: VertexId) -> bool {
        v.index() < self.points.len()
    }

    /// The point of `v`. Panics when `v` is not a vertex of this tree, as slice indexing does.
    #[inline]
    pub fn point(&self, v: VertexId) -> Point {
        self.points[v.index()]
    }

    /// Cost-to-root of `v` (`+inf` when detached or invalid). Panics on a foreign id.
    #[inline]
    pub fn cost(&self, v: VertexId) -> Real {
        self.costs[v.index()]
    }

    /// Cost of the edge from `v`'s parent to `v` (0 for the root, `+inf` when `v` has no parent). Panics on a
    /// foreign id.
    #[inline]
    pub fn edge_cost(&self, v: VertexId) -> Real {
        self.edge_costs[v.index()]
    }

    /// The parent of `v`, if any. Panics on a foreign id.
    #[inline]
    pub fn parent(&self, v: VertexId) -> Option<VertexId> {
        let p = self.links[v.index()].parent;
        (p != NONE).then_some(VertexId(p))
    }

    /// The children of `v`, most recently attached first. Panics on a foreign id.
    pub fn children(&self, v: VertexId) -> Children<'_> {
        Children {
            tree: self,
            next: self.links[v.index()].first_child,
        }
    }

    /// True unless `v` was invalidated. Panics on a foreign id.
    #[inline]
    pub fn is_valid(&self, v: VertexId) -> bool {
        self.invalid[v.index() / 64] & (1 << (v.index() % 64)) == 0
    }

    /// True when `v` has a finite cost-to-root. Panics on a foreign id.
    #[inline]
    pub fn is_attached(&self, v: VertexId) -> bool {
        self.costs[v.index()].is_finite()
    }

    /// A counter that grows whenever the cost of an existing vertex changes (rewiring, repair). Insertions of
    /// new vertices do not change it. Callers cache derived values (pair costs) against it.
    pub fn cost_epoch(&self) -> u64 {
        self.cost_epoch
    }

    fn push(&mut self, point: Point, cost: Real, edge_cost: Real, links: Links) -> VertexId {
        // Grow by an eighth rather than doubling, so unused capacity stays under 12.5% of the arena.
        let n = self.points.len();
        if n == self.points.capacity() {
            let more = (n / 8).max(64);
            self.points.reserve_exact(more);
            self.costs.reserve_exact(more);
            self.edge_costs.reserve_exact(more);
            self.links.reserve_exact(more);
        }
        let id = n as u32;
        self.points.push(point);
        self.costs.push(cost);
        self.edge_costs.push(edge_cost);
        self.links.push(links);
        if n / 64 >= self.invalid.len() {
            self.invalid.push(0);
        }
        self.index.insert(id, point);
        VertexId(id)
    }

    fn check(&self, v: VertexId) -> Result<(), TreeError> {
        if self.contains(v) {
            Ok(())
        } else {
            Err(TreeError::UnknownVertex(v))
        }
    }

    fn check_edge_cost(edge_cost: Real) -> Result<(), TreeError> {
        if edge_cost > 0.0 {
            Ok(())
        } else {
            Err(TreeError::BadEdgeCost(format!("{edge_cost}")))
        }
    }

    /// Adds a vertex at `point` as a child of `parent` over an edge of cost `edge_cost` (> 0, or `+inf` for a
    /// blocked edge); its cost is `cost(parent) + edge_cost`.
    pub fn insert(&mut self, point: Point, parent: VertexId, edge_cost: Real) -> Result<VertexId, TreeError> {
        self.check(parent)?;
        if !self.is_valid(parent) {
            return Err(TreeError::Invalid(parent));
        }
        Self::check_edge_cost(edge_cost)?;
        Ok(self.insert_child(point, parent, edge_cost))
    }

    /// [`Tree::insert`] for callers that have checked its preconditions (growth).
    pub(crate) fn insert_child(&mut self, point: Point, parent: VertexId, edge_cost: Real) -> VertexId {
        let p = parent.index();
        let links = Links {
            parent: parent.0,
            first_child: NONE,
            next_sibling: self.links[p].first_child,
        };
        let id = self.push(point, self.costs[p] + edge_cost, edge_cost, links);
        self.links[p].first_child = id.0;
        id
    }

    /// Adds a vertex at `point` with no parent and an infinite cost (for trees assembled by repair).
    pub fn insert_detached(&mut self, point: Point) -> VertexId {
        let links = Links {
            parent: NONE,
            first_child: NONE,
            next_sibling: NONE,
        };
        self.push(point, Real::INFINITY, Real::INFINITY, links)
    }

    fn unlink_from_parent(&mut self, v: u32) {
        let Links {
            parent: p,
            next_sibling: next,
            ..
        } = self.links[v as usize];
        if p == NONE {
            return;
        }
        if self.links[p as usize].first_child == v {
            self.links[p as usize].first_child = next;
        } else {
            let mut c = self.links[p as usize].first_child;
            while c != NONE {
                let n = self.links[c as usize].next_sibling;
                if n == v {
                    self.links[c as usize].next_sibling = next;
                    break;
                }
                c = n;
            }
        }
        self.links[v as usize].parent = NONE;
        self.links[v as usize].next_sibling = NONE;
    }

    fn link_to_parent(&mut self, v: u32, p: u32, edge_cost: Real) {
        let first = self.links[p as usize].first_child;
        let l = &mut self.links[v as usize];
        l.parent = p;
        l.next_sibling = first;
        self.links[p as usize].first_child = v;
        self.edge_costs[v as usize] = edge_cost;
        self.costs[v as usize] = self.costs[p as usize] + edge_cost;
    }

    /// Makes `parent` the parent of `v` over an edge of cost `edge_cost` and re-propagates the costs of `v`'s
    /// subtree. Refused (tree unchanged) when `v` is the root, either is invalid, or `parent` descends from
    /// `v` (checked by walking up from `parent`).
    pub fn reparent(&mut self, v: VertexId, parent: VertexId, edge_cost: Real) -> Result<(), TreeError> {
        self.check(v)?;
        self.check(parent)?;
        if v == VertexId::ROOT {
            return Err(TreeError::Root);
        }
        for x in [v, parent] {
            if !self.is_valid(x) {
                return Err(TreeError::Invalid(x));
            }
        }
        Self::check_edge_cost(edge_cost)?;
        let mut a = parent.0;
        while a != NONE {
            if a == v.0 {
                return Err(TreeError::Cycle { vertex: v, parent });
            }
            a = self.links[a as usize].parent;
        }
        self.reparent_unchecked(v, parent, edge_cost);
        Ok(())
    }

    /// [`Tree::reparent`] for a strict improvement, `cost(parent) + edge_cost < cost(v)`, as RRT^X repair in
    /// `tpp-dynamic` makes them: then `parent` cannot descend from `v` (every descendant costs at least as
    /// much as `v`, edge costs being positive, and floating-point addition of a positive number never
    /// decreases), so no walk up the tree is needed. Anything else goes through [`Tree::reparent`].
    pub fn reparent_improving(&mut self, v: VertexId, parent: VertexId, edge_cost: Real) -> Result<(), TreeError> {
        let improving = self.contains(v)
            && self.contains(parent)
            && v != VertexId::ROOT
            && self.is_valid(v)
            && self.is_valid(parent)
            && edge_cost > 0.0
            && self.costs[parent.index()] + edge_cost < self.costs[v.index()];
        if !improving {
            return self.reparent(v, parent, edge_cost);
        }
        self.reparent_unchecked(v, parent, edge_cost);
        Ok(())
    }

    /// [`Tree::reparent`] for growth, where `parent` is known not to descend from `v` (RRT* rewiring to a new
    /// vertex whose cost is below `v`'s).
    pub(crate) fn reparent_unchecked(&mut self, v: VertexId, parent: VertexId, edge_cost: Real) {
        debug_assert!(v != VertexId::ROOT && self.is_valid(parent));
        self.unlink_from_parent(v.0);
        self.link_to_parent(v.0, parent.0, edge_cost);
        self.propagate_from(v);
    }

    /// Changes the cost of `v`'s parent edge (for example to `+inf` when an obstacle blocks it) and
    /// re-propagates the costs of its subtree.
    pub fn set_edge_cost(&mut self, v: VertexId, edge_cost: Real) -> Result<(), TreeError> {
        self.check(v)?;
        let p = self.links[v.index()].parent;
        if p == NONE {
            return Err(TreeError::NoParent(v));
        }
        Self::check_edge_cost(edge_cost)?;
        self.edge_costs[v.index()] = edge_cost;
        self.costs[v.index()] = self.costs[p as usize] + edge_cost;
        self.propagate_from(v);
        Ok(())
    }

    /// Removes `v`'s parent edge: `v` and its whole subtree get an infinite cost (they stay linked below `v`).
    /// Detaching a vertex without a parent does nothing.
    pub fn detach(&mut self, v: VertexId) -> Result<(), TreeError> {
        self.check(v)?;
        if v == VertexId::ROOT {
            return Err(TreeError::Root);
        }
        if self.links[v.index()].parent == NONE {
            return Ok(());
        }
        self.unlink_from_parent(v.0);
        self.edge_costs[v.index()] = Real::INFINITY;
        self.costs[v.index()] = Real::INFINITY;
        self.propagate_from(v);
        Ok(())
    }

    /// Detaches `v` and every vertex below it, each left alone (no parent, no children, infinite cost), and
    /// appends them to `out`, `v` first, breadth-first: RRT^X's orphaning of a subtree in one pass, instead
    /// of [`Tree::detach`] vertex by vertex from the leaves up. Returns how many were appended. Fails on the
    /// root or a foreign id (nothing changes then).
    pub fn dissolve(&mut self, v: VertexId, out: &mut Vec<VertexId>) -> Result<usize, TreeError> {
        self.check(v)?;
        if v == VertexId::ROOT {
            return Err(TreeError::Root);
        }
        self.unlink_from_parent(v.0);
        self.cost_epoch += 1;
        let start = out.len();
        out.push(v);
        let mut k = start;
        while k < out.len() {
            let x = out[k].index();
            k += 1;
            let mut c = std::mem::replace(&mut self.links[x].first_child, NONE);
            while c != NONE {
                let ci = c as usize;
                let next = self.links[ci].next_sibling;
                self.links[ci].parent = NONE;
                self.links[ci].next_sibling = NONE;
                out.push(VertexId(c));
                c = next;
            }
            self.costs[x] = Real::INFINITY;
            self.edge_costs[x] = Real::INFINITY;
        }
        Ok(out.len() - start)
    }

    /// Recomputes `cost = cost(parent) + edge_cost` over the subtree below `v` (not `v` itself), top-down.
    pub fn propagate_from(&mut self, v: VertexId) {
        self.cost_epoch += 1;
        if self.links[v.index()].first_child == NONE {
            return;
        }
        let mut stack = std::mem::take(&mut self.stack);
        stack.clear();
        stack.push(v.0);
        while let Some(p) = stack.pop() {
            let parent_cost = self.costs[p as usize];
            let mut c = self.links[p as usize].first_child;
            while c != NONE {
                let ci = c as usize;
                self.costs[ci] = parent_cost + self.edge_costs[ci];
                if self.links[ci].first_child != NONE {
                    stack.push(c);
                }
                c = self.links[ci].next_sibling;
            }
        }
        self.stack = stack;
    }

    /// The vertices from `v` up to the head of its chain (the root when `v` is attached), `v` first.
    pub fn path_to_root(&self, v: VertexId) -> Vec<VertexId> {
        let mut out = Vec::new();
        let mut a = v.0;
        while a != NONE && out.len() <= self.points.len() {
            out.push(VertexId(a));
            a = self.links[a as usize].parent;
        }
        out
    }

    /// Appends the points from `v` up to the head of its chain to `out`, `v`'s point first.
    pub fn extend_with_path_points(&self, v: VertexId, out: &mut Vec<Point>) {
        let mut a = v.0;
        let mut steps = 0;
        while a != NONE && steps <= self.points.len() {
            out.push(self.points[a as usize]);
            a = self.links[a as usize].parent;
            steps += 1;
        }
    }

    /// Bytes held by the tree, estimated: the arena's capacity, the validity bits, the R-tree nodes (a lower
    /// bound, see `docs/PERFORMANCE.md` for the figure of an allocation counter) and scratch space.
    pub fn memory_bytes(&self) -> usize {
        self.points.capacity() * std::mem::size_of::<Point>()
            + (self.costs.capacity() + self.edge_costs.capacity()) * std::mem::size_of::<Real>()
            + self.links.capacity() * std::mem::size_of::<Links>()
            + self.invalid.capacity() * 8
            + self.index.memory_bytes()
            + self.stack.capacity() * 4
    }
}

/// Iterator over the children of a vertex; see [`Tree::children`].
#[derive(Clone, Debug)]
pub struct Children<'a> {
    tree: &'a Tree,
    next: u32,
}

impl Iterator for Children<'_> {
    type Item = VertexId;
    fn next(&mut self) -> Option<VertexId> {
        if self.next == NONE {
            return None;
        }
        let c = self.next;
        self.next = self.tree.links[c as usize].next_sibling;
        Some(VertexId(c))
    }
}

#[cfg(test)]
mod tests;
