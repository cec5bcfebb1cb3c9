//! Proof that a landmark is sealed off in the robot's map: no path for the robot disc from where it stands.
//!
//! A grid of square cells of side `h` over the bounds; a cell may hold a free robot centre only if the
//! clearance at its centre exceeds `-h / sqrt(2)` (clearance is 1-Lipschitz, and every point of the cell
//! lies within `h / sqrt(2)` of its centre). Any continuous free path passes through a chain of such cells,
//! 8-connected, so when a flood fill over them from the robot's cell never reaches the landmark's cell, no
//! path exists: the answer `true` is a proof; `false` only means "not proven".

use std::collections::VecDeque;

use tpp_geom::{point, Point, Real, Space};

/// At most this many cells per side of the grid.
const MAX_CELLS_PER_SIDE: Real = 1500.0;

/// True when `space` provably has no path for the robot disc from `from` to `to` (see the module docs).
pub fn sealed_off(space: &Space, from: Point, to: Point) -> bool {
    let b = space.bounds();
    let (w, hgt) = (b.max.x - b.min.x, b.max.y - b.min.y);
    let h = (space.robot_radius() / 2.0).max(w.max(hgt) / MAX_CELLS_PER_SIDE);
    let (nx, ny) = ((w / h).ceil().max(1.0) as usize, (hgt / h).ceil().max(1.0) as usize);
    let cell = |p: Point| {
        let i = (((p.x - b.min.x) / h).floor().max(0.0) as usize).min(nx - 1);
        let j = (((p.y - b.min.y) / h).floor().max(0.0) as usize).min(ny - 1);
        (i, j)
    };
    let slack = h * std::f64::consts::FRAC_1_SQRT_2;
    let open = |i: usize, j: usize| {
        let c = point(b.min.x + (i as Real + 0.5) * h, b.min.y + (j as Real + 0.5) * h);
        space.clearance(c) > -slack
    };
    let (start, goal) = (cell(from), cell(to));
    let mut seen = vec![false; nx * ny];
    let mut queue = VecDeque::from([start]);
    seen[start.1 * nx + start.0] = true;
    while let Some((i, j)) = queue.pop_front() {
        if (i, j) == goal {
            return false;
        }
        for (di, dj) in [
            (-1i64, -1i64),
            (-1, 0),
            (-1, 1),
            (0, -1),
            (0, 1),
            (1, -1),
            (1, 0),
            (1, 1),
        ] {
            let (a, c) = (i as i64 + di, j as i64 + dj);
            if a < 0 || c < 0 || a >= nx as i64 || c >= ny as i64 {
                continue;
            }
            let (a, c) = (a as usize, c as usize);
            if !seen[c * nx + a] && open(a, c) {
                seen[c * nx + a] = true;
                queue.push_back((a, c));
            }
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use tpp_geom::{Bounds, CostParams, Shape};

    #[test]
    fn a_walled_in_landmark_is_sealed_and_an_open_one_is_not() {
        let mut space = Space::new(
            Bounds::new(point(0.0, 0.0), point(20.0, 20.0)),
            0.5,
            CostParams::default(),
        );
        assert!(!sealed_off(&space, point(2.0, 2.0), point(15.0, 15.0)));
        for (min, max) in [
            ((12.0, 12.0), (18.0, 13.0)),
            ((12.0, 17.0), (18.0, 18.0)),
            ((12.0, 12.0), (13.0, 18.0)),
            ((17.0, 12.0), (18.0, 18.0)),
        ] {
            space.add_obstacle(&Shape::Rect {
                min: point(min.0, min.1),
                max: point(max.0, max.1),
            });
        }
        assert!(sealed_off(&space, point(2.0, 2.0), point(15.0, 15.0)));
        assert!(!sealed_off(&space, point(2.0, 2.0), point(5.0, 15.0)));
    }
}
