//! The samples a tree of the [`MultiTree`] grows toward, and the reach of its local samples.

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use tpp_geom::{CostSpace, Point, Real};

use super::pairs::LandmarkId;
use super::MultiTree;
use crate::defaults::{LOCAL_BRIDGE_REACH, LOCAL_REACH_FACTOR};
use crate::extend::{sample_bridge, sample_bridge_from, sample_uniform};
use crate::tree::VertexId;

impl MultiTree {
    /// Half-side of the square around landmark `i`'s root in which its local samples fall
    /// ([`crate::Config::local_bias`]): [`LOCAL_REACH_FACTOR`] times the distance to its
    /// `local_neighbours`-th nearest other root, infinite (samples uniform over the map) when there are no
    /// more other roots than that. Panics when `i` is out of range.
    pub fn local_reach(&self, i: LandmarkId) -> Real {
        self.reach[i.index()]
    }

    /// Recomputes every tree's local reach (after a landmark was added): `O(m^2 log m)` for `m` trees.
    pub(super) fn update_reach(&mut self) {
        let k = self.config.local_neighbours;
        let roots: Vec<Point> = self.trees.iter().map(|t| t.tree.point(VertexId::ROOT)).collect();
        let mut d = Vec::with_capacity(roots.len());
        self.reach = roots
            .iter()
            .enumerate()
            .map(|(i, &p)| {
                d.clear();
                d.extend(
                    roots
                        .iter()
                        .enumerate()
                        .filter(|&(j, _)| j != i)
                        .map(|(_, &q)| (q - p).norm()),
                );
                if d.len() <= k {
                    return Real::INFINITY;
                }
                let (_, kth, _) = d.select_nth_unstable_by(k - 1, |a, b| a.total_cmp(b));
                LOCAL_REACH_FACTOR * *kth
            })
            .collect();
    }

    /// `q_rand` for tree `i`: another root with probability `landmark_bias`, a bridge-test sample with
    /// probability `bridge_bias` (uniform when the test finds none; a share `local_bias` of them tests
    /// first points near the root, when its reach is at most [`LOCAL_BRIDGE_REACH`] of the map), else (probability
    /// `1 - landmark_bias - bridge_bias`) a local sample with probability `local_bias` and a uniform one
    /// otherwise; one draw decides. With `bridge_bias = local_bias = 0` the random stream is the one of
    /// uniform and landmark sampling alone. A tree with a guide first draws a point along it with
    /// probability `guide_bias` (`super::guide`; no draw for a tree without one). The flag is true for a
    /// bridge or guide sample.
    pub(super) fn sample(&self, i: usize, space: &impl CostSpace, rng: &mut ChaCha8Rng) -> (Point, bool) {
        if let Some(q) = self.guided_sample(i, space, rng) {
            return (q, true);
        }
        let m = self.trees.len();
        let landmark = if m > 1 { self.config.landmark_bias } else { 0.0 };
        let bridge = self.config.bridge_bias;
        let local = self.config.local_bias;
        if landmark + bridge > 0.0 || local > 0.0 {
            let u = rng.random::<Real>();
            if u < landmark {
                let k = rng.random_range(0..m - 1);
                let j = if k >= i { k + 1 } else { k };
                return (self.trees[j].tree.point(VertexId::ROOT), false);
            }
            let rest = landmark + bridge;
            let (root, reach) = (self.trees[i].tree.point(VertexId::ROOT), self.reach[i]);
            if u < rest {
                let (sigma, tries) = (self.config.bridge_sigma, self.config.bridge_tries);
                let small = reach <= LOCAL_BRIDGE_REACH * space.bounds().max_extent();
                let q = if small && u - landmark < local * bridge {
                    sample_bridge_from(space, rng, sigma, tries, |s, r| sample_near(s, r, root, reach))
                } else {
                    sample_bridge(space, rng, sigma, tries)
                };
                if let Some(q) = q {
                    return (q, true);
                }
            } else if u - rest < local * (1.0 - rest) {
                return (sample_near(space, rng, root, reach), false);
            }
        }
        (sample_uniform(space, rng), false)
    }
}

/// A point uniform in the square of half-side `reach` around `centre`, cut to the part of the bounds the
/// robot's centre may reach (all of it when `reach` is infinite: [`sample_uniform`]'s box).
fn sample_near(space: &impl CostSpace, rng: &mut impl Rng, centre: Point, reach: Real) -> Point {
    if reach == Real::INFINITY {
        return sample_uniform(space, rng);
    }
    let b = space.bounds();
    let r = space.robot_radius();
    let (lo_x, hi_x) = ((b.min.x + r).max(centre.x - reach), (b.max.x - r).min(centre.x + reach));
    let (lo_y, hi_y) = ((b.min.y + r).max(centre.y - reach), (b.max.y - r).min(centre.y + reach));
    let x = lo_x + rng.random::<Real>() * (hi_x - lo_x).max(0.0);
    let y = lo_y + rng.random::<Real>() * (hi_y - lo_y).max(0.0);
    tpp_geom::point(x, y)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Config;
    use rand::SeedableRng;
    use tpp_geom::{point, Bounds, CostParams, Space};

    fn space() -> Space {
        Space::new(
            Bounds::new(point(0.0, 0.0), point(100.0, 50.0)),
            0.5,
            CostParams::default(),
        )
    }

    /// Six roots on a line 10 m apart: the 4th nearest other root of an end is 40 m away, of the middle
    /// ones 20 m; with four other roots or fewer the reach is infinite.
    fn planner(roots: usize, config: Config) -> MultiTree {
        let points: Vec<Point> = (0..roots).map(|k| point(5.0 + 10.0 * k as Real, 25.0)).collect();
        MultiTree::new(config, &points, &space()).unwrap()
    }

    #[test]
    fn reach_is_a_multiple_of_the_kth_nearest_root() {
        let p = planner(6, Config::for_space(&space()));
        let reach = |i: usize| p.local_reach(LandmarkId::from_index(i));
        assert_eq!(reach(0), LOCAL_REACH_FACTOR * 40.0);
        assert_eq!(reach(2), LOCAL_REACH_FACTOR * 20.0);
        assert_eq!(reach(5), LOCAL_REACH_FACTOR * 40.0);
        let few = planner(5, Config::for_space(&space()));
        assert!((0..5).all(|i| few.local_reach(LandmarkId::from_index(i)) == Real::INFINITY));
    }

    #[test]
    fn local_samples_stay_near_the_root_and_inside_the_map() {
        let mut config = Config::for_space(&space());
        (config.landmark_bias, config.bridge_bias, config.local_bias) = (0.0, 0.0, 1.0);
        let p = planner(6, config);
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let root = point(5.0, 25.0);
        let reach = p.local_reach(LandmarkId::from_index(0));
        let mut far = 0;
        for _ in 0..2000 {
            let (q, bridge) = p.sample(0, &space(), &mut rng);
            assert!(!bridge);
            assert!((q.x - root.x).abs() <= reach && (q.y - root.y).abs() <= reach, "{q:?}");
            assert!(q.x >= 0.5 && q.x <= 99.5 && q.y >= 0.5 && q.y <= 49.5, "{q:?}");
            far += usize::from(q.x > 0.5 * reach);
        }
        assert!(far > 200, "samples spread over the square, not at the root: {far}");
    }

    /// Discs of radius 4 every 10 m: bridge tests pass in the 2 m gaps between them anywhere on the map.
    fn studded() -> Space {
        let mut s = Space::new(
            Bounds::new(point(0.0, 0.0), point(100.0, 100.0)),
            0.5,
            CostParams::default(),
        );
        for i in 0..10 {
            for j in 0..10 {
                s.add_obstacle(&tpp_geom::Shape::Circle {
                    center: point(10.0 * i as Real + 5.0, 10.0 * j as Real + 5.0),
                    radius: 4.0,
                });
            }
        }
        s
    }

    /// The bridge samples of tree 0 (root (10, 10), five more roots 5 m apart on the line y = 10).
    fn bridge_samples(local_bias: Real) -> (Vec<Point>, Real) {
        let space = studded();
        let mut config = Config::for_space(&space);
        (config.landmark_bias, config.bridge_bias, config.local_bias) = (0.0, 1.0, local_bias);
        let points: Vec<Point> = (0..6).map(|k| point(10.0 + 5.0 * k as Real, 10.0)).collect();
        let p = MultiTree::new(config, &points, &space).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let found = (0..1000)
            .map(|_| p.sample(0, &space, &mut rng))
            .filter(|&(_, bridge)| bridge)
            .map(|(q, _)| q)
            .collect();
        (found, p.local_reach(LandmarkId::from_index(0)))
    }

    #[test]
    fn local_bridge_tests_find_the_passages_near_the_root() {
        let (near, reach) = bridge_samples(1.0);
        assert_eq!(reach, LOCAL_REACH_FACTOR * 20.0);
        assert!(reach <= LOCAL_BRIDGE_REACH * 100.0);
        assert!(near.len() > 100, "bridge tests pass between the discs: {}", near.len());
        // The midpoint lies at most half the second point's offset from the first (sigma <= 3 m here).
        let bound = 10.0 + reach + 10.0;
        assert!(near.iter().all(|q| q.x <= bound && q.y <= bound), "{near:?}");
        let (global, _) = bridge_samples(0.0);
        assert!(
            global.iter().any(|q| q.x > bound || q.y > bound),
            "global bridges reach the whole map"
        );
    }

    #[test]
    fn without_local_bias_the_samples_are_uniform() {
        let mut config = Config::for_space(&space());
        (config.landmark_bias, config.bridge_bias, config.local_bias) = (0.0, 0.0, 0.0);
        let p = planner(6, config);
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let beyond = (0..2000)
            .filter(|_| p.sample(0, &space(), &mut rng).0.x > 5.0 + LOCAL_REACH_FACTOR * 40.0)
            .count();
        assert!(beyond > 500, "uniform samples reach the far side of the map: {beyond}");
    }
}
