//! Latency of one repair (`Rrtx::apply`) when a square obstacle of 1, 5 or 20 m appears across the current
//! root-to-goal path of a T-RRT* tree of 5k, 20k or 100k vertices, on a cluttered 100 m world, searching in
//! the clearance field as the supervisor does. The tree and its repair state are grown and built once,
//! outside the timing, and cloned for every iteration; the obstacle is already in the space (adding it,
//! which patches the field, is the caller's cost, measured separately as `space_update`).
//!
//! Each iteration asserts the answer: the goal's repaired cost is finite, never below the old one.

// `criterion_group!` defines a public function that cannot carry a doc comment.
#![allow(missing_docs)]

#[path = "setup/mod.rs"]
mod setup;

use std::time::Duration;

use criterion::{criterion_group, criterion_main, BatchSize, BenchmarkId, Criterion, SamplingMode};
use setup::{obstacle_across, scenario, with_obstacle, OBSTACLES, SIZES};

fn repair(c: &mut Criterion) {
    let mut group = c.benchmark_group("repair");
    group
        .sampling_mode(SamplingMode::Flat)
        .sample_size(20)
        .warm_up_time(Duration::from_secs(1));
    for n in SIZES {
        let s = scenario(n);
        let before = s.tree.cost(s.goal_vertex);
        eprintln!(
            "tree of {} vertices ({} iterations, grown in {:.2?}, repair state built in {:.2?}, radius {:.2} m, {} edges)",
            s.tree.len(),
            s.iterations,
            s.grow_time,
            s.build_time,
            s.rrtx.radius(),
            s.rrtx.edge_count()
        );
        for size in OBSTACLES {
            let shape = obstacle_across(&s, size);
            let (space, change) = with_obstacle(&s, &shape);
            let fast = space.fast();
            group.measurement_time(Duration::from_secs(if n >= 100_000 { 20 } else { 6 }));
            group.bench_with_input(
                BenchmarkId::new(format!("{}k", n / 1000), format!("{size}m")),
                &size,
                |b, _| {
                    b.iter_batched(
                        || (s.tree.clone(), s.rrtx.clone()),
                        |(mut tree, mut rrtx)| {
                            let stats = rrtx
                                .apply(&mut tree, &fast, std::slice::from_ref(&change))
                                .expect("in sync");
                            let after = tree.cost(s.goal_vertex);
                            assert!(
                                after.is_finite() && after >= before,
                                "a new obstacle never lowers a cost"
                            );
                            (tree, rrtx, stats)
                        },
                        BatchSize::PerIteration,
                    )
                },
            );
        }
    }
    group.finish();
    let s = scenario(SIZES[1]);
    let shape = obstacle_across(&s, 5.0);
    c.bench_function("space_update/20k/5m", |b| {
        b.iter_batched(
            || s.space.clone(),
            |mut space| tpp_dynamic::add_obstacle(&mut space, &shape),
            BatchSize::PerIteration,
        )
    });
}

criterion_group!(benches, repair);
criterion_main!(benches);
