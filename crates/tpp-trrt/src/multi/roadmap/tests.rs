use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use tpp_geom::{point, Bounds, CostParams, CostSpace, Shape, Space};

use super::*;
use crate::Planner;
use crate::{Config, LandmarkId};

/// A row of rooms along a 60 m hall, a landmark in each: after a short growth neighbours are linked long
/// before landmarks two rooms apart are.
fn rooms() -> (Space, Vec<Point>) {
    let mut space = Space::new(
        Bounds::new(point(0.0, 0.0), point(60.0, 12.0)),
        0.3,
        CostParams::default(),
    );
    for k in 1..6 {
        let x = 10.0 * k as Real;
        // Walls between rooms, each with a door near the top.
        space.add_obstacle(&Shape::Rect {
            min: point(x - 0.2, 0.0),
            max: point(x + 0.2, 9.0),
        });
    }
    let landmarks = (0..6).map(|k| point(10.0 * k as Real + 5.0, 3.0)).collect();
    (space, landmarks)
}

fn grown(seed: u64, iterations: u64) -> (MultiTree, Space) {
    let (space, landmarks) = rooms();
    let mut planner = MultiTree::new(Config::for_space(&space), &landmarks, &space).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    planner.run_iterations(iterations, &space, &mut rng);
    (planner, space)
}

/// Every kept route runs from the lower root to the higher over free segments, costs what its segments
/// cost in the search space, and is cheaper than the pair's direct connection; some pairs have one.
#[test]
fn routes_are_valid_and_cheaper_than_direct() {
    let mut with_route = 0;
    for seed in 1..=4 {
        let (mut planner, space) = grown(seed, 1500);
        let count = planner.refresh_roadmap(usize::MAX, None);
        with_route += count;
        for pair in &planner.pairs {
            let Some(route) = &pair.via else {
                continue;
            };
            assert!(route.cost < pair.best, "{} {}", route.cost, pair.best);
            assert_eq!(route.points[0], planner.landmark(LandmarkId::from_index(pair.lo)));
            assert_eq!(
                *route.points.last().unwrap(),
                planner.landmark(LandmarkId::from_index(pair.hi))
            );
            let mut sum = 0.0;
            for w in route.points.windows(2) {
                assert!(space.segment_valid(w[0], w[1]), "{w:?}");
                sum += space.motion_cost(w[0], w[1]);
            }
            assert!((sum - route.cost).abs() <= 1e-9 * sum, "{sum} {}", route.cost);
        }
    }
    assert!(with_route > 0, "no pair of any seed has a roadmap route");
}

/// A pair that only reaches the other landmark through a third tree gets a route (its direct connection
/// is infinite), and its search path and post-processed path start from it.
#[test]
fn a_pair_joined_only_through_a_third_tree_gets_a_path() {
    for seed in 1..=8 {
        let (mut planner, space) = grown(seed, 1500);
        planner.refresh_roadmap(usize::MAX, None);
        let Some(s) =
            (0..planner.pairs.len()).find(|&s| planner.pairs[s].via.is_some() && planner.pairs[s].best.is_infinite())
        else {
            continue;
        };
        let (a, b) = planner.pairs[s].key();
        let search = planner.search_path(a, b).expect("a route");
        assert_eq!(search.cost, planner.pairs[s].via.as_ref().unwrap().cost);
        assert!(!planner.path_is_current(a, b));
        let path = planner.best_paths_of(&[(b, a)], &space, None)[0]
            .clone()
            .expect("post-processed");
        assert_eq!(path.points[0], planner.landmark(b));
        assert!(planner.path_is_current(a, b));
        return;
    }
    panic!("no seed left a pair joined only through a third tree");
}

/// The routes do not depend on the number of threads, and a changed space drops them.
#[test]
fn routes_are_deterministic_and_dropped_on_change() {
    let (mut a, mut space) = grown(3, 1500);
    let mut b = a.clone();
    a.refresh_roadmap(usize::MAX, None);
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    one.install(|| b.refresh_roadmap(usize::MAX, None));
    let routes = |m: &MultiTree| m.pairs.iter().map(|p| p.via.clone()).collect::<Vec<_>>();
    assert_eq!(routes(&a), routes(&b));
    assert!(routes(&a).iter().any(Option::is_some));
    space.add_obstacle(&Shape::Circle {
        center: point(30.0, 10.5),
        radius: 0.5,
    });
    let exact = space.clone();
    a.space_changed(&space, &exact);
    assert!(routes(&a).iter().all(Option::is_none));
}

/// A deadline already past keeps nothing new.
#[test]
fn a_passed_deadline_finds_nothing() {
    let (mut planner, _) = grown(2, 1500);
    let mut fresh = planner.clone();
    assert_eq!(planner.refresh_roadmap(usize::MAX, Some(Instant::now())), 0);
    assert!(fresh.refresh_roadmap(usize::MAX, None) > 0);
}
