//! [`BoxGrid`]: the boxes of a batch of obstacle changes bucketed by square cells, so that "which changes
//! can a segment meet" is a lookup of the few cells under the segment's bounding box instead of a scan of
//! the whole batch (issue 24: a scan over a batch of 725 rectangles per edge made the repair's time grow
//! with the batch times the edges it reads).
//!
//! The cell side is the median of the boxes' larger sides (at least 1/256 of the extent, so the grid holds
//! at most 65,536 cells): a typical box lies in at most four cells. Built with `merge_repeats`, boxes that
//! appear more than once (a scan's cells share their batch's influence region, `rrtx::batch`) are bucketed
//! once, under the first id, for questions about the boxes alone.
//! A query visits every id whose box may meet the query box (a superset: the caller tests exactly), an id
//! at most once per cell it shares with the query; answers that only ask "does any" do not depend on the
//! order or on repeats, so results stay deterministic.

use tpp_geom::{point, Point, Real};

use crate::graph::Aabb;

/// Most cells along one side.
const MAX_SIDE: usize = 256;

/// Boxes bucketed by cell; see the module docs.
#[derive(Clone, Debug)]
pub(crate) struct BoxGrid {
    origin: Point,
    cell: Real,
    nx: usize,
    ny: usize,
    /// Compressed rows: cell `c`'s ids are `ids[starts[c]..starts[c + 1]]`.
    starts: Vec<u32>,
    ids: Vec<u32>,
    /// Every distinct box, with the first id that had it.
    distinct: Vec<(u32, Aabb)>,
}

impl BoxGrid {
    /// Buckets `boxes` (id = position), each with `lo <= hi`; with `merge_repeats`, each distinct box once.
    pub(crate) fn new(boxes: &[Aabb], merge_repeats: bool) -> Self {
        let distinct = if merge_repeats {
            distinct(boxes)
        } else {
            (0..boxes.len() as u32).zip(boxes.iter().copied()).collect()
        };
        let (mut lo, mut hi) = (
            point(Real::INFINITY, Real::INFINITY),
            point(-Real::INFINITY, -Real::INFINITY),
        );
        for (_, (a, b)) in &distinct {
            lo = point(lo.x.min(a.x), lo.y.min(a.y));
            hi = point(hi.x.max(b.x), hi.y.max(b.y));
        }
        let mut sides: Vec<Real> = distinct.iter().map(|(_, (a, b))| (b.x - a.x).max(b.y - a.y)).collect();
        sides.sort_by(|a, b| a.total_cmp(b));
        let extent = (hi.x - lo.x).max(hi.y - lo.y).max(1e-9);
        let median = sides.get(sides.len() / 2).copied().unwrap_or(1.0);
        let cell = median.max(extent / MAX_SIDE as Real).max(1e-9);
        let side = |l: Real| (((l / cell).floor() as usize) + 1).min(MAX_SIDE + 1);
        let (nx, ny) = if distinct.is_empty() {
            (1, 1)
        } else {
            (side(hi.x - lo.x), side(hi.y - lo.y))
        };
        let mut grid = Self {
            origin: if distinct.is_empty() { point(0.0, 0.0) } else { lo },
            cell,
            nx,
            ny,
            starts: vec![0; nx * ny + 1],
            ids: Vec::new(),
            distinct,
        };
        grid.fill();
        grid
    }

    /// Counts, then places, every distinct box in the cells it covers.
    fn fill(&mut self) {
        let mut counts = vec![0u32; self.nx * self.ny];
        for &(_, b) in &self.distinct {
            let (x0, x1, y0, y1) = self.span(b);
            for y in y0..=y1 {
                for x in x0..=x1 {
                    counts[y * self.nx + x] += 1;
                }
            }
        }
        let mut total = 0u32;
        for (c, n) in counts.iter().enumerate() {
            self.starts[c] = total;
            total += n;
        }
        self.starts[counts.len()] = total;
        self.ids = vec![0; total as usize];
        let mut next: Vec<u32> = self.starts[..counts.len()].to_vec();
        for &(id, b) in &self.distinct {
            let (x0, x1, y0, y1) = self.span(b);
            for y in y0..=y1 {
                for x in x0..=x1 {
                    let c = y * self.nx + x;
                    self.ids[next[c] as usize] = id;
                    next[c] += 1;
                }
            }
        }
    }

    /// The cell columns and rows `(x0, x1, y0, y1)` a box covers, clamped to the grid.
    fn span(&self, (lo, hi): Aabb) -> (usize, usize, usize, usize) {
        let ix = |x: Real| (((x - self.origin.x) / self.cell).floor().max(0.0) as usize).min(self.nx - 1);
        let iy = |y: Real| (((y - self.origin.y) / self.cell).floor().max(0.0) as usize).min(self.ny - 1);
        (ix(lo.x), ix(hi.x), iy(lo.y), iy(hi.y))
    }

    /// True when some id whose box may meet `query` satisfies `test` (called on candidates only; the caller
    /// tests the box itself).
    pub(crate) fn any(&self, (lo, hi): Aabb, mut test: impl FnMut(u32) -> bool) -> bool {
        if self.distinct.is_empty() {
            return false;
        }
        let end = point(
            self.origin.x + self.cell * self.nx as Real,
            self.origin.y + self.cell * self.ny as Real,
        );
        if lo.x > end.x || lo.y > end.y || hi.x < self.origin.x || hi.y < self.origin.y {
            return false;
        }
        let (x0, x1, y0, y1) = self.span((lo, hi));
        for y in y0..=y1 {
            for x in x0..=x1 {
                let c = y * self.nx + x;
                let (s, e) = (self.starts[c] as usize, self.starts[c + 1] as usize);
                if self.ids[s..e].iter().any(|&id| test(id)) {
                    return true;
                }
            }
        }
        false
    }

    /// Bytes held.
    pub(crate) fn memory_bytes(&self) -> usize {
        self.starts.capacity() * 4
            + self.ids.capacity() * 4
            + self.distinct.capacity() * std::mem::size_of::<(u32, Aabb)>()
    }

    /// The boxes bucketed (with `merge_repeats`, each distinct box with the first id that had it), in id
    /// order.
    pub(crate) fn distinct_boxes(&self) -> &[(u32, Aabb)] {
        &self.distinct
    }
}

/// The distinct boxes of `boxes` with the first id of each, in order of first appearance.
fn distinct(boxes: &[Aabb]) -> Vec<(u32, Aabb)> {
    let key = |(a, b): &Aabb| [a.x.to_bits(), a.y.to_bits(), b.x.to_bits(), b.y.to_bits()];
    let mut order: Vec<u32> = (0..boxes.len() as u32).collect();
    order.sort_by_key(|&i| (key(&boxes[i as usize]), i));
    let mut keep = vec![false; boxes.len()];
    for (k, &i) in order.iter().enumerate() {
        keep[i as usize] = k == 0 || key(&boxes[order[k - 1] as usize]) != key(&boxes[i as usize]);
    }
    (0..boxes.len())
        .filter(|&i| keep[i])
        .map(|i| (i as u32, boxes[i]))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph::segment_meets_box;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn boxed(x: Real, y: Real, w: Real, h: Real) -> Aabb {
        (point(x, y), point(x + w, y + h))
    }

    #[test]
    fn lookups_find_exactly_what_a_scan_finds() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut boxes: Vec<Aabb> = (0..300)
            .map(|_| {
                let (w, h) = (rng.random_range(0.1..2.0), rng.random_range(0.1..2.0));
                boxed(rng.random_range(0.0..50.0), rng.random_range(0.0..50.0), w, h)
            })
            .collect();
        // A large shared region, as a scan's batch carries, and repeats of it.
        boxes.extend([boxed(10.0, 10.0, 30.0, 25.0); 20]);
        let grid = BoxGrid::new(&boxes, true);
        assert_eq!(grid.distinct_boxes().len(), 301);
        let all = BoxGrid::new(&boxes, false);
        assert_eq!(all.distinct_boxes().len(), 320);
        for _ in 0..2000 {
            let a = point(rng.random_range(-5.0..55.0), rng.random_range(-5.0..55.0));
            let b = a + tpp_geom::Vector::new(rng.random_range(-4.0..4.0), rng.random_range(-4.0..4.0));
            let scan = boxes.iter().any(|&bx| segment_meets_box(a, b, bx));
            let lookup = grid.any(
                (point(a.x.min(b.x), a.y.min(b.y)), point(a.x.max(b.x), a.y.max(b.y))),
                |id| segment_meets_box(a, b, boxes[id as usize]),
            );
            assert_eq!(scan, lookup, "segment {a:?}-{b:?}");
            let every = all.any(
                (point(a.x.min(b.x), a.y.min(b.y)), point(a.x.max(b.x), a.y.max(b.y))),
                |id| segment_meets_box(a, b, boxes[id as usize]),
            );
            assert_eq!(scan, every, "segment {a:?}-{b:?}");
        }
    }

    #[test]
    fn an_empty_grid_finds_nothing_and_repeats_keep_the_first_id() {
        let empty = BoxGrid::new(&[], true);
        assert!(!empty.any(boxed(0.0, 0.0, 1.0, 1.0), |_| true));
        let b = boxed(1.0, 1.0, 1.0, 1.0);
        let grid = BoxGrid::new(&[boxed(5.0, 5.0, 1.0, 1.0), b, b], true);
        assert_eq!(grid.distinct_boxes(), &[(0, boxed(5.0, 5.0, 1.0, 1.0)), (1, b)]);
        let mut seen = Vec::new();
        assert!(!grid.any(b, |id| {
            seen.push(id);
            false
        }));
        assert!(seen.contains(&1) && !seen.contains(&2));
    }
}
