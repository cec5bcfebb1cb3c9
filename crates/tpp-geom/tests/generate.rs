//! Integration tests of the world generators: determinism, landmark freedom and reachability (checked
//! independently of the generator's own grid), obstacle counts, typed failures, and the TOML round trip.

use std::collections::VecDeque;
use std::path::Path;

use proptest::prelude::*;
use tpp_geom::generate::{generate, GenerateError, GeneratorConfig, Layout, Shortfall, WorldKind};
use tpp_geom::io::{as_written, parse_world, world_to_toml};
use tpp_geom::{point, ObstacleSet, Point, Real, Shape, Space, World};

const KINDS: [WorldKind; 3] = [
    WorldKind::Cluttered,
    WorldKind::Structured(Layout::Rooms),
    WorldKind::Structured(Layout::Blocks),
];

fn config(kind: WorldKind, size: Real, seed: u64) -> GeneratorConfig {
    let mut c = GeneratorConfig::for_size(kind, size);
    c.seed = seed;
    c
}

/// Independent reachability oracle at 0.25 m: see [`reached_on_grid`].
fn reached_from_base(world: &World) -> Vec<bool> {
    reached_on_grid(world, 0.25)
}

/// Independent reachability oracle: breadth-first search over the centres of an `h` grid, joining two
/// 4-neighbours when the exact continuous `Space::segment_valid` accepts the segment between them, against
/// every obstacle (known and unknown). Returns, for each landmark, whether it is reached from the first one.
fn reached_on_grid(world: &World, h: Real) -> Vec<bool> {
    let space = Space::from_world(world, ObstacleSet::All);
    let b = world.bounds;
    let nx = (b.width() / h).ceil() as usize;
    let ny = (b.height() / h).ceil() as usize;
    let centre = |k: usize| {
        point(
            b.min.x + ((k % nx) as Real + 0.5) * h,
            b.min.y + ((k / nx) as Real + 0.5) * h,
        )
    };
    let cell_of = |p: Point| {
        let ix = (((p.x - b.min.x) / h).floor() as usize).min(nx - 1);
        let iy = (((p.y - b.min.y) / h).floor() as usize).min(ny - 1);
        iy * nx + ix
    };
    let free: Vec<bool> = (0..nx * ny).map(|k| space.is_free(centre(k))).collect();
    let base = world.landmarks[0].at;
    let start = cell_of(base);
    assert!(
        free[start] && space.segment_valid(base, centre(start)),
        "base must join its cell centre"
    );
    let mut seen = vec![false; nx * ny];
    seen[start] = true;
    let mut queue = VecDeque::from([start]);
    while let Some(k) = queue.pop_front() {
        let (ix, iy) = (k % nx, k / nx);
        let mut next = Vec::with_capacity(4);
        if ix > 0 {
            next.push(k - 1);
        }
        if ix + 1 < nx {
            next.push(k + 1);
        }
        if iy > 0 {
            next.push(k - nx);
        }
        if iy + 1 < ny {
            next.push(k + nx);
        }
        for n in next {
            if !seen[n] && free[n] && space.segment_valid(centre(k), centre(n)) {
                seen[n] = true;
                queue.push_back(n);
            }
        }
    }
    world
        .landmarks
        .iter()
        .map(|l| {
            let k = cell_of(l.at);
            seen[k] && space.segment_valid(l.at, centre(k))
        })
        .collect()
}

/// The checks every generated world must pass, beyond reachability.
fn check_landmarks(world: &World, c: &GeneratorConfig) {
    let space = Space::from_world(world, ObstacleSet::All);
    assert_eq!(world.landmarks.len(), c.landmarks);
    assert_eq!(world.landmarks[0].name, "base");
    assert!(world.landmarks[0].tasks.is_empty());
    assert_eq!(world.mission.start.index(), 0);
    assert_eq!(world.mission.goal.map(|g| g.index()), Some(0));
    let spacing = c.effective_landmark_spacing();
    for (i, l) in world.landmarks.iter().enumerate() {
        if i > 0 {
            assert_eq!(l.name, format!("l{i}"));
            assert_eq!(l.tasks, vec![c.task.clone()]);
        }
        assert!(world.bounds.contains(l.at));
        let delta = space.clearance(l.at);
        assert!(
            delta >= c.landmark_clearance,
            "{} at {:?} has clearance {delta}",
            l.name,
            l.at
        );
        for m in &world.landmarks[..i] {
            assert!(
                (m.at - l.at).norm() >= spacing,
                "{} and {} closer than {spacing}",
                m.name,
                l.name
            );
        }
    }
}

#[test]
fn same_seed_same_world_and_seeds_differ() {
    for kind in KINDS {
        let a = generate(&config(kind, 50.0, 11)).unwrap();
        let b = generate(&config(kind, 50.0, 11)).unwrap();
        assert_eq!(a, b, "{kind:?}");
        assert_eq!(world_to_toml(&a), world_to_toml(&b), "byte for byte");
        let c = generate(&config(kind, 50.0, 12)).unwrap();
        assert_ne!(a.obstacles, c.obstacles, "{kind:?}");
        assert_ne!(a.landmarks, c.landmarks, "{kind:?}");
    }
}

#[test]
fn landmarks_are_free_spaced_and_reachable_from_the_base() {
    for kind in KINDS {
        for seed in 1..=4 {
            let mut c = config(kind, 50.0, seed);
            c.unknown_fraction = 0.2;
            let world = generate(&c).unwrap();
            check_landmarks(&world, &c);
            let reached = reached_from_base(&world);
            assert!(reached.iter().all(|r| *r), "{kind:?} seed {seed}: reached {reached:?}");
        }
    }
}

#[test]
fn hundred_metre_worlds_are_reachable() {
    for kind in KINDS {
        let mut c = config(kind, 100.0, 3);
        c.landmarks = 10;
        let world = generate(&c).unwrap();
        check_landmarks(&world, &c);
        assert!(reached_from_base(&world).iter().all(|r| *r), "{kind:?}");
    }
}

#[test]
fn obstacle_counts_are_sane_and_grow_with_the_area() {
    let count = |kind, size| generate(&config(kind, size, 1)).unwrap().obstacles.len();
    let (c50, c100, c300) = (
        count(WorldKind::Cluttered, 50.0),
        count(WorldKind::Cluttered, 100.0),
        count(WorldKind::Cluttered, 300.0),
    );
    assert!(c100 >= 60, "cluttered 100 m: {c100} obstacles");
    assert!((3 * c50..=6 * c50).contains(&c100), "area x4: {c50} -> {c100}");
    assert!((6 * c100..=12 * c100).contains(&c300), "area x9: {c100} -> {c300}");
    for layout in Layout::ALL {
        let n = count(WorldKind::Structured(layout), 100.0);
        assert!((40..=2000).contains(&n), "{layout:?}: {n}");
    }
    // Cluttered coverage is near the density asked for (overlaps counted twice).
    let c = config(WorldKind::Cluttered, 100.0, 5);
    let world = generate(&c).unwrap();
    let covered: Real = world.obstacles.iter().map(|o| o.shape.area()).sum();
    let target = c.obstacle_density * 100.0 * 100.0;
    assert!(covered >= target && covered <= target + 40.0, "{covered} vs {target}");
    let kinds = |f: fn(&Shape) -> bool| world.obstacles.iter().filter(|o| f(&o.shape)).count();
    assert!(kinds(|s| matches!(s, Shape::Rect { .. })) > 10);
    assert!(kinds(|s| matches!(s, Shape::Circle { .. })) > 10);
    assert!(kinds(|s| matches!(s, Shape::Polygon { .. })) > 10);
}

#[test]
fn unknown_fraction_marks_that_share_of_obstacles() {
    for kind in KINDS {
        let mut c = config(kind, 60.0, 2);
        c.unknown_fraction = 0.25;
        let world = generate(&c).unwrap();
        let n = world.obstacles.len();
        let unknown = world.unknown_obstacles().count();
        assert_eq!(unknown, (0.25 * n as Real).round() as usize, "{kind:?}");
        c.unknown_fraction = 0.0;
        assert_eq!(generate(&c).unwrap().unknown_obstacles().count(), 0);
    }
}

#[test]
fn every_generated_world_round_trips_through_toml() {
    for kind in KINDS {
        for seed in 0..12 {
            let mut c = config(kind, 30.0 + 4.0 * seed as Real, seed);
            c.unknown_fraction = 0.15;
            c.landmarks = 2 + (seed as usize % 7);
            let world = generate(&c).unwrap();
            let text = world_to_toml(&world);
            let back = parse_world(&text, Path::new("generated.toml"))
                .unwrap_or_else(|e| panic!("{kind:?} seed {seed} does not load: {e}"));
            assert_eq!(back, as_written(&world), "{kind:?} seed {seed}");
        }
    }
}

#[test]
fn bad_settings_are_typed_errors_that_name_the_field() {
    let base = GeneratorConfig::for_size(WorldKind::Cluttered, 50.0);
    let field_of = |c: &GeneratorConfig| match generate(c) {
        Err(GenerateError::InvalidConfig { field, .. }) => field,
        other => panic!("expected InvalidConfig, got {other:?}"),
    };
    let mut c = base.clone();
    c.size = 2.0;
    assert_eq!(field_of(&c), "size");
    c.size = Real::NAN;
    assert_eq!(field_of(&c), "size");
    let mut c = base.clone();
    c.landmarks = 0;
    assert_eq!(field_of(&c), "landmarks");
    let mut c = base.clone();
    c.obstacle_density = 0.95;
    assert_eq!(field_of(&c), "obstacle_density");
    let mut c = base.clone();
    c.obstacle_size = [3.0, 1.0];
    assert_eq!(field_of(&c), "obstacle_size");
    let mut c = base.clone();
    c.unknown_fraction = 1.5;
    assert_eq!(field_of(&c), "unknown_fraction");
    let mut c = base.clone();
    c.max_attempts = 0;
    assert_eq!(field_of(&c), "max_attempts");
    let mut c = GeneratorConfig::for_size(WorldKind::Structured(Layout::Rooms), 50.0);
    c.structure.door_width = 1.0;
    assert_eq!(field_of(&c), "structure.door_width");
    let message = generate(&c).unwrap_err().to_string();
    assert_eq!(
        message,
        "generator setting `structure.door_width` is 1: allowed a number more than 1.25"
    );
}

#[test]
fn impossible_worlds_fail_with_a_clear_error() {
    // Far too many landmarks for the area: rejected before any work.
    let mut c = GeneratorConfig::for_size(WorldKind::Cluttered, 20.0);
    c.landmarks = 500;
    c.landmark_spacing = Some(3.0);
    let err = generate(&c).unwrap_err();
    assert!(
        matches!(err, GenerateError::TooManyLandmarks { landmarks: 500, .. }),
        "{err:?}"
    );
    assert_eq!(
        err.to_string(),
        "500 landmarks spaced 3 m apart cannot fit in a 20 x 20 m world"
    );
    // Densely packed obstacles leave too little open space: every attempt fails.
    let mut c = GeneratorConfig::for_size(WorldKind::Cluttered, 30.0);
    c.obstacle_density = 0.85;
    c.landmarks = 12;
    c.max_attempts = 5;
    match generate(&c) {
        Err(GenerateError::NoValidWorld {
            attempts: 5,
            reason: Shortfall::Landmarks { placed, wanted: 12, .. },
        }) => {
            assert!(placed < 12)
        }
        other => panic!("expected NoValidWorld, got {other:?}"),
    }
    // Tiny obstacles at a high density would need millions of them.
    let mut c = GeneratorConfig::for_size(WorldKind::Cluttered, 1000.0);
    c.obstacle_density = 0.5;
    c.obstacle_size = [0.1, 0.2];
    assert!(matches!(generate(&c), Err(GenerateError::TooManyObstacles { .. })));
}

#[test]
fn a_single_landmark_world_is_just_the_base() {
    let mut c = GeneratorConfig::for_size(WorldKind::Structured(Layout::Blocks), 20.0);
    c.landmarks = 1;
    let world = generate(&c).unwrap();
    assert_eq!(world.landmarks.len(), 1);
    assert_eq!(world.task_count(), 0);
    check_landmarks(&world, &c);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    /// Any seed, size and landmark count in a reasonable range gives a world whose landmarks are free,
    /// spaced and reachable, and which loads back from its TOML.
    #[test]
    fn generated_worlds_hold_their_invariants(
        kind in 0usize..3,
        size in 15.0f64..45.0,
        landmarks in 1usize..9,
        seed in any::<u64>(),
        unknown in 0.0f64..0.5,
    ) {
        let mut c = GeneratorConfig::for_size(KINDS[kind], size);
        c.landmarks = landmarks;
        c.seed = seed;
        c.unknown_fraction = unknown;
        let world = generate(&c).unwrap();
        check_landmarks(&world, &c);
        prop_assert!(reached_from_base(&world).iter().all(|r| *r));
        let back = parse_world(&world_to_toml(&world), Path::new("p.toml")).unwrap();
        prop_assert_eq!(back, as_written(&world));
    }
}

#[test]
fn the_reachability_oracle_sees_a_sealed_room() {
    // The oracle itself must be able to fail: a landmark behind a full wall is not reached, and one behind
    // a wall with a doorway is.
    let wall = |door: bool| {
        let mut text = String::from("[bounds]\nmin = [0, 0]\nmax = [20, 10]\n");
        if door {
            text += "[[obstacles]]\nshape = \"rect\"\nmin = [10, 0]\nmax = [10.3, 4]\n";
            text += "[[obstacles]]\nshape = \"rect\"\nmin = [10, 6]\nmax = [10.3, 10]\n";
        } else {
            text += "[[obstacles]]\nshape = \"rect\"\nmin = [10, 0]\nmax = [10.3, 10]\nknown = false\n";
        }
        text += "[[landmarks]]\nname = \"base\"\nat = [3, 5]\n[[landmarks]]\nname = \"far\"\nat = [17, 5]\n";
        text += "[mission]\nstart = \"base\"\n";
        parse_world(&text, Path::new("wall.toml")).unwrap()
    };
    assert_eq!(reached_from_base(&wall(false)), [true, false]);
    assert_eq!(reached_from_base(&wall(true)), [true, true]);
}

/// Movers and transients: both kinds, seeded, every one placed, written and read back, and no landmark ever
/// covered by a mover or a transient at any time.
#[test]
fn movers_and_transients_in_both_kinds() {
    for kind in [
        WorldKind::Cluttered,
        WorldKind::Structured(Layout::Rooms),
        WorldKind::Structured(Layout::Blocks),
    ] {
        let mut c = GeneratorConfig::for_size(kind, 80.0);
        c.seed = 3;
        c.movers = 4;
        c.transients = 4;
        let w = generate(&c).unwrap();
        assert_eq!(generate(&c).unwrap(), w, "same seed, same world");
        let movers: Vec<_> = w.obstacles.iter().filter(|o| o.route.is_some()).collect();
        let transients: Vec<_> = w.obstacles.iter().filter(|o| o.present.is_some()).collect();
        assert_eq!((movers.len(), transients.len()), (4, 4), "{kind:?}");
        assert!(movers.iter().chain(&transients).all(|o| !o.known));
        let mut plain = c.clone();
        plain.movers = 0;
        plain.transients = 0;
        let standing = generate(&plain).unwrap();
        assert_eq!(
            standing.obstacles[..],
            w.obstacles[..standing.obstacles.len()],
            "the standing world is unchanged"
        );
        let text = tpp_geom::world_to_toml(&w);
        let back = tpp_geom::parse_world(&text, std::path::Path::new("gen.toml")).unwrap();
        assert_eq!(back, tpp_geom::io::as_written(&w));
        let truth = tpp_geom::TrueWorld::new(&w);
        for k in 0..200 {
            let t = k as f64 * 0.75;
            for l in &w.landmarks {
                assert!(
                    !truth.disc_hits(l.at, w.robot.radius, t),
                    "{kind:?}: landmark {} covered at t = {t}",
                    l.name
                );
            }
        }
    }
}

/// Posts worlds: thin posts only, all unknown, the issue-22 robot, passages within 1.5 to 2.5 diameters,
/// landmarks reachable by the robot's disc (checked on a finer oracle grid than the other kinds need).
#[test]
fn posts_worlds_are_thin_unknown_passable_and_reachable() {
    for seed in 1..=3 {
        let c = config(WorldKind::Posts, 20.0, seed);
        let world = generate(&c).expect("a 20 m posts world");
        check_landmarks(&world, &c);
        let r = world.robot;
        assert_eq!(
            (r.speed, r.sensor_rays, r.scan_rate, r.sensor_cell),
            (2.0, 720, 10.0, 0.05)
        );
        assert!(world.obstacles.len() > 40, "{} posts", world.obstacles.len());
        let centres: Vec<Point> = world
            .obstacles
            .iter()
            .map(|o| {
                assert!(!o.known, "every post is unknown by default");
                match o.shape {
                    Shape::Circle { center, radius } => {
                        assert_eq!(radius, 0.075);
                        center
                    }
                    ref other => panic!("a posts world holds only discs, not {other:?}"),
                }
            })
            .collect();
        let d = 2.0 * r.radius;
        for (i, p) in centres.iter().enumerate() {
            let nearest = (centres.iter().enumerate())
                .filter(|&(j, _)| j != i)
                .map(|(_, q)| (p - q).norm() - 0.15)
                .fold(Real::INFINITY, Real::min);
            assert!(
                nearest >= 1.5 * d - 1e-9 && nearest <= 2.5 * d + 1e-9,
                "seed {seed}: gap {nearest}"
            );
        }
        assert!(reached_on_grid(&world, 0.1).iter().all(|r| *r), "seed {seed}");
        assert_eq!(generate(&c).unwrap(), world, "same seed, same world");
        assert_ne!(generate(&config(WorldKind::Posts, 20.0, seed + 10)).unwrap(), world);
    }
}

#[test]
fn posts_settings_are_checked() {
    let mut c = GeneratorConfig::for_size(WorldKind::Posts, 30.0);
    c.posts.passage = [1.1, 2.0];
    let err = generate(&c).unwrap_err();
    assert!(
        matches!(
            err,
            GenerateError::InvalidConfig {
                field: "posts.passage",
                ..
            }
        ),
        "{err}"
    );
    c.posts.passage = [1.5, 2.5];
    c.posts.radius = 0.0;
    assert!(matches!(
        generate(&c),
        Err(GenerateError::InvalidConfig {
            field: "posts.radius",
            ..
        })
    ));
    let big = GeneratorConfig::for_size(WorldKind::Posts, 1000.0);
    let err = generate(&big).unwrap_err();
    assert!(
        matches!(err, GenerateError::InvalidConfig { field: "size", .. }),
        "{err}"
    );
}
