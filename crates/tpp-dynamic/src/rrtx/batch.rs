//! Many obstacles added at once ([`add_obstacles`]): a scan's batch of sensed cells. Their influence regions
//! (`tpp_geom::Space::influence_region`: the points whose clearance the addition changes) are found by one
//! flood of the grid for the whole batch, seeded from every shape and ruled by the nearest of them, instead
//! of one flood per shape: the cells of a scan lie side by side and their regions overlap almost entirely, so
//! the batch floods their union once (`tpp_geom::Space::influence_region_of`, which `influence_region` is the
//! one-shape case of: the same grid, slack and padding).
//!
//! # Why the region is the same
//! A point's clearance changes when some new shape comes nearer than everything before: exactly where the
//! nearest new shape does. Each shape's own region is star-shaped around it (`influence_region`), and the
//! batch's rule (nearest new shape within the slack of the clearance before) holds wherever any shape's own
//! rule holds, so the flood from all seeds reaches every shape's region; it stops where no shape's rule
//! holds. Every change of the batch carries the union's box: a superset of its own region, which is all
//! [`super::Rrtx::apply`] needs, alone or in the batch.

use tpp_geom::{ObstacleId, Shape, Space};

use super::events::{ChangeKind, ObstacleChange};

/// Adds every shape of `shapes` to `space` and returns their ids with the changes to hand to
/// [`super::Rrtx::apply`] (as one batch), each carrying the batch's influence region (taken on the space
/// before the additions, as it must be).
pub fn add_obstacles(space: &mut Space, shapes: &[Shape]) -> Vec<(ObstacleId, ObstacleChange)> {
    if shapes.is_empty() {
        return Vec::new();
    }
    let region = space.influence_region_of(shapes);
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

#[cfg(test)]
mod tests {
    use super::*;
    use tpp_geom::{point, Bounds, CostParams, Point, Real};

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
