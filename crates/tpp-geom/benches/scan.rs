//! One laser scan with its cell updates (ray casting, marking, clearing; not the planner's update), robot in
//! the middle of the generated 300 m cluttered world (`fixtures/cluttered-300.toml`), `sensor_range` 30 m,
//! `sensor_cell` 0.1 m, at 360 and 3,600 rays. Targets (issue 12): <= 0.5 ms at 360 rays, <= 5 ms at 3,600.
//!
//! `rays-only` is the ray casting alone. Two maps: `first` scans into an empty sensed map (everything it sees is new), `next` scans 0.2 m further
//! on into the map the first scan left (the steady state while driving). In `unknown` every obstacle is
//! unknown (every return marks a cell); in `as-generated` the world's known obstacles are the static map.

// `criterion_group!` defines a public function that cannot carry a doc comment.
#![allow(missing_docs)]

use std::path::Path;

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use tpp_geom::{point, Laser, ObstacleSet, Point, SensedMap, Space, TrueWorld, World};

fn world() -> World {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/cluttered-300.toml");
    tpp_geom::load_world(&path).expect("the fixture loads")
}

/// A free point near the middle of the world.
fn middle(world: &World) -> Point {
    let all = Space::from_world(world, ObstacleSet::All);
    let c = point(
        (world.bounds.min.x + world.bounds.max.x) / 2.0,
        (world.bounds.min.y + world.bounds.max.y) / 2.0,
    );
    (0..400)
        .map(|k| point(c.x + (k % 20) as f64 - 10.0, c.y + (k / 20) as f64 - 10.0))
        .find(|&q| all.is_free(q) && all.is_free(q + tpp_geom::Vector::new(0.2, 0.0)))
        .expect("a free point near the middle")
}

fn bench_scan(c: &mut Criterion) {
    let mut group = c.benchmark_group("scan");
    let base = world();
    let at = middle(&base);
    for (variant, all_unknown) in [("unknown", true), ("as-generated", false)] {
        let mut world = base.clone();
        if all_unknown {
            world.obstacles.iter_mut().for_each(|o| o.known = false);
        }
        let truth = TrueWorld::new(&world);
        let statics = Space::from_world(&world, ObstacleSet::Known);
        for rays in [360u32, 3600] {
            let laser = Laser::new(rays, 30.0, 0.0);
            let empty = SensedMap::new(world.bounds, 0.1);
            let scan = |map: &mut SensedMap, q: Point| {
                let mut rng = ChaCha8Rng::seed_from_u64(1);
                let ranges = laser.scan(&truth, q, 0.0, &mut rng);
                map.integrate(q, laser.directions(), &ranges, laser.range(), &statics)
            };
            let mut after_first = empty.clone();
            let first = scan(&mut after_first, at);
            assert!(first.added > 0 || !all_unknown, "the scan sees something");
            group.bench_function(format!("rays-only-{variant}-{rays}"), |b| {
                b.iter(|| laser.scan(&truth, at, 0.0, &mut ChaCha8Rng::seed_from_u64(1)))
            });
            group.bench_function(format!("first-{variant}-{rays}"), |b| {
                b.iter_batched_ref(|| empty.clone(), |map| scan(map, at), BatchSize::SmallInput)
            });
            let next = at + tpp_geom::Vector::new(0.2, 0.0);
            group.bench_function(format!("next-{variant}-{rays}"), |b| {
                b.iter_batched_ref(|| after_first.clone(), |map| scan(map, next), BatchSize::SmallInput)
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench_scan);
criterion_main!(benches);
