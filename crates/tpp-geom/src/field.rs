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
//! The node values are the minimum over the walls and every obstacle of `distance - radius`. Building starts
//! from the walls and inserts obstacles one at a time: an insertion flood-fills outward from the obstacle and
//! stops where it no longer lowers a node (the region where an obstacle is nearest is star-shaped around it,
//! so the flood reaches all of it; a slack of two cells covers the grid's discretisation). Each node is
//! touched by the few obstacles near it, not by all of them. Removal floods the nodes the removed obstacle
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

impl ClearanceField {
    /// Builds the field of `space` at grid spacing `spacing` (> 0) metres.
    pub fn build(space: &Space, spacing: Real) -> Self {
        let bounds = space.bounds();
        let radius = space.robot_radius();
        let nx = (bounds.width() / spacing).ceil() as usize + 1;
        let ny = (bounds.height() / spacing).ceil() as usize + 1;
        let mut field = Self {
            origin: bounds.min,
            spacing,
            inv_spacing: 1.0 / spacing,
            nx,
            ny,
            radius,
            bounds,
            values: Vec::with_capacity(nx * ny),
            stamp: vec![0; nx * ny],
            epoch: 0,
        };
        for j in 0..ny {
            for i in 0..nx {
                let p = field.node(i, j);
                field.values.push(bounds.wall_distance(p) - radius);
            }
        }
        for (_, shape) in space.obstacles() {
            field.insert_obstacle(shape, radius);
        }
        field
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
        let tx = (fx - i as Real).clamp(0.0, 1.0);
        let ty = (fy - j as Real).clamp(0.0, 1.0);
        let k = j * self.nx + i;
        let v00 = self.values[k];
        let v10 = self.values[k + 1];
        let v01 = self.values[k + self.nx];
        let v11 = self.values[k + self.nx + 1];
        let a = v00 + (v10 - v00) * tx;
        let b = v01 + (v11 - v01) * tx;
        a + (b - a) * ty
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
