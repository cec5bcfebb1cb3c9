//! Eq. (1) segment costs with early exit: the hot path of growth and post-processing.
//!
//! Choose-parent, rewiring, links and path local searches only need a segment's cost when it is below a bound
//! (the best found so far). [`segment_cost_below`] sums the cost samples in the same order and with the same
//! arithmetic as [`tpp_geom::cost::segment_cost_with`], so when it returns a value that value is bit-identical
//! to [`tpp_geom::CostSpace::segment_cost`] (a unit test holds it to that); it stops sampling as soon as the partial sum
//! proves the cost is at least the bound. Sample costs are never negative, so the partial sum only grows.

use tpp_geom::cost::{sample_count, state_cost_from_clearance};
use tpp_geom::math::canonical_order;
use tpp_geom::{CostParams, Point, Real};

/// The eq. (1) cost of the segment `a`-`b` under the clearance `clearance` when it is below `limit`, else
/// `+inf` (possibly without sampling the whole segment).
#[inline]
pub fn segment_cost_below_with(
    a: Point,
    b: Point,
    params: &CostParams,
    limit: Real,
    mut clearance: impl FnMut(Point) -> Real,
) -> Real {
    let (p, q) = canonical_order(a, b);
    let d = q - p;
    let length = d.norm();
    if length == 0.0 {
        return if 0.0 < limit { 0.0 } else { Real::INFINITY };
    }
    if limit.is_nan() || length * params.w_b >= limit {
        return Real::INFINITY;
    }
    let n = sample_count(length, params.resolution);
    let inv_n = 1.0 / n as Real;
    let mut sum = 0.0;
    if params.w_a != 0.0 {
        // cost < limit  <=>  sum < (limit / length - w_b) / (w_a * inv_n); a hair of slack keeps the exit
        // conservative under rounding (the final comparison below decides exactly).
        let sum_limit = (limit / length - params.w_b) / (params.w_a * inv_n) * (1.0 + 1e-12);
        for k in 0..n {
            let t = (k as Real + 0.5) * inv_n;
            sum += state_cost_from_clearance(clearance(p + d * t));
            if sum > sum_limit {
                return Real::INFINITY;
            }
        }
    }
    let cost = length * (params.w_a * inv_n * sum + params.w_b);
    if cost < limit {
        cost
    } else {
        Real::INFINITY
    }
}

/// [`segment_cost_below_with`] in a [`tpp_geom::CostSpace`].
#[inline]
pub fn segment_cost_below(space: &impl tpp_geom::CostSpace, a: Point, b: Point, limit: Real) -> Real {
    let params = space.cost_params();
    segment_cost_below_with(a, b, &params, limit, |q| space.clearance(q))
}

#[cfg(test)]
mod tests {
    use super::*;
    use tpp_geom::{point, Bounds, CostSpace, Shape, Space};

    #[test]
    fn bit_identical_below_the_limit_and_infinite_above() {
        let mut space = Space::new(
            Bounds::new(point(0.0, 0.0), point(20.0, 20.0)),
            0.3,
            CostParams::default(),
        );
        space.add_obstacle(&Shape::Circle {
            center: point(10.0, 10.0),
            radius: 2.0,
        });
        space.build_field(0.2);
        let fast = space.fast();
        let mut s = 11u64;
        let mut next = || {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (s >> 11) as Real / (1u64 << 53) as Real * 20.0
        };
        for _ in 0..2000 {
            let (a, b) = (point(next(), next()), point(next(), next()));
            let exact = fast.segment_cost(a, b);
            assert_eq!(
                segment_cost_below(&fast, a, b, Real::INFINITY).to_bits(),
                exact.to_bits()
            );
            if exact.is_finite() {
                assert_eq!(
                    segment_cost_below(&fast, a, b, exact * 1.0001).to_bits(),
                    exact.to_bits()
                );
                assert_eq!(segment_cost_below(&fast, a, b, exact), Real::INFINITY);
                assert_eq!(segment_cost_below(&fast, a, b, exact * 0.5), Real::INFINITY);
            }
        }
        assert_eq!(segment_cost_below(&fast, point(1.0, 1.0), point(1.0, 1.0), 1.0), 0.0);
    }
}
