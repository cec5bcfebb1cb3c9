//! [`NearestCache`]: exact obstacle distances along a run of nearby points (the samples of eq. (1) along a
//! path) with one R-tree query per stretch instead of one per sample.
//!
//! At an anchor `q` whose nearest obstacle is `d1` away, the cache keeps every obstacle within `d1 + 2 rho`
//! of `q`, `rho = max(1 m, d1)`. For a point `p` within `rho` of `q`, its nearest obstacle `O*` is at most
//! `d1 + rho` from `p` (the anchor's nearest is), hence at most `d1 + 2 rho` from `q` (distance is
//! 1-Lipschitz): it is among the kept ones, and the minimum of their distances to `p` is the value the
//! R-tree query would return, bit for bit (both are the nearest shape's `distance_to_point`). Along a
//! 2,000 km path past one obstacle this turns millions of queries into a handful (the hostile catalogue's
//! case, issue 24); in a cluttered world one query serves the samples of a few metres.

use std::sync::Arc;

use super::Space;
use crate::math::{Point, Real};
use crate::shape::PlacedShape;

/// Least reuse radius, metres.
const REUSE_MIN: Real = 1.0;

/// See the module docs.
pub(crate) struct NearestCache<'s> {
    space: &'s Space,
    anchor: Point,
    /// Points within this of `anchor` are answered from `kept`; negative before the first query.
    reuse: Real,
    kept: Vec<Arc<PlacedShape>>,
}

impl<'s> NearestCache<'s> {
    /// An empty cache over `space`'s obstacles.
    pub(crate) fn new(space: &'s Space) -> Self {
        Self {
            space,
            anchor: crate::math::point(0.0, 0.0),
            reuse: -1.0,
            kept: Vec::new(),
        }
    }

    /// [`Space::obstacle_distance`] of `q`, exactly.
    pub(crate) fn obstacle_distance(&mut self, q: Point) -> Real {
        if (q - self.anchor).norm() <= self.reuse {
            return self
                .kept
                .iter()
                .map(|s| s.distance_to_point(q))
                .fold(Real::INFINITY, Real::min);
        }
        let d1 = self.space.obstacle_distance(q);
        self.anchor = q;
        self.kept.clear();
        if !d1.is_finite() {
            // No obstacle at all: every point answers +inf.
            self.reuse = Real::INFINITY;
            return d1;
        }
        let rho = d1.max(REUSE_MIN);
        // Shaded up against rounding: keeping one more obstacle never changes a minimum.
        let reach = (d1 + 2.0 * rho) * (1.0 + 1e-9) + 1e-9;
        self.kept.extend(
            (self.space.index)
                .locate_within_distance([q.x, q.y], reach * reach)
                .map(|e| Arc::clone(&e.shape)),
        );
        self.reuse = rho;
        d1
    }
    /// [`Space::clearance`] of `q`, exactly.
    pub(crate) fn clearance(&mut self, q: Point) -> Real {
        self.space.bounds.wall_distance(q).min(self.obstacle_distance(q)) - self.space.radius
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::point;
    use crate::shape::Shape;
    use crate::world::{Bounds, CostParams};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn cached_distances_are_the_queries_bit_for_bit() {
        let mut space = Space::new(
            Bounds::new(point(0.0, 0.0), point(60.0, 60.0)),
            0.4,
            CostParams::default(),
        );
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for _ in 0..80 {
            let c = point(rng.random_range(2.0..58.0), rng.random_range(2.0..58.0));
            space.add_obstacle(&Shape::Circle {
                center: c,
                radius: rng.random_range(0.1..2.0),
            });
            let m = point(c.x + 3.0, c.y + 1.0);
            space.add_obstacle(&Shape::Rect {
                min: m,
                max: point(m.x + rng.random_range(0.1..3.0), m.y + rng.random_range(0.1..3.0)),
            });
        }
        let mut cache = NearestCache::new(&space);
        let mut q = point(30.0, 30.0);
        let mut hits = 0;
        for _ in 0..20_000 {
            q = point(
                (q.x + rng.random_range(-0.4..0.4)).clamp(0.0, 60.0),
                (q.y + rng.random_range(-0.4..0.4)).clamp(0.0, 60.0),
            );
            if (q - cache.anchor).norm() <= cache.reuse {
                hits += 1;
            }
            assert_eq!(
                cache.obstacle_distance(q).to_bits(),
                space.obstacle_distance(q).to_bits(),
                "{q:?}"
            );
            assert_eq!(cache.clearance(q).to_bits(), space.clearance(q).to_bits());
        }
        assert!(hits > 1000, "the cache answers some points itself: {hits}");
        let empty = Space::new(
            Bounds::new(point(0.0, 0.0), point(5.0, 5.0)),
            0.1,
            CostParams::default(),
        );
        assert_eq!(
            NearestCache::new(&empty).obstacle_distance(point(1.0, 1.0)),
            Real::INFINITY
        );
    }
}
