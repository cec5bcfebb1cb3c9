//! Cluttered worlds: random axis-aligned boxes, discs and convex polygons, scattered uniformly.
//!
//! Obstacles are drawn one at a time until the sum of their areas reaches `obstacle_density` times the area
//! of the bounds, so the count grows with the area. They may overlap each other (clusters make concave
//! blobs and dead ends); each stays inside the bounds. Kinds are drawn with probabilities 0.4 (box),
//! 0.3 (disc) and 0.3 (polygon); sizes are uniform in `obstacle_size`.

use rand::Rng;
use rand_chacha::ChaCha8Rng;

use super::{snap, snap_point, GeneratorConfig};
use crate::math::{point, Point, Real};
use crate::shape::{check_polygon, signed_area, Shape};
use crate::world::Bounds;

/// Draws the obstacles of a cluttered world.
pub(super) fn obstacles(config: &GeneratorConfig, bounds: Bounds, rng: &mut ChaCha8Rng) -> Vec<Shape> {
    let target = config.obstacle_density * bounds.area();
    let mut covered = 0.0;
    let mut shapes = Vec::new();
    while covered < target && shapes.len() < super::defaults::OBSTACLES_MAX {
        let shape = random_shape(config.obstacle_size, bounds, rng);
        covered += shape.area();
        shapes.push(shape);
    }
    shapes
}

/// One random obstacle with extents in `[size[0], size[1]]`, fully inside `bounds`.
pub(super) fn random_shape(size: [Real; 2], bounds: Bounds, rng: &mut ChaCha8Rng) -> Shape {
    let roll = rng.random_range(0..10u32);
    if roll < 4 {
        random_rect(size, bounds, rng)
    } else if roll < 7 {
        random_disc(size, bounds, rng)
    } else {
        // A few tries cover the rare polygon that rounding spoils; a box is the fallback.
        (0..8)
            .find_map(|_| random_convex_polygon(size, bounds, rng))
            .unwrap_or_else(|| random_rect(size, bounds, rng))
    }
}

fn uniform(rng: &mut ChaCha8Rng, lo: Real, hi: Real) -> Real {
    if hi > lo {
        rng.random_range(lo..hi)
    } else {
        lo
    }
}

/// An axis-aligned box with sides in `size`.
pub(super) fn random_rect(size: [Real; 2], bounds: Bounds, rng: &mut ChaCha8Rng) -> Shape {
    let w = uniform(rng, size[0], size[1]).min(bounds.width());
    let h = uniform(rng, size[0], size[1]).min(bounds.height());
    let x = uniform(rng, bounds.min.x, bounds.max.x - w);
    let y = uniform(rng, bounds.min.y, bounds.max.y - h);
    let min = snap_point(point(x, y));
    // Sides are at least 0.1 m (the configuration is checked), so snapped corners never meet.
    let max = snap_point(point(x + w, y + h));
    Shape::Rect { min, max }
}

/// A disc with diameter in `size`.
fn random_disc(size: [Real; 2], bounds: Bounds, rng: &mut ChaCha8Rng) -> Shape {
    let radius = snap(0.5 * uniform(rng, size[0], size[1])).max(0.01);
    let x = uniform(rng, bounds.min.x + radius, bounds.max.x - radius);
    let y = uniform(rng, bounds.min.y + radius, bounds.max.y - radius);
    Shape::Circle {
        center: snap_point(point(x, y)),
        radius,
    }
}

/// A convex polygon of 3 to 7 vertices on a rotated ellipse whose axes lie in `size`, or `None` when
/// rounding the vertices broke convexity (rare).
fn random_convex_polygon(size: [Real; 2], bounds: Bounds, rng: &mut ChaCha8Rng) -> Option<Shape> {
    let k = rng.random_range(3..=7usize);
    let a = 0.5 * uniform(rng, size[0], size[1]);
    let b = 0.5 * uniform(rng, size[0], size[1]);
    let reach = a.max(b);
    let cx = uniform(rng, bounds.min.x + reach, bounds.max.x - reach);
    let cy = uniform(rng, bounds.min.y + reach, bounds.max.y - reach);
    let theta = uniform(rng, 0.0, std::f64::consts::PI);
    let (sin_t, cos_t) = theta.sin_cos();
    let step = std::f64::consts::TAU / k as Real;
    // Evenly spaced angles, each jittered by at most 30 % of the step: they stay in order, at least 40 % of
    // a step apart, so the polygon is convex (points of an ellipse in angular order) and never thin.
    let points: Vec<Point> = (0..k)
        .map(|i| {
            let phi = step * (i as Real + uniform(rng, -0.3, 0.3));
            let (ex, ey) = (a * phi.cos(), b * phi.sin());
            snap_point(point(cx + cos_t * ex - sin_t * ey, cy + sin_t * ex + cos_t * ey))
        })
        .collect();
    (check_polygon(&points).is_ok() && is_strictly_convex(&points)).then_some(Shape::Polygon { points })
}

/// True when every turn of the closed polygon has the sign of its area (no reflex or flat vertex).
pub(super) fn is_strictly_convex(points: &[Point]) -> bool {
    let n = points.len();
    let sign = signed_area(points).signum();
    (0..n).all(|i| {
        let (p, q, r) = (points[i], points[(i + 1) % n], points[(i + 2) % n]);
        let turn = (q - p).perp(&(r - q));
        turn * sign > 0.0
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    fn inside(shape: &Shape, bounds: Bounds) -> bool {
        let (lo, hi) = shape.bounding_box();
        bounds.contains(lo) && bounds.contains(hi)
    }

    #[test]
    fn shapes_are_inside_valid_and_sized() {
        let bounds = Bounds::new(point(0.0, 0.0), point(30.0, 30.0));
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let (mut rects, mut discs, mut polys) = (0, 0, 0);
        for _ in 0..600 {
            let s = random_shape([1.5, 6.0], bounds, &mut rng);
            assert!(inside(&s, bounds), "{s:?}");
            let (lo, hi) = s.bounding_box();
            assert!(hi.x - lo.x <= 6.0 + 0.02 && hi.y - lo.y <= 6.0 + 0.02, "{s:?}");
            match &s {
                Shape::Rect { min, max } => {
                    rects += 1;
                    assert!(max.x - min.x >= 1.49 && max.y - min.y >= 1.49);
                }
                Shape::Circle { radius, .. } => {
                    discs += 1;
                    assert!(*radius >= 0.74 && *radius <= 3.01);
                }
                Shape::Polygon { points } => {
                    polys += 1;
                    assert!((3..=7).contains(&points.len()));
                    assert_eq!(check_polygon(points), Ok(()));
                    assert!(is_strictly_convex(points));
                }
            }
        }
        assert!(rects > 150 && discs > 100 && polys > 100, "{rects} {discs} {polys}");
    }

    #[test]
    fn coordinates_are_snapped_to_centimetres() {
        let bounds = Bounds::new(point(0.0, 0.0), point(20.0, 20.0));
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let on_grid = |v: Real| ((v * 100.0).round() / 100.0) == v;
        for _ in 0..200 {
            match random_shape([1.0, 4.0], bounds, &mut rng) {
                Shape::Rect { min, max } => {
                    assert!(on_grid(min.x) && on_grid(min.y) && (max.x - min.x) > 0.0 && (max.y - min.y) > 0.0)
                }
                Shape::Circle { center, radius } => assert!(on_grid(center.x) && on_grid(center.y) && on_grid(radius)),
                Shape::Polygon { points } => assert!(points.iter().all(|p| on_grid(p.x) && on_grid(p.y))),
            }
        }
    }

    #[test]
    fn convexity_check_rejects_reflex_and_flat_vertices() {
        let square = [point(0.0, 0.0), point(1.0, 0.0), point(1.0, 1.0), point(0.0, 1.0)];
        assert!(is_strictly_convex(&square));
        let mut cw = square;
        cw.reverse();
        assert!(is_strictly_convex(&cw));
        let dart = [point(0.0, 0.0), point(2.0, 1.0), point(0.0, 2.0), point(0.5, 1.0)];
        assert!(!is_strictly_convex(&dart));
        let flat = [point(0.0, 0.0), point(1.0, 0.0), point(2.0, 0.0), point(1.0, 1.0)];
        assert!(!is_strictly_convex(&flat));
    }
}
