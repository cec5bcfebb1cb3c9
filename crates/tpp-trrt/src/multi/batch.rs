//! Work on a [`MultiTree`] against a wall-clock deadline: the post-processing of chosen pairs side by side on
//! rayon's pool, each bounded by the deadline (growth until an instant is [`crate::Planner::run_until`]).
//!
//! Post-processing a pair is a pure function of its raw tree path and the exact space, so running pairs in
//! parallel gives the same paths as one loop; without a deadline the result is deterministic. A pair whose
//! post-processing the deadline cut short keeps the (valid, never dearer) partial result, and is taken up
//! again by the next call.

use std::time::Instant;

use rayon::prelude::*;
use tpp_geom::{Point, Real, Space, Termination};

use super::pairs::LandmarkId;
use super::MultiTree;
use crate::path::{optimize_path_until, PlannedPath};

impl MultiTree {
    /// The post-processed path of pair `(a, b)` as it stands, oriented from `a` to `b`, without doing any
    /// work: `None` when the pair was never post-processed. It may be older than the pair's search cost.
    pub fn processed_path(&self, a: LandmarkId, b: LandmarkId) -> Option<PlannedPath> {
        let mut path = self.pairs[self.pair_slot(a, b)].path.clone()?;
        if a.index() > b.index() {
            path.points.reverse();
        }
        Some(path)
    }

    /// True when pair `(a, b)` has a post-processed path that is up to date with its search cost (the
    /// rule of [`MultiTree::best_paths`]): asking for it again does no work.
    pub fn path_is_current(&mut self, a: LandmarkId, b: LandmarkId) -> bool {
        self.refresh();
        self.slot_current(self.pair_slot(a, b))
    }

    /// [`MultiTree::path_is_current`] of each of `pairs`, after one refresh (asking pair by pair refreshes
    /// every pair each time). Panics when a pair is `(a, a)` or out of range.
    pub fn paths_current(&mut self, pairs: &[(LandmarkId, LandmarkId)]) -> Vec<bool> {
        self.refresh();
        pairs
            .iter()
            .map(|&(a, b)| self.slot_current(self.pair_slot(a, b)))
            .collect()
    }

    /// The best paths of `pairs` (each oriented from its first landmark to its second), as
    /// [`MultiTree::best_path`] gives them, post-processed side by side on rayon's pool. With a `deadline`,
    /// no post-processing starts after it and each stops at it; a pair cut short keeps its partial (valid,
    /// never dearer) result and is post-processed again by a later call. Panics when a pair is `(a, a)` or
    /// out of range.
    pub fn best_paths_of(
        &mut self,
        pairs: &[(LandmarkId, LandmarkId)],
        exact: &Space,
        deadline: Option<Instant>,
    ) -> Vec<Option<PlannedPath>> {
        self.refresh();
        let mut jobs: Vec<(usize, Real, Vec<Point>)> = Vec::new();
        for &(a, b) in pairs {
            let s = self.pair_slot(a, b);
            if self.slot_current(s) || jobs.iter().any(|j| j.0 == s) {
                continue;
            }
            if let Some(raw) = self.start_path(s) {
                jobs.push((s, raw.cost, raw.points));
            }
        }
        let config = &self.config.path;
        let done: Vec<(Option<PlannedPath>, bool)> = jobs
            .par_iter()
            .map(|(_, _, raw)| {
                if Termination::is_past(deadline) {
                    return (None, false);
                }
                let points = optimize_path_until(raw, exact, config, deadline);
                let finished = !Termination::is_past(deadline);
                (PlannedPath::score(points, exact), finished)
            })
            .collect();
        for ((s, search_cost, _), (candidate, finished)) in jobs.iter().zip(done) {
            let p = &mut self.pairs[*s];
            if finished {
                p.path_search_cost = *search_cost;
            }
            if let Some(c) = candidate {
                if p.path.as_ref().is_none_or(|old| c.cost < old.cost) {
                    p.path = Some(c);
                }
            }
        }
        pairs.iter().map(|&(a, b)| self.processed_path(a, b)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{ChaCha8Rng, Config, Planner};
    use rand::SeedableRng;
    use tpp_geom::{point, Bounds, CostParams, Shape};

    fn planner() -> (MultiTree, Space) {
        let mut space = Space::new(
            Bounds::new(point(0.0, 0.0), point(30.0, 20.0)),
            0.3,
            CostParams::default(),
        );
        space.add_obstacle(&Shape::Circle {
            center: point(15.0, 10.0),
            radius: 4.0,
        });
        let landmarks = [point(2.0, 2.0), point(28.0, 18.0), point(2.0, 18.0), point(28.0, 2.0)];
        let mut planner = MultiTree::new(Config::for_space(&space), &landmarks, &space).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        planner.run_iterations(4000, &space, &mut rng);
        (planner, space)
    }

    #[test]
    fn batch_paths_are_the_one_by_one_paths() {
        let (mut a, space) = planner();
        let mut b = a.clone();
        let l = LandmarkId::from_index;
        let pairs = [(l(0), l(1)), (l(3), l(2)), (l(1), l(2)), (l(0), l(3))];
        let batch = a.best_paths_of(&pairs, &space, None);
        for (&(x, y), got) in pairs.iter().zip(&batch) {
            let one = b.best_path(x, y, &space);
            assert_eq!(got, &one, "pair ({x}, {y})");
            let got = got.as_ref().expect("connected after 4000 iterations");
            assert_eq!(got.points[0], a.landmark(x));
            assert!(a.path_is_current(x, y));
        }
    }

    #[test]
    fn a_passed_deadline_does_no_post_processing() {
        let (mut a, space) = planner();
        let l = LandmarkId::from_index;
        let out = a.best_paths_of(&[(l(0), l(1))], &space, Some(Instant::now()));
        assert_eq!(out, vec![None]);
        assert!(!a.path_is_current(l(0), l(1)));
    }
}
