//! Criterion benchmarks of the native solvers on seeded random asymmetric problems (one task per landmark,
//! round trip, 10% of moves missing). Each iteration solves from scratch, closure included; every result is
//! checked before timing starts.

// criterion_group! generates an undocumented function.
#![allow(missing_docs)]

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion};
use tpp_task::generate::{random_problem, GeneratorConfig};
use tpp_task::heuristic::rng_from_seed;
use tpp_task::{Budget, Exact, Heuristic, TaskPlanner, TaskProblem};

fn problem(task_landmarks: usize, seed: u64) -> TaskProblem {
    random_problem(&GeneratorConfig::new(task_landmarks), &mut rng_from_seed(seed))
}

fn exact(c: &mut Criterion) {
    let mut group = c.benchmark_group("exact");
    group.sample_size(10);
    for m in [12usize, 16, 18] {
        let p = problem(m, 42);
        let plan = Exact::default().solve(&p, &Budget::unlimited()).expect("exact plan");
        plan.check(&p).expect("valid plan");
        assert!(plan.optimal && plan.is_feasible());
        group.bench_with_input(BenchmarkId::from_parameter(m), &p, |b, p| {
            b.iter(|| {
                Exact::default()
                    .solve(black_box(p), &Budget::unlimited())
                    .expect("exact plan")
            })
        });
    }
    group.finish();
}

fn heuristic(c: &mut Criterion) {
    let mut group = c.benchmark_group("heuristic");
    group.sample_size(10);
    for m in [16usize, 50, 100] {
        let p = problem(m, 42);
        let plan = Heuristic::default()
            .solve(&p, &Budget::unlimited())
            .expect("heuristic plan");
        plan.check(&p).expect("valid plan");
        group.bench_with_input(BenchmarkId::from_parameter(m), &p, |b, p| {
            b.iter(|| {
                Heuristic::default()
                    .solve(black_box(p), &Budget::unlimited())
                    .expect("heuristic plan")
            })
        });
    }
    group.finish();
}

criterion_group!(benches, exact, heuristic);
criterion_main!(benches);
