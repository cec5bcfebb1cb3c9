//! Basic Theta* (Nash, Daniel, Koenig and Felner, JAIR 2010) on the corner nodes of a [`BlockedGrid`]: A* whose
//! nodes may take their parent's parent when it has line of sight, so paths are any-angle. `g` is the Euclidean
//! length, as in UP2TA's greedy COST search (its traversal costs are off), so the result ignores the cost map.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use tpp_geom::{Point, Real};

use super::grid::BlockedGrid;

#[derive(Copy, Clone, PartialEq)]
struct Open {
    f: Real,
    g: Real,
    node: u32,
}

impl Eq for Open {}

impl Ord for Open {
    fn cmp(&self, other: &Self) -> Ordering {
        // Smallest f first; ties toward larger g (deeper nodes), then by id for determinism.
        other
            .f
            .total_cmp(&self.f)
            .then(self.g.total_cmp(&other.g))
            .then(other.node.cmp(&self.node))
    }
}

impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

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
    g: Vec<Real>,
    parent: Vec<u32>,
    closed: Vec<u32>,
    stamp: Vec<u32>,
    epoch: u32,
}

impl<'g> ThetaStar<'g> {
    /// Scratch space for searches on `grid`.
    pub fn new(grid: &'g BlockedGrid) -> Self {
        let (w, h) = grid.node_dims();
        let n = w * h;
        Self {
            grid,
            g: vec![0.0; n],
            parent: vec![0; n],
            closed: vec![0; n],
            stamp: vec![0; n],
            epoch: 0,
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

    fn g_of(&self, n: u32) -> Real {
        if self.stamp[n as usize] == self.epoch {
            self.g[n as usize]
        } else {
            Real::INFINITY
        }
    }

    /// Searches from corner node `start` to `goal`; `None` when no path exists on the grid.
    pub fn search(&mut self, start: (usize, usize), goal: (usize, usize)) -> Option<GridPath> {
        self.epoch += 1;
        let (s, t) = (self.id(start.0, start.1), self.id(goal.0, goal.1));
        let (w, h) = self.grid.node_dims();
        let epoch = self.epoch;
        self.stamp[s as usize] = epoch;
        self.g[s as usize] = 0.0;
        self.parent[s as usize] = s;
        let mut open = BinaryHeap::new();
        open.push(Open {
            f: self.dist(s, t),
            g: 0.0,
            node: s,
        });
        let mut expanded = 0;
        while let Some(Open { g, node, .. }) = open.pop() {
            if self.closed[node as usize] == epoch || g > self.g_of(node) {
                continue;
            }
            self.closed[node as usize] = epoch;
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
                if self.closed[next as usize] == epoch || !self.grid.line_of_sight((i, j), (ni, nj)) {
                    continue;
                }
                // UpdateVertex: path 2 through the parent when it sees `next`, else path 1 through `node`.
                let p = self.parent[node as usize];
                let (base, g_new) = if self.grid.line_of_sight(self.coords(p), (ni, nj)) {
                    (p, self.g[p as usize] + self.dist(p, next))
                } else {
                    (node, g + self.dist(node, next))
                };
                if g_new < self.g_of(next) {
                    self.stamp[next as usize] = epoch;
                    self.g[next as usize] = g_new;
                    self.parent[next as usize] = base;
                    open.push(Open {
                        f: g_new + self.dist(next, t),
                        g: g_new,
                        node: next,
                    });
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
            length: self.g[t as usize],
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
