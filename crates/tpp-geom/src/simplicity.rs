//! Is a closed polyline simple? The Shamos–Hoey sweep line, O(n log n) pair tests instead of n^2 / 2.
//!
//! The edges are swept from left to right (by lexicographic `(x, y)` order of their endpoints). The edges
//! that the sweep line crosses are kept ordered by height; an edge is tested only against its neighbours
//! in that order, when it is inserted, and the two edges that become neighbours when one is removed are
//! tested then. Until the first crossing the order never changes, so the two edges of the leftmost
//! crossing become neighbours before the sweep passes it: if any pair meets, some tested pair does.
//! Which pairs "meet" is the caller's exact test ([`crate::shape::check_polygon`] allows the shared
//! endpoint of consecutive edges, nothing else).
//!
//! The ordered list is a sorted vector (binary search, then an insert); that costs a memmove of the
//! active edges per event, which is small next to the comparisons for any polygon of at most 10^6
//! vertices.

use std::cmp::Ordering;

use crate::math::{Point, Real};

/// Edge `i` of the closed polyline `points`: from point `i` to point `i + 1` (wrapping), as
/// (left, right) in lexicographic order.
fn ends(points: &[Point], i: usize) -> (Point, Point) {
    let (a, b) = (points[i], points[(i + 1) % points.len()]);
    if (a.x, a.y) <= (b.x, b.y) {
        (a, b)
    } else {
        (b, a)
    }
}

/// The height of edge `(l, r)` at abscissa `x` (clamped to the edge; a vertical edge gives its foot).
fn y_at(l: Point, r: Point, x: Real) -> Real {
    if r.x == l.x {
        return l.y;
    }
    let x = x.clamp(l.x, r.x);
    l.y + (r.y - l.y) * ((x - l.x) / (r.x - l.x))
}

/// The order of edges `a` and `b` on the sweep line at abscissa `x`: by height, then by slope (the one
/// turning counter-clockwise is above), then by index.
fn order(points: &[Point], a: usize, b: usize, x: Real) -> Ordering {
    let (la, ra) = ends(points, a);
    let (lb, rb) = ends(points, b);
    y_at(la, ra, x).total_cmp(&y_at(lb, rb, x)).then_with(|| {
        let (da, db) = (ra - la, rb - lb);
        let cross = da.x * db.y - da.y * db.x;
        (0.0 as Real).total_cmp(&cross).then(a.cmp(&b))
    })
}

/// The first pair of edges `(i, j)`, `i < j`, that the sweep finds meeting by `meets(i, j)`, or `None`
/// when no pair of the closed polyline `points` (at least 3 of them) meets.
pub(crate) fn sweep_crossing(points: &[Point], meets: impl Fn(usize, usize) -> bool) -> Option<(usize, usize)> {
    let n = points.len();
    // (point, 0 = insert | 1 = remove, edge): inserts first at a shared point, so edges that touch there
    // are both on the line.
    let mut events: Vec<(Point, u8, usize)> = (0..n)
        .flat_map(|i| {
            let (l, r) = ends(points, i);
            [(l, 0u8, i), (r, 1u8, i)]
        })
        .collect();
    events.sort_by(|p, q| {
        (p.0.x.total_cmp(&q.0.x))
            .then(p.0.y.total_cmp(&q.0.y))
            .then(p.1.cmp(&q.1))
            .then(p.2.cmp(&q.2))
    });
    let test = |a: usize, b: usize| meets(a.min(b), a.max(b)).then_some((a.min(b), a.max(b)));
    let mut active: Vec<usize> = Vec::new();
    for (p, kind, e) in events {
        if kind == 0 {
            let pos = active.partition_point(|&t| order(points, t, e, p.x) == Ordering::Less);
            active.insert(pos, e);
            let below = pos.checked_sub(1).and_then(|k| test(active[k], e));
            let above = active.get(pos + 1).and_then(|&t| test(e, t));
            if let Some(pair) = below.or(above) {
                return Some(pair);
            }
        } else {
            let guess = active.partition_point(|&t| order(points, t, e, p.x) == Ordering::Less);
            let pos = (guess..active.len())
                .chain(0..guess)
                .find(|&k| active[k] == e)
                .expect("every removed edge was inserted");
            active.remove(pos);
            if pos > 0 && pos < active.len() {
                if let Some(pair) = test(active[pos - 1], active[pos]) {
                    return Some(pair);
                }
            }
        }
    }
    None
}

/// The first pair `(i, j)`, `i < j`, in lexicographic order, for which `meets(i, j)` holds: the n^2 / 2
/// reference the sweep must agree with.
pub(crate) fn brute_crossing(n: usize, meets: impl Fn(usize, usize) -> bool) -> Option<(usize, usize)> {
    (0..n)
        .flat_map(|i| ((i + 1)..n).map(move |j| (i, j)))
        .find(|&(i, j)| meets(i, j))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::point;
    use crate::shape::segment_segment_distance;
    use proptest::prelude::*;

    /// Non-adjacent edges meet when they share a point; consecutive ones only when they fold back.
    fn meets(pts: &[Point]) -> impl Fn(usize, usize) -> bool + '_ {
        let n = pts.len();
        move |i, j| {
            let (a, b) = (pts[i], pts[(i + 1) % n]);
            let (c, d) = (pts[j], pts[(j + 1) % n]);
            if j == i + 1 || (i == 0 && j == n - 1) {
                let (s, p, q) = if j == i + 1 { (b, a, d) } else { (a, b, c) };
                let (u, v) = (p - s, q - s);
                u.x * v.y - u.y * v.x == 0.0 && u.dot(&v) > 0.0
            } else {
                segment_segment_distance(a, b, c, d) == 0.0
            }
        }
    }

    #[test]
    fn a_large_star_is_simple_and_a_bow_tie_is_not() {
        let n = 20_000;
        let star: Vec<Point> = (0..n)
            .map(|k| {
                let t = k as Real / n as Real * std::f64::consts::TAU;
                let r = if k % 2 == 0 { 10.0 } else { 7.0 };
                point(r * t.cos(), r * t.sin())
            })
            .collect();
        assert_eq!(sweep_crossing(&star, meets(&star)), None);
        let bow = [point(0.0, 0.0), point(2.0, 2.0), point(2.0, 0.0), point(0.0, 2.0)];
        assert_eq!(sweep_crossing(&bow, meets(&bow)), Some((0, 2)));
    }

    #[test]
    fn a_touching_vertex_is_found() {
        // Point 4 lies on edge 0 (from [0, 0] to [4, 0]).
        let pts = [
            point(0.0, 0.0),
            point(4.0, 0.0),
            point(4.0, 3.0),
            point(3.0, 3.0),
            point(2.0, 0.0),
            point(0.0, 3.0),
        ];
        assert!(sweep_crossing(&pts, meets(&pts)).is_some());
        assert!(brute_crossing(pts.len(), meets(&pts)).is_some());
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

        /// On random polygons (small integer grid: many touches, collinear overlaps and vertical edges)
        /// the sweep finds a crossing exactly when the brute force does.
        #[test]
        fn sweep_agrees_with_brute_force(raw in prop::collection::vec((0i32..8, 0i32..8), 3..14)) {
            let pts: Vec<Point> = raw.iter().map(|&(x, y)| point(Real::from(x), Real::from(y))).collect();
            prop_assume!((0..pts.len()).all(|i| pts[i] != pts[(i + 1) % pts.len()]));
            let sweep = sweep_crossing(&pts, meets(&pts));
            let brute = brute_crossing(pts.len(), meets(&pts));
            prop_assert_eq!(sweep.is_some(), brute.is_some(), "{:?} sweep {:?} brute {:?}", pts, sweep, brute);
        }

        /// Star-shaped polygons (points sorted by angle around a centre) are simple; the sweep agrees.
        #[test]
        fn sweep_agrees_on_star_polygons(radii in prop::collection::vec(1.0f64..10.0, 3..60)) {
            let n = radii.len();
            let pts: Vec<Point> = radii.iter().enumerate().map(|(k, r)| {
                let t = k as Real / n as Real * std::f64::consts::TAU;
                point(r * t.cos(), r * t.sin())
            }).collect();
            let sweep = sweep_crossing(&pts, meets(&pts));
            let brute = brute_crossing(n, meets(&pts));
            prop_assert_eq!(sweep.is_some(), brute.is_some(), "{:?}", pts);
        }
    }
}
