//! RRT^X's robot-targeted early stop of `reduce_inconsistency` ([`RobotTarget`], [`Rrtx::reduce_toward`],
//! [`Rrtx::apply_toward`]; Otte and Frazzoli 2016, `ALGORITHMS.md` section 4c).
//!
//! # The rule
//! The robot at `q` connects to the tree through the vertices `C` within the start radius `R` of
//! [`crate::connect_point`]: its answer is `A = min over u in C of c(q, u) + cost(u)` (segment cost `c`
//! finite). The reduction pops the queue while its smallest key `k = min(g, lmc)` is below `A`, and stops
//! once `k >= A` with a finite `A`, leaving the other vertices queued (a later [`Rrtx::reduce_inconsistency`],
//! or the next repair, finishes them). With an infinite `A` (no candidate connects yet), or with
//! `epsilon > 0`, it runs until the queue is empty, as [`Rrtx::reduce_inconsistency`] does.
//!
//! # Why the answer is the exhaustive one (`epsilon = 0`)
//! Let `c*(v)` be the cost the exhaustive reduction ends with: the Dijkstra distance from the root over the
//! graph. Tree costs are exact path costs, so `cost(v) >= c*(v)` always.
//!
//! *Lemma.* If `cost(w) > c*(w)`, some queued vertex has key `<= c*(w)`. Take a shortest path from the root
//! to `w` and on it the first vertex `x` with `cost(x) > c*(x)`, after `p` with `cost(p) = c*(p)`. If `p` is
//! queued, its key `min(g, cost) <= c*(p) <= c*(w)`. If `p`'s cost fell below its `g` without `p` being
//! queued, the re-parenting that lowered it queued an ancestor `a` of `p`, whose key is at most
//! `cost(a) <= cost(p)`. Otherwise `p` has propagated its cost: every valid neighbour `x` then has
//! `cost(x) <= cost(p) + d(p, x) = c*(x)`, or is queued under a key `<= c*(x)`. The procedures keep that
//! last clause:
//! - a vertex whose cost rises is orphaned (its attached neighbours are queued under their own keys), or is
//!   below a raised tree edge (every such vertex is queued, also one whose earlier fall is still pending).
//!   With additions only, its key is `min(old cost, k_old)`, `k_old` the smallest key before the changes:
//!   by the theorem below applied to the state before, that is at most its old final cost, which additions
//!   only raise, so at most `c*(x)`. With a removal in the batch it runs `update_lmc` at once instead, so
//!   its cost, and its key, is at most `cost(p) + d(p, x)`;
//! - during an early-stopped operation re-queueing never raises a queued vertex's key, so a key that
//!   bounds `c*(x)` keeps doing so;
//! - a fall of `cost(p)` queues `p` (or the ancestor whose re-parenting caused it); an edge cost that
//!   falls (a removal) makes both ends run `update_lmc`; `rewire_neighbors` leaves every neighbour it does
//!   not re-parent with `cost(x) <= cost(p) + d(p, x)`; and during the reduction costs only fall, so a
//!   vertex popped early (under a lower-bound key) saw each neighbour at a cost no lower than that
//!   neighbour's final one, and any neighbour that falls afterwards rewires it.
//!
//! *Theorem.* When the smallest key is `k`, every `v` with `c*(v) < k` has `cost(v) = c*(v)` (else the lemma
//! names a key below `k`). So for every candidate `u`, `cost(u) = c*(u)` or `c*(u) >= k`. The exhaustive
//! answer `E = min c(q, u) + c*(u)` is at most `A` (costs only fall to `c*`), and at least `A` once `k >= A`:
//! a candidate with `cost(u) = c*(u)` offers at least `A` by definition of `A`, any other at least
//! `c*(u) >= k >= A`. A candidate with a finite cost has a finite `c*`, so the exhaustive connection is also
//! found within `R` and the robot's connection cost is the same, `A = E` (the vertex may differ on ties).
//! No vertex with a key `>= A` can lower it: that is the whole point.
//!
//! The property tests (`tests/early_stop.rs`) check `A = E` and that finishing the queue afterwards gives
//! Dijkstra's costs.

use tpp_geom::{CostSpace, Point, Real};
use tpp_trrt::{Tree, VertexId};

use super::Rrtx;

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
        self.reduce_toward_inner(tree, space, target);
        self.low_keys = false;
    }

    fn reduce_toward_inner(&mut self, tree: &mut Tree, space: &impl CostSpace, target: &RobotTarget) {
        let candidates = candidates(tree, target, space);
        let mut a = bound(tree, &candidates);
        let mut since = 0;
        while let Some((k, _)) = self.queue.peek_key() {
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
        self.queue.compact();
    }
}
