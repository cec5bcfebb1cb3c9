//! The bounded eq. (1) form, `tpp_geom::cost::segment_cost_below_with`, against the unbounded cost: below the
//! bound it returns exactly the cost (bit for bit), at or above it `+inf`. The planners' choose-parent, rewiring,
//! links and shortcutting rely on this to report costs identical to `CostSpace::segment_cost`.
//!
//! (It replaced an early-exit copy in `tpp-trrt`; the property test that proved the two equal bit for bit on
//! 2000 random cases is in the history of `crates/tpp-trrt/tests/bounded_cost.rs`.)

use proptest::prelude::*;
use tpp_geom::cost::{segment_cost_below, segment_cost_below_with, segment_cost_with};
use tpp_geom::{point, Bounds, CostParams, CostSpace, Point, Real, Shape, Space};

/// A smooth clearance field with an obstacle-like dip below zero, so some samples are blocked.
fn clearance(shift: Real, q: Point) -> Real {
    let dip = if (q - point(5.0, 5.0)).norm() < 0.7 { 2.0 } else { 0.0 };
    0.05 + (q.x * 0.37 + shift).sin().abs() + 0.02 * q.y - dip
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    #[test]
    fn bounded_is_the_cost_below_the_bound_and_infinite_above(
        ax in -1.0..12.0f64, ay in -1.0..12.0f64, bx in -1.0..12.0f64, by in -1.0..12.0f64,
        w_a in prop_oneof![Just(0.0), 0.01..5.0f64], w_b in 0.0..2.0f64, resolution in 0.05..1.5f64,
        shift in 0.0..3.0f64, ratio in prop_oneof![Just(Real::INFINITY), Just(1.0), 0.0..2.0f64],
    ) {
        let params = CostParams { w_a, w_b, resolution };
        let (a, b) = (point(ax, ay), point(bx, by));
        let exact = segment_cost_with(a, b, &params, |q| clearance(shift, q));
        let limit = if exact.is_finite() { exact * ratio } else { ratio };
        let bounded = segment_cost_below_with(a, b, &params, limit, |q| clearance(shift, q));
        let expected = if exact < limit { exact } else { Real::INFINITY };
        prop_assert_eq!(bounded.to_bits(), expected.to_bits());
        let reversed = segment_cost_below_with(b, a, &params, limit, |q| clearance(shift, q));
        prop_assert_eq!(reversed.to_bits(), bounded.to_bits());
    }
}

#[test]
fn bit_identical_to_the_space_cost_in_a_clearance_field() {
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
