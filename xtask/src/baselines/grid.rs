//! The blocked-cell grid of the UP2TA baseline: square cells over the bounds, a cell blocked when its closed
//! square meets an obstacle inflated by the robot radius (or comes within the radius of a wall).
//!
//! Search nodes are the cell corners, as in UP2TA (`src/PathPlanning`, 8-connected corner nodes).

use tpp_geom::{point, Point, Real, Space};

/// Square cells over a space's bounds with a blocked flag each.
#[derive(Clone, Debug)]
pub struct BlockedGrid {
    origin: Point,
    cell: Real,
    nx: usize,
    ny: usize,
    blocked: Vec<bool>,
}

impl BlockedGrid {
    /// Rasterises `space` at `cell` metres. A cell is blocked when any point of its closed square has clearance
    /// <= 0: tested exactly on the square's four edges, plus obstacles lying wholly inside the square.
    pub fn new(space: &Space, cell: Real) -> Self {
        let b = space.bounds();
        let nx = (b.width() / cell).ceil() as usize;
        let ny = (b.height() / cell).ceil() as usize;
        let mut blocked = Vec::with_capacity(nx * ny);
        for j in 0..ny {
            for i in 0..nx {
                let lo = point(b.min.x + i as Real * cell, b.min.y + j as Real * cell);
                let hi = point((lo.x + cell).min(b.max.x), (lo.y + cell).min(b.max.y));
                blocked.push(square_blocked(space, lo, hi));
            }
        }
        Self {
            origin: b.min,
            cell,
            nx,
            ny,
            blocked,
        }
    }

    /// Cell size in metres.
    pub fn cell(&self) -> Real {
        self.cell
    }

    /// Number of corner nodes along x and y.
    pub fn node_dims(&self) -> (usize, usize) {
        (self.nx + 1, self.ny + 1)
    }

    /// Is cell (i, j) blocked? Cells outside the grid are blocked.
    #[inline]
    pub fn is_blocked(&self, i: isize, j: isize) -> bool {
        if i < 0 || j < 0 || i as usize >= self.nx || j as usize >= self.ny {
            return true;
        }
        self.blocked[j as usize * self.nx + i as usize]
    }

    /// Position of corner node (i, j).
    #[inline]
    pub fn node_point(&self, i: usize, j: usize) -> Point {
        point(
            self.origin.x + i as Real * self.cell,
            self.origin.y + j as Real * self.cell,
        )
    }

    /// The corner node nearest to `p` (clamped into the grid).
    pub fn nearest_node(&self, p: Point) -> (usize, usize) {
        let i = ((p.x - self.origin.x) / self.cell).round().clamp(0.0, self.nx as Real) as usize;
        let j = ((p.y - self.origin.y) / self.cell).round().clamp(0.0, self.ny as Real) as usize;
        (i, j)
    }

    /// A corner node is usable when at least one of its four cells is free.
    pub fn node_usable(&self, i: usize, j: usize) -> bool {
        let (i, j) = (i as isize, j as isize);
        !(self.is_blocked(i - 1, j - 1)
            && self.is_blocked(i, j - 1)
            && self.is_blocked(i - 1, j)
            && self.is_blocked(i, j))
    }

    /// Line of sight between corner nodes (after Nash et al.'s Theta* routine, as UP2TA's `LineOfSightB` ports it):
    /// a walk over the cells the segment's interior crosses. Passing exactly through a corner between two
    /// diagonally touching blocked cells is allowed, and a segment along a grid line is blocked only when both
    /// flanking cells are. Callers re-check the final path as a continuous polyline.
    pub fn line_of_sight(&self, from: (usize, usize), to: (usize, usize)) -> bool {
        let (mut x0, mut y0) = (from.0 as isize, from.1 as isize);
        let (x1, y1) = (to.0 as isize, to.1 as isize);
        let mut dy = y1 - y0;
        let mut dx = x1 - x0;
        let mut f: isize = 0;
        let sy = if dy < 0 {
            dy = -dy;
            -1
        } else {
            1
        };
        let sx = if dx < 0 {
            dx = -dx;
            -1
        } else {
            1
        };
        // Offsets from a corner to the cell ahead in the direction of travel.
        let ox = (sx - 1) / 2;
        let oy = (sy - 1) / 2;
        if dx >= dy {
            while x0 != x1 {
                f += dy;
                if f >= dx {
                    if self.is_blocked(x0 + ox, y0 + oy) {
                        return false;
                    }
                    y0 += sy;
                    f -= dx;
                }
                if f != 0 && self.is_blocked(x0 + ox, y0 + oy) {
                    return false;
                }
                if dy == 0 && self.is_blocked(x0 + ox, y0) && self.is_blocked(x0 + ox, y0 - 1) {
                    return false;
                }
                x0 += sx;
            }
        } else {
            while y0 != y1 {
                f += dx;
                if f >= dy {
                    if self.is_blocked(x0 + ox, y0 + oy) {
                        return false;
                    }
                    x0 += sx;
                    f -= dy;
                }
                if f != 0 && self.is_blocked(x0 + ox, y0 + oy) {
                    return false;
                }
                if dx == 0 && self.is_blocked(x0, y0 + oy) && self.is_blocked(x0 - 1, y0 + oy) {
                    return false;
                }
                y0 += sy;
            }
        }
        true
    }
}

fn square_blocked(space: &Space, lo: Point, hi: Point) -> bool {
    let corners = [lo, point(hi.x, lo.y), hi, point(lo.x, hi.y)];
    for k in 0..4 {
        if space.segment_min_clearance(corners[k], corners[(k + 1) % 4]) <= 0.0 {
            return true;
        }
    }
    // An obstacle wholly inside the square touches none of its edges.
    let centre = point(0.5 * (lo.x + hi.x), 0.5 * (lo.y + hi.y));
    let half_diagonal = 0.5 * (hi - lo).norm();
    space
        .obstacles_near_segment(centre, centre, half_diagonal)
        .into_iter()
        .any(|id| {
            space.obstacle(id).is_some_and(|s| {
                let (a, b) = s.shape().bounding_box();
                a.x >= lo.x && a.y >= lo.y && b.x <= hi.x && b.y <= hi.y
            })
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use tpp_geom::{Bounds, CostParams, Shape};

    fn space_with_wall() -> Space {
        let mut s = Space::new(
            Bounds::new(point(0.0, 0.0), point(10.0, 10.0)),
            0.25,
            CostParams::default(),
        );
        s.add_obstacle(&Shape::Rect {
            min: point(4.2, 0.0),
            max: point(4.8, 7.0),
        });
        s
    }

    #[test]
    fn cells_near_obstacles_and_walls_are_blocked() {
        let g = BlockedGrid::new(&space_with_wall(), 1.0);
        assert!(g.is_blocked(4, 3), "the wall's own cell");
        assert!(
            g.is_blocked(3, 3),
            "the inflation reaches into x = 3..4 (wall at 4.2, radius 0.25)"
        );
        assert!(!g.is_blocked(2, 3));
        assert!(g.is_blocked(0, 5), "touches the left wall within the radius");
        assert!(!g.is_blocked(4, 8), "above the wall");
    }

    #[test]
    fn line_of_sight_respects_blocked_cells() {
        let g = BlockedGrid::new(&space_with_wall(), 1.0);
        assert!(!g.line_of_sight((2, 2), (7, 2)), "through the wall");
        assert!(g.line_of_sight((2, 9), (8, 9)), "above the wall");
        assert!(g.line_of_sight((2, 2), (2, 8)));
        assert!(g.line_of_sight((8, 2), (2, 2)) == g.line_of_sight((2, 2), (8, 2)));
    }
}
