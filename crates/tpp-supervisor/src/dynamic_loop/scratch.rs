//! The from-scratch baseline of local correction ([`crate::executive::ExecConfig::local_from_scratch`]): instead
//! of repairing `T_new`, a new single-tree T-RRT* ([`tpp_trrt::TrrtStar`]) grows from the hold to the move's
//! target in the temporary map, until the target is a vertex (or [`SCRATCH_MAX_ITERATIONS`] pass). The tree
//! path is handed over like a repaired one (the same quick shortcut and exact scoring follow), so a bench
//! can compare the two as a ratio measured in one run (`cargo xtask realtime`).

use rand::SeedableRng;
use tpp_geom::{Point, Space};
use tpp_trrt::{ChaCha8Rng, Config, TrrtStar};

/// The most iterations a from-scratch correction grows before it gives up (no path).
pub const SCRATCH_MAX_ITERATIONS: u64 = 200_000;

/// Grows a T-RRT* from `q` to `goal` in `space` (its clearance field for the search), seeded with `seed`,
/// until the goal is reached; returns the tree path (`q` first) and the iterations run (its work in units),
/// or `None` for the path when the goal was not reached within `max_iterations` or either end is not free.
/// The baseline's cap is [`SCRATCH_MAX_ITERATIONS`]; a correction also grows a short one when `T_new`
/// offers no detour (`super::QUICK_GROWTH_ITERATIONS`).
pub(crate) fn grow_from_scratch(
    config: Config,
    space: &Space,
    q: Point,
    goal: Point,
    seed: u64,
    max_iterations: u64,
) -> (Option<Vec<Point>>, u64) {
    let fast = space.fast();
    let Ok(mut planner) = TrrtStar::new(config, q, goal, &fast) else {
        return (None, 0);
    };
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    while planner.best_cost().is_none() && planner.iterations() < max_iterations {
        planner.step(&fast, &mut rng);
    }
    (planner.tree_path(), planner.iterations())
}

#[cfg(test)]
mod tests {
    use super::*;
    use tpp_geom::{point, Bounds, CostParams, Shape};

    #[test]
    fn grows_around_a_wall() {
        let mut space = Space::new(
            Bounds::new(point(0.0, 0.0), point(20.0, 20.0)),
            0.3,
            CostParams::default(),
        );
        space.add_obstacle(&Shape::Rect {
            min: point(9.0, 0.0),
            max: point(11.0, 15.0),
        });
        let (q, goal) = (point(2.0, 2.0), point(18.0, 2.0));
        let (path, work) = grow_from_scratch(Config::for_space(&space), &space, q, goal, 7, SCRATCH_MAX_ITERATIONS);
        let path = path.expect("a way round the wall");
        assert_eq!(path.first(), Some(&q));
        assert_eq!(path.last(), Some(&goal));
        assert!(path.windows(2).all(|w| space.segment_valid(w[0], w[1])));
        assert!(work > 0);
        // The same seed grows the same tree.
        assert_eq!(
            grow_from_scratch(Config::for_space(&space), &space, q, goal, 7, SCRATCH_MAX_ITERATIONS).0,
            Some(path)
        );
    }

    #[test]
    fn a_goal_inside_an_obstacle_has_no_path() {
        let mut space = Space::new(
            Bounds::new(point(0.0, 0.0), point(10.0, 10.0)),
            0.3,
            CostParams::default(),
        );
        space.add_obstacle(&Shape::Rect {
            min: point(7.0, 7.0),
            max: point(9.0, 9.0),
        });
        let (path, _) = grow_from_scratch(
            Config::for_space(&space),
            &space,
            point(1.0, 1.0),
            point(8.0, 8.0),
            1,
            500,
        );
        assert!(path.is_none());
    }
}
