//! Local path correction (paper IV-A) under random sequences of sensed obstacles and robot moves: `T_new`
//! keeps every invariant, its costs equal Dijkstra's over its neighbour graph (radius pairs, the two trees'
//! edges and their links), every returned path is valid from the robot to the goal with its cost equal to a
//! recomputation, and "no path" is only reported when no vertex connects. A detour (a tree path found without
//! repairing) is valid as well, and the background repair after it (or after changes kept pending) restores
//! every invariant.

mod common;

use std::collections::BTreeSet;

use common::*;
use proptest::prelude::*;
use tpp_dynamic::{
    add_obstacle, connect_point, polyline_cost, remaining_cost, Correction, CorrectionOutcome, LocalCorrector,
    RrtxConfig,
};
use tpp_geom::{point, CostSpace, Point, Real, Space};
use tpp_trrt::{LandmarkId, MultiTree, Tree, VertexId};

const L0: (Real, Real) = (2.0, 2.0);
const L1: (Real, Real) = (18.0, 18.0);
const L2: (Real, Real) = (2.0, 18.0);

#[derive(Clone, Debug)]
enum Op {
    Sense(ObstacleSpec),
    /// Advance the robot by this many metres along its path.
    Advance(Real),
}

fn op() -> impl Strategy<Value = Op> {
    prop_oneof![2 => obstacle_spec().prop_map(Op::Sense), 1 => (0.5..6.0f64).prop_map(Op::Advance)]
}

/// The `N0` edges of `T_new`, found independently: the two landmark trees' edges and their links, mapped to
/// `T_new` ids by position.
fn n0_of(multi: &MultiTree, a: LandmarkId, b: LandmarkId, t_new: &Tree) -> BTreeSet<(u32, u32)> {
    let id = |p: Point| t_new.nearest(p).filter(|n| n.distance < 1e-9).map(|n| n.id.0);
    let mut out = BTreeSet::new();
    let mut add = |p: Point, q: Point| {
        if let (Some(x), Some(y)) = (id(p), id(q)) {
            if x != y {
                out.insert((x.min(y), x.max(y)));
            }
        }
    };
    for l in [a, b] {
        let t = multi.tree(l);
        for v in t.ids() {
            if let Some(p) = t.parent(v) {
                add(t.point(v), t.point(p));
            }
        }
    }
    let (lo, hi) = if a < b { (a, b) } else { (b, a) };
    for link in multi.links(a, b) {
        if link.cost.is_finite() {
            add(multi.tree(lo).point(link.u), multi.tree(hi).point(link.v));
        }
    }
    out
}

/// Every vertex of `T_new` sits where its source vertex does, the root is the goal landmark's, and the
/// vertices are numbered along the curve: consecutive ids are far closer than in the sources' order.
fn check_sources(lc: &LocalCorrector, multi: &MultiTree) {
    let t = lc.tree();
    assert_eq!(lc.source(VertexId::ROOT), Some((lc.to(), VertexId::ROOT)));
    for v in t.ids() {
        let (l, src) = lc.source(v).expect("every vertex has a source");
        assert_eq!(
            t.point(v),
            multi.tree(l).point(src),
            "vertex {v} is not at its source {l:?}/{src}"
        );
    }
    assert_eq!(lc.source(VertexId(t.len() as u32)), None);
    let mean_step = |pts: &[Point]| pts.windows(2).map(|w| (w[1] - w[0]).norm()).sum::<f64>() / (pts.len() - 1) as f64;
    let ours: Vec<Point> = t.ids().skip(1).map(|v| t.point(v)).collect();
    let theirs: Vec<Point> = t
        .ids()
        .skip(1)
        .map(|v| lc.source(v).unwrap())
        .collect::<BTreeSet<_>>()
        .into_iter()
        .map(|(l, src)| multi.tree(l).point(src))
        .collect();
    assert!(
        mean_step(&ours) < 0.5 * mean_step(&theirs),
        "T_new is not numbered along the curve: mean step {} m vs {} m in the sources' order",
        mean_step(&ours),
        mean_step(&theirs)
    );
}

/// `lc` validates as it is (maybe with an early stop's queue left), and once its queue is run to the end its
/// costs are Dijkstra's.
fn check_tree(lc: &LocalCorrector, n0: &BTreeSet<(u32, u32)>, space: &impl CostSpace) {
    lc.validate(space).unwrap();
    let mut lc = lc.clone();
    lc.finish(space);
    lc.validate(space).unwrap();
    let edges = expected_edges(lc.tree(), lc.rrtx().radius(), n0);
    let mine: BTreeSet<(u32, u32)> = lc.rrtx().edges().map(|(a, b)| (a.0, b.0)).collect();
    assert_eq!(mine, edges, "T_new's neighbour graph is not its definition");
    check_oracle(lc.tree(), &edges, space).unwrap();
}

fn check_path(c: &Correction, q: Point, goal: Point, space: &Space) {
    match c.outcome {
        CorrectionOutcome::NoPath => assert!(!c.feasible() && c.path.is_empty() && c.cost == Real::INFINITY),
        _ => {
            assert!(c.feasible());
            assert_eq!(c.path.first(), Some(&q), "the path starts at the robot");
            assert_eq!(c.path.last(), Some(&goal), "the path ends at the goal");
            assert!(space.score_path(&c.path).valid, "the path is valid");
            assert!(
                close(c.cost, polyline_cost(&c.path, space)),
                "{} vs {}",
                c.cost,
                polyline_cost(&c.path, space)
            );
        }
    }
}

/// Checks what a correction did: a kept path was free, a repair or a detour (then repaired in the
/// background) leaves a tree that passes every check, "no path" only when nothing connects. The first triple
/// is the seed, whether a detour was asked for, and whether the path was still free.
fn check_outcome(
    lc: &mut LocalCorrector,
    current: &Correction,
    (seed, detour, was_valid): (u64, bool, bool),
    (n0, temp, q): (&BTreeSet<(u32, u32)>, &Space, Point),
) {
    match current.outcome {
        CorrectionOutcome::Unchanged => {
            assert!(was_valid, "a blocked path is never kept");
            if seed % 2 == 1 {
                // The background update applies what is pending, the path stays.
                lc.apply_in_background(temp, &[]).unwrap();
                assert!(lc.pending_changes().is_empty());
                assert_eq!(lc.path(), &current.path[..]);
                check_tree(lc, n0, temp);
            }
        }
        CorrectionOutcome::Repaired => check_tree(lc, n0, temp),
        CorrectionOutcome::Detour => {
            assert!(detour && !was_valid, "a detour answers a blocked path, when asked for");
            assert!(!lc.pending_changes().is_empty(), "a detour repairs nothing");
            lc.apply_in_background(temp, &[]).unwrap();
            assert!(lc.pending_changes().is_empty());
            check_tree(lc, n0, temp);
        }
        CorrectionOutcome::NoPath => {
            check_tree(lc, n0, temp);
            let t = lc.tree();
            assert!(connect_point(t, q, 1e9, temp).is_none());
            assert!(t
                .ids()
                .all(|v| !t.cost(v).is_finite() || !temp.segment_valid(q, t.point(v))));
        }
    }
}

fn scenario(seed: u64, ops: &[Op]) {
    let (l0, l1, l2) = (point(L0.0, L0.1), point(L1.0, L1.1), point(L2.0, L2.1));
    let space = world(seed, 2, &[l0, l1, l2]);
    let multi = grown_forest(&space, &[l0, l1, l2], 900, seed);
    let (a, b) = (LandmarkId(0), LandmarkId(1));
    let config = RrtxConfig {
        eager_costs: seed % 2 == 0,
        ..RrtxConfig::new(1.5)
    };
    let mut lc = LocalCorrector::new(&multi, a, b, config, &space).unwrap();
    let n0 = n0_of(&multi, a, b, lc.tree());
    check_tree(&lc, &n0, &space);
    assert_eq!(lc.tree().point(lc.start_vertex()), l0);
    check_sources(&lc, &multi);
    let mut temp = space.clone();
    let mut q = l0;
    let mut current = lc.current_path(q, &temp);
    check_path(&current, q, l1, &temp);
    if current.outcome == CorrectionOutcome::Unchanged {
        let root_cost = lc.tree().cost(lc.start_vertex());
        assert!(
            close(current.cost, root_cost),
            "at the start the path is the tree path of the start vertex"
        );
    }
    for op in ops {
        match op {
            Op::Advance(s) => {
                if current.path.len() >= 2 {
                    q = along(&current.path, *s);
                    // CONTRACTS section 1 samples each segment at the middles of its subdivisions, so
                    // the rest of a segment may cost more than the whole segment (seed 8910: a 1.2 m
                    // segment grazing a wall costs 71.6, its last 0.9 m 113.7): the rest is checked
                    // against its own recomputation, never against the full path's cost.
                    let rest = remaining_cost(&current.path, q, &temp);
                    let tail = tpp_dynamic::remaining_path(&current.path, q);
                    assert_eq!(tail.first(), Some(&q));
                    assert_eq!(tail.last(), Some(&l1));
                    let score = temp.score_path(&tail);
                    assert!(score.valid, "the rest of a valid path is valid");
                    assert!(close(rest, score.cost), "{rest} vs its recomputation {}", score.cost);
                }
            }
            Op::Sense(spec) => {
                let shape = spec.shape(&current.path[current.path.len().min(1)..]);
                if !keeps_free(&temp, &shape, &[q, l1]) {
                    continue;
                }
                let (_, change) = add_obstacle(&mut temp, &shape);
                let was_valid = temp.score_path(&tpp_dynamic::remaining_path(&current.path, q)).valid;
                // Every third seed asks for a detour first (the supervisor's way), repaired afterwards.
                let detour = seed % 3 == 0;
                current = if detour {
                    match lc.detour(&temp, &[change], q) {
                        Some(c) => c,
                        None => lc.apply_obstacles(&temp, &[], q).unwrap(),
                    }
                } else {
                    lc.apply_obstacles(&temp, &[change], q).unwrap()
                };
                check_path(&current, q, l1, &temp);
                check_outcome(&mut lc, &current, (seed, detour, was_valid), (&n0, &temp, q));
                if current.outcome != CorrectionOutcome::Unchanged {
                    assert!(lc.pending_changes().is_empty());
                }
            }
        }
    }
    // The landmark trees were not touched.
    multi.validate(&space).unwrap();
    let _ = VertexId::ROOT;
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]

    #[test]
    fn corrections_keep_every_invariant(seed in 0u64..10_000, ops in prop::collection::vec(op(), 1..8)) {
        scenario(seed, &ops);
    }
}

#[test]
fn a_wall_across_the_path_is_corrected_and_a_far_obstacle_is_not() {
    let (l0, l1, l2) = (point(L0.0, L0.1), point(L1.0, L1.1), point(L2.0, L2.1));
    let space = world(11, 1, &[l0, l1, l2]);
    let multi = grown_forest(&space, &[l0, l1, l2], 1500, 11);
    let mut lc = LocalCorrector::new(&multi, LandmarkId(0), LandmarkId(1), RrtxConfig::new(1.5), &space).unwrap();
    let mut temp = space.clone();
    let first = lc.current_path(l0, &temp);
    assert_eq!(first.outcome, CorrectionOutcome::Unchanged);
    // Far from the path: nothing to repair, the change stays pending.
    let far = tpp_geom::Shape::Circle {
        center: point(18.0, 2.0),
        radius: 0.5,
    };
    let far = if first.path.iter().all(|p| (p - point(18.0, 2.0)).norm() > 3.0) {
        far
    } else {
        return;
    };
    let (_, change) = add_obstacle(&mut temp, &far);
    let c = lc.apply_obstacles(&temp, &[change], l0).unwrap();
    assert_eq!(c.outcome, CorrectionOutcome::Unchanged);
    assert_eq!(lc.pending_changes().len(), 1);
    // Across the middle of the path: repaired, both changes applied.
    let mid = first.path[first.path.len() / 2];
    let wall = tpp_geom::Shape::Circle {
        center: mid,
        radius: 1.0,
    };
    let (_, change) = add_obstacle(&mut temp, &wall);
    let c = lc.apply_obstacles(&temp, &[change], l0).unwrap();
    assert_eq!(c.outcome, CorrectionOutcome::Repaired);
    assert!(lc.pending_changes().is_empty());
    check_path(&c, l0, l1, &temp);
    assert!(c.cost > first.cost);
    lc.validate(&temp).unwrap();
}

#[test]
fn unknown_landmarks_are_refused() {
    let space = world(1, 0, &[]);
    let multi = grown_forest(&space, &[point(2.0, 2.0), point(5.0, 5.0)], 50, 1);
    let e = LocalCorrector::new(&multi, LandmarkId(0), LandmarkId(7), RrtxConfig::new(1.0), &space).unwrap_err();
    assert_eq!(e.to_string(), "landmark 7 does not exist: the planner has 2 landmarks");
}

/// The rest of a path from a point inside a segment that grazes a wall costs more than the whole path's
/// share of that segment under the midpoint rule; advancing there must not be taken for an error.
#[test]
fn advancing_into_a_grazing_segment() {
    scenario(8910, &[Op::Advance(5.661186494552724)]);
}
