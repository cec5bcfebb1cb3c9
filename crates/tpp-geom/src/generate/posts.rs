//! Posts worlds: corridors of thin posts, every one of them unknown by default (issue 22's worlds with no
//! prior map: a forest of poles, a field of bollards, an orchard).
//!
//! Posts are discs of radius [`PostParams::radius`] (0.075 m) set out in rows across the world. The rows
//! run along x; the corridors between them are the robot's aisles, and the gaps between the posts of a row
//! are its cross passages. Every centre lies on the centimetre grid:
//! - row `k + 1` lies `g + 2 r` above row `k`, and post `j + 1` of a row `g' + 2 r` right of post `j`, with
//!   the gaps `g`, `g'` drawn uniformly (in whole centimetres) from [`PostParams::passage`] times the robot's
//!   diameter;
//! - each row starts at its own random offset, so the rows do not line up into a lattice;
//! - the first row and the first post of each row keep a gap from the walls drawn from the same range, and no
//!   post comes nearer a wall than the smallest passage.
//!
//! So any two posts are at least the smallest passage apart (posts of one row by construction, posts of
//! different rows by the rows' spacing), and every post's nearest neighbour in its row is at most the
//! largest passage away: each passage between neighbouring posts is between 1.5 and 2.5 robot diameters
//! wide with the defaults. A robot on the mid-line of a corridor clears every post by at least half the
//! smallest passage minus its radius (0.25 m for the default robot).
//!
//! The count grows with the area: about `(size / (mean passage + 2 r))^2` posts, 2,200 for a 100 m world with
//! the default robot. Reachability is proved on a finer [`FreeGrid`](super::FreeGrid) than the other kinds
//! ([`defaults::POSTS_REACH_CELL`](super::defaults::POSTS_REACH_CELL)), since the grid misses passages
//! narrower than about `2 * robot.radius + cell`.

use rand::Rng;
use rand_chacha::ChaCha8Rng;

use super::GeneratorConfig;
use crate::math::{point, Real};
use crate::shape::Shape;
use crate::world::Bounds;

/// The dimensions of a posts world.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PostParams {
    /// Radius of every post, in metres (> 0, at most 1). Default 0.075.
    pub radius: Real,
    /// Smallest and largest gap between neighbouring posts, and between a post and a wall, in robot
    /// diameters (`2 * robot.radius`). Default [1.5, 2.5]; the smallest must leave the reachability grid a
    /// free band (more than `2 * robot.radius + 2 * POSTS_REACH_CELL` metres), the largest at most 20.
    pub passage: [Real; 2],
}

impl Default for PostParams {
    fn default() -> Self {
        Self {
            radius: super::defaults::POST_RADIUS,
            passage: super::defaults::POST_PASSAGE,
        }
    }
}

impl PostParams {
    /// The passage range in whole centimetres between post centres (gap plus both radii) for a robot of
    /// `robot_radius`: the smallest rounded up, the largest rounded down, so every drawn gap lies in range.
    fn centre_spacing_cm(&self, robot_radius: Real) -> (i64, i64) {
        self.cm_range_plus(robot_radius, 2.0 * self.radius)
    }

    /// The same range from a wall to a post centre (gap plus one radius).
    fn wall_spacing_cm(&self, robot_radius: Real) -> (i64, i64) {
        self.cm_range_plus(robot_radius, self.radius)
    }

    /// The passage range in metres plus `extra`, in whole centimetres rounded inwards.
    fn cm_range_plus(&self, robot_radius: Real, extra: Real) -> (i64, i64) {
        let diameter = 2.0 * robot_radius;
        let lo = ((self.passage[0] * diameter + extra) * 100.0 - 1e-9).ceil() as i64;
        let hi = ((self.passage[1] * diameter + extra) * 100.0 + 1e-9).floor() as i64;
        (lo, hi.max(lo))
    }

    /// The number of posts a world of side `size` holds at most (every gap at its smallest), for the
    /// obstacle limit.
    pub(super) fn most_posts(&self, size: Real, robot_radius: Real) -> Real {
        let (lo, _) = self.centre_spacing_cm(robot_radius);
        let per_side = size / (lo as Real / 100.0) + 1.0;
        per_side * per_side
    }
}

/// Draws the posts of a posts world, row by row from the bottom wall.
pub(super) fn obstacles(config: &GeneratorConfig, bounds: Bounds, rng: &mut ChaCha8Rng) -> Vec<Shape> {
    let posts = config.posts;
    let (lo, hi) = posts.centre_spacing_cm(config.robot.radius);
    // A wall counts as a neighbour: a post's centre keeps a passage plus its radius from it.
    let (wall, wall_hi) = posts.wall_spacing_cm(config.robot.radius);
    let (x0, x1) = cm_range(bounds.min.x, bounds.max.x);
    let (y0, y1) = cm_range(bounds.min.y, bounds.max.y);
    let mut shapes = Vec::new();
    let mut y = y0 + rng.random_range(wall..=wall_hi);
    while y <= y1 - wall && shapes.len() < super::defaults::OBSTACLES_MAX {
        let mut x = x0 + rng.random_range(wall..=wall_hi);
        while x <= x1 - wall && shapes.len() < super::defaults::OBSTACLES_MAX {
            shapes.push(Shape::Circle {
                center: point(x as Real / 100.0, y as Real / 100.0),
                radius: posts.radius,
            });
            x += rng.random_range(lo..=hi);
        }
        y += rng.random_range(lo..=hi);
    }
    shapes
}

/// The bounds' extent along one axis in whole centimetres, rounded inwards.
fn cm_range(min: Real, max: Real) -> (i64, i64) {
    ((min * 100.0).ceil() as i64, (max * 100.0).floor() as i64)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate::WorldKind;
    use crate::math::Point;
    use rand::SeedableRng;

    fn centres(size: Real, seed: u64) -> (Vec<Point>, GeneratorConfig) {
        let config = GeneratorConfig::for_size(WorldKind::Posts, size);
        let bounds = Bounds::new(point(0.0, 0.0), point(size, size));
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let shapes = obstacles(&config, bounds, &mut rng);
        let points = shapes
            .iter()
            .map(|s| match s {
                Shape::Circle { center, radius } => {
                    assert_eq!(*radius, 0.075, "every post has radius 0.075 m");
                    *center
                }
                other => panic!("a posts world holds only discs, not {other:?}"),
            })
            .collect();
        (points, config)
    }

    #[test]
    fn passages_between_posts_are_within_bounds() {
        for seed in 1..=4 {
            let (points, config) = centres(24.0, seed);
            let d = 2.0 * config.robot.radius;
            let (lo, hi) = (1.5 * d - 1e-9, 2.5 * d + 1e-9);
            assert!(points.len() > 50, "{} posts", points.len());
            for (i, p) in points.iter().enumerate() {
                let gaps = points
                    .iter()
                    .enumerate()
                    .filter(|&(j, _)| j != i)
                    .map(|(_, q)| (p - q).norm() - 0.15);
                let nearest = gaps.fold(Real::INFINITY, Real::min);
                assert!(nearest >= lo && nearest <= hi, "post {p:?}: nearest gap {nearest}");
                let wall = [p.x, p.y, 24.0 - p.x, 24.0 - p.y]
                    .into_iter()
                    .fold(Real::INFINITY, Real::min);
                assert!(wall - 0.075 >= lo, "post {p:?} is {wall} m from a wall");
            }
        }
    }

    #[test]
    fn every_drawn_centre_spacing_is_a_whole_centimetre_in_range() {
        let p = PostParams::default();
        assert_eq!(p.centre_spacing_cm(0.5), (165, 265));
        assert_eq!(p.centre_spacing_cm(0.25), (90, 140));
        let (points, _) = centres(12.0, 9);
        let on_grid = |v: Real| ((v * 100.0).round() / 100.0) == v;
        assert!(points.iter().all(|c| on_grid(c.x) && on_grid(c.y)));
    }

    #[test]
    fn same_seed_same_posts_other_seed_other_posts() {
        assert_eq!(centres(20.0, 3).0, centres(20.0, 3).0);
        assert_ne!(centres(20.0, 3).0, centres(20.0, 4).0);
    }

    #[test]
    fn the_count_stays_below_the_bound_used_for_the_limit() {
        let (points, config) = centres(30.0, 2);
        assert!((points.len() as Real) <= config.posts.most_posts(30.0, 0.5));
    }
}
