//! Guides for trees cut off from the rest: a coarse grid search from an isolated tree's root, through the
//! free nodes of a lattice over the map, to the nearest node that another component's tree has reached.
//! The tree then draws a share of its samples ([`crate::Config::guide_bias`]) along that route. On maps of
//! rooms a tree behind a single narrow door gets almost nothing from uniform samples (their steps hit its
//! walls) and little from bridge tests spread over the whole map; a route through the door puts samples
//! in it and just beyond it.
//!
//! The grid is a guess used only to place samples: a free node is one whose clearance, in the space the
//! trees grow in, is positive, and two 4-neighbours are joined without testing the segment between them.
//! Every vertex and link the guided tree gets is tested exactly as any other, so a wrong guide costs
//! samples, never validity. Guides are recomputed every [`GUIDE_PERIOD`] iterations for the trees outside
//! the largest component (once it holds half the trees, the rule of the extra turns), from the forest as it
//! stands, so the same seed gives the same guides.

use std::collections::VecDeque;

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use tpp_geom::{point, CostSpace, Point, Real};

use super::MultiTree;
use crate::tree::VertexId;

/// Iterations between two recomputations of the guides.
pub const GUIDE_PERIOD: u64 = 2048;

/// Nodes per side of the guide lattice over the longer side of the map.
const GUIDE_NODES_PER_SIDE: Real = 512.0;

/// Nodes one guide search may visit before it gives up (that tree then has no guide until the next
/// recomputation).
const GUIDE_NODE_CAP: usize = 60_000;

/// The lattice of the guide searches and its scratch buffers.
#[derive(Clone, Debug, Default)]
pub(super) struct GuideGrid {
    origin: Point,
    spacing: Real,
    nx: usize,
    ny: usize,
    /// Component (its union-find root) of a tree vertex in each node, `u32::MAX` when none.
    owner: Vec<u32>,
    /// Search number that last visited each node, and the node it was reached from.
    seen: Vec<u32>,
    from: Vec<u32>,
    search: u32,
}

impl GuideGrid {
    fn new(space: &impl CostSpace) -> Self {
        let b = space.bounds();
        let spacing = b.max_extent() / GUIDE_NODES_PER_SIDE;
        let nx = (((b.max.x - b.min.x) / spacing).ceil() as usize).max(1);
        let ny = (((b.max.y - b.min.y) / spacing).ceil() as usize).max(1);
        let n = nx * ny;
        Self {
            origin: point(b.min.x + 0.5 * spacing, b.min.y + 0.5 * spacing),
            spacing,
            nx,
            ny,
            owner: vec![u32::MAX; n],
            seen: vec![0; n],
            from: vec![u32::MAX; n],
            search: 0,
        }
    }

    fn node(&self, q: Point) -> usize {
        let i = ((q.x - self.origin.x) / self.spacing)
            .round()
            .clamp(0.0, (self.nx - 1) as Real) as usize;
        let j = ((q.y - self.origin.y) / self.spacing)
            .round()
            .clamp(0.0, (self.ny - 1) as Real) as usize;
        j * self.nx + i
    }

    fn at(&self, k: usize) -> Point {
        let (i, j) = (k % self.nx, k / self.nx);
        point(
            self.origin.x + i as Real * self.spacing,
            self.origin.y + j as Real * self.spacing,
        )
    }

    /// Breadth-first search over free nodes from `start` to the first node owned by a component other
    /// than `mine`; the route's points, root side first, or nothing within [`GUIDE_NODE_CAP`] nodes.
    fn route(&mut self, start: usize, mine: u32, space: &impl CostSpace) -> Vec<Point> {
        self.search = self.search.wrapping_add(1).max(1);
        let stamp = self.search;
        let mut queue = VecDeque::from([start]);
        self.seen[start] = stamp;
        self.from[start] = u32::MAX;
        let mut visited = 0;
        while let Some(k) = queue.pop_front() {
            let owner = self.owner[k];
            if owner != u32::MAX && owner != mine {
                return self.walk_back(k);
            }
            visited += 1;
            if visited > GUIDE_NODE_CAP {
                break;
            }
            let (i, j) = (k % self.nx, k / self.nx);
            let near = [
                (i > 0).then(|| k - 1),
                (i + 1 < self.nx).then(|| k + 1),
                (j > 0).then(|| k - self.nx),
                (j + 1 < self.ny).then(|| k + self.nx),
            ];
            for n in near.into_iter().flatten() {
                if self.seen[n] != stamp && space.clearance(self.at(n)) > 0.0 {
                    self.seen[n] = stamp;
                    self.from[n] = k as u32;
                    queue.push_back(n);
                }
            }
        }
        Vec::new()
    }

    fn walk_back(&self, end: usize) -> Vec<Point> {
        let mut points = vec![self.at(end)];
        let mut k = end;
        while self.from[k] != u32::MAX {
            k = self.from[k] as usize;
            points.push(self.at(k));
        }
        points.reverse();
        points
    }
}

impl MultiTree {
    /// The guide of landmark `i`'s tree (see the module docs): the points of its grid route, root side
    /// first; empty when it has none. Panics when `i` is out of range.
    pub fn guide(&self, i: crate::LandmarkId) -> &[Point] {
        &self.guides[i.index()]
    }

    /// Recomputes the guides (see the module docs): trees outside the largest component get a route when
    /// it holds half the trees, every other tree none.
    pub(super) fn refresh_guides(&mut self, space: &impl CostSpace) {
        let m = self.trees.len();
        self.guides.iter_mut().for_each(Vec::clear);
        if self.config.guide_bias <= 0.0 || self.components.connected() || m < 2 {
            return;
        }
        let roots: Vec<usize> = (0..m).map(|i| self.components.find(i)).collect();
        let Some(big) = self.largest_component(&roots) else {
            return;
        };
        let mut grid = self.guide_grid.take().unwrap_or_else(|| GuideGrid::new(space));
        grid.owner.fill(u32::MAX);
        for (t, g) in self.trees.iter().enumerate() {
            for v in g.tree.ids() {
                if g.tree.is_valid(v) && g.tree.is_attached(v) {
                    let k = grid.node(g.tree.point(v));
                    grid.owner[k] = roots[t] as u32;
                }
            }
        }
        for i in (0..m).filter(|&i| roots[i] != big) {
            let start = grid.node(self.trees[i].tree.point(VertexId::ROOT));
            self.guides[i] = grid.route(start, roots[i] as u32, space);
        }
        self.guide_grid = Some(grid);
    }

    /// The union-find root of the largest component when it holds at least half of the trees (ties to the
    /// lowest root).
    pub(super) fn largest_component(&self, roots: &[usize]) -> Option<usize> {
        let m = roots.len();
        let mut size = vec![0usize; m];
        for &r in roots {
            size[r] += 1;
        }
        let (big, &most) = size
            .iter()
            .enumerate()
            .max_by_key(|&(r, &n)| (n, std::cmp::Reverse(r)))?;
        (2 * most >= m).then_some(big)
    }

    /// A sample along tree `i`'s guide with probability [`crate::Config::guide_bias`] when it has one: a
    /// route point drawn uniformly, moved by up to half a lattice spacing. Draws nothing from `rng` for a
    /// tree without a guide.
    pub(super) fn guided_sample(&self, i: usize, space: &impl CostSpace, rng: &mut ChaCha8Rng) -> Option<Point> {
        let guide = &self.guides[i];
        if guide.is_empty() || rng.random::<Real>() >= self.config.guide_bias {
            return None;
        }
        let h = self.guide_grid.as_ref().map_or(0.0, |g| g.spacing);
        let q = guide[rng.random_range(0..guide.len())];
        let (dx, dy) = (rng.random::<Real>() - 0.5, rng.random::<Real>() - 0.5);
        let (b, r) = (space.bounds(), space.robot_radius());
        let x = (q.x + dx * h).clamp(b.min.x + r, (b.max.x - r).max(b.min.x + r));
        let y = (q.y + dy * h).clamp(b.min.y + r, (b.max.y - r).max(b.min.y + r));
        Some(point(x, y))
    }
}

#[cfg(test)]
mod tests;
