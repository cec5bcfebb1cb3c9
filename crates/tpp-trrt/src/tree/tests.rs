//! Unit tests of the tree's mutators and queries.

use super::*;
use tpp_geom::point;

/// `n` points spread over `[x0, x0 + width] x [y0, y0 + height]` by two golden-ratio-like sequences
/// (deterministic, distinct, no point on another).
fn scatter(n: u32, (x0, width): (Real, Real), (y0, height): (Real, Real)) -> Vec<Point> {
    (0..n)
        .map(|i| {
            let t = i as Real;
            point(
                (t * 0.618_034).fract() * width + x0,
                (t * 0.414_214).fract() * height + y0,
            )
        })
        .collect()
}

/// root(0,0) -> a(1,0) -> b(2,0), root -> c(0,1)
fn small() -> (Tree, VertexId, VertexId, VertexId) {
    let mut t = Tree::new(point(0.0, 0.0));
    let a = t.insert(point(1.0, 0.0), VertexId::ROOT, 1.0).unwrap();
    let b = t.insert(point(2.0, 0.0), a, 1.5).unwrap();
    let c = t.insert(point(0.0, 1.0), VertexId::ROOT, 2.0).unwrap();
    (t, a, b, c)
}

#[test]
fn insert_sets_costs_and_children() {
    let (t, a, b, c) = small();
    t.validate_structure().unwrap();
    assert_eq!(t.cost(b), 2.5);
    assert_eq!(t.parent(b), Some(a));
    let mut kids: Vec<VertexId> = t.children(VertexId::ROOT).collect();
    kids.sort();
    assert_eq!(kids, vec![a, c]);
    assert_eq!(t.path_to_root(b), vec![b, a, VertexId::ROOT]);
    assert_eq!(t.len(), 4);
    assert_eq!(Tree::VERTEX_BYTES, 44);
}

#[test]
fn reparent_propagates_and_refuses_cycles() {
    let (mut t, a, b, c) = small();
    t.reparent(a, c, 0.5).unwrap();
    t.validate_structure().unwrap();
    assert_eq!(t.cost(a), 2.5);
    assert_eq!(t.cost(b), 4.0);
    assert!(t.cost_epoch() > 0);
    assert_eq!(t.reparent(c, b, 1.0), Err(TreeError::Cycle { vertex: c, parent: b }));
    assert_eq!(t.reparent(VertexId::ROOT, b, 1.0), Err(TreeError::Root));
    assert_eq!(t.reparent(b, b, 1.0), Err(TreeError::Cycle { vertex: b, parent: b }));
    assert!(matches!(t.reparent(b, c, 0.0), Err(TreeError::BadEdgeCost(_))));
    assert_eq!(
        t.reparent(VertexId(99), c, 1.0),
        Err(TreeError::UnknownVertex(VertexId(99)))
    );
    t.validate_structure().unwrap();
}

#[test]
fn detach_invalidate_and_revalidate() {
    let (mut t, a, b, c) = small();
    t.detach(a).unwrap();
    t.validate_structure().unwrap();
    assert!(!t.is_attached(a) && !t.is_attached(b));
    assert_eq!(t.parent(b), Some(a));
    t.reparent(a, c, 1.0).unwrap();
    assert_eq!(t.cost(b), 4.5);
    t.invalidate(a).unwrap();
    t.validate_structure().unwrap();
    assert!(!t.is_valid(a));
    assert_eq!(t.parent(b), None);
    assert_eq!(t.valid_count(), 3);
    assert_eq!(t.nearest(point(1.0, 0.0)).unwrap().id, VertexId::ROOT);
    assert_eq!(t.insert(point(5.0, 5.0), a, 1.0), Err(TreeError::Invalid(a)));
    assert_eq!(t.invalidate(VertexId::ROOT), Err(TreeError::Root));
    t.revalidate(a).unwrap();
    t.validate_structure().unwrap();
    assert_eq!(t.nearest(point(1.0, 0.1)).unwrap().id, a);
    assert!(!t.is_attached(a));
}

#[test]
fn set_edge_cost_blocks_and_restores() {
    let (mut t, a, b, _) = small();
    t.set_edge_cost(a, Real::INFINITY).unwrap();
    assert_eq!(t.cost(b), Real::INFINITY);
    t.validate_structure().unwrap();
    t.set_edge_cost(a, 1.0).unwrap();
    assert_eq!(t.cost(b), 2.5);
    assert_eq!(
        t.set_edge_cost(VertexId::ROOT, 1.0),
        Err(TreeError::NoParent(VertexId::ROOT))
    );
}

#[test]
fn queries_are_sorted_and_exact() {
    let (t, a, b, c) = small();
    let mut out = Vec::new();
    t.within(point(1.0, 0.0), 1.0, &mut out);
    let ids: Vec<VertexId> = out.iter().map(|n| n.id).collect();
    assert_eq!(ids, vec![a, VertexId::ROOT, b]);
    t.k_nearest(point(0.0, 0.9), 2, &mut out);
    assert_eq!(out.iter().map(|n| n.id).collect::<Vec<_>>(), vec![c, VertexId::ROOT]);
    assert!(t.memory_bytes() >= 4 * Tree::VERTEX_BYTES);
}

#[test]
fn validate_catches_corruption() {
    let (mut t, a, b, _) = small();
    t.costs[b.index()] = 7.0;
    assert!(matches!(t.validate_structure(), Err(TreeDefect::Cost { .. })));
    let (mut t, a2, b2, _) = small();
    t.links[a2.index()].parent = b2.0;
    assert!(t.validate_structure().is_err());
    let _ = a;
}

#[test]
fn with_detached_is_insert_detached_in_one_pass() {
    let root = point(3.0, -2.0);
    let pts = scatter(500, (0.0, 40.0), (-10.0, 30.0));
    let bulk = Tree::with_detached(root, &pts);
    let mut one = Tree::new(root);
    for &p in &pts {
        one.insert_detached(p);
    }
    bulk.validate_structure().unwrap();
    assert_eq!(bulk.len(), one.len());
    for v in one.ids() {
        assert_eq!(bulk.point(v), one.point(v));
        assert_eq!(bulk.cost(v).to_bits(), one.cost(v).to_bits());
        assert_eq!(bulk.parent(v), one.parent(v));
        assert!(bulk.is_valid(v));
    }
    let (mut a, mut b) = (Vec::new(), Vec::new());
    for q in [point(0.0, 0.0), point(20.0, 5.0), point(39.0, 19.0), point(-5.0, 50.0)] {
        bulk.within(q, 6.0, &mut a);
        one.within(q, 6.0, &mut b);
        assert_eq!(a, b);
        assert_eq!(bulk.nearest(q), one.nearest(q));
        bulk.k_nearest(q, 7, &mut a);
        one.k_nearest(q, 7, &mut b);
        assert_eq!(a, b);
    }
    // It grows like any other tree.
    let mut bulk = bulk;
    let v = bulk.insert(point(1.0, 1.0), VertexId::ROOT, 2.5).unwrap();
    assert_eq!(bulk.nearest(point(1.0, 1.0)).unwrap().id, v);
    bulk.validate_structure().unwrap();
}

#[test]
fn within_box_and_invalidate_many_match_their_one_by_one_forms() {
    let pts = scatter(400, (-5.0, 30.0), (0.0, 20.0));
    let mut a = Tree::new(point(0.0, 0.0));
    for (i, &p) in pts.iter().enumerate() {
        let parent = VertexId((i as u32) / 3);
        a.insert(p, parent, (p - a.point(parent)).norm() + 0.1).unwrap();
    }
    let mut b = a.clone();
    let (lo, hi) = (point(2.0, 3.0), point(9.5, 11.0));
    let mut got = Vec::new();
    a.within_box(lo, hi, &mut got);
    got.sort();
    let want: Vec<VertexId> = a
        .ids()
        .filter(|&v| {
            let p = a.point(v);
            p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y
        })
        .collect();
    assert_eq!(got, want);
    assert!(want.len() > 10);
    // Invalidate the box's vertices (and the root, and one twice, which are skipped) both ways.
    let mut many = want.clone();
    many.push(VertexId::ROOT);
    many.push(want[0]);
    assert_eq!(b.invalidate_many(&many), want.len());
    for &v in &want {
        a.invalidate(v).unwrap();
    }
    a.validate_structure().unwrap();
    b.validate_structure().unwrap();
    for v in a.ids() {
        assert_eq!(a.is_valid(v), b.is_valid(v));
        assert_eq!(a.parent(v), b.parent(v));
        assert_eq!(a.cost(v).to_bits(), b.cost(v).to_bits());
    }
    let (mut x, mut y) = (Vec::new(), Vec::new());
    for q in [point(5.0, 7.0), point(20.0, 2.0), point(-4.0, 19.0)] {
        a.within(q, 4.0, &mut x);
        b.within(q, 4.0, &mut y);
        assert_eq!(x, y);
        assert_eq!(a.nearest(q), b.nearest(q));
    }
    b.within_box(lo, hi, &mut got);
    assert!(got.is_empty(), "invalid vertices leave the index");
}

#[test]
fn spatially_ordered_keeps_the_tree_and_numbers_it_along_the_curve() {
    let pts = scatter(600, (0.0, 40.0), (0.0, 30.0));
    let mut t = Tree::new(point(20.0, 15.0));
    for (i, &p) in pts.iter().enumerate() {
        let parent = VertexId((i as u32) / 4);
        t.insert(p, parent, (p - t.point(parent)).norm() + 0.05).unwrap();
    }
    // Some vertices invalid, a subtree detached: every state survives the renumbering.
    t.invalidate(VertexId(37)).unwrap();
    t.invalidate(VertexId(400)).unwrap();
    t.detach(VertexId(9)).unwrap();
    let (s, map) = t.spatially_ordered();
    s.validate_structure().unwrap();
    assert_eq!(map[0], VertexId::ROOT);
    assert_eq!((s.len(), s.valid_count()), (t.len(), t.valid_count()));
    let mut seen = vec![false; s.len()];
    for v in t.ids() {
        let w = map[v.index()];
        assert!(
            !std::mem::replace(&mut seen[w.index()], true),
            "two vertices map to {w}"
        );
        assert_eq!(s.point(w), t.point(v));
        assert_eq!(s.cost(w).to_bits(), t.cost(v).to_bits());
        assert_eq!(s.edge_cost(w).to_bits(), t.edge_cost(v).to_bits());
        assert_eq!(s.parent(w), t.parent(v).map(|p| map[p.index()]));
        assert_eq!(s.is_valid(w), t.is_valid(v));
        let kids: Vec<VertexId> = s.children(w).collect();
        let mut want: Vec<VertexId> = t.children(v).map(|c| map[c.index()]).collect();
        want.sort();
        assert_eq!(kids, want, "children of {w} in id order");
    }
    // Renumbering again changes nothing.
    let (again, identity) = s.spatially_ordered();
    assert!(identity.iter().enumerate().all(|(i, v)| v.index() == i));
    assert!(s
        .ids()
        .all(|v| again.point(v) == s.point(v) && again.parent(v) == s.parent(v)));
    // Queries answer the same vertices.
    let (mut a, mut b) = (Vec::new(), Vec::new());
    for q in [point(0.0, 0.0), point(20.0, 5.0), point(39.0, 29.0)] {
        s.within(q, 5.0, &mut a);
        t.within(q, 5.0, &mut b);
        let mapped: Vec<VertexId> = b.iter().map(|n| map[n.id.index()]).collect();
        let mut got: Vec<VertexId> = a.iter().map(|n| n.id).collect();
        let mut want = mapped.clone();
        got.sort();
        want.sort();
        assert_eq!(got, want);
        assert!(!got.contains(&map[37]));
    }
    // Consecutive ids are near in the plane: the mean step is a fraction of the input's.
    let step = |tree: &Tree| {
        let n = tree.len() as Real;
        (1..tree.len() - 1)
            .map(|i| (tree.point(VertexId(i as u32 + 1)) - tree.point(VertexId(i as u32))).norm())
            .sum::<Real>()
            / (n - 2.0)
    };
    assert!(step(&s) < 0.25 * step(&t), "{} vs {}", step(&s), step(&t));
}

#[test]
fn dissolve_is_detach_from_the_leaves_up() {
    let pts = scatter(300, (0.0, 20.0), (0.0, 20.0));
    let mut t = Tree::new(point(10.0, 10.0));
    for (i, &p) in pts.iter().enumerate() {
        let parent = VertexId((i as u32) / 3);
        t.insert(p, parent, (p - t.point(parent)).norm() + 0.05).unwrap();
    }
    let mut one = t.clone();
    let v = VertexId(2);
    // One by one: the subtree in post-order, each detached once its children are gone.
    let mut post = Vec::new();
    let mut stack = vec![(v, false)];
    while let Some((x, done)) = stack.pop() {
        if done {
            post.push(x);
        } else {
            stack.push((x, true));
            stack.extend(one.children(x).map(|c| (c, false)));
        }
    }
    for &x in &post {
        one.detach(x).unwrap();
    }
    let mut out = vec![VertexId(999)];
    let n = t.dissolve(v, &mut out).unwrap();
    assert_eq!((n, out[0], out[1]), (post.len(), VertexId(999), v));
    let mut got = out[1..].to_vec();
    got.sort();
    post.sort();
    assert_eq!(got, post);
    t.validate_structure().unwrap();
    for x in t.ids() {
        assert_eq!(t.parent(x), one.parent(x));
        assert_eq!(t.cost(x).to_bits(), one.cost(x).to_bits());
        assert_eq!(t.edge_cost(x).to_bits(), one.edge_cost(x).to_bits());
        let (mut a, mut b): (Vec<_>, Vec<_>) = (t.children(x).collect(), one.children(x).collect());
        a.sort();
        b.sort();
        assert_eq!(a, b);
    }
    assert!(post
        .iter()
        .all(|&x| !t.is_attached(x) && t.children(x).next().is_none()));
    assert_eq!(t.dissolve(VertexId::ROOT, &mut out), Err(TreeError::Root));
    assert_eq!(
        t.dissolve(VertexId(10_000), &mut out),
        Err(TreeError::UnknownVertex(VertexId(10_000)))
    );
}
