//! Latency of one repair (`Rrtx::apply`) when a square obstacle of 1, 5 or 20 m appears across the current
//! root-to-goal path of a T-RRT* tree of 5k, 20k or 100k vertices, on a cluttered 100 m world, searching in
//! the clearance field as the supervisor does. The tree and its repair state are grown and built once,
//! outside the timing, and cloned for every iteration; the obstacle is already in the space (adding it,
//! which patches the field, is the caller's cost, measured separately as `space_update`).
//!
//! The trees are numbered along a Hilbert curve, as the local corrector numbers `T_new` and the global
//! re-planner the landmark trees; `repair/growth_order/...` repeats the 20k / 5 m case on the same tree in
//! growth order, to show what the numbering is worth in every run.
//!
//! `TPP_BENCH_SIZES` and `TPP_BENCH_OBSTACLES` (comma-separated) select the cases, as in `from_scratch.rs`.
//!
//! Each iteration asserts the answer: the goal's repaired cost is finite, never below the old one.
//!
//! `repair_toward` times the same repairs with RRT^X's robot-targeted early stop (`Rrtx::apply_toward`), the
//! robot on the current path 25% of its length from the goal (upstream of the obstacle, which sits at the
//! middle), reconnecting within the repair radius. Before timing, one run checks that the robot's
//! connection cost equals the exhaustive repair's (relative 1e-9).

// `criterion_group!` defines a public function that cannot carry a doc comment.
#![allow(missing_docs)]

#[path = "setup/mod.rs"]
mod setup;

use std::time::Duration;

use criterion::measurement::WallTime;
use criterion::{criterion_group, criterion_main, BatchSize, BenchmarkGroup, BenchmarkId, Criterion, SamplingMode};
use setup::{
    list, obstacle_across, robot_on_path, scenario, scenario_in_growth_order, with_obstacle, Scenario, OBSTACLES, SIZES,
};
use tpp_dynamic::{connect_point, RobotTarget};

fn repair(c: &mut Criterion) {
    let mut group = c.benchmark_group("repair");
    group
        .sampling_mode(SamplingMode::Flat)
        .sample_size(20)
        .warm_up_time(Duration::from_secs(1));
    let sizes = list("TPP_BENCH_SIZES", &SIZES);
    for &n in &sizes {
        let s = scenario(n);
        describe(&s, "");
        for size in list("TPP_BENCH_OBSTACLES", &OBSTACLES) {
            bench_case(&mut group, &s, "", size);
        }
    }
    // The same 20k tree in growth order, as global re-planning repairs the landmark trees: what numbering
    // the vertices along the curve is worth, side by side.
    if sizes.contains(&SIZES[1]) {
        let s = scenario_in_growth_order(SIZES[1]);
        describe(&s, "growth_order/");
        bench_case(&mut group, &s, "growth_order/", 5.0);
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

/// Prints the scenario's tree and repair state.
fn describe(s: &Scenario, prefix: &str) {
    eprintln!(
        "{prefix}tree of {} vertices ({} iterations, grown in {:.2?}, repair state built in {:.2?}, radius {:.2} m, {} edges)",
        s.tree.len(),
        s.iterations,
        s.grow_time,
        s.build_time,
        s.rrtx.radius(),
        s.rrtx.edge_count()
    );
}

/// The exhaustive and the early-stopped repair of scenario `s` after an obstacle of `size` metres, named
/// `{prefix}{n}k/{size}m` and `{prefix}toward/{n}k/{size}m`.
fn bench_case(group: &mut BenchmarkGroup<'_, WallTime>, s: &Scenario, prefix: &str, size: f64) {
    let n = s.tree.len() / 1000 * 1000;
    let before = s.tree.cost(s.goal_vertex);
    let shape = obstacle_across(s, size);
    let (space, change) = with_obstacle(s, &shape);
    let fast = space.fast();
    group.measurement_time(Duration::from_secs(if n >= 100_000 { 20 } else { 6 }));
    group.bench_with_input(
        BenchmarkId::new(format!("{prefix}{}k", n / 1000), format!("{size}m")),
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
    let target = RobotTarget {
        point: robot_on_path(s, 0.25),
        radius: s.rrtx.radius(),
    };
    let (mut tree, mut rrtx) = (s.tree.clone(), s.rrtx.clone());
    let full = rrtx
        .apply(&mut tree, &fast, std::slice::from_ref(&change))
        .expect("in sync");
    let exhaustive = connect_point(&tree, target.point, target.radius, &fast).map(|c| c.cost);
    let (mut tree, mut rrtx) = (s.tree.clone(), s.rrtx.clone());
    let stats = rrtx
        .apply_toward(&mut tree, &fast, std::slice::from_ref(&change), &target)
        .expect("in sync");
    let early = connect_point(&tree, target.point, target.radius, &fast).map(|c| c.cost);
    assert!(
        match (exhaustive, early) {
            (Some(a), Some(b)) => (a - b).abs() <= 1e-9 * a.abs().max(1.0),
            (a, b) => a == b,
        },
        "the early stop changed the robot's cost: {early:?} vs {exhaustive:?}"
    );
    eprintln!(
        "{prefix}{}k/{size}m: exhaustive popped {}; toward the robot popped {} (left queued {}), robot cost {early:?}",
        n / 1000,
        full.popped,
        stats.popped,
        rrtx.queued()
    );
    group.bench_with_input(
        BenchmarkId::new(format!("{prefix}toward/{}k", n / 1000), format!("{size}m")),
        &size,
        |b, _| {
            b.iter_batched(
                || (s.tree.clone(), s.rrtx.clone()),
                |(mut tree, mut rrtx)| {
                    let stats = rrtx
                        .apply_toward(&mut tree, &fast, std::slice::from_ref(&change), &target)
                        .expect("in sync");
                    (tree, rrtx, stats)
                },
                BatchSize::PerIteration,
            )
        },
    );
}

criterion_group!(benches, repair);
criterion_main!(benches);
