//! Tests of the exact geometric queries of [`super::Space`].
use super::*;

#[test]
fn influence_region_holds_every_changed_point() {
    let mut space = Space::new(
        Bounds::new(point(0.0, 0.0), point(40.0, 30.0)),
        0.5,
        CostParams::default(),
    );
    space.add_obstacle(&Shape::Rect {
        min: point(5.0, 5.0),
        max: point(9.0, 8.0),
    });
    space.add_obstacle(&Shape::Circle {
        center: point(30.0, 20.0),
        radius: 3.0,
    });
    space.add_obstacle(&Shape::Rect {
        min: point(18.0, 0.0),
        max: point(19.0, 12.0),
    });
    space.build_field(0.25);
    let before = space.clone();
    let new = Shape::Circle {
        center: point(12.0, 20.0),
        radius: 1.0,
    };
    let (lo, hi) = space.influence_region(&new);
    space.add_obstacle(&new);
    let mut changed = 0;
    for j in 0..=300 {
        for i in 0..=400 {
            let p = point(i as Real * 0.1, j as Real * 0.1);
            let exact_changed = before.clearance(p) != space.clearance(p);
            let field_changed = before.fast_clearance(p) != space.fast_clearance(p);
            if exact_changed || field_changed {
                changed += 1;
                assert!(
                    p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y,
                    "{p} outside {lo} {hi}"
                );
            }
        }
    }
    assert!(changed > 100, "the test must see changes");
    assert!(hi.x - lo.x < 40.0, "the region is local, not the whole map");
}

#[test]
fn min_clearance_and_validity_agree() {
    let mut space = Space::new(
        Bounds::new(point(0.0, 0.0), point(20.0, 20.0)),
        0.5,
        CostParams::default(),
    );
    space.add_obstacle(&Shape::Rect {
        min: point(8.0, 8.0),
        max: point(12.0, 12.0),
    });
    // A segment parallel to the box's top at 1.5 m: clearance 1.0 along it.
    let (a, b) = (point(2.0, 13.5), point(18.0, 13.5));
    assert!((space.segment_min_clearance(a, b) - 1.0).abs() < 1e-12);
    assert!(space.segment_valid(a, b));
    // Grazing a corner between samples: both endpoints free, the middle is not.
    let (c, d) = (point(7.0, 13.0), point(13.0, 7.0));
    assert!(space.is_free(c) && space.is_free(d));
    assert!(!space.segment_valid(c, d));
    assert!(space.segment_min_clearance(c, d) < 0.0);
}

#[test]
fn clones_share_obstacles_until_one_changes_them() {
    let mut base = Space::new(
        Bounds::new(point(0.0, 0.0), point(20.0, 20.0)),
        0.5,
        CostParams::default(),
    );
    base.add_obstacle(&Shape::Rect {
        min: point(8.0, 8.0),
        max: point(12.0, 12.0),
    });
    base.build_field(0.5);
    let mut copy = base.without_field();
    assert!(copy.field().is_none() && base.field().is_some());
    assert!(Arc::ptr_eq(&base.index, &copy.index), "shared until changed");
    let q = point(4.0, 4.0);
    let before = base.clearance(q);
    assert_eq!(copy.clearance(q), before);
    copy.add_obstacle(&Shape::Circle {
        center: point(4.0, 5.0),
        radius: 0.5,
    });
    assert!(!Arc::ptr_eq(&base.index, &copy.index), "copied on write");
    assert!(copy.clearance(q) < before);
    assert_eq!(base.clearance(q), before, "the original keeps its obstacles");
    assert_eq!(base.obstacle_count(), 1);
    assert_eq!(copy.obstacle_count(), 2);
}
