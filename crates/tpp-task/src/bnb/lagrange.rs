//! The Held-Karp Lagrangian bound for a Hamiltonian path with fixed ends on symmetric costs: minimum spanning
//! trees under node penalties, and subgradient ascent on the penalties (Held and Karp 1970; Held, Wolfe and
//! Crowder 1974 for the step rule). The ascent, [`subgradient_ascent`], is the one both bounds share: the
//! 1-arborescence bound of `arbor.rs` is the other [`Relaxation`].

use crate::prepared::PathInstance;

/// The undirected cost between nodes `a` and `b`: the instance's start is index 0 and its end the last index,
/// so the move from the lower to the higher index is the one a route can use (interior pairs are symmetric).
#[inline]
fn edge(inst: &PathInstance, a: usize, b: usize) -> f64 {
    if a < b {
        inst.cost(a, b)
    } else {
        inst.cost(b, a)
    }
}

/// A minimum spanning tree of `nodes` under `edge + pi`, by Prim in O(s^2): its penalised weight and the
/// parent (a position in `nodes`) of every position but 0; `None` when the graph is disconnected.
fn spanning_tree(inst: &PathInstance, nodes: &[usize], pi: &[f64], parent: &mut Vec<usize>) -> Option<f64> {
    let s = nodes.len();
    parent.clear();
    parent.resize(s, 0);
    let mut key = vec![f64::INFINITY; s];
    let mut done = vec![false; s];
    key[0] = 0.0;
    let mut total = 0.0;
    for _ in 0..s {
        let mut u = usize::MAX;
        for v in 0..s {
            if !done[v] && (u == usize::MAX || key[v] < key[u]) {
                u = v;
            }
        }
        if !key[u].is_finite() {
            return None;
        }
        done[u] = true;
        total += key[u];
        let (a, pa) = (nodes[u], pi[nodes[u]]);
        for v in 0..s {
            if !done[v] {
                let c = edge(inst, a, nodes[v]) + pa + pi[nodes[v]];
                if c < key[v] {
                    key[v] = c;
                    parent[v] = u;
                }
            }
        }
    }
    Some(total)
}

/// A Lagrangian relaxation that [`subgradient_ascent`] tightens: the spanning-tree bound here, the
/// 1-arborescence bound of `arbor.rs`.
pub(super) trait Relaxation {
    /// The bound for penalties `pi` (indexed by instance node) over `nodes` (`nodes[0]` the route's current
    /// node, the last its end); `+inf` when the relaxation has no solution. Keeps what
    /// [`Relaxation::subgradient`] and [`Relaxation::path`] read.
    fn evaluate(&mut self, inst: &PathInstance, nodes: &[usize], pi: &[f64]) -> f64;
    /// The last evaluation's subgradient at position `v` of `s` (its degree minus the wanted degree; 0 where
    /// no penalty applies).
    fn subgradient(&self, v: usize, s: usize) -> f64;
    /// The completion when every subgradient is 0 (the relaxed solution is a path from `nodes[0]` to the
    /// end): the nodes after `nodes[0]` up to, without, the last.
    fn path(&self, nodes: &[usize]) -> Vec<u32>;
    /// The cost of the direct move from `a` to the end `b`, the whole completion when nothing is in between.
    fn direct(&self, inst: &PathInstance, a: usize, b: usize) -> f64;
}

/// Subgradient ascent on the penalties of `relaxation` for up to `iters` steps (Held, Wolfe and Crowder's
/// step rule: `lambda` halves after `max(s / 2, 4)` steps without a better bound): leaves the best penalties in
/// `pi` and returns the best bound, with the completion when a relaxed solution is a path (then the bound is
/// its cost and it is optimal). `upper` (the cost a completion must beat) scales the steps and stops the
/// ascent once the bound reaches it. With nothing between the two ends, the completion is the direct move.
pub(super) fn subgradient_ascent(
    relaxation: &mut impl Relaxation,
    inst: &PathInstance,
    nodes: &[usize],
    pi: &mut [f64],
    upper: f64,
    iters: usize,
) -> (f64, Option<Vec<u32>>) {
    let s = nodes.len();
    if s <= 2 {
        let c = relaxation.direct(inst, nodes[0], nodes[s - 1]);
        return (c, c.is_finite().then(Vec::new));
    }
    let mut best = f64::NEG_INFINITY;
    let mut best_pi = pi.to_vec();
    let (mut lambda, period, mut since) = (2.0, (s / 2).max(4), 0);
    for _ in 0..iters.max(1) {
        let value = relaxation.evaluate(inst, nodes, pi);
        if !value.is_finite() {
            return (f64::INFINITY, None);
        }
        let norm: f64 = (0..s).map(|v| relaxation.subgradient(v, s).powi(2)).sum();
        if norm == 0.0 {
            return (value, Some(relaxation.path(nodes)));
        }
        if value > best {
            (best, since) = (value, 0);
            best_pi.copy_from_slice(pi);
        } else {
            since += 1;
            if since >= period {
                (lambda, since) = (lambda / 2.0, 0);
            }
        }
        if best >= upper || lambda < 1e-6 {
            break;
        }
        let gap = if upper.is_finite() {
            upper - value
        } else {
            0.05 * value.abs() + 1.0
        };
        let step = lambda * gap / norm;
        for v in 0..s {
            let g = relaxation.subgradient(v, s);
            if g != 0.0 {
                pi[nodes[v]] += step * g;
            }
        }
    }
    pi.copy_from_slice(&best_pi);
    (best, None)
}

/// The spanning-tree relaxation: scratch of one evaluation, the tree's parents and degrees.
struct SpanningTree {
    parent: Vec<usize>,
    deg: Vec<i32>,
}

impl Relaxation for SpanningTree {
    fn evaluate(&mut self, inst: &PathInstance, nodes: &[usize], pi: &[f64]) -> f64 {
        let Some(tree) = spanning_tree(inst, nodes, pi, &mut self.parent) else {
            return f64::INFINITY;
        };
        let s = nodes.len();
        self.deg.clear();
        self.deg.resize(s, 0);
        for v in 1..s {
            self.deg[v] += 1;
            self.deg[self.parent[v]] += 1;
        }
        let penalty: f64 = (0..s).map(|v| pi[nodes[v]] * target(v, s)).sum();
        tree - penalty
    }

    fn subgradient(&self, v: usize, s: usize) -> f64 {
        f64::from(self.deg[v]) - target(v, s)
    }

    fn path(&self, nodes: &[usize]) -> Vec<u32> {
        walk(nodes, &self.parent)
    }

    fn direct(&self, inst: &PathInstance, a: usize, b: usize) -> f64 {
        edge(inst, a, b)
    }
}

/// Wanted degree at position `v` of `s`: 1 at the two ends, 2 elsewhere.
fn target(v: usize, s: usize) -> f64 {
    if v == 0 || v == s - 1 {
        1.0
    } else {
        2.0
    }
}

/// Subgradient ascent for up to `iters` steps; leaves the best penalties in `pi` and returns the best bound.
/// `upper` (the cost a completion must beat) scales the steps and stops the ascent once the bound reaches it.
pub(super) fn ascent(inst: &PathInstance, nodes: &[usize], pi: &mut [f64], upper: f64, iters: usize) -> f64 {
    ascent_with_path(inst, nodes, pi, upper, iters).0
}

/// As [`ascent`], and when a tree has the degrees of a path from `nodes[0]` to the last node, that path (the
/// nodes after `nodes[0]` up to, without, the last), which is then an optimal completion.
pub(super) fn ascent_with_path(
    inst: &PathInstance,
    nodes: &[usize],
    pi: &mut [f64],
    upper: f64,
    iters: usize,
) -> (f64, Option<Vec<u32>>) {
    let mut tree = SpanningTree {
        parent: Vec::new(),
        deg: Vec::new(),
    };
    subgradient_ascent(&mut tree, inst, nodes, pi, upper, iters)
}

/// The path of a spanning tree whose inner degrees are all 2, from position 0: the interior nodes in order.
fn walk(nodes: &[usize], parent: &[usize]) -> Vec<u32> {
    let s = nodes.len();
    let mut adj = vec![Vec::with_capacity(2); s];
    for v in 1..s {
        adj[v].push(parent[v]);
        adj[parent[v]].push(v);
    }
    let mut out = Vec::with_capacity(s - 2);
    let (mut prev, mut at) = (usize::MAX, 0usize);
    while let Some(&next) = adj[at].iter().find(|&&x| x != prev) {
        if next == s - 1 {
            break;
        }
        out.push(nodes[next] as u32);
        prev = at;
        at = next;
    }
    out
}
