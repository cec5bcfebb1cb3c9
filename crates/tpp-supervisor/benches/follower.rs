//! One step of the path follower (regulated pure pursuit, `executive::follower`): the command for a
//! unicycle on a T-RRT*-like polyline with corners, against the robot's map of a generated cluttered world
//! (clearance queries for the proximity cut and validity of the line to the carrot). Target: <= 50 us a step.

// `criterion_group!` defines a public function that cannot carry a doc comment.
#![allow(missing_docs)]

use criterion::{criterion_group, criterion_main, Criterion};
use tpp_geom::generate::{generate, GeneratorConfig, WorldKind};
use tpp_geom::{point, ObstacleSet, Point, Real, Space};
use tpp_supervisor::executive::follower::{BodyLimits, Pursuit};
use tpp_supervisor::executive::robot::Pose;

fn bench(c: &mut Criterion) {
    let world = generate(&GeneratorConfig::for_size(WorldKind::Cluttered, 100.0)).expect("a world");
    let space = Space::from_world(&world, ObstacleSet::Known);
    // A zig-zag of 2 m legs turning by 0.3 and 1.2 rad in turn, in the free space near the base.
    let base = world.landmark(world.mission.start).at;
    let mut path: Vec<Point> = vec![base];
    let mut heading: Real = 0.0;
    for k in 0..20 {
        heading += if k % 2 == 0 { 0.3 } else { -1.2 };
        let last = *path.last().unwrap();
        path.push(point(last.x + 2.0 * heading.cos(), last.y + 2.0 * heading.sin()));
    }
    let limits = BodyLimits::of(&world.robot);
    let poses: Vec<(Pose, Real)> = (0..16)
        .map(|k| {
            let along = k as Real * 0.37;
            let seg = (along / 2.0) as usize;
            let (a, b) = (path[seg], path[seg + 1]);
            let q = a + (b - a) * ((along - 2.0 * seg as Real) / 2.0) + tpp_geom::Vector::new(0.02, -0.03);
            (Pose::new(q, (b.y - a.y).atan2(b.x - a.x) + 0.05), 0.8)
        })
        .collect();
    let mut pursuit = Pursuit::default();
    let mut k = 0;
    c.bench_function("follower_step", |b| {
        b.iter(|| {
            let (pose, speed) = poses[k % poses.len()];
            k += 1;
            let along = (k % poses.len()) as Real * 0.37;
            let seg = (along / 2.0) as usize;
            let ahead = &path[seg..];
            std::hint::black_box(pursuit.command(pose, speed, ahead, Real::INFINITY, &space, &limits))
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
