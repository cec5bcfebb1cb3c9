//! The bounded eq. (1) form moved to `tpp_geom::cost`: this property test holds it bit for bit to the early-exit
//! copy `tpp_trrt::cost` used to carry, on random segments, weights, clearance fields and bounds.

use proptest::prelude::*;
use tpp_geom::{point, CostParams, Point, Real};

/// A smooth clearance field with an obstacle-like dip below zero, so some samples are blocked.
fn clearance(shift: Real, q: Point) -> Real {
    0.05 + (q.x * 0.37 + shift).sin().abs() + 0.02 * q.y - if (q - point(5.0, 5.0)).norm() < 0.7 { 2.0 } else { 0.0 }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    #[test]
    fn geom_bounded_form_equals_the_trrt_copy(
        ax in -1.0..12.0f64, ay in -1.0..12.0f64, bx in -1.0..12.0f64, by in -1.0..12.0f64,
        w_a in prop_oneof![Just(0.0), 0.01..5.0f64], w_b in 0.0..2.0f64, resolution in 0.05..1.5f64,
        shift in 0.0..3.0f64, ratio in prop_oneof![Just(Real::INFINITY), Just(1.0), 0.0..2.0f64],
    ) {
        let params = CostParams { w_a, w_b, resolution };
        let (a, b) = (point(ax, ay), point(bx, by));
        let exact = tpp_geom::cost::segment_cost_with(a, b, &params, |q| clearance(shift, q));
        let limit = if exact.is_finite() { exact * ratio } else { ratio };
        let ours = tpp_geom::cost::segment_cost_below_with(a, b, &params, limit, |q| clearance(shift, q));
        let copy = tpp_trrt::cost::segment_cost_below_with(a, b, &params, limit, |q| clearance(shift, q));
        prop_assert_eq!(ours.to_bits(), copy.to_bits());
        let unbounded = tpp_geom::cost::segment_cost_below_with(a, b, &params, Real::INFINITY, |q| clearance(shift, q));
        prop_assert_eq!(unbounded.to_bits(), exact.to_bits());
    }
}
