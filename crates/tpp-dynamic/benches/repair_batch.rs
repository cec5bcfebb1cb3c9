//! Latency of one repair (`Rrtx::apply`) of a batch of many small rectangles, as a global re-plan hands
//! the landmark trees every cell the robot sensed since the last re-plan (issue 24: 725 rectangles over 8
//! trees took 10.6 s, growing faster than the work units). The 20k-vertex tree of `repair.rs` in growth
//! order (as the landmark trees are), on the same cluttered 100 m world; the batch is `n` cells of 0.2 m in
//! clusters of 8 side by side (one scan's cells of one surface), the clusters strewn over the free space
//! with a fixed seed, each cluster's changes sharing its influence region (`add_obstacles`), the whole batch
//! handed to one `apply`.
//!
//! Before timing, each case prints its work units (`RepairStats::work_units`): the time per unit should not
//! grow with `n`. `TPP_BENCH_CELLS` (comma-separated) selects the batch sizes.
//!
//! `repair_batch/bounded/{n}` repairs the same batch through the bounded API (`Rrtx::begin_repair`, then
//! `Rrtx::repair_step` with a budget of 2,000 units until done), after checking once that it ends in the
//! costs of the one-call repair; it prints the longest step.

// `criterion_group!` defines a public function that cannot carry a doc comment.
#![allow(missing_docs)]

#[path = "setup/mod.rs"]
mod setup;

use std::time::{Duration, Instant};

use criterion::{criterion_group, criterion_main, BatchSize, BenchmarkId, Criterion, SamplingMode};
use rand::{Rng, SeedableRng};
use setup::{list, scenario_in_growth_order, Scenario, SIZES};
use tpp_dynamic::ObstacleChange;
use tpp_geom::{point, Real, Shape, Space};
use tpp_trrt::ChaCha8Rng;

/// Batch sizes (cells) benchmarked.
const CELLS: [usize; 3] = [100, 400, 1600];
/// Cells per cluster.
const CLUSTER: usize = 8;
/// Side of one cell, metres.
const CELL: Real = 0.2;
/// Work units per bounded step.
const STEP: u64 = 2_000;

/// The space with `n` cells added in clusters, and the changes to hand to one repair.
fn batch(s: &Scenario, n: usize) -> (Space, Vec<ObstacleChange>) {
    let mut space = s.space.clone();
    let mut rng = ChaCha8Rng::seed_from_u64(n as u64);
    let b = space.bounds();
    let mut changes = Vec::with_capacity(n);
    while changes.len() < n {
        let c = point(
            rng.random_range(b.min.x + 2.0..b.max.x - 2.0),
            rng.random_range(b.min.y + 2.0..b.max.y - 2.0),
        );
        // Clear of the landmarks (their trees' roots), in free space: a surface the robot sees.
        if (c - s.start).norm() < 3.0 || (c - s.goal).norm() < 3.0 || !space.is_free(c) {
            continue;
        }
        let horizontal = rng.random_bool(0.5);
        let cells: Vec<Shape> = (0..CLUSTER.min(n - changes.len()))
            .map(|k| {
                let o = CELL * k as Real;
                let min = if horizontal {
                    point(c.x + o, c.y)
                } else {
                    point(c.x, c.y + o)
                };
                Shape::Rect {
                    min,
                    max: point(min.x + CELL, min.y + CELL),
                }
            })
            .collect();
        changes.extend(
            tpp_dynamic::add_obstacles(&mut space, &cells)
                .into_iter()
                .map(|(_, c)| c),
        );
    }
    (space, changes)
}

fn repair_batch(c: &mut Criterion) {
    let mut group = c.benchmark_group("repair_batch");
    group
        .sampling_mode(SamplingMode::Flat)
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(8));
    let s = scenario_in_growth_order(SIZES[1]);
    for n in list("TPP_BENCH_CELLS", &CELLS) {
        let (space, changes) = batch(&s, n);
        let fast = space.fast();
        let (mut tree, mut rrtx) = (s.tree.clone(), s.rrtx.clone());
        let t0 = Instant::now();
        let stats = rrtx.apply(&mut tree, &fast, &changes).expect("in sync");
        let took = t0.elapsed();
        let units = stats.work_units();
        eprintln!(
            "repair_batch/{n}: {units} work units ({} region vertices, {} popped, {} edges evaluated) in {took:.2?}, {:.0} ns per unit",
            stats.region_vertices,
            stats.popped,
            stats.edges_evaluated,
            took.as_nanos() as Real / units.max(1) as Real
        );
        let (mut bt, mut br) = (s.tree.clone(), s.rrtx.clone());
        let t0 = Instant::now();
        br.begin_repair(&mut bt, &fast, &changes).expect("in sync");
        let mut longest = t0.elapsed();
        loop {
            let t = Instant::now();
            let done = br.repair_step(&mut bt, &fast, STEP).done;
            longest = longest.max(t.elapsed());
            if done {
                break;
            }
        }
        let same = tree.ids().all(|v| {
            let (a, b) = (tree.cost(v), bt.cost(v));
            a == b || (a - b).abs() <= 1e-9 * a.abs().max(1.0)
        });
        assert!(same, "the bounded repair ends where the one-call repair does");
        eprintln!("repair_batch/bounded/{n}: longest piece (begin or step of {STEP} units) {longest:.2?}");
        group.bench_with_input(BenchmarkId::new("bounded", n), &n, |b, _| {
            b.iter_batched(
                || (s.tree.clone(), s.rrtx.clone()),
                |(mut tree, mut rrtx)| {
                    rrtx.begin_repair(&mut tree, &fast, &changes).expect("in sync");
                    while !rrtx.repair_step(&mut tree, &fast, STEP).done {}
                    (tree, rrtx)
                },
                BatchSize::PerIteration,
            )
        });
        group.bench_with_input(BenchmarkId::new("apply", n), &n, |b, _| {
            b.iter_batched(
                || (s.tree.clone(), s.rrtx.clone()),
                |(mut tree, mut rrtx)| {
                    let stats = rrtx.apply(&mut tree, &fast, &changes).expect("in sync");
                    (tree, rrtx, stats)
                },
                BatchSize::PerIteration,
            )
        });
    }
    group.finish();
}

criterion_group!(benches, repair_batch);
criterion_main!(benches);
