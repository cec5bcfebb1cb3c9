//! Re-running the link search of pairs after their trees were repaired (global re-planning in
//! `tpp-dynamic`), and the connection search it shares with growth ([`connection`]). The pairs of one call
//! are searched side by side on rayon's pool (each pair reads only its two trees), then their links are
//! applied in the order given, so the result is the one a pair-by-pair loop gives, with any number of
//! threads.

use std::collections::BinaryHeap;

use rayon::prelude::*;
use tpp_geom::cost::segment_cost_below;
use tpp_geom::{CostSpace, Point, Real};

use super::pairs::{link_value, Link};
use super::MultiTree;
use crate::config::{Config, NeighbourRule};
use crate::tree::{Tree, VertexId};
use crate::LandmarkId;

/// Scratch buffers of a connection search: the near set and the pruned candidates.
#[derive(Clone, Debug, Default)]
pub(super) struct Scratch {
    /// (distance, vertex) of the near set.
    pub(super) near: Vec<(Real, u32)>,
    /// (lower bound, cost to come, vertex) of the candidates.
    pub(super) candidates: Vec<(Real, Real, u32)>,
}

/// The vertex `u` of `tree` near `p` minimising `g(u) + c(p, u) < limit` over a valid segment, as
/// (u, c, g(u) + c); `w_b` is the cost's distance weight.
pub(super) fn connection(
    tree: &Tree,
    config: &Config,
    scratch: &mut Scratch,
    p: Point,
    (w_b, limit): (Real, Real),
    space: &impl CostSpace,
) -> Option<(VertexId, Real, Real)> {
    let Scratch { near, candidates } = scratch;
    near.clear();
    let n = tree.valid_count();
    match config.neighbours {
        NeighbourRule::Radius => tree.within_approx(p, config.rewire_radius(n), near),
        NeighbourRule::KNearest => {
            tree.k_nearest_raw(p, config.rewire_k(n), near);
            let eta = config.step_size;
            near.retain(|&(d, _)| d <= eta);
        }
    }
    candidates.clear();
    let slack = tree.query_slack(p, config.step_size);
    for &(d, u) in near.iter() {
        let g = tree.cost(VertexId(u));
        let lower_bound = g + w_b * (d - slack).max(0.0);
        if g.is_finite() && lower_bound < limit {
            candidates.push((lower_bound, g, u));
        }
    }
    candidates.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.2.cmp(&b.2)));
    let mut best: Option<(VertexId, Real, Real)> = None;
    let mut bound = limit;
    for &(lower_bound, g, u) in candidates.iter() {
        if lower_bound >= bound {
            break;
        }
        let q = tree.point(VertexId(u));
        let c = segment_cost_below(space, p, q, bound - g);
        if g + c < bound && space.segment_valid(p, q) {
            bound = g + c;
            best = Some((VertexId(u), c, g + c));
        }
    }
    best
}

impl MultiTree {
    /// Re-runs the link search of pair `(a, b)` after its trees were repaired (global re-planning in
    /// `tpp-dynamic`): every valid vertex of the smaller tree with a finite cost looks for a connection into
    /// the other tree exactly as a newly grown vertex does, and the pair's cost and the connectivity follow.
    /// Returns the links made. Panics when `a == b` or either is out of range.
    pub fn relink_pair(&mut self, a: LandmarkId, b: LandmarkId, space: &impl CostSpace) -> usize {
        self.relink_pairs(&[(a, b)], space)
    }

    /// [`MultiTree::relink_pair`] for every pair of `pairs`, searched side by side on rayon's pool and
    /// applied in order: the same result as relinking them one after the other. Returns the links made.
    /// Panics when a pair names one landmark twice or one out of range.
    pub fn relink_pairs(&mut self, pairs: &[(LandmarkId, LandmarkId)], space: &impl CostSpace) -> usize {
        let slots: Vec<(usize, usize, usize)> = pairs
            .iter()
            .map(|&(a, b)| (self.pair_slot(a, b), a.index().min(b.index()), a.index().max(b.index())))
            .collect();
        let found: Vec<Vec<Link>> = slots
            .par_iter()
            .map(|&(s, lo, hi)| self.search_links(s, lo, hi, space))
            .collect();
        let mut made = 0;
        for (links, &(s, lo, hi)) in found.into_iter().zip(&slots) {
            made += links.len();
            let (t_lo, t_hi) = (&self.trees[lo].tree, &self.trees[hi].tree);
            let (keep, cap) = (self.config.link_keep_factor, self.config.links_per_pair);
            let pair = &mut self.pairs[s];
            pair.links.extend(links);
            // The pair's best cost and link follow from its links.
            pair.recompute(|x| t_lo.cost(x), |x| t_hi.cost(x), keep, cap, true);
            pair.epochs = (t_lo.cost_epoch(), t_hi.cost_epoch());
            if pair.best.is_finite() {
                self.components.union(lo, hi);
                if self.components.connected() && self.iterations_to_connected.is_none() {
                    self.iterations_to_connected = Some(self.iterations);
                }
            }
        }
        self.connected_pairs = self.pairs.iter().filter(|p| p.best.is_finite()).count();
        made
    }

    /// The link search of the pair in slot `s` (trees `lo < hi`), reading the trees only: the valid
    /// vertices of the smaller tree with a finite cost, cheapest lower bound `g(v) + w_b |v - root|` first,
    /// each connected into the other tree below the bound a kept link must beat (`keep_factor` times the
    /// pair's best cost, and the [`Config::links_per_pair`]-th cheapest link so far, the pair's own links
    /// included), until the lower bounds reach it. The links are returned in vertex order. Every link that
    /// [`super::pairs::Pair::recompute`]'s pruning keeps is found, with the same connection, as a search
    /// over every vertex in id order finds it, so the pair's links after the pruning are the same.
    fn search_links(&self, s: usize, lo: usize, hi: usize, space: &impl CostSpace) -> Vec<Link> {
        let (small, other) = if self.trees[lo].tree.valid_count() <= self.trees[hi].tree.valid_count() {
            (lo, hi)
        } else {
            (hi, lo)
        };
        let w_b = space.cost_params().w_b;
        let (t_small, t_other) = (&self.trees[small].tree, &self.trees[other].tree);
        let root_other = t_other.point(VertexId::ROOT);
        let mut order: Vec<(Real, u32)> = (0..t_small.len() as u32)
            .map(VertexId)
            .filter(|&v| t_small.is_valid(v) && t_small.cost(v).is_finite())
            .map(|v| (t_small.cost(v) + w_b * (t_small.point(v) - root_other).norm(), v.0))
            .collect();
        order.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let (t_lo, t_hi) = (&self.trees[lo].tree, &self.trees[hi].tree);
        let mut kept = Cheapest::new(self.config.links_per_pair);
        for l in &self.pairs[s].links {
            kept.push(link_value(t_lo.cost(l.u), l.cost, t_hi.cost(l.v)));
        }
        let mut links = Vec::new();
        let mut scratch = Scratch::default();
        for &(lower_bound, k) in &order {
            let bound = kept.bound(self.config.link_keep_factor);
            if lower_bound >= bound {
                break;
            }
            let v = VertexId(k);
            let g_v = t_small.cost(v);
            let p = t_small.point(v);
            let Some((u, c, value)) = connection(t_other, &self.config, &mut scratch, p, (w_b, bound - g_v), space)
            else {
                continue;
            };
            kept.push(g_v + value);
            links.push(if small < other {
                Link { u: v, v: u, cost: c }
            } else {
                Link { u, v, cost: c }
            });
        }
        links.sort_unstable_by_key(|l| if small < other { l.u.0 } else { l.v.0 });
        links
    }
}

/// The cheapest link values seen, at most `cap` of them, and the best: what a new link must beat to survive
/// the pruning of [`super::pairs::Pair::recompute`].
struct Cheapest {
    cap: usize,
    best: Real,
    /// The `cap` cheapest finite values as bit patterns (non-negative, so ordered as the values), largest on
    /// top.
    heap: BinaryHeap<u64>,
}

impl Cheapest {
    fn new(cap: usize) -> Self {
        Self {
            cap: cap.max(1),
            best: Real::INFINITY,
            heap: BinaryHeap::new(),
        }
    }

    fn push(&mut self, value: Real) {
        if !value.is_finite() || value < 0.0 {
            return;
        }
        self.best = self.best.min(value);
        self.heap.push(value.to_bits());
        if self.heap.len() > self.cap {
            self.heap.pop();
        }
    }

    /// `keep_factor * best`, or the `cap`-th cheapest value when lower (`+inf` before any link).
    fn bound(&self, keep_factor: Real) -> Real {
        let capped = match self.heap.peek() {
            Some(&top) if self.heap.len() >= self.cap => Real::from_bits(top),
            _ => Real::INFINITY,
        };
        (keep_factor * self.best).min(capped)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;
    use tpp_geom::Space;

    /// A grown forest of five trees round a disc, every pair's links then dropped (as after a change that
    /// blocked them all).
    fn unlinked() -> (MultiTree, Space) {
        let (space, landmarks) = crate::multi::tests::disc_world();
        let mut planner = MultiTree::new(Config::for_space(&space), &landmarks, &space).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for _ in 0..1_500 {
            planner.step(&space, &mut rng);
        }
        for pair in &mut planner.pairs {
            pair.links.clear();
            pair.best = Real::INFINITY;
            pair.best_link = None;
        }
        (planner, space)
    }

    #[test]
    fn side_by_side_relinks_as_one_after_the_other() {
        let (mut together, space) = unlinked();
        let mut one_by_one = together.clone();
        let l = LandmarkId::from_index;
        let pairs = [(l(0), l(1)), (l(3), l(2)), (l(0), l(4)), (l(1), l(3)), (l(4), l(2))];
        let made = together.relink_pairs(&pairs, &space);
        let made_one: usize = pairs.iter().map(|&(a, b)| one_by_one.relink_pair(a, b, &space)).sum();
        assert!(made > 0);
        assert_eq!(made, made_one);
        assert_eq!(together.best_costs(), one_by_one.best_costs());
        for (p, q) in together.pairs.iter().zip(&one_by_one.pairs) {
            assert_eq!(p.links, q.links);
            assert_eq!(p.best_link, q.best_link);
        }
        // The relinked pairs are connected again, the others stay unlinked.
        let costs = together.best_costs();
        let relinked = |c: &crate::PairCost| {
            pairs
                .iter()
                .any(|&(a, b)| (a.min(b), a.max(b)) == (c.pair.0.min(c.pair.1), c.pair.0.max(c.pair.1)))
        };
        assert!(costs.iter().filter(|c| relinked(c)).all(|c| c.cost.is_some()));
        assert!(costs.iter().filter(|c| !relinked(c)).all(|c| c.cost.is_none()));
    }

    /// Every vertex of the smaller tree, in id order, connected without a bound, then the pair pruned: what
    /// the bounded search must keep. Returns the links made before the pruning.
    fn exhaustive(planner: &mut MultiTree, lo: usize, hi: usize, space: &Space) -> usize {
        let s = super::super::pairs::slot(lo, hi);
        let (small, other) = if planner.trees[lo].tree.valid_count() <= planner.trees[hi].tree.valid_count() {
            (lo, hi)
        } else {
            (hi, lo)
        };
        let w_b = space.cost_params().w_b;
        let mut scratch = Scratch::default();
        let mut made = 0;
        let (t_small, t_other) = (&planner.trees[small].tree, &planner.trees[other].tree);
        for k in 0..t_small.len() as u32 {
            let v = VertexId(k);
            if !t_small.is_valid(v) || !t_small.cost(v).is_finite() {
                continue;
            }
            let found = connection(
                t_other,
                &planner.config,
                &mut scratch,
                t_small.point(v),
                (w_b, Real::INFINITY),
                space,
            );
            if let Some((u, c, _)) = found {
                let link = if small < other {
                    Link { u: v, v: u, cost: c }
                } else {
                    Link { u, v, cost: c }
                };
                planner.pairs[s].links.push(link);
                made += 1;
            }
        }
        let (t_lo, t_hi) = (&planner.trees[lo].tree, &planner.trees[hi].tree);
        let (keep, cap) = (planner.config.link_keep_factor, planner.config.links_per_pair);
        planner.pairs[s].recompute(|x| t_lo.cost(x), |x| t_hi.cost(x), keep, cap, true);
        made
    }

    #[test]
    fn the_bounded_search_keeps_what_an_exhaustive_one_keeps() {
        let (mut bounded, space) = unlinked();
        let mut reference = bounded.clone();
        let (mut compared, mut made_bounded, mut made_exhaustive) = (0, 0, 0);
        for (lo, hi) in [(0, 1), (2, 3), (0, 4), (1, 2)] {
            let made = bounded.relink_pair(LandmarkId::from_index(lo), LandmarkId::from_index(hi), &space);
            made_bounded += made;
            made_exhaustive += exhaustive(&mut reference, lo, hi, &space);
            let s = super::super::pairs::slot(lo, hi);
            let (b, r) = (&bounded.pairs[s], &reference.pairs[s]);
            assert_eq!(b.links, r.links, "pair ({lo}, {hi})");
            assert_eq!(b.best.to_bits(), r.best.to_bits());
            assert_eq!(b.best_link, r.best_link);
            assert!(made >= b.links.len());
            compared += usize::from(b.best.is_finite());
        }
        assert!(compared >= 3, "{compared}");
        // The bound pays: far fewer connections made than the exhaustive search's.
        assert!(
            2 * made_bounded < made_exhaustive,
            "{made_bounded} vs {made_exhaustive}"
        );
    }

    #[test]
    #[should_panic(expected = "bad pair")]
    fn a_pair_of_one_landmark_panics() {
        let (mut planner, space) = unlinked();
        planner.relink_pairs(&[(LandmarkId::from_index(1), LandmarkId::from_index(1))], &space);
    }
}
