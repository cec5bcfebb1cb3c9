//! Obstacle shapes: rectangles, circles and simple polygons, held as parry2d shapes.
//!
//! A [`Shape`] is the plain description of the world file. [`PlacedShape`] is its geometry: a parry
//! [`SharedShape`] placed in the world frame plus the exact distance queries DA-TPP needs. Rectangles and
//! circles answer segment distances in closed form (they are most obstacles and the hot path); polygons go
//! through parry (convex ones as a `ConvexPolygon`, concave ones as a compound of ear-clipped triangles).

use parry2d_f64::bounding_volume::Aabb;
use parry2d_f64::math::Isometry;
use parry2d_f64::query::Ray;
use parry2d_f64::shape::{Segment, SharedShape};
use std::sync::OnceLock;

use crate::math::{point, point_segment_distance, Point, Real, Vector};

/// The geometry of one obstacle, as the world file gives it.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// An axis-aligned box from `min` to `max`.
    Rect {
        /// Lower-left corner.
        min: Point,
        /// Upper-right corner.
        max: Point,
    },
    /// A disc.
    Circle {
        /// Centre.
        center: Point,
        /// Radius (> 0).
        radius: Real,
    },
    /// A simple polygon (convex or concave, either winding, not self-intersecting).
    Polygon {
        /// Vertices in order, at least 3, the last not repeating the first.
        points: Vec<Point>,
    },
}

impl Shape {
    /// Axis-aligned bounding box as (min, max).
    pub fn bounding_box(&self) -> (Point, Point) {
        match self {
            Shape::Rect { min, max } => (*min, *max),
            Shape::Circle { center, radius } => (
                point(center.x - radius, center.y - radius),
                point(center.x + radius, center.y + radius),
            ),
            Shape::Polygon { points } => {
                let mut lo = point(Real::INFINITY, Real::INFINITY);
                let mut hi = point(Real::NEG_INFINITY, Real::NEG_INFINITY);
                for p in points {
                    lo = point(lo.x.min(p.x), lo.y.min(p.y));
                    hi = point(hi.x.max(p.x), hi.y.max(p.y));
                }
                (lo, hi)
            }
        }
    }

    /// Area in square metres.
    pub fn area(&self) -> Real {
        match self {
            Shape::Rect { min, max } => (max.x - min.x) * (max.y - min.y),
            Shape::Circle { radius, .. } => std::f64::consts::PI * radius * radius,
            Shape::Polygon { points } => signed_area(points).abs(),
        }
    }

    /// Moves the shape by `offset`.
    pub fn translated(&self, offset: Vector) -> Shape {
        match self {
            Shape::Rect { min, max } => Shape::Rect {
                min: min + offset,
                max: max + offset,
            },
            Shape::Circle { center, radius } => Shape::Circle {
                center: center + offset,
                radius: *radius,
            },
            Shape::Polygon { points } => Shape::Polygon {
                points: points.iter().map(|p| p + offset).collect(),
            },
        }
    }
}

/// The signed area of a polygon (positive when counter-clockwise), by the shoelace formula.
pub fn signed_area(points: &[Point]) -> Real {
    let n = points.len();
    let mut s = 0.0;
    for i in 0..n {
        let p = points[i];
        let q = points[(i + 1) % n];
        s += p.x * q.y - q.x * p.y;
    }
    0.5 * s
}

/// Why a polygon is not a simple polygon of positive area.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum PolygonDefect {
    /// Fewer than 3 points.
    TooFewPoints,
    /// Two consecutive points coincide (a zero-length edge).
    RepeatedPoint(usize),
    /// Edges `i` and `j` cross or touch (edge `i` runs from point `i` to point `i + 1`).
    SelfIntersecting(usize, usize),
    /// The area is zero (all points on a line).
    ZeroArea,
}

/// Checks that `points` form a simple polygon of positive area.
pub fn check_polygon(points: &[Point]) -> Result<(), PolygonDefect> {
    let n = points.len();
    if n < 3 {
        return Err(PolygonDefect::TooFewPoints);
    }
    for i in 0..n {
        if points[i] == points[(i + 1) % n] {
            return Err(PolygonDefect::RepeatedPoint(i));
        }
    }
    let collinear = (2..n).all(|k| orient(points[0], points[1], points[k]) == 0.0);
    if collinear {
        return Err(PolygonDefect::ZeroArea);
    }
    // Consecutive edges share one endpoint and must not fold back onto each other; other edges must
    // not share a point.
    let meets = |i: usize, j: usize| {
        let (a, b) = (points[i], points[(i + 1) % n]);
        let (c, d) = (points[j], points[(j + 1) % n]);
        if j == i + 1 || (i == 0 && j == n - 1) {
            let (shared, p, q) = if j == i + 1 { (b, a, d) } else { (a, b, c) };
            let u = p - shared;
            let v = q - shared;
            cross(u, v) == 0.0 && u.dot(&v) > 0.0
        } else {
            segment_segment_distance(a, b, c, d) == 0.0
        }
    };
    // Small polygons report the first pair in index order; large ones the sweep's first find, in
    // O(n log n) (see [`crate::simplicity`]).
    let crossing = if n <= 64 {
        crate::simplicity::brute_crossing(n, meets)
    } else {
        crate::simplicity::sweep_crossing(points, meets)
    };
    if let Some((i, j)) = crossing {
        return Err(PolygonDefect::SelfIntersecting(i, j));
    }
    let scale = points.iter().map(|p| p.x.abs().max(p.y.abs())).fold(1.0, Real::max);
    if signed_area(points).abs() <= 1e-12 * scale * scale {
        return Err(PolygonDefect::ZeroArea);
    }
    Ok(())
}

#[inline]
fn cross(u: Vector, v: Vector) -> Real {
    u.x * v.y - u.y * v.x
}

/// Orientation of `c` relative to the directed line `a`-`b`: positive to the left.
#[inline]
fn orient(a: Point, b: Point, c: Point) -> Real {
    cross(b - a, c - a)
}

fn on_segment(a: Point, b: Point, p: Point) -> bool {
    p.x >= a.x.min(b.x) && p.x <= a.x.max(b.x) && p.y >= a.y.min(b.y) && p.y <= a.y.max(b.y)
}

/// True when the closed segments `a`-`b` and `c`-`d` share a point.
pub fn segments_intersect(a: Point, b: Point, c: Point, d: Point) -> bool {
    let d1 = orient(c, d, a);
    let d2 = orient(c, d, b);
    let d3 = orient(a, b, c);
    let d4 = orient(a, b, d);
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0)) && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0)) {
        return true;
    }
    (d1 == 0.0 && on_segment(c, d, a))
        || (d2 == 0.0 && on_segment(c, d, b))
        || (d3 == 0.0 && on_segment(a, b, c))
        || (d4 == 0.0 && on_segment(a, b, d))
}

/// Distance between the closed segments `a`-`b` and `c`-`d` (0 when they meet).
pub fn segment_segment_distance(a: Point, b: Point, c: Point, d: Point) -> Real {
    if segments_intersect(a, b, c, d) {
        return 0.0;
    }
    point_segment_distance(a, c, d)
        .min(point_segment_distance(b, c, d))
        .min(point_segment_distance(c, a, b))
        .min(point_segment_distance(d, a, b))
}

/// Distance from the segment `a`-`b` to the solid axis-aligned box `lo`-`hi` (0 when they meet).
pub fn segment_box_distance(a: Point, b: Point, lo: Point, hi: Point) -> Real {
    if segment_hits_box(a, b, lo, hi) {
        return 0.0;
    }
    // Disjoint convex sets: the closest pair has a vertex of one of them.
    let corners = [lo, point(hi.x, lo.y), hi, point(lo.x, hi.y)];
    let mut best = point_box_distance(a, lo, hi).min(point_box_distance(b, lo, hi));
    for c in corners {
        best = best.min(point_segment_distance(c, a, b));
    }
    best
}

/// Distance from `p` to the solid box `lo`-`hi` (0 inside).
#[inline]
pub fn point_box_distance(p: Point, lo: Point, hi: Point) -> Real {
    let dx = (lo.x - p.x).max(0.0).max(p.x - hi.x);
    let dy = (lo.y - p.y).max(0.0).max(p.y - hi.y);
    (dx * dx + dy * dy).sqrt()
}

/// Slab test: does the closed segment `a`-`b` meet the closed box `lo`-`hi`?
fn segment_hits_box(a: Point, b: Point, lo: Point, hi: Point) -> bool {
    clip_segment_to_box(a, b, lo, hi).is_some()
}

/// The parameters `(t0, t1)` in `[0, 1]` of the part of the closed segment `a`-`b` inside the closed box
/// `lo`-`hi` (Liang-Barsky slabs), `None` when the segment misses it.
#[inline]
pub(crate) fn clip_segment_to_box(a: Point, b: Point, lo: Point, hi: Point) -> Option<(Real, Real)> {
    let mut t0: Real = 0.0;
    let mut t1: Real = 1.0;
    let d = b - a;
    for axis in 0..2 {
        let (p, dp, l, h) = (a[axis], d[axis], lo[axis], hi[axis]);
        if dp == 0.0 {
            if p < l || p > h {
                return None;
            }
        } else {
            let mut ta = (l - p) / dp;
            let mut tb = (h - p) / dp;
            if ta > tb {
                std::mem::swap(&mut ta, &mut tb);
            }
            t0 = t0.max(ta);
            t1 = t1.min(tb);
            if t0 > t1 {
                return None;
            }
        }
    }
    Some((t0, t1))
}

/// Splits a simple polygon into triangles by ear clipping; the result is counter-clockwise. Fast on
/// large polygons: only reflex vertices near an ear are tested (a grid of them, walked as a ring).
pub fn triangulate(points: &[Point]) -> Vec<[Point; 3]> {
    let mut poly: Vec<Point> = points.to_vec();
    if signed_area(&poly) < 0.0 {
        poly.reverse();
    }
    if poly.len() < 3 {
        return Vec::new();
    }
    crate::ear_clip::ear_clip(&poly)
}

/// Even-odd point-in-polygon test; points on the boundary may go either way (callers then find distance 0
/// through the edge distances anyway).
pub fn point_in_polygon(p: Point, points: &[Point]) -> bool {
    let n = points.len();
    let mut inside = false;
    let mut j = n - 1;
    for i in 0..n {
        let (a, b) = (points[i], points[j]);
        if (a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x {
            inside = !inside;
        }
        j = i;
    }
    inside
}

fn is_convex(points: &[Point]) -> bool {
    let n = points.len();
    let sign = signed_area(points).signum();
    (0..n).all(|i| orient(points[i], points[(i + 1) % n], points[(i + 2) % n]) * sign >= 0.0)
}

/// Where the ray from `o` along the unit vector `d` first meets the closed box `lo`-`hi` within
/// `max` (0 when `o` is in the box): the slab method.
fn ray_box(o: Point, d: Vector, lo: Point, hi: Point, max: Real) -> Option<Real> {
    if (lo.x..=hi.x).contains(&o.x) && (lo.y..=hi.y).contains(&o.y) {
        return Some(0.0);
    }
    let (mut t0, mut t1) = (0.0, max);
    for (o, d, lo, hi) in [(o.x, d.x, lo.x, hi.x), (o.y, d.y, lo.y, hi.y)] {
        if d == 0.0 {
            if o < lo || o > hi {
                return None;
            }
            continue;
        }
        let (a, b) = ((lo - o) / d, (hi - o) / d);
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        t0 = a.max(t0);
        t1 = b.min(t1);
        if t0 > t1 {
            return None;
        }
    }
    Some(t0)
}

/// Where the ray from `o` along the unit vector `d` first meets the closed disc within `max` (0 when
/// `o` is in the disc). The nearer root is taken as `c / (-b + sqrt(b^2 - c))`, which does not cancel.
fn ray_disc(o: Point, d: Vector, center: Point, radius: Real, max: Real) -> Option<Real> {
    let oc = o - center;
    let c = oc.norm_squared() - radius * radius;
    if c <= 0.0 {
        return Some(0.0);
    }
    let b = oc.dot(&d);
    if b >= 0.0 {
        return None;
    }
    let disc = b * b - c;
    if disc < 0.0 {
        return None;
    }
    let t = c / (-b + disc.sqrt());
    (t <= max).then_some(t)
}

/// The fast closed-form representation of a shape, used by the hot queries.
#[derive(Clone, Debug)]
enum Primitive {
    Box {
        lo: Point,
        hi: Point,
    },
    Disc {
        center: Point,
        radius: Real,
    },
    /// Polygon vertices (counter-clockwise) for the edge loop; queries go through parry.
    Polygon {
        points: Vec<Point>,
    },
}

/// A [`Shape`] placed in the world frame as a parry shape, with exact distance queries.
///
/// Rectangles and circles answer every query in closed form; their parry shape is made only when
/// [`PlacedShape::parry`] asks for it (a map converted into half a million rectangles would otherwise
/// allocate half a million parry shapes it never uses, issue 14).
#[derive(Clone)]
pub struct PlacedShape {
    shape: Shape,
    parry: OnceLock<SharedShape>,
    position: Isometry<Real>,
    primitive: Primitive,
    aabb: Aabb,
}

impl std::fmt::Debug for PlacedShape {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PlacedShape").field("shape", &self.shape).finish()
    }
}

/// The parry shape of a polygon (counter-clockwise points): convex as one shape, else the compound of
/// its ear-clipped triangles.
fn polygon_parry(ccw: &[Point]) -> SharedShape {
    if is_convex(ccw) {
        SharedShape::convex_polyline(ccw.to_vec())
    } else {
        None
    }
    .unwrap_or_else(|| {
        let parts = triangulate(ccw)
            .into_iter()
            .map(|[a, b, c]| (Isometry::identity(), SharedShape::triangle(a, b, c)))
            .collect();
        SharedShape::compound(parts)
    })
}

impl PlacedShape {
    /// Places `shape`. Polygons must pass [`check_polygon`]; a polygon that does not is kept as the
    /// compound of whatever triangles ear clipping finds.
    pub fn new(shape: &Shape) -> Self {
        let parry = OnceLock::new();
        let (position, primitive, aabb) = match shape {
            Shape::Rect { min, max } => {
                let centre = min + (max - min) * 0.5;
                let aabb = Aabb::new(*min, *max);
                (
                    Isometry::translation(centre.x, centre.y),
                    Primitive::Box { lo: *min, hi: *max },
                    aabb,
                )
            }
            Shape::Circle { center, radius } => {
                let r = Vector::new(*radius, *radius);
                let aabb = Aabb::new(center - r, center + r);
                let primitive = Primitive::Disc {
                    center: *center,
                    radius: *radius,
                };
                (Isometry::translation(center.x, center.y), primitive, aabb)
            }
            Shape::Polygon { points } => {
                let mut ccw = points.clone();
                if signed_area(&ccw) < 0.0 {
                    ccw.reverse();
                }
                let shape = parry.get_or_init(|| polygon_parry(&ccw));
                let aabb = shape.compute_aabb(&Isometry::identity());
                (Isometry::identity(), Primitive::Polygon { points: ccw }, aabb)
            }
        };
        Self {
            shape: shape.clone(),
            parry,
            position,
            primitive,
            aabb,
        }
    }

    /// The parry shape, made on first use for rectangles and circles.
    fn parry_shape(&self) -> &SharedShape {
        self.parry.get_or_init(|| match &self.primitive {
            Primitive::Box { lo, hi } => {
                let half = (hi - lo) * 0.5;
                SharedShape::cuboid(half.x, half.y)
            }
            Primitive::Disc { radius, .. } => SharedShape::ball(*radius),
            Primitive::Polygon { points } => polygon_parry(points),
        })
    }

    /// The shape as given.
    pub fn shape(&self) -> &Shape {
        &self.shape
    }

    /// The parry shape (in its local frame) and its position in the world.
    pub fn parry(&self) -> (&SharedShape, &Isometry<Real>) {
        (self.parry_shape(), &self.position)
    }

    /// Bounding box in the world frame.
    pub fn aabb(&self) -> Aabb {
        self.aabb
    }

    /// Distance from `p` to the solid shape (0 inside or on it).
    #[inline]
    pub fn distance_to_point(&self, p: Point) -> Real {
        match &self.primitive {
            Primitive::Box { lo, hi } => point_box_distance(p, *lo, *hi),
            Primitive::Disc { center, radius } => ((p - center).norm() - radius).max(0.0),
            Primitive::Polygon { points } => {
                if point_in_polygon(p, points) {
                    return 0.0;
                }
                let n = points.len();
                (0..n)
                    .map(|i| point_segment_distance(p, points[i], points[(i + 1) % n]))
                    .fold(Real::INFINITY, Real::min)
            }
        }
    }

    /// Distance from the segment `a`-`b` to the solid shape (0 when they meet).
    #[inline]
    pub fn distance_to_segment(&self, a: Point, b: Point) -> Real {
        match &self.primitive {
            Primitive::Box { lo, hi } => segment_box_distance(a, b, *lo, *hi),
            Primitive::Disc { center, radius } => (point_segment_distance(*center, a, b) - radius).max(0.0),
            Primitive::Polygon { points } => {
                if point_in_polygon(a, points) {
                    return 0.0;
                }
                let n = points.len();
                (0..n)
                    .map(|i| segment_segment_distance(a, b, points[i], points[(i + 1) % n]))
                    .fold(Real::INFINITY, Real::min)
            }
        }
    }

    /// Distance along the ray from `origin` in direction `dir` (a unit vector) to the shape, if it is hit
    /// within `max_range`.
    /// A ray that starts inside or on the shape hits it at 0. Rectangles and circles in closed form
    /// (slabs; the stable root of the quadratic), polygons through parry.
    pub fn cast_ray(&self, origin: Point, dir: Vector, max_range: Real) -> Option<Real> {
        match &self.primitive {
            Primitive::Box { lo, hi } => ray_box(origin, dir, *lo, *hi, max_range),
            Primitive::Disc { center, radius } => ray_disc(origin, dir, *center, *radius, max_range),
            Primitive::Polygon { .. } => {
                let ray = Ray::new(origin, dir);
                self.parry_shape().cast_ray(&self.position, &ray, max_range, true)
            }
        }
    }

    /// Ray cast through parry's generic query, used to test the closed forms.
    pub fn cast_ray_parry(&self, origin: Point, dir: Vector, max_range: Real) -> Option<Real> {
        let ray = Ray::new(origin, dir);
        self.parry_shape().cast_ray(&self.position, &ray, max_range, true)
    }

    /// Does this shape overlap the closed disc of `radius` around `center`?
    pub fn intersects_disc(&self, center: Point, radius: Real) -> bool {
        self.distance_to_point(center) <= radius
    }

    /// Segment distance through parry's generic query, used to test the closed forms.
    pub fn distance_to_segment_parry(&self, a: Point, b: Point) -> Real {
        let seg = Segment::new(a, b);
        parry2d_f64::query::distance(&Isometry::identity(), &seg, &self.position, &**self.parry_shape())
            .unwrap_or(Real::NAN)
    }
}

#[cfg(test)]
mod tests;
