//! Tests of the shapes: polygon checks, closed forms against parry's generic queries.

use super::*;

#[test]
fn polygon_checks() {
    let tri = vec![point(0.0, 0.0), point(1.0, 0.0), point(0.0, 1.0)];
    assert_eq!(check_polygon(&tri), Ok(()));
    assert_eq!(check_polygon(&tri[..2]), Err(PolygonDefect::TooFewPoints));
    let bowtie = vec![point(0.0, 0.0), point(1.0, 1.0), point(1.0, 0.0), point(0.0, 1.0)];
    assert!(matches!(
        check_polygon(&bowtie),
        Err(PolygonDefect::SelfIntersecting(..))
    ));
    let flat = vec![point(0.0, 0.0), point(1.0, 0.0), point(2.0, 0.0)];
    assert_eq!(check_polygon(&flat), Err(PolygonDefect::ZeroArea));
    let rep = vec![point(0.0, 0.0), point(0.0, 0.0), point(2.0, 0.0), point(1.0, 1.0)];
    assert_eq!(check_polygon(&rep), Err(PolygonDefect::RepeatedPoint(0)));
}

#[test]
fn concave_polygon_is_triangulated_and_solid() {
    // An L shape, clockwise.
    let l = vec![
        point(0.0, 0.0),
        point(0.0, 2.0),
        point(1.0, 2.0),
        point(1.0, 1.0),
        point(2.0, 1.0),
        point(2.0, 0.0),
    ];
    assert_eq!(check_polygon(&l), Ok(()));
    let tris = triangulate(&l);
    let area: Real = tris.iter().map(|t| signed_area(t)).sum();
    assert!((area - 3.0).abs() < 1e-12);
    let s = PlacedShape::new(&Shape::Polygon { points: l });
    assert_eq!(s.distance_to_point(point(0.5, 0.5)), 0.0);
    assert_eq!(s.distance_to_point(point(1.5, 0.5)), 0.0);
    assert!((s.cast_ray(point(1.5, 3.0), Vector::new(0.0, -1.0), 10.0).unwrap() - 2.0).abs() < 1e-12);
    assert!((s.cast_ray(point(0.5, 3.0), Vector::new(0.0, -1.0), 10.0).unwrap() - 1.0).abs() < 1e-12);
    assert!((s.distance_to_point(point(1.5, 1.5)) - 0.5).abs() < 1e-12);
    assert!((s.distance_to_point(point(1.6, 1.9)) - 0.6).abs() < 1e-12);
    // A segment in the notch misses the L.
    assert!((s.distance_to_segment(point(1.5, 1.5), point(3.0, 3.0)) - 0.5).abs() < 1e-12);
    assert_eq!(s.distance_to_segment(point(-1.0, 0.5), point(3.0, 0.5)), 0.0);
}

#[test]
fn closed_forms_agree_with_parry() {
    let shapes = [
        Shape::Rect {
            min: point(1.0, 1.0),
            max: point(3.0, 2.0),
        },
        Shape::Circle {
            center: point(5.0, 5.0),
            radius: 1.5,
        },
        Shape::Polygon {
            points: vec![point(0.0, 5.0), point(2.0, 4.0), point(3.0, 7.0), point(1.0, 6.0)],
        },
    ];
    let mut state = 12345u64;
    let mut next = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((state >> 11) as f64 / (1u64 << 53) as f64) * 10.0 - 1.0
    };
    for shape in &shapes {
        let s = PlacedShape::new(shape);
        for _ in 0..500 {
            let a = point(next(), next());
            let b = point(next(), next());
            let ours = s.distance_to_segment(a, b);
            let theirs = s.distance_to_segment_parry(a, b);
            assert!((ours - theirs).abs() < 1e-7, "{shape:?} {a} {b}: {ours} vs {theirs}");
            let p = point(next(), next());
            let ours = s.distance_to_point(p);
            let theirs = parry2d_f64::query::PointQuery::distance_to_point(&**s.parry_shape(), &s.position, &p, true);
            assert!((ours - theirs).abs() < 1e-9);
            let dir = (b - a).try_normalize(1e-12).unwrap_or(Vector::x());
            let (ours, theirs) = (s.cast_ray(a, dir, 6.0), s.cast_ray_parry(a, dir, 6.0));
            match (ours, theirs) {
                (Some(x), Some(y)) => assert!((x - y).abs() < 1e-9, "{shape:?} ray {a} {dir}: {x} vs {y}"),
                (None, None) => {}
                // Only a graze within rounding of the boundary, or a hit at the range, may differ.
                (Some(x), None) | (None, Some(x)) => assert!(
                    s.distance_to_point(a + dir * x) < 1e-9 || (x - 6.0).abs() < 1e-9,
                    "{shape:?} ray {a} {dir}: {ours:?} vs {theirs:?}"
                ),
            }
        }
    }
}

#[test]
fn ray_cast_hits_box_face() {
    let s = PlacedShape::new(&Shape::Rect {
        min: point(5.0, -1.0),
        max: point(6.0, 1.0),
    });
    let hit = s.cast_ray(point(0.0, 0.0), Vector::new(1.0, 0.0), 30.0);
    assert!((hit.unwrap() - 5.0).abs() < 1e-12);
    assert_eq!(s.cast_ray(point(0.0, 0.0), Vector::new(-1.0, 0.0), 30.0), None);
}
