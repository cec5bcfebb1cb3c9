//! Proofs that a robot cannot reach a place: walled-in landmarks, found before any tree grows.
//!
//! # The proof
//! The plane over the bounds is cut into closed square cells of side `h`, half-diagonal `rho`. The exact
//! clearance `delta` ([`Space::clearance`]: distance to the nearest obstacle or wall, minus the radius) is
//! 1-Lipschitz, so when `delta(c) + rho <= 0` at a cell's centre `c`, no point of the cell is free: the cell
//! is *blocked*. A continuous free path from `a` to `b` only crosses cells that hold a free point, and two
//! consecutive cells of it share an edge or a corner (8-neighbours). So a flood fill over the cells that are
//! not blocked, from `a`'s cell, that stops without meeting `b`'s cell proves that no path joins them.
//! Obstacles whose grown shapes overlap (gaps below `2 r`, walls included) appear as chains of blocked
//! cells; gaps a little below `2 r` may stay open on the grid, and then nothing is claimed: the proof is
//! sound, never complete.
//!
//! # Cost
//! The flood carries a lower bound of `delta` from cell to cell (`delta(c) - distance`), so exact clearance
//! queries happen only within a cell or two of the obstacles. Every flood stops after a number of cells and
//! at an optional deadline; a flood stopped that way proves nothing.

use std::collections::VecDeque;
use std::time::Instant;

use crate::{Point, Real, Space, Termination};

/// Most cells of the grid; coarser cells (a weaker but still sound proof) beyond.
const MAX_GRID_CELLS: usize = 16_000_000;

/// Cell side as a fraction of the robot radius (smaller proves narrower gaps sealed, at more cells).
const CELL_PER_RADIUS: Real = 1.0 / 3.0;

/// Floating-point margin of the blocked test, metres.
const MARGIN: Real = 1e-9;

/// What a flood found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Flood {
    /// It covered its whole region: the region is closed.
    Closed,
    /// It met the start's region, or stopped on its cell cap or the deadline: nothing proven.
    Open,
}

/// The grid and the flood labels.
struct Grid<'a> {
    space: &'a Space,
    min: Point,
    h: Real,
    rho: Real,
    nx: usize,
    ny: usize,
    /// 0: not visited; 1: blocked; otherwise the label of the flood that visited it.
    label: Vec<u32>,
}

impl<'a> Grid<'a> {
    fn new(space: &'a Space) -> Option<Self> {
        let b = space.bounds();
        let (w, hgt) = (b.max.x - b.min.x, b.max.y - b.min.y);
        let r = space.robot_radius();
        if !(w > 0.0 && hgt > 0.0 && r > 0.0 && w.is_finite() && hgt.is_finite()) {
            return None;
        }
        let h = (r * CELL_PER_RADIUS).max((w * hgt / MAX_GRID_CELLS as Real).sqrt());
        let nx = (w / h).ceil() as usize;
        let ny = (hgt / h).ceil() as usize;
        Some(Self {
            space,
            min: b.min,
            h,
            rho: h * std::f64::consts::FRAC_1_SQRT_2,
            nx,
            ny,
            label: vec![0; nx * ny],
        })
    }

    fn cell_of(&self, p: Point) -> Option<usize> {
        let i = ((p.x - self.min.x) / self.h).floor();
        let j = ((p.y - self.min.y) / self.h).floor();
        if !(i >= 0.0 && j >= 0.0) {
            return None;
        }
        let (i, j) = ((i as usize).min(self.nx - 1), (j as usize).min(self.ny - 1));
        Some(j * self.nx + i)
    }

    fn centre(&self, k: usize) -> Point {
        let (i, j) = (k % self.nx, k / self.nx);
        crate::point(
            self.min.x + (i as Real + 0.5) * self.h,
            self.min.y + (j as Real + 0.5) * self.h,
        )
    }

    /// Floods from `from` with label `me`; the cells of the labels in `open` count as open.
    fn flood(&mut self, from: usize, me: u32, open: &[u32], cap: usize, deadline: Option<Instant>) -> Flood {
        let mut queue = VecDeque::new();
        let lb = self.space.clearance(self.centre(from));
        if self.label[from] != 0 {
            return if open.contains(&self.label[from]) {
                Flood::Open
            } else {
                Flood::Closed
            };
        }
        self.label[from] = me;
        queue.push_back((from, lb));
        let mut seen = 1usize;
        let diag = self.h * std::f64::consts::SQRT_2;
        while let Some((k, lb)) = queue.pop_front() {
            if seen > cap || (seen % 4096 == 0 && Termination::is_past(deadline)) {
                return Flood::Open;
            }
            let (i, j) = ((k % self.nx) as isize, (k / self.nx) as isize);
            for (di, dj) in [(-1, 0), (1, 0), (0, -1), (0, 1), (-1, -1), (-1, 1), (1, -1), (1, 1)] {
                let (a, b) = (i + di, j + dj);
                if a < 0 || b < 0 || a >= self.nx as isize || b >= self.ny as isize {
                    continue;
                }
                let n = b as usize * self.nx + a as usize;
                match self.label[n] {
                    0 => {}
                    l if l == me || l == 1 => continue,
                    l if open.contains(&l) => return Flood::Open,
                    _ => continue,
                }
                let step = if di != 0 && dj != 0 { diag } else { self.h };
                let mut bound = lb - step;
                if bound + self.rho <= MARGIN {
                    bound = self.space.clearance(self.centre(n));
                    if bound + self.rho <= -MARGIN {
                        self.label[n] = 1;
                        continue;
                    }
                }
                self.label[n] = me;
                seen += 1;
                queue.push_back((n, bound));
            }
        }
        Flood::Closed
    }
}

/// Which of `targets` are proven unreachable from `start` for the robot of `space` (its exact obstacles,
/// walls and radius), by the proof of the module docs: `true` only where no collision-free path exists.
/// Each flood visits at most `cell_cap` cells; with a `deadline` the search stops there (unproven targets
/// stay `false`). Without a deadline the answer is deterministic.
pub fn sealed_targets(
    space: &Space,
    start: Point,
    targets: &[Point],
    cell_cap: usize,
    deadline: Option<Instant>,
) -> Vec<bool> {
    let mut out = vec![false; targets.len()];
    let Some(mut grid) = Grid::new(space) else {
        return out;
    };
    let Some(s) = grid.cell_of(start) else {
        return out;
    };
    const START: u32 = 2;
    let start_flood = grid.flood(s, START, &[], cell_cap, deadline);
    // Labels of floods that proved nothing: meeting them proves nothing either.
    let mut open = vec![START];
    for (t, &p) in targets.iter().enumerate() {
        if Termination::is_past(deadline) {
            break;
        }
        let Some(c) = grid.cell_of(p) else {
            continue;
        };
        if grid.label[c] == START {
            continue;
        }
        if start_flood == Flood::Closed {
            // The start's region is closed and does not hold this target.
            out[t] = true;
            continue;
        }
        let me = 3 + t as u32;
        match grid.label[c] {
            0 | 1 => match grid.flood(c, me, &open, cell_cap, deadline) {
                Flood::Closed => out[t] = true,
                Flood::Open => open.push(me),
            },
            l => out[t] = !open.contains(&l),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{point, Bounds, CostParams, Shape};

    fn room(gap: Real) -> Space {
        let mut space = Space::new(
            Bounds::new(point(0.0, 0.0), point(20.0, 20.0)),
            0.3,
            CostParams::default(),
        );
        // A 6 x 6 room around (10, 10) with a door of width `gap` in its south wall.
        let rect = |x0: Real, y0: Real, x1: Real, y1: Real| Shape::Rect {
            min: point(x0, y0),
            max: point(x1, y1),
        };
        space.add_obstacle(&rect(7.0, 13.0, 13.0, 13.2));
        space.add_obstacle(&rect(7.0, 7.0, 7.2, 13.2));
        space.add_obstacle(&rect(12.8, 7.0, 13.0, 13.2));
        let half = gap / 2.0;
        space.add_obstacle(&rect(7.0, 7.0, 10.0 - half, 7.2));
        space.add_obstacle(&rect(10.0 + half, 7.0, 13.0, 7.2));
        space
    }

    #[test]
    fn a_closed_room_seals_its_inside_only() {
        let space = room(0.0);
        let got = sealed_targets(
            &space,
            point(2.0, 2.0),
            &[point(10.0, 10.0), point(18.0, 18.0), point(8.0, 12.0)],
            1_000_000,
            None,
        );
        assert_eq!(got, vec![true, false, true]);
        // Seen from inside, the outside is sealed off.
        let got = sealed_targets(&space, point(10.0, 10.0), &[point(2.0, 2.0)], 1_000_000, None);
        assert_eq!(got, vec![true]);
    }

    #[test]
    fn a_door_wide_enough_proves_nothing() {
        // 0.7 m > 2 r = 0.6 m: the robot passes.
        let space = room(0.7);
        let got = sealed_targets(&space, point(2.0, 2.0), &[point(10.0, 10.0)], 1_000_000, None);
        assert_eq!(got, vec![false]);
    }

    #[test]
    fn a_door_much_too_narrow_seals() {
        let space = room(0.3);
        let got = sealed_targets(&space, point(2.0, 2.0), &[point(10.0, 10.0)], 1_000_000, None);
        assert_eq!(got, vec![true]);
    }

    #[test]
    fn a_capped_flood_proves_nothing() {
        let space = room(0.0);
        let got = sealed_targets(&space, point(2.0, 2.0), &[point(10.0, 10.0)], 10, None);
        assert_eq!(got, vec![false]);
    }
}
