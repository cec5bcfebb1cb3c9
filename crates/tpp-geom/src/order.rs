//! Hilbert-curve orders of points: numbering the vertices of a tree along the curve puts points that are
//! near in the plane near in memory, so a computation that walks a neighbourhood (a repair around a new
//! obstacle, a radius query's candidates) reads a few compact ranges of every per-vertex table instead of
//! scattered entries. The curve is continuous, so consecutive indices are adjacent cells (a Z-order curve
//! jumps).
//!
//! ```
//! use tpp_geom::order::hilbert_order;
//! use tpp_geom::point;
//!
//! // Four corners of a square, listed out of order: the curve visits them around the square.
//! let corners = [point(0.0, 0.0), point(1.0, 1.0), point(0.0, 1.0), point(1.0, 0.0)];
//! assert_eq!(hilbert_order(&corners), vec![0, 2, 1, 3]);
//! ```

use crate::math::{Point, Real};

/// Bits per axis of the grid [`hilbert_order`] snaps points to: 65,536 cells a side, 1.5 mm on a 100 m map.
pub const GRID_BITS: u32 = 16;

/// The index along the Hilbert curve of order `bits` (a `2^bits x 2^bits` grid) of the cell `(x, y)`; the
/// coordinates' bits above `bits` are ignored. A bijection from the grid onto `0..4^bits`, and cells with
/// consecutive indices share a side. `bits` is at most 32.
pub fn hilbert_index(x: u32, y: u32, bits: u32) -> u64 {
    assert!(
        (1..=32).contains(&bits),
        "a Hilbert curve of order {bits} is not supported (1..=32)"
    );
    let n: u64 = 1 << bits;
    let mask = n - 1;
    let (mut x, mut y) = (u64::from(x) & mask, u64::from(y) & mask);
    let mut d = 0u64;
    let mut s = n / 2;
    while s > 0 {
        let rx = u64::from(x & s != 0);
        let ry = u64::from(y & s != 0);
        d += s * s * ((3 * rx) ^ ry);
        // Rotate the quadrant so the curve inside it runs as the order-one curve does.
        if ry == 0 {
            if rx == 1 {
                x = mask - x;
                y = mask - y;
            }
            std::mem::swap(&mut x, &mut y);
        }
        s /= 2;
    }
    d
}

/// The positions of `points` in Hilbert-curve order over their bounding box (snapped to a grid of
/// [`GRID_BITS`] bits a side); points in one cell keep their relative order, so the result is deterministic.
/// Non-finite coordinates snap to the box's low edge.
pub fn hilbert_order(points: &[Point]) -> Vec<usize> {
    let finite = |v: Real| if v.is_finite() { v } else { 0.0 };
    let (mut lo, mut hi) = ([Real::INFINITY; 2], [Real::NEG_INFINITY; 2]);
    for p in points {
        for k in 0..2 {
            if p[k].is_finite() {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
    }
    let span = (0..2)
        .map(|k| hi[k] - lo[k])
        .filter(|s| s.is_finite())
        .fold(0.0, Real::max);
    let cells = ((1u64 << GRID_BITS) - 1) as Real;
    let scale = if span > 0.0 { cells / span } else { 0.0 };
    // Float-to-int casts saturate (NaN to 0), so every point snaps into the grid.
    let snap = |v: Real, k: usize| (finite(v - lo[k]) * scale).clamp(0.0, cells) as u32;
    let mut keyed: Vec<(u64, usize)> = points
        .iter()
        .enumerate()
        .map(|(i, p)| (hilbert_index(snap(p.x, 0), snap(p.y, 1), GRID_BITS), i))
        .collect();
    keyed.sort_unstable();
    keyed.into_iter().map(|(_, i)| i).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::point;
    use proptest::prelude::*;

    #[test]
    fn order_one_visits_the_four_cells_in_a_u() {
        let d: Vec<u64> = [(0, 0), (0, 1), (1, 1), (1, 0)]
            .iter()
            .map(|&(x, y)| hilbert_index(x, y, 1))
            .collect();
        assert_eq!(d, vec![0, 1, 2, 3]);
    }

    /// Every small order: a bijection onto `0..4^bits` whose consecutive cells share a side.
    #[test]
    fn small_orders_are_continuous_bijections() {
        for bits in 1..=6 {
            let n = 1u32 << bits;
            let mut cell_at = vec![None; (n * n) as usize];
            for x in 0..n {
                for y in 0..n {
                    let d = hilbert_index(x, y, bits) as usize;
                    assert!(cell_at[d].is_none(), "order {bits}: index {d} given twice");
                    cell_at[d] = Some((x as i64, y as i64));
                }
            }
            let cells: Vec<(i64, i64)> = cell_at.into_iter().map(|c| c.expect("every index used")).collect();
            for w in cells.windows(2) {
                let step = (w[0].0 - w[1].0).abs() + (w[0].1 - w[1].1).abs();
                assert_eq!(
                    step, 1,
                    "order {bits}: {:?} -> {:?} is not a step to a side",
                    w[0], w[1]
                );
            }
        }
    }

    #[test]
    fn the_order_of_no_point_or_one_is_trivial() {
        assert!(hilbert_order(&[]).is_empty());
        assert_eq!(hilbert_order(&[point(3.0, -2.0)]), vec![0]);
        // Equal points keep their order.
        assert_eq!(hilbert_order(&[point(1.0, 1.0); 3]), vec![0, 1, 2]);
    }

    #[test]
    fn non_finite_points_are_ordered_not_lost() {
        let pts = [
            point(0.0, 0.0),
            point(Real::NAN, 1.0),
            point(2.0, Real::INFINITY),
            point(2.0, 2.0),
        ];
        let mut order = hilbert_order(&pts);
        order.sort_unstable();
        assert_eq!(order, vec![0, 1, 2, 3]);
    }

    /// Points on a fine grid come out in the curve's order: a walk whose steps are one grid spacing.
    #[test]
    fn grid_points_come_out_as_a_walk() {
        let n = 32;
        let mut pts = Vec::new();
        for i in 0..n {
            for j in 0..n {
                // Listed column-major and shifted, so the input order is not the answer.
                pts.push(point(10.0 + j as Real * 0.5, -4.0 + i as Real * 0.5));
            }
        }
        let order = hilbert_order(&pts);
        for w in order.windows(2) {
            let d = (pts[w[0]] - pts[w[1]]).norm();
            assert!((d - 0.5).abs() < 1e-12, "a jump of {d} m between consecutive points");
        }
    }

    proptest! {
        #[test]
        fn the_order_is_a_deterministic_permutation(
            coords in proptest::collection::vec((-1e3..1e3f64, -1e3..1e3f64), 0..200),
        ) {
            let pts: Vec<Point> = coords.iter().map(|&(x, y)| point(x, y)).collect();
            let order = hilbert_order(&pts);
            prop_assert_eq!(&order, &hilbert_order(&pts));
            let mut sorted = order.clone();
            sorted.sort_unstable();
            prop_assert_eq!(sorted, (0..pts.len()).collect::<Vec<_>>());
        }
    }
}
