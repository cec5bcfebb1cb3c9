//! The tiled, parallel build of `ClearanceField` (`tpp_geom::field`): every node holds the exact clearance
//! `Space::clearance` gives there, bit for bit, on random maps of every shape kind, sparse and dense, at
//! spacings that cut tiles at the far edges, and on one thread as on several.

use proptest::prelude::*;
use tpp_geom::{point, Bounds, ClearanceField, CostParams, Real, Shape, Space};

/// One obstacle of kind `kind % 3` at (`x`, `y`), size `s`.
fn shape(kind: u8, x: Real, y: Real, s: Real) -> Shape {
    match kind % 3 {
        0 => Shape::Circle {
            center: point(x, y),
            radius: s / 2.0,
        },
        1 => Shape::Rect {
            min: point(x, y),
            max: point(x + s, y + 0.3 * s),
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

fn assert_exact(space: &Space, field: &ClearanceField) -> Result<(), TestCaseError> {
    let (nx, ny) = field.dims();
    let h = field.spacing();
    let origin = space.bounds().min;
    for j in 0..ny {
        for i in 0..nx {
            let p = point(origin.x + i as Real * h, origin.y + j as Real * h);
            prop_assert_eq!(
                field.node_value(i, j).to_bits(),
                space.clearance(p).to_bits(),
                "node ({}, {})",
                i,
                j
            );
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn every_node_is_the_exact_clearance(
        obstacles in prop::collection::vec((0u8..3, 0.0..37.0f64, 0.0..21.0f64, 0.1..6.0f64), 0..60),
        width in 5.0..40.0f64, height in 5.0..24.0f64, spacing in 0.07..0.9f64, radius in 0.05..0.8f64,
    ) {
        let mut space = Space::new(Bounds::new(point(0.0, 0.0), point(width, height)), radius, CostParams::default());
        for &(kind, x, y, s) in &obstacles {
            space.add_obstacle(&shape(kind, x, y, s));
        }
        let field = ClearanceField::build(&space, spacing);
        assert_exact(&space, &field)?;
        let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
        let serial = one.install(|| ClearanceField::build(&space, spacing));
        let (nx, ny) = field.dims();
        for j in 0..ny {
            for i in 0..nx {
                prop_assert_eq!(serial.node_value(i, j).to_bits(), field.node_value(i, j).to_bits());
            }
        }
    }
}
