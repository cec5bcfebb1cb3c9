use super::*;

/// A rebuild's edges are the pending pairs sorted by `(a, b)`, each once with the cost of its last
/// addition: what one stable sort of the whole list gives.
#[test]
fn rebuild_orders_pairs_and_keeps_the_last_addition() {
    let n = 60u32;
    let mut g = NeighbourGraph::default();
    let mut added = Vec::new();
    let mut x = 12_345u64;
    for k in 0..2_000 {
        x = x
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        let (a, b) = ((x >> 33) as u32 % n, (x >> 13) as u32 % n);
        if a != b {
            g.add_edge(a, b, 1.0, k as Real);
            added.push((a.min(b), a.max(b), k as Real));
        }
    }
    g.rebuild(n as usize);
    added.sort_by_key(|&(a, b, _)| (a, b));
    let want: Vec<(u32, u32, Real)> = added
        .iter()
        .enumerate()
        .filter(|&(i, e)| added.get(i + 1).is_none_or(|next| (next.0, next.1) != (e.0, e.1)))
        .map(|(_, &e)| e)
        .collect();
    let got: Vec<(u32, u32, Real)> = (0..g.edge_count() as u32)
        .map(|e| (g.edges()[e as usize].a, g.edges()[e as usize].b, g.cost(e)))
        .collect();
    assert_eq!(got, want);
    assert!(want.len() < added.len(), "the case has repeated pairs");
}

#[test]
fn edges_are_shared_by_both_ends_and_survive_rebuilds() {
    let mut g = NeighbourGraph::default();
    g.add_edge(2, 0, 1.5, UNKNOWN);
    g.add_edge(1, 2, 0.5, 3.0);
    g.rebuild(3);
    let e = g.find_edge(0, 2).unwrap();
    assert_eq!(g.find_edge(2, 0), Some(e));
    assert_eq!(g.find_edge(0, 1), None);
    assert_eq!(g.neighbour_ids(2).len(), 2);
    assert_eq!((g.edges()[e as usize].a, g.edges()[e as usize].b), (0, 2));
    assert_eq!(g.max_length(), 1.5);
    assert!(!is_known(g.cost(e)) && !is_known(stale(1.0)) && is_known(Real::INFINITY));
    for b in [0.0, 1e-9, 0.3, 7.5, 1e8] {
        let c = stale(b);
        assert!(is_stale(c) && !is_known(c) && stale_bound(c) <= b && stale_bound(c) >= b * (1.0 - 1e-11) - 2e-12);
    }
    assert!(!is_stale(UNKNOWN) && stale_bound(UNKNOWN) == 0.0);
    g.set_cost(e, 2.0);
    assert_eq!(g.cost(e), 2.0);
    // More vertices and an edge later: costs and indices stay.
    g.add_edge(3, 0, 1.0, 4.0);
    g.rebuild(4);
    assert_eq!(g.len(), 4);
    assert_eq!(g.cost(e), 2.0);
    assert_eq!(g.find_edge(2, 0), Some(e));
    assert_eq!(g.cost(g.find_edge(0, 3).unwrap()), 4.0);
    let o = tpp_geom::point(0.0, 0.0);
    assert!((0..g.edge_count() as u32).all(|k| g.entries_agree(k, (o, o))));
    assert_eq!(g.edge_count(), 3);
    assert!(g.memory_bytes() > 0);
    let k = g.entries(1).start;
    assert_eq!((g.id(k), g.entry_cost(k), g.entry_edge(k)), (2, 3.0, 1));
}

#[test]
fn radius_pairs_are_the_pairs_within_the_radius() {
    use tpp_geom::point;
    // A deterministic scatter with points on cell borders and at exactly the radius.
    let mut pts: Vec<(u32, Point)> = (0..300u32)
        .map(|i| {
            let t = i as Real;
            (
                i,
                point((t * 0.618_034).fract() * 7.0 - 3.0, (t * 0.414_214).fract() * 5.0 - 2.0),
            )
        })
        .collect();
    pts.push((300, point(0.0, 0.0)));
    pts.push((301, point(0.75, 0.0)));
    pts.push((302, point(-0.75, 0.0)));
    let r = 0.75;
    for first in [0u32, 150, 302] {
        let mut got = Vec::new();
        radius_pairs(&pts, first, r, |v, u, d| got.push((v, u, d)));
        got.sort_by_key(|a| (a.0, a.1));
        let mut want = Vec::new();
        for &(v, pv) in &pts {
            for &(u, pu) in &pts {
                let d = (pu - pv).norm();
                if u < v && v >= first && d <= r {
                    want.push((v, u, d));
                }
            }
        }
        want.sort_by_key(|a| (a.0, a.1));
        assert_eq!(got, want);
    }
}

#[test]
fn logged_additions_are_resolved_when_read() {
    use tpp_geom::{point, Shape};
    let p = [
        point(0.0, 0.0),
        point(1.0, 0.0),
        point(5.0, 0.0),
        point(6.0, 0.0),
        point(0.0, 3.0),
    ];
    let ends = |a: usize, b: usize| move || (p[a], p[b]);
    let added = |region: Aabb, reach: Aabb, centre: Point| Logged {
        region,
        reach,
        shape: PlacedShape::new(&Shape::Circle {
            center: centre,
            radius: 0.2,
        }),
        radius: 0.1,
    };
    let mut g = NeighbourGraph::default();
    g.add_edge(0, 1, 1.0, 1.0); // through the shape: blocked
    g.add_edge(1, 2, 4.0, 4.0); // in its region only: stale
    g.add_edge(2, 3, 1.0, Real::INFINITY); // blocked stays blocked
    g.add_edge(0, 3, 6.0, UNKNOWN);
    g.add_edge(0, 4, 3.0, 3.0); // meets the reach box but passes the shape by: stale
    g.rebuild(5);
    let e = |a, b| g.find_edge(a, b).unwrap();
    let (e01, e12, e23, e03, e04) = (e(0, 1), e(1, 2), e(2, 3), e(0, 3), e(0, 4));
    let region = (point(-1.0, -1.0), point(3.0, 4.0));
    let reach = (point(-1.0, -1.0), point(0.7, 3.5));
    g.log_additions([added(region, reach, point(0.5, 0.0))]);
    // Stored values are untouched until read.
    assert_eq!(g.cost(e01), 1.0);
    assert_eq!(g.cost_at(e01, ends(0, 1)), Real::INFINITY);
    assert_eq!(stale_bound(g.cost_at(e12, ends(1, 2))), stale_bound(stale(4.0)));
    assert_eq!(g.cost_at(e23, ends(2, 3)), Real::INFINITY);
    assert!(g.cost_at(e03, ends(0, 3)) < 0.0);
    assert!(is_stale(g.cost_at(e04, ends(0, 4))));
    for (k, (a, b)) in [
        (e01, (0, 1)),
        (e12, (1, 2)),
        (e23, (2, 3)),
        (e03, (0, 3)),
        (e04, (0, 4)),
    ] {
        assert!(g.entries_agree(k, (p[a], p[b])));
    }
    // Current now: a known cost set after the log stays.
    g.set_cost(e12, 4.5);
    let k = g.entries(1).find(|&k| g.id(k) == 2).unwrap();
    assert_eq!(
        g.entry_cost_at(k, || unreachable!("current entries are not resolved")),
        4.5
    );
    // One entry resolved alone: its twin still agrees.
    g.log_additions([added(region, region, point(3.0, 0.0))]);
    let k = g.entries(1).find(|&k| g.id(k) == 2).unwrap();
    assert_eq!(g.entry_cost_at(k, ends(1, 2)), Real::INFINITY);
    assert!(g.entries_agree(e12, (p[1], p[2])));
    let k = g.entries(2).find(|&k| g.id(k) == 1).unwrap();
    assert_eq!(g.entry_cost_at(k, ends(1, 2)), Real::INFINITY);
    g.set_cost(e12, 4.5);
    // An edge far from a third addition keeps its cost.
    let far = (point(10.0, 10.0), point(11.0, 11.0));
    g.log_additions([added(far, far, point(10.5, 10.5))]);
    assert_eq!(g.cost_at(e12, ends(1, 2)), 4.5);
    assert_eq!(g.stored(e12), (4.5, 3));
}
