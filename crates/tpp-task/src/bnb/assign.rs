//! The assignment bound for asymmetric costs: the cheapest way to give every node of `{k} + U` a successor in
//! `U + {end}` (each used once, no node its own successor), by the Hungarian method in O(s^3) (Kuhn 1955;
//! the shortest augmenting path form of Jonker and Volgenant 1987). Every route `k -> U -> end` is such an
//! assignment, so its cost is a lower bound.

use crate::prepared::PathInstance;

/// The assignment bound over `nodes` (`nodes[0]` = k, the last node the end); infinite when no assignment is
/// finite.
pub(super) fn assignment_bound(inst: &PathInstance, nodes: &[usize]) -> f64 {
    let s = nodes.len() - 1;
    // rows: nodes[0..s] (each leaves once); columns: nodes[1..=s] (each entered once).
    let finite_max = (0..s)
        .flat_map(|r| (1..=s).map(move |c| (r, c)))
        .map(|(r, c)| cell(inst, nodes, r, c))
        .filter(|c| c.is_finite())
        .fold(0.0f64, f64::max);
    let big = (finite_max + 1.0) * (s as f64 + 1.0);
    let cost = |r: usize, c: usize| {
        let v = cell(inst, nodes, r, c);
        if v.is_finite() {
            v
        } else {
            big
        }
    };
    let total = hungarian(s, cost);
    if total >= big {
        f64::INFINITY
    } else {
        total
    }
}

/// The move from row `r` (node `nodes[r]`) into column `c` (node `nodes[c]`).
fn cell(inst: &PathInstance, nodes: &[usize], r: usize, c: usize) -> f64 {
    if r == c {
        f64::INFINITY
    } else {
        inst.cost(nodes[r], nodes[c])
    }
}

/// The minimum of `sum cost(r, col(r))` over the permutations of `s` columns (columns indexed `1..=s`).
fn hungarian(s: usize, cost: impl Fn(usize, usize) -> f64) -> f64 {
    // Potentials u (rows) and v (columns), p[c] = row matched to column c, all 1-based with 0 a sentinel.
    let (mut u, mut v) = (vec![0.0; s + 1], vec![0.0; s + 1]);
    let mut p = vec![0usize; s + 1];
    for row in 1..=s {
        crate::augment::augment(&mut u, &mut v, &mut p, row, |i, j| cost(i - 1, j));
    }
    (1..=s).map(|j| cost(p[j] - 1, j)).sum()
}
