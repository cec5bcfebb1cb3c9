//! Global re-planning (paper IV-B) under random sequences of permanent obstacles, tree growth and robot
//! positions: every landmark tree keeps its invariants and equals Dijkstra over its neighbour graph, the
//! forest's own invariants hold (links free and costed, pair costs achieved), every pair path and every
//! path to the temporary landmark is valid with its cost equal to a recomputation, and missing paths are
//! infinite.

mod common;

use std::collections::BTreeSet;

use common::*;
use proptest::prelude::*;
use rand::SeedableRng;
use tpp_dynamic::{add_obstacle, polyline_cost, remove_obstacle, GlobalReplanner};
use tpp_geom::{point, ObstacleId, Real, Space};
use tpp_trrt::{ChaCha8Rng, LandmarkId, MultiTree};

const LANDMARKS: [(Real, Real); 3] = [(2.0, 2.0), (18.0, 18.0), (2.0, 18.0)];

#[derive(Clone, Debug)]
enum Op {
    Add(ObstacleSpec, (Real, Real)),
    Remove(usize, (Real, Real)),
    Grow(u64),
}

fn op() -> impl Strategy<Value = Op> {
    let robot = (1.0..19.0f64, 1.0..19.0f64);
    prop_oneof![
        3 => (obstacle_spec(), robot.clone()).prop_map(|(s, r)| Op::Add(s, r)),
        1 => (0usize..4, robot).prop_map(|(k, r)| Op::Remove(k, r)),
        1 => (20u64..150).prop_map(Op::Grow),
    ]
}

fn record_n0(multi: &MultiTree, n0: &mut [BTreeSet<(u32, u32)>]) {
    for (i, set) in n0.iter_mut().enumerate() {
        set.extend(parent_edges(multi.tree(LandmarkId::from_index(i))));
    }
}

fn check(replanner: &GlobalReplanner, multi: &mut MultiTree, n0: &[BTreeSet<(u32, u32)>], space: &Space) {
    replanner.validate(multi, space).unwrap();
    multi.validate(space).unwrap();
    for (i, set) in n0.iter().enumerate() {
        let l = LandmarkId::from_index(i);
        let state = replanner.state(l).expect("a state per tree");
        check_oracle(
            multi.tree(l),
            &expected_edges(multi.tree(l), state.radius(), set),
            space,
        )
        .unwrap();
    }
    for a in 0..LANDMARKS.len() {
        for b in a + 1..LANDMARKS.len() {
            let (la, lb) = (LandmarkId::from_index(a), LandmarkId::from_index(b));
            if let Some(p) = multi.search_path(la, lb) {
                assert!(space.score_path(&p.points).valid, "pair ({a}, {b}) has a blocked path");
                assert!(
                    close(p.cost, polyline_cost(&p.points, space)),
                    "pair ({a}, {b}) cost mismatch"
                );
            }
        }
    }
}

fn scenario(seed: u64, ops: &[Op]) {
    let landmarks: Vec<_> = LANDMARKS.iter().map(|&(x, y)| point(x, y)).collect();
    let mut space = world(seed, 2, &landmarks);
    let mut multi = grown_forest(&space, &landmarks, 600, seed);
    let mut n0 = vec![BTreeSet::new(); landmarks.len()];
    // The replanner renumbers the trees along the curve; renumbered already, they keep their ids, so the
    // parent edges recorded here are the ones its graphs start from.
    multi.spatially_order();
    record_n0(&multi, &mut n0);
    let mut replanner = GlobalReplanner::new(&mut multi, 0.0, &space).unwrap();
    check(&replanner, &mut multi, &n0, &space);
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5eed);
    let mut added: Vec<ObstacleId> = Vec::new();
    for op in ops {
        let (change, robot) = match op {
            Op::Grow(k) => {
                multi.run_iterations(*k, &space, &mut rng);
                continue;
            }
            Op::Add(spec, robot) => {
                let path = multi
                    .search_path(LandmarkId(0), LandmarkId(1))
                    .map(|p| p.points)
                    .unwrap_or_default();
                let shape = spec.shape(&path);
                let q = point(robot.0, robot.1);
                let mut keep = landmarks.clone();
                keep.push(q);
                if !keeps_free(&space, &shape, &keep) {
                    continue;
                }
                let (id, change) = add_obstacle(&mut space, &shape);
                added.push(id);
                (change, q)
            }
            Op::Remove(k, robot) => {
                if added.is_empty() || !space.is_free(point(robot.0, robot.1)) {
                    continue;
                }
                let id = added.remove(k % added.len());
                (
                    remove_obstacle(&mut space, id).expect("present"),
                    point(robot.0, robot.1),
                )
            }
        };
        record_n0(&multi, &mut n0);
        let result = replanner.replan(&mut multi, &space, &space, &[change], robot).unwrap();
        check(&replanner, &mut multi, &n0, &space);
        assert_eq!(result.temporary.paths.len(), landmarks.len());
        for (i, p) in result.temporary.paths.iter().enumerate() {
            assert_eq!(p.landmark, LandmarkId::from_index(i));
            if p.cost.is_finite() {
                assert_eq!(p.points.first(), Some(&landmarks[i]));
                assert_eq!(p.points.last(), Some(&robot));
                assert!(space.score_path(&p.points).valid);
                assert!(close(p.cost, polyline_cost(&p.points, &space)));
            } else {
                assert!(p.points.is_empty());
                let t = multi.tree(p.landmark);
                assert!(t
                    .ids()
                    .all(|v| !t.cost(v).is_finite() || !space.segment_valid(robot, t.point(v))));
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 8, ..ProptestConfig::default() })]

    #[test]
    fn global_replanning_keeps_every_invariant(seed in 0u64..10_000, ops in prop::collection::vec(op(), 1..6)) {
        scenario(seed, &ops);
    }
}

#[test]
fn a_wall_between_two_landmarks_raises_their_pair_cost() {
    let landmarks: Vec<_> = LANDMARKS.iter().map(|&(x, y)| point(x, y)).collect();
    let mut space = world(3, 0, &landmarks);
    let mut multi = grown_forest(&space, &landmarks, 1500, 3);
    let mut replanner = GlobalReplanner::new(&mut multi, 0.0, &space).unwrap();
    let (a, b) = (LandmarkId(0), LandmarkId(1));
    let before = multi.pair_cost(a, b).expect("connected in an empty world");
    let wall = tpp_geom::Shape::Rect {
        min: point(6.0, 9.0),
        max: point(14.0, 11.0),
    };
    let (_, change) = add_obstacle(&mut space, &wall);
    let robot = point(5.0, 3.0);
    let result = replanner.replan(&mut multi, &space, &space, &[change], robot).unwrap();
    let after = multi.pair_cost(a, b).expect("still connected around the wall");
    assert!(after > before, "{after} <= {before}");
    assert!(result.temporary.cost(a).is_finite() && result.temporary.cost(a) < result.temporary.cost(b));
    replanner.validate(&multi, &space).unwrap();
    multi.validate(&space).unwrap();
}

/// The trees are repaired side by side on rayon's pool: one thread or two, the forest comes out the same,
/// bit for bit.
#[test]
fn replanning_gives_the_same_forest_on_any_number_of_threads() {
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            let landmarks: Vec<_> = LANDMARKS.iter().map(|&(x, y)| point(x, y)).collect();
            let mut space = world(7, 2, &landmarks);
            let mut multi = grown_forest(&space, &landmarks, 1200, 7);
            let mut replanner = GlobalReplanner::new(&mut multi, 0.0, &space).unwrap();
            let wall = tpp_geom::Shape::Rect {
                min: point(8.0, 6.0),
                max: point(12.0, 14.0),
            };
            let (_, change) = add_obstacle(&mut space, &wall);
            let result = replanner
                .replan(&mut multi, &space, &space, &[change], point(4.0, 4.0))
                .unwrap();
            replanner.validate(&multi, &space).unwrap();
            let mut bits = Vec::new();
            for i in 0..multi.landmark_count() {
                let tree = multi.tree(LandmarkId::from_index(i));
                bits.extend(
                    tree.ids()
                        .map(|v| (tree.cost(v).to_bits(), tree.parent(v).map(|p| p.0))),
                );
            }
            (bits, result.repairs, format!("{:?}", result.pair_costs))
        })
    };
    let one = run(1);
    assert!(
        one.1.iter().any(|r| r.orphans > 0 || r.raised > 0),
        "the wall changes some tree"
    );
    assert_eq!(one, run(2));
}

/// The replanner numbers the landmark trees along the curve before building their states: renumbering
/// them again changes nothing, and the pair costs are what they were.
#[test]
fn the_replanner_numbers_the_trees_along_the_curve() {
    let landmarks: Vec<_> = LANDMARKS.iter().map(|&(x, y)| point(x, y)).collect();
    let space = world(5, 2, &landmarks);
    let mut multi = grown_forest(&space, &landmarks, 900, 5);
    let before = format!("{:?}", multi.best_costs());
    let grown_in_order = (0..multi.landmark_count()).all(|i| {
        let (_, map) = multi.tree(LandmarkId::from_index(i)).spatially_ordered();
        map.iter().enumerate().all(|(k, v)| v.index() == k)
    });
    assert!(!grown_in_order, "a grown forest is not in curve order yet");
    let _replanner = GlobalReplanner::new(&mut multi, 0.0, &space).unwrap();
    for i in 0..multi.landmark_count() {
        let (_, map) = multi.tree(LandmarkId::from_index(i)).spatially_ordered();
        assert!(
            map.iter().enumerate().all(|(k, v)| v.index() == k),
            "tree {i} is not in curve order"
        );
    }
    // Building the states only lowers costs over the richer graph; the renumbering itself changes none.
    let mut renumbered = grown_forest(&space, &landmarks, 900, 5);
    renumbered.spatially_order();
    assert_eq!(format!("{:?}", renumbered.best_costs()), before);
}

/// A repair begun in the background and stepped a little at a time, then a re-plan with no new change,
/// gives the forest, pair costs and links of the re-plan that gets the changes at once.
#[test]
fn a_background_repair_then_a_replan_equals_the_replan_of_the_batch() {
    let landmarks: Vec<_> = LANDMARKS.iter().map(|&(x, y)| point(x, y)).collect();
    let run = |background: bool| {
        let mut space = world(5, 1, &landmarks);
        let mut multi = grown_forest(&space, &landmarks, 1200, 5);
        let mut replanner = GlobalReplanner::new(&mut multi, 0.0, &space).unwrap();
        let walls = [(6.0, 9.0, 14.0, 11.0), (9.0, 3.0, 10.0, 8.0)];
        let changes: Vec<_> = walls
            .iter()
            .map(|&(x0, y0, x1, y1)| {
                let wall = tpp_geom::Shape::Rect {
                    min: point(x0, y0),
                    max: point(x1, y1),
                };
                add_obstacle(&mut space, &wall).1
            })
            .collect();
        let robot = point(5.0, 3.0);
        let result = if background {
            let mut units = 0;
            for change in &changes {
                units += replanner
                    .begin_repair(&mut multi, &space, std::slice::from_ref(change))
                    .unwrap();
                units += replanner.repair_step(&mut multi, &space, 5).0;
            }
            let (spent, done) = replanner.repair_step(&mut multi, &space, 5);
            assert!(spent <= 5 + 200, "a step keeps near its budget: {spent}");
            assert!(units > 0 && !done, "work is left for the re-plan");
            replanner.replan(&mut multi, &space, &space, &[], robot).unwrap()
        } else {
            replanner.replan(&mut multi, &space, &space, &changes, robot).unwrap()
        };
        replanner.validate(&multi, &space).unwrap();
        multi.validate(&space).unwrap();
        let mut costs = Vec::new();
        for i in 0..multi.landmark_count() {
            let tree = multi.tree(LandmarkId::from_index(i));
            costs.extend(tree.ids().map(|v| tree.cost(v)));
        }
        let pairs: Vec<Option<f64>> = result.pair_costs.iter().map(|p| p.cost).collect();
        (costs, pairs, result.links_dropped + result.links_added)
    };
    let (batch, background) = (run(false), run(true));
    assert_eq!(batch.0.len(), background.0.len());
    for (a, b) in batch.0.iter().zip(&background.0) {
        assert!(a == b || close(*a, *b), "{a} vs {b}");
    }
    for (a, b) in batch.1.iter().zip(&background.1) {
        assert!(a == b || close(a.unwrap(), b.unwrap()), "{a:?} vs {b:?}");
    }
    assert_eq!(batch.2, background.2);
}
