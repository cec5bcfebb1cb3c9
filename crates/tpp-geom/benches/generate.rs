//! World generation time: the paper's three sizes (50, 100, 300 m) for the cluttered world and both
//! structured layouts, with the default settings (8 landmarks, seed 1). Each run asserts the world it made,
//! so a generator that gave up early cannot look fast.

// `criterion_group!` defines a public function that cannot carry a doc comment.
#![allow(missing_docs)]

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use tpp_geom::generate::{generate, GeneratorConfig, Layout, WorldKind};

fn bench_generate(c: &mut Criterion) {
    let mut group = c.benchmark_group("generate");
    group.sample_size(10);
    for kind in [
        WorldKind::Cluttered,
        WorldKind::Structured(Layout::Rooms),
        WorldKind::Structured(Layout::Blocks),
    ] {
        for size in [50.0, 100.0, 300.0] {
            let config = GeneratorConfig::for_size(kind, size);
            group.bench_function(format!("{}-{size}", kind.name()), |b| {
                b.iter(|| {
                    let world = generate(black_box(&config)).expect("default worlds generate");
                    assert_eq!(world.landmarks.len(), 8);
                    assert!(!world.obstacles.is_empty());
                    world
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench_generate);
criterion_main!(benches);
