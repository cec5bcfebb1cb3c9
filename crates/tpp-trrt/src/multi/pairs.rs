//! Bookkeeping of the multi-tree per landmark pair: links, the best connection, the best exact path, and the
//! connectivity of the landmark graph.
//!
//! A *link* joins a vertex `u` of the lower-numbered tree to a vertex `v` of the higher one over a valid
//! segment of search cost `c`. The pair's cost is `best(i, j) = min over links of g_i(u) + c + g_j(v)`. RRT*
//! rewiring lowers `g` values without touching links, so the minimum is recomputed lazily, only for pairs
//! whose trees changed a cost since the last look (each tree has a cost epoch).

/// A landmark of a [`crate::MultiTree`]: its position in the list the planner was built with (for world
/// landmarks given in file order, its index in `World::landmarks`). The one landmark id of the workspace.
pub use tpp_geom::LandmarkId;
use tpp_geom::Real;

use super::report::SearchPath;
use crate::path::PlannedPath;
use crate::tree::VertexId;

/// A connection between two trees: vertex `u` of the lower-numbered tree, vertex `v` of the higher one, and
/// the search cost of the segment `u`-`v`.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Link {
    /// Vertex of the lower-numbered tree of the pair.
    pub u: VertexId,
    /// Vertex of the higher-numbered tree.
    pub v: VertexId,
    /// Search cost of the segment (`+inf` once blocked).
    pub cost: Real,
}

/// A drop of a pair's best search cost, as [`crate::MultiTree::drain_improvements`] reports it.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Improvement {
    /// The pair, lower index first.
    pub pair: (LandmarkId, LandmarkId),
    /// The cost at the previous report (`+inf` for a first connection).
    pub old: Real,
    /// The cost now.
    pub new: Real,
}

/// A pair's best search cost, as [`crate::MultiTree::best_costs`] reports it.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct PairCost {
    /// The pair, lower index first.
    pub pair: (LandmarkId, LandmarkId),
    /// Best search cost, `None` when the trees are not connected.
    pub cost: Option<Real>,
}

/// A pair's best path, as [`crate::MultiTree::best_paths`] reports it.
#[derive(Clone, Debug, PartialEq)]
pub struct PairPath {
    /// The pair, lower index first; the path runs from the first to the second.
    pub pair: (LandmarkId, LandmarkId),
    /// The best path found, post-processed and scored exactly; `None` when none was found.
    pub path: Option<PlannedPath>,
}

/// The cost of a path through a link: `g_lo(u) + c + g_hi(v)`, always summed in this order so that a cost
/// computed when the link is made equals, bit for bit, the one recomputed later from the same values.
#[inline]
pub(crate) fn link_value(g_lo: Real, c: Real, g_hi: Real) -> Real {
    g_lo + c + g_hi
}

/// The slot of pair `(i, j)`, `i < j`, in a triangular table that grows by appending when a tree is added.
#[inline]
pub(crate) fn slot(i: usize, j: usize) -> usize {
    debug_assert!(i < j);
    j * (j - 1) / 2 + i
}

/// The state of one landmark pair.
#[derive(Clone, Debug)]
pub(crate) struct Pair {
    pub(crate) lo: usize,
    pub(crate) hi: usize,
    pub(crate) links: Vec<Link>,
    /// Best search cost: exact as of the last refresh or link, an upper bound in between.
    pub(crate) best: Real,
    /// Index into `links` of the link achieving `best`.
    pub(crate) best_link: Option<usize>,
    /// Cost epochs of the two trees at the last refresh.
    pub(crate) epochs: (u64, u64),
    /// `best` at the last drain of improvements.
    pub(crate) reported: Real,
    /// The best exact path found so far.
    pub(crate) path: Option<PlannedPath>,
    /// The search cost the pair's path started from when `path` was last recomputed.
    pub(crate) path_search_cost: Real,
    /// A roadmap route through other trees cheaper than `best` (`super::roadmap`), if one was found.
    pub(crate) via: Option<SearchPath>,
}

impl Pair {
    pub(crate) fn new(lo: usize, hi: usize) -> Self {
        Self {
            lo,
            hi,
            links: Vec::new(),
            best: Real::INFINITY,
            best_link: None,
            epochs: (0, 0),
            reported: Real::INFINITY,
            path: None,
            path_search_cost: Real::INFINITY,
            via: None,
        }
    }

    /// True when the pair's roadmap route is cheaper than its direct connection.
    pub(crate) fn via_cheaper(&self) -> bool {
        self.via.as_ref().is_some_and(|r| r.cost < self.best)
    }

    /// The search cost a path of this pair starts from: the cheaper of the direct connection and the
    /// roadmap route (`+inf` when neither exists).
    pub(crate) fn start_cost(&self) -> Real {
        match (&self.via, self.best_link) {
            (Some(r), _) if self.via_cheaper() => r.cost,
            (_, Some(_)) => self.best,
            _ => Real::INFINITY,
        }
    }

    pub(crate) fn key(&self) -> (LandmarkId, LandmarkId) {
        (LandmarkId::from_index(self.lo), LandmarkId::from_index(self.hi))
    }

    /// Recomputes `best` from the links with current vertex costs. With `prune`, drops links costing more than
    /// `keep_factor * best` and keeps at most `max_links`, the cheapest (ties by position); nothing is dropped
    /// while `best` is infinite, and the best link is never dropped.
    pub(crate) fn recompute(
        &mut self,
        cost_lo: impl Fn(VertexId) -> Real,
        cost_hi: impl Fn(VertexId) -> Real,
        keep_factor: Real,
        max_links: usize,
        prune: bool,
    ) {
        let value = |l: &Link| link_value(cost_lo(l.u), l.cost, cost_hi(l.v));
        let best = self.links.iter().map(value).fold(Real::INFINITY, Real::min);
        if prune && best.is_finite() {
            let limit = keep_factor * best;
            self.links.retain(|l| value(l) <= limit);
            if self.links.len() > max_links {
                let mut ranked: Vec<(Real, usize)> = self.links.iter().map(value).zip(0..).collect();
                ranked.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
                let mut keep: Vec<usize> = ranked[..max_links.max(1)].iter().map(|&(_, k)| k).collect();
                keep.sort_unstable();
                let kept: Vec<Link> = keep.into_iter().map(|k| self.links[k]).collect();
                self.links = kept;
            }
        }
        self.best = best;
        self.best_link = self
            .links
            .iter()
            .position(|l| value(l) == best)
            .filter(|_| best.is_finite());
    }
}

/// Union-find over landmarks, for the connectivity of the graph of finite pairs.
#[derive(Clone, Debug, Default)]
pub(crate) struct Components {
    parent: Vec<usize>,
    count: usize,
}

impl Components {
    pub(crate) fn add(&mut self) {
        self.parent.push(self.parent.len());
        self.count += 1;
    }

    pub(crate) fn find(&mut self, mut a: usize) -> usize {
        while self.parent[a] != a {
            self.parent[a] = self.parent[self.parent[a]];
            a = self.parent[a];
        }
        a
    }

    pub(crate) fn union(&mut self, a: usize, b: usize) {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra != rb {
            // The smaller root wins, so the structure does not depend on call order beyond the unions made.
            let (lo, hi) = if ra < rb { (ra, rb) } else { (rb, ra) };
            self.parent[hi] = lo;
            self.count -= 1;
        }
    }

    /// True when every landmark is in one component (also for zero or one landmark).
    pub(crate) fn connected(&self) -> bool {
        self.count <= 1
    }

    /// Components rebuilt from scratch over `n` landmarks and the given joined pairs.
    pub(crate) fn from_pairs(n: usize, joined: impl Iterator<Item = (usize, usize)>) -> Self {
        let mut c = Self::default();
        for _ in 0..n {
            c.add();
        }
        for (a, b) in joined {
            c.union(a, b);
        }
        c
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slots_are_dense_and_grow_by_appending() {
        let mut seen = Vec::new();
        for j in 1..6 {
            for i in 0..j {
                seen.push(slot(i, j));
            }
        }
        assert_eq!(seen, (0..15).collect::<Vec<_>>());
    }

    #[test]
    fn components_count() {
        let mut c = Components::from_pairs(4, [(0, 1), (2, 3)].into_iter());
        assert!(!c.connected());
        c.union(1, 3);
        assert!(c.connected());
        assert!(Components::from_pairs(1, std::iter::empty()).connected());
        assert!(Components::from_pairs(0, std::iter::empty()).connected());
    }

    #[test]
    fn recompute_takes_the_minimum_and_prunes() {
        let mut p = Pair::new(0, 1);
        p.links = vec![
            Link {
                u: VertexId(1),
                v: VertexId(1),
                cost: 5.0,
            },
            Link {
                u: VertexId(2),
                v: VertexId(2),
                cost: 1.0,
            },
            Link {
                u: VertexId(3),
                v: VertexId(3),
                cost: 2.0,
            },
        ];
        let mut q = p.clone();
        p.recompute(|v| v.0 as Real, |_| 0.0, 1.25, 10, true);
        // Values 6, 3, 5: best 3, limit 3.75 keeps only the second.
        assert_eq!(p.best, 3.0);
        assert_eq!(p.links.len(), 1);
        assert_eq!(p.best_link, Some(0));
        // A generous factor keeps all three, the cap the cheapest two, in their order.
        q.recompute(|v| v.0 as Real, |_| 0.0, 10.0, 2, true);
        assert_eq!(q.links.iter().map(|l| l.cost).collect::<Vec<_>>(), vec![1.0, 2.0]);
        assert_eq!(q.best_link, Some(0));
    }
}
