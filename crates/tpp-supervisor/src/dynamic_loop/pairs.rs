//! The pair paths a global re-plan hands the task planner.
//!
//! The trees' pairs after a repair ([`crate::base::PathLayer::kept_pair_paths`]) are what the repaired trees
//! still connect. On a large world grown for a short budget the trees are sparse, and a few sensed
//! rectangles across the only branch of a landmark's tree near its root orphan all of its links: every pair
//! of that landmark is lost, though a valid way may still be known. When the landmark is the goal, the task
//! planner then serves nothing (no route can end there) and the robot gives up the mission (the generated
//! structured 300 m dynamic world, seed 2, did not complete for this). Two sources of valid paths are kept:
//!
//! - a pair's path before the re-plan, when it is still valid in the new map ([`Planning::keep_valid_pairs`]);
//! - the way through the robot's hold: the temporary landmark's paths to `a` and to `b` joined at the hold
//!   ([`Planning::pairs_through`]): the robot stands between them, so `a`-hold-`b` is a way between them.
//!
//! Each is scored exactly in the trees' map (eq. 1) and used only for a pair the trees do not connect; the
//! anytime loop replaces it as soon as the trees offer a cheaper one.

use tpp_geom::{LandmarkId, Point};
use tpp_trrt::PlannedPath;

use super::scoring_work;
use crate::defaults::TEMPORARY_LANDMARK_NAME;
use crate::executive::path::remainder_from;
use crate::mission::{temporary_name, PairPaths, RobotAt};
use crate::planning::Planning;

impl Planning<'_> {
    /// Gives every pair the trees do not connect its path in `old` when that path is still valid in the
    /// trees' map (scored exactly there); returns the scoring's work in units.
    pub fn keep_valid_pairs(&mut self, old: &PairPaths) -> u64 {
        let n = self.pairs.len().min(old.len());
        self.fill_lost_pairs(n, |a, b| old.stored(a, b).map(|p| p.points.clone()))
    }

    /// Gives every pair `(a, b)` the trees do not connect the way through the robot's hold: `paths[a]`
    /// reversed, then `paths[b]` (both start at the hold), scored exactly in the trees' map; returns the
    /// scoring's work in units.
    pub fn pairs_through(&mut self, paths: &[Option<PlannedPath>]) -> u64 {
        let n = self.pairs.len().min(paths.len());
        self.fill_lost_pairs(n, |a, b| match (&paths[a], &paths[b]) {
            (Some(to_a), Some(to_b)) => Some(through(&to_a.points, &to_b.points)),
            _ => None,
        })
    }

    /// Gives every pair `(a, b)` of the first `n` landmarks that the trees do not connect the way `way(a, b)`
    /// when it has one and that way is valid in the trees' map (scored exactly there); returns the scoring's
    /// work in units.
    fn fill_lost_pairs(&mut self, n: usize, way: impl Fn(usize, usize) -> Option<Vec<Point>>) -> u64 {
        let resolution = self.world.cost.resolution;
        let mut work = 0;
        for a in 0..n {
            for b in a + 1..n {
                if self.pairs.cost(a, b).is_finite() {
                    continue;
                }
                let Some(points) = way(a, b) else {
                    continue;
                };
                work += scoring_work(&points, resolution);
                if let Some(path) = PlannedPath::score(points, &self.layer.space) {
                    self.pairs.set(a, b, Some(path));
                }
            }
        }
        work
    }

    /// Where the robot stands for the task planner: at a landmark, or at a temporary one with a path to every
    /// landmark (the correction among them when it is the cheapest way to its goal).
    pub fn robot_at(
        &mut self,
        q: Point,
        mut temporary: Vec<Option<PlannedPath>>,
        correction: Option<(LandmarkId, Vec<Point>)>,
    ) -> RobotAt {
        let here = self.world.landmark_ids().find(|&id| self.world.landmark(id).at == q);
        if let Some((goal, path)) = correction {
            let from_q = remainder_from(&path, q);
            // The correction was planned with the obstacles just made permanent, so it is valid in the new map.
            if let Some(corrected) = PlannedPath::score(from_q, &self.layer.space) {
                match here {
                    Some(a) if corrected.cost < self.pairs.cost(a.index(), goal.index()) => {
                        self.pairs.set(a.index(), goal.index(), Some(corrected));
                    }
                    Some(_) => {}
                    None => {
                        let slot = &mut temporary[goal.index()];
                        if slot.as_ref().is_none_or(|p| corrected.cost < p.cost) {
                            *slot = Some(corrected);
                        }
                    }
                }
            }
        }
        match here {
            Some(id) => RobotAt::Landmark(id),
            None => RobotAt::Temporary {
                name: temporary_name(self.world, TEMPORARY_LANDMARK_NAME),
                at: q,
                paths: temporary,
            },
        }
    }
}

/// The way from the end of `to_a` to the end of `to_b`, two paths from one point: `to_a` reversed, then
/// `to_b` without its first point when the two start at the same point.
fn through(to_a: &[Point], to_b: &[Point]) -> Vec<Point> {
    let mut points: Vec<Point> = to_a.iter().rev().copied().collect();
    let skip = usize::from(points.last().is_some() && points.last() == to_b.first());
    points.extend_from_slice(&to_b[skip.min(to_b.len())..]);
    points
}

#[cfg(test)]
mod tests {
    use super::*;
    use tpp_geom::point;

    #[test]
    fn the_way_through_a_point_joins_two_paths_from_it() {
        let q = point(0.0, 0.0);
        let to_a = [q, point(-1.0, 0.0), point(-2.0, 1.0)];
        let to_b = [q, point(3.0, 0.0)];
        assert_eq!(
            through(&to_a, &to_b),
            vec![point(-2.0, 1.0), point(-1.0, 0.0), q, point(3.0, 0.0)]
        );
        // Paths that do not share their first point are joined end to end.
        let other = [point(0.5, 0.0), point(3.0, 0.0)];
        assert_eq!(through(&to_a, &other).len(), 5);
        assert_eq!(through(&[], &to_b), to_b.to_vec());
    }
}
