//! The heuristic solver: construction, then chained local search.
//!
//! 1. **Construction**: nearest neighbour and cheapest insertion (Rosenkrantz, Stearns and Lewis 1977); the
//!    cheaper route is kept. A warm start (the previous plan's order, completed by cheapest insertion) competes
//!    with them. Beyond [`FULL_UP_TO`] task landmarks on asymmetric costs, the assignment dive (Zhang's
//!    truncated branch and bound, the `dive` module) competes too: on random asymmetric costs it starts within a
//!    fraction of a percent of the optimum, where the kicks alone stayed about 1% above LKH-3 at 200 landmarks.
//! 2. **Local search** to a local optimum of Or-opt, 2-opt and Or-3opt, all evaluated with directed costs
//!    (see the `local` module).
//! 3. **Chained local search** in the manner of chained Lin-Kernighan (Martin, Otto and Felten 1991;
//!    Applegate, Cook and Rohe 2003): a random double-bridge kick (the segment exchange `A B C D -> A C B D`,
//!    which needs no reversal and so suits asymmetric costs), local search again, and keep the result when it
//!    is no worse; beyond [`FULL_UP_TO`] task landmarks when it is at most a little worse (threshold
//!    accepting, the best route seen is kept). From 31 to 300 task landmarks four such chains from the same
//!    start share the kicks and the time, and the cheaper result is kept. The number of kicks is an iteration budget, so the result depends only on the instance, the
//!    configuration and the seed; the time budget is only a cap.
//!
//! Complexity per local search pass: O(m^2) for Or-opt and 2-opt, O(m^3) for Or-3opt.

pub(crate) mod construct;
pub(crate) mod dive;
pub(crate) mod fast;
pub(crate) mod local;

use rand::Rng;
use rand::SeedableRng;
pub use rand_chacha::ChaCha8Rng;

use crate::budget::Budget;
use crate::exact::Route;
use crate::prepared::PathInstance;

/// Default seed of [`HeuristicConfig`].
pub const DEFAULT_SEED: u64 = 1;

/// Settings of the heuristic solver.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct HeuristicConfig {
    /// Seed of the kicks. Default [`DEFAULT_SEED`].
    pub seed: u64,
    /// Kicks of the chained local search; `None` picks by size ([`default_kicks`]).
    pub kicks: Option<u32>,
}

impl Default for HeuristicConfig {
    fn default() -> Self {
        Self {
            seed: DEFAULT_SEED,
            kicks: None,
        }
    }
}

/// Kicks used when [`HeuristicConfig::kicks`] is `None`, for `m` task landmarks: many for small problems, where
/// a kick is cheap and near-optimality is expected, fewer per node for large ones (45 per node up to 200
/// task landmarks, where the kicks are wider; 40 beyond). At 200 landmarks 60 per node took 0.93 s of a 1 s
/// deadline on a 2-core machine at load 5, so the deadline rather than the kicks ended the search; 45 took
/// 0.72 s there.
pub fn default_kicks(m: usize) -> u32 {
    let per_node = if m <= fast::WIDE_KICKS_UP_TO { 45 } else { 40 };
    match m {
        0..=3 => 0,
        4..=FULL_UP_TO => 300,
        _ => u32::try_from(m.saturating_mul(per_node)).unwrap_or(u32::MAX),
    }
}

/// The most task landmarks searched with the full neighbourhoods of the `local` module; larger instances use
/// the neighbour-list search of the `fast` module, whose kicks cost about O(m) instead of O(m^3).
pub const FULL_UP_TO: usize = 30;

/// Assignment dives up to [`CHAINS_UP_TO`] task landmarks on asymmetric costs (see `solve_large`).
const DIVES: usize = 4;

/// Independent chains of kicks from [`FULL_UP_TO`] to [`CHAINS_UP_TO`] task landmarks (see `solve_large`).
const CHAINS: u32 = 4;
/// Beyond this many task landmarks one chain: there the time limit, not the kicks, ends the search, and two
/// chains of half the time each ended higher at 1,000 landmarks.
const CHAINS_UP_TO: usize = 300;

/// Up to this many task landmarks the cheapest insertion (O(m^3)) competes with nearest neighbour.
const INSERTION_UP_TO: usize = 200;

/// A good route of `instance`; `None` when no finite route was found. `warm` is an optional previous order of
/// interior indices (`1..=m`; unknown or repeated entries are ignored, missing ones inserted).
///
/// # Example
/// ```
/// use tpp_task::heuristic::{solve_path, ChaCha8Rng, HeuristicConfig};
/// use tpp_task::{Budget, PathInstance};
/// use rand::SeedableRng;
/// // Six points on a line, walking left costs double: the best route goes left to right.
/// let inst = PathInstance::new(6, |i, j| if j >= i { (j - i) as f64 } else { 2.0 * (i - j) as f64 });
/// let mut rng = ChaCha8Rng::seed_from_u64(1);
/// let route = solve_path(&inst, &HeuristicConfig::default(), Some(&[3, 1, 2]), &mut rng, &Budget::unlimited()).unwrap();
/// assert_eq!(route.interior, vec![1, 2, 3, 4, 5, 6]);
/// assert_eq!(route.cost, 7.0);
/// ```
pub fn solve_path(
    instance: &PathInstance,
    config: &HeuristicConfig,
    warm: Option<&[u32]>,
    rng: &mut ChaCha8Rng,
    budget: &Budget,
) -> Option<Route> {
    let m = instance.interior();
    if m > FULL_UP_TO {
        return solve_large(instance, config, warm, rng, budget);
    }
    let mut scratch = local::Prefix::default();
    let mut starts = vec![
        construct::nearest_neighbour(instance),
        construct::cheapest_insertion(instance),
    ];
    if let Some(w) = warm {
        starts.insert(0, construct::complete(instance, w));
    }
    let mut best: Option<(f64, Vec<u32>)> = None;
    for mut route in starts {
        let cost = local::local_search(instance, &mut route, &mut scratch);
        if best.as_ref().is_none_or(|(bc, _)| cost < *bc) {
            best = Some((cost, route));
        }
        if warm.is_some() && best.as_ref().is_some_and(|(c, _)| c.is_finite()) {
            // A finite warm start is the point of warm starting: skip the fresh constructions.
            break;
        }
    }
    let (mut cost, mut route) = best?;
    let kicks = config.kicks.unwrap_or_else(|| default_kicks(m));
    if m >= 2 && cost.is_finite() {
        let mut candidate = route.clone();
        for _ in 0..kicks {
            if budget.is_exhausted() {
                break;
            }
            candidate.clone_from(&route);
            double_bridge(&mut candidate, rng);
            let c = local::local_search(instance, &mut candidate, &mut scratch);
            if c <= cost {
                cost = c;
                std::mem::swap(&mut route, &mut candidate);
            }
        }
    }
    finite_route(instance, cost, &route)
}

fn finite_route(instance: &PathInstance, cost: f64, route: &[u32]) -> Option<Route> {
    cost.is_finite().then(|| Route {
        interior: route[1..route.len() - 1].to_vec(),
        cost: instance.route_cost(route),
    })
}

/// [`solve_path`] beyond [`FULL_UP_TO`] task landmarks: nearest neighbour (and cheapest insertion up to
/// [`INSERTION_UP_TO`], and the assignment dive on asymmetric costs), neighbour-list local search, then chained
/// local kicks.
fn solve_large(
    instance: &PathInstance,
    config: &HeuristicConfig,
    warm: Option<&[u32]>,
    rng: &mut ChaCha8Rng,
    budget: &Budget,
) -> Option<Route> {
    let m = instance.interior();
    let mut starts = Vec::new();
    if let Some(w) = warm {
        starts.push(construct::complete(instance, w));
    }
    starts.push(construct::nearest_neighbour(instance));
    if m <= INSERTION_UP_TO && warm.is_none() {
        starts.push(construct::cheapest_insertion(instance));
    }
    if !crate::bnb::is_symmetric(instance) {
        // On asymmetric costs the assignment dives start close to the optimum (see the `dive` module). Four
        // dives instead of one took the worst gap to LKH-3 on 10 uniform random problems of 200 landmarks from
        // +0.48% to +0.06% (mean +0.048% to +0.006%); beyond 300 landmarks one dive costs a good part of the
        // time.
        let dives = if m <= CHAINS_UP_TO { DIVES } else { 1 };
        starts.extend(dive::assignment_dives(instance, budget, dives));
    }
    let mut best: Option<(f64, Vec<u32>)> = None;
    for route in starts {
        let mut search = fast::Search::new(instance, route);
        let cost = search.optimise_all(budget);
        if best.as_ref().is_none_or(|(bc, _)| cost < *bc) {
            best = Some((cost, search.route().to_vec()));
        }
        if warm.is_some() && cost.is_finite() {
            break;
        }
    }
    let (_, route) = best?;
    let kicks = config.kicks.unwrap_or_else(|| default_kicks(m));
    // Independent chains from the same start, each with its share of the kicks and of the time left: one long
    // chain tends to settle in one deep basin, and two halves end lower on average (about 0.03% of the cost at
    // 200 landmarks, measured on 10 problems of each kind). With threshold accepting (see `fast::SLACK`) four
    // chains and 60 kicks per node took the mean gap to LKH-3 on 16 problems of 200 landmarks from +0.048% to
    // +0.031% (skewed) and +0.076% to +0.023% (euclid) against two chains and 40; with wider kicks
    // (`fast::WIDE_KICK_SPAN`) and 45 kicks per node it was +0.013% (skewed), +0.028% (euclid), +0.022% (uniform).
    let chains = if m <= CHAINS_UP_TO { CHAINS } else { 1 };
    let mut top: Option<(f64, Vec<u32>)> = None;
    for run in 0..chains {
        let mut search = fast::Search::new(instance, route.clone());
        let share = budget.share(1.0 / f64::from(chains - run));
        let cost = search.chain(kicks / chains + u32::from(run < kicks % chains), rng, &share);
        if top.as_ref().is_none_or(|(c, _)| cost < *c) {
            top = Some((cost, search.route().to_vec()));
        }
    }
    let (cost, r) = top?;
    finite_route(instance, cost, &r)
}

/// A double-bridge kick on the interior: three random cut points `a < b < c` and `A B C D -> A C B D`.
fn double_bridge(route: &mut [u32], rng: &mut ChaCha8Rng) {
    let len = route.len();
    // Cut points lie in 1..=len-1 so the start and end stay put; m >= 2 gives room for three.
    if len < 4 {
        return;
    }
    let mut cuts = [0usize; 3];
    loop {
        for c in &mut cuts {
            *c = rng.random_range(1..len);
        }
        cuts.sort_unstable();
        if cuts[0] < cuts[1] && cuts[1] < cuts[2] {
            break;
        }
    }
    let [a, b, c] = cuts;
    route[a..c].rotate_left(b - a);
}

/// A generator seeded from `seed`.
pub fn rng_from_seed(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exact::{held_karp, ExactConfig};

    fn random_instance(m: usize, seed: u64) -> PathInstance {
        let mut rng = rng_from_seed(seed);
        let pts: Vec<(f64, f64)> = (0..m + 2)
            .map(|_| (rng.random_range(0.0..100.0), rng.random_range(0.0..100.0)))
            .collect();
        let skew: Vec<f64> = (0..(m + 2) * (m + 2)).map(|_| rng.random_range(1.0..1.3)).collect();
        PathInstance::new(m, |i, j| {
            let (a, b) = (pts[i], pts[j]);
            ((a.0 - b.0).hypot(a.1 - b.1)) * skew[i * (m + 2) + j]
        })
    }

    #[test]
    fn near_optimal_on_small_asymmetric_instances() {
        let mut total_gap = 0.0;
        for seed in 0..6 {
            let inst = random_instance(9, seed);
            let opt = held_karp(&inst, &ExactConfig::default(), &Budget::unlimited())
                .unwrap()
                .unwrap();
            let mut rng = rng_from_seed(3);
            let h = solve_path(&inst, &HeuristicConfig::default(), None, &mut rng, &Budget::unlimited()).unwrap();
            assert!(h.cost >= opt.cost - 1e-9);
            total_gap += h.cost / opt.cost - 1.0;
        }
        assert!(total_gap / 6.0 < 0.01, "mean gap {}", total_gap / 6.0);
    }

    /// Two runs with the same seed give the same route.
    fn assert_deterministic(m: usize, instance_seed: u64, seed: u64, kicks: u32) {
        let inst = random_instance(m, instance_seed);
        let config = HeuristicConfig {
            seed,
            kicks: Some(kicks),
        };
        let run = || solve_path(&inst, &config, None, &mut rng_from_seed(seed), &Budget::unlimited()).unwrap();
        assert_eq!(run(), run());
    }

    #[test]
    fn deterministic_for_a_seed() {
        assert_deterministic(25, 11, 5, 30);
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(24))]

        /// On both sides of FULL_UP_TO: never worse than either construction, and a permutation.
        #[test]
        fn never_worse_than_its_construction(m in 2usize..70, seed in 0u64..1000, kicks in 0u32..50) {
            let inst = random_instance(m, seed);
            let config = HeuristicConfig { seed, kicks: Some(kicks) };
            let r = solve_path(&inst, &config, None, &mut rng_from_seed(seed), &Budget::unlimited()).unwrap();
            let nn = inst.route_cost(&construct::nearest_neighbour(&inst));
            let ci = inst.route_cost(&construct::cheapest_insertion(&inst));
            proptest::prop_assert!(r.cost <= nn.min(ci) + 1e-9, "{} vs {nn} / {ci}", r.cost);
            let mut s = r.interior.clone();
            s.sort_unstable();
            proptest::prop_assert_eq!(s, (1..=m as u32).collect::<Vec<_>>());
        }
    }

    #[test]
    fn deterministic_for_a_seed_at_scale() {
        assert_deterministic(300, 2, 4, 200);
    }

    #[test]
    fn double_bridge_keeps_ends_and_nodes() {
        let mut rng = rng_from_seed(9);
        for _ in 0..50 {
            let mut r: Vec<u32> = (0..9).collect();
            double_bridge(&mut r, &mut rng);
            assert_eq!((r[0], r[8]), (0, 8));
            let mut s = r.clone();
            s.sort_unstable();
            assert_eq!(s, (0..9).collect::<Vec<u32>>());
        }
    }
}
