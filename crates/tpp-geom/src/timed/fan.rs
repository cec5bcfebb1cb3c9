//! A whole scan's beams cast at once ([`TrueWorld::cast_fan`]): the obstacles within range are fetched from the
//! R-tree once, and each is cast only against the beams whose directions its bounding box spans as seen
//! from the origin, nearest obstacle first. Every beam's range is the one [`TrueWorld::cast_ray`] gives.

use std::f64::consts::{PI, TAU};

use crate::math::{point, Point, Real, Vector};
use crate::shape::{point_box_distance, PlacedShape};

use super::TrueWorld;
use rstar::AABB;

/// An obstacle the fan may hit: its shape, the translation that places it at the scan's time, and the
/// distance from the origin to its (translated) bounding box.
struct Candidate<'a> {
    shape: &'a PlacedShape,
    offset: Vector,
    near: Real,
    lo: Point,
    hi: Point,
}

impl TrueWorld {
    /// The ranges of a fan of beams from `origin` at time `t`: `dirs[k]` must be the unit vector at angle
    /// `2 pi k / n` (to within a fraction of a beam's spacing; [`crate::Laser`]'s directions are), and
    /// `out[k]` becomes exactly what [`TrueWorld::cast_ray`] gives for `dirs[k]`. `out` is cleared first.
    pub fn cast_fan(&self, origin: Point, dirs: &[Vector], max_range: Real, t: Real, out: &mut Vec<Option<Real>>) {
        out.clear();
        let b = self.bounds;
        let inside = origin.x > b.min.x && origin.x < b.max.x && origin.y > b.min.y && origin.y < b.max.y;
        if !inside || dirs.len() < 8 {
            out.extend(dirs.iter().map(|&d| self.cast_ray(origin, d, max_range, t)));
            return;
        }
        // The nearest hit so far per beam: the wall, then obstacles.
        let mut best: Vec<Real> = dirs.iter().map(|&d| self.wall_range(origin, d)).collect();
        for c in self.candidates(origin, max_range, t) {
            let probe = origin - c.offset;
            for k in beams_spanned(origin, c.lo, c.hi, dirs.len()) {
                let reach = best[k].min(max_range);
                if c.near > reach {
                    continue;
                }
                if let Some(r) = c.shape.cast_ray(probe, dirs[k], reach) {
                    best[k] = best[k].min(r);
                }
            }
        }
        out.extend(best.into_iter().map(|r| (r <= max_range).then_some(r)));
    }

    /// The obstacles present at `t` whose bounding box comes within `range` of `origin`, nearest first.
    fn candidates(&self, origin: Point, range: Real, t: Real) -> Vec<Candidate<'_>> {
        let env = AABB::from_corners(
            [origin.x - range, origin.y - range],
            [origin.x + range, origin.y + range],
        );
        let mut out = Vec::new();
        for shape in self.standing_in(env, t) {
            out.extend(candidate(origin, range, shape, Vector::zeros()));
        }
        for m in &self.movers {
            if let Some(v) = m.offset_at(t) {
                out.extend(candidate(origin, range, &m.shape, v));
            }
        }
        out.sort_by(|a, b| a.near.total_cmp(&b.near));
        out
    }
}

/// `shape` moved by `offset` as a candidate, when its bounding box comes within `range` of `origin`.
fn candidate(origin: Point, range: Real, shape: &PlacedShape, offset: Vector) -> Option<Candidate<'_>> {
    let a = shape.aabb();
    let (lo, hi) = (a.mins + offset, a.maxs + offset);
    let near = point_box_distance(origin, lo, hi);
    (near <= range).then_some(Candidate {
        shape,
        offset,
        near,
        lo,
        hi,
    })
}

/// The beams (of `n` over a full turn, beam `k` at angle `2 pi k / n`) that may meet the box `lo`-`hi`, as
/// seen from `origin`: every beam when the box holds the origin, else the beams within the angles of its
/// corners, widened by one beam on each side.
fn beams_spanned(origin: Point, lo: Point, hi: Point, n: usize) -> impl Iterator<Item = usize> {
    let all = (0i64, n as i64 - 1);
    let (first, last) = if point_box_distance(origin, lo, hi) <= 0.0 {
        all
    } else {
        let c = point((lo.x + hi.x) / 2.0, (lo.y + hi.y) / 2.0);
        let mid = (c.y - origin.y).atan2(c.x - origin.x);
        let (mut a0, mut a1) = (0.0, 0.0);
        for q in [lo, point(hi.x, lo.y), hi, point(lo.x, hi.y)] {
            let mut d = (q.y - origin.y).atan2(q.x - origin.x) - mid;
            if d > PI {
                d -= TAU;
            } else if d < -PI {
                d += TAU;
            }
            a0 = d.min(a0);
            a1 = d.max(a1);
        }
        let per = n as Real / TAU;
        let first = ((mid + a0) * per).floor() as i64 - 1;
        let last = ((mid + a1) * per).ceil() as i64 + 1;
        if last - first + 1 >= n as i64 {
            all
        } else {
            (first, last)
        }
    };
    (first..=last).map(move |k| k.rem_euclid(n as i64) as usize)
}

#[cfg(test)]
mod tests {
    use super::super::tests::world;
    use super::*;
    use crate::world::{Obstacle, ObstacleSource, Presence, Route};
    use crate::Shape;
    use proptest::prelude::*;

    fn shape(kind: u8, x: Real, y: Real, s: Real) -> Shape {
        match kind % 3 {
            0 => Shape::Circle {
                center: point(x, y),
                radius: s / 2.0,
            },
            1 => Shape::Rect {
                min: point(x, y),
                max: point(x + s, y + s * 0.7),
            },
            _ => Shape::Polygon {
                points: vec![
                    point(x, y),
                    point(x + s, y),
                    point(x + s, y + s),
                    point(x + s / 2.0, y + s / 3.0),
                    point(x, y + s),
                ],
            },
        }
    }

    proptest! {
        /// Every beam of the fan equals the beam cast alone, with standing, transient and moving obstacles,
        /// including an origin inside an obstacle.
        #[test]
        fn fan_equals_single_beams(
            obs in prop::collection::vec((0u8..3, 1.0..38.0f64, 1.0..18.0f64, 0.2..4.0f64, 0u8..4), 0..40),
            ox in 0.5..39.5f64, oy in 0.5..19.5f64, t in 0.0..30.0f64,
            rays in prop::sample::select(vec![8usize, 90, 360, 1000]), range in 1.0..45.0f64,
        ) {
            let obstacles = obs.iter().map(|&(kind, x, y, s, extra)| {
                let mut o = Obstacle::fixed(shape(kind, x, y, s), false, ObstacleSource::Generated);
                if extra == 1 {
                    o.present = Some(Presence { from: 10.0, until: Some(20.0) });
                } else if extra == 2 {
                    o.route = Some(Route { points: vec![o.anchor(), point(20.0, 10.0)], speed: 1.0 });
                }
                o
            }).collect();
            let truth = TrueWorld::new(&world(obstacles));
            let laser = crate::Laser::new(rays as u32, range, 0.0);
            let o = point(ox, oy);
            let mut fan = Vec::new();
            truth.cast_fan(o, laser.directions(), range, t, &mut fan);
            for (k, &d) in laser.directions().iter().enumerate() {
                prop_assert_eq!(fan[k], truth.cast_ray(o, d, range, t), "beam {}", k);
            }
        }
    }
}
