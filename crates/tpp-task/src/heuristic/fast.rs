//! Local search at scale: 2-opt, Or-opt and segment exchange (Or-3opt) restricted to neighbour lists, driven by
//! a queue of nodes with don't-look bits, and chained with local double-bridge kicks.
//!
//! The full neighbourhoods of the `local` module cost O(m^2) (Or-opt, 2-opt) and O(m^3) (Or-3opt) per pass,
//! which is what kept 1,000 task landmarks from answering. Here every move must create at least one edge from a
//! node to one of its `K` nearest neighbours (Bentley 1992; Johnson and McGeoch 1997), so evaluating the moves
//! around one node costs O(K) (O(K^2) for the segment exchange). Applying a move costs O(m) (the route is an
//! array: positions and prefix sums are rebuilt), which is cheap next to the evaluations it saves.
//!
//! On asymmetric costs the segment moves use directed lists (the cheapest moves out of a node, and into it),
//! since a move that is cheap one way says little about the other on random costs.
//!
//! After a kick only the nodes at the kick's cut points are queued, so one kick costs about O(m) instead of a
//! full local search. All moves use directed costs, so asymmetric instances are handled as in `local`.

use rand::Rng;

use super::local::{tolerance, Prefix};
use super::ChaCha8Rng;
use crate::budget::Budget;
use crate::prepared::PathInstance;

/// Neighbours per node.
const K: usize = 10;
/// Longest segment a kick moves beyond [`WIDE_KICKS_UP_TO`] task landmarks. Short segments (8) left 200-landmark
/// routes stuck about 1% above LKH-3's; up to 50 nodes lets a kick undo a misplaced stretch of the route, and still
/// costs about O(m) per kick.
const KICK_SPAN: usize = 50;
/// The longest segment a kick moves up to [`WIDE_KICKS_UP_TO`] task landmarks. With threshold accepting
/// ([`SLACK`]) wider kicks helped there: on 16 problems of 200 landmarks a span of 100 instead of 50 took the
/// mean gap to LKH-3 from +0.032% to -0.014% (skewed), +0.023% to +0.020% (euclid) and +0.037% to +0.022%
/// (uniform); at 300 landmarks it cost time and ended higher on skewed problems.
const WIDE_KICK_SPAN: usize = 100;
/// The most task landmarks kicked with [`WIDE_KICK_SPAN`] (and given 45 kicks per node, not 40:
/// `heuristic::default_kicks`).
pub(crate) const WIDE_KICKS_UP_TO: usize = 200;

/// How far above the chain's current route a kicked result may be and still replace it, in mean edges of the
/// chain's first local optimum. With 0 (accept only results no worse) the chains settled for good after about
/// 1,000 kicks at 200 landmarks: ten times the kicks ended at the same cost on all of 3 skewed problems. On 16
/// problems of 200 landmarks each, 0.3 took the mean gap to LKH-3 from +0.20% to +0.05% (skewed) and from +0.12%
/// to +0.08% (euclid) at the same kicks and time; 0.1 changed little, 1 and 2 were worse.
const SLACK: f64 = 0.3;

/// A route under neighbour-list local search.
pub(crate) struct Search<'a> {
    inst: &'a PathInstance,
    /// `nb[v * K..][..K]`: the nodes nearest to `v` (by the cheaper direction), nearest first.
    nb: Vec<u32>,
    /// The same by the cost out of `v` and into `v`: the lists of directed moves (equal to `nb` when the
    /// interior costs are symmetric).
    nb_out: Vec<u32>,
    nb_in: Vec<u32>,
    route: Vec<u32>,
    pos: Vec<u32>,
    pre: Prefix,
    queued: Vec<bool>,
    queue: std::collections::VecDeque<u32>,
    /// Edge costs of the route: `edge_fwd[t]` the move from position `t` to `t + 1`, `edge_rev[t]` back.
    edge_fwd: Vec<f64>,
    edge_rev: Vec<f64>,
    /// Positions changed by the last move, `(lo, hi)` inclusive.
    changed: (usize, usize),
    /// Positions refreshed since the chain's last kick, inclusive (`lo > hi`: none).
    dirty: (usize, usize),
    /// The longest segment a kick moves: [`WIDE_KICK_SPAN`] up to [`WIDE_KICKS_UP_TO`] task landmarks, else
    /// [`KICK_SPAN`].
    span: usize,
}

impl<'a> Search<'a> {
    /// A search starting from `route` (`[0, ..., n - 1]`).
    pub(crate) fn new(inst: &'a PathInstance, route: Vec<u32>) -> Self {
        let n = inst.len();
        let nb = neighbour_lists(inst, |v, u| inst.cost(v, u).min(inst.cost(u, v)));
        let (nb_out, nb_in) = if crate::bnb::is_symmetric(inst) {
            (nb.clone(), nb.clone())
        } else {
            (
                neighbour_lists(inst, |v, u| inst.cost(v, u)),
                neighbour_lists(inst, |v, u| inst.cost(u, v)),
            )
        };
        let mut s = Self {
            inst,
            nb,
            nb_out,
            nb_in,
            route,
            pos: vec![0; n],
            pre: Prefix::default(),
            queued: vec![false; n],
            queue: std::collections::VecDeque::with_capacity(n),
            edge_fwd: Vec::new(),
            edge_rev: Vec::new(),
            changed: (0, 0),
            dirty: (usize::MAX, 0),
            span: if inst.interior() <= WIDE_KICKS_UP_TO {
                WIDE_KICK_SPAN
            } else {
                KICK_SPAN
            },
        };
        s.refresh();
        s
    }

    /// The current route.
    pub(crate) fn route(&self) -> &[u32] {
        &self.route
    }

    fn refresh(&mut self) {
        let len = self.route.len();
        self.edge_fwd.clear();
        self.edge_fwd.resize(len.saturating_sub(1), 0.0);
        self.edge_rev.clone_from(&self.edge_fwd);
        self.refresh_range(0, len.saturating_sub(1));
    }

    /// Updates positions, edge costs and prefix sums after the route changed at positions `lo..=hi` only: O(hi - lo)
    /// look-ups in the cost matrix (the whole route's look-ups were what made kicks slow at 1,000 nodes).
    fn refresh_range(&mut self, lo: usize, hi: usize) {
        self.dirty = (self.dirty.0.min(lo), self.dirty.1.max(hi));
        for t in lo..=hi.min(self.route.len().saturating_sub(1)) {
            self.pos[self.route[t] as usize] = t as u32;
        }
        let first = lo.saturating_sub(1);
        for t in first..=hi.min(self.edge_fwd.len().saturating_sub(1)) {
            if t < self.edge_fwd.len() {
                let (a, b) = (self.route[t], self.route[t + 1]);
                self.edge_fwd[t] = self.d(a, b);
                self.edge_rev[t] = self.d(b, a);
            }
        }
        self.pre.rebuild_from(&self.edge_fwd, &self.edge_rev, first);
    }

    #[inline]
    fn d(&self, a: u32, b: u32) -> f64 {
        self.inst.cost(a as usize, b as usize)
    }

    fn push(&mut self, v: u32) {
        if !std::mem::replace(&mut self.queued[v as usize], true) {
            self.queue.push_back(v);
        }
    }

    /// Queues the nodes at positions `ts` and their route neighbours.
    fn push_around(&mut self, ts: &[usize]) {
        let len = self.route.len();
        for &t in ts {
            for u in t.saturating_sub(1)..(t + 2).min(len) {
                self.push(self.route[u]);
            }
        }
    }

    /// Runs the moves until no queued node improves, or the budget runs out. Returns the route's cost.
    pub(crate) fn optimise_all(&mut self, budget: &Budget) -> f64 {
        for t in 0..self.route.len() {
            self.push(self.route[t]);
        }
        self.drain(budget)
    }

    fn drain(&mut self, budget: &Budget) -> f64 {
        let eps = tolerance(self.pre.total());
        let mut pops = 0u32;
        while let Some(v) = self.queue.pop_front() {
            pops = pops.wrapping_add(1);
            if pops % 256 == 0 && budget.is_exhausted() {
                self.queue.iter().for_each(|&u| self.queued[u as usize] = false);
                self.queue.clear();
                break;
            }
            self.queued[v as usize] = false;
            let changed = self
                .two_opt(v, eps)
                .or_else(|| self.or_opt(v, eps))
                .or_else(|| self.exchange(v, eps));
            if let Some(ts) = changed {
                let (lo, hi) = self.changed;
                self.refresh_range(lo, hi);
                self.push_around(&ts);
                self.push(v);
            }
        }
        self.pre.total()
    }

    /// The change in cost of reversing `route[x..=y]` (`1 <= x < y <= len - 2`): `(old, new)`.
    fn reversal(&self, x: usize, y: usize) -> (f64, f64) {
        let r = &self.route;
        let old = self.d(r[x - 1], r[x]) + self.pre.forward(x, y) + self.d(r[y], r[y + 1]);
        let new = self.d(r[x - 1], r[y]) + self.pre.backward(x, y) + self.d(r[x], r[y + 1]);
        (old, new)
    }

    /// 2-opt: a reversal that creates an edge between `v` and one of its neighbours.
    fn two_opt(&mut self, v: u32, eps: f64) -> Option<Vec<usize>> {
        let len = self.route.len();
        let i = self.pos[v as usize] as usize;
        for &c in &self.nb[v as usize * K..][..K] {
            let j = self.pos[c as usize] as usize;
            let spans = if j > i {
                [(i + 1, j), (i, j - 1)]
            } else {
                [(j + 1, i), (j, i - 1)]
            };
            for (x, y) in spans {
                if x < 1 || y + 2 > len || x >= y {
                    continue;
                }
                let (old, new) = self.reversal(x, y);
                if new < old - eps {
                    self.route[x..=y].reverse();
                    self.changed = (x, y);
                    return Some(vec![x, y]);
                }
            }
        }
        None
    }

    /// Or-opt: moves a segment of 1 to 3 nodes that starts or ends at `v` next to a neighbour of its ends,
    /// forwards or reversed: after an in-neighbour or before an out-neighbour.
    fn or_opt(&mut self, v: u32, eps: f64) -> Option<Vec<usize>> {
        let len = self.route.len();
        let at = self.pos[v as usize] as usize;
        for seg in 1..=3usize {
            for i in [at, (at + 1).saturating_sub(seg)] {
                if i < 1 || i + seg + 1 > len {
                    continue;
                }
                if let Some(ts) = self.or_opt_segment(i, seg, eps) {
                    return Some(ts);
                }
            }
        }
        None
    }

    fn or_opt_segment(&mut self, i: usize, seg: usize, eps: f64) -> Option<Vec<usize>> {
        let r = &self.route;
        let (p, f, l, q) = (r[i - 1], r[i], r[i + seg - 1], r[i + seg]);
        let inner_fwd = self.pre.forward(i, i + seg - 1);
        let inner_rev = self.pre.backward(i, i + seg - 1);
        let removed = self.d(p, f) + self.d(l, q);
        let bridged = self.d(p, q);
        let len = r.len();
        for &end in &[f, l] {
            for t in end as usize * K..(end as usize + 1) * K {
                // After a node that moves into `end` cheaply, or before one that `end` moves to cheaply.
                let (into, out) = (self.pos[self.nb_in[t] as usize], self.pos[self.nb_out[t] as usize]);
                for j in [into as usize, (out as usize).wrapping_sub(1)] {
                    // Insert between route[j] and route[j + 1], an edge outside the segment and its two cuts.
                    if j >= len - 1 || (j + 1 >= i && j < i + seg) {
                        continue;
                    }
                    let (a, b) = (r[j], r[j + 1]);
                    let old = removed + self.d(a, b) + inner_fwd;
                    let fwd = bridged + self.d(a, f) + self.d(l, b) + inner_fwd;
                    let rev = bridged + self.d(a, l) + self.d(f, b) + inner_rev;
                    let reversed = if fwd < old - eps {
                        false
                    } else if seg > 1 && rev < old - eps {
                        true
                    } else {
                        continue;
                    };
                    let mut moved: Vec<u32> = self.route.drain(i..i + seg).collect();
                    if reversed {
                        moved.reverse();
                    }
                    let to = if j < i { j + 1 } else { j + 1 - seg };
                    self.route.splice(to..to, moved);
                    self.changed = (i.min(to), (i + seg - 1).max(to + seg - 1));
                    return Some(vec![i - 1, i, to, to + seg - 1]);
                }
            }
        }
        None
    }

    /// Segment exchange `p A B q -> p B A q` with `p = v`, where `p -> first(B)` and `last(B) -> first(A)` are
    /// both neighbour edges.
    fn exchange(&mut self, v: u32, eps: f64) -> Option<Vec<usize>> {
        let r = &self.route;
        let len = r.len();
        let i = self.pos[v as usize] as usize + 1;
        if i + 2 > len - 1 {
            return None;
        }
        let a_first = r[i];
        let cut_p = self.d(v, a_first);
        for &b_first in &self.nb_out[v as usize * K..][..K] {
            let j1 = self.pos[b_first as usize] as usize;
            if j1 <= i || j1 >= len - 1 {
                continue;
            }
            let a_last = r[j1 - 1];
            let cut = cut_p + self.d(a_last, b_first);
            let join = self.d(v, b_first);
            for &b_last in &self.nb_in[a_first as usize * K..][..K] {
                let k = self.pos[b_last as usize] as usize;
                if k < j1 || k >= len - 1 {
                    continue;
                }
                let q = r[k + 1];
                let old = cut + self.d(b_last, q);
                let new = join + self.d(b_last, a_first) + self.d(a_last, q);
                if new < old - eps {
                    self.route[i..=k].rotate_left(j1 - i);
                    self.changed = (i, k);
                    return Some(vec![i - 1, i, k - (j1 - i), k]);
                }
            }
        }
        None
    }

    /// The kick `p A B q -> p B A q` with `A = route[a..b]`, `B = route[b..c]`; queues the ends of the three new
    /// edges (`p -> first(B)`, `last(B) -> first(A)`, `last(A) -> q`) and their route neighbours.
    fn kick(&mut self, a: usize, b: usize, c: usize) {
        self.route[a..c].rotate_left(b - a);
        self.refresh_range(a, c - 1);
        // After the rotation B fills a..mid and A mid..c.
        let mid = a + (c - b);
        self.push_around(&[a, mid - 1, mid, c - 1]);
    }

    /// A random local double-bridge kick: two adjacent segments of at most `span` nodes swapped, with
    /// `1 <= a < b < c <= len - 1` so the start and the end stay put. Resets the dirty range first.
    fn random_kick(&mut self, rng: &mut ChaCha8Rng) {
        let len = self.route.len();
        let a = rng.random_range(1..len - 2);
        let b = a + rng.random_range(1..=self.span.min(len - 2 - a));
        let c = b + rng.random_range(1..=self.span.min(len - 1 - b));
        self.dirty = (usize::MAX, 0);
        self.kick(a, b, c);
    }

    /// Chained local search: `kicks` local double-bridge kicks ([`Self::random_kick`]), each followed by local
    /// search around its cut points. The result replaces the current route when it is at most [`SLACK`] mean
    /// edges above it (threshold accepting), so the chain can walk out of a basin; the best route seen is kept
    /// and returned. Returns the best cost.
    pub(crate) fn chain(&mut self, kicks: u32, rng: &mut ChaCha8Rng, budget: &Budget) -> f64 {
        let mut cost = self.optimise_all(budget);
        let len = self.route.len();
        if len < 5 || !cost.is_finite() {
            return cost;
        }
        let slack = SLACK * cost / (len - 1) as f64;
        let mut current = self.route.clone();
        let mut best = (cost, self.route.clone());
        for kick in 0..kicks {
            if kick % 16 == 0 && budget.is_exhausted() {
                break;
            }
            self.random_kick(rng);
            let new = self.drain(budget);
            // Only the refreshed positions can differ from `current`.
            let (lo, hi) = self.dirty;
            if new <= cost + slack {
                cost = new;
                current[lo..=hi].copy_from_slice(&self.route[lo..=hi]);
                if new < best.0 {
                    best.0 = new;
                    best.1.clone_from(&self.route);
                }
            } else {
                self.route[lo..=hi].copy_from_slice(&current[lo..=hi]);
                self.refresh_range(lo, hi);
            }
        }
        if best.0 < cost {
            self.route = best.1;
            self.refresh();
        }
        self.pre.total()
    }
}

/// The `K` nodes `u` of least `key(v, u)` for every node `v` (ties by index), padded with the nearest when
/// there are fewer than `K` others.
fn neighbour_lists(inst: &PathInstance, key: impl Fn(usize, usize) -> f64) -> Vec<u32> {
    let n = inst.len();
    let mut nb = Vec::with_capacity(n * K);
    let mut cand: Vec<(f64, u32)> = Vec::with_capacity(n);
    for v in 0..n {
        cand.clear();
        cand.extend((0..n).filter(|&u| u != v).map(|u| (key(v, u), u as u32)));
        let by = |x: &(f64, u32), y: &(f64, u32)| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1));
        if cand.len() > K {
            cand.select_nth_unstable_by(K - 1, by);
            cand.truncate(K);
        }
        cand.sort_unstable_by(by);
        for t in 0..K {
            nb.push(cand.get(t).or(cand.first()).map_or(v as u32, |c| c.1));
        }
    }
    nb
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::heuristic::rng_from_seed;

    fn euclid(m: usize, seed: u64, skew: f64) -> PathInstance {
        let mut rng = rng_from_seed(seed);
        let pts: Vec<(f64, f64)> = (0..m + 2)
            .map(|_| (rng.random::<f64>() * 100.0, rng.random::<f64>() * 100.0))
            .collect();
        PathInstance::new(m, |i, j| {
            let d = (pts[i].0 - pts[j].0).hypot(pts[i].1 - pts[j].1);
            if i < j {
                d * (1.0 + skew)
            } else {
                d
            }
        })
    }

    fn is_route(r: &[u32], n: usize) -> bool {
        let mut s = r.to_vec();
        s.sort_unstable();
        r[0] == 0 && r[n - 1] == n as u32 - 1 && s == (0..n as u32).collect::<Vec<_>>()
    }

    #[test]
    fn improves_and_keeps_a_permutation() {
        for skew in [0.0, 0.3] {
            let inst = euclid(120, 4, skew);
            let start: Vec<u32> = (0..122).collect();
            let before = inst.route_cost(&start);
            let mut s = Search::new(&inst, start);
            let after = s.optimise_all(&Budget::unlimited());
            assert!(is_route(s.route(), 122));
            assert!(after < before * 0.5, "{after} vs {before}");
            assert!((inst.route_cost(s.route()) - after).abs() < 1e-9);
            let chained = s.chain(500, &mut rng_from_seed(1), &Budget::unlimited());
            assert!(chained <= after);
            assert!(is_route(s.route(), 122));
            assert!((inst.route_cost(s.route()) - chained).abs() < 1e-9);
        }
    }

    /// Every edge that a kick creates has both ends queued (the middle junction was once missed, so kicks were
    /// mostly undone without a try at repairing them).
    #[test]
    fn kicks_queue_the_ends_of_every_new_edge() {
        let inst = euclid(30, 2, 0.0);
        let mut rng = rng_from_seed(3);
        for _ in 0..200 {
            let start: Vec<u32> = (0..32).collect();
            let mut s = Search::new(&inst, start.clone());
            let a = rng.random_range(1..29);
            let b = rng.random_range(a + 1..31);
            let c = rng.random_range(b + 1..32);
            s.kick(a, b, c);
            assert!(is_route(s.route(), 32));
            for w in s.route().windows(2) {
                if w[1] != w[0] + 1 {
                    assert!(s.queued[w[0] as usize] && s.queued[w[1] as usize], "{a} {b} {c}: {w:?}");
                }
            }
        }
    }

    /// On asymmetric costs the directed lists hold the cheapest moves out of and into each node; on symmetric
    /// ones they are the undirected list.
    #[test]
    fn directed_neighbour_lists() {
        let mut rng = rng_from_seed(4);
        let costs: Vec<f64> = (0..40 * 40).map(|_| rng.random_range(1.0..100.0f64).floor()).collect();
        let inst = PathInstance::new(38, |i, j| costs[i * 40 + j]);
        let s = Search::new(&inst, (0..40).collect());
        for v in 0..40usize {
            let kth = |list: &[u32], key: &dyn Fn(usize) -> f64| {
                let worst = list[v * K..][..K].iter().map(|&u| key(u as usize)).fold(0.0, f64::max);
                let cheaper = (0..40).filter(|&u| u != v && key(u) < worst).count();
                assert!(cheaper < K, "node {v}: {cheaper} cheaper than the list's worst");
            };
            kth(&s.nb_out, &|u| inst.cost(v, u));
            kth(&s.nb_in, &|u| inst.cost(u, v));
        }
        let sym = euclid(30, 1, 0.0);
        let s = Search::new(&sym, (0..32).collect());
        assert!(s.nb_out == s.nb && s.nb_in == s.nb);
    }

    /// The partial refreshes leave the same positions, edge costs and prefix sums (to the bit) as a full
    /// rebuild of the final route.
    #[test]
    fn partial_refreshes_match_a_rebuild() {
        let inst = euclid(150, 8, 0.3);
        let mut s = Search::new(&inst, (0..152).collect());
        let cost = s.chain(300, &mut rng_from_seed(5), &Budget::unlimited());
        let fresh = Search::new(&inst, s.route().to_vec());
        assert_eq!(cost, inst.route_cost(s.route()));
        assert_eq!(s.pos, fresh.pos);
        assert_eq!(s.edge_fwd, fresh.edge_fwd);
        assert_eq!(s.edge_rev, fresh.edge_rev);
        for (i, j) in [(0, 151), (3, 90), (40, 41), (100, 151)] {
            assert_eq!(s.pre.forward(i, j), fresh.pre.forward(i, j));
            assert_eq!(s.pre.backward(i, j), fresh.pre.backward(i, j));
        }
    }

    /// A chain of `k + 1` kicks repeats the first `k` of a chain of `k` (same seed), so returning the best route
    /// seen (not the last one accepted, which threshold accepting lets rise) makes the result fall with `k`;
    /// and the route is restored with consistent positions and prefix sums.
    #[test]
    fn chain_returns_the_best_route_seen() {
        let inst = euclid(60, 3, 0.3);
        let mut last = f64::INFINITY;
        for kicks in (0..120).step_by(3) {
            let mut s = Search::new(&inst, (0..62).collect());
            let cost = s.chain(kicks, &mut rng_from_seed(7), &Budget::unlimited());
            assert!(cost <= last, "{kicks} kicks: {cost} after {last}");
            assert_eq!(cost, inst.route_cost(s.route()));
            assert_eq!(s.pos, Search::new(&inst, s.route().to_vec()).pos);
            last = cost;
        }
    }

    #[test]
    fn tiny_routes() {
        for m in 0..4 {
            let inst = euclid(m, 1, 0.1);
            let mut s = Search::new(&inst, (0..m as u32 + 2).collect());
            s.chain(20, &mut rng_from_seed(2), &Budget::unlimited());
            assert!(is_route(s.route(), m + 2));
        }
    }
}
