//! Type aliases for the numeric types every DA-TPP crate uses, so algorithm code names them in one place.
//!
//! Everything is `f64` and metres; `Point` is a robot centre in the world frame.

/// The scalar type: metres, seconds, radians, costs.
pub type Real = f64;
/// A point of the plane (a robot centre).
pub type Point = nalgebra::Point2<Real>;
/// A displacement in the plane.
pub type Vector = nalgebra::Vector2<Real>;

/// Builds a [`Point`] from its coordinates.
#[inline]
pub fn point(x: Real, y: Real) -> Point {
    Point::new(x, y)
}

/// Distance from `p` to the closed segment `a`-`b`.
#[inline]
pub fn point_segment_distance(p: Point, a: Point, b: Point) -> Real {
    let ab = b - a;
    let len2 = ab.norm_squared();
    if len2 == 0.0 {
        return (p - a).norm();
    }
    let t = ((p - a).dot(&ab) / len2).clamp(0.0, 1.0);
    (p - (a + ab * t)).norm()
}

/// Orders two points lexicographically (x, then y), so that a computation over a segment can run in one
/// canonical direction and give bit-identical results for `a`-`b` and `b`-`a`.
#[inline]
pub fn canonical_order(a: Point, b: Point) -> (Point, Point) {
    if (a.x, a.y) <= (b.x, b.y) {
        (a, b)
    } else {
        (b, a)
    }
}

/// Length of a polyline.
pub fn polyline_length(path: &[Point]) -> Real {
    path.windows(2).map(|w| (w[1] - w[0]).norm()).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn point_segment_distance_cases() {
        let a = point(0.0, 0.0);
        let b = point(10.0, 0.0);
        assert_eq!(point_segment_distance(point(5.0, 3.0), a, b), 3.0);
        assert_eq!(point_segment_distance(point(-3.0, 4.0), a, b), 5.0);
        assert_eq!(point_segment_distance(point(13.0, 4.0), a, b), 5.0);
        assert_eq!(point_segment_distance(point(1.0, 1.0), a, a), 2f64.sqrt());
    }

    #[test]
    fn canonical_order_is_symmetric() {
        let a = point(1.0, 2.0);
        let b = point(1.0, -2.0);
        assert_eq!(canonical_order(a, b), canonical_order(b, a));
    }
}

/// A [`Real`] ordered by `total_cmp`, so costs can key a `BinaryHeap` or a sorted map (every search of the
/// workspace that needs one uses this).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ordered(pub Real);

impl Eq for Ordered {}

impl PartialOrd for Ordered {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Ordered {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0)
    }
}

#[cfg(test)]
mod ordered_tests {
    use super::Ordered;

    #[test]
    fn orders_by_total_cmp() {
        let mut v = [Ordered(2.0), Ordered(f64::INFINITY), Ordered(-1.0), Ordered(0.5)];
        v.sort();
        assert_eq!(v.map(|o| o.0), [-1.0, 0.5, 2.0, f64::INFINITY]);
        assert!(Ordered(-0.0) < Ordered(0.0));
    }
}
