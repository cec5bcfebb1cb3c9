//! Integration tests of the three planners: determinism, success over a fixed list of seeds, setup errors,
//! the anytime stream, landmarks added later, and the reaction to a changed space.

use rand::SeedableRng;
use tpp_geom::Termination;
use tpp_geom::{point, Bounds, CostParams, CostSpace, Point, Real, Shape, Space};
use tpp_trrt::{BiTrrtStar, ChaCha8Rng, Config, ConfigError, LandmarkId, MultiTree, Planner, TrrtStar};

/// A 30 x 20 map with a wall that leaves a 2.4 m gap at the top and a few discs.
fn map() -> Space {
    let mut s = Space::new(
        Bounds::new(point(0.0, 0.0), point(30.0, 20.0)),
        0.4,
        CostParams::default(),
    );
    s.add_obstacle(&Shape::Rect {
        min: point(14.0, 0.0),
        max: point(16.0, 17.6),
    });
    s.add_obstacle(&Shape::Circle {
        center: point(6.0, 10.0),
        radius: 2.0,
    });
    s.add_obstacle(&Shape::Circle {
        center: point(23.0, 6.0),
        radius: 2.5,
    });
    s.build_field(0.1);
    s
}

fn landmarks() -> Vec<Point> {
    vec![point(2.0, 2.0), point(28.0, 2.0), point(10.0, 17.0), point(25.0, 15.0)]
}

fn grown(seed: u64, iterations: u64) -> (Space, MultiTree) {
    let space = map();
    let mut planner = MultiTree::new(Config::for_space(&space.fast()), &landmarks(), &space.fast()).unwrap();
    planner.run_iterations(iterations, &space.fast(), &mut ChaCha8Rng::seed_from_u64(seed));
    (space, planner)
}

/// Every pair's best cost, as bits (`NaN` for none), in pair order.
fn cost_bits(p: &mut MultiTree) -> Vec<u64> {
    p.best_costs()
        .iter()
        .map(|c| c.cost.unwrap_or(Real::NAN).to_bits())
        .collect()
}

#[test]
fn same_seed_same_forest_and_paths() {
    let (space, mut a) = grown(5, 1500);
    let (_, mut b) = grown(5, 1500);
    assert_eq!(a.vertex_count(), b.vertex_count());
    assert_eq!(a.link_count(), b.link_count());
    assert_eq!(cost_bits(&mut a), cost_bits(&mut b));
    assert_eq!(a.best_paths(&space), b.best_paths(&space));
    let (_, mut c) = grown(6, 1500);
    assert_ne!(cost_bits(&mut a), cost_bits(&mut c), "another seed grows other trees");
}

#[test]
fn connects_every_landmark_for_every_seed() {
    for seed in 0..8 {
        let (space, mut planner) = grown(seed, 3000);
        assert!(planner.is_connected(), "seed {seed}");
        let at = planner.iterations_to_connected().unwrap();
        assert!(at > 0 && at <= 3000);
        // A connected graph need not join every pair directly; a few thousand more iterations do.
        planner.run_iterations(5000, &space.fast(), &mut ChaCha8Rng::seed_from_u64(100 + seed));
        planner.validate(&space.fast()).unwrap();
        for pair in planner.best_paths(&space) {
            let path = pair
                .path
                .unwrap_or_else(|| panic!("seed {seed}: pair {:?} has no path", pair.pair));
            let score = space.score_path(&path.points);
            assert!(score.valid);
            assert!((score.cost - path.cost).abs() <= 1e-9 * path.cost);
            assert_eq!(path.points[0], landmarks()[pair.pair.0.index()]);
            assert_eq!(*path.points.last().unwrap(), landmarks()[pair.pair.1.index()]);
        }
        // Going around the wall through the gap: at least the detour up to y = 17.6 and back down.
        let across = planner.best_path(LandmarkId(0), LandmarkId(1), &space).unwrap();
        assert!(across.length > 2.0 * 16.0, "seed {seed}: length {}", across.length);
        let back = planner.best_path(LandmarkId(1), LandmarkId(0), &space).unwrap();
        assert_eq!(back.points.first(), across.points.last(), "reversed on request");
    }
}

#[test]
fn improvements_stream_matches_the_costs() {
    let space = map();
    let fast = space.fast();
    let mut planner = MultiTree::new(Config::for_space(&fast), &landmarks(), &fast).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut last: Vec<Real> = vec![Real::INFINITY; 6];
    let mut events = 0;
    for _ in 0..60 {
        planner.run_iterations(100, &fast, &mut rng);
        let drained = planner.drain_improvements();
        let costs = planner.best_costs();
        for imp in &drained {
            let k = costs.iter().position(|c| c.pair == imp.pair).unwrap();
            assert_eq!(imp.old.to_bits(), last[k].to_bits(), "old is the last reported value");
            assert!(imp.new < imp.old);
            assert_eq!(Some(imp.new), costs[k].cost);
            last[k] = imp.new;
            events += 1;
        }
        assert!(
            planner.drain_improvements().is_empty(),
            "a second drain has nothing new"
        );
    }
    assert!(events >= 6, "every pair connected at least once: {events}");
    assert!(last.iter().all(|c| c.is_finite()));
}

#[test]
fn setup_errors_are_reported() {
    let space = map();
    let blocked = vec![point(2.0, 2.0), point(15.0, 5.0)];
    let e = MultiTree::new(Config::for_space(&space), &blocked, &space).unwrap_err();
    assert!(matches!(e, ConfigError::RootNotFree { index: 1, .. }), "{e}");
    assert!(e.to_string().starts_with("root 1 at [15, 5] is not free"));
    let mut bad = Config::for_space(&space);
    bad.step_size = -1.0;
    assert!(matches!(
        MultiTree::new(bad, &landmarks(), &space),
        Err(ConfigError::OutOfRange { field: "step_size", .. })
    ));
    assert!(BiTrrtStar::new(bad, point(2.0, 2.0), point(28.0, 2.0), &space).is_err());
    assert!(TrrtStar::new(Config::for_space(&space), point(2.0, 2.0), point(15.0, 5.0), &space).is_err());
}

#[test]
fn trivial_forests() {
    let space = map();
    let mut none = MultiTree::new(Config::for_space(&space), &[], &space).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    none.run_iterations(10, &space, &mut rng);
    assert!(none.is_connected() && none.best_paths(&space).is_empty());
    let mut one = MultiTree::new(Config::for_space(&space), &[point(2.0, 2.0)], &space).unwrap();
    one.run_iterations(50, &space, &mut rng);
    assert!(one.is_connected() && one.vertex_count() > 1);
    // Two landmarks at one point: joined at once, at cost 0.
    let mut twin = MultiTree::new(Config::for_space(&space), &[point(2.0, 2.0), point(2.0, 2.0)], &space).unwrap();
    assert!(twin.is_connected());
    assert_eq!(twin.pair_cost(LandmarkId(0), LandmarkId(1)), Some(0.0));
    let p = twin.best_path(LandmarkId(0), LandmarkId(1), &space).unwrap();
    assert_eq!(p.cost, 0.0);
}

#[test]
fn landmarks_added_later_join_the_graph() {
    let (space, mut planner) = grown(2, 2000);
    let fast = space.fast();
    assert!(planner.is_connected());
    let k = planner.add_landmark(point(20.0, 10.0), &fast).unwrap();
    assert_eq!(k, LandmarkId(4));
    assert_eq!(planner.best_costs().len(), 10);
    planner.run_iterations(2000, &fast, &mut ChaCha8Rng::seed_from_u64(9));
    assert!(planner.is_connected());
    planner.validate(&fast).unwrap();
    // Joined: a path from the new landmark to one of the others (the graph may join it through any).
    assert!((0..4).any(|i| planner.best_path(k, LandmarkId(i), &space).is_some()));
}

#[test]
fn bidirectional_and_single_tree_find_the_gap() {
    let space = map();
    let fast = space.fast();
    let (s, g) = (point(2.0, 2.0), point(28.0, 2.0));
    let mut bi = BiTrrtStar::new(Config::for_space(&fast), s, g, &fast).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    bi.run_iterations(1500, &fast, &mut rng);
    assert!(bi.is_solved());
    let first = bi.best_cost().unwrap();
    bi.run_iterations(1500, &fast, &mut rng);
    assert!(bi.best_cost().unwrap() <= first);
    bi.validate(&fast).unwrap();
    let path = bi.best_path(&space).unwrap();
    assert_eq!((path.points[0], *path.points.last().unwrap()), (s, g));
    assert!(space.score_path(&path.points).valid);

    let mut one = TrrtStar::new(Config::for_space(&fast), s, g, &fast).unwrap();
    one.run_iterations(4000, &fast, &mut rng);
    one.validate(&fast).unwrap();
    let c = one.best_cost().expect("4000 iterations reach the goal through the gap");
    let p = one.best_path(&space).unwrap();
    assert!(p.cost <= space.score_path(&p.points).cost * (1.0 + 1e-12));
    assert!(c.is_finite() && p.length > 32.0);
}

#[test]
fn a_new_obstacle_raises_costs_after_repair() {
    let (mut space, mut planner) = grown(1, 3000);
    let before = planner.best_path(LandmarkId(2), LandmarkId(3), &space).unwrap();
    // Close the gap: the two sides are now apart.
    space.add_obstacle(&Shape::Rect {
        min: point(14.0, 17.0),
        max: point(16.0, 20.0),
    });
    for i in 0..planner.landmark_count() {
        let i = LandmarkId::from_index(i);
        // The simplest repair: drop vertices that are no longer free and block edges that cross the obstacle.
        let ids: Vec<_> = planner.tree(i).ids().collect();
        for v in ids {
            let tree = planner.tree(i);
            if v == tree.root() || !tree.is_valid(v) {
                continue;
            }
            if !space.is_free(tree.point(v)) {
                planner.tree_mut(i).invalidate(v).unwrap();
            } else if let Some(p) = tree.parent(v) {
                let c = space.fast().motion_cost(tree.point(p), tree.point(v));
                if c != tree.edge_cost(v) {
                    planner.tree_mut(i).set_edge_cost(v, c).unwrap();
                }
            }
        }
    }
    planner.space_changed(&space.fast(), &space);
    planner.validate(&space.fast()).unwrap();
    assert!(!planner.is_connected());
    assert_eq!(planner.pair_cost(LandmarkId(0), LandmarkId(1)), None);
    assert!(planner.best_path(LandmarkId(0), LandmarkId(1), &space).is_none());
    // A pair on one side keeps a valid path.
    let after = planner.best_path(LandmarkId(2), LandmarkId(0), &space);
    assert!(after.is_some_and(|p| space.score_path(&p.points).valid));
    assert!(before.cost.is_finite());
}

#[test]
fn spatially_ordered_forest_keeps_its_costs_and_links_and_grows_on() {
    let (space, mut a) = grown(11, 2500);
    let mut b = a.clone();
    b.spatially_order();
    b.validate(&space.fast()).unwrap();
    assert_eq!(cost_bits(&mut a), cost_bits(&mut b));
    assert_eq!(a.best_paths(&space), b.best_paths(&space));
    let n = a.landmark_count();
    for i in 0..n {
        for j in i + 1..n {
            let (li, lj) = (LandmarkId::from_index(i), LandmarkId::from_index(j));
            let ends = |p: &MultiTree| -> Vec<(Point, Point, u64)> {
                p.links(li, lj)
                    .iter()
                    .map(|l| (p.tree(li).point(l.u), p.tree(lj).point(l.v), l.cost.to_bits()))
                    .collect()
            };
            assert_eq!(ends(&a), ends(&b), "the links of pair ({i}, {j}) join the same points");
        }
    }
    // Growth goes on from the renumbered trees.
    b.run_iterations(1500, &space.fast(), &mut ChaCha8Rng::seed_from_u64(3));
    b.validate(&space.fast()).unwrap();
    assert!(b.vertex_count() > a.vertex_count());
}

/// Grows `planner` through the one face, in two calls (an iteration budget, then a deadline already past),
/// and returns its progress.
fn solve_twice(planner: &mut impl Planner, space: &impl CostSpace, n: u64) -> tpp_trrt::Progress {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let first = planner.solve(&Termination::iterations(n), space, &mut rng);
    assert_eq!((first.iterations, first.total_iterations), (n, n));
    let past = std::time::Instant::now();
    let second = planner.solve(&Termination::at(past), space, &mut rng);
    assert_eq!(
        (second.iterations, second.total_iterations),
        (0, n),
        "a past deadline runs nothing"
    );
    second
}

#[test]
fn the_three_planners_grow_through_one_face_as_by_their_own_steps() {
    let space = map();
    let fast = space.fast();
    let (s, g) = (point(2.0, 2.0), point(28.0, 2.0));
    let config = Config::for_space(&fast);
    // Through the trait.
    let mut one = TrrtStar::new(config, s, g, &fast).unwrap();
    let mut bi = BiTrrtStar::new(config, s, g, &fast).unwrap();
    let mut multi = MultiTree::new(config, &landmarks(), &fast).unwrap();
    let p1 = solve_twice(&mut one, &fast, 3000);
    let p2 = solve_twice(&mut bi, &fast, 3000);
    let p3 = solve_twice(&mut multi, &fast, 3000);
    // By their own steps, same seed.
    let mut one_b = TrrtStar::new(config, s, g, &fast).unwrap();
    let mut bi_b = BiTrrtStar::new(config, s, g, &fast).unwrap();
    let mut multi_b = MultiTree::new(config, &landmarks(), &fast).unwrap();
    let (mut r1, mut r2, mut r3) = (
        ChaCha8Rng::seed_from_u64(3),
        ChaCha8Rng::seed_from_u64(3),
        ChaCha8Rng::seed_from_u64(3),
    );
    for _ in 0..3000 {
        one_b.step(&fast, &mut r1);
        bi_b.step(&fast, &mut r2);
        multi_b.step(&fast, &mut r3);
    }
    assert_eq!(one.tree().len(), one_b.tree().len());
    assert_eq!(one.best_cost(), one_b.best_cost());
    assert_eq!(p1.solved_at, one_b.iterations_to_solution());
    assert_eq!(bi.vertex_count(), bi_b.vertex_count());
    assert_eq!(bi.best_cost(), bi_b.best_cost());
    assert_eq!(p2.solved_at, bi_b.iterations_to_solution());
    assert_eq!(multi.vertex_count(), multi_b.vertex_count());
    assert_eq!(multi.best_costs(), multi_b.best_costs());
    assert_eq!(p3.solved_at, multi_b.iterations_to_connected());
    assert!(p3.solved_at.is_some(), "the map's landmarks connect in 3000 iterations");
}
