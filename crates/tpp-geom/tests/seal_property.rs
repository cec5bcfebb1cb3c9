//! The seal proof never lies: "unreachable" ([`tpp_geom::sealed_targets`]) is never said of a place that a
//! fine conservative grid search ([`FreeGrid`], whose 4-connected chains of free cells are valid paths)
//! reaches, on random rooms with doors of random widths (some below the robot's diameter) among clutter.

use proptest::prelude::*;
use tpp_geom::generate::FreeGrid;
use tpp_geom::{point, sealed_targets, Bounds, CostParams, Point, Real, Shape, Space};

const RADIUS: Real = 0.3;

fn rect(x0: Real, y0: Real, x1: Real, y1: Real) -> Shape {
    Shape::Rect {
        min: point(x0.min(x1), y0.min(y1)),
        max: point(x0.max(x1), y0.max(y1)),
    }
}

/// A room `[x0, x0 + w] x [y0, y0 + w]` of walls 0.2 m thick, with a door of width `door` in its south
/// wall, plus circles.
fn world(x0: Real, y0: Real, w: Real, door: Real, circles: &[(Real, Real, Real)]) -> Vec<Shape> {
    let t = 0.2;
    let mid = x0 + w / 2.0;
    let mut shapes = vec![
        rect(x0, y0 + w - t, x0 + w, y0 + w),
        rect(x0, y0, x0 + t, y0 + w),
        rect(x0 + w - t, y0, x0 + w, y0 + w),
        rect(x0, y0, mid - door / 2.0, y0 + t),
        rect(mid + door / 2.0, y0, x0 + w, y0 + t),
    ];
    for &(x, y, r) in circles {
        shapes.push(Shape::Circle {
            center: point(x, y),
            radius: r,
        });
    }
    shapes
}

fn space(bounds: Bounds, shapes: &[Shape]) -> Space {
    let mut space = Space::new(bounds, RADIUS, CostParams::default());
    for s in shapes {
        space.add_obstacle(s);
    }
    space
}

/// True when the grid reaches `b` from `a` (both snapped to their cells' centres, which must be free).
fn grid_reaches(g: &FreeGrid, a: Point, b: Point) -> Option<bool> {
    let (ca, cb) = (g.cell_of(a)?, g.cell_of(b)?);
    if !g.is_free(ca) || !g.is_free(cb) {
        return None;
    }
    let (nx, _) = g.dims();
    Some(g.steps_from(ca)[(cb.iy * nx + cb.ix) as usize] != u32::MAX)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn unreachable_is_never_said_of_a_grid_reachable_place(
        x0 in 4.0..8.0f64,
        y0 in 4.0..8.0f64,
        w in 2.0..5.0f64,
        door in 0.0..1.2f64,
        circles in proptest::collection::vec((0.0..20.0f64, 0.0..20.0f64, 0.2..1.0f64), 0..8),
        tx in 0.1..0.9f64,
        ty in 0.1..0.9f64,
    ) {
        let bounds = Bounds::new(point(0.0, 0.0), point(20.0, 20.0));
        let shapes = world(x0, y0, w, door, &circles);
        let space = space(bounds, &shapes);
        let grid = FreeGrid::new(bounds, &shapes, RADIUS, 0.05);
        let snap = |p: Point| grid.cell_of(p).map(|c| grid.centre(c));
        let (Some(start), Some(target)) = (snap(point(1.0, 1.0)), snap(point(x0 + tx * w, y0 + ty * w))) else {
            return Ok(());
        };
        let Some(reached) = grid_reaches(&grid, start, target) else {
            return Ok(());
        };
        let sealed = sealed_targets(&space, start, &[target], 2_000_000, None);
        if reached {
            prop_assert!(!sealed[0], "sealed but the grid reaches it: door {door}");
        }
    }
}

#[test]
fn the_property_is_not_vacuous_a_closed_room_is_sealed() {
    let bounds = Bounds::new(point(0.0, 0.0), point(20.0, 20.0));
    let shapes = world(5.0, 5.0, 4.0, 0.0, &[]);
    let space = space(bounds, &shapes);
    assert_eq!(
        sealed_targets(&space, point(1.0, 1.0), &[point(7.0, 7.0)], 2_000_000, None),
        vec![true]
    );
    let open = space_with_door(0.8);
    assert_eq!(
        sealed_targets(&open, point(1.0, 1.0), &[point(7.0, 7.0)], 2_000_000, None),
        vec![false]
    );
}

fn space_with_door(door: Real) -> Space {
    let bounds = Bounds::new(point(0.0, 0.0), point(20.0, 20.0));
    space(bounds, &world(5.0, 5.0, 4.0, door, &[]))
}
