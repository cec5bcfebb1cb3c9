//! The anytime loop of section III-A (`ALGORITHMS.md` section 7): the trees keep growing while the robot
//! drives, and the task planner is called again only when a guaranteed improvement exists.
//!
//! For every pair of landmarks, [`AnytimeMonitor`] keeps the reference `c_p` = the cost the last task plan
//! used. When the path layer finds a path with `c < C_s^+ = (1 - eta_a) c_p` (eq. 2) the pair *triggers*:
//! the supervisor re-plans the tasks (once per look, however many pairs triggered) from the state after the
//! current action, so the robot always commits to the first action, and every reference becomes the cost
//! the new plan used. Every pair is watched, not only those of the current plan: a cheaper path between two
//! landmarks the plan avoids can change the order. A first connection of a pair (reference `+inf`) always
//! triggers.
//!
//! Costs are exact: the path layer reports drops of its search costs ([`tpp_trrt::MultiTree::drain_improvements`]).
//! Post-processing a path and scoring it exactly costs far more than a search step, so a pair is looked at
//! only when its search cost has itself dropped below `(1 - eta_a)` of the search cost it had when the
//! reference was set (the same test in the path layer's own currency); its best path is then post-processed
//! and scored exactly, and eq. (2) is decided on that exact cost, which is also what enters the next task
//! problem. The paper has no such gate (`ALGORITHMS.md` section 7); [`AnytimeMonitor::set_search_gate`] turns
//! it off, and `docs/PERFORMANCE.md` ("Anytime search-cost gate") measures cost and time with and without it.

use tpp_geom::Real;

use crate::base::PathLayer;
use crate::mission::PairPaths;

/// A pair whose exact cost dropped below its eq. (2) bound.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trigger {
    /// The lower landmark of the pair.
    pub a: usize,
    /// The higher landmark.
    pub b: usize,
    /// The reference `c_p` (the cost the last task plan used).
    pub reference: Real,
    /// The bound `(1 - eta_a) c_p`.
    pub bound: Real,
    /// The new exact cost.
    pub cost: Real,
}

/// The references of eq. (2) for every pair of landmarks.
#[derive(Clone, Debug, PartialEq)]
pub struct AnytimeMonitor {
    n: usize,
    eta_a: Real,
    reference: Vec<Real>,
    /// The path layer's search cost of each pair when the reference was set.
    search_reference: Vec<Real>,
    /// The search-cost gate (module docs); on by default, off only to measure it (`docs/PERFORMANCE.md`).
    search_gate: bool,
}

impl AnytimeMonitor {
    /// References set to the costs of `pairs` (the costs the first task plan used) and the search costs of
    /// `layer`, threshold `eta_a`.
    pub fn new(pairs: &PairPaths, layer: &mut PathLayer, eta_a: Real) -> Self {
        let n = pairs.len();
        let mut m = Self {
            n,
            eta_a,
            reference: vec![Real::INFINITY; n * n],
            search_reference: vec![Real::INFINITY; n * n],
            search_gate: true,
        };
        m.reset(pairs, layer);
        m
    }

    /// Sets every reference to the cost in `pairs` (and the search references to `layer`'s): call it after
    /// every task plan.
    pub fn reset(&mut self, pairs: &PairPaths, layer: &mut PathLayer) {
        let n = self.n;
        for a in 0..n {
            for b in 0..n {
                self.reference[a * n + b] = pairs.cost(a, b);
            }
        }
        self.search_reference.iter_mut().for_each(|c| *c = Real::INFINITY);
        for pc in layer.planner.best_costs() {
            let (a, b) = (pc.pair.0.index(), pc.pair.1.index());
            if a < n && b < n {
                let c = pc.cost.unwrap_or(Real::INFINITY);
                self.search_reference[a * n + b] = c;
                self.search_reference[b * n + a] = c;
            }
        }
    }

    /// Turns the search-cost gate on (the default) or off: off, every improved pair is post-processed and
    /// scored exactly on every look, as eq. (2) alone would have it (`ALGORITHMS.md` section 7).
    pub fn set_search_gate(&mut self, on: bool) {
        self.search_gate = on;
    }

    /// The reference `c_p` of pair `(a, b)`.
    pub fn reference(&self, a: usize, b: usize) -> Real {
        self.reference.get(a * self.n + b).copied().unwrap_or(Real::INFINITY)
    }

    /// The bound `C_s^+ = (1 - eta_a) c_p` of pair `(a, b)` (eq. 2).
    pub fn bound(&self, a: usize, b: usize) -> Real {
        (1.0 - self.eta_a) * self.reference(a, b)
    }

    /// True when `cost` improves pair `(a, b)` enough to call the task planner (eq. 2).
    pub fn triggers(&self, a: usize, b: usize, cost: Real) -> bool {
        cost.is_finite() && cost < self.bound(a, b)
    }

    /// Looks at the path layer's improvements since the last look: each improved pair of world landmarks
    /// gets its best path scored exactly and, when cheaper, stored in `pairs`. Returns the pairs that
    /// trigger eq. (2), in pair order.
    pub fn look(&self, layer: &mut PathLayer, pairs: &mut PairPaths) -> Vec<Trigger> {
        let n = self.n;
        let keep = 1.0 - self.eta_a;
        let improved: Vec<(usize, usize)> = layer
            .planner
            .drain_improvements()
            .into_iter()
            .map(|imp| (imp.pair.0.index(), imp.pair.1.index(), imp.new))
            .filter(|&(a, b, search)| {
                a < n && b < n && (!self.search_gate || search < keep * self.search_reference[a * n + b])
            })
            .map(|(a, b, _)| (a, b))
            .collect();
        let mut triggers = Vec::new();
        for (a, b) in improved {
            let Some(path) = layer.pair_path(a, b) else {
                continue;
            };
            if path.cost >= pairs.cost(a, b) {
                continue;
            }
            let cost = path.cost;
            pairs.set(a, b, Some(path));
            if self.triggers(a, b, cost) {
                triggers.push(Trigger {
                    a,
                    b,
                    reference: self.reference(a, b),
                    bound: self.bound(a, b),
                    cost,
                });
            }
        }
        triggers
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tpp_geom::{point, Bounds, CostParams, Space};
    use tpp_trrt::PlannedPath;

    #[test]
    fn eq2_bound_and_first_connections() {
        let space = Space::new(
            Bounds::new(point(0.0, 0.0), point(20.0, 20.0)),
            0.5,
            CostParams::default(),
        );
        let mut pairs = PairPaths::new(3);
        pairs.set(
            0,
            1,
            PlannedPath::score(vec![point(2.0, 2.0), point(12.0, 2.0)], &space),
        );
        let world = tpp_geom::parse_world(
            "[bounds]\nmin = [0.0, 0.0]\nmax = [20.0, 20.0]\n[[landmarks]]\nname = \"a\"\nat = [2.0, 2.0]\n\
             [[landmarks]]\nname = \"b\"\nat = [12.0, 2.0]\n[[landmarks]]\nname = \"c\"\nat = [2.0, 12.0]\n\
             [mission]\nstart = \"a\"\n",
            std::path::Path::new("three.toml"),
        )
        .unwrap();
        let mut layer = PathLayer::new(&world, 1).unwrap();
        let m = AnytimeMonitor::new(&pairs, &mut layer, 0.03);
        let c = pairs.cost(0, 1);
        assert_eq!(m.reference(1, 0), c);
        assert_eq!(m.bound(0, 1), 0.97 * c);
        assert!(!m.triggers(0, 1, 0.98 * c));
        assert!(m.triggers(0, 1, 0.96 * c));
        // An unconnected pair triggers on any finite cost, never on an infinite one.
        assert!(m.triggers(0, 2, 1e9));
        assert!(!m.triggers(0, 2, Real::INFINITY));
    }
}
