//! One T-RRT* extension of one tree toward a sample: the building block of every planner here.
//!
//! The steps follow OMPL's `TRRTstar` (`ALGORITHMS.md` section 1d), numbered as in [`Extender::extend`]:
//!
//! 1. `q_near`: the valid vertex nearest to the sample `q_rand`;
//! 2. `steer`: `q_new` at most `eta` from `q_near` toward `q_rand`; rejected within 1e-9 m of a vertex;
//! 3. the segment `q_near`-`q_new` must be valid (exact, continuous);
//! 4. `transition_test` on `c(q_near) -> c(q_new)` only, adapting the tree's temperature;
//! 5. the near set `N` by the RRT* rule ([`crate::NeighbourRule`]);
//! 6. `choose_parent`: the `u` in `N` (and `q_near`) minimising `cost(u) + c(u, q_new)` over valid segments;
//! 7. insert `q_new`;
//! 8. `rewire`: every `u` in `N` with `cost(q_new) + c(q_new, u) < cost(u)` over a valid segment is re-parented
//!    to `q_new`, and its descendants' costs follow.
//!
//! Choose-parent and rewiring use no transition test: applying it there would change `T` on every check and
//! break the RRT* argument. Both prune with the lower bound `cost(u) + w_b * |u - q|` (state costs are never
//! negative) and check the exact validity of a segment only when its cost would improve, so most candidates
//! cost one cheap distance and no geometry.

use tpp_geom::{CostSpace, Point, Real};

use crate::config::{Config, NeighbourRule};
use crate::defaults::MIN_SEPARATION;
use crate::transition::TransitionTest;
use crate::tree::{Tree, VertexId};
use tpp_geom::cost::segment_cost_below;

/// Why an extension added no vertex.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rejection {
    /// The tree has no valid vertex to extend.
    NoVertex,
    /// `q_new` would lie within 1e-9 m of an existing vertex.
    TooClose,
    /// The segment `q_near`-`q_new` is not free.
    Invalid,
    /// The transition test refused the uphill step.
    Transition,
    /// No vertex of the near set reaches `q_new` at a finite cost.
    NoParent,
}

/// The result of one extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Extension {
    /// `q_new` was added as this vertex.
    Added(VertexId),
    /// Nothing was added.
    Rejected(Rejection),
}

/// A tree together with its transition-test state: what one T-RRT* grows.
#[derive(Clone, Debug)]
pub struct GrowingTree {
    /// The vertices.
    pub tree: Tree,
    /// Temperature and state-cost range of this tree's transition test.
    pub transition: TransitionTest,
}

impl GrowingTree {
    /// A tree rooted at `root` (state cost read from `space`).
    pub fn new(root: Point, config: &Config, space: &impl CostSpace) -> Self {
        Self {
            tree: Tree::new(root),
            transition: TransitionTest::new(&config.transition, space.state_cost(root)),
        }
    }
}

/// The point at most `eta` from `from` toward `to` (`to` itself when it is that close).
#[inline]
pub fn steer(from: Point, to: Point, eta: Real) -> Point {
    let d = to - from;
    let len = d.norm();
    if len <= eta {
        to
    } else {
        from + d * (eta / len)
    }
}

/// Scratch buffers of the extension step, reused across calls so growth does not allocate.
#[derive(Clone, Debug, Default)]
pub struct Extender {
    near: Vec<(Real, u32)>,
    candidates: Vec<(Real, Real, u32)>,
}

impl Extender {
    /// One T-RRT* extension of `g` toward `q_rand`; see the module docs for the numbered steps.
    pub fn extend(&mut self, g: &mut GrowingTree, q_rand: Point, config: &Config, space: &impl CostSpace) -> Extension {
        self.extend_with(g, q_rand, config, space, true)
    }

    /// [`Extender::extend`], with step 4 (the transition test) skipped when `transition_test` is false: the
    /// multi-tree does that toward bridge-test samples, which lie in narrow passages, uphill in state cost
    /// by their nature (a doorway's clearance is half its free width), where the test would turn most
    /// steps back. Choose-parent and rewiring are the same either way.
    pub fn extend_with(
        &mut self,
        g: &mut GrowingTree,
        q_rand: Point,
        config: &Config,
        space: &impl CostSpace,
        transition_test: bool,
    ) -> Extension {
        // Steps 1-2: nearest vertex and steering.
        let Some(q_near) = g.tree.nearest_approx(q_rand) else {
            return Extension::Rejected(Rejection::NoVertex);
        };
        let p_near = g.tree.point(q_near);
        let q_new = steer(p_near, q_rand, config.step_size);
        if (q_new - p_near).norm() < MIN_SEPARATION {
            return Extension::Rejected(Rejection::TooClose);
        }
        // Step 3: exact, continuous validity of the extension.
        if !space.segment_valid(p_near, q_new) {
            return Extension::Rejected(Rejection::Invalid);
        }
        // Step 4: the transition test on q_near -> q_new only.
        let c_new = space.state_cost(q_new);
        if transition_test && !g.transition.transition_test(space.state_cost(p_near), c_new) {
            return Extension::Rejected(Rejection::Transition);
        }
        // Step 5: the near set.
        self.near_set(&g.tree, q_new, q_near, p_near, config);
        // Near-set distances are single precision: within `slack` of the exact ones.
        let slack = g.tree.query_slack(q_new, config.step_size);
        let tree = &g.tree;
        let too_close = |&(d, u): &(Real, u32)| {
            d <= MIN_SEPARATION + slack && (tree.point(VertexId(u)) - q_new).norm() < MIN_SEPARATION
        };
        if self.near.iter().any(too_close) {
            return Extension::Rejected(Rejection::TooClose);
        }
        // Step 6: choose the parent.
        let w_b = space.cost_params().w_b;
        let Some((parent, edge_cost)) = self.choose_parent(&g.tree, q_new, q_near, w_b, slack, space) else {
            return Extension::Rejected(Rejection::NoParent);
        };
        // Step 7: insert.
        let v = g.tree.insert_child(q_new, parent, edge_cost);
        g.transition.record(c_new);
        // Step 8: rewire the near set through q_new.
        self.rewire(&mut g.tree, v, parent, w_b, slack, space);
        Extension::Added(v)
    }

    /// Fills `self.near` with (distance, id) of the near set of `q_new`, always including `q_near`; distances
    /// within the tree's query slack of the exact ones.
    fn near_set(&mut self, tree: &Tree, q_new: Point, q_near: VertexId, p_near: Point, config: &Config) {
        self.near.clear();
        let n = tree.valid_count();
        match config.neighbours {
            NeighbourRule::Radius => tree.within_approx(q_new, config.rewire_radius(n), &mut self.near),
            NeighbourRule::KNearest => {
                tree.k_nearest_raw(q_new, config.rewire_k(n), &mut self.near);
                self.near.retain(|&(d, _)| d <= config.step_size);
            }
        }
        if !self.near.iter().any(|&(_, u)| u == q_near.0) {
            self.near.push(((q_new - p_near).norm(), q_near.0));
        }
    }

    /// RRT* choose-parent over `self.near`: the cheapest valid connection, pruned by lower bounds.
    fn choose_parent(
        &mut self,
        tree: &Tree,
        q_new: Point,
        q_near: VertexId,
        w_b: Real,
        slack: Real,
        space: &impl CostSpace,
    ) -> Option<(VertexId, Real)> {
        self.candidates.clear();
        for &(d, u) in &self.near {
            let g = tree.cost(VertexId(u));
            if g.is_finite() {
                self.candidates.push((g + w_b * (d - slack).max(0.0), g, u));
            }
        }
        self.candidates
            .sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.2.cmp(&b.2)));
        let mut best: Option<(VertexId, Real)> = None;
        let mut best_cost = Real::INFINITY;
        for &(lower_bound, g, u) in &self.candidates {
            if lower_bound >= best_cost {
                break;
            }
            let u = VertexId(u);
            let p = tree.point(u);
            let c = segment_cost_below(space, p, q_new, best_cost - g);
            if g + c < best_cost && (u == q_near || space.segment_valid(p, q_new)) {
                best_cost = g + c;
                best = Some((u, c));
            }
        }
        best
    }

    /// RRT* rewiring of `self.near` through the new vertex `v` (whose parent is `parent`).
    fn rewire(
        &mut self,
        tree: &mut Tree,
        v: VertexId,
        parent: VertexId,
        w_b: Real,
        slack: Real,
        space: &impl CostSpace,
    ) {
        let g_new = tree.cost(v);
        let p_new = tree.point(v);
        for &(d, u) in &self.near {
            let u = VertexId(u);
            if u == parent || u == VertexId::ROOT {
                continue;
            }
            // Read the cost afresh: an earlier rewire in this loop may have lowered it.
            let g_u = tree.cost(u);
            if g_new + w_b * (d - slack).max(0.0) >= g_u {
                continue;
            }
            let p_u = tree.point(u);
            let c = segment_cost_below(space, p_new, p_u, g_u - g_new);
            if g_new + c < g_u && space.segment_valid(p_new, p_u) {
                // q_new cannot descend from u: its cost is below u's and edge costs are positive.
                tree.reparent_unchecked(u, v, c);
            }
        }
    }
}

/// A uniform sample over the bounds shrunk by the robot radius (where a robot centre can be).
pub fn sample_uniform(space: &impl CostSpace, rng: &mut impl rand::Rng) -> Point {
    let b = space.bounds();
    let r = space.robot_radius();
    let lo_x = b.min.x + r;
    let lo_y = b.min.y + r;
    let w = (b.width() - 2.0 * r).max(0.0);
    let h = (b.height() - 2.0 * r).max(0.0);
    tpp_geom::point(lo_x + rng.random::<Real>() * w, lo_y + rng.random::<Real>() * h)
}

/// A bridge-test sample (Hsu et al., ICRA 2003): `a` uniform and not free, `b = a + N(0, sigma^2 I)` not free
/// either (outside the robot's part of the bounds counts as not free), and their midpoint free. Such
/// midpoints lie where free space is narrow between two obstacles (doorways, gaps between shelves), the
/// places uniform sampling starves. Tries at most `tries` pairs; `None` when none passed.
pub fn sample_bridge(space: &impl CostSpace, rng: &mut impl rand::Rng, sigma: Real, tries: usize) -> Option<Point> {
    sample_bridge_from(space, rng, sigma, tries, |space, rng| sample_uniform(space, rng))
}

/// [`sample_bridge`] with each pair's first point drawn by `first` (a point inside the robot's part of the
/// bounds) instead of uniformly: the multi-tree draws it near a tree's root, to find that tree's doorways.
pub fn sample_bridge_from<S: CostSpace, R: rand::Rng>(
    space: &S,
    rng: &mut R,
    sigma: Real,
    tries: usize,
    mut first: impl FnMut(&S, &mut R) -> Point,
) -> Option<Point> {
    let b = space.bounds();
    let r = space.robot_radius();
    let inside = |q: Point| q.x >= b.min.x + r && q.x <= b.max.x - r && q.y >= b.min.y + r && q.y <= b.max.y - r;
    for _ in 0..tries {
        let a = first(space, rng);
        if space.clearance(a) > 0.0 {
            continue;
        }
        // Box-Muller: two independent standard normal offsets.
        let u1: Real = 1.0 - rng.random::<Real>();
        let u2: Real = rng.random::<Real>();
        let radius = sigma * (-2.0 * u1.ln()).sqrt();
        let angle = std::f64::consts::TAU * u2;
        let q = tpp_geom::point(a.x + radius * angle.cos(), a.y + radius * angle.sin());
        if inside(q) && space.clearance(q) > 0.0 {
            continue;
        }
        let mid = tpp_geom::point(0.5 * (a.x + q.x), 0.5 * (a.y + q.y));
        if inside(mid) && space.clearance(mid) > 0.0 {
            return Some(mid);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;
    use tpp_geom::{point, Bounds, CostParams, Shape, Space};

    fn space() -> Space {
        let mut s = Space::new(
            Bounds::new(point(0.0, 0.0), point(20.0, 20.0)),
            0.3,
            CostParams::default(),
        );
        s.add_obstacle(&Shape::Rect {
            min: point(8.0, 0.0),
            max: point(12.0, 14.0),
        });
        s
    }

    #[test]
    fn steer_caps_the_step() {
        assert_eq!(steer(point(0.0, 0.0), point(1.0, 0.0), 2.0), point(1.0, 0.0));
        assert_eq!(steer(point(0.0, 0.0), point(10.0, 0.0), 2.0), point(2.0, 0.0));
    }

    #[test]
    fn growth_keeps_the_tree_valid_and_rewires() {
        let space = space();
        let mut config = Config::for_space(&space);
        config.transition.init_temperature = Real::INFINITY;
        config.transition.max_temperature = Real::INFINITY;
        let mut g = GrowingTree::new(point(2.0, 2.0), &config, &space);
        let mut ex = Extender::default();
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut added = 0;
        let mut epochs = 0;
        for i in 0..400 {
            let before = g.tree.cost_epoch();
            let q = sample_uniform(&space, &mut rng);
            if let Extension::Added(v) = ex.extend(&mut g, q, &config, &space) {
                added += 1;
                let p = g.tree.parent(v).unwrap();
                assert!((g.tree.point(v) - g.tree.point(p)).norm() <= config.step_size + 1e-12);
            }
            if g.tree.cost_epoch() > before {
                epochs += 1;
            }
            if i % 50 == 0 {
                g.tree.validate(&space).unwrap();
            }
        }
        g.tree.validate(&space).unwrap();
        assert!(added > 200, "{added}");
        assert!(epochs > 10, "rewiring happened {epochs} times");
        // The tree went around the wall: something beyond x = 12 at the bottom.
        assert!(g
            .tree
            .ids()
            .any(|v| g.tree.point(v).x > 13.0 && g.tree.point(v).y < 5.0));
    }

    #[test]
    fn bridge_samples_are_free_and_gather_in_the_doorway() {
        // A wall across the map with a 2 m doorway at y in [9, 11]; the robot has 1 m of it to pass.
        let mut space = Space::new(
            Bounds::new(point(0.0, 0.0), point(20.0, 20.0)),
            0.5,
            CostParams::default(),
        );
        for (lo, hi) in [(0.0, 9.0), (11.0, 20.0)] {
            space.add_obstacle(&Shape::Rect {
                min: point(9.85, lo),
                max: point(10.15, hi),
            });
        }
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        // Where free space is narrow between two blocked regions: the doorway, the corners of the map and
        // the wall's two junctions with the bounds.
        let door = point(10.0, 10.0);
        let narrow = [
            door,
            point(0.0, 0.0),
            point(20.0, 0.0),
            point(0.0, 20.0),
            point(20.0, 20.0),
        ];
        let junctions = [point(10.0, 0.0), point(10.0, 20.0)];
        let (mut drawn, mut in_door, mut near_narrow) = (0, 0, 0);
        for _ in 0..2000 {
            if let Some(q) = sample_bridge(&space, &mut rng, 1.5, 64) {
                assert!(space.clearance(q) > 0.0, "{q:?}");
                drawn += 1;
                in_door += usize::from((q - door).norm() < 2.0);
                near_narrow += usize::from(narrow.iter().chain(&junctions).any(|c| (q - c).norm() < 2.5));
            }
        }
        // The 2 m disc around the doorway is 3% of the map, the 2.5 m discs around every narrow place 12%.
        assert!(drawn > 50, "{drawn}");
        assert!(in_door * 5 > drawn, "{in_door} of {drawn} in the doorway");
        assert!(
            near_narrow * 10 > drawn * 9,
            "{near_narrow} of {drawn} near narrow places"
        );
        // No obstacle, no bridge.
        let open = Space::new(
            Bounds::new(point(0.0, 0.0), point(20.0, 20.0)),
            0.5,
            CostParams::default(),
        );
        let interior = (0..200)
            .filter_map(|_| sample_bridge(&open, &mut rng, 1.5, 8))
            .filter(|q| open.clearance(*q) > 1.5)
            .count();
        assert_eq!(interior, 0);
    }

    #[test]
    fn extend_with_skips_only_the_transition_test() {
        let space = space();
        let mut config = Config::for_space(&space);
        config.step_size = 10.0;
        config.transition.init_temperature = 1e-6;
        config.transition.max_temperature = 1e-6;
        // From open space toward the wall at x = 8: uphill in state cost.
        let (root, toward) = (point(4.0, 10.0), point(7.5, 10.0));
        let mut tested = GrowingTree::new(root, &config, &space);
        let mut skipped = tested.clone();
        let mut ex = Extender::default();
        assert_eq!(
            ex.extend(&mut tested, toward, &config, &space),
            Extension::Rejected(Rejection::Transition)
        );
        assert!(matches!(
            ex.extend_with(&mut skipped, toward, &config, &space, false),
            Extension::Added(_)
        ));
        skipped.tree.validate(&space).unwrap();
        // Validity is still checked.
        assert_eq!(
            ex.extend_with(&mut skipped, point(8.5, 10.0), &config, &space, false),
            Extension::Rejected(Rejection::Invalid)
        );
    }

    #[test]
    fn rejections_are_reported() {
        let space = space();
        let mut config = Config::for_space(&space);
        config.step_size = 10.0;
        let mut g = GrowingTree::new(point(2.0, 2.0), &config, &space);
        let mut ex = Extender::default();
        assert_eq!(
            ex.extend(&mut g, point(2.0, 2.0), &config, &space),
            Extension::Rejected(Rejection::TooClose)
        );
        assert_eq!(
            ex.extend(&mut g, point(7.9, 2.0), &config, &space),
            Extension::Rejected(Rejection::Invalid)
        );
    }
}
