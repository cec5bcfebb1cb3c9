//! The Lagrangian 1-arborescence bound for asymmetric costs, the directed counterpart of the Held-Karp bound
//! (Held and Karp 1970; for directed graphs Balas and Christofides 1981, Fischetti and Toth 1992).
//!
//! Every route `k -> U -> end` is a spanning arborescence rooted at `k` (each node of `U + {end}` has one
//! parent) in which every node but `end` has exactly one child. Relaxing the out-degree constraints with
//! penalties `pi` (cost `c(a, b) + pi(a)`, minus `sum pi`) leaves a minimum arborescence problem (Chu-Liu and
//! Edmonds, O(s^3) here), whose optimum is a lower bound for every `pi`; subgradient ascent on the out-degrees
//! tightens it. Its best value is the linear-programming bound with all subtour constraints, much stronger
//! than the assignment bound on the near-symmetric costs of robot maps, where assignments close many 2-cycles.
//! When an arborescence is a path it is an optimal completion.

use super::lagrange::{subgradient_ascent, Relaxation};
use crate::prepared::PathInstance;

/// A minimum spanning arborescence rooted at node 0 of the complete digraph on `s` nodes whose edge `u -> v`
/// costs `w[u * s + v]` (infinite: no edge): the parent of every node (`usize::MAX` at the root); `None` when
/// some node cannot be reached. Chu-Liu/Edmonds: cheapest entering edges, cycles contracted, recursion,
/// expansion.
fn arborescence(s: usize, w: &[f64]) -> Option<Vec<usize>> {
    let mut pre = vec![usize::MAX; s];
    for v in 1..s {
        let mut best = f64::INFINITY;
        for u in (0..s).filter(|&u| u != v) {
            if w[u * s + v] < best {
                best = w[u * s + v];
                pre[v] = u;
            }
        }
        if pre[v] == usize::MAX {
            return None;
        }
    }
    let (comp, in_cycle, t) = contract_ids(&pre);
    if t == s {
        return Some(pre);
    }
    // The contracted problem: an edge into a cycle node costs its excess over the cycle's edge into that node.
    let mut w2 = vec![f64::INFINITY; t * t];
    let mut arg = vec![(0usize, 0usize); t * t];
    for u in 0..s {
        for v in 1..s {
            let (cu, cv) = (comp[u], comp[v]);
            if cu == cv || !w[u * s + v].is_finite() {
                continue;
            }
            let c = w[u * s + v] - if in_cycle[v] { w[pre[v] * s + v] } else { 0.0 };
            if c < w2[cu * t + cv] {
                w2[cu * t + cv] = c;
                arg[cu * t + cv] = (u, v);
            }
        }
    }
    let parent2 = arborescence(t, &w2)?;
    let mut parent = pre;
    for x in 1..t {
        let (u, v) = arg[parent2[x] * t + x];
        parent[v] = u;
    }
    Some(parent)
}

/// Component ids of the graph of cheapest entering edges `pre`: the root 0, one id per cycle, one per other
/// node; which nodes lie on a cycle; and the number of ids.
fn contract_ids(pre: &[usize]) -> (Vec<usize>, Vec<bool>, usize) {
    let s = pre.len();
    let mut comp = vec![usize::MAX; s];
    let mut mark = vec![usize::MAX; s];
    let mut in_cycle = vec![false; s];
    comp[0] = 0;
    let mut next = 1;
    for start in 1..s {
        let mut v = start;
        while comp[v] == usize::MAX && mark[v] == usize::MAX {
            mark[v] = start;
            v = pre[v];
        }
        if comp[v] == usize::MAX && mark[v] == start {
            let mut x = v;
            loop {
                comp[x] = next;
                in_cycle[x] = true;
                x = pre[x];
                if x == v {
                    break;
                }
            }
            next += 1;
        }
    }
    if next == 1 {
        return (comp, in_cycle, s);
    }
    for c in comp.iter_mut().filter(|c| **c == usize::MAX) {
        *c = next;
        next += 1;
    }
    (comp, in_cycle, next)
}

/// The 1-arborescence relaxation: scratch of one evaluation.
struct Eval {
    w: Vec<f64>,
    out: Vec<i32>,
    parent: Vec<usize>,
}

impl Relaxation for Eval {
    /// The bound for penalties `pi` (indexed by instance node) over `nodes` (`nodes[0]` = k, the last the end),
    /// with each position's number of children left in `out`.
    fn evaluate(&mut self, inst: &PathInstance, nodes: &[usize], pi: &[f64]) -> f64 {
        let s = nodes.len();
        self.w.clear();
        self.w.resize(s * s, f64::INFINITY);
        for a in 0..s - 1 {
            for b in (1..s).filter(|&b| b != a && !(a == 0 && b == s - 1)) {
                self.w[a * s + b] = inst.cost(nodes[a], nodes[b]) + pi[nodes[a]];
            }
        }
        let Some(parent) = arborescence(s, &self.w) else {
            return f64::INFINITY;
        };
        self.out.clear();
        self.out.resize(s, 0);
        let mut total = 0.0;
        for (v, &p) in parent.iter().enumerate().skip(1) {
            self.out[p] += 1;
            total += self.w[p * s + v];
        }
        self.parent = parent;
        total - (0..s - 1).map(|a| pi[nodes[a]]).sum::<f64>()
    }

    /// Out-degree minus 1 at every position but the end's, which has no penalty.
    fn subgradient(&self, v: usize, s: usize) -> f64 {
        if v + 1 < s {
            f64::from(self.out[v] - 1)
        } else {
            0.0
        }
    }

    /// The completion when the arborescence is a path: the interior nodes after `nodes[0]`, in order.
    fn path(&self, nodes: &[usize]) -> Vec<u32> {
        let s = nodes.len();
        let mut child = vec![usize::MAX; s];
        for v in 1..s {
            child[self.parent[v]] = v;
        }
        let mut out = Vec::with_capacity(s - 2);
        let mut at = child[0];
        while at != s - 1 && at != usize::MAX {
            out.push(nodes[at] as u32);
            at = child[at];
        }
        out
    }

    fn direct(&self, inst: &PathInstance, a: usize, b: usize) -> f64 {
        inst.cost(a, b)
    }
}

/// Subgradient ascent on the out-degree penalties for up to `iters` steps (`lagrange::subgradient_ascent`):
/// leaves the best penalties in `pi` (indexed by instance node) and returns the best bound, with the
/// completion when an arborescence is a path (then the bound is its cost and it is optimal). `upper` scales
/// the steps and stops the ascent once the bound reaches it.
pub(super) fn ascent_with_path(
    inst: &PathInstance,
    nodes: &[usize],
    pi: &mut [f64],
    upper: f64,
    iters: usize,
) -> (f64, Option<Vec<u32>>) {
    let mut eval = Eval {
        w: Vec::new(),
        out: Vec::new(),
        parent: Vec::new(),
    };
    subgradient_ascent(&mut eval, inst, nodes, pi, upper, iters)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Brute force: the cheapest parent choice over all `(s - 1)^(s - 1)` assignments that form a tree.
    fn brute(s: usize, w: &[f64]) -> f64 {
        let mut best = f64::INFINITY;
        let mut choice = vec![0usize; s];
        loop {
            let tree = (1..s).all(|v| {
                let (mut x, mut steps) = (v, 0);
                while x != 0 && steps <= s {
                    x = choice[x];
                    steps += 1;
                }
                x == 0 && choice[v] != v
            });
            if tree {
                best = best.min((1..s).map(|v| w[choice[v] * s + v]).sum());
            }
            let mut i = 1;
            while i < s {
                choice[i] += 1;
                if choice[i] < s {
                    break;
                }
                choice[i] = 0;
                i += 1;
            }
            if i == s {
                return best;
            }
        }
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(200))]

        /// Chu-Liu/Edmonds against brute force on up to 6 nodes with integer costs (many ties and cycles).
        #[test]
        fn arborescence_is_minimum(s in 2usize..7, costs in proptest::collection::vec(0u8..6, 36)) {
            let w: Vec<f64> = (0..s * s)
                .map(|x| if x % s == 0 || x / s == x % s { f64::INFINITY } else { f64::from(costs[x]) })
                .collect();
            let parent = arborescence(s, &w).unwrap();
            let got: f64 = (1..s).map(|v| w[parent[v] * s + v]).sum();
            proptest::prop_assert_eq!(got, brute(s, &w));
            for v in 1..s {
                let (mut x, mut steps) = (v, 0);
                while x != 0 && steps <= s {
                    x = parent[x];
                    steps += 1;
                }
                proptest::prop_assert_eq!(x, 0);
            }
        }
    }
}
