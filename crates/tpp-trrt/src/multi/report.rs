//! What a [`MultiTree`] reports: pair costs, the stream of improvements, best paths; the reaction to a
//! changed space; and the forest's invariant checker.

use tpp_geom::{CostSpace, Point, Real, Space};

use super::pairs::{Components, Improvement, LandmarkId, PairCost, PairPath};
use super::MultiTree;
use crate::path::{joined_path_points, optimize_path, PlannedPath};
use crate::tree::validate::costs_agree;
use crate::tree::TreeDefect;

/// A broken invariant of a [`MultiTree`], found by [`MultiTree::validate`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ForestDefect {
    /// One tree is malformed.
    #[error("tree {tree}: {defect}")]
    Tree {
        /// The landmark whose tree it is.
        tree: usize,
        /// What is wrong.
        defect: TreeDefect,
    },
    /// A link names a vertex that does not exist or is invalid, or its segment's cost is not the stored one.
    #[error("pair ({lo}, {hi}): link {link} is broken: {why}")]
    Link {
        /// Lower landmark.
        lo: usize,
        /// Higher landmark.
        hi: usize,
        /// Index of the link in the pair's list.
        link: usize,
        /// What is wrong.
        why: String,
    },
    /// A pair's cached best is below every link, or names the wrong link.
    #[error("pair ({lo}, {hi}): cached best {cached} but the links give {actual}")]
    PairCost {
        /// Lower landmark.
        lo: usize,
        /// Higher landmark.
        hi: usize,
        /// The cached best cost.
        cached: Real,
        /// The minimum over links with current vertex costs.
        actual: Real,
    },
    /// The tracked connectivity disagrees with the pairs' costs.
    #[error("connectivity is tracked as {tracked} but the finite pairs say {actual}")]
    Connectivity {
        /// What the planner tracks.
        tracked: bool,
        /// What the pairs imply.
        actual: bool,
    },
}

/// A pair's raw tree path with its search cost, as [`MultiTree::search_path`] returns it.
#[derive(Clone, Debug, PartialEq)]
pub struct SearchPath {
    /// Root of the first landmark's tree ... link ... root of the second's.
    pub points: Vec<Point>,
    /// `g_i(u) + c(u, v) + g_j(v)` in the search space.
    pub cost: Real,
}

impl MultiTree {
    /// Recomputes the cost of every pair whose trees changed a cost since the last look, pruning links far
    /// above the best. Queries call it; a caller never needs to, except to bound work between queries.
    pub fn refresh(&mut self) {
        let (keep, cap) = (self.config.link_keep_factor, self.config.links_per_pair);
        for pair in &mut self.pairs {
            let (lo, hi) = (&self.trees[pair.lo].tree, &self.trees[pair.hi].tree);
            let epochs = (lo.cost_epoch(), hi.cost_epoch());
            if epochs == pair.epochs && pair.best_link.is_some() {
                continue;
            }
            if pair.links.is_empty() {
                pair.epochs = epochs;
                continue;
            }
            pair.recompute(|v| lo.cost(v), |v| hi.cost(v), keep, cap, true);
            pair.epochs = epochs;
        }
    }

    /// Every pair's best search cost, pairs in order (0, 1), (0, 2), ..., (1, 2), ...; never rising from one
    /// call to the next while the space does not change.
    pub fn best_costs(&mut self) -> Vec<PairCost> {
        self.refresh();
        self.ordered_slots()
            .map(|s| {
                let p = &self.pairs[s];
                PairCost {
                    pair: p.key(),
                    cost: p.best.is_finite().then_some(p.best),
                }
            })
            .collect()
    }

    /// The best search cost of pair `(a, b)` (either order). Panics when `a == b` or either is out of range.
    pub fn pair_cost(&mut self, a: LandmarkId, b: LandmarkId) -> Option<Real> {
        self.refresh();
        let best = self.pairs[self.pair_slot(a, b)].best;
        best.is_finite().then_some(best)
    }

    /// The drops of pair costs since the last call, one per improved pair in pair order, `old` being the cost
    /// at the last call (`+inf` for a first connection).
    pub fn drain_improvements(&mut self) -> Vec<Improvement> {
        self.refresh();
        let mut out = Vec::new();
        for s in self.ordered_slots().collect::<Vec<_>>() {
            let p = &mut self.pairs[s];
            if p.best < p.reported {
                out.push(Improvement {
                    pair: p.key(),
                    old: p.reported,
                    new: p.best,
                });
                p.reported = p.best;
            }
        }
        out
    }

    /// The raw tree path of pair `(a, b)` from `a`'s root to `b`'s, with its search cost; `None` when not
    /// connected. Panics when `a == b` or either is out of range.
    pub fn search_path(&mut self, a: LandmarkId, b: LandmarkId) -> Option<SearchPath> {
        self.refresh();
        self.search_path_fresh(a, b)
    }

    /// Every pair's raw tree path ([`MultiTree::search_path`]), pairs in the order of
    /// [`MultiTree::best_costs`], after one refresh: `O(pairs)` work where asking pair by pair refreshes
    /// every pair each time.
    pub fn search_paths(&mut self) -> Vec<(LandmarkId, LandmarkId, Option<SearchPath>)> {
        self.refresh();
        let keys: Vec<(LandmarkId, LandmarkId)> = self.ordered_slots().map(|s| self.pairs[s].key()).collect();
        keys.into_iter()
            .map(|(a, b)| (a, b, self.search_path_fresh(a, b)))
            .collect()
    }

    /// [`MultiTree::search_path`] without the refresh (the caller just did it).
    fn search_path_fresh(&self, a: LandmarkId, b: LandmarkId) -> Option<SearchPath> {
        let mut path = self.start_path(self.pair_slot(a, b))?;
        if a.index() > b.index() {
            path.points.reverse();
        }
        Some(path)
    }

    /// The raw path that pair slot `s`'s post-processing starts from, lower landmark first: its roadmap
    /// route where that is cheaper (`super::roadmap`), else its best link's tree path.
    pub(super) fn start_path(&self, s: usize) -> Option<SearchPath> {
        let p = &self.pairs[s];
        if p.via_cheaper() {
            return p.via.clone();
        }
        let link = p.links[p.best_link?];
        let points = joined_path_points(&self.trees[p.lo].tree, link.u, &self.trees[p.hi].tree, link.v);
        Some(SearchPath { points, cost: p.best })
    }

    /// True when pair slot `s` has a post-processed path up to date with its start cost (or no path at
    /// all to start from).
    pub(super) fn slot_current(&self, s: usize) -> bool {
        let cost = self.pairs[s].start_cost();
        !cost.is_finite() || cost >= self.pairs[s].path_search_cost * (1.0 - self.config.path.reoptimize_gain)
    }

    /// Every pair's best path (pairs in the order of [`MultiTree::best_costs`]), each from the lower
    /// landmark to the higher: the best tree path, post-processed ([`crate::path::optimize_path`]) and scored
    /// with the exact space `exact`. A pair's path is recomputed only when its search cost dropped, and
    /// replaced only by a cheaper one, so reported costs never rise while the space does not change.
    pub fn best_paths(&mut self, exact: &Space) -> Vec<PairPath> {
        self.refresh();
        let slots: Vec<usize> = self.ordered_slots().collect();
        for &s in &slots {
            self.update_path(s, exact);
        }
        slots
            .iter()
            .map(|&s| PairPath {
                pair: self.pairs[s].key(),
                path: self.pairs[s].path.clone(),
            })
            .collect()
    }

    /// The best path of pair `(a, b)`, running from `a` to `b`; see [`MultiTree::best_paths`]. Panics when
    /// `a == b` or either is out of range.
    pub fn best_path(&mut self, a: LandmarkId, b: LandmarkId, exact: &Space) -> Option<PlannedPath> {
        self.refresh();
        let s = self.pair_slot(a, b);
        self.update_path(s, exact);
        let mut path = self.pairs[s].path.clone()?;
        if a.index() > b.index() {
            path.points.reverse();
        }
        Some(path)
    }

    fn update_path(&mut self, s: usize, exact: &Space) {
        // The first path, or a search cost down by the configured gain since the last post-processing.
        if self.slot_current(s) {
            return;
        }
        let Some(raw) = self.start_path(s) else {
            return;
        };
        let candidate = PlannedPath::score(optimize_path(&raw.points, exact, &self.config.path), exact);
        let p = &mut self.pairs[s];
        p.path_search_cost = raw.cost;
        if let Some(c) = candidate {
            if p.path.as_ref().is_none_or(|old| c.cost < old.cost) {
                p.path = Some(c);
            }
        }
    }

    /// Tells the planner that the space changed (obstacles added or removed) and its trees were repaired:
    /// links to invalidated vertices are dropped, every other link's cost is recomputed in `space` (`+inf`
    /// where now blocked), every pair's cost is recomputed
    /// (and may rise), kept paths are re-scored in `exact` (dropped where no longer valid; a valid one is not
    /// post-processed again until its pair's search cost drops), and connectivity is rebuilt. The improvement
    /// stream continues from the new costs.
    pub fn space_changed(&mut self, space: &impl CostSpace, exact: &Space) {
        let (keep, cap) = (self.config.link_keep_factor, self.config.links_per_pair);
        for pair in &mut self.pairs {
            let (lo, hi) = (&self.trees[pair.lo].tree, &self.trees[pair.hi].tree);
            // A link to a vertex that is gone (invalid) can never carry a path again: drop it.
            pair.links
                .retain(|l| lo.contains(l.u) && hi.contains(l.v) && lo.is_valid(l.u) && hi.is_valid(l.v));
            for link in &mut pair.links {
                link.cost = space.motion_cost(lo.point(link.u), hi.point(link.v));
            }
            pair.recompute(|v| lo.cost(v), |v| hi.cost(v), keep, cap, false);
            pair.epochs = (lo.cost_epoch(), hi.cost_epoch());
            pair.reported = pair.reported.max(pair.best);
            // A roadmap route may cross what changed; the next refresh of the roadmap finds them anew.
            pair.via = None;
            pair.path = pair.path.take().and_then(|old| PlannedPath::score(old.points, exact));
            // A kept path still valid stays current (post-processed again only when the search cost drops).
            if pair.path.is_none() {
                pair.path_search_cost = Real::INFINITY;
            }
        }
        // Guides may cross what changed; the next recomputation makes them anew.
        self.guides.iter_mut().for_each(Vec::clear);
        let joined: Vec<(usize, usize)> = self
            .pairs
            .iter()
            .filter(|p| p.best.is_finite())
            .map(|p| (p.lo, p.hi))
            .collect();
        self.connected_pairs = joined.len();
        self.components = Components::from_pairs(self.trees.len(), joined.into_iter());
        if !self.components.connected() {
            self.iterations_to_connected = None;
        } else if self.iterations_to_connected.is_none() {
            self.iterations_to_connected = Some(self.iterations);
        }
    }

    /// The pair slots in lexicographic pair order.
    fn ordered_slots(&self) -> impl Iterator<Item = usize> + '_ {
        let m = self.trees.len();
        (0..m).flat_map(move |i| (i + 1..m).map(move |j| super::pairs::slot(i, j)))
    }

    /// Checks every tree ([`crate::Tree::validate`] against `space`), every link (vertices valid, segment
    /// cost equal to `space.motion_cost`), every pair's cached cost (achieved by its best link, never below
    /// the links' minimum) and the tracked connectivity.
    pub fn validate(&self, space: &impl CostSpace) -> Result<(), ForestDefect> {
        for (i, t) in self.trees.iter().enumerate() {
            t.tree
                .validate(space)
                .map_err(|defect| ForestDefect::Tree { tree: i, defect })?;
        }
        for pair in &self.pairs {
            let (lo, hi) = (&self.trees[pair.lo].tree, &self.trees[pair.hi].tree);
            let mut actual = Real::INFINITY;
            for (k, l) in pair.links.iter().enumerate() {
                let broken = |why: String| ForestDefect::Link {
                    lo: pair.lo,
                    hi: pair.hi,
                    link: k,
                    why,
                };
                if !lo.contains(l.u) || !hi.contains(l.v) || !lo.is_valid(l.u) || !hi.is_valid(l.v) {
                    return Err(broken("an end vertex is missing or invalid".into()));
                }
                let c = space.motion_cost(lo.point(l.u), hi.point(l.v));
                if !costs_agree(l.cost, c) {
                    return Err(broken(format!("stored cost {} but the space gives {c}", l.cost)));
                }
                actual = actual.min(lo.cost(l.u) + l.cost + hi.cost(l.v));
            }
            let cached_ok = match pair.best_link {
                Some(k) => k < pair.links.len() && actual <= pair.best + 1e-9 * pair.best.abs().max(1.0),
                None => !pair.best.is_finite(),
            };
            if !cached_ok {
                return Err(ForestDefect::PairCost {
                    lo: pair.lo,
                    hi: pair.hi,
                    cached: pair.best,
                    actual,
                });
            }
        }
        let joined: Vec<(usize, usize)> = self
            .pairs
            .iter()
            .filter(|p| p.best.is_finite())
            .map(|p| (p.lo, p.hi))
            .collect();
        let actual = Components::from_pairs(self.trees.len(), joined.into_iter()).connected();
        if actual != self.is_connected() || actual != self.iterations_to_connected.is_some() {
            return Err(ForestDefect::Connectivity {
                tracked: self.is_connected(),
                actual,
            });
        }
        Ok(())
    }
}
