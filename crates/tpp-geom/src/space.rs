//! [`Space`]: the obstacles of a map in one R-tree, with exact clearance, validity and eq. (1) cost.
//!
//! A `Space` is the robot's view of a world: the bounds (walls), the robot radius, the cost weights and the
//! obstacles it knows about. Obstacles can be added and removed at run time (sensed obstacles) without
//! rebuilding anything: the R-tree takes single insertions and removals, and the optional
//! [`ClearanceField`] is patched locally.
//!
//! Every query here is exact. [`Space::fast`] gives a [`CostSpace`] view that samples clearance from the
//! field instead (search only); validity stays exact in both views.

use std::sync::Arc;

use rstar::{PointDistance, RTree, RTreeObject, AABB};

use crate::cost::{path_cost_with, segment_cost_with, state_cost_from_clearance};
use crate::field::ClearanceField;
use crate::ids::ObstacleId;
use crate::math::{point, polyline_length, Point, Real};
use crate::shape::{PlacedShape, Shape};
use crate::world::{Bounds, CostParams, World};

/// The queries planners make of a cost space. `tpp-trrt` and `tpp-dynamic` see geometry only through this.
/// A cost space is read-only while it is queried, and shared between threads (`tpp-dynamic` costs the edges
/// of a new neighbour graph on rayon's pool), hence `Sync`.
pub trait CostSpace: Sync {
    /// The walls.
    fn bounds(&self) -> Bounds;
    /// The disc robot's radius.
    fn robot_radius(&self) -> Real;
    /// Eq. (1) weights.
    fn cost_params(&self) -> CostParams;
    /// Clearance `delta(q)`: distance to the nearest obstacle or wall minus the robot radius.
    fn clearance(&self, q: Point) -> Real;
    /// The state cost `c(q) = 1/delta(q)^2`, `+inf` where `q` is not free.
    fn state_cost(&self, q: Point) -> Real {
        state_cost_from_clearance(self.clearance(q))
    }
    /// True when every point of the segment is free (exact, continuous).
    fn segment_valid(&self, a: Point, b: Point) -> bool;
    /// Eq. (1) cost of the segment under this space's clearance (see [`crate::cost`]); no validity check.
    fn segment_cost(&self, a: Point, b: Point) -> Real {
        let params = self.cost_params();
        segment_cost_with(a, b, &params, |q| self.clearance(q))
    }
    /// The cost of moving along the segment: its eq. (1) cost when valid, `+inf` otherwise.
    fn motion_cost(&self, a: Point, b: Point) -> Real {
        if self.segment_valid(a, b) {
            self.segment_cost(a, b)
        } else {
            Real::INFINITY
        }
    }
}

/// Which obstacles of a world a [`Space`] holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ObstacleSet {
    /// Only those on the robot's map (`known = true`): what planners see.
    Known,
    /// Every obstacle, known or not: the true world, as the simulator sees it.
    All,
}

/// An obstacle in the R-tree: its id, its box and its placed shape, shared with [`Space`]'s list.
///
/// The entry is small (48 bytes) on purpose: rstar's bulk load keeps several partly used copies of the
/// entry list alive while it partitions, so a map converted into a million rectangles would otherwise
/// need gigabytes there (issue 14); the box is kept inline so that the tree's envelope tests do not
/// follow the pointer.
#[derive(Clone, Debug)]
struct Entry {
    id: ObstacleId,
    envelope: AABB<[Real; 2]>,
    shape: Arc<PlacedShape>,
}

impl Entry {
    fn new(id: ObstacleId, shape: Arc<PlacedShape>) -> Self {
        let b = shape.aabb();
        Self {
            id,
            envelope: AABB::from_corners([b.mins.x, b.mins.y], [b.maxs.x, b.maxs.y]),
            shape,
        }
    }
}

impl PartialEq for Entry {
    fn eq(&self, other: &Self) -> bool {
        self.id == other.id
    }
}

impl RTreeObject for Entry {
    type Envelope = AABB<[Real; 2]>;
    fn envelope(&self) -> Self::Envelope {
        self.envelope
    }
}

impl PointDistance for Entry {
    fn distance_2(&self, p: &[Real; 2]) -> Real {
        let d = self.shape.distance_to_point(point(p[0], p[1]));
        d * d
    }
}

/// The result of scoring a polyline by the rules of `CONTRACTS.md` section 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathScore {
    /// Every point of every segment free.
    pub valid: bool,
    /// Eq. (1) cost (`+inf` when a cost sample is not free).
    pub cost: Real,
    /// Polyline length.
    pub length: Real,
    /// The smallest clearance along the path (exact, continuous; negative where it overlaps an obstacle).
    pub min_clearance: Real,
}

/// The obstacles of a map with exact geometric queries; see the module docs.
#[derive(Clone, Debug)]
pub struct Space {
    bounds: Bounds,
    radius: Real,
    params: CostParams,
    shapes: Vec<Option<Arc<PlacedShape>>>,
    /// Shared between clones until one of them changes its obstacles (copy on write): the simulator's
    /// maps start as one map of a large world, not one copy each.
    index: Arc<RTree<Entry>>,
    field: Option<ClearanceField>,
}

impl Space {
    /// An empty space: walls only.
    pub fn new(bounds: Bounds, robot_radius: Real, params: CostParams) -> Self {
        Self {
            bounds,
            radius: robot_radius,
            params,
            shapes: Vec::new(),
            index: Arc::new(RTree::new()),
            field: None,
        }
    }

    /// The space of `world` with the obstacles `which` selects, loaded in one bulk R-tree build.
    /// Obstacle ids follow the order of `world.obstacles` among the selected ones.
    pub fn from_world(world: &World, which: ObstacleSet) -> Self {
        let shapes: Vec<Option<Arc<PlacedShape>>> = world
            .obstacles
            .iter()
            .filter(|o| which == ObstacleSet::All || o.known)
            .map(|o| Some(Arc::new(PlacedShape::new(&o.shape))))
            .collect();
        let entries = shapes
            .iter()
            .enumerate()
            .filter_map(|(i, s)| s.as_ref().map(|s| Entry::new(ObstacleId::from_index(i), Arc::clone(s))))
            .collect();
        Self {
            bounds: world.bounds,
            radius: world.robot.radius,
            params: world.cost,
            shapes,
            index: Arc::new(RTree::bulk_load(entries)),
            field: None,
        }
    }

    /// The walls.
    pub fn bounds(&self) -> Bounds {
        self.bounds
    }

    /// The robot radius.
    pub fn robot_radius(&self) -> Real {
        self.radius
    }

    /// The eq. (1) weights.
    pub fn cost_params(&self) -> CostParams {
        self.params
    }

    /// Number of obstacles present now.
    pub fn obstacle_count(&self) -> usize {
        self.index.size()
    }

    /// The obstacle `id`, if present.
    pub fn obstacle(&self, id: ObstacleId) -> Option<&PlacedShape> {
        self.shapes.get(id.index()).and_then(|s| s.as_deref())
    }

    /// Every obstacle present, in id order.
    pub fn obstacles(&self) -> impl Iterator<Item = (ObstacleId, &PlacedShape)> + '_ {
        self.shapes
            .iter()
            .enumerate()
            .filter_map(|(i, s)| s.as_deref().map(|s| (ObstacleId::from_index(i), s)))
    }

    /// Adds an obstacle; the R-tree and the field (if built) are updated locally.
    pub fn add_obstacle(&mut self, shape: &Shape) -> ObstacleId {
        let id = ObstacleId::from_index(self.shapes.len());
        let placed = Arc::new(PlacedShape::new(shape));
        self.shapes.push(Some(Arc::clone(&placed)));
        Arc::make_mut(&mut self.index).insert(Entry::new(id, Arc::clone(&placed)));
        if let Some(mut field) = self.field.take() {
            field.insert_obstacle(&placed, self.radius);
            self.field = Some(field);
        }
        id
    }

    /// Removes obstacle `id`; returns false when it was not present. The field (if built) is recomputed
    /// where that obstacle was the nearest.
    pub fn remove_obstacle(&mut self, id: ObstacleId) -> bool {
        let Some(placed) = self.shapes.get_mut(id.index()).and_then(Option::take) else {
            return false;
        };
        Arc::make_mut(&mut self.index).remove(&Entry::new(id, Arc::clone(&placed)));
        if let Some(mut field) = self.field.take() {
            field.remove_obstacle(&placed, self.radius, |q| self.clearance(q));
            self.field = Some(field);
        }
        true
    }

    /// A box outside which adding `shape` to this space (or removing it, when called on the space without it)
    /// changes neither the exact clearance nor the field's clearance: the region where `shape` is (or was) the
    /// nearest obstacle, found by flooding a grid outward from the shape while it is nearer than everything
    /// else, then padded. `tpp-dynamic` uses it to find the tree edges whose eq. (1) cost changes, since a new
    /// obstacle raises the cost of every edge whose samples it comes closest to, not only the edges it blocks.
    ///
    /// The region is star-shaped around the obstacle (moving a point of it toward its nearest point on the shape
    /// keeps it in the region), so the flood over 8-neighbours with a slack of two cells reaches all of it.
    pub fn influence_region(&self, shape: &Shape) -> (Point, Point) {
        self.influence_region_of(std::slice::from_ref(shape))
    }

    /// The influence region of adding every shape of `shapes` at once (or removing them): one flood from
    /// all of them, keeping a grid node while *some* shape is nearer than everything else there, so the box
    /// holds each shape's own [`Space::influence_region`] (each is star-shaped around its shape and reached
    /// from its seeds). With one shape it is that shape's region exactly.
    pub fn influence_region_of(&self, shapes: &[Shape]) -> (Point, Point) {
        let placed: Vec<PlacedShape> = shapes.iter().map(PlacedShape::new).collect();
        let b = self.bounds;
        let h = (b.max_extent() / 256.0).clamp(0.05, 1.0);
        let field_h = self.field.as_ref().map_or(0.0, ClearanceField::spacing);
        let nx = (b.width() / h).ceil() as i64 + 1;
        let ny = (b.height() / h).ceil() as i64 + 1;
        let cell = |p: Point| {
            (
                ((p.x - b.min.x) / h).floor() as i64,
                ((p.y - b.min.y) / h).floor() as i64,
            )
        };
        let node = |i: i64, j: i64| point(b.min.x + i as Real * h, b.min.y + j as Real * h);
        let mut seen = vec![0u64; ((nx * ny) as usize).div_ceil(64)];
        let mut mark = |i: i64, j: i64| {
            let k = (j * nx + i) as usize;
            let fresh = seen[k / 64] & (1 << (k % 64)) == 0;
            seen[k / 64] |= 1 << (k % 64);
            fresh
        };
        let mut stack = Vec::new();
        let (mut rlo, mut rhi) = (
            point(Real::INFINITY, Real::INFINITY),
            point(Real::NEG_INFINITY, Real::NEG_INFINITY),
        );
        for shape in shapes {
            let (lo, hi) = shape.bounding_box();
            rlo = point(rlo.x.min(lo.x), rlo.y.min(lo.y));
            rhi = point(rhi.x.max(hi.x), rhi.y.max(hi.y));
            let ((ci0, cj0), (ci1, cj1)) = (cell(lo), cell(hi));
            for j in (cj0 - 1).max(0)..=(cj1 + 2).min(ny - 1) {
                for i in (ci0 - 1).max(0)..=(ci1 + 2).min(nx - 1) {
                    if mark(i, j) {
                        stack.push((i, j));
                    }
                }
            }
        }
        while let Some((i, j)) = stack.pop() {
            let p = node(i, j);
            // A shape changes the clearance at `p` when `distance - radius - 2h < clearance` (the slack of
            // two cells covers the grid between nodes).
            let reach = self.clearance(p) + self.radius + 2.0 * h;
            if !placed.iter().any(|s| s.distance_to_point(p) < reach) {
                continue;
            }
            rlo = point(rlo.x.min(p.x), rlo.y.min(p.y));
            rhi = point(rhi.x.max(p.x), rhi.y.max(p.y));
            for (di, dj) in [(-1, -1), (0, -1), (1, -1), (-1, 0), (1, 0), (-1, 1), (0, 1), (1, 1)] {
                let (ni, nj) = (i + di, j + dj);
                if ni >= 0 && nj >= 0 && ni < nx && nj < ny && mark(ni, nj) {
                    stack.push((ni, nj));
                }
            }
        }
        let pad = 2.0 * h + 2.0 * field_h;
        (point(rlo.x - pad, rlo.y - pad), point(rhi.x + pad, rhi.y + pad))
    }

    /// Distance from `q` to the nearest obstacle (not the walls), `+inf` when there is none.
    #[inline]
    pub fn obstacle_distance(&self, q: Point) -> Real {
        match self.index.nearest_neighbor(&[q.x, q.y]) {
            Some(e) => e.shape.distance_to_point(q),
            None => Real::INFINITY,
        }
    }

    /// Exact clearance `delta(q)`: distance to the nearest obstacle or wall, minus the robot radius.
    #[inline]
    pub fn clearance(&self, q: Point) -> Real {
        self.bounds.wall_distance(q).min(self.obstacle_distance(q)) - self.radius
    }

    /// True when the robot disc at `q` touches nothing: `delta(q) > 0`.
    pub fn is_free(&self, q: Point) -> bool {
        let r = self.radius;
        if self.bounds.wall_distance(q) <= r {
            return false;
        }
        let env = AABB::from_corners([q.x - r, q.y - r], [q.x + r, q.y + r]);
        self.index
            .locate_in_envelope_intersecting(&env)
            .all(|e| e.shape.distance_to_point(q) > r)
    }

    /// Exact, continuous validity of the segment `a`-`b`: every point of it is free.
    pub fn segment_valid(&self, a: Point, b: Point) -> bool {
        let r = self.radius;
        // The free part of the bounds is convex: the endpoints decide.
        if self.bounds.wall_distance(a) <= r || self.bounds.wall_distance(b) <= r {
            return false;
        }
        let env = AABB::from_corners(
            [a.x.min(b.x) - r, a.y.min(b.y) - r],
            [a.x.max(b.x) + r, a.y.max(b.y) + r],
        );
        self.index
            .locate_in_envelope_intersecting(&env)
            .all(|e| e.shape.distance_to_segment(a, b) > r)
    }

    /// The obstacles whose bounding box meets the box `lo`-`hi` (the clearance field's build tiles).
    pub(crate) fn obstacles_in_box(&self, lo: Point, hi: Point) -> impl Iterator<Item = &PlacedShape> {
        self.entries_in_box(lo, hi).map(|(_, s)| s)
    }

    /// Like [`Space::obstacles_in_box`], with each obstacle's id.
    pub(crate) fn entries_in_box(&self, lo: Point, hi: Point) -> impl Iterator<Item = (ObstacleId, &PlacedShape)> {
        let env = AABB::from_corners([lo.x, lo.y], [hi.x, hi.y]);
        self.index
            .locate_in_envelope_intersecting(&env)
            .map(|e| (e.id, &*e.shape))
    }

    /// True when some obstacle (walls not counted) comes within `margin` of `p`.
    pub fn obstacle_within(&self, p: Point, margin: Real) -> bool {
        let env = AABB::from_corners([p.x - margin, p.y - margin], [p.x + margin, p.y + margin]);
        self.index
            .locate_in_envelope_intersecting(&env)
            .any(|e| e.shape.distance_to_point(p) <= margin)
    }

    /// The obstacles whose shape comes within `margin` of the segment `a`-`b`, in id order.
    pub fn obstacles_near_segment(&self, a: Point, b: Point, margin: Real) -> Vec<ObstacleId> {
        let env = AABB::from_corners(
            [a.x.min(b.x) - margin, a.y.min(b.y) - margin],
            [a.x.max(b.x) + margin, a.y.max(b.y) + margin],
        );
        let mut ids: Vec<ObstacleId> = self
            .index
            .locate_in_envelope_intersecting(&env)
            .filter(|e| e.shape.distance_to_segment(a, b) <= margin)
            .map(|e| e.id)
            .collect();
        ids.sort_unstable();
        ids
    }

    /// The smallest exact clearance along the segment `a`-`b` (negative when it overlaps an obstacle,
    /// `-radius` where it touches one).
    pub fn segment_min_clearance(&self, a: Point, b: Point) -> Real {
        // Wall distance is linear along a segment inside the bounds, so its minimum is at an endpoint.
        let walls = self.bounds.wall_distance(a).min(self.bounds.wall_distance(b));
        // No obstacle farther than the nearest one to `a` can be the closest to the segment.
        let reach = self.obstacle_distance(a).min(self.obstacle_distance(b));
        let mut best = walls.min(reach);
        if reach.is_finite() {
            let env = AABB::from_corners(
                [a.x.min(b.x) - reach, a.y.min(b.y) - reach],
                [a.x.max(b.x) + reach, a.y.max(b.y) + reach],
            );
            for e in self.index.locate_in_envelope_intersecting(&env) {
                best = best.min(e.shape.distance_to_segment(a, b));
            }
        }
        best - self.radius
    }

    /// Exact eq. (1) cost of the segment (no validity check; see [`crate::cost::segment_cost_with`]).
    pub fn segment_cost(&self, a: Point, b: Point) -> Real {
        let mut near = nearest::NearestCache::new(self);
        segment_cost_with(a, b, &self.params, |q| near.clearance(q))
    }

    /// Exact eq. (1) cost of a polyline (no validity check: pair it with one, or use it on paths known
    /// valid, like a tree's): the cost part of [`Space::score_path`], one R-tree query per stretch of
    /// samples with the same nearest obstacle.
    pub fn path_cost(&self, path: &[Point]) -> Real {
        let mut near = nearest::NearestCache::new(self);
        path_cost_with(path, &self.params, |q| near.clearance(q))
    }

    /// Scores a polyline by the rules of `CONTRACTS.md` section 1, with exact clearance.
    pub fn score_path(&self, path: &[Point]) -> PathScore {
        let length = polyline_length(path);
        // One R-tree query per stretch of samples with the same nearest obstacle, not one per sample
        // (`space/nearest.rs`): the same values, so a path of 2,000 km past one obstacle scores in
        // milliseconds.
        let cost = self.path_cost(path);
        let min_clearance = match path {
            [] => Real::NAN,
            [p] => self.clearance(*p),
            _ => path
                .windows(2)
                .map(|w| self.segment_min_clearance(w[0], w[1]))
                .fold(Real::INFINITY, Real::min),
        };
        let valid = !path.is_empty() && path.windows(2).all(|w| self.segment_valid(w[0], w[1])) && {
            path.len() > 1 || self.is_free(path[0])
        };
        PathScore {
            valid,
            cost,
            length,
            min_clearance,
        }
    }

    /// The first obstacle hit by the ray from `origin` along the unit vector `dir` within `max_range`, as
    /// (distance, obstacle). Walls are not reported.
    pub fn cast_ray(&self, origin: Point, dir: crate::math::Vector, max_range: Real) -> Option<(Real, ObstacleId)> {
        let end = origin + dir * max_range;
        let env = AABB::from_corners(
            [origin.x.min(end.x), origin.y.min(end.y)],
            [origin.x.max(end.x), origin.y.max(end.y)],
        );
        let mut best: Option<(Real, ObstacleId)> = None;
        for e in self.index.locate_in_envelope_intersecting(&env) {
            if let Some(t) = e.shape.cast_ray(origin, dir, max_range) {
                if best.is_none_or(|(bt, bid)| t < bt || (t == bt && e.id < bid)) {
                    best = Some((t, e.id));
                }
            }
        }
        best
    }

    /// Builds (or rebuilds) the clearance field at grid spacing `spacing` metres. Later obstacle changes patch
    /// it. See [`ClearanceField`] for its error bound.
    pub fn build_field(&mut self, spacing: Real) {
        let field = ClearanceField::build(self, spacing);
        self.field = Some(field);
    }

    /// This space without its clearance field: the same obstacles (shared with `self` until either changes
    /// them), exact queries only, and no field to patch when obstacles change.
    pub fn without_field(&self) -> Self {
        Self {
            bounds: self.bounds,
            radius: self.radius,
            params: self.params,
            shapes: self.shapes.clone(),
            index: Arc::clone(&self.index),
            field: None,
        }
    }

    /// The clearance field, when built.
    pub fn field(&self) -> Option<&ClearanceField> {
        self.field.as_ref()
    }

    /// Clearance from the field when built (within its bound of the exact value), else exact.
    #[inline]
    pub fn fast_clearance(&self, q: Point) -> Real {
        match &self.field {
            Some(f) => f.clearance(q),
            None => self.clearance(q),
        }
    }

    /// A [`CostSpace`] view that samples clearance from the field (search only; validity stays exact).
    pub fn fast(&self) -> FastSpace<'_> {
        FastSpace { space: self }
    }
}

impl CostSpace for Space {
    fn bounds(&self) -> Bounds {
        self.bounds
    }
    fn robot_radius(&self) -> Real {
        self.radius
    }
    fn cost_params(&self) -> CostParams {
        self.params
    }
    fn clearance(&self, q: Point) -> Real {
        Space::clearance(self, q)
    }
    fn segment_valid(&self, a: Point, b: Point) -> bool {
        Space::segment_valid(self, a, b)
    }
}

/// A [`CostSpace`] over a [`Space`] whose clearance comes from its [`ClearanceField`] (exact when the field
/// is not built). For search: reported costs must use the exact [`Space`].
#[derive(Clone, Copy, Debug)]
pub struct FastSpace<'a> {
    space: &'a Space,
}

impl FastSpace<'_> {
    /// The exact space behind this view.
    pub fn exact(&self) -> &Space {
        self.space
    }
}

impl CostSpace for FastSpace<'_> {
    fn bounds(&self) -> Bounds {
        self.space.bounds
    }
    fn robot_radius(&self) -> Real {
        self.space.radius
    }
    fn cost_params(&self) -> CostParams {
        self.space.params
    }
    #[inline]
    fn clearance(&self, q: Point) -> Real {
        self.space.fast_clearance(q)
    }
    fn segment_valid(&self, a: Point, b: Point) -> bool {
        self.space.segment_valid(a, b)
    }
}

mod nearest;

#[cfg(test)]
mod tests;
