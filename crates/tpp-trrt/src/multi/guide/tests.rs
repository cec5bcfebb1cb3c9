use rand::SeedableRng;
use tpp_geom::{Bounds, CostParams, Shape, Space};

use super::*;
use crate::{Config, LandmarkId};

/// A 40 x 30 m hall with four landmarks and a 6 x 6 m room in its corner whose only door is 1.4 m wide
/// (the robot's radius is 0.3 m), the fifth landmark inside.
fn room_in_corner() -> (Space, Vec<Point>) {
    let mut space = Space::new(
        Bounds::new(point(0.0, 0.0), point(40.0, 30.0)),
        0.3,
        CostParams::default(),
    );
    // East wall of the room, and its north wall with the door at its west end.
    space.add_obstacle(&Shape::Rect {
        min: point(6.0, 0.0),
        max: point(6.3, 6.3),
    });
    space.add_obstacle(&Shape::Rect {
        min: point(1.4, 6.0),
        max: point(6.0, 6.3),
    });
    let landmarks = vec![
        point(3.5, 2.5),
        point(20.0, 15.0),
        point(35.0, 5.0),
        point(35.0, 25.0),
        point(10.0, 25.0),
    ];
    (space, landmarks)
}

fn planner(guide_bias: Real) -> (MultiTree, Space) {
    let (space, landmarks) = room_in_corner();
    let mut config = Config::for_space(&space);
    config.guide_bias = guide_bias;
    (MultiTree::new(config, &landmarks, &space).unwrap(), space)
}

/// Iterations until every tree is joined, at most `cap`.
fn iterations_to_connect(mut forest: MultiTree, space: &Space, seed: u64, cap: u64) -> u64 {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    while !forest.is_connected() && forest.iterations() < cap {
        forest.step(space, &mut rng);
    }
    forest.iterations()
}

/// The walled-in tree's guide starts at its root's node, runs over free nodes one lattice step apart,
/// through the door, and ends where another component's tree has a vertex; the joined trees have none.
#[test]
fn an_isolated_tree_is_guided_through_its_door() {
    let (mut forest, space) = planner(0.5);
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut checked = false;
    while !forest.is_connected() && forest.iterations() < 200_000 {
        forest.step(&space, &mut rng);
        if forest.iterations() % GUIDE_PERIOD != 0 || forest.guide(LandmarkId::from_index(0)).is_empty() {
            continue;
        }
        let guide = forest.guide(LandmarkId::from_index(0)).to_vec();
        let h = forest.guide_grid.as_ref().unwrap().spacing;
        assert!((guide[0] - forest.landmark(LandmarkId::from_index(0))).norm() <= h);
        for w in guide.windows(2) {
            assert!(((w[1] - w[0]).norm() - h).abs() < 1e-9, "{w:?}");
        }
        assert!(guide[1..].iter().all(|&q| space.clearance(q) > 0.0));
        assert!(guide.iter().any(|q| q.y > 6.3), "the route leaves the room");
        assert!(
            guide.iter().any(|q| q.x < 1.4 && (6.0..=6.3).contains(&q.y)),
            "the route goes through the door"
        );
        let end = *guide.last().unwrap();
        let near_other = (1..5).any(|t| {
            let tree = forest.tree(LandmarkId::from_index(t));
            tree.ids().any(|v| (tree.point(v) - end).norm() <= h)
        });
        assert!(near_other, "the route ends at another component's vertex");
        for t in 1..5 {
            assert!(forest.guide(LandmarkId::from_index(t)).is_empty());
        }
        checked = true;
    }
    assert!(checked, "the walled-in tree never had a guide");
    assert!(forest.is_connected());
    forest.refresh_guides(&space);
    assert!((0..5).all(|t| forest.guide(LandmarkId::from_index(t)).is_empty()));
}

/// Guided, the walled-in tree joins the others in fewer iterations, summed over six seeds.
#[test]
fn guides_join_a_walled_in_tree_sooner() {
    let (mut guided, mut plain) = (0, 0);
    for seed in 1..=6 {
        let (forest, space) = planner(0.5);
        guided += iterations_to_connect(forest, &space, seed, 400_000);
        let (forest, space) = planner(0.0);
        plain += iterations_to_connect(forest, &space, seed, 400_000);
    }
    assert!(guided < plain, "guided {guided}, plain {plain}");
}

/// A changed space drops the guides, and a bias outside [0, 1] is refused.
#[test]
fn guides_go_with_a_changed_space_and_the_bias_is_checked() {
    let (mut forest, mut space) = planner(0.5);
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    while forest.guide(LandmarkId::from_index(0)).is_empty() && forest.iterations() < 100_000 {
        forest.step(&space, &mut rng);
    }
    assert!(!forest.guide(LandmarkId::from_index(0)).is_empty());
    space.add_obstacle(&Shape::Circle {
        center: point(30.0, 15.0),
        radius: 1.0,
    });
    let exact = space.clone();
    forest.space_changed(&space, &exact);
    assert!(forest.guide(LandmarkId::from_index(0)).is_empty());
    let mut config = Config::for_space(&space);
    config.guide_bias = 1.5;
    assert!(config.validate().is_err());
}
