//! Many obstacles added at once ([`add_obstacles`]): a scan's batch of sensed cells. Their influence regions
//! (`tpp_geom::Space::influence_region`: the points whose clearance the addition changes) are found by one
//! flood of the grid for the whole batch, seeded from every shape and ruled by the nearest of them, instead
//! of one flood per shape: the cells of a scan lie side by side and their regions overlap almost entirely, so
//! the batch floods their union once. The flood keeps `influence_region`'s grid, slack and padding, and
//! marks nodes in a bitset instead of an ordered set.
//!
//! # Why the region is the same
//! A point's clearance changes when some new shape comes nearer than everything before: exactly where the
//! nearest new shape does. Each shape's own region is star-shaped around it (`influence_region`), and the
//! batch's rule (nearest new shape within the slack of the clearance before) holds wherever any shape's own
//! rule holds, so the flood from all seeds reaches every shape's region; it stops where no shape's rule
//! holds. Every change of the batch carries the union's box: a superset of its own region, which is all
//! [`super::Rrtx::apply`] needs, alone or in the batch.

use tpp_geom::{point, ObstacleId, PlacedShape, Point, Real, Shape, Space};

use super::events::{ChangeKind, ObstacleChange};

/// Adds every shape of `shapes` to `space` and returns their ids with the changes to hand to
/// [`super::Rrtx::apply`] (as one batch), each carrying the batch's influence region (taken on the space
/// before the additions, as it must be).
pub fn add_obstacles(space: &mut Space, shapes: &[Shape]) -> Vec<(ObstacleId, ObstacleChange)> {
    if shapes.is_empty() {
        return Vec::new();
    }
    let region = batch_influence(space, shapes);
    shapes
        .iter()
        .map(|shape| {
            let change = ObstacleChange {
                kind: ChangeKind::Added,
                shape: shape.clone(),
                region,
            };
            (space.add_obstacle(shape), change)
        })
        .collect()
}

/// The influence region of adding all of `shapes` to `space` (see the module docs).
fn batch_influence(space: &Space, shapes: &[Shape]) -> (Point, Point) {
    let placed: Vec<PlacedShape> = shapes.iter().map(PlacedShape::new).collect();
    let b = space.bounds();
    let h = (b.max_extent() / 256.0).clamp(0.05, 1.0);
    let field_h = space.field().map_or(0.0, |f| f.spacing());
    let nx = (b.width() / h).ceil() as i64 + 1;
    let ny = (b.height() / h).ceil() as i64 + 1;
    let cell = |p: Point| {
        (
            ((p.x - b.min.x) / h).floor() as i64,
            ((p.y - b.min.y) / h).floor() as i64,
        )
    };
    let node = |i: i64, j: i64| point(b.min.x + i as Real * h, b.min.y + j as Real * h);
    let mut seen = vec![0u64; ((nx * ny) as usize).div_ceil(64)];
    let mut mark = |i: i64, j: i64| {
        let k = (j * nx + i) as usize;
        let fresh = seen[k / 64] & (1 << (k % 64)) == 0;
        seen[k / 64] |= 1 << (k % 64);
        fresh
    };
    let mut stack = Vec::new();
    let (mut rlo, mut rhi) = (
        point(Real::INFINITY, Real::INFINITY),
        point(Real::NEG_INFINITY, Real::NEG_INFINITY),
    );
    for shape in shapes {
        let (lo, hi) = shape.bounding_box();
        rlo = point(rlo.x.min(lo.x), rlo.y.min(lo.y));
        rhi = point(rhi.x.max(hi.x), rhi.y.max(hi.y));
        let ((ci0, cj0), (ci1, cj1)) = (cell(lo), cell(hi));
        for j in (cj0 - 1).max(0)..=(cj1 + 2).min(ny - 1) {
            for i in (ci0 - 1).max(0)..=(ci1 + 2).min(nx - 1) {
                if mark(i, j) {
                    stack.push((i, j));
                }
            }
        }
    }
    let radius = space.robot_radius();
    while let Some((i, j)) = stack.pop() {
        let p = node(i, j);
        // `influence_region`'s rule for the nearest new shape, `d - r - 2h < clearance`, as "some shape is
        // within reach" (stopping at the first).
        let reach = space.clearance(p) + radius + 2.0 * h;
        if !placed.iter().any(|s| s.distance_to_point(p) < reach) {
            continue;
        }
        rlo = point(rlo.x.min(p.x), rlo.y.min(p.y));
        rhi = point(rhi.x.max(p.x), rhi.y.max(p.y));
        for (di, dj) in [(-1, -1), (0, -1), (1, -1), (-1, 0), (1, 0), (-1, 1), (0, 1), (1, 1)] {
            let (ni, nj) = (i + di, j + dj);
            if ni >= 0 && nj >= 0 && ni < nx && nj < ny && mark(ni, nj) {
                stack.push((ni, nj));
            }
        }
    }
    let pad = 2.0 * h + 2.0 * field_h;
    (point(rlo.x - pad, rlo.y - pad), point(rhi.x + pad, rhi.y + pad))
}

#[cfg(test)]
mod tests {
    use super::*;
    use tpp_geom::{Bounds, CostParams};

    fn contains(outer: (Point, Point), inner: (Point, Point)) -> bool {
        outer.0.x <= inner.0.x && outer.0.y <= inner.0.y && outer.1.x >= inner.1.x && outer.1.y >= inner.1.y
    }

    fn cell(x: Real, y: Real) -> Shape {
        Shape::Rect {
            min: point(x, y),
            max: point(x + 0.1, y + 0.1),
        }
    }

    #[test]
    fn the_batch_region_holds_every_shape_region() {
        let mut space = Space::new(
            Bounds::new(point(0.0, 0.0), point(30.0, 20.0)),
            0.3,
            CostParams::default(),
        );
        space.add_obstacle(&Shape::Rect {
            min: point(4.0, 4.0),
            max: point(6.0, 16.0),
        });
        space.build_field(0.2);
        let shapes: Vec<Shape> = (0..12)
            .map(|k| cell(14.5, 8.0 + 0.2 * k as Real))
            .chain([cell(22.0, 3.0)])
            .collect();
        let mut batch = space.clone();
        let added = add_obstacles(&mut batch, &shapes);
        assert_eq!(added.len(), shapes.len());
        let region = added[0].1.region;
        let mut one_by_one = space.clone();
        for (shape, (id, change)) in shapes.iter().zip(&added) {
            assert_eq!(change.region, region);
            assert_eq!(batch.obstacle(*id).map(|s| s.shape()), Some(shape));
            // Each shape's own region, on the space before the whole batch and before just it.
            assert!(contains(region, space.influence_region(shape)));
            assert!(contains(region, one_by_one.influence_region(shape)));
            one_by_one.add_obstacle(shape);
        }
        assert_eq!(batch.obstacle_count(), one_by_one.obstacle_count());
        assert!(add_obstacles(&mut batch, &[]).is_empty());
    }
}
