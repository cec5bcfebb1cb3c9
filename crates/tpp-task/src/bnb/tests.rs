use proptest::prelude::*;
use rand::Rng;

use super::*;
use crate::exact::{held_karp, ExactConfig};
use crate::heuristic::rng_from_seed;

/// A random instance with `m` interior nodes: symmetric (Euclidean) or not, with or without a goal (without:
/// the end is a dummy reached from everywhere at cost 0, as `PreparedProblem` makes it).
fn instance(m: usize, seed: u64, symmetric: bool, goal: bool) -> PathInstance {
    let mut rng = rng_from_seed(seed);
    let n = m + 2;
    let pts: Vec<(f64, f64)> = (0..n)
        .map(|_| (rng.random_range(0.0..100.0), rng.random_range(0.0..100.0)))
        .collect();
    let skew: Vec<f64> = (0..n * n).map(|_| rng.random_range(1.0..1.5)).collect();
    PathInstance::new(m, |i, j| {
        if !goal && j == n - 1 {
            return 0.0;
        }
        if !goal && i == n - 1 {
            return f64::INFINITY;
        }
        let d = (pts[i].0 - pts[j].0).hypot(pts[i].1 - pts[j].1).round();
        if symmetric {
            d
        } else {
            (d * skew[i * n + j]).round()
        }
    })
}

fn optimum(inst: &PathInstance) -> f64 {
    held_karp(inst, &ExactConfig::default(), &Budget::unlimited())
        .unwrap()
        .map_or(f64::INFINITY, |r| r.cost)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn equals_held_karp(m in 0usize..10, seed in 0u64..10_000, symmetric: bool, goal: bool) {
        let inst = instance(m, seed, symmetric, goal);
        let want = optimum(&inst);
        let got = branch_and_bound(&inst, None, &Budget::unlimited()).unwrap();
        let got_cost = got.as_ref().map_or(f64::INFINITY, |r| r.cost);
        prop_assert!((got_cost - want).abs() <= 1e-9 * want.max(1.0), "{got_cost} vs {want}");
        if let Some(r) = got {
            let mut s = r.interior.clone();
            s.sort_unstable();
            prop_assert_eq!(s, (1..=m as u32).collect::<Vec<_>>());
        }
    }

    #[test]
    fn bound_never_exceeds_the_optimum(m in 2usize..10, seed in 0u64..10_000, goal: bool) {
        let inst = instance(m, seed, true, goal);
        prop_assert!(is_symmetric(&inst));
        let want = optimum(&inst);
        let lb = root_bound(&inst);
        prop_assert!(lb <= want + 1e-9 * want.max(1.0), "bound {lb} > optimum {want}");
    }

    #[test]
    fn asymmetric_bound_never_exceeds_the_optimum(m in 2usize..10, seed in 0u64..10_000, goal: bool) {
        let inst = instance(m, seed, false, goal);
        let want = optimum(&inst);
        let nodes: Vec<usize> = (0..m + 2).collect();
        let mut pi = vec![0.0; m + 2];
        let (lb, path) = arbor::ascent_with_path(&inst, &nodes, &mut pi, want, 400);
        prop_assert!(lb <= want + 1e-9 * want.max(1.0), "bound {lb} > optimum {want}");
        if let Some(p) = path {
            let mut full = vec![0];
            full.extend(p);
            full.push(m as u32 + 1);
            prop_assert!((inst.route_cost(&full) - want).abs() <= 1e-9 * want.max(1.0));
        }
        prop_assert!(root_bound(&inst) <= want + 1e-9 * want.max(1.0));
    }

    #[test]
    fn assignment_bound_never_exceeds_the_optimum(m in 1usize..9, seed in 0u64..10_000, goal: bool) {
        let inst = instance(m, seed, false, goal);
        let nodes: Vec<usize> = (0..m + 2).collect();
        let lb = assign::assignment_bound(&inst, &nodes);
        prop_assert!(lb <= optimum(&inst) + 1e-9);
    }
}

#[test]
fn an_incumbent_is_kept_or_beaten() {
    let inst = instance(12, 3, true, true);
    let want = optimum(&inst);
    let bad = Route {
        interior: (1..=12).collect(),
        cost: inst.route_cost(&(0..14).collect::<Vec<_>>()),
    };
    let got = branch_and_bound(&inst, Some(&bad), &Budget::unlimited())
        .unwrap()
        .unwrap();
    assert!((got.cost - want).abs() <= 1e-9 * want);
    assert!(
        root_bound(&inst) > 0.9 * want,
        "the Lagrangian bound is tight on Euclidean instances"
    );
}

/// On near-symmetric asymmetric costs (the skew of a robot map) the arborescence bound is close to the
/// optimum, where assignments close 2-cycles.
#[test]
fn arborescence_bound_is_tight_on_skewed_instances() {
    for seed in 0..3 {
        let inst = instance(12, seed, false, true);
        let want = optimum(&inst);
        let nodes: Vec<usize> = (0..14).collect();
        let assignment = assign::assignment_bound(&inst, &nodes);
        let lb = root_bound(&inst);
        assert!(lb > 0.93 * want, "seed {seed}: bound {lb}, optimum {want}");
        assert!(
            lb >= assignment - 1e-9 * want,
            "seed {seed}: {lb} < assignment {assignment}"
        );
    }
}

#[test]
fn infinite_moves_and_no_route() {
    let inf = f64::INFINITY;
    // Only 0 -> 1 -> 2 -> 3 is finite.
    let inst = PathInstance::new(2, |i, j| if j == i + 1 { 1.0 } else { inf });
    let r = branch_and_bound(&inst, None, &Budget::unlimited()).unwrap().unwrap();
    assert_eq!(r.interior, vec![1, 2]);
    let none = PathInstance::new(2, |_, j| if j == 3 { inf } else { 1.0 });
    assert_eq!(branch_and_bound(&none, None, &Budget::unlimited()).unwrap(), None);
}

#[test]
fn out_of_time() {
    let inst = instance(25, 1, false, true);
    let budget = Budget::with_time_limit(std::time::Duration::ZERO);
    assert_eq!(branch_and_bound(&inst, None, &budget), Err(ExactError::OutOfTime));
}

/// The proptest regression (`m = 2, seed = 6170, goal = false`): "asymmetric" costs whose one interior pair
/// rounds to equal costs, so the instance counts as symmetric and takes the spanning-tree bound, which lands
/// one rounding step below the assignment bound (55.999... against 56). Bounds are compared with a tolerance.
#[test]
fn rounded_to_symmetric_instance() {
    let inst = instance(2, 6170, false, false);
    assert!(is_symmetric(&inst));
    let want = optimum(&inst);
    let nodes: Vec<usize> = (0..4).collect();
    let tol = 1e-9 * want.max(1.0);
    assert!(root_bound(&inst) <= want + tol);
    assert!(root_bound(&inst) >= assign::assignment_bound(&inst, &nodes) - tol);
    let mut pi = vec![0.0; 4];
    let (lb, path) = arbor::ascent_with_path(&inst, &nodes, &mut pi, want, 400);
    assert!(lb <= want + tol);
    assert_eq!(path, Some(vec![2, 1]));
    let got = branch_and_bound(&inst, None, &Budget::unlimited()).unwrap().unwrap();
    assert_eq!(got.cost, want);
}

/// Beyond the proptest's sizes: asymmetric and symmetric instances of 16 task landmarks, against Held-Karp.
#[test]
fn equals_held_karp_at_sixteen() {
    for seed in 0..4 {
        for symmetric in [false, true] {
            let inst = instance(16, 100 + seed, symmetric, seed % 2 == 0);
            let want = optimum(&inst);
            let got = branch_and_bound(&inst, None, &Budget::unlimited()).unwrap().unwrap();
            assert!(
                (got.cost - want).abs() <= 1e-9 * want,
                "seed {seed}: {} vs {want}",
                got.cost
            );
        }
    }
}
