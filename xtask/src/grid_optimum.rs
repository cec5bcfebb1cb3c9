//! A fine-grid optimum of the eq. (1) cost between landmarks: the reference of `cargo xtask paths-bench`.
//!
//! The free space is discretised as a 16-connected grid of square cells of side at most `max_cell` (nodes at
//! cell centres; the 16 moves are the 8 king moves and the 8 knight moves). Every edge is a segment scored
//! exactly as `CONTRACTS.md` section 1 scores a path segment, with [`tpp_geom::Space::segment_cost`] (exact
//! clearance), and kept only when exactly valid: [`tpp_geom::Space::segment_valid`], skipped where both end
//! clearances exceed half the edge length (clearance is 1-Lipschitz, so every point of the segment is then
//! free). Each landmark joins the grid through segments to the nodes within two cells of it. One Dijkstra
//! search per landmark gives its optimum to every other landmark: the cost of a valid polyline, so every
//! path a planner reports can be compared with it directly (a continuous path may beat it slightly, by the
//! grid's angular bias of up to 2.7% on 16-connected grids).
//!
//! Edge costs are computed once (8 stored per node, in parallel with rayon); memory is about 80 bytes per
//! node (a 100 m map at 0.1 m has 10^6 nodes).

use rayon::prelude::*;
use tpp_geom::{point, Point, Real, Space};

use crate::best_first::BestFirst;

/// The 8 forward moves; each undirected edge is stored once, at its lower node.
const MOVES: [(i64, i64); 8] = [(1, 0), (0, 1), (1, 1), (1, -1), (2, 1), (1, 2), (2, -1), (1, -2)];

/// The grid with exact edge costs.
pub struct CostGrid {
    origin: Point,
    cell: Real,
    nx: usize,
    ny: usize,
    clearance: Vec<Real>,
    /// `edges[8 * k + d]`: cost of the move `MOVES[d]` from node `k` (`+inf` when invalid or off the grid).
    edges: Vec<Real>,
}

/// An edge between two real points, exactly scored, `+inf` when invalid.
fn exact_edge(space: &Space, a: Point, da: Real, b: Point, db: Real) -> Real {
    if da <= 0.0 || db <= 0.0 {
        return Real::INFINITY;
    }
    let half = 0.5 * (b - a).norm();
    if (da > half && db > half) || space.segment_valid(a, b) {
        space.segment_cost(a, b)
    } else {
        Real::INFINITY
    }
}

impl CostGrid {
    /// Builds the grid of `space` with square cells of side at most `max_cell` metres.
    pub fn build(space: &Space, max_cell: Real) -> Self {
        let b = space.bounds();
        let extent = b.max_extent();
        let cell = extent / (extent / max_cell).ceil();
        let nx = (b.width() / cell).floor().max(1.0) as usize;
        let ny = (b.height() / cell).floor().max(1.0) as usize;
        let origin = point(
            b.min.x + 0.5 * (b.width() - (nx - 1) as Real * cell),
            b.min.y + 0.5 * (b.height() - (ny - 1) as Real * cell),
        );
        let node = |i: usize, j: usize| point(origin.x + i as Real * cell, origin.y + j as Real * cell);
        let clearance: Vec<Real> = (0..nx * ny)
            .into_par_iter()
            .map(|k| space.clearance(node(k % nx, k / nx)))
            .collect();
        let mut edges = vec![Real::INFINITY; 8 * nx * ny];
        edges.par_chunks_mut(8).enumerate().for_each(|(k, out)| {
            let (i, j) = ((k % nx) as i64, (k / nx) as i64);
            for (d, (dx, dy)) in MOVES.iter().enumerate() {
                let (ni, nj) = (i + dx, j + dy);
                if ni < 0 || nj < 0 || ni >= nx as i64 || nj >= ny as i64 {
                    continue;
                }
                let m = nj as usize * nx + ni as usize;
                out[d] = exact_edge(
                    space,
                    node(i as usize, j as usize),
                    clearance[k],
                    node(ni as usize, nj as usize),
                    clearance[m],
                );
            }
        });
        Self {
            origin,
            cell,
            nx,
            ny,
            clearance,
            edges,
        }
    }

    /// The cell side in metres.
    pub fn cell(&self) -> Real {
        self.cell
    }

    /// Number of nodes.
    pub fn node_count(&self) -> usize {
        self.nx * self.ny
    }

    fn node(&self, k: usize) -> Point {
        point(
            self.origin.x + (k % self.nx) as Real * self.cell,
            self.origin.y + (k / self.nx) as Real * self.cell,
        )
    }

    /// The nodes within two cells of `q` with the exact cost of reaching them from `q`.
    fn attachments(&self, space: &Space, q: Point) -> Vec<(usize, Real)> {
        let dq = space.clearance(q);
        let fi = ((q.x - self.origin.x) / self.cell).round() as i64;
        let fj = ((q.y - self.origin.y) / self.cell).round() as i64;
        let mut out = Vec::new();
        for j in fj - 2..=fj + 2 {
            for i in fi - 2..=fi + 2 {
                if i < 0 || j < 0 || i >= self.nx as i64 || j >= self.ny as i64 {
                    continue;
                }
                let k = j as usize * self.nx + i as usize;
                let c = exact_edge(space, q, dq, self.node(k), self.clearance[k]);
                if c.is_finite() {
                    out.push((k, c));
                }
            }
        }
        out
    }

    /// Dijkstra from `sources` (node, initial cost) over the grid: the cost of every node.
    fn dijkstra(&self, sources: &[(usize, Real)]) -> Vec<Real> {
        let n = self.node_count();
        assert!(
            u32::try_from(n).is_ok(),
            "a grid of {n} nodes is beyond the search's u32 ids"
        );
        let mut search = BestFirst::new(n);
        search.start();
        for &(k, c) in sources {
            search.offer(k as u32, c, c);
        }
        let nx = self.nx as i64;
        let offsets: Vec<i64> = MOVES.iter().map(|&(dx, dy)| dy * nx + dx).collect();
        while let Some((node, d)) = search.pop() {
            let k = node as usize;
            let (i, j) = ((k % self.nx) as i64, (k / self.nx) as i64);
            for (m, (dx, dy)) in MOVES.iter().enumerate() {
                // Forward move from k, stored at k.
                let (fi, fj) = (i + dx, j + dy);
                if fi >= 0 && fj >= 0 && fi < nx && fj < self.ny as i64 {
                    let t = (k as i64 + offsets[m]) as usize;
                    let nd = d + self.edges[8 * k + m];
                    search.offer(t as u32, nd, nd);
                }
                // Backward move into k, stored at the other end.
                let (bi, bj) = (i - dx, j - dy);
                if bi >= 0 && bj >= 0 && bi < nx && bj < self.ny as i64 {
                    let t = (k as i64 - offsets[m]) as usize;
                    let nd = d + self.edges[8 * t + m];
                    search.offer(t as u32, nd, nd);
                }
            }
        }
        (0..n).map(|k| search.g(k as u32)).collect()
    }
}

/// The grid optimum between every pair of `landmarks`: `costs[a][b]` (`None` where the grid finds no path,
/// `Some(0)` on the diagonal; symmetric). One search per landmark.
pub fn grid_optimum(grid: &CostGrid, space: &Space, landmarks: &[Point]) -> Vec<Vec<Option<Real>>> {
    let attach: Vec<Vec<(usize, Real)>> = landmarks.iter().map(|&q| grid.attachments(space, q)).collect();
    let mut costs = vec![vec![None; landmarks.len()]; landmarks.len()];
    for a in 0..landmarks.len() {
        costs[a][a] = Some(0.0);
        let dist = grid.dijkstra(&attach[a]);
        for b in 0..landmarks.len() {
            if a == b {
                continue;
            }
            let via_grid = attach[b]
                .iter()
                .map(|&(k, c)| dist[k] + c)
                .fold(Real::INFINITY, Real::min);
            costs[a][b] = via_grid.is_finite().then_some(via_grid);
        }
    }
    // The two searches of a pair sum the same edges in different orders: keep the smaller, symmetrically.
    #[allow(clippy::needless_range_loop)] // Both [a][b] and [b][a] are read and written.
    for a in 0..landmarks.len() {
        for b in a + 1..landmarks.len() {
            let best = match (costs[a][b], costs[b][a]) {
                (Some(x), Some(y)) => Some(x.min(y)),
                (x, y) => x.or(y),
            };
            costs[a][b] = best;
            costs[b][a] = best;
        }
    }
    costs
}

#[cfg(test)]
mod tests {
    use super::*;
    use tpp_geom::{Bounds, CostParams, Shape};

    #[test]
    fn open_space_optimum_is_close_to_the_straight_line() {
        let space = Space::new(
            Bounds::new(point(0.0, 0.0), point(10.0, 6.0)),
            0.3,
            CostParams::default(),
        );
        let grid = CostGrid::build(&space, 0.1);
        let a = point(2.0, 3.0);
        let b = point(8.0, 3.0);
        let costs = grid_optimum(&grid, &space, &[a, b]);
        let opt = costs[0][1].unwrap();
        let straight = space.segment_cost(a, b);
        // The grid runs along the centre line: within a sampling difference of the straight segment.
        assert!((opt - straight).abs() < 0.01 * straight, "{opt} vs {straight}");
        assert_eq!(costs[0][1], costs[1][0]);
    }

    #[test]
    fn a_wall_forces_a_detour_and_a_closed_wall_disconnects() {
        let mut space = Space::new(
            Bounds::new(point(0.0, 0.0), point(10.0, 6.0)),
            0.3,
            CostParams::default(),
        );
        space.add_obstacle(&Shape::Rect {
            min: point(4.8, 0.0),
            max: point(5.2, 4.5),
        });
        let grid = CostGrid::build(&space, 0.1);
        let (a, b) = (point(2.0, 1.0), point(8.0, 1.0));
        let opt = grid_optimum(&grid, &space, &[a, b])[0][1].unwrap();
        assert!(opt > 6.0 + 2.0 * 3.5, "{opt}");
        space.add_obstacle(&Shape::Rect {
            min: point(4.8, 4.0),
            max: point(5.2, 6.0),
        });
        let grid = CostGrid::build(&space, 0.1);
        assert_eq!(grid_optimum(&grid, &space, &[a, b])[0][1], None);
    }
}
