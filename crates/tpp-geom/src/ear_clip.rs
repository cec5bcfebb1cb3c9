//! Ear clipping that stays fast on large polygons: a linked ring of vertices, a walk that goes on from
//! the last ear instead of starting over, and a uniform grid of the reflex vertices, so that testing an
//! ear looks only at the reflex vertices near it (only a reflex vertex can lie inside an ear). A
//! 100,000-vertex star takes well under a second instead of minutes.

use crate::math::{Point, Real};

fn orient(a: Point, b: Point, c: Point) -> Real {
    (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)
}

/// A uniform grid of vertex indices over the polygon's bounding box, about one vertex per cell.
struct Grid {
    lo: Point,
    cell: Real,
    cols: usize,
    rows: usize,
    cells: Vec<Vec<usize>>,
}

impl Grid {
    fn new(poly: &[Point], members: impl Iterator<Item = usize>) -> Self {
        let (mut lo, mut hi) = (poly[0], poly[0]);
        for p in poly {
            lo = crate::math::point(lo.x.min(p.x), lo.y.min(p.y));
            hi = crate::math::point(hi.x.max(p.x), hi.y.max(p.y));
        }
        let side = (hi.x - lo.x).max(hi.y - lo.y).max(Real::MIN_POSITIVE);
        let per_side = (poly.len() as Real).sqrt().ceil().clamp(1.0, 1024.0);
        let cell = side / per_side;
        let span = |d: Real| ((d / cell).floor() as usize).saturating_add(1).min(1025);
        let (cols, rows) = (span(hi.x - lo.x), span(hi.y - lo.y));
        let mut grid = Self {
            lo,
            cell,
            cols,
            rows,
            cells: vec![Vec::new(); cols * rows],
        };
        for j in members {
            let (c, r) = grid.cell_of(poly[j]);
            grid.cells[r * cols + c].push(j);
        }
        grid
    }

    fn cell_of(&self, p: Point) -> (usize, usize) {
        let f = |d: Real, n: usize| (((d / self.cell).floor().max(0.0)) as usize).min(n - 1);
        (f(p.x - self.lo.x, self.cols), f(p.y - self.lo.y, self.rows))
    }

    /// True when `pred` holds for some member in the cells that the box `lo`-`hi` touches; when that
    /// box covers more cells than `live` has members, `live` is scanned instead.
    fn any_in(&self, lo: Point, hi: Point, live: &[usize], mut pred: impl FnMut(usize) -> bool) -> bool {
        let (c0, r0) = self.cell_of(lo);
        let (c1, r1) = self.cell_of(hi);
        if (c1 - c0 + 1) * (r1 - r0 + 1) > live.len() {
            return live.iter().any(|&j| pred(j));
        }
        (r0..=r1).any(|r| (c0..=c1).any(|c| self.cells[r * self.cols + c].iter().any(|&j| pred(j))))
    }
}

/// The first vertex from `cur` on (within `left` steps along the ring) whose corner is flat; `cur` after a
/// lap without one.
fn flat_vertex(poly: &[Point], prev: &[usize], next: &[usize], cur: usize, left: usize) -> usize {
    let mut v = cur;
    for _ in 0..left {
        if orient(poly[prev[v]], poly[v], poly[next[v]]) == 0.0 {
            return v;
        }
        v = next[v];
    }
    v
}

/// Triangles of the counter-clockwise simple polygon `poly` (at least 3 points), counter-clockwise.
pub(crate) fn ear_clip(poly: &[Point]) -> Vec<[Point; 3]> {
    let n = poly.len();
    let mut next: Vec<usize> = (0..n).map(|i| (i + 1) % n).collect();
    let mut prev: Vec<usize> = (0..n).map(|i| (i + n - 1) % n).collect();
    let reflex_at = |prev: &[usize], next: &[usize], i: usize| orient(poly[prev[i]], poly[i], poly[next[i]]) <= 0.0;
    let mut reflex: Vec<bool> = (0..n).map(|i| reflex_at(&prev, &next, i)).collect();
    let mut removed = vec![false; n];
    let grid = Grid::new(poly, (0..n).filter(|&i| reflex[i]));
    // The reflex vertices still in the ring, and where each sits in that list (for O(1) removal).
    let mut live: Vec<usize> = (0..n).filter(|&i| reflex[i]).collect();
    let mut slot = vec![usize::MAX; n];
    for (k, &j) in live.iter().enumerate() {
        slot[j] = k;
    }
    let mut drop_live = |live: &mut Vec<usize>, j: usize| {
        let k = slot[j];
        if k != usize::MAX {
            live.swap_remove(k);
            if let Some(&moved) = live.get(k) {
                slot[moved] = k;
            }
            slot[j] = usize::MAX;
        }
    };
    let mut out = Vec::with_capacity(n.saturating_sub(2));
    let (mut cur, mut left, mut misses) = (0usize, n, 0usize);
    while left > 3 {
        let (ia, ic) = (prev[cur], next[cur]);
        let (a, b, c) = (poly[ia], poly[cur], poly[ic]);
        let is_ear = !reflex[cur] && {
            let lo = crate::math::point(a.x.min(b.x).min(c.x), a.y.min(b.y).min(c.y));
            let hi = crate::math::point(a.x.max(b.x).max(c.x), a.y.max(b.y).max(c.y));
            live.is_empty()
                || !grid.any_in(lo, hi, &live, |j| {
                    reflex[j] && !removed[j] && j != ia && j != cur && j != ic && {
                        let p = poly[j];
                        orient(a, b, p) >= 0.0 && orient(b, c, p) >= 0.0 && orient(c, a, p) >= 0.0
                    }
                })
        };
        if !is_ear && misses > left {
            // A full lap without an ear: only collinear runs are left. Drop a flat vertex and go on.
            cur = flat_vertex(poly, &prev, &next, cur, left);
        }
        if is_ear || misses > left {
            if is_ear {
                out.push([a, b, c]);
            }
            removed[cur] = true;
            drop_live(&mut live, cur);
            next[ia] = ic;
            prev[ic] = ia;
            left -= 1;
            for v in [ia, ic] {
                reflex[v] = reflex[v] && reflex_at(&prev, &next, v);
                if !reflex[v] {
                    drop_live(&mut live, v);
                }
            }
            // Go on two vertices ahead rather than at a neighbour: clipping next to the last ear again
            // and again makes a fan of ever larger triangles.
            cur = next[ic];
            misses = 0;
        } else {
            cur = next[cur];
            misses += 1;
        }
    }
    let (a, b, c) = (poly[prev[cur]], poly[cur], poly[next[cur]]);
    if orient(a, b, c) > 0.0 {
        out.push([a, b, c]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::point;
    use proptest::prelude::*;

    fn area(poly: &[Point]) -> Real {
        let n = poly.len();
        (0..n)
            .map(|i| poly[i].x * poly[(i + 1) % n].y - poly[(i + 1) % n].x * poly[i].y)
            .sum::<Real>()
            / 2.0
    }

    fn star(radii: &[Real]) -> Vec<Point> {
        let n = radii.len();
        radii
            .iter()
            .enumerate()
            .map(|(k, r)| {
                let t = k as Real / n as Real * std::f64::consts::TAU;
                point(r * t.cos(), r * t.sin())
            })
            .collect()
    }

    #[test]
    fn an_l_shape_and_a_large_star_are_covered_exactly() {
        let l = [
            point(0.0, 0.0),
            point(4.0, 0.0),
            point(4.0, 1.0),
            point(1.0, 1.0),
            point(1.0, 3.0),
            point(0.0, 3.0),
        ];
        let tris = ear_clip(&l);
        assert_eq!(tris.len(), 4);
        let total: Real = tris.iter().map(|t| area(t)).sum();
        assert!((total - 6.0).abs() < 1e-12, "{total}");
        let radii: Vec<Real> = (0..100_000).map(|k| if k % 2 == 0 { 100.0 } else { 90.0 }).collect();
        let big = star(&radii);
        let tris = ear_clip(&big);
        assert_eq!(tris.len(), big.len() - 2);
        let total: Real = tris.iter().map(|t| area(t)).sum();
        assert!((total - area(&big)).abs() < 1e-6 * area(&big), "{total}");
    }

    proptest! {
        /// Every triangle is counter-clockwise and they add up to the polygon's area.
        #[test]
        fn star_polygons_are_covered(radii in prop::collection::vec(1.0f64..10.0, 3..80)) {
            let poly = star(&radii);
            let tris = ear_clip(&poly);
            prop_assert!(tris.iter().all(|t| orient(t[0], t[1], t[2]) > 0.0));
            let total: Real = tris.iter().map(|t| area(t)).sum();
            prop_assert!((total - area(&poly)).abs() < 1e-9 * area(&poly).max(1.0), "{} vs {}", total, area(&poly));
        }
    }
}
