//! [`FreeGrid`]: a conservative occupancy grid of the robot's free space, for reachability.
//!
//! A cell is free iff its centre is farther than `robot_radius + cell / 2` from every obstacle and wall.
//! Two 4-adjacent cell centres are `cell` apart, so every point of the segment between them lies within
//! `cell / 2` of one of them; distance is 1-Lipschitz, so the whole segment is farther than `robot_radius`
//! from everything: it is valid in the sense of `CONTRACTS.md` section 1. Hence a 4-connected chain of free
//! cells is a valid polyline of their centres, and "reachable on the grid" proves "reachable in the world".
//! (The converse does not hold: passages narrower than about `2 * robot_radius + cell` may be missed.)
//!
//! Obstacles are rasterised one at a time over their inflated bounding boxes, so building costs about the
//! inflated area of the obstacles in cells, not cells times obstacles.

use std::collections::VecDeque;

use crate::math::{point, Point, Real};
use crate::shape::{PlacedShape, Shape};
use crate::world::Bounds;

/// One cell of a [`FreeGrid`]: column `ix` (x) and row `iy` (y), from the lower-left corner.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Cell {
    /// Column, counted along x from the bounds' minimum.
    pub ix: u32,
    /// Row, counted along y from the bounds' minimum.
    pub iy: u32,
}

/// A conservative grid of free cells over the bounds; see the module docs.
#[derive(Clone, Debug)]
pub struct FreeGrid {
    origin: Point,
    cell: Real,
    nx: usize,
    ny: usize,
    free: Vec<bool>,
}

impl FreeGrid {
    /// Rasterises `shapes` (all of them solid) inside `bounds` for a disc robot of `robot_radius`, with square
    /// cells of side `cell` (> 0) laid from `bounds.min`. Cells whose centre lies outside the bounds are
    /// blocked.
    ///
    /// Cost: O(cells + sum over shapes of the cells under their inflated bounding boxes).
    ///
    /// # Panics
    /// When `cell` is not a positive finite number, or the grid would hold more than 2^32 cells (a world of
    /// [`SIZE_MAX`](super::defaults::SIZE_MAX) metres at 0.25 m holds 16 million).
    pub fn new<'a>(
        bounds: Bounds,
        shapes: impl IntoIterator<Item = &'a Shape>,
        robot_radius: Real,
        cell: Real,
    ) -> Self {
        assert!(
            cell.is_finite() && cell > 0.0,
            "FreeGrid cell size must be a positive number, not {cell}"
        );
        let columns = (bounds.width() / cell).ceil().max(1.0);
        let rows = (bounds.height() / cell).ceil().max(1.0);
        assert!(
            columns * rows <= u32::MAX as Real,
            "FreeGrid of {columns} x {rows} cells is too large"
        );
        let (nx, ny) = (columns as usize, rows as usize);
        let inflate = robot_radius + 0.5 * cell;
        let mut grid = Self {
            origin: bounds.min,
            cell,
            nx,
            ny,
            free: vec![false; nx * ny],
        };
        for iy in 0..ny {
            for ix in 0..nx {
                let c = grid.centre_at(ix, iy);
                grid.free[iy * nx + ix] = bounds.contains(c) && bounds.wall_distance(c) > inflate;
            }
        }
        for shape in shapes {
            grid.block(&PlacedShape::new(shape), inflate);
        }
        grid
    }

    /// Blocks every cell whose centre is within `inflate` of `shape`.
    fn block(&mut self, shape: &PlacedShape, inflate: Real) {
        let aabb = shape.aabb();
        let (Some((x0, x1)), Some((y0, y1))) = (
            self.span(aabb.mins.x - inflate, aabb.maxs.x + inflate, self.origin.x, self.nx),
            self.span(aabb.mins.y - inflate, aabb.maxs.y + inflate, self.origin.y, self.ny),
        ) else {
            return;
        };
        for iy in y0..=y1 {
            for ix in x0..=x1 {
                let k = iy * self.nx + ix;
                if self.free[k] && shape.distance_to_point(self.centre_at(ix, iy)) <= inflate {
                    self.free[k] = false;
                }
            }
        }
    }

    /// The range of cell indices along one axis whose centres may lie in `[lo, hi]`, clipped to `0..n`.
    fn span(&self, lo: Real, hi: Real, origin: Real, n: usize) -> Option<(usize, usize)> {
        // Centre k sits at origin + (k + 0.5) * cell; widen by one cell against rounding.
        let first = ((lo - origin) / self.cell - 0.5).floor() - 1.0;
        let last = ((hi - origin) / self.cell - 0.5).ceil() + 1.0;
        if !(first.is_finite() && last.is_finite()) || last < 0.0 || first > (n - 1) as Real {
            return None;
        }
        Some((first.max(0.0) as usize, (last as usize).min(n - 1)))
    }

    #[inline]
    fn centre_at(&self, ix: usize, iy: usize) -> Point {
        point(
            self.origin.x + (ix as Real + 0.5) * self.cell,
            self.origin.y + (iy as Real + 0.5) * self.cell,
        )
    }

    #[inline]
    fn index(&self, c: Cell) -> usize {
        c.iy as usize * self.nx + c.ix as usize
    }

    #[inline]
    fn cell_at(&self, k: usize) -> Cell {
        // Both fit in u32: grids are built from bounded worlds (see `generate::defaults::SIZE_MAX`) and
        // `index` only returns values below nx * ny.
        Cell {
            ix: (k % self.nx) as u32,
            iy: (k / self.nx) as u32,
        }
    }

    /// Side of a cell in metres.
    pub fn cell_size(&self) -> Real {
        self.cell
    }

    /// Number of columns and rows.
    pub fn dims(&self) -> (u32, u32) {
        (self.nx as u32, self.ny as u32)
    }

    /// Number of free cells.
    pub fn free_count(&self) -> usize {
        self.free.iter().filter(|f| **f).count()
    }

    /// The centre of `cell`.
    pub fn centre(&self, cell: Cell) -> Point {
        self.centre_at(cell.ix as usize, cell.iy as usize)
    }

    /// The cell containing `p`, or `None` outside the grid.
    pub fn cell_of(&self, p: Point) -> Option<Cell> {
        let fx = ((p.x - self.origin.x) / self.cell).floor();
        let fy = ((p.y - self.origin.y) / self.cell).floor();
        let inside = fx >= 0.0 && fy >= 0.0 && fx < self.nx as Real && fy < self.ny as Real;
        inside.then_some(Cell {
            ix: fx as u32,
            iy: fy as u32,
        })
    }

    /// True when `cell` lies in the grid and is free.
    pub fn is_free(&self, cell: Cell) -> bool {
        (cell.ix as usize) < self.nx && (cell.iy as usize) < self.ny && self.free[self.index(cell)]
    }

    /// The free 4-neighbours of cell index `k`.
    fn neighbours(&self, k: usize) -> impl Iterator<Item = usize> + '_ {
        let (ix, iy) = (k % self.nx, k / self.nx);
        let left = (ix > 0).then(|| k - 1);
        let right = (ix + 1 < self.nx).then(|| k + 1);
        let down = (iy > 0).then(|| k - self.nx);
        let up = (iy + 1 < self.ny).then(|| k + self.nx);
        [left, right, down, up]
            .into_iter()
            .flatten()
            .filter(move |&n| self.free[n])
    }

    /// Breadth-first search from cell index `start` (free); calls `visit` on every reached index with its
    /// step count and marks it in `seen`.
    fn bfs(&self, start: usize, seen: &mut [bool], mut visit: impl FnMut(usize, u32)) {
        let mut queue = VecDeque::new();
        seen[start] = true;
        queue.push_back((start, 0u32));
        while let Some((k, d)) = queue.pop_front() {
            visit(k, d);
            for n in self.neighbours(k) {
                if !seen[n] {
                    seen[n] = true;
                    queue.push_back((n, d + 1));
                }
            }
        }
    }

    /// The number of 4-connected steps from `from` to every cell (`u32::MAX` where unreachable), in row-major
    /// order (`iy * columns + ix`). All `u32::MAX` when `from` is not free.
    pub fn steps_from(&self, from: Cell) -> Vec<u32> {
        let mut steps = vec![u32::MAX; self.free.len()];
        if self.is_free(from) {
            let mut seen = vec![false; self.free.len()];
            self.bfs(self.index(from), &mut seen, |k, d| steps[k] = d);
        }
        steps
    }

    /// True when a 4-connected chain of free cells joins `a` and `b`.
    pub fn connected(&self, a: Cell, b: Cell) -> bool {
        self.is_free(b) && self.steps_from(a)[self.index(b)] != u32::MAX
    }

    /// The cells of the largest 4-connected component of free cells, in breadth-first order from its first
    /// cell in row-major order (ties between equal sizes go to the component found first). Empty when no
    /// cell is free.
    pub fn largest_component(&self) -> Vec<Cell> {
        let mut seen = vec![false; self.free.len()];
        let mut best: Option<(usize, usize)> = None;
        for k in 0..self.free.len() {
            if self.free[k] && !seen[k] {
                let mut size = 0usize;
                self.bfs(k, &mut seen, |_, _| size += 1);
                if best.is_none_or(|(_, s)| size > s) {
                    best = Some((k, size));
                }
            }
        }
        let Some((start, size)) = best else {
            return Vec::new();
        };
        let mut cells = Vec::with_capacity(size);
        let mut seen = vec![false; self.free.len()];
        self.bfs(start, &mut seen, |k, _| cells.push(self.cell_at(k)));
        cells
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bounds(w: Real, h: Real) -> Bounds {
        Bounds::new(point(0.0, 0.0), point(w, h))
    }

    #[test]
    fn walls_block_the_border() {
        let g = FreeGrid::new(bounds(10.0, 5.0), [], 0.5, 0.25);
        assert_eq!(g.dims(), (40, 20));
        // Centre 0.125 from the wall: blocked; inflate is 0.625, so centres at 0.875 and beyond are free.
        assert!(!g.is_free(Cell { ix: 0, iy: 10 }));
        assert!(!g.is_free(Cell { ix: 2, iy: 10 })); // centre x = 0.625: not farther than 0.625
        assert!(g.is_free(Cell { ix: 3, iy: 10 }));
        assert_eq!(g.cell_of(point(2.6, 1.1)), Some(Cell { ix: 10, iy: 4 }));
        assert_eq!(g.cell_of(point(-0.1, 1.0)), None);
        assert_eq!(g.cell_of(point(10.0, 1.0)), None);
    }

    #[test]
    fn a_full_wall_splits_and_a_door_joins() {
        let wall = Shape::Rect {
            min: point(4.9, 0.0),
            max: point(5.1, 5.0),
        };
        let g = FreeGrid::new(bounds(10.0, 5.0), [&wall], 0.5, 0.25);
        let a = g.cell_of(point(2.0, 2.5)).unwrap();
        let b = g.cell_of(point(8.0, 2.5)).unwrap();
        assert!(!g.connected(a, b));
        let lo = Shape::Rect {
            min: point(4.9, 0.0),
            max: point(5.1, 1.5),
        };
        let hi = Shape::Rect {
            min: point(4.9, 3.5),
            max: point(5.1, 5.0),
        };
        let g = FreeGrid::new(bounds(10.0, 5.0), [&lo, &hi], 0.5, 0.25);
        assert!(g.connected(a, b));
        let steps = g.steps_from(a);
        let d = steps[(b.iy * g.dims().0 + b.ix) as usize];
        assert_eq!(d, 24, "straight through the door: 24 steps of 0.25 m");
    }

    #[test]
    fn largest_component_is_found() {
        // A wall at x = 3 leaves a 3 m strip on the left and a 6.8 m region on the right.
        let wall = Shape::Rect {
            min: point(3.0, 0.0),
            max: point(3.2, 5.0),
        };
        let g = FreeGrid::new(bounds(10.0, 5.0), [&wall], 0.5, 0.25);
        let big = g.largest_component();
        assert!(!big.is_empty());
        assert!(big.iter().all(|c| g.centre(*c).x > 3.2));
        assert!(big.len() < g.free_count());
        let empty = FreeGrid::new(bounds(1.0, 1.0), [], 0.5, 0.25);
        assert_eq!(empty.free_count(), 0);
        assert!(empty.largest_component().is_empty());
    }

    #[test]
    fn circle_rasterises_conservatively() {
        let disc = Shape::Circle {
            center: point(5.0, 5.0),
            radius: 1.0,
        };
        let g = FreeGrid::new(bounds(10.0, 10.0), [&disc], 0.5, 0.25);
        let placed = PlacedShape::new(&disc);
        let (nx, ny) = g.dims();
        for iy in 0..ny {
            for ix in 0..nx {
                let c = Cell { ix, iy };
                let p = g.centre(c);
                let clear = placed.distance_to_point(p) > 0.625 && bounds(10.0, 10.0).wall_distance(p) > 0.625;
                assert_eq!(g.is_free(c), clear, "cell {c:?}");
            }
        }
    }
}
