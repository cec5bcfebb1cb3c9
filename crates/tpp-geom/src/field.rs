//! [`ClearanceField`]: exact clearance sampled on a grid and interpolated bilinearly, for fast search.
//!
//! # Error bound
//! The clearance `delta` is 1-Lipschitz (a distance minus a constant). The field stores the exact `delta` at
//! every grid node and interpolates bilinearly. For a point `q` in a cell with corners `c_i` and bilinear
//! weights `w_i` (which sum to 1),
//!
//! ```text
//! |field(q) - delta(q)| = |sum w_i (delta(c_i) - delta(q))| <= sum w_i |c_i - q|
//!                       <= sqrt(sum w_i |c_i - q|^2) = h * sqrt(tx(1-tx) + ty(1-ty)) <= h / sqrt(2)
//! ```
//!
//! (Jensen, then the bilinear second moment), where `h` is the grid spacing and `tx`, `ty` the position in the
//! cell. So the field is within [`ClearanceField::error_bound`] `= h / sqrt(2)` of the exact clearance
//! everywhere inside the bounds; tests check it on random points.
//!
//! # Building and patching
//! The node values are the minimum over the walls and every obstacle of `distance - radius`. The build works
//! in tiles of nodes, bands of tiles side by side: one nearest-obstacle query at a tile's centre bounds how far
//! the nearest obstacle of any of its nodes can be (the distance is 1-Lipschitz), and each node takes the
//! minimum over the obstacles whose boxes lie that near, so the values are exact and do not depend on the
//! thread count. An insertion flood-fills outward from the obstacle and
//! stops where it no longer lowers a node (the region where an obstacle is nearest is star-shaped around it,
//! so the flood reaches all of it; a slack of two cells covers the grid's discretisation). Removal floods the
//! nodes the removed obstacle
//! was nearest to and recomputes them exactly. Tests compare both against a brute-force rebuild.

use std::collections::VecDeque;

use crate::math::{point, Point, Real};
use crate::shape::PlacedShape;
use crate::space::Space;
use crate::world::Bounds;

/// Clearance on a regular grid over the bounds, bilinearly interpolated; see the module docs.
#[derive(Clone, Debug)]
pub struct ClearanceField {
    origin: Point,
    spacing: Real,
    inv_spacing: Real,
    nx: usize,
    ny: usize,
    radius: Real,
    bounds: Bounds,
    values: Vec<Real>,
    /// Flood bookkeeping: node `k` was visited by the flood numbered `stamp[k]`.
    stamp: Vec<u32>,
    epoch: u32,
}

/// Bilinear interpolation of the node values `[v00, v10, v01, v11]` at cell offsets (`tx`, `ty`), each
/// clamped to [0, 1].
#[inline]
fn bilinear([v00, v10, v01, v11]: [Real; 4], tx: Real, ty: Real) -> Real {
    let (tx, ty) = (tx.clamp(0.0, 1.0), ty.clamp(0.0, 1.0));
    let a = v00 + (v10 - v00) * tx;
    let b = v01 + (v11 - v01) * tx;
    a + (b - a) * ty
}

/// Nodes per side of a build tile (see [`ClearanceField::build`]).
const TILE: usize = 16;

/// Candidates beyond which a tile's nodes take the R-tree's nearest obstacle one by one: on a map converted
/// cell by cell (a 1,000 x 1,000 checkerboard: 500,000 obstacles) a tile's reach holds thousands of boxes,
/// and scanning them per node took seconds where the nearest-neighbour queries take a fraction of one.
const DENSE_TILE: usize = 256;

/// Slack of the early stop of a node's candidate scan, metres (rounding of the box distances).
const CUT_MARGIN: Real = 1e-6;

/// The grid geometry a build band needs (the field's node positions).
#[derive(Clone, Copy)]
struct Grid {
    origin: Point,
    spacing: Real,
    nx: usize,
}

impl Grid {
    #[inline]
    fn node(&self, i: usize, j: usize) -> Point {
        point(
            self.origin.x + i as Real * self.spacing,
            self.origin.y + j as Real * self.spacing,
        )
    }
}

/// Distance from `p` to the box `lo`-`hi` (0 inside): a lower bound of any shape's distance inside it.
#[inline]
fn box_distance(p: Point, lo: Point, hi: Point) -> Real {
    let dx = (lo.x - p.x).max(p.x - hi.x).max(0.0);
    let dy = (lo.y - p.y).max(p.y - hi.y).max(0.0);
    (dx * dx + dy * dy).sqrt()
}

/// Fills `band` (whole rows from row `j0`) with the exact clearance of its nodes, tile by tile.
///
/// A tile's nearest-obstacle distances are all within `d_c + h` of the distance `d_c` at its centre (the
/// distance is 1-Lipschitz; `h` is the tile's half-diagonal), so the nearest obstacle of every node has its
/// bounding box within `d_c + h` of the tile: those boxes are the tile's candidates, and each node's value is
/// the minimum of the wall distance and the candidates' exact distances, minus the radius -- the same
/// minimum of the same numbers as [`Space::clearance`], bit for bit.
fn fill_band(space: &Space, grid: Grid, j0: usize, band: &mut [Real]) {
    let (nx, bounds, radius) = (grid.nx, space.bounds(), space.robot_radius());
    let rows = band.len() / nx;
    let mut cands: Vec<(Real, Point, Point, &PlacedShape)> = Vec::new();
    for i0 in (0..nx).step_by(TILE) {
        let i1 = (i0 + TILE).min(nx);
        let (lo, hi) = (grid.node(i0, j0), grid.node(i1 - 1, j0 + rows - 1));
        let centre = point(0.5 * (lo.x + hi.x), 0.5 * (lo.y + hi.y));
        let reach = space.obstacle_distance(centre) + 0.5 * (hi - lo).norm() + grid.spacing;
        cands.clear();
        if reach.is_finite() {
            let (lo_r, hi_r) = (point(lo.x - reach, lo.y - reach), point(hi.x + reach, hi.y + reach));
            // Past DENSE_TILE candidates the tile goes node by node: stop gathering there, sort nothing.
            for shape in space.obstacles_in_box(lo_r, hi_r).take(DENSE_TILE + 1) {
                let b = shape.aabb();
                let (blo, bhi) = (point(b.mins.x, b.mins.y), point(b.maxs.x, b.maxs.y));
                cands.push((box_distance(centre, blo, bhi), blo, bhi, shape));
            }
        }
        let dense = cands.len() > DENSE_TILE;
        if !dense {
            cands.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
        }
        for r in 0..rows {
            for i in i0..i1 {
                let p = grid.node(i, j0 + r);
                if dense {
                    band[r * nx + i] = space.clearance(p);
                    continue;
                }
                let mut best = bounds.wall_distance(p);
                let off = (p - centre).norm() + CUT_MARGIN;
                for &(c, blo, bhi, shape) in &cands {
                    // Box distances are 1-Lipschitz: this box and every later one are at least `c - off`
                    // from `p`, so none can be nearer than `best` (the loop below would skip them all).
                    if c - off >= best {
                        break;
                    }
                    if box_distance(p, blo, bhi) < best {
                        best = best.min(shape.distance_to_point(p));
                    }
                }
                band[r * nx + i] = best - radius;
            }
        }
    }
}

impl ClearanceField {
    /// Builds the field of `space` at grid spacing `spacing` (> 0) metres.
    ///
    /// Bands of 16 rows of nodes are built side by side (rayon), each tile from the few obstacles that can be
    /// nearest to one of its nodes (see `fill_band` in the source): every node gets its exact clearance
    /// whatever the thread count, and the build costs about one exact distance per node and nearby obstacle,
    /// independent of the obstacles' influence regions (the flood that patches the field later would visit
    /// most of the grid once per obstacle on a map converted cell by cell).
    pub fn build(space: &Space, spacing: Real) -> Self {
        use rayon::prelude::*;
        let bounds = space.bounds();
        let radius = space.robot_radius();
        let nx = (bounds.width() / spacing).ceil() as usize + 1;
        let ny = (bounds.height() / spacing).ceil() as usize + 1;
        let grid = Grid {
            origin: bounds.min,
            spacing,
            nx,
        };
        let mut values = vec![0.0; nx * ny];
        values
            .par_chunks_mut(TILE * nx)
            .enumerate()
            .for_each(|(b, band)| fill_band(space, grid, b * TILE, band));
        Self {
            origin: bounds.min,
            spacing,
            inv_spacing: 1.0 / spacing,
            nx,
            ny,
            radius,
            bounds,
            values,
            stamp: vec![0; nx * ny],
            epoch: 0,
        }
    }

    /// Grid spacing in metres.
    pub fn spacing(&self) -> Real {
        self.spacing
    }

    /// Grid size in nodes, (x, y).
    pub fn dims(&self) -> (usize, usize) {
        (self.nx, self.ny)
    }

    /// The proven bound on `|field(q) - delta(q)|` inside the bounds: `spacing / sqrt(2)`.
    pub fn error_bound(&self) -> Real {
        self.spacing * std::f64::consts::FRAC_1_SQRT_2
    }

    /// Memory held by the node values, in bytes.
    pub fn memory_bytes(&self) -> usize {
        self.values.len() * std::mem::size_of::<Real>() + self.stamp.len() * std::mem::size_of::<u32>()
    }

    #[inline]
    fn node(&self, i: usize, j: usize) -> Point {
        // The last row and column may lie past the far walls; clearance there is `-radius`, and since the
        // clearance (with the outside solid) is 1-Lipschitz everywhere the error bound still holds.
        point(
            self.origin.x + i as Real * self.spacing,
            self.origin.y + j as Real * self.spacing,
        )
    }

    /// The exact clearance stored at node (i, j).
    pub fn node_value(&self, i: usize, j: usize) -> Real {
        self.values[j * self.nx + i]
    }

    /// Interpolated clearance at `q`; `-radius` (not free) outside the bounds.
    #[inline]
    pub fn clearance(&self, q: Point) -> Real {
        if !self.bounds.contains(q) {
            return -self.radius;
        }
        let fx = (q.x - self.origin.x) * self.inv_spacing;
        let fy = (q.y - self.origin.y) * self.inv_spacing;
        let i = (fx as usize).min(self.nx - 2);
        let j = (fy as usize).min(self.ny - 2);
        let k = j * self.nx + i;
        let corners = [
            self.values[k],
            self.values[k + 1],
            self.values[k + self.nx],
            self.values[k + self.nx + 1],
        ];
        bilinear(corners, fx - i as Real, fy - j as Real)
    }

    /// What [`ClearanceField::clearance`] at `q` would give on the field of `space` built at `spacing`,
    /// bit for bit, computed from the exact clearance at the four nodes around `q` alone, without
    /// building the field (`validate` checks the landmarks this way: a field of a map with a million
    /// obstacles takes seconds to build).
    pub fn clearance_unbuilt(space: &Space, spacing: Real, q: Point) -> Real {
        let bounds = space.bounds();
        if !bounds.contains(q) {
            return -space.robot_radius();
        }
        let nx = (bounds.width() / spacing).ceil() as usize + 1;
        let ny = (bounds.height() / spacing).ceil() as usize + 1;
        let inv_spacing = 1.0 / spacing;
        let fx = (q.x - bounds.min.x) * inv_spacing;
        let fy = (q.y - bounds.min.y) * inv_spacing;
        let i = (fx as usize).min(nx - 2);
        let j = (fy as usize).min(ny - 2);
        let node = |i: usize, j: usize| {
            space.clearance(point(
                bounds.min.x + i as Real * spacing,
                bounds.min.y + j as Real * spacing,
            ))
        };
        let corners = [node(i, j), node(i + 1, j), node(i, j + 1), node(i + 1, j + 1)];
        bilinear(corners, fx - i as Real, fy - j as Real)
    }

    /// The grid nodes inside (or within one cell of) the bounding box of `shape`: flood seeds.
    fn seeds(&self, shape: &PlacedShape) -> Vec<(usize, usize)> {
        let aabb = shape.aabb();
        let lo_i = (((aabb.mins.x - self.origin.x) * self.inv_spacing).floor() - 1.0).max(0.0) as usize;
        let lo_j = (((aabb.mins.y - self.origin.y) * self.inv_spacing).floor() - 1.0).max(0.0) as usize;
        let hi_i =
            ((((aabb.maxs.x - self.origin.x) * self.inv_spacing).ceil() + 1.0).max(0.0) as usize).min(self.nx - 1);
        let hi_j =
            ((((aabb.maxs.y - self.origin.y) * self.inv_spacing).ceil() + 1.0).max(0.0) as usize).min(self.ny - 1);
        let mut out = Vec::new();
        if lo_i > hi_i || lo_j > hi_j {
            return out;
        }
        for j in lo_j..=hi_j {
            for i in lo_i..=hi_i {
                out.push((i, j));
            }
        }
        out
    }

    /// Flood from `shape` over the nodes where `visit` says to continue.
    fn flood(&mut self, shape: &PlacedShape, mut visit: impl FnMut(&mut Self, usize, Real) -> bool) {
        let slack = 2.0 * self.spacing;
        self.epoch = self.epoch.wrapping_add(1);
        if self.epoch == 0 {
            self.stamp.iter_mut().for_each(|s| *s = 0);
            self.epoch = 1;
        }
        let epoch = self.epoch;
        let mut queue: VecDeque<(usize, usize)> = VecDeque::new();
        for (i, j) in self.seeds(shape) {
            self.stamp[j * self.nx + i] = epoch;
            queue.push_back((i, j));
        }
        while let Some((i, j)) = queue.pop_front() {
            let p = self.node(i, j);
            let d = shape.distance_to_point(p) - self.radius;
            let k = j * self.nx + i;
            let go_on = visit(self, k, d) || d - slack < self.values[k];
            if !go_on {
                continue;
            }
            let neighbours = [(i.wrapping_sub(1), j), (i + 1, j), (i, j.wrapping_sub(1)), (i, j + 1)];
            for (ni, nj) in neighbours {
                if ni < self.nx && nj < self.ny && self.stamp[nj * self.nx + ni] != epoch {
                    self.stamp[nj * self.nx + ni] = epoch;
                    queue.push_back((ni, nj));
                }
            }
        }
    }

    /// Lowers the nodes that `shape` (a new obstacle) is now nearest to.
    pub fn insert_obstacle(&mut self, shape: &PlacedShape, radius: Real) {
        debug_assert_eq!(radius, self.radius);
        self.flood(shape, |field, k, d| {
            if d < field.values[k] {
                field.values[k] = d;
                true
            } else {
                false
            }
        });
    }

    /// Recomputes, with `exact` (the clearance after removal), the nodes that `shape` was nearest to.
    pub fn remove_obstacle(&mut self, shape: &PlacedShape, radius: Real, exact: impl Fn(Point) -> Real) {
        debug_assert_eq!(radius, self.radius);
        let nx = self.nx;
        self.flood(shape, |field, k, d| {
            if d <= field.values[k] {
                let p = field.node(k % nx, k / nx);
                field.values[k] = exact(p);
                true
            } else {
                false
            }
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shape::Shape;
    use crate::world::CostParams;

    fn sample_space() -> Space {
        let mut s = Space::new(
            Bounds::new(point(0.0, 0.0), point(20.0, 12.0)),
            0.4,
            CostParams::default(),
        );
        s.add_obstacle(&Shape::Rect {
            min: point(3.0, 3.0),
            max: point(6.0, 5.0),
        });
        s.add_obstacle(&Shape::Circle {
            center: point(12.0, 7.0),
            radius: 2.0,
        });
        s.add_obstacle(&Shape::Polygon {
            points: vec![point(15.0, 1.0), point(19.0, 2.0), point(17.0, 5.0), point(16.5, 2.5)],
        });
        s
    }

    fn assert_nodes_exact(space: &Space) {
        let f = space.field().unwrap();
        let (nx, ny) = f.dims();
        for j in 0..ny {
            for i in 0..nx {
                let p = f.node(i, j);
                assert_eq!(f.node_value(i, j), space.clearance(p), "node ({i}, {j}) at {p}");
            }
        }
    }

    #[test]
    fn nodes_are_exact_after_build_add_and_remove() {
        let mut space = sample_space();
        space.build_field(0.25);
        assert_nodes_exact(&space);
        let id = space.add_obstacle(&Shape::Rect {
            min: point(8.0, 1.0),
            max: point(9.0, 11.0),
        });
        assert_nodes_exact(&space);
        assert!(space.remove_obstacle(id));
        assert_nodes_exact(&space);
        assert!(space.remove_obstacle(crate::ids::ObstacleId(0)));
        assert_nodes_exact(&space);
    }

    #[test]
    fn unbuilt_clearance_is_the_built_fields() {
        let space = sample_space();
        let built = {
            let mut s = space.clone();
            s.build_field(0.3);
            s
        };
        let f = built.field().unwrap();
        for k in 0..500 {
            let q = point(
                (k as Real * 0.618_034).fract() * 21.0 - 0.5,
                (k as Real * 0.414_214).fract() * 13.0 - 0.5,
            );
            assert_eq!(
                ClearanceField::clearance_unbuilt(&space, 0.3, q),
                f.clearance(q),
                "at {q}"
            );
        }
    }

    #[test]
    fn many_small_obstacles_build_by_tiles_to_the_flooded_values() {
        // A 20 x 12 checkerboard of unit cells at spacing 1: 120 obstacles against 273 nodes; the flood
        // from each obstacle, run on a copy, must agree with the tiled build bit for bit.
        let mut space = Space::new(
            Bounds::new(point(0.0, 0.0), point(20.0, 12.0)),
            0.1,
            CostParams::default(),
        );
        for j in 0..12 {
            for i in (j % 2..20).step_by(2) {
                let (x, y) = (i as Real, j as Real);
                space.add_obstacle(&Shape::Rect {
                    min: point(x, y),
                    max: point(x + 1.0, y + 1.0),
                });
            }
        }
        space.build_field(1.0);
        assert_nodes_exact(&space);
        let mut flooded = ClearanceField::build(&Space::new(space.bounds(), 0.1, CostParams::default()), 1.0);
        for (_, shape) in space.obstacles() {
            flooded.insert_obstacle(shape, 0.1);
        }
        assert_eq!(flooded.values, space.field().unwrap().values);
    }

    #[test]
    fn interpolation_within_the_bound() {
        let mut space = sample_space();
        space.build_field(0.3);
        let f = space.field().unwrap();
        let bound = f.error_bound();
        let mut worst: Real = 0.0;
        let mut state = 99u64;
        for _ in 0..20_000 {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let x = (state >> 11) as Real / (1u64 << 53) as Real * 20.0;
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let y = (state >> 11) as Real / (1u64 << 53) as Real * 12.0;
            let q = point(x, y);
            let err = (f.clearance(q) - space.clearance(q)).abs();
            worst = worst.max(err);
        }
        assert!(worst <= bound + 1e-12, "worst {worst} > bound {bound}");
        assert!(worst > 0.0, "the test must exercise interpolation");
    }
}
