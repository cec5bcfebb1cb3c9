//! Property tests of the native solvers against the brute-force oracle, on random problems with asymmetric
//! costs, missing moves, several tasks per landmark with costs, optional goals and random progress (tasks
//! done, the robot at a landmark or at a temporary landmark).

use proptest::prelude::*;
use rand::Rng;
use tpp_task::heuristic::rng_from_seed;
use tpp_task::oracle::brute_force;
use tpp_task::{
    Auto, Budget, Closure, CostMatrix, Exact, Heuristic, HeuristicConfig, Node, Position, Progress, TaskId, TaskPlan,
    TaskPlanner, TaskProblem, TemporaryLandmark,
};

/// A random problem with `n` landmarks, built from `seed`.
fn random_problem(n: usize, seed: u64, one_way: bool) -> TaskProblem {
    let mut rng = rng_from_seed(seed);
    let missing = [0.0, 0.2, 0.5][rng.random_range(0..3)];
    let mut flat = vec![0.0; n * n];
    for i in 0..n {
        for j in i + 1..n {
            let (ij, ji) = (i * n + j, j * n + i);
            if rng.random::<f64>() < missing {
                flat[ij] = f64::INFINITY;
                flat[ji] = f64::INFINITY;
                continue;
            }
            flat[ij] = rng.random_range(0..50) as f64;
            flat[ji] = rng.random_range(0..50) as f64;
            if one_way && rng.random::<f64>() < 0.3 {
                flat[ji] = f64::INFINITY;
            }
        }
    }
    let rows: Vec<Vec<f64>> = flat.chunks(n).map(<[f64]>::to_vec).collect();
    let names: Vec<String> = (0..n).map(|i| format!("L{i}")).collect();
    let start = rng.random_range(0..n);
    let mut p = TaskProblem::new(names, CostMatrix::from_rows(rows).unwrap(), &format!("L{start}")).unwrap();
    if rng.random::<bool>() {
        p.set_goal(Some(&format!("L{}", rng.random_range(0..n)))).unwrap();
    }
    for l in 0..n {
        for t in 0..rng.random_range(0..3) {
            let cost = if rng.random::<bool>() {
                0.0
            } else {
                rng.random_range(0..5) as f64
            };
            p.add_task(&format!("L{l}"), &format!("task{t}"), cost).unwrap();
        }
    }
    let done: Vec<TaskId> = (0..p.tasks().len() as u32)
        .filter(|_| rng.random::<f64>() < 0.2)
        .map(TaskId)
        .collect();
    let at = match rng.random_range(0..3) {
        0 => None,
        1 => Some(Position::Landmark(Node(rng.random_range(0..n as u32)))),
        _ => {
            let row = |rng: &mut tpp_task::heuristic::ChaCha8Rng| -> Vec<f64> {
                (0..n)
                    .map(|_| {
                        if rng.random::<f64>() < 0.3 {
                            f64::INFINITY
                        } else {
                            rng.random_range(0..30) as f64
                        }
                    })
                    .collect()
            };
            let (to, from) = (row(&mut rng), row(&mut rng));
            Some(Position::Temporary(TemporaryLandmark {
                name: "robot".into(),
                to,
                from,
            }))
        }
    };
    p.set_progress(Progress { done, at }).unwrap();
    p
}

fn served(p: &TaskProblem, plan: &TaskPlan) -> usize {
    p.pending_landmarks()
        .into_iter()
        .filter(|&l| l != p.origin() && Some(l) != p.goal() && !plan.unreachable.contains(&l))
        .count()
}

fn tol(x: f64) -> f64 {
    1e-9 * x.abs().max(1.0)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    #[test]
    fn exact_matches_brute_force(n in 1usize..=9, seed in any::<u64>(), one_way in any::<bool>()) {
        let p = random_problem(n, seed, one_way);
        let plan = Exact::default().solve(&p, &Budget::unlimited()).unwrap();
        prop_assert!(plan.check(&p).is_ok(), "{:?}", plan.check(&p));
        prop_assert!(plan.optimal);
        let (count, cost) = brute_force(&p).unwrap();
        // The reduction serves as many task landmarks as any route can.
        prop_assert_eq!(served(&p, &plan), count);
        if one_way {
            // Several maximal sets may exist; the chosen one can cost more than the cheapest.
            prop_assert!(plan.move_cost >= cost - tol(cost));
        } else {
            prop_assert!((plan.move_cost - cost).abs() <= tol(cost), "{} vs {}", plan.move_cost, cost);
        }
    }

    #[test]
    fn heuristic_is_valid_and_never_below_exact(n in 1usize..=9, seed in any::<u64>(), one_way in any::<bool>()) {
        let p = random_problem(n, seed, one_way);
        let exact = Exact::default().solve(&p, &Budget::unlimited()).unwrap();
        let config = HeuristicConfig { seed, kicks: Some(20) };
        let h = Heuristic { config }.solve(&p, &Budget::unlimited()).unwrap();
        prop_assert!(h.check(&p).is_ok(), "{:?}", h.check(&p));
        prop_assert_eq!(&h.unreachable, &exact.unreachable);
        prop_assert!(h.move_cost >= exact.move_cost - tol(exact.move_cost));
        prop_assert_eq!(h.task_cost, exact.task_cost);
        // Auto solves these exactly.
        let auto = Auto::default().solve(&p, &Budget::unlimited()).unwrap();
        prop_assert_eq!(auto.order, exact.order);
    }

    #[test]
    fn warm_starts_give_valid_plans(n in 2usize..=9, seed in any::<u64>(), warm in proptest::collection::vec(0u32..12, 0..12)) {
        let p = random_problem(n, seed, false);
        let warm: Vec<Node> = warm.into_iter().map(Node).collect();
        let plan = Heuristic::default().solve_warm(&p, &Budget::unlimited(), Some(&warm)).unwrap();
        prop_assert!(plan.check(&p).is_ok(), "{:?}", plan.check(&p));
        let again = Auto { max_exact: 0, ..Auto::default() }.solve_warm(&p, &Budget::unlimited(), Some(&plan.order)).unwrap();
        prop_assert!(again.check(&p).is_ok());
        prop_assert!(again.move_cost <= plan.move_cost + tol(plan.move_cost));
    }

    #[test]
    fn closure_paths_cost_what_the_closure_says(n in 1usize..=9, seed in any::<u64>()) {
        let p = random_problem(n, seed, true);
        let c = Closure::new(&p);
        for i in 0..p.node_count() {
            for j in 0..p.node_count() {
                let (a, b) = (Node::from_index(i), Node::from_index(j));
                match c.expand(a, b) {
                    Some(path) => {
                        prop_assert_eq!(path.first(), Some(&a));
                        prop_assert_eq!(path.last(), Some(&b));
                        let cost: f64 = path.windows(2).map(|w| p.cost(w[0], w[1])).sum();
                        prop_assert!((cost - c.cost(a, b)).abs() <= tol(cost));
                        prop_assert!(cost <= p.cost(a, b) + tol(cost));
                    }
                    None => prop_assert!(!c.cost(a, b).is_finite()),
                }
            }
        }
    }
}

#[test]
fn heuristic_is_deterministic_for_a_seed() {
    let p = tpp_task::generate::random_problem(&tpp_task::generate::GeneratorConfig::new(40), &mut rng_from_seed(3));
    let h = Heuristic {
        config: HeuristicConfig {
            seed: 9,
            kicks: Some(25),
        },
    };
    let a = h.solve(&p, &Budget::unlimited()).unwrap();
    let b = h.solve(&p, &Budget::unlimited()).unwrap();
    assert_eq!(a, b);
    a.check(&p).unwrap();
}

/// Issue 13's exact target: 25 task landmarks proven optimal, symmetric (the problems `plan` makes) and
/// asymmetric, no costlier than the heuristic's route. (Timed in the task bench; the budget here only guards
/// against a hang in a debug build.)
#[test]
fn auto_proves_twenty_five_landmarks() {
    for asymmetry in [0.0, 0.3] {
        for seed in 0..2 {
            let mut config = tpp_task::generate::GeneratorConfig::new(25);
            config.missing = 0.0;
            config.asymmetry = asymmetry;
            let p = tpp_task::generate::random_problem(&config, &mut rng_from_seed(40 + seed));
            let budget = Budget::with_time_limit(std::time::Duration::from_secs(60));
            let plan = Auto::default().solve(&p, &budget).unwrap();
            plan.check(&p).unwrap();
            assert!(plan.optimal, "asymmetry {asymmetry}, seed {seed}");
            let heuristic = Heuristic::default().solve(&p, &Budget::unlimited()).unwrap();
            assert!(plan.move_cost <= heuristic.move_cost + 1e-9 * heuristic.move_cost);
        }
    }
}
