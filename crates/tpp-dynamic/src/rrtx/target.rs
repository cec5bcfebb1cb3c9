//! RRT^X's robot-targeted early stop of `reduce_inconsistency` ([`RobotTarget`], [`Rrtx::reduce_toward`],
//! [`Rrtx::apply_toward`]; Otte and Frazzoli 2016, `ALGORITHMS.md` section 4c), focused on the robot A*-like
//! (the heuristic of LPA* and D* Lite, Koenig and Likhachev 2002).
//!
//! # The rule
//! The robot at `q` connects to the tree through the vertices `C` within the start radius `R` of
//! [`crate::connect_point`]: its answer is `A = min over u in C of c(q, u) + cost(u)` (segment cost `c`
//! finite). Every segment costs at least `m` per metre (`m = w_b + w_a / D^2`, `D` the bounds' diagonal,
//! which no clearance exceeds), so `h(v) = m |v - q|` is a lower bound of the cost from `v` to the robot
//! that no edge breaks: `h(u) <= c(u, v) + h(v)` by the triangle inequality, and `h(u) <= c(q, u)`. While
//! the early stop runs, the queue is ordered by the priority `f(v) = k(v) + h(v)`, `k = min(g, lmc)` the
//! key's first part; the reduction pops while the smallest priority is below `A`, and stops once it is
//! `>= A` with a finite `A`, leaving the other vertices queued (a later [`Rrtx::reduce_inconsistency`],
//! which orders the queue by `k` again, or the next repair, finishes them). With an infinite `A` (no
//! candidate connects yet), or with `epsilon > 0`, it runs until the queue is empty, as
//! [`Rrtx::reduce_inconsistency`] does. The order never matters for what the queue finally gives (each
//! vertex that falls rewires its neighbours again), only for how much is popped before the stop: the focus
//! leaves the part of the obstacle's shadow away from the robot queued.
//!
//! # Why the answer is the exhaustive one (`epsilon = 0`)
//! Let `c*(v)` be the cost the exhaustive reduction ends with: the Dijkstra distance from the root over the
//! graph. Tree costs are exact path costs, so `cost(v) >= c*(v)` always.
//!
//! *Lemma.* If `cost(w) > c*(w)`, some queued vertex `y` has `k(y) <= c*(w)` and `k(y) + h(y) <= c*(w) +
//! h(w)`. Take a shortest path from the root to `w` and on it the first vertex `x` with `cost(x) > c*(x)`,
//! after `p` with `cost(p) = c*(p)`. If `p` is queued, `k(p) <= c*(p)`, and `h(p) <= (c*(w) - c*(p)) +
//! h(w)` (the rest of the shortest path costs `c*(w) - c*(p)`, and no edge breaks `h`). If `p`'s cost fell
//! below its `g` without `p` being queued, the re-parenting that lowered it queued an ancestor `a` of `p`,
//! with `k(a) <= cost(a)` and `h(a) <= cost(p) - cost(a) + h(p)` (the tree path from `a` to `p`), so `k(a)
//! + h(a) <= c*(p) + h(p)`, bounded as before. Otherwise `p` has propagated its cost: every valid neighbour
//! `x` then has `cost(x) <= cost(p) + d(p, x) = c*(x)`, or is queued under a key `<= c*(x)`, and `x` is on
//! the shortest path to `w`, so the same bounds hold for `y = x`. The procedures keep that last clause:
//! - a vertex whose cost rises is orphaned (its attached neighbours are queued under their own keys), or is
//!   below a raised tree edge (every such vertex is queued, also one whose earlier fall is still pending).
//!   With additions only, its key is `min(old cost, k_old)`, `k_old` the smallest key part `k` over the
//!   queue before the changes (not its top when a focus orders it): by the lemma applied to the state
//!   before, that is at most its old final cost, which additions only raise, so at most `c*(x)`. With a
//!   removal in the batch it runs `update_lmc` at once instead, so its cost, and its key, is at most
//!   `cost(p) + d(p, x)`;
//! - during an early-stopped operation re-queueing never raises a queued vertex's key, so a key that
//!   bounds `c*(x)` keeps doing so;
//! - a fall of `cost(p)` queues `p` (or the ancestor whose re-parenting caused it); an edge cost that
//!   falls (a removal) makes both ends run `update_lmc`; `rewire_neighbors` leaves every neighbour it does
//!   not re-parent with `cost(x) <= cost(p) + d(p, x)`; and during the reduction costs only fall, so a
//!   vertex popped early (under a lower-bound key) saw each neighbour at a cost no lower than that
//!   neighbour's final one, and any neighbour that falls afterwards rewires it.
//!
//! *Theorem.* When the smallest priority is `F`, every `v` with `c*(v) + h(v) < F` has `cost(v) = c*(v)`
//! (else the lemma names a priority below `F`). The exhaustive answer `E = min c(q, u) + c*(u)` is at most
//! `A` (costs only fall to `c*`), and at least `A` once `F >= A`: a candidate with `cost(u) = c*(u)` offers
//! at least `A` by definition of `A`; for any other, `c(q, u) + c*(u) >= h(u) + c*(u) >= F >= A`. A
//! candidate with a finite cost has a finite `c*`, so the exhaustive connection is also found within `R`
//! and the robot's connection cost is the same, `A = E` (the vertex may differ on ties). No vertex with a
//! priority `>= A` can lower it: that is the whole point. Without the focus (`h = 0`) this is RRT^X's own
//! rule.
//!
//! The property tests (`tests/early_stop.rs`) check `A = E` and that finishing the queue afterwards gives
//! Dijkstra's costs.

use tpp_geom::{CostSpace, Point, Real};
use tpp_trrt::{Tree, VertexId};

use super::{Focus, Rrtx};

/// How often (in pops) the robot's bound is recomputed while it has not yet triggered the stop: the bound
/// is checked against the queue's top at every pop and recomputed whenever it would stop, so a stale bound
/// never stops too early; this catches a bound that fell.
const REFRESH_POPS: usize = 32;

/// The robot's position and the radius its reconnection starts from (the `start_radius` of
/// [`crate::connect_point`]): what [`Rrtx::reduce_toward`] stops for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RobotTarget {
    /// The robot's position.
    pub point: Point,
    /// The start radius of its reconnection, metres (`<= 0` or beyond the map's diagonal means the diagonal).
    pub radius: Real,
}

/// The candidates of a target: vertices within the radius with the cost of a free segment from the robot.
fn candidates(tree: &Tree, target: &RobotTarget, space: &impl CostSpace) -> Vec<(VertexId, Real)> {
    let diagonal = space.bounds().diagonal();
    let radius = if target.radius > 0.0 {
        target.radius.min(diagonal)
    } else {
        diagonal
    };
    let mut near = Vec::new();
    tree.within(target.point, radius, &mut near);
    near.iter()
        .filter_map(|n| {
            let c = space.motion_cost(target.point, tree.point(n.id));
            c.is_finite().then_some((n.id, c))
        })
        .collect()
}

/// `A`: the robot's best connection cost through the candidates, at the tree's current costs.
fn bound(tree: &Tree, candidates: &[(VertexId, Real)]) -> Real {
    candidates
        .iter()
        .map(|&(u, c)| c + tree.cost(u))
        .fold(Real::INFINITY, Real::min)
}

impl Focus {
    /// The focus on `target` in `space`: every segment costs at least `w_b + w_a / D^2` per metre, `D` the
    /// bounds' diagonal (no clearance exceeds it), shaded by a relative `1e-9` against rounding.
    pub(crate) fn of(target: &RobotTarget, space: &impl CostSpace) -> Self {
        let params = space.cost_params();
        let d = space.bounds().diagonal();
        Self {
            point: target.point,
            per_metre: (params.w_b + params.w_a / (d * d)) * (1.0 - 1e-9),
        }
    }
}

impl Rrtx {
    /// Vertices still queued: 0 after [`Rrtx::reduce_inconsistency`], maybe more after an early stop.
    pub fn queued(&self) -> usize {
        self.queue.len()
    }

    /// `reduce_inconsistency` with the robot-targeted early stop of the module docs: the robot's connection
    /// cost within `target.radius` is then the one the exhaustive reduction gives, and the vertices left
    /// queued stay queued for a later reduction.
    pub fn reduce_toward(&mut self, tree: &mut Tree, space: &impl CostSpace, target: &RobotTarget) {
        if self.config.epsilon > 0.0 {
            self.reduce_inconsistency(tree, space);
            return;
        }
        self.low_keys = true;
        self.set_focus(tree, Some(Focus::of(target, space)));
        self.reduce_toward_inner(tree, space, target);
        self.low_keys = false;
    }

    fn reduce_toward_inner(&mut self, tree: &mut Tree, space: &impl CostSpace, target: &RobotTarget) {
        let candidates = candidates(tree, target, space);
        let mut a = bound(tree, &candidates);
        let mut since = 0;
        while let Some(k) = self.queue.peek_priority() {
            if since >= REFRESH_POPS {
                a = bound(tree, &candidates);
                since = 0;
            }
            if k >= a {
                a = bound(tree, &candidates);
                since = 0;
                if k >= a && a.is_finite() {
                    return;
                }
            }
            let Some(v) = self.queue.pop() else { break };
            self.process(tree, VertexId(v), space);
            since += 1;
        }
    }
}
