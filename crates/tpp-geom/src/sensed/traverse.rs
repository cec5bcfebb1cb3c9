//! Exact grid traversal of a segment (Amanatides and Woo, "A Fast Voxel Traversal Algorithm", 1987).

use crate::math::{Point, Real};

/// Visits, in order from `a` to `b`, every cell of the square grid of side `cell` anchored at `origin` that
/// the segment `a`-`b` passes through: cell `(i, j)` is `[origin + i cell, origin + (i + 1) cell)` in each
/// axis, so a point's cell is the floor of its grid coordinates. Where the segment passes exactly through a
/// grid corner, one of the two side cells is visited too (it touches the segment at that corner). The last
/// cell visited is the cell of `b`.
pub fn traverse(a: Point, b: Point, origin: Point, cell: Real, mut visit: impl FnMut(i64, i64)) {
    let (ax, ay) = ((a.x - origin.x) / cell, (a.y - origin.y) / cell);
    let (bx, by) = ((b.x - origin.x) / cell, (b.y - origin.y) / cell);
    let (mut i, mut j) = (ax.floor() as i64, ay.floor() as i64);
    let (ei, ej) = (bx.floor() as i64, by.floor() as i64);
    let (dx, dy) = (bx - ax, by - ay);
    let axis = |d: Real, from: Real, at: i64| -> (i64, Real, Real) {
        if d > 0.0 {
            (1, ((at + 1) as Real - from) / d, 1.0 / d)
        } else if d < 0.0 {
            (-1, (from - at as Real) / -d, -1.0 / d)
        } else {
            (0, Real::INFINITY, Real::INFINITY)
        }
    };
    let (si, mut ti, di) = axis(dx, ax, i);
    let (sj, mut tj, dj) = axis(dy, ay, j);
    visit(i, j);
    // Each step moves one cell toward the end cell in one axis: at most this many steps.
    let mut left = (ei - i).unsigned_abs() + (ej - j).unsigned_abs();
    while left > 0 && (i, j) != (ei, ej) {
        if ti < tj {
            if i == ei {
                // Rounding put the x crossing first although x is done: step y.
                j += sj;
                tj += dj;
            } else {
                i += si;
                ti += di;
            }
        } else if j == ej {
            i += si;
            ti += di;
        } else {
            j += sj;
            tj += dj;
        }
        left -= 1;
        visit(i, j);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::point;
    use proptest::prelude::*;

    fn cells(a: Point, b: Point, h: Real) -> Vec<(i64, i64)> {
        let mut out = Vec::new();
        traverse(a, b, point(0.0, 0.0), h, |i, j| out.push((i, j)));
        out
    }

    #[test]
    fn axis_and_diagonal_segments() {
        assert_eq!(
            cells(point(0.5, 0.5), point(3.5, 0.5), 1.0),
            vec![(0, 0), (1, 0), (2, 0), (3, 0)]
        );
        assert_eq!(
            cells(point(3.5, 0.5), point(0.5, 0.5), 1.0),
            vec![(3, 0), (2, 0), (1, 0), (0, 0)]
        );
        assert_eq!(cells(point(0.2, 0.2), point(0.7, 0.9), 1.0), vec![(0, 0)]);
        let d = cells(point(0.5, 0.1), point(2.5, 1.9), 1.0);
        assert_eq!(d.first(), Some(&(0, 0)));
        assert_eq!(d.last(), Some(&(2, 1)));
        assert_eq!(d.len(), 4);
    }

    proptest! {
        /// Every visited cell meets the segment, the cells form a 4-connected chain from the cell of `a` to the
        /// cell of `b`, and every cell that holds a point of the segment away from the grid lines is visited.
        #[test]
        fn visits_exactly_the_cells_the_segment_crosses(
            ax in -20.0..20.0f64, ay in -20.0..20.0f64, bx in -20.0..20.0f64, by in -20.0..20.0f64,
            h in prop::sample::select(vec![0.1, 0.25, 1.0, 1.7]),
        ) {
            let (a, b) = (point(ax, ay), point(bx, by));
            let got = cells(a, b, h);
            let floor = |p: Point| ((p.x / h).floor() as i64, (p.y / h).floor() as i64);
            prop_assert_eq!(got.first().copied(), Some(floor(a)));
            prop_assert_eq!(got.last().copied(), Some(floor(b)));
            for w in got.windows(2) {
                prop_assert_eq!((w[0].0 - w[1].0).abs() + (w[0].1 - w[1].1).abs(), 1);
            }
            let set: std::collections::BTreeSet<_> = got.iter().copied().collect();
            prop_assert_eq!(set.len(), got.len(), "no cell twice");
            for &(i, j) in &got {
                let lo = point(i as Real * h, j as Real * h);
                let hi = point(lo.x + h, lo.y + h);
                let d = crate::shape::segment_box_distance(a, b, lo, hi);
                prop_assert!(d <= 1e-9 * (1.0 + h), "cell {:?} is {} from the segment", (i, j), d);
            }
            let n = 2000;
            for k in 0..=n {
                let p = a + (b - a) * (k as Real / n as Real);
                let (gx, gy) = (p.x / h, p.y / h);
                let near_line = (gx - gx.round()).abs() < 1e-6 || (gy - gy.round()).abs() < 1e-6;
                if !near_line {
                    prop_assert!(set.contains(&floor(p)), "the cell of {} is missed", p);
                }
            }
        }
    }
}
