//! Unit tests of the repair state on hand-made trees.

use super::*;
use tpp_geom::{point, Bounds, CostParams, Shape, Space};

fn open_space() -> Space {
    Space::new(
        Bounds::new(point(0.0, 0.0), point(10.0, 10.0)),
        0.2,
        CostParams::default(),
    )
}

/// A chain root (1, 5) -> ... -> (9, 5) with vertices every metre, plus a parallel row at y = 7 left
/// detached, so the repair has somewhere to go.
fn chain(space: &Space) -> Tree {
    let mut tree = Tree::new(point(1.0, 5.0));
    let mut prev = VertexId::ROOT;
    for k in 2..=9 {
        let p = point(k as Real, 5.0);
        let c = space.motion_cost(tree.point(prev), p);
        prev = tree.insert(p, prev, c).unwrap();
    }
    for k in 1..=9 {
        tree.insert_detached(point(k as Real, 7.0));
    }
    tree
}

#[test]
fn construction_makes_the_tree_consistent() {
    let space = open_space();
    let mut tree = chain(&space);
    let rrtx = Rrtx::new(&mut tree, RrtxConfig::new(2.1), &space).unwrap();
    rrtx.validate(&tree, &space).unwrap();
    // The detached row is now attached through the radius edges.
    assert!(tree.ids().all(|v| tree.is_attached(v)));
    assert_eq!(rrtx.len(), tree.len());
    assert!(rrtx.edge_count() > tree.len());
}

#[test]
fn a_wall_orphans_and_the_cascade_reroutes() {
    let mut space = open_space();
    let mut tree = chain(&space);
    let mut rrtx = Rrtx::new(&mut tree, RrtxConfig::new(2.1), &space).unwrap();
    let end = VertexId(8);
    assert_eq!(tree.point(end), point(9.0, 5.0));
    let before = tree.cost(end);
    let (_, change) = add_obstacle(
        &mut space,
        &Shape::Rect {
            min: point(4.6, 3.0),
            max: point(5.4, 5.6),
        },
    );
    let stats = rrtx.apply(&mut tree, &space, &[change]).unwrap();
    rrtx.validate(&tree, &space).unwrap();
    assert_eq!(stats.invalidated, 1, "the vertex at (5, 5) is inside the wall");
    assert!(stats.orphans >= 4);
    assert!(tree.cost(end).is_finite() && tree.cost(end) > before);
    assert_eq!(rrtx.invalid_vertices(), &[VertexId(4)]);
}

#[test]
fn removal_restores_the_costs() {
    let mut space = open_space();
    let mut tree = chain(&space);
    let mut rrtx = Rrtx::new(&mut tree, RrtxConfig::new(2.1), &space).unwrap();
    let costs: Vec<Real> = tree.ids().map(|v| tree.cost(v)).collect();
    let (id, change) = add_obstacle(
        &mut space,
        &Shape::Circle {
            center: point(5.0, 5.5),
            radius: 1.0,
        },
    );
    rrtx.apply(&mut tree, &space, &[change]).unwrap();
    rrtx.validate(&tree, &space).unwrap();
    let change = remove_obstacle(&mut space, id).unwrap();
    let stats = rrtx.apply(&mut tree, &space, &[change]).unwrap();
    rrtx.validate(&tree, &space).unwrap();
    assert!(stats.revalidated > 0);
    for v in tree.ids() {
        let (a, b) = (costs[v.index()], tree.cost(v));
        assert!(
            (a - b).abs() <= 1e-9 * a.max(1.0),
            "vertex {v}: {a} before, {b} after the round trip"
        );
    }
}

#[test]
fn growth_is_picked_up_by_sync() {
    let space = open_space();
    let mut tree = chain(&space);
    let mut rrtx = Rrtx::new(&mut tree, RrtxConfig::new(2.1), &space).unwrap();
    let p = point(5.0, 3.0);
    let c = space.motion_cost(point(4.0, 5.0), p);
    tree.insert(p, VertexId(3), c).unwrap();
    let none: [ObstacleChange; 0] = [];
    assert!(matches!(
        rrtx.apply(&mut tree, &space, &none),
        Err(DynamicError::OutOfSync { .. })
    ));
    rrtx.sync(&mut tree, &space);
    rrtx.validate(&tree, &space).unwrap();
}

#[test]
fn config_errors_are_reported() {
    let space = open_space();
    let mut tree = chain(&space);
    assert!(Rrtx::new(&mut tree, RrtxConfig::new(-1.0), &space).is_err());
}

#[test]
fn improving_reparent_falls_back_to_the_checked_one() {
    // tpp-trrt's `reparent_improving`, which the repair relies on: a strict improvement skips the walk, and
    // anything else is refused exactly as `reparent` refuses it.
    let space = open_space();
    let mut tree = chain(&space);
    let (a, far) = (VertexId(1), VertexId(8));
    assert_eq!(
        tree.reparent_improving(a, far, 1.0),
        Err(tpp_trrt::TreeError::Cycle { vertex: a, parent: far })
    );
    let detached = VertexId(9);
    let c = space.motion_cost(tree.point(VertexId::ROOT), tree.point(detached));
    tree.reparent_improving(detached, VertexId::ROOT, c).unwrap();
    assert_eq!(tree.cost(detached), c);
    tree.validate(&space).unwrap();
}

#[test]
fn the_cell_index_finds_the_same_attached_neighbours_as_the_rows() {
    // A scatter with a long tree edge (0 -> far vertex), so far edges matter too.
    let space = Space::new(
        Bounds::new(point(0.0, 0.0), point(30.0, 30.0)),
        0.1,
        CostParams::default(),
    );
    let mut tree = Tree::new(point(1.0, 1.0));
    let far = tree.insert(
        point(25.0, 25.0),
        VertexId::ROOT,
        space.motion_cost(point(1.0, 1.0), point(25.0, 25.0)),
    );
    let far = far.unwrap();
    // Distinct points, none on the root (i = 0 would be).
    for i in 1..=300u32 {
        let t = i as Real;
        tree.insert_detached(point(
            (t * 0.618_034).fract() * 28.0 + 1.0,
            (t * 0.414_214).fract() * 28.0 + 1.0,
        ));
    }
    let mut rrtx = Rrtx::new(&mut tree, RrtxConfig::new(2.5), &space).unwrap();
    assert!(rrtx.cells_current(&tree));
    // Orphans: the root's subtree below `far` and every vertex right of x = 20, marked as propagate does.
    rrtx.marks.clear();
    let mut orphans: Vec<VertexId> = tree
        .ids()
        .filter(|&v| v != VertexId::ROOT && (v == far || tree.point(v).x > 20.0))
        .collect();
    for &o in &orphans {
        rrtx.marks.insert(o.0);
    }
    for &o in &orphans {
        let _ = tree.detach(o);
    }
    let mut with_cells = rrtx.attached_neighbours(&tree, &mut orphans);
    let cells = rrtx.cells.take();
    let mut with_rows = rrtx.attached_neighbours(&tree, &mut orphans);
    rrtx.cells = cells;
    with_cells.sort_unstable();
    with_cells.dedup();
    with_rows.sort_unstable();
    with_rows.dedup();
    assert!(!with_rows.is_empty());
    assert!(
        with_rows.contains(&0),
        "the root is a neighbour of `far` over the long edge"
    );
    assert_eq!(with_cells, with_rows);
}
