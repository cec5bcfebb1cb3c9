//! A starting route from the assignment relaxation, for asymmetric instances: Zhang's truncated branch and
//! bound (Zhang 1993; the best tour construction on random asymmetric matrices in the DIMACS ATSP study of
//! Johnson, Gutin, McGeoch, Yeo, Zhang and Zverovitch 2002).
//!
//! The route `start -> ... -> end` plus the fixed move `end -> start` is a cycle through every node, that is an
//! assignment (every node one successor, every node one predecessor) with a single cycle. The cheapest
//! assignment (Hungarian method) is a lower bound and, on random asymmetric costs, very close to the optimum;
//! it usually falls into a few cycles. The dive breaks the shortest cycle (fewest free moves) the way Carpaneto
//! and Toth (1980) branch: child `t` forbids the cycle's move `t` and keeps its moves before `t`, and goes
//! down into the cheapest child only, until one cycle is left. Each child costs one augmenting path, O(n^2),
//! from the parent's potentials (forbidding moves only raises costs, so the potentials stay feasible).

use crate::budget::Budget;
use crate::prepared::PathInstance;

/// No node.
const NONE: u32 = u32::MAX;

/// The most levels of the dive, per node.
const LEVELS_PER_NODE: usize = 2;

/// The dive gives up when the first assignment has more than `MAX_CYCLES_PER_LN * ln(n) + MAX_CYCLES_EXTRA`
/// cycles. Random asymmetric costs give about `ln(n)` (6 to 9 at 200 to 1,000 nodes), and there the dive ends
/// in a few dozen levels within a fraction of a percent of the optimum; nearly symmetric costs give hundreds of
/// 2-cycles (89 at 200 nodes), the dive takes hundreds of levels and its route is far worse than the other
/// constructions.
const MAX_CYCLES_PER_LN: f64 = 2.0;
const MAX_CYCLES_EXTRA: f64 = 8.0;

/// The moves the dive has forbidden and kept.
#[derive(Clone)]
struct Rules {
    n: usize,
    forbidden: Vec<bool>,
    kept_out: Vec<u32>,
    kept_in: Vec<u32>,
    /// Cost of a forbidden move: more than any assignment of allowed moves.
    big: f64,
}

impl Rules {
    fn new(inst: &PathInstance) -> Self {
        let n = inst.len();
        let finite_max = inst
            .matrix()
            .iter()
            .copied()
            .filter(|c| c.is_finite())
            .fold(0.0f64, f64::max);
        Self {
            n,
            forbidden: vec![false; n * n],
            kept_out: vec![NONE; n],
            kept_in: vec![NONE; n],
            big: (finite_max.abs() + 1.0) * (n as f64 + 1.0),
        }
    }

    /// Rules of no instance (what is left where one was moved out).
    fn empty() -> Self {
        Self {
            n: 0,
            forbidden: Vec::new(),
            kept_out: Vec::new(),
            kept_in: Vec::new(),
            big: 0.0,
        }
    }

    /// The cost of the move `i -> j` in the assignment problem (0-based nodes).
    #[inline]
    fn cost(&self, inst: &PathInstance, i: usize, j: usize) -> f64 {
        let end = self.n - 1;
        let allowed = i != j
            && !self.forbidden[i * self.n + j]
            && (self.kept_out[i] == NONE || self.kept_out[i] as usize == j)
            && (self.kept_in[j] == NONE || self.kept_in[j] as usize == i);
        if !allowed {
            return self.big;
        }
        if i == end {
            return if j == 0 { 0.0 } else { self.big };
        }
        let c = inst.cost(i, j);
        if j == 0 || !c.is_finite() {
            self.big
        } else {
            c
        }
    }

    fn keep(&mut self, (i, j): (usize, usize), on: bool) {
        self.kept_out[i] = if on { j as u32 } else { NONE };
        self.kept_in[j] = if on { i as u32 } else { NONE };
    }
}

/// An optimal assignment with its potentials, 1-based as in the shortest augmenting path method (index 0 is
/// the sentinel): `row[c]` is the row assigned to column `c`.
#[derive(Clone)]
struct Assignment {
    u: Vec<f64>,
    v: Vec<f64>,
    row: Vec<usize>,
}

impl Assignment {
    /// `solve_within` with no time limit.
    #[cfg(test)]
    fn solve(inst: &PathInstance, rules: &Rules) -> Self {
        Self::solve_within(inst, rules, &Budget::unlimited()).unwrap_or_else(|| unreachable!("no time limit"))
    }

    /// The optimal assignment under `rules`: column and row reduction, a greedy matching of the moves of zero
    /// reduced cost, then one augmenting path per row left free; `None` when the budget runs out first (checked
    /// between augmenting paths).
    fn solve_within(inst: &PathInstance, rules: &Rules, budget: &Budget) -> Option<Self> {
        let n = rules.n;
        let mut a = Self {
            u: vec![0.0; n + 1],
            v: vec![f64::INFINITY; n + 1],
            row: vec![0; n + 1],
        };
        for i in 0..n {
            for j in 0..n {
                a.v[j + 1] = a.v[j + 1].min(rules.cost(inst, i, j));
            }
        }
        a.v[0] = 0.0;
        let mut free = Vec::new();
        for i in 0..n {
            let reduced = |j: usize| rules.cost(inst, i, j) - a.v[j + 1];
            let (mut low, mut at) = (f64::INFINITY, 0);
            for j in 0..n {
                let r = reduced(j);
                if r < low || (r == low && a.row[at + 1] != 0 && a.row[j + 1] == 0) {
                    (low, at) = (r, j);
                }
            }
            a.u[i + 1] = low;
            if a.row[at + 1] == 0 {
                a.row[at + 1] = i + 1;
            } else {
                free.push(i + 1);
            }
        }
        for r in free {
            if budget.is_exhausted() {
                return None;
            }
            a.augment(inst, rules, r);
        }
        Some(a)
    }

    /// Assigns the free row `r` along a shortest augmenting path, keeping the reduced costs non-negative.
    fn augment(&mut self, inst: &PathInstance, rules: &Rules, r: usize) {
        crate::augment::augment(&mut self.u, &mut self.v, &mut self.row, r, |i, j| {
            rules.cost(inst, i - 1, j - 1)
        });
    }

    fn total(&self, inst: &PathInstance, rules: &Rules) -> f64 {
        (1..=rules.n).map(|c| rules.cost(inst, self.row[c] - 1, c - 1)).sum()
    }

    /// `succ[i]`: the node assigned after node `i` (0-based).
    fn successors(&self) -> Vec<usize> {
        let mut succ = vec![0; self.row.len() - 1];
        for c in 1..self.row.len() {
            succ[self.row[c] - 1] = c - 1;
        }
        succ
    }

    /// The assignment with the move `i -> j` (assigned now) forbidden in `rules`, re-optimised.
    fn without(&self, inst: &PathInstance, rules: &Rules, (i, j): (usize, usize)) -> Self {
        let mut a = self.clone();
        a.row[j + 1] = 0;
        a.augment(inst, rules, i + 1);
        a
    }
}

/// The cycle of `succ` with the fewest moves not kept by `rules` (ties: the first by node), as its moves;
/// `None` when `succ` is a single cycle.
fn shortest_cycle(succ: &[usize], rules: &Rules) -> Option<Vec<(usize, usize)>> {
    let n = succ.len();
    let mut seen = vec![false; n];
    let mut best: Option<(usize, Vec<(usize, usize)>)> = None;
    for s in 0..n {
        if seen[s] {
            continue;
        }
        let mut cycle = Vec::new();
        let mut i = s;
        while !seen[i] {
            seen[i] = true;
            cycle.push((i, succ[i]));
            i = succ[i];
        }
        if cycle.len() == n {
            return None;
        }
        let free = cycle.iter().filter(|&&(a, _)| rules.kept_out[a] == NONE).count();
        if best.as_ref().is_none_or(|(f, _)| free < *f) {
            best = Some((free, cycle));
        }
    }
    best.map(|(_, c)| c)
}

/// The routes (`[0, ..., n - 1]`) of up to `dives` dives: the first always goes into the cheapest child, dive
/// `k > 0` into the second cheapest at level `k - 1` and the cheapest elsewhere (a little of the search that
/// the truncation leaves out, near the root where the children differ most). A dive
/// yields nothing when its route uses a forbidden or infinite move, or the budget or the level limit runs out.
pub(crate) fn assignment_dives(inst: &PathInstance, budget: &Budget, dives: usize) -> Vec<Vec<u32>> {
    let n = inst.len();
    if n < 3 {
        return Vec::new();
    }
    let mut rules = Rules::new(inst);
    rules.keep((n - 1, 0), true);
    let Some(root) = Assignment::solve_within(inst, &rules, budget) else {
        return Vec::new();
    };
    if count_cycles(&root.successors()) as f64 > MAX_CYCLES_PER_LN * (n as f64).ln() + MAX_CYCLES_EXTRA {
        return Vec::new();
    }
    let mut routes: Vec<Vec<u32>> = Vec::new();
    for k in 0..dives {
        let swerve = k.checked_sub(1);
        let rules = if k + 1 == dives {
            std::mem::replace(&mut rules, Rules::empty())
        } else {
            rules.clone()
        };
        if let Some(r) = dive(inst, budget, rules, root.clone(), swerve) {
            if !routes.contains(&r) {
                routes.push(r);
            }
        }
    }
    routes
}

/// The route of one dive from `a` under `rules`, into the second cheapest child at level `swerve`.
fn dive(
    inst: &PathInstance,
    budget: &Budget,
    mut rules: Rules,
    mut a: Assignment,
    swerve: Option<usize>,
) -> Option<Vec<u32>> {
    let n = rules.n;
    for level in 0..LEVELS_PER_NODE * n {
        if budget.is_exhausted() {
            return None;
        }
        let succ = a.successors();
        let Some(cycle) = shortest_cycle(&succ, &rules) else {
            return route_of(&succ, a.total(inst, &rules) < rules.big);
        };
        let rank = if swerve == Some(level) { 2 } else { 1 };
        let (_, t, child) = cheapest_child(inst, &mut rules, &a, &cycle, rank, budget)?;
        for &mv in &cycle[..t] {
            if rules.kept_out[mv.0] == NONE {
                rules.keep(mv, true);
            }
        }
        rules.forbidden[cycle[t].0 * n + cycle[t].1] = true;
        a = child;
    }
    None
}

/// Child `t` of `a`: forbid the cycle's move `t`, keep its free moves before `t`. Returns the `rank`-th
/// cheapest child (1 or 2; the cheapest when there is no other) as `(cost, t, assignment)`. Children are tried
/// in the order of a lower bound (the parent's cost plus the least reduced cost of another move out of the
/// forbidden move's tail) and the rest skipped once the bound reaches the `rank`-th best cost so far; `rules`
/// is left as it was.
fn cheapest_child(
    inst: &PathInstance,
    rules: &mut Rules,
    a: &Assignment,
    cycle: &[(usize, usize)],
    rank: usize,
    budget: &Budget,
) -> Option<(f64, usize, Assignment)> {
    let n = rules.n;
    let parent = a.total(inst, rules);
    let free: Vec<usize> = (0..cycle.len())
        .filter(|&t| rules.kept_out[cycle[t].0] == NONE)
        .collect();
    let mut order: Vec<(f64, usize)> = free
        .iter()
        .map(|&t| {
            let (i, j) = cycle[t];
            let gap = (0..n)
                .filter(|&c| c != j)
                .map(|c| rules.cost(inst, i, c) - a.u[i + 1] - a.v[c + 1])
                .fold(f64::INFINITY, f64::min);
            (parent + gap, t)
        })
        .collect();
    order.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
    // The best `rank` children so far, cheapest first (ties: the first found).
    let mut best: Vec<(f64, usize, Assignment)> = Vec::with_capacity(rank + 1);
    for (bound, t) in order {
        if budget.is_exhausted() {
            return None;
        }
        if best.len() == rank && bound >= best[rank - 1].0 {
            break;
        }
        let before: Vec<(usize, usize)> = free.iter().filter(|&&s| s < t).map(|&s| cycle[s]).collect();
        before.iter().for_each(|&mv| rules.keep(mv, true));
        let mv = cycle[t];
        rules.forbidden[mv.0 * n + mv.1] = true;
        let child = a.without(inst, rules, mv);
        let total = child.total(inst, rules);
        rules.forbidden[mv.0 * n + mv.1] = false;
        before.iter().for_each(|&mv| rules.keep(mv, false));
        let at = best.iter().position(|(b, _, _)| total < *b).unwrap_or(best.len());
        best.insert(at, (total, t, child));
        best.truncate(rank);
    }
    best.pop()
}

fn route_of(succ: &[usize], allowed: bool) -> Option<Vec<u32>> {
    let n = succ.len();
    let mut route = Vec::with_capacity(n);
    let mut i = 0;
    while route.len() < n {
        route.push(i as u32);
        i = succ[i];
    }
    (allowed && route[n - 1] as usize == n - 1).then_some(route)
}

/// The number of cycles of the permutation `succ`.
fn count_cycles(succ: &[usize]) -> usize {
    let mut seen = vec![false; succ.len()];
    let mut k = 0;
    for s in 0..succ.len() {
        if !seen[s] {
            k += 1;
            let mut i = s;
            while !seen[i] {
                seen[i] = true;
                i = succ[i];
            }
        }
    }
    k
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exact::{held_karp, ExactConfig};
    use crate::heuristic::rng_from_seed;
    use rand::Rng;

    /// Uniform random costs in [1, 1000), integers: the class the dive is for.
    fn uniform(m: usize, seed: u64) -> PathInstance {
        let n = m + 2;
        let mut rng = rng_from_seed(seed);
        let costs: Vec<f64> = (0..n * n).map(|_| rng.random_range(1.0..1000.0f64).floor()).collect();
        PathInstance::new(m, |i, j| costs[i * n + j])
    }

    fn is_route(r: &[u32], n: usize) -> bool {
        let mut s = r.to_vec();
        s.sort_unstable();
        r[0] == 0 && r[n - 1] == n as u32 - 1 && s == (0..n as u32).collect::<Vec<_>>()
    }

    /// The cheapest assignment by trying every permutation (`n <= 7`).
    fn brute_assignment(inst: &PathInstance, rules: &Rules) -> f64 {
        fn go(inst: &PathInstance, rules: &Rules, i: usize, used: &mut Vec<bool>) -> f64 {
            if i == rules.n {
                return 0.0;
            }
            let mut best = f64::INFINITY;
            for j in 0..rules.n {
                if !used[j] {
                    used[j] = true;
                    best = best.min(rules.cost(inst, i, j) + go(inst, rules, i + 1, used));
                    used[j] = false;
                }
            }
            best
        }
        go(inst, rules, 0, &mut vec![false; rules.n])
    }

    #[test]
    fn assignments_are_optimal_and_children_cheapest() {
        for seed in 0..20 {
            let inst = uniform(5, seed);
            let mut rules = Rules::new(&inst);
            rules.keep((6, 0), true);
            let a = Assignment::solve(&inst, &rules);
            assert_eq!(a.total(&inst, &rules), brute_assignment(&inst, &rules), "seed {seed}");
            // Reduced costs stay non-negative (the potentials are feasible).
            for i in 0..7 {
                for j in 0..7 {
                    assert!(rules.cost(&inst, i, j) - a.u[i + 1] - a.v[j + 1] >= -1e-9);
                }
            }
            let succ = a.successors();
            let Some(cycle) = shortest_cycle(&succ, &rules) else {
                continue;
            };
            let (cost, t, child) = cheapest_child(&inst, &mut rules, &a, &cycle, 1, &Budget::unlimited()).unwrap();
            // Every child from scratch: the pruned search found the cheapest, and left the rules as they were.
            let mut cheapest = f64::INFINITY;
            for (s, &mv) in cycle.iter().enumerate() {
                let mut r = Rules::new(&inst);
                r.keep((6, 0), true);
                cycle[..s].iter().for_each(|&k| r.keep(k, true));
                r.forbidden[mv.0 * 7 + mv.1] = true;
                let from_scratch = Assignment::solve(&inst, &r).total(&inst, &r);
                cheapest = cheapest.min(from_scratch);
                if s == t {
                    assert_eq!(child.total(&inst, &r), from_scratch);
                }
            }
            assert_eq!(cost, cheapest, "seed {seed}");
            assert!(rules.forbidden.iter().all(|&f| !f));
            assert_eq!(rules.kept_out.iter().filter(|&&k| k != NONE).count(), 1);
        }
    }

    #[test]
    fn dive_routes_are_routes_no_cheaper_than_the_optimum() {
        let mut found = 0;
        for seed in 0..10 {
            let inst = uniform(9, seed);
            let opt = held_karp(&inst, &ExactConfig::default(), &Budget::unlimited())
                .unwrap()
                .unwrap();
            if let Some(r) = assignment_dives(&inst, &Budget::unlimited(), 1).pop() {
                assert!(is_route(&r, 11));
                assert!(inst.route_cost(&r) >= opt.cost - 1e-9);
                found += 1;
            }
        }
        assert!(found >= 8, "{found} of 10");
    }

    #[test]
    fn close_to_the_best_route_at_scale() {
        // At 150 nodes the dive alone is within 3% of the chained local search.
        let inst = uniform(150, 3);
        let dive = assignment_dives(&inst, &Budget::unlimited(), 1).pop().unwrap();
        assert!(is_route(&dive, 152));
        let chained = crate::heuristic::solve_path(
            &inst,
            &crate::heuristic::HeuristicConfig::default(),
            None,
            &mut rng_from_seed(1),
            &Budget::unlimited(),
        )
        .unwrap();
        assert!(inst.route_cost(&dive) < 1.03 * chained.cost);
    }

    #[test]
    fn several_dives_give_distinct_routes_the_first_the_single_dive() {
        let inst = uniform(120, 8);
        let single = assignment_dives(&inst, &Budget::unlimited(), 1);
        let four = assignment_dives(&inst, &Budget::unlimited(), 4);
        assert_eq!(single.len(), 1);
        assert_eq!(four[0], single[0]);
        assert!(four.len() >= 2, "{} routes", four.len());
        for (k, r) in four.iter().enumerate() {
            assert!(is_route(r, 122));
            assert!(four[..k].iter().all(|o| o != r));
        }
    }

    #[test]
    fn gives_up_on_nearly_symmetric_and_impossible_instances() {
        let mut rng = rng_from_seed(5);
        let pts: Vec<(f64, f64)> = (0..202).map(|_| (rng.random::<f64>(), rng.random::<f64>())).collect();
        let skew: Vec<f64> = (0..202 * 202).map(|_| rng.random_range(1.0..1.3)).collect();
        let near = PathInstance::new(200, |i, j| {
            (pts[i].0 - pts[j].0).hypot(pts[i].1 - pts[j].1) * skew[i * 202 + j]
        });
        assert_eq!(assignment_dives(&near, &Budget::unlimited(), 1).pop(), None);
        // No time: no route, however easy the instance.
        let spent = Budget::with_time_limit(std::time::Duration::ZERO);
        assert!(assignment_dives(&uniform(50, 1), &spent, 4).is_empty());
        assert!(!assignment_dives(&uniform(50, 1), &Budget::unlimited(), 4).is_empty());
        // Node 1 cannot be entered: no route, and the dive says so instead of using the move.
        let walled = PathInstance::new(4, |_, j| if j == 1 { f64::INFINITY } else { 1.0 });
        assert_eq!(assignment_dives(&walled, &Budget::unlimited(), 1).pop(), None);
    }
}
