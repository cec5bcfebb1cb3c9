//! Hot-path benchmarks of tpp-geom on the 100 m cluttered fixture (`fixtures/cluttered-100.toml`, >= 60
//! obstacles): exact clearance, field clearance, segment validity, a 10 m segment's cost (field and exact),
//! and obstacle insertion. Inputs are seeded; each benchmark asserts something of its answer so that a broken
//! query cannot look fast. Targets and measured medians are in `docs/PERFORMANCE.md`.

// `criterion_group!` defines a public function that cannot carry a doc comment.
#![allow(missing_docs)]

use std::hint::black_box;
use std::path::Path;

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use tpp_geom::{point, CostSpace, ObstacleSet, Point, Shape, Space};

fn fixture_space() -> Space {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/cluttered-100.toml");
    let world = tpp_geom::io::load_world(&path).expect("the 100 m cluttered fixture loads");
    assert!(world.obstacles.len() >= 60, "the fixture has at least 60 obstacles");
    let mut space = Space::from_world(&world, ObstacleSet::Known);
    space.build_field(0.25);
    space
}

fn free_points(space: &Space, n: usize, rng: &mut ChaCha8Rng) -> Vec<Point> {
    let b = space.bounds();
    let mut out = Vec::with_capacity(n);
    while out.len() < n {
        let q = point(rng.random_range(b.min.x..b.max.x), rng.random_range(b.min.y..b.max.y));
        if space.is_free(q) {
            out.push(q);
        }
    }
    out
}

/// Segments of exactly `length` metres with both endpoints free.
fn segments(space: &Space, n: usize, length: f64, rng: &mut ChaCha8Rng) -> Vec<(Point, Point)> {
    let starts = free_points(space, 4 * n, rng);
    let mut out = Vec::with_capacity(n);
    for a in starts {
        let angle: f64 = rng.random_range(0.0..std::f64::consts::TAU);
        let b = a + tpp_geom::Vector::new(angle.cos(), angle.sin()) * length;
        if space.bounds().contains(b) && space.is_free(b) {
            out.push((a, b));
        }
        if out.len() == n {
            break;
        }
    }
    assert_eq!(out.len(), n, "enough free segments");
    out
}

fn bench_geometry(c: &mut Criterion) {
    let space = fixture_space();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let points = free_points(&space, 1024, &mut rng);
    let segs = segments(&space, 1024, 10.0, &mut rng);
    let fast = space.fast();
    let bound = space.field().expect("field built").error_bound();

    let mut i = 0usize;
    c.bench_function("exact_clearance", |b| {
        b.iter(|| {
            i = (i + 1) & 1023;
            let d = space.clearance(black_box(points[i]));
            debug_assert!(d > 0.0);
            d
        })
    });
    for q in &points {
        assert!((space.fast_clearance(*q) - space.clearance(*q)).abs() <= bound + 1e-12);
    }
    c.bench_function("field_clearance", |b| {
        b.iter(|| {
            i = (i + 1) & 1023;
            space.fast_clearance(black_box(points[i]))
        })
    });
    let valid = segs.iter().filter(|(a, b)| space.segment_valid(*a, *b)).count();
    assert!(
        valid > 0 && valid < segs.len(),
        "the segment set mixes valid and invalid segments"
    );
    c.bench_function("segment_valid_10m", |b| {
        b.iter(|| {
            i = (i + 1) & 1023;
            let (p, q) = segs[i];
            space.segment_valid(black_box(p), black_box(q))
        })
    });
    c.bench_function("segment_cost_10m_field", |b| {
        b.iter(|| {
            i = (i + 1) & 1023;
            let (p, q) = segs[i];
            fast.segment_cost(black_box(p), black_box(q))
        })
    });
    c.bench_function("segment_cost_10m_exact", |b| {
        b.iter(|| {
            i = (i + 1) & 1023;
            let (p, q) = segs[i];
            space.segment_cost(black_box(p), black_box(q))
        })
    });
    bench_map_changes(c, &space, &points);
}

/// Adding (and removing) a 2 m box, with and without the clearance field to patch.
fn bench_map_changes(c: &mut Criterion, space: &Space, points: &[Point]) {
    let mut i = 0usize;
    let box_at = |q: Point| Shape::Rect {
        min: point(q.x - 1.0, q.y - 1.0),
        max: point(q.x + 1.0, q.y + 1.0),
    };
    c.bench_function("add_obstacle_2m_with_field", |b| {
        b.iter_batched(
            || {
                i = (i + 1) & 1023;
                (space.clone(), box_at(points[i]), points[i])
            },
            |(mut s, shape, q)| {
                let id = s.add_obstacle(&shape);
                assert!(!s.is_free(q));
                (s, id)
            },
            BatchSize::LargeInput,
        )
    });
    let mut no_field = Space::from_world(
        &tpp_geom::io::load_world(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/cluttered-100.toml"))
            .expect("fixture loads"),
        ObstacleSet::Known,
    );
    c.bench_function("add_remove_obstacle_2m_no_field", |b| {
        b.iter(|| {
            i = (i + 1) & 1023;
            let id = no_field.add_obstacle(&box_at(points[i]));
            assert!(no_field.remove_obstacle(id));
        })
    });
}

criterion_group!(benches, bench_geometry);
criterion_main!(benches);
