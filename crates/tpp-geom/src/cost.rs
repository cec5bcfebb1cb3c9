//! The path cost of eq. (1), made additive, exactly as `CONTRACTS.md` section 1 fixes it.
//!
//! For a segment `a`-`b` of length `l`, `n = max(1, ceil(l / resolution))` and
//!
//! ```text
//! cost = l * (w_a / n * sum_{k=1..n} c(a + (k - 0.5)/n * (b - a)) + w_b),    c(q) = 1 / delta(q)^2
//! ```
//!
//! with `c = +inf` where `delta <= 0`. A path costs the sum of its segments, so tree costs add up edge by edge,
//! and the midpoint samples make a segment cost the same in both directions: the sum runs over the endpoints
//! in a canonical order, so the result is bit-identical for `a`-`b` and `b`-`a`.
//!
//! The functions here take the clearance as a closure, so the same code scores with the exact clearance
//! (everything reported) and with a [`crate::ClearanceField`] (search).

use crate::math::{canonical_order, Point, Real};
use crate::space::CostSpace;
use crate::world::CostParams;

/// The state cost `c(q) = 1 / delta^2` for a clearance `delta`; `+inf` where `delta <= 0` (not free).
#[inline]
pub fn state_cost_from_clearance(delta: Real) -> Real {
    if delta > 0.0 {
        1.0 / (delta * delta)
    } else {
        Real::INFINITY
    }
}

/// Number of cost samples of a segment of length `length`: `max(1, ceil(length / resolution))`.
#[inline]
pub fn sample_count(length: Real, resolution: Real) -> usize {
    // Exactly the contract's rule, with no tolerance: an external checker computes the same float.
    let n = (length / resolution).ceil();
    if n >= 1.0 {
        n as usize
    } else {
        1
    }
}

/// Eq. (1) cost of the segment `a`-`b` under the clearance `clearance` (no continuous validity check: a
/// sample that is not free makes it `+inf`, but a segment that only grazes an obstacle between samples still
/// gets a finite value; pair it with a validity check).
///
/// This is [`segment_cost_below_with`] with no bound, so the two agree bit for bit.
#[inline]
pub fn segment_cost_with(a: Point, b: Point, params: &CostParams, clearance: impl FnMut(Point) -> Real) -> Real {
    segment_cost_below_with(a, b, params, Real::INFINITY, clearance)
}

/// The bounded form of eq. (1): the cost of the segment `a`-`b` when it is below `limit`, else `+inf`, possibly
/// without sampling the whole segment. The one integration loop of the workspace.
///
/// Choose-parent, rewiring, links and path shortcutting only need a cost when it beats the best found so far.
/// The samples are summed in one fixed order with one arithmetic, so a returned finite value is exactly the
/// unbounded cost; the loop stops as soon as the partial sum proves the cost is at least `limit` (sample costs
/// are never negative, so the partial sum only grows). A zero-length segment costs 0 when `0 < limit`.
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
        // conservative under rounding (the final comparison below decides exactly). With no bound the
        // threshold is +inf and the loop never exits early.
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

/// [`segment_cost_below_with`] under the clearance of a [`CostSpace`]: its eq. (1) segment cost when below
/// `limit`, else `+inf` (no validity check, as [`CostSpace::segment_cost`]).
#[inline]
pub fn segment_cost_below(space: &impl CostSpace, a: Point, b: Point, limit: Real) -> Real {
    let params = space.cost_params();
    segment_cost_below_with(a, b, &params, limit, |q| space.clearance(q))
}

/// Eq. (1) cost of a polyline: the sum of its segments' costs.
pub fn path_cost_with(path: &[Point], params: &CostParams, mut clearance: impl FnMut(Point) -> Real) -> Real {
    path.windows(2)
        .map(|w| segment_cost_with(w[0], w[1], params, &mut clearance))
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::point;

    #[test]
    fn sample_count_rule() {
        assert_eq!(sample_count(0.0, 0.5), 1);
        assert_eq!(sample_count(0.3, 0.5), 1);
        assert_eq!(sample_count(0.5, 0.5), 1);
        assert_eq!(sample_count(0.51, 0.5), 2);
        assert_eq!(sample_count(10.0, 0.5), 20);
        assert_eq!(sample_count(10.000000001, 0.5), 21);
    }

    #[test]
    fn constant_clearance_closed_form() {
        // delta = 2 everywhere: c = 1/4, cost = l * (w_a / 4 + w_b).
        let params = CostParams {
            w_a: 2.0,
            w_b: 0.5,
            resolution: 0.5,
        };
        let c = segment_cost_with(point(0.0, 0.0), point(3.0, 4.0), &params, |_| 2.0);
        assert!((c - 5.0 * (2.0 * 0.25 + 0.5)).abs() < 1e-12);
    }

    #[test]
    fn symmetric_bit_for_bit() {
        let params = CostParams::default();
        let f = |q: Point| 1.0 + (q.x * 0.37).sin().abs() + q.y * 0.01;
        let a = point(0.3, 7.1);
        let b = point(9.7, -2.2);
        assert_eq!(
            segment_cost_with(a, b, &params, f).to_bits(),
            segment_cost_with(b, a, &params, f).to_bits()
        );
    }

    #[test]
    fn blocked_sample_is_infinite() {
        let params = CostParams::default();
        let c = segment_cost_with(point(0.0, 0.0), point(2.0, 0.0), &params, |q| {
            if q.x > 1.0 {
                -1.0
            } else {
                1.0
            }
        });
        assert_eq!(c, Real::INFINITY);
    }
}
