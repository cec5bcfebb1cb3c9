//! Property tests of the rewiring invariants after random sequences of obstacle additions and removals on a
//! grown T-RRT* tree: the tree's own invariants (I1-I4, I6), the side tables' (I12, I13), no finite vertex
//! inside an obstacle and every tree edge valid (I10), the neighbour graph equal to its definition, every
//! vertex's cost equal to Dijkstra's from the root over that graph (the test of `reduce_inconsistency`), the
//! repaired root-to-goal path valid with the tree's cost, and the obstacle round trip (I14).

mod common;

use std::collections::BTreeSet;

use common::*;
use proptest::prelude::*;
use tpp_dynamic::{add_obstacle, polyline_cost, remove_obstacle, Rrtx, RrtxConfig};
use tpp_geom::{point, CostSpace, ObstacleId, Real, Space};
use tpp_trrt::Tree;

const START: (Real, Real) = (1.5, 1.5);
const GOAL: (Real, Real) = (18.5, 18.5);

/// One step of a random scenario.
#[derive(Clone, Debug)]
enum Op {
    Add(ObstacleSpec),
    /// Remove the k-th (modulo) obstacle added so far.
    Remove(usize),
}

fn op() -> impl Strategy<Value = Op> {
    prop_oneof![3 => obstacle_spec().prop_map(Op::Add), 1 => (0usize..8).prop_map(Op::Remove)]
}

/// Everything a scenario checks after each complete operation.
fn check_all(rrtx: &Rrtx, tree: &Tree, n0: &BTreeSet<(u32, u32)>, space: &impl CostSpace, exact: &Space) {
    rrtx.validate(tree, space).unwrap();
    for v in tree.ids().filter(|&v| tree.cost(v).is_finite()) {
        assert!(
            exact.is_free(tree.point(v)),
            "vertex {v} has a finite cost inside an obstacle"
        );
    }
    let mine: BTreeSet<(u32, u32)> = rrtx.edges().map(|(a, b)| (a.0, b.0)).collect();
    let expected = expected_edges(tree, rrtx.radius(), n0);
    assert_eq!(mine, expected, "the neighbour graph is not its definition");
    check_oracle(tree, &expected, space).unwrap();
    let goal = tree.nearest(point(GOAL.0, GOAL.1)).expect("a vertex").id;
    if tree.cost(goal).is_finite() {
        let path = path_points(tree, goal);
        assert!(exact.score_path(&path).valid, "the repaired path is not valid");
        assert!(
            close(polyline_cost(&path, space), tree.cost(goal)),
            "the path's cost differs from the tree's"
        );
    }
}

/// Runs `ops` on a fresh tree; `fast` searches in the clearance field instead of the exact space, `eager`
/// costs every neighbour edge up front (otherwise on first use).
fn scenario(seed: u64, radius: Real, ops: &[Op], fast: bool, eager: bool) {
    let (start, goal) = (point(START.0, START.1), point(GOAL.0, GOAL.1));
    let mut space = world(seed, 3, &[start, goal]);
    if fast {
        space.build_field(0.1);
    }
    let mut tree = if fast {
        grown_tree(&space.fast(), start, goal, 350, seed)
    } else {
        grown_tree(&space, start, goal, 350, seed)
    };
    let n0 = parent_edges(&tree);
    let config = RrtxConfig {
        eager_costs: eager,
        ..RrtxConfig::new(radius)
    };
    let mut rrtx = if fast {
        Rrtx::new(&mut tree, config, &space.fast()).unwrap()
    } else {
        Rrtx::new(&mut tree, config, &space).unwrap()
    };
    let mut added: Vec<ObstacleId> = Vec::new();
    for op in ops {
        let change = match op {
            Op::Add(spec) => {
                let goal_v = tree.nearest(goal).expect("a vertex").id;
                let shape = spec.shape(&path_points(&tree, goal_v));
                if !keeps_free(&space, &shape, &[start]) {
                    continue;
                }
                let (id, change) = add_obstacle(&mut space, &shape);
                added.push(id);
                change
            }
            Op::Remove(k) => {
                if added.is_empty() {
                    continue;
                }
                let id = added.remove(k % added.len());
                remove_obstacle(&mut space, id).expect("present")
            }
        };
        if fast {
            rrtx.apply(&mut tree, &space.fast(), &[change]).unwrap();
            check_all(&rrtx, &tree, &n0, &space.fast(), &space);
        } else {
            rrtx.apply(&mut tree, &space, &[change]).unwrap();
            check_all(&rrtx, &tree, &n0, &space, &space);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 16, ..ProptestConfig::default() })]

    /// The bounded repair: each change begun, stepped with a small budget (so changes pile up in the queue),
    /// and the queue drained every other change; then every invariant holds and costs are Dijkstra's.
    #[test]
    fn bounded_repairs_equal_dijkstra(seed in 0u64..10_000, ops in prop::collection::vec(op(), 1..6), budget in 1u64..200) {
        bounded_scenario(seed, &ops, budget);
    }

    #[test]
    fn repairs_equal_dijkstra_exact_space(seed in 0u64..10_000, radius in 1.0..2.5f64, ops in prop::collection::vec(op(), 1..6), eager in any::<bool>()) {
        scenario(seed, radius, &ops, false, eager);
    }

    #[test]
    fn repairs_equal_dijkstra_in_the_clearance_field(seed in 0u64..10_000, ops in prop::collection::vec(op(), 1..5), eager in any::<bool>()) {
        scenario(seed, 1.5, &ops, true, eager);
    }

    #[test]
    fn obstacle_round_trip_restores_costs(seed in 0u64..10_000, spec in obstacle_spec()) {
        let (start, goal) = (point(START.0, START.1), point(GOAL.0, GOAL.1));
        let mut space = world(seed, 2, &[start, goal]);
        let mut tree = grown_tree(&space, start, goal, 300, seed);
        let mut rrtx = Rrtx::new(&mut tree, RrtxConfig::new(1.8), &space).unwrap();
        let before: Vec<Real> = tree.ids().map(|v| tree.cost(v)).collect();
        let goal_v = tree.nearest(goal).expect("a vertex").id;
        let shape = spec.shape(&path_points(&tree, goal_v));
        prop_assume!(keeps_free(&space, &shape, &[start]));
        let (id, change) = add_obstacle(&mut space, &shape);
        rrtx.apply(&mut tree, &space, &[change]).unwrap();
        let change = remove_obstacle(&mut space, id).expect("present");
        rrtx.apply(&mut tree, &space, &[change]).unwrap();
        rrtx.validate(&tree, &space).unwrap();
        for v in tree.ids() {
            prop_assert!(close(before[v.index()], tree.cost(v)), "vertex {}: {} before, {} after", v, before[v.index()], tree.cost(v));
        }
    }

    #[test]
    fn a_positive_epsilon_keeps_the_tree_valid_and_never_optimistic(seed in 0u64..10_000, specs in prop::collection::vec(obstacle_spec(), 1..4)) {
        let (start, goal) = (point(START.0, START.1), point(GOAL.0, GOAL.1));
        let mut space = world(seed, 2, &[start, goal]);
        let mut tree = grown_tree(&space, start, goal, 300, seed);
        let n0 = parent_edges(&tree);
        let config = RrtxConfig { epsilon: 0.05, ..RrtxConfig::new(1.5) };
        let mut rrtx = Rrtx::new(&mut tree, config, &space).unwrap();
        for spec in &specs {
            let goal_v = tree.nearest(goal).expect("a vertex").id;
            let shape = spec.shape(&path_points(&tree, goal_v));
            if !keeps_free(&space, &shape, &[start]) {
                continue;
            }
            let (_, change) = add_obstacle(&mut space, &shape);
            rrtx.apply(&mut tree, &space, &[change]).unwrap();
            rrtx.validate(&tree, &space).unwrap();
            let dist = dijkstra(&tree, &expected_edges(&tree, 1.5, &n0), &space);
            for v in tree.ids().filter(|&v| tree.is_valid(v)) {
                let (c, d) = (tree.cost(v), dist[v.index()]);
                prop_assert!(c >= d || close(c, d), "vertex {} costs {} below its distance {}", v, c, d);
            }
        }
    }
}

/// [`scenario`] in the exact space through the bounded repair (`Rrtx::begin_repair`, `Rrtx::repair_step`).
fn bounded_scenario(seed: u64, ops: &[Op], budget: u64) {
    let (start, goal) = (point(START.0, START.1), point(GOAL.0, GOAL.1));
    let mut space = world(seed, 3, &[start, goal]);
    let mut tree = grown_tree(&space, start, goal, 350, seed);
    let n0 = parent_edges(&tree);
    let mut rrtx = Rrtx::new(&mut tree, RrtxConfig::new(1.5), &space).unwrap();
    let mut added: Vec<ObstacleId> = Vec::new();
    for (k, op) in ops.iter().enumerate() {
        let change = match op {
            Op::Add(spec) => {
                let goal_v = tree.nearest(goal).expect("a vertex").id;
                let shape = spec.shape(&path_points(&tree, goal_v));
                if !keeps_free(&space, &shape, &[start]) {
                    continue;
                }
                let (id, change) = add_obstacle(&mut space, &shape);
                added.push(id);
                change
            }
            Op::Remove(i) => {
                if added.is_empty() {
                    continue;
                }
                let id = added.remove(i % added.len());
                remove_obstacle(&mut space, id).expect("present")
            }
        };
        rrtx.begin_repair(&mut tree, &space, &[change]).unwrap();
        let step = rrtx.repair_step(&mut tree, &space, budget);
        assert_eq!(step.done, step.queued == 0);
        if k % 2 == 1 || k + 1 == ops.len() {
            while !rrtx.repair_step(&mut tree, &space, budget).done {}
            assert!(!rrtx.repair_unfinished());
            check_all(&rrtx, &tree, &n0, &space, &space);
        }
    }
}

#[test]
fn batches_of_changes_equal_one_by_one() {
    let (start, goal) = (point(START.0, START.1), point(GOAL.0, GOAL.1));
    let base = world(5, 3, &[start, goal]);
    let mut tree = grown_tree(&base, start, goal, 350, 5);
    let n0 = parent_edges(&tree);
    let mut rrtx = Rrtx::new(&mut tree, RrtxConfig::new(1.5), &base).unwrap();
    let shapes = [
        tpp_geom::Shape::Circle {
            center: point(10.0, 10.0),
            radius: 1.2,
        },
        tpp_geom::Shape::Rect {
            min: point(4.0, 12.0),
            max: point(6.0, 13.0),
        },
    ];
    let mut space = base.clone();
    let changes: Vec<_> = shapes.iter().map(|s| add_obstacle(&mut space, s).1).collect();
    rrtx.apply(&mut tree, &space, &changes).unwrap();
    check_all(&rrtx, &tree, &n0, &space, &space);
    // A mixed batch: one removed, one added again elsewhere.
    let removed = remove_obstacle(&mut space, ObstacleId::from_index(base.obstacle_count())).unwrap();
    let (_, added) = add_obstacle(
        &mut space,
        &tpp_geom::Shape::Circle {
            center: point(14.0, 6.0),
            radius: 0.8,
        },
    );
    rrtx.apply(&mut tree, &space, &[removed, added]).unwrap();
    check_all(&rrtx, &tree, &n0, &space, &space);
}

#[test]
fn the_oracle_finds_the_shortest_path() {
    // root (0, 0) -> top (1, 1) -> a (1, 0): radius 1.1 adds root-a, so the tree's detour is not shortest.
    let space = Space::new(
        tpp_geom::Bounds::new(point(-5.0, -5.0), point(5.0, 5.0)),
        0.1,
        tpp_geom::CostParams::default(),
    );
    let mut tree = Tree::new(point(0.0, 0.0));
    let c = space.motion_cost(point(0.0, 0.0), point(1.0, 1.0));
    let top = tree.insert(point(1.0, 1.0), tpp_trrt::VertexId::ROOT, c).unwrap();
    let c = space.motion_cost(point(1.0, 1.0), point(1.0, 0.0));
    let a = tree.insert(point(1.0, 0.0), top, c).unwrap();
    let edges = expected_edges(&tree, 1.1, &parent_edges(&tree));
    assert_eq!(edges.len(), 3);
    let dist = dijkstra(&tree, &edges, &space);
    assert!(close(
        dist[a.index()],
        space.motion_cost(point(0.0, 0.0), point(1.0, 0.0))
    ));
    assert!(
        check_oracle(&tree, &edges, &space).is_err(),
        "the tree's detour is not the shortest path"
    );
}
