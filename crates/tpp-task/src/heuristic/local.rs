//! Local search moves on a route `[start, ..., end]` with asymmetric costs. Every move keeps both ends.
//!
//! - **Or-opt** (Or 1976): move a segment of 1 to 3 nodes elsewhere, as it is or reversed.
//! - **2-opt** (Croes 1958): reverse a segment. With asymmetric costs the reversed segment's own cost changes
//!   too; it is read in O(1) from prefix sums of the route's forward and backward edge costs, with infinite
//!   edges counted apart so no `inf - inf` ever appears.
//! - **Or-3opt** (segment exchange): swap two adjacent segments, `p A B q -> p B A q`. This is the pure
//!   3-opt reconnection that needs no reversal, the move of choice on asymmetric instances (Johnson and
//!   McGeoch 2002), and it contains Or-opt for any segment length.
//!
//! A move is taken when it lowers the cost by more than a tolerance relative to the route's cost, so rounding
//! cannot make the search cycle. Each function applies improving moves until its neighbourhood has none and
//! returns whether anything changed.

use crate::prepared::PathInstance;

/// Relative tolerance for accepting a move.
const REL_EPS: f64 = 1e-10;

/// Tolerance for a route of cost `cost`.
pub(crate) fn tolerance(cost: f64) -> f64 {
    if cost.is_finite() {
        REL_EPS * cost.abs().max(1.0)
    } else {
        0.0
    }
}

/// Runs all three neighbourhoods until none improves. Returns the route's cost.
pub(crate) fn local_search(inst: &PathInstance, route: &mut Vec<u32>, scratch: &mut Prefix) -> f64 {
    loop {
        let mut improved = or_opt(inst, route);
        improved |= two_opt(inst, route, scratch);
        if !improved {
            improved = or_3opt(inst, route);
        }
        if !improved {
            return inst.route_cost(route);
        }
    }
}

#[inline]
fn d(inst: &PathInstance, a: u32, b: u32) -> f64 {
    inst.cost(a as usize, b as usize)
}

/// The route's edge costs: `edges[t] = d(route[t], route[t + 1])`.
fn edge_costs(inst: &PathInstance, route: &[u32], edges: &mut Vec<f64>) {
    edges.clear();
    edges.extend(route.windows(2).map(|w| d(inst, w[0], w[1])));
}

/// `into[t] = d(route[t], target)` for every position `t`: one column, gathered so the scans read it in order.
fn costs_into(inst: &PathInstance, route: &[u32], target: u32, into: &mut Vec<f64>) {
    into.clear();
    into.extend(route.iter().map(|&v| d(inst, v, target)));
}

/// Moves segments of 1 to 3 nodes to a better place, forwards or reversed.
pub(crate) fn or_opt(inst: &PathInstance, route: &mut Vec<u32>) -> bool {
    let mut any = false;
    let mut eps = tolerance(inst.route_cost(route));
    let len = route.len();
    let n = inst.len();
    let mut edges = Vec::new();
    edge_costs(inst, route, &mut edges);
    for seg in 1..=3usize {
        let mut i = 1;
        while i + seg < len {
            let (p, f, l, q) = (route[i - 1], route[i], route[i + seg - 1], route[i + seg]);
            let (mut inner_fwd, mut inner_rev) = (0.0, 0.0);
            for t in i..i + seg - 1 {
                inner_fwd += edges[t];
                inner_rev += d(inst, route[t + 1], route[t]);
            }
            let removed = edges[i - 1] + edges[i + seg - 1];
            let bridged = d(inst, p, q);
            let (row_l, row_f) = (
                &inst.matrix()[l as usize * n..][..n],
                &inst.matrix()[f as usize * n..][..n],
            );
            let mut found = None;
            for j in (0..len - 1).filter(|&j| j + 1 < i || j >= i + seg) {
                let (a, b) = (route[j], route[j + 1] as usize);
                let old = removed + edges[j];
                if bridged + d(inst, a, f) + row_l[b] < old - eps {
                    found = Some((j, false));
                    break;
                }
                if seg > 1 && bridged + d(inst, a, l) + row_f[b] + inner_rev < old + inner_fwd - eps {
                    found = Some((j, true));
                    break;
                }
            }
            if let Some((j, reversed)) = found {
                let mut moved: Vec<u32> = route.drain(i..i + seg).collect();
                if reversed {
                    moved.reverse();
                }
                // Edge j -> j + 1 of the old route; after the drain, positions past the segment shift by `seg`.
                let at = if j < i { j + 1 } else { j + 1 - seg };
                route.splice(at..at, moved);
                any = true;
                eps = tolerance(inst.route_cost(route));
                edge_costs(inst, route, &mut edges);
            } else {
                i += 1;
            }
        }
    }
    any
}

/// Prefix sums of a route's forward and backward edge costs, with infinite edges counted apart.
#[derive(Debug, Default, Clone)]
pub(crate) struct Prefix {
    fwd: Vec<f64>,
    fwd_inf: Vec<u32>,
    rev: Vec<f64>,
    rev_inf: Vec<u32>,
}

impl Prefix {
    pub(crate) fn build(&mut self, inst: &PathInstance, route: &[u32]) {
        for v in [&mut self.fwd, &mut self.rev] {
            v.clear();
            v.push(0.0);
        }
        for v in [&mut self.fwd_inf, &mut self.rev_inf] {
            v.clear();
            v.push(0);
        }
        for w in route.windows(2) {
            push(&mut self.fwd, &mut self.fwd_inf, d(inst, w[0], w[1]));
            push(&mut self.rev, &mut self.rev_inf, d(inst, w[1], w[0]));
        }
    }

    /// [`Self::build`] from the route's edge costs (`fwd[t]` = the move from position `t` to `t + 1`, `rev[t]` the
    /// move back), keeping the sums up to position `from`, whose edges have not changed: O(len - from) additions
    /// in the same order as `build`, so the sums are the same bits, without touching the cost matrix.
    pub(crate) fn rebuild_from(&mut self, fwd: &[f64], rev: &[f64], from: usize) {
        let from = if self.fwd.len() > from { from } else { 0 };
        for v in [&mut self.fwd, &mut self.rev] {
            v.truncate(from + 1);
            if v.is_empty() {
                v.push(0.0);
            }
        }
        for v in [&mut self.fwd_inf, &mut self.rev_inf] {
            v.truncate(from + 1);
            if v.is_empty() {
                v.push(0);
            }
        }
        for t in from..fwd.len() {
            push(&mut self.fwd, &mut self.fwd_inf, fwd[t]);
            push(&mut self.rev, &mut self.rev_inf, rev[t]);
        }
    }

    /// The cost of the whole route forwards (as `PathInstance::route_cost` sums it).
    pub(crate) fn total(&self) -> f64 {
        self.forward(0, self.fwd.len() - 1)
    }

    /// Cost of the route's edges from position `i` to position `j` (forwards).
    pub(crate) fn forward(&self, i: usize, j: usize) -> f64 {
        span(&self.fwd, &self.fwd_inf, i, j)
    }

    /// Cost of the same edges walked backwards.
    pub(crate) fn backward(&self, i: usize, j: usize) -> f64 {
        span(&self.rev, &self.rev_inf, i, j)
    }
}

fn push(sum: &mut Vec<f64>, inf: &mut Vec<u32>, c: f64) {
    let (s, k) = (sum[sum.len() - 1], inf[inf.len() - 1]);
    if c.is_finite() {
        sum.push(s + c);
        inf.push(k);
    } else {
        sum.push(s);
        inf.push(k + 1);
    }
}

fn span(sum: &[f64], inf: &[u32], i: usize, j: usize) -> f64 {
    if inf[j] > inf[i] {
        f64::INFINITY
    } else {
        sum[j] - sum[i]
    }
}

/// Reverses segments while that helps.
pub(crate) fn two_opt(inst: &PathInstance, route: &mut [u32], pre: &mut Prefix) -> bool {
    let len = route.len();
    let mut any = false;
    let mut again = true;
    while again {
        again = false;
        pre.build(inst, route);
        let eps = tolerance(inst.route_cost(route));
        'outer: for i in 1..len.saturating_sub(2) {
            let p = route[i - 1];
            for j in i + 1..len - 1 {
                let q = route[j + 1];
                let old = d(inst, p, route[i]) + pre.forward(i, j) + d(inst, route[j], q);
                let new = d(inst, p, route[j]) + pre.backward(i, j) + d(inst, route[i], q);
                if new < old - eps {
                    route[i..=j].reverse();
                    any = true;
                    again = true;
                    break 'outer;
                }
            }
        }
    }
    any
}

/// Swaps adjacent segments `route[i..=j]` and `route[j + 1..=k]` while that helps.
pub(crate) fn or_3opt(inst: &PathInstance, route: &mut [u32]) -> bool {
    let len = route.len();
    let n = inst.len();
    let mut any = false;
    let mut eps = tolerance(inst.route_cost(route));
    let (mut edges, mut into_a) = (Vec::new(), Vec::new());
    edge_costs(inst, route, &mut edges);
    for i in 1..len.saturating_sub(2) {
        let mut j = i;
        costs_into(inst, route, route[i], &mut into_a);
        while j + 1 < len - 1 {
            let (p, a_last, b_first) = (route[i - 1], route[j], route[j + 1]);
            // Removed: p -> A, A -> B and B -> q; added: p -> B, B -> A and A -> q.
            let cut = edges[i - 1] + edges[j];
            let join_pb = d(inst, p, b_first);
            let row_a_last = &inst.matrix()[a_last as usize * n..][..n];
            let mut swapped = false;
            for k in j + 1..len - 1 {
                let old = cut + edges[k];
                let new = join_pb + into_a[k] + row_a_last[route[k + 1] as usize];
                if new < old - eps {
                    route[i..=k].rotate_left(j + 1 - i);
                    any = true;
                    swapped = true;
                    eps = tolerance(inst.route_cost(route));
                    edge_costs(inst, route, &mut edges);
                    costs_into(inst, route, route[i], &mut into_a);
                    break;
                }
            }
            if !swapped {
                j += 1;
            }
        }
    }
    any
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line_instance(m: usize) -> PathInstance {
        // Points on a line at 0, 1, ..., with a one-way surcharge for moving left.
        PathInstance::new(m, |i, j| {
            let (a, b) = (i as f64, j as f64);
            if b >= a {
                b - a
            } else {
                2.0 * (a - b)
            }
        })
    }

    #[test]
    fn each_move_sorts_a_scrambled_line() {
        let inst = line_instance(6);
        let sorted: Vec<u32> = (0..8).collect();
        for scrambled in [
            vec![0, 2, 1, 3, 4, 5, 6, 7],
            vec![0, 1, 5, 4, 3, 2, 6, 7],
            vec![0, 4, 5, 6, 1, 2, 3, 7],
        ] {
            for mv in 0..4 {
                let mut r = scrambled.clone();
                let before = inst.route_cost(&r);
                let changed = match mv {
                    0 => or_opt(&inst, &mut r),
                    1 => two_opt(&inst, &mut r, &mut Prefix::default()),
                    2 => or_3opt(&inst, &mut r),
                    _ => {
                        local_search(&inst, &mut r, &mut Prefix::default());
                        true
                    }
                };
                assert!(inst.route_cost(&r) <= before);
                assert_eq!(r[0], 0);
                assert_eq!(r[7], 7);
                let mut s = r.clone();
                s.sort_unstable();
                assert_eq!(s, sorted);
                if mv == 3 {
                    assert!(changed);
                    assert_eq!(r, sorted);
                }
            }
        }
    }

    #[test]
    fn reversal_accounts_for_asymmetry() {
        // Reversing 1..=4 would look free by the cut edges alone, but walking left costs double.
        let inst = line_instance(4);
        let mut r = vec![0, 1, 2, 3, 4, 5];
        assert!(!two_opt(&inst, &mut r, &mut Prefix::default()));
        assert_eq!(r, vec![0, 1, 2, 3, 4, 5]);
    }

    #[test]
    fn infinite_edges_are_left_behind() {
        let inf = f64::INFINITY;
        let inst = PathInstance::new(3, |i, j| {
            if i == 0 && j == 3 {
                inf
            } else {
                1.0 + (i * j) as f64 / 10.0
            }
        });
        let mut r = vec![0, 3, 1, 2, 4];
        let cost = local_search(&inst, &mut r, &mut Prefix::default());
        assert!(cost.is_finite());
    }
}
