//! Iteration throughput of the multi-tree T-RRT* on the 100 m cluttered fixture (10 landmarks), and its
//! memory per vertex counted by a counting global allocator (arena, R-tree nodes with rstar's real
//! capacities, links, scratch space: everything the planner allocates).
//!
//! - `multi_tree/first_20000_iterations`: from empty trees (setup excluded);
//! - `multi_tree/1000_iterations_after_N`: 1000 further iterations of a forest already grown N iterations
//!   (about 0.5 s and 2 s of growth).
//!
//! Each input is seeded; the benches assert that the landmark graph gets connected.
//! Run: `cargo bench -p tpp-trrt --bench growth`.

// criterion_group! generates an undocumented function.
#![allow(missing_docs)]

use std::alloc::System;
use std::path::Path;

use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use rand::SeedableRng;
use stats_alloc::{StatsAlloc, INSTRUMENTED_SYSTEM};
use tpp_geom::{ObstacleSet, Point, Space, World};
use tpp_trrt::Planner;
use tpp_trrt::{field_spacing, ChaCha8Rng, Config, MultiTree};

/// The system allocator with byte counters (`stats_alloc`: no `unsafe` here, which the workspace forbids).
#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

/// Bytes live on the heap now.
fn live() -> isize {
    let s = GLOBAL.stats();
    s.bytes_allocated as isize - s.bytes_deallocated as isize
}

fn world() -> World {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/cluttered-100.toml");
    tpp_geom::load_world(&path).expect("fixtures/cluttered-100.toml loads")
}

fn setup(world: &World) -> (Space, Vec<Point>) {
    let mut space = Space::from_world(world, ObstacleSet::Known);
    space.build_field(field_spacing(&world.bounds));
    (space, world.landmarks.iter().map(|l| l.at).collect())
}

/// A forest grown `n` iterations with seed 1, and the heap bytes it holds (counted).
fn grown(space: &Space, landmarks: &[Point], n: u64) -> (MultiTree, ChaCha8Rng, isize) {
    let before = live();
    let fast = space.fast();
    let mut planner = MultiTree::new(Config::for_space(space), landmarks, &fast).expect("free landmarks");
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    planner.run_iterations(n, &fast, &mut rng);
    let bytes = live() - before;
    (planner, rng, bytes)
}

fn growth(c: &mut Criterion) {
    let world = world();
    let (space, landmarks) = setup(&world);
    let fast = space.fast();

    // Memory per vertex, counted, at the sizes of about 0.5, 2 and 10 s of growth.
    for n in [40_000u64, 150_000, 600_000] {
        let (planner, _, bytes) = grown(&space, &landmarks, n);
        assert!(planner.is_connected());
        eprintln!(
            "memory after {n} iterations: {} vertices, {} links, {:.1} bytes per vertex counted ({:.1} estimated)",
            planner.vertex_count(),
            planner.link_count(),
            bytes as f64 / planner.vertex_count() as f64,
            planner.memory_bytes() as f64 / planner.vertex_count() as f64
        );
    }

    let mut group = c.benchmark_group("multi_tree");
    group.sample_size(10);
    group.throughput(Throughput::Elements(20_000));
    group.bench_function("first_20000_iterations", |b| {
        b.iter_batched(
            || {
                let planner = MultiTree::new(Config::for_space(&space), &landmarks, &fast).unwrap();
                (planner, ChaCha8Rng::seed_from_u64(1))
            },
            |(mut planner, mut rng)| {
                planner.run_iterations(20_000, &fast, &mut rng);
                assert!(planner.is_connected());
                planner
            },
            BatchSize::LargeInput,
        )
    });
    for n in [40_000u64, 150_000] {
        let (planner, rng, _) = grown(&space, &landmarks, n);
        group.throughput(Throughput::Elements(1000));
        group.bench_function(format!("1000_iterations_after_{n}"), |b| {
            b.iter_batched(
                || (planner.clone(), rng.clone()),
                |(mut planner, mut rng)| {
                    planner.run_iterations(1000, &fast, &mut rng);
                    planner
                },
                BatchSize::LargeInput,
            )
        });
    }
    group.finish();
}

criterion_group!(benches, growth);
criterion_main!(benches);
