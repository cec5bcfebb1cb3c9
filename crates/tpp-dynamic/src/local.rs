//! [`LocalCorrector`]: DA-TPP's local path correction (section IV-A of the paper, `ALGORITHMS.md` 4d).
//!
//! At the start of a move `l_0 -> l_g`, the tree `T_new` is assembled from the vertices of the start tree
//! `T_0` and the goal tree `T_g` of a [`MultiTree`], rooted at the goal `q_g`. Its neighbour graph holds every
//! tree edge of both trees and every link between them (RRT^X's `N0`), plus all pairs within the repair
//! radius; one `reduce_inconsistency` from the root (Dijkstra) rewires it for the new root. `T_new` is a copy:
//! the landmark trees are untouched. The root never moves while the robot advances, so nothing is re-rooted
//! per step.
//!
//! While the robot drives, the caller merges sensed obstacles into a *temporary* space and hands the changes
//! to [`LocalCorrector::apply_obstacles`]. The remaining path (robot to goal) is checked for feasibility
//! first: when it is still free, the tree is left alone and the changes are kept pending (the paper:
//! "otherwise, the changes to C are discarded"; they are applied with the next repair, so the tree always
//! matches the space it is repaired in). When it is blocked, the pending changes are applied to `T_new`
//! (invalidate, orphan, cascade: [`Rrtx::apply`]) and the robot is reconnected to its neighbouring vertices
//! (R-doubling, [`crate::reconnect`]), giving the corrected path.
//!
//! [`LocalCorrector::detour`] answers a blocked path first without repairing when it can (a vertex near the
//! robot whose tree path already avoids the pending changes, [`crate::detour`]); the changes then stay pending
//! and [`LocalCorrector::apply_in_background`] repairs for them afterwards, as it does for changes kept
//! pending while the path stayed free (the supervisor runs it beside the robot).
//!
//! By default the repair stops as soon as the robot's connection cost is final (RRT^X's early stop,
//! [`Rrtx::apply_toward`]): the vertices the robot does not need stay queued, and the reduction goes on,
//! again only as far as the robot needs, at the next repair or reconnection (the robot moved).
//! [`LocalCorrector::finish`] empties the queue; [`LocalCorrector::set_early_stop`] turns the early stop
//! off (every repair then runs the queue until it is empty).
//!
//! Comparing the corrected cost with `(1 + eta_d) c_p'` (eq. 3) is the supervisor's job;
//! [`crate::remaining_cost`] gives `c_p'`.
//!
//! # Cost
//! Assembly finds the radius pairs in one bucketing pass and runs one Dijkstra over the graph. With
//! [`RrtxConfig::eager_costs`] (the default) every neighbour edge is costed then, so later repairs are fast
//! (`docs/PERFORMANCE.md`: building the state of a 20k-vertex tree takes about 0.17 s); with it off, assembly
//! evaluates only the edges Dijkstra needs and repairs evaluate the rest on first use. `T_new`'s vertices are
//! numbered along a Hilbert curve, so a repair around an obstacle reads compact ranges of memory (about 2x
//! faster than in growth order).

use tpp_geom::{CostSpace, Point, Real};
use tpp_trrt::{LandmarkId, MultiTree, Tree, VertexId};

use crate::config::RrtxConfig;
use crate::defaults::MIN_SEPARATION;
use crate::detour::find_detour;
use crate::error::DynamicError;
use crate::reconnect::{connect_point, connection_path, polyline_cost, remaining_path};
use crate::rrtx::{ObstacleChange, RobotTarget, Rrtx, RrtxDefect};

/// What a correction step did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CorrectionOutcome {
    /// The path was not repaired: it is the current path (still feasible, or freshly connected by
    /// [`LocalCorrector::current_path`]).
    Unchanged,
    /// The current path was blocked; `T_new` was repaired and the robot reconnected.
    Repaired,
    /// The current path was blocked; a tree path that already avoids the changes was found without
    /// repairing ([`LocalCorrector::detour`]); the changes stay pending.
    Detour,
    /// No feasible path from the robot to the goal exists in `T_new`.
    NoPath,
}

/// A path from the robot to the goal of the move, with its search cost.
#[derive(Clone, Debug, PartialEq)]
pub struct Correction {
    /// What happened.
    pub outcome: CorrectionOutcome,
    /// The polyline from the robot's position to the goal (empty with [`CorrectionOutcome::NoPath`]); the
    /// caller re-scores it with the exact space before reporting it.
    pub path: Vec<Point>,
    /// Its search cost in the space given (`+inf` with [`CorrectionOutcome::NoPath`]).
    pub cost: Real,
}

impl Correction {
    /// True when there is a path (the outcome is not [`CorrectionOutcome::NoPath`]).
    pub fn feasible(&self) -> bool {
        self.outcome != CorrectionOutcome::NoPath
    }

    fn no_path() -> Self {
        Self {
            outcome: CorrectionOutcome::NoPath,
            path: Vec::new(),
            cost: Real::INFINITY,
        }
    }
}

/// The local path corrector of one move; see the module docs.
#[derive(Clone, Debug)]
pub struct LocalCorrector {
    from: LandmarkId,
    to: LandmarkId,
    tree: Tree,
    rrtx: Rrtx,
    sources: Vec<(LandmarkId, VertexId)>,
    start: VertexId,
    pending: Vec<ObstacleChange>,
    path: Vec<Point>,
    target: Option<VertexId>,
    early_stop: bool,
    /// Units of work done since the last [`LocalCorrector::take_work`].
    work: u64,
}

/// Gives the valid vertices of `source` ids in `T_new`: that of a vertex of `goal` closer than
/// [`MIN_SEPARATION`] (merged), else the next new id, whose point is appended to `points` (`T_new`'s
/// vertices after the root, in id order). Vertices of one tree are never that close (the path layer
/// rejects such samples), so only the other tree is searched. Returns the map from `source` ids.
fn merge_vertices(
    source: &Tree,
    landmark: LandmarkId,
    goal: &Tree,
    goal_map: &[Option<VertexId>],
    points: &mut Vec<Point>,
    sources: &mut Vec<(LandmarkId, VertexId)>,
) -> Vec<Option<VertexId>> {
    let mut map = vec![None; source.len()];
    let near = &mut Vec::new();
    for v in source.ids() {
        if !source.is_valid(v) {
            continue;
        }
        let p = source.point(v);
        // A ball query this small is far cheaper than a nearest-neighbour search.
        goal.within(p, MIN_SEPARATION, near);
        let merged = near
            .first()
            .filter(|n| n.distance < MIN_SEPARATION)
            .and_then(|n| goal_map[n.id.index()]);
        map[v.index()] = Some(merged.unwrap_or_else(|| {
            sources.push((landmark, v));
            points.push(p);
            VertexId(points.len() as u32)
        }));
    }
    map
}

/// The tree edges of `source`, mapped into `T_new`, as `N0` edges with their stored costs.
fn tree_edges(source: &Tree, map: &[Option<VertexId>], out: &mut Vec<(VertexId, VertexId, Real)>) {
    for v in source.ids() {
        if let (Some(p), Some(a)) = (source.parent(v), map[v.index()]) {
            if let Some(b) = map[p.index()] {
                if a != b && source.edge_cost(v).is_finite() {
                    out.push((a, b, source.edge_cost(v)));
                }
            }
        }
    }
}

/// `T_new` before its tree is made: the non-root vertices' points, every vertex's origin (root first), the
/// `N0` edges, and the start landmark's vertex.
type Assembled = (
    Vec<Point>,
    Vec<(LandmarkId, VertexId)>,
    Vec<(VertexId, VertexId, Real)>,
    VertexId,
);

/// `T_new`'s vertices renumbered along a Hilbert curve ([`tpp_geom::order`]; the root stays `VertexId(0)`):
/// vertices near in the plane are then near in every table a repair reads, so a repair around an obstacle
/// touches a few compact ranges of memory instead of scattered entries (`docs/PERFORMANCE.md` measures the
/// difference).
fn along_the_curve(
    points: Vec<Point>,
    sources: Vec<(LandmarkId, VertexId)>,
    mut extra: Vec<(VertexId, VertexId, Real)>,
    start: VertexId,
) -> Assembled {
    let order = tpp_geom::order::hilbert_order(&points);
    let mut new_id = vec![VertexId::ROOT; points.len() + 1];
    for (k, &i) in order.iter().enumerate() {
        new_id[i + 1] = VertexId(k as u32 + 1);
    }
    let points = order.iter().map(|&i| points[i]).collect();
    let sources = std::iter::once(sources[0])
        .chain(order.iter().map(|&i| sources[i + 1]))
        .collect();
    for e in &mut extra {
        e.0 = new_id[e.0.index()];
        e.1 = new_id[e.1.index()];
    }
    (points, sources, extra, new_id[start.index()])
}

impl LocalCorrector {
    /// Assembles `T_new` for the move `from -> to` from `multi`'s trees and links (see the module docs). The
    /// trees must be consistent with `space` (their stored edge and link costs are reused). A move from a
    /// landmark to itself uses that landmark's tree alone.
    pub fn new(
        multi: &MultiTree,
        from: LandmarkId,
        to: LandmarkId,
        config: RrtxConfig,
        space: &impl CostSpace,
    ) -> Result<Self, DynamicError> {
        config.validate()?;
        let count = multi.landmark_count();
        for l in [from, to] {
            if l.index() >= count {
                return Err(DynamicError::UnknownLandmark { index: l.0, count });
            }
        }
        let goal_tree = multi.tree(to);
        let root = goal_tree.point(VertexId::ROOT);
        let mut sources = vec![(to, VertexId::ROOT)];
        let mut points = Vec::new();
        let mut extra = Vec::new();
        // The goal tree's vertices first (its root is `T_new`'s), then the start tree's not merged with them.
        let mut map_goal = vec![None; goal_tree.len()];
        map_goal[0] = Some(VertexId::ROOT);
        for v in goal_tree.ids().skip(1) {
            if goal_tree.is_valid(v) {
                sources.push((to, v));
                points.push(goal_tree.point(v));
                map_goal[v.index()] = Some(VertexId(points.len() as u32));
            }
        }
        tree_edges(goal_tree, &map_goal, &mut extra);
        let mut start = VertexId::ROOT;
        if from != to {
            let start_tree = multi.tree(from);
            let map_start = merge_vertices(start_tree, from, goal_tree, &map_goal, &mut points, &mut sources);
            tree_edges(start_tree, &map_start, &mut extra);
            start = map_start[0].unwrap_or(VertexId::ROOT);
            let (lo_map, hi_map) = if from.index() < to.index() {
                (&map_start, &map_goal)
            } else {
                (&map_goal, &map_start)
            };
            for link in multi.links(from, to) {
                let ends = (
                    lo_map.get(link.u.index()).copied().flatten(),
                    hi_map.get(link.v.index()).copied().flatten(),
                );
                if let (Some(a), Some(b)) = ends {
                    if a != b && link.cost.is_finite() {
                        extra.push((a, b, link.cost));
                    }
                }
            }
        }
        let (points, sources, extra, start) = along_the_curve(points, sources, extra, start);
        // Assembly: one unit per vertex and per edge carried over.
        let work = (points.len() + extra.len()) as u64;
        let mut tree = Tree::with_detached(root, &points);
        let rrtx = Rrtx::with_edges(&mut tree, config, space, &extra)?;
        Ok(Self {
            from,
            to,
            tree,
            rrtx,
            sources,
            start,
            pending: Vec::new(),
            path: Vec::new(),
            target: None,
            early_stop: true,
            work,
        })
    }

    /// The units of work done since the last call (assembly, then every repair; `docs/CONTRACTS.md`,
    /// "Units of work"), and starts counting again.
    pub fn take_work(&mut self) -> u64 {
        std::mem::take(&mut self.work)
    }

    /// The move's start landmark.
    pub fn from(&self) -> LandmarkId {
        self.from
    }

    /// The move's goal landmark (the root of `T_new`).
    pub fn to(&self) -> LandmarkId {
        self.to
    }

    /// `T_new`.
    pub fn tree(&self) -> &Tree {
        &self.tree
    }

    /// The repair state of `T_new`.
    pub fn rrtx(&self) -> &Rrtx {
        &self.rrtx
    }

    /// The vertex of `T_new` at the start landmark.
    pub fn start_vertex(&self) -> VertexId {
        self.start
    }

    /// Where vertex `v` of `T_new` came from: a landmark tree and its id there. `None` for a foreign id.
    pub fn source(&self, v: VertexId) -> Option<(LandmarkId, VertexId)> {
        self.sources.get(v.index()).copied()
    }

    /// Changes handed in while the path stayed feasible, not yet applied to `T_new`.
    pub fn pending_changes(&self) -> &[ObstacleChange] {
        &self.pending
    }

    /// The current path (as last returned), robot position first.
    pub fn path(&self) -> &[Point] {
        &self.path
    }

    /// Whether repairs stop once the robot's connection cost is final (the default; see the module docs).
    pub fn early_stop(&self) -> bool {
        self.early_stop
    }

    /// Turns the early stop on or off; turning it off does not finish what an earlier repair left queued
    /// ([`LocalCorrector::finish`] does).
    pub fn set_early_stop(&mut self, on: bool) {
        self.early_stop = on;
    }

    /// Runs the repair queue until it is empty: afterwards every vertex of `T_new` has its exact cost
    /// (pending changes are not applied). `space` must be the one of the last repair.
    pub fn finish(&mut self, space: &impl CostSpace) {
        self.rrtx.reduce_inconsistency(&mut self.tree, space);
    }

    /// The radius the robot's reconnection starts from: RRT^X's `max(r, d(q_rob, old target))`.
    fn start_radius(&self, q_rob: Point) -> Real {
        let to_target = self.target.map_or(0.0, |t| (self.tree.point(t) - q_rob).norm());
        self.rrtx.radius().max(to_target)
    }

    /// Connects the robot at `q_rob` to `T_new` and makes that the current path (at the start of the move
    /// `q_rob` is the start landmark, a vertex, so this is the tree path). Pending changes are not applied.
    pub fn current_path(&mut self, q_rob: Point, space: &impl CostSpace) -> Correction {
        self.reconnect(q_rob, space, CorrectionOutcome::Unchanged, true)
    }

    /// Connects the robot; `reduce` first runs what an early-stopped repair left, as far as `q_rob` needs.
    fn reconnect(
        &mut self,
        q_rob: Point,
        space: &impl CostSpace,
        outcome: CorrectionOutcome,
        reduce: bool,
    ) -> Correction {
        let radius = self.start_radius(q_rob);
        if reduce && self.rrtx.queued() > 0 {
            // What an early-stopped repair left, as far as this robot position needs it.
            let target = RobotTarget { point: q_rob, radius };
            self.rrtx.reduce_toward(&mut self.tree, space, &target);
        }
        match connect_point(&self.tree, q_rob, radius, space) {
            Some(c) => {
                self.path = connection_path(&self.tree, q_rob, &c);
                self.target = Some(c.vertex);
                Correction {
                    outcome,
                    path: self.path.clone(),
                    cost: c.cost,
                }
            }
            None => {
                self.path.clear();
                self.target = None;
                Correction::no_path()
            }
        }
    }

    /// Takes sensed obstacle changes (already merged into `space`, the temporary space of this move) with the
    /// robot at `q_rob`: checks the remaining path, and repairs `T_new` and reconnects the robot only when it
    /// is blocked (see the module docs). Fails only on a state that cannot happen through this API (the tree
    /// out of sync with its repair state).
    pub fn apply_obstacles(
        &mut self,
        space: &impl CostSpace,
        changes: &[ObstacleChange],
        q_rob: Point,
    ) -> Result<Correction, DynamicError> {
        self.pending.extend_from_slice(changes);
        if let Some(unchanged) = self.still_free(space, q_rob) {
            return Ok(unchanged);
        }
        self.repair_now(space, q_rob)
    }

    /// The remaining path from `q_rob` when it is still free in `space` (it becomes the current path).
    fn still_free(&mut self, space: &impl CostSpace, q_rob: Point) -> Option<Correction> {
        let remaining = remaining_path(&self.path, q_rob);
        self.work += remaining.len() as u64;
        if remaining.len() >= 2 && remaining.windows(2).all(|w| space.segment_valid(w[0], w[1])) {
            let cost = polyline_cost(&remaining, space);
            self.path = remaining.clone();
            return Some(Correction {
                outcome: CorrectionOutcome::Unchanged,
                path: remaining,
                cost,
            });
        }
        None
    }

    /// Takes changes like [`LocalCorrector::apply_obstacles`] but never repairs: the remaining path when it is
    /// still free, else a detour when one exists (a vertex near the robot whose tree path already avoids the
    /// pending changes, [`crate::detour::find_detour`], outcome [`CorrectionOutcome::Detour`]), else `None`.
    /// The changes stay pending: [`LocalCorrector::apply_obstacles`] (with no new change) repairs at once,
    /// [`LocalCorrector::apply_in_background`] afterwards.
    pub fn detour(&mut self, space: &impl CostSpace, changes: &[ObstacleChange], q_rob: Point) -> Option<Correction> {
        self.pending.extend_from_slice(changes);
        if let Some(unchanged) = self.still_free(space, q_rob) {
            return Some(unchanged);
        }
        let (found, work) = find_detour(&self.tree, q_rob, self.start_radius(q_rob), space, &self.pending);
        self.work += work;
        let c = found?;
        self.path = connection_path(&self.tree, q_rob, &c);
        self.target = Some(c.vertex);
        Some(Correction {
            outcome: CorrectionOutcome::Detour,
            path: self.path.clone(),
            cost: polyline_cost(&self.path, space),
        })
    }

    /// Makes `path` (robot first, found outside `T_new`) the current path, the one the next change is checked
    /// against.
    pub fn set_path(&mut self, path: Vec<Point>) {
        self.path = path;
        self.target = None;
    }

    /// Repairs `T_new` for the pending changes and reconnects the robot at `q_rob`.
    fn repair_now(&mut self, space: &impl CostSpace, q_rob: Point) -> Result<Correction, DynamicError> {
        if self.early_stop {
            let target = RobotTarget {
                point: q_rob,
                radius: self.start_radius(q_rob),
            };
            let stats = self.rrtx.apply_toward(&mut self.tree, space, &self.pending, &target)?;
            self.work += stats.work_units();
        } else {
            let stats = self.rrtx.apply(&mut self.tree, space, &self.pending)?;
            self.work += stats.work_units();
        }
        self.pending.clear();
        // The repair just reduced as far as this position needs.
        Ok(self.reconnect(q_rob, space, CorrectionOutcome::Repaired, false))
    }

    /// Adds changes (already merged into the space) to the pending ones without looking at the path: the
    /// next repair applies them.
    pub fn extend_pending(&mut self, changes: &[ObstacleChange]) {
        self.pending.extend_from_slice(changes);
    }

    /// Applies sensed obstacle changes (already merged into `space`) to `T_new` at once, with every change
    /// still pending, whether or not the current path is blocked, and runs the repair queue until it is empty:
    /// the background update that keeps `T_new` matching the map between obstructions, so that a correction
    /// only repairs for what its own scan found. The current path is kept (the caller checked it is still
    /// free). Fails only on a state that cannot happen through this API.
    pub fn apply_in_background(
        &mut self,
        space: &impl CostSpace,
        changes: &[ObstacleChange],
    ) -> Result<(), DynamicError> {
        self.pending.extend_from_slice(changes);
        if self.pending.is_empty() {
            self.rrtx.reduce_inconsistency(&mut self.tree, space);
            return Ok(());
        }
        let stats = self.rrtx.apply(&mut self.tree, space, &self.pending)?;
        self.work += stats.work_units();
        self.pending.clear();
        Ok(())
    }

    /// Checks `T_new` and its repair state against `space` ([`Rrtx::validate`], which accepts what an early
    /// stop leaves queued); valid only while no change is pending.
    pub fn validate(&self, space: &impl CostSpace) -> Result<(), RrtxDefect> {
        self.rrtx.validate(&self.tree, space)
    }
}
