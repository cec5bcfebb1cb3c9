//! Basic Theta* (Nash, Daniel, Koenig and Felner, JAIR 2010) on the corner nodes of a [`BlockedGrid`]: A* whose
//! nodes may take their parent's parent when it has line of sight, so paths are any-angle. `g` is the Euclidean
//! length, as in UP2TA's greedy COST search (its traversal costs are off), so the result ignores the cost map.

use tpp_geom::{Point, Real};

use super::grid::BlockedGrid;
use crate::best_first::BestFirst;

/// A Theta* path between two corner nodes.
#[derive(Clone, Debug, PartialEq)]
pub struct GridPath {
    /// Corner points from start to goal.
    pub points: Vec<Point>,
    /// Euclidean length.
    pub length: Real,
    /// Nodes expanded by the search.
    pub expanded: usize,
}

/// Reusable scratch buffers for repeated searches on one grid.
pub struct ThetaStar<'g> {
    grid: &'g BlockedGrid,
    search: BestFirst,
    parent: Vec<u32>,
}

impl<'g> ThetaStar<'g> {
    /// Scratch space for searches on `grid`.
    pub fn new(grid: &'g BlockedGrid) -> Self {
        let (w, h) = grid.node_dims();
        let n = w * h;
        Self {
            grid,
            search: BestFirst::new(n),
            parent: vec![0; n],
        }
    }

    fn id(&self, i: usize, j: usize) -> u32 {
        (j * self.grid.node_dims().0 + i) as u32
    }

    fn coords(&self, id: u32) -> (usize, usize) {
        let w = self.grid.node_dims().0;
        (id as usize % w, id as usize / w)
    }

    fn dist(&self, a: u32, b: u32) -> Real {
        let (ai, aj) = self.coords(a);
        let (bi, bj) = self.coords(b);
        let dx = ai as Real - bi as Real;
        let dy = aj as Real - bj as Real;
        (dx * dx + dy * dy).sqrt() * self.grid.cell()
    }

    /// Searches from corner node `start` to `goal`; `None` when no path exists on the grid.
    pub fn search(&mut self, start: (usize, usize), goal: (usize, usize)) -> Option<GridPath> {
        let (s, t) = (self.id(start.0, start.1), self.id(goal.0, goal.1));
        let (w, h) = self.grid.node_dims();
        self.search.start();
        self.search.offer(s, 0.0, self.dist(s, t));
        self.parent[s as usize] = s;
        let mut expanded = 0;
        while let Some((node, g)) = self.search.pop() {
            expanded += 1;
            if node == t {
                return Some(self.extract(s, t, expanded));
            }
            let (i, j) = self.coords(node);
            for (di, dj) in [(-1, -1), (0, -1), (1, -1), (-1, 0), (1, 0), (-1, 1), (0, 1), (1, 1)] {
                let (ni, nj) = (i as isize + di, j as isize + dj);
                if ni < 0 || nj < 0 || ni as usize >= w || nj as usize >= h {
                    continue;
                }
                let (ni, nj) = (ni as usize, nj as usize);
                let next = self.id(ni, nj);
                if self.search.is_closed(next) || !self.grid.line_of_sight((i, j), (ni, nj)) {
                    continue;
                }
                // UpdateVertex: path 2 through the parent when it sees `next`, else path 1 through `node`.
                let p = self.parent[node as usize];
                let (base, g_new) = if self.grid.line_of_sight(self.coords(p), (ni, nj)) {
                    (p, self.search.g(p) + self.dist(p, next))
                } else {
                    (node, g + self.dist(node, next))
                };
                if self.search.offer(next, g_new, g_new + self.dist(next, t)) {
                    self.parent[next as usize] = base;
                }
            }
        }
        None
    }

    fn extract(&self, s: u32, t: u32, expanded: usize) -> GridPath {
        let mut ids = vec![t];
        let mut n = t;
        while n != s {
            n = self.parent[n as usize];
            ids.push(n);
        }
        ids.reverse();
        let points = ids
            .iter()
            .map(|&id| {
                let (i, j) = self.coords(id);
                self.grid.node_point(i, j)
            })
            .collect();
        GridPath {
            points,
            length: self.search.g(t),
            expanded,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tpp_geom::{point, Bounds, CostParams, Shape, Space};

    #[test]
    fn open_grid_gives_the_straight_line() {
        let space = Space::new(
            Bounds::new(point(0.0, 0.0), point(20.0, 20.0)),
            0.25,
            CostParams::default(),
        );
        let grid = BlockedGrid::new(&space, 1.0);
        let mut search = ThetaStar::new(&grid);
        let path = search.search((2, 3), (17, 11)).expect("open grid");
        assert_eq!(path.points.len(), 2, "any-angle: one segment");
        assert!((path.length - (15f64.powi(2) + 8f64.powi(2)).sqrt()).abs() < 1e-9);
    }

    #[test]
    fn goes_around_a_wall_and_fails_when_sealed() {
        let mut space = Space::new(
            Bounds::new(point(0.0, 0.0), point(20.0, 20.0)),
            0.25,
            CostParams::default(),
        );
        let wall = space.add_obstacle(&Shape::Rect {
            min: point(9.5, 0.0),
            max: point(10.5, 15.0),
        });
        let grid = BlockedGrid::new(&space, 1.0);
        let mut search = ThetaStar::new(&grid);
        let path = search.search((3, 3), (17, 3)).expect("around the wall's top");
        assert!(path.points.iter().any(|p| p.y >= 15.0));
        for w in path.points.windows(2) {
            assert!(
                space.segment_valid(w[0], w[1]) || w[0].y >= 15.0,
                "segments avoid the wall"
            );
        }
        space.remove_obstacle(wall);
        space.add_obstacle(&Shape::Rect {
            min: point(9.5, 0.0),
            max: point(10.5, 20.0),
        });
        let sealed = BlockedGrid::new(&space, 1.0);
        assert!(ThetaStar::new(&sealed).search((3, 3), (17, 3)).is_none());
    }
}
