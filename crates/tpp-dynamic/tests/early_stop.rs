//! The robot-targeted early stop (`Rrtx::apply_toward`, `Rrtx::reduce_toward`) against the exhaustive
//! reduction, after random sequences of obstacle additions, removals and robot moves: the robot's connection
//! cost is the exhaustive one (relative 1e-9), the partial state passes `validate`, and running the rest of
//! the queue gives Dijkstra's costs (the oracle) and the exhaustive state's costs. The local corrector with
//! and without the early stop returns corrections of equal cost.

mod common;

use std::collections::BTreeSet;

use common::*;
use proptest::prelude::*;
use tpp_dynamic::{
    add_obstacle, connect_point, remove_obstacle, CorrectionOutcome, LocalCorrector, RobotTarget, Rrtx, RrtxConfig,
};
use tpp_geom::{point, ObstacleId, Point, Real, Space};
use tpp_trrt::{LandmarkId, Tree};

const START: (Real, Real) = (1.5, 1.5);
const GOAL: (Real, Real) = (18.5, 18.5);

#[derive(Clone, Debug)]
enum Op {
    Add(ObstacleSpec),
    /// Remove the k-th (modulo) obstacle added so far.
    Remove(usize),
    /// Put the robot at this fraction of the goal's current path (goal end first).
    Move(Real),
}

fn op() -> impl Strategy<Value = Op> {
    prop_oneof![
        3 => obstacle_spec().prop_map(Op::Add),
        1 => (0usize..8).prop_map(Op::Remove),
        1 => (0.0..1.0f64).prop_map(Op::Move),
    ]
}

/// Relative agreement within 1e-9 (both infinite counts as equal).
fn same(a: Real, b: Real) -> bool {
    if a.is_infinite() || b.is_infinite() {
        return a == b;
    }
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
}

/// The point at fraction `t` of the arc length of the goal's tree path in `tree` (the goal end first);
/// `fallback` when the goal is cut off.
fn on_path(tree: &Tree, t: Real, fallback: Point) -> Point {
    let goal_v = tree.nearest(point(GOAL.0, GOAL.1)).expect("a vertex").id;
    if !tree.cost(goal_v).is_finite() {
        return fallback;
    }
    let path = path_points(tree, goal_v);
    let length: Real = path.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
    along(&path, t * length)
}

/// Compares the early-stopped state with the exhaustive one for a robot at `q`.
fn compare(
    exact: (&Tree, &Rrtx),
    lazy: (&Tree, &Rrtx),
    q: Point,
    radius: Real,
    space: &Space,
    n0: &BTreeSet<(u32, u32)>,
) {
    let a = connect_point(exact.0, q, radius, space).map(|c| c.cost);
    let b = connect_point(lazy.0, q, radius, space).map(|c| c.cost);
    match (a, b) {
        (Some(a), Some(b)) => assert!(same(a, b), "the robot's connection costs {b} early, {a} exhaustive"),
        (None, None) => {}
        _ => panic!("one state connects the robot and the other does not: {a:?} vs {b:?}"),
    }
    lazy.1.validate(lazy.0, space).unwrap();
    let (mut tree, mut rrtx) = (lazy.0.clone(), lazy.1.clone());
    rrtx.reduce_inconsistency(&mut tree, space);
    assert_eq!(rrtx.queued(), 0);
    rrtx.validate(&tree, space).unwrap();
    check_oracle(&tree, &expected_edges(&tree, rrtx.radius(), n0), space).unwrap();
    for v in tree.ids() {
        assert!(
            same(tree.cost(v), exact.0.cost(v)),
            "vertex {v}: {} after finishing, {} exhaustive",
            tree.cost(v),
            exact.0.cost(v)
        );
    }
}

fn scenario(seed: u64, radius: Real, ops: &[Op], eager: bool, reach: Real) {
    let (start, goal) = (point(START.0, START.1), point(GOAL.0, GOAL.1));
    let mut space = world(seed, 3, &[start, goal]);
    let mut tree = grown_tree(&space, start, goal, 350, seed);
    let n0 = parent_edges(&tree);
    let config = RrtxConfig {
        eager_costs: eager,
        ..RrtxConfig::new(radius)
    };
    let mut rrtx = Rrtx::new(&mut tree, config, &space).unwrap();
    let (mut lazy_tree, mut lazy) = (tree.clone(), rrtx.clone());
    let mut q = on_path(&tree, 0.0, start);
    let mut added: Vec<ObstacleId> = Vec::new();
    let target_radius = reach * radius;
    for op in ops {
        let changes = match op {
            Op::Add(spec) => {
                let goal_v = tree.nearest(goal).expect("a vertex").id;
                let shape = spec.shape(&path_points(&tree, goal_v));
                if !keeps_free(&space, &shape, &[start, q]) {
                    continue;
                }
                let (id, change) = add_obstacle(&mut space, &shape);
                added.push(id);
                vec![change]
            }
            Op::Remove(k) => {
                if added.is_empty() {
                    continue;
                }
                let id = added.remove(k % added.len());
                vec![remove_obstacle(&mut space, id).expect("present")]
            }
            Op::Move(t) => {
                let p = on_path(&tree, *t, q);
                if space.is_free(p) {
                    q = p;
                }
                Vec::new()
            }
        };
        rrtx.apply(&mut tree, &space, &changes).unwrap();
        let target = RobotTarget {
            point: q,
            radius: target_radius,
        };
        lazy.apply_toward(&mut lazy_tree, &space, &changes, &target).unwrap();
        compare((&tree, &rrtx), (&lazy_tree, &lazy), q, target_radius, &space, &n0);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]

    #[test]
    fn early_stop_gives_the_exhaustive_robot_cost(
        seed in 0u64..10_000,
        radius in 1.0..2.5f64,
        ops in prop::collection::vec(op(), 1..7),
        eager in any::<bool>(),
        reach in 1.0..3.0f64,
    ) {
        scenario(seed, radius, &ops, eager, reach);
    }
}

/// The early stop leaves work queued on a wall across the path (it is not the exhaustive run in disguise).
#[test]
fn a_wall_far_from_the_robot_leaves_work_queued() {
    let (start, goal) = (point(START.0, START.1), point(GOAL.0, GOAL.1));
    let mut space = world(5, 0, &[start, goal]);
    let mut tree = grown_tree(&space, start, goal, 600, 5);
    let mut rrtx = Rrtx::new(&mut tree, RrtxConfig::new(1.5), &space).unwrap();
    let goal_v = tree.nearest(goal).expect("a vertex").id;
    let path = path_points(&tree, goal_v);
    let length: Real = path.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
    // The robot near the root, the wall near the goal: nothing the robot connects through costs more.
    let q = along(&path, 0.95 * length);
    let wall = tpp_geom::Shape::Circle {
        center: along(&path, 0.2 * length),
        radius: 1.0,
    };
    let (_, change) = add_obstacle(&mut space, &wall);
    let mut exact = (tree.clone(), rrtx.clone());
    exact
        .1
        .apply(&mut exact.0, &space, std::slice::from_ref(&change))
        .unwrap();
    let target = RobotTarget { point: q, radius: 1.5 };
    rrtx.apply_toward(&mut tree, &space, &[change], &target).unwrap();
    assert!(rrtx.queued() > 0, "the robot needed none of the repair");
    assert!(rrtx.stats().popped < exact.1.stats().popped);
    compare(
        (&exact.0, &exact.1),
        (&tree, &rrtx),
        q,
        1.5,
        &space,
        &parent_edges(&tree),
    );
}

/// The local corrector with the early stop (the default) and without it, in lockstep over sensed obstacles
/// and robot moves: every correction costs the same.
fn corrector_lockstep(seed: u64, specs: &[(ObstacleSpec, Real)]) {
    let (l0, l1, l2) = (point(2.0, 2.0), point(18.0, 18.0), point(2.0, 18.0));
    let space = world(seed, 2, &[l0, l1, l2]);
    let multi = grown_forest(&space, &[l0, l1, l2], 900, seed);
    let config = RrtxConfig::new(1.5);
    let mut early = LocalCorrector::new(&multi, LandmarkId(0), LandmarkId(1), config, &space).unwrap();
    assert!(early.early_stop());
    let mut full = early.clone();
    full.set_early_stop(false);
    let mut temp = space.clone();
    let mut q = l0;
    let mut current = early.current_path(q, &temp);
    let reference = full.current_path(q, &temp);
    assert!(same(current.cost, reference.cost));
    for (spec, advance) in specs {
        if current.path.len() >= 2 {
            q = along(&current.path, *advance);
        }
        let shape = spec.shape(&current.path[current.path.len().min(1)..]);
        if !keeps_free(&temp, &shape, &[q, l1]) {
            continue;
        }
        let (_, change) = add_obstacle(&mut temp, &shape);
        current = early.apply_obstacles(&temp, std::slice::from_ref(&change), q).unwrap();
        let reference = full.apply_obstacles(&temp, &[change], q).unwrap();
        assert_eq!(current.outcome, reference.outcome);
        assert!(
            same(current.cost, reference.cost),
            "the correction costs {} early, {} exhaustive",
            current.cost,
            reference.cost
        );
        if current.outcome != CorrectionOutcome::Unchanged {
            early.validate(&temp).unwrap();
            let mut finished = early.clone();
            finished.finish(&temp);
            assert_eq!(finished.rrtx().queued(), 0);
            for v in finished.tree().ids() {
                assert!(same(finished.tree().cost(v), full.tree().cost(v)));
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 8, ..ProptestConfig::default() })]

    #[test]
    fn the_corrector_gives_the_same_corrections_with_the_early_stop(
        seed in 0u64..10_000,
        specs in prop::collection::vec((obstacle_spec(), 0.5..6.0f64), 1..6),
    ) {
        corrector_lockstep(seed, &specs);
    }
}
