//! [`MultiTree`]: the multi-tree T-RRT* of Wong et al. (DA-TPP's reference \[7\]): one tree per landmark,
//! grown together, tracking for every landmark pair the best connection found so far.
//!
//! # Algorithm
//! Trees take turns (round-robin: deterministic; the seed is the only randomness), each tree outside the
//! largest component of the landmark graph [`Config::isolated_turns`] times more per cycle once that
//! component holds half the trees (a landmark behind a narrow door needs growth more than one already
//! joined to its neighbours). In its turn a
//! tree samples a point (uniform over the map; with probability `landmark_bias` another tree's root; with
//! probability `bridge_bias` the midpoint of a bridge test, which lands in doorways and narrow aisles; with
//! probability `local_bias` a point near its own root, see [`MultiTree::local_reach`]; a tree outside the
//! largest component first draws, with probability [`Config::guide_bias`], a point along its grid route to
//! another component, see [`MultiTree::guide`]) and makes one T-RRT* extension toward it
//! ([`crate::extend`]: transition test, choose-parent, rewire). When a
//! vertex `q_new` is added to tree `T_i`, it looks for a connection to every other tree `T_j`: among the
//! vertices of `T_j` in the RRT* ball around `q_new`, the one minimising `g_j(v) + c(q_new, v)` over a valid
//! segment becomes a *link* (no transition test: a link adds no vertex). The cost of pair `(i, j)` is the
//! minimum over its links of `g_i(u) + c(u, v) + g_j(v)`, kept lazily (see [`pairs`](self) in the source):
//! rewiring lowers `g` values, and the next query picks that up. Links much worse than a pair's best are
//! pruned. Trees stay separate; a vertex belongs to exactly one tree.
//!
//! The landmark graph (pairs with a finite cost) is connected once a task plan exists; union-find tracks
//! it and [`MultiTree::iterations_to_connected`] records when it happened.
//!
//! # Anytime use
//! [`MultiTree::step`], [`MultiTree::run_iterations`] and [`MultiTree::run_for`] continue the search where it
//! stopped. [`MultiTree::drain_improvements`] streams the drops of pair costs since the last drain;
//! [`MultiTree::best_costs`] gives every pair's search cost and [`MultiTree::best_paths`] every pair's best
//! path, post-processed ([`crate::path`]) and scored with the exact [`tpp_geom::Space`].
//!
//! # The space
//! The planner holds no reference to the space: each call takes the cost space to search in (typically
//! [`tpp_geom::Space::fast`], the clearance field) so the caller may change obstacles between calls, then
//! call [`MultiTree::space_changed`] once its trees are repaired (the `tpp-dynamic` crate does that). Search
//! costs (links, `best_costs`, improvements) are in the search space; paths are re-scored exactly.
//!
//! # Complexity
//! An iteration costs one nearest query, one ball query and about `|ball|` segment costs in its own tree, and
//! one ball query per other tree. Memory is the trees (see [`crate::Tree`]) plus 16 bytes per kept link.

mod batch;
mod guide;
mod pairs;
mod relink;
mod report;
mod roadmap;
mod sampling;

pub use guide::GUIDE_PERIOD;
pub use pairs::{Improvement, LandmarkId, Link, PairCost, PairPath};
pub use report::{ForestDefect, SearchPath};

use rand_chacha::ChaCha8Rng;
use tpp_geom::{CostSpace, Point, Real};

use crate::config::{Config, ConfigError};
use crate::extend::{Extender, Extension, GrowingTree};
use crate::planner::Planner;
use crate::tree::{Tree, VertexId};
use pairs::{link_value, slot, Components, Pair};

/// Iterations between two pruning refreshes of the pair table inside [`MultiTree::step`].
const REFRESH_PERIOD: u64 = 256;

/// What one iteration of a [`MultiTree`] did.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct Step {
    /// The tree that grew (or tried to).
    pub tree: LandmarkId,
    /// The extension's outcome.
    pub extension: Extension,
    /// Links made from the new vertex to other trees.
    pub new_links: u32,
}

/// The multi-tree T-RRT*; see the module docs.
#[derive(Clone, Debug)]
pub struct MultiTree {
    config: Config,
    trees: Vec<GrowingTree>,
    pairs: Vec<Pair>,
    components: Components,
    extender: Extender,
    scratch: relink::Scratch,
    next_tree: usize,
    iterations: u64,
    iterations_to_connected: Option<u64>,
    connected_pairs: usize,
    reach: Vec<Real>,
    extra_turns: Vec<u32>,
    guides: Vec<Vec<Point>>,
    guide_grid: Option<guide::GuideGrid>,
}

impl MultiTree {
    /// One tree rooted at each landmark. Fails when `config` is out of range or a landmark is not free in
    /// `space`. Landmarks closer than one RRT* ball are linked straight away where the segment is valid.
    pub fn new(config: Config, landmarks: &[Point], space: &impl CostSpace) -> Result<Self, ConfigError> {
        config.validate()?;
        let mut planner = Self {
            config,
            trees: Vec::new(),
            pairs: Vec::new(),
            components: Components::default(),
            extender: Extender::default(),
            scratch: relink::Scratch::default(),
            next_tree: 0,
            iterations: 0,
            iterations_to_connected: None,
            connected_pairs: 0,
            reach: Vec::new(),
            extra_turns: Vec::new(),
            guides: Vec::new(),
            guide_grid: None,
        };
        for &q in landmarks {
            planner.add_landmark(q, space)?;
        }
        Ok(planner)
    }

    /// Adds a tree rooted at `q` (for example a temporary landmark at the robot's position during global
    /// re-planning) and links its root to the other trees. The new landmark's index is the previous count.
    pub fn add_landmark(&mut self, q: Point, space: &impl CostSpace) -> Result<LandmarkId, ConfigError> {
        let clearance = space.clearance(q);
        if clearance.is_nan() || clearance <= 0.0 {
            return Err(ConfigError::RootNotFree {
                index: self.trees.len(),
                x: q.x,
                y: q.y,
                clearance,
            });
        }
        let k = self.trees.len();
        self.trees.push(GrowingTree::new(q, &self.config, space));
        self.guides.push(Vec::new());
        self.update_reach();
        for i in 0..k {
            self.pairs.push(Pair::new(i, k));
        }
        self.components.add();
        if self.components.connected() && self.iterations_to_connected.is_none() {
            self.iterations_to_connected = Some(self.iterations);
        } else if !self.components.connected() {
            self.iterations_to_connected = None;
        }
        self.connect(k, VertexId::ROOT, space);
        Ok(LandmarkId::from_index(k))
    }

    /// The configuration in use.
    pub fn config(&self) -> &Config {
        &self.config
    }

    /// Number of landmarks (trees).
    pub fn landmark_count(&self) -> usize {
        self.trees.len()
    }

    /// The root of landmark `i`'s tree. Panics when `i` is out of range.
    pub fn landmark(&self, i: LandmarkId) -> Point {
        self.trees[i.index()].tree.point(VertexId::ROOT)
    }

    /// The tree of landmark `i`. Panics when `i` is out of range.
    pub fn tree(&self, i: LandmarkId) -> &Tree {
        &self.trees[i.index()].tree
    }

    /// The tree of landmark `i`, for repair (`tpp-dynamic`). After changing trees or the space, call
    /// [`MultiTree::space_changed`]. Panics when `i` is out of range.
    pub fn tree_mut(&mut self, i: LandmarkId) -> &mut Tree {
        &mut self.trees[i.index()].tree
    }

    /// Every landmark's tree, in landmark order, mutably at once (to repair them side by side in
    /// `tpp-dynamic`). After changing trees or the space, call [`MultiTree::space_changed`].
    pub fn trees_mut(&mut self) -> Vec<&mut Tree> {
        self.trees.iter_mut().map(|t| &mut t.tree).collect()
    }

    /// The tree of landmark `i` with its transition-test state. Panics when `i` is out of range.
    pub fn growing_tree(&self, i: LandmarkId) -> &GrowingTree {
        &self.trees[i.index()]
    }

    /// Iterations run so far (one extension attempt of one tree each).
    pub fn iterations(&self) -> u64 {
        self.iterations
    }

    /// The iteration count at which the landmark graph became connected, if it is.
    pub fn iterations_to_connected(&self) -> Option<u64> {
        self.iterations_to_connected
    }

    /// Number of pairs with a finite cost (a path found).
    pub fn connected_pair_count(&self) -> usize {
        self.connected_pairs
    }

    /// True when the pairs with a finite cost join every landmark into one graph (always for 0 or 1).
    pub fn is_connected(&self) -> bool {
        self.components.connected()
    }

    /// Vertices over all trees (valid or not).
    pub fn vertex_count(&self) -> usize {
        self.trees.iter().map(|t| t.tree.len()).sum()
    }

    /// Links kept over all pairs.
    pub fn link_count(&self) -> usize {
        self.pairs.iter().map(|p| p.links.len()).sum()
    }

    /// The links of pair `(a, b)` (in either order), `u` in the lower-numbered tree. Panics when `a == b` or
    /// either is out of range.
    pub fn links(&self, a: LandmarkId, b: LandmarkId) -> &[Link] {
        &self.pairs[self.pair_slot(a, b)].links
    }

    fn pair_slot(&self, a: LandmarkId, b: LandmarkId) -> usize {
        assert!(
            a != b && a.index() < self.trees.len() && b.index() < self.trees.len(),
            "bad pair ({a}, {b})"
        );
        slot(a.index().min(b.index()), a.index().max(b.index()))
    }

    /// Bytes held: trees (arena, index, scratch) and links.
    pub fn memory_bytes(&self) -> usize {
        self.trees.iter().map(|t| t.tree.memory_bytes()).sum::<usize>()
            + self
                .pairs
                .iter()
                .map(|p| p.links.capacity() * std::mem::size_of::<Link>())
                .sum::<usize>()
            + self.pairs.capacity() * std::mem::size_of::<Pair>()
    }

    /// One iteration: the next tree in turn samples and extends, then links its new vertex to the others.
    /// Does nothing (no iteration counted) once the thread's [`crate::watch::Watch`] was stopped.
    pub fn step(&mut self, space: &impl CostSpace, rng: &mut ChaCha8Rng) -> Step {
        let m = self.trees.len();
        let go_on = crate::watch::go_on(self.iterations, self.connected_pairs);
        if go_on {
            self.iterations += 1;
        }
        if m == 0 || !go_on {
            return Step {
                tree: LandmarkId(0),
                extension: Extension::Rejected(crate::Rejection::NoVertex),
                new_links: 0,
            };
        }
        let i = self.next_turn(m);
        let (q_rand, bridge) = self.sample(i, space, rng);
        let test = !(bridge && self.config.bridge_skips_transition);
        let extension = self
            .extender
            .extend_with(&mut self.trees[i], q_rand, &self.config, space, test);
        let new_links = match extension {
            Extension::Added(v) => self.connect(i, v, space),
            Extension::Rejected(_) => 0,
        };
        if self.iterations % guide::GUIDE_PERIOD == 0 {
            self.refresh_guides(space);
        }
        if self.iterations % REFRESH_PERIOD == 0 {
            // Bound the links kept between queries: prune those far above their pair's best.
            self.refresh();
        }
        Step {
            tree: LandmarkId::from_index(i),
            extension,
            new_links,
        }
    }

    /// The tree whose turn it is (see [`Config::isolated_turns`]): every tree once, then each tree outside
    /// the largest component that many times more, when that component holds at least half the trees (the
    /// list is made anew at the start of each cycle, from the pairs found so far).
    fn next_turn(&mut self, m: usize) -> usize {
        if self.next_tree >= m + self.extra_turns.len() {
            self.next_tree = 0;
            self.plan_extra_turns(m);
        }
        let t = self.next_tree;
        self.next_tree += 1;
        if t < m {
            t
        } else {
            self.extra_turns[t - m] as usize
        }
    }

    /// Fills the extra turns of the next cycle (see [`MultiTree::next_turn`]).
    fn plan_extra_turns(&mut self, m: usize) {
        self.extra_turns.clear();
        let turns = self.config.isolated_turns;
        if turns == 0 || self.components.connected() {
            return;
        }
        let roots: Vec<usize> = (0..m).map(|i| self.components.find(i)).collect();
        let Some(big) = self.largest_component(&roots) else {
            return;
        };
        for _ in 0..turns {
            self.extra_turns
                .extend((0..m).filter(|&i| roots[i] != big).map(|i| i as u32));
        }
    }

    /// Links vertex `v` of tree `i` to every other tree where a promising valid connection exists; returns
    /// how many links were made.
    fn connect(&mut self, i: usize, v: VertexId, space: &impl CostSpace) -> u32 {
        let p = self.trees[i].tree.point(v);
        let g_v = self.trees[i].tree.cost(v);
        if !g_v.is_finite() {
            return 0;
        }
        let w_b = space.cost_params().w_b;
        let mut made = 0;
        for j in 0..self.trees.len() {
            if j == i {
                continue;
            }
            let s = slot(i.min(j), i.max(j));
            let best = self.pairs[s].best;
            // Only connections below keep_factor * best are worth keeping. Any path through q_new costs at
            // least g_v + w_b |q_new - root_j| (state costs are never negative), which skips most trees.
            let limit = if best.is_finite() {
                self.config.link_keep_factor * best - g_v
            } else {
                Real::INFINITY
            };
            if limit <= 0.0 || w_b * (p - self.trees[j].tree.point(VertexId::ROOT)).norm() >= limit {
                continue;
            }
            let found = relink::connection(
                &self.trees[j].tree,
                &self.config,
                &mut self.scratch,
                p,
                (w_b, limit),
                space,
            );
            let Some((u, c, _)) = found else {
                continue;
            };
            // The pair cost through the link, summed as every later recomputation sums it.
            let g_u = self.trees[j].tree.cost(u);
            let (link, total) = if i < j {
                (Link { u: v, v: u, cost: c }, link_value(g_v, c, g_u))
            } else {
                (Link { u, v, cost: c }, link_value(g_u, c, g_v))
            };
            let pair = &mut self.pairs[s];
            let was_connected = pair.best.is_finite();
            pair.links.push(link);
            made += 1;
            if total < pair.best {
                pair.best = total;
                pair.best_link = Some(pair.links.len() - 1);
            }
            if pair.links.len() >= 2 * self.config.links_per_pair {
                // Bound memory between refreshes: this pair alone is pruned now.
                let (lo, hi) = (&self.trees[pair.lo].tree, &self.trees[pair.hi].tree);
                let (keep, cap) = (self.config.link_keep_factor, self.config.links_per_pair);
                pair.recompute(|x| lo.cost(x), |x| hi.cost(x), keep, cap, true);
                pair.epochs = (lo.cost_epoch(), hi.cost_epoch());
            }
            if !was_connected && pair.best.is_finite() {
                self.connected_pairs += 1;
                self.components.union(i, j);
                if self.components.connected() && self.iterations_to_connected.is_none() {
                    self.iterations_to_connected = Some(self.iterations);
                }
            }
        }
        made
    }

    /// Renumbers every tree's vertices along a Hilbert curve ([`Tree::spatially_ordered`]) and the links
    /// with them: the trees, their costs and the pairs' best costs are unchanged, but vertices near in the
    /// plane are then near in memory, which makes RRT^X repairs of the trees (`tpp-dynamic`'s global
    /// re-planning) markedly faster. Vertex ids taken before the call name other vertices afterwards; growth
    /// goes on as before (new vertices get the next ids). Forests already in this order keep their ids.
    pub fn spatially_order(&mut self) {
        let maps: Vec<Vec<VertexId>> = self
            .trees
            .iter_mut()
            .map(|t| {
                let (tree, map) = t.tree.spatially_ordered();
                t.tree = tree;
                map
            })
            .collect();
        for pair in &mut self.pairs {
            for link in &mut pair.links {
                link.u = maps[pair.lo][link.u.index()];
                link.v = maps[pair.hi][link.v.index()];
            }
        }
    }

    /// Drops every link whose segment is blocked (`+inf`, as [`MultiTree::space_changed`] marks it) or
    /// whose end vertex is invalid, and recomputes those pairs' costs (global re-planning in `tpp-dynamic`).
    /// Returns how many links were dropped.
    pub fn drop_broken_links(&mut self) -> usize {
        let (keep, cap) = (self.config.link_keep_factor, self.config.links_per_pair);
        let mut dropped = 0;
        for pair in &mut self.pairs {
            let (lo, hi) = (&self.trees[pair.lo].tree, &self.trees[pair.hi].tree);
            let before = pair.links.len();
            pair.links
                .retain(|l| l.cost.is_finite() && lo.is_valid(l.u) && hi.is_valid(l.v));
            if pair.links.len() != before {
                dropped += before - pair.links.len();
                pair.recompute(|x| lo.cost(x), |x| hi.cost(x), keep, cap, false);
            }
        }
        self.connected_pairs = self.pairs.iter().filter(|p| p.best.is_finite()).count();
        dropped
    }
}

impl Planner for MultiTree {
    fn iterate(&mut self, space: &impl CostSpace, rng: &mut ChaCha8Rng) {
        self.step(space, rng);
    }

    fn iterations_run(&self) -> u64 {
        self.iterations()
    }

    /// The iteration at which the landmark graph became connected.
    fn solved_at(&self) -> Option<u64> {
        self.iterations_to_connected()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use tpp_geom::{point, Bounds, CostParams, Point, Shape, Space};

    /// A 20 m square with a disc of 3 m in the middle and five landmarks round it (the forests of these
    /// tests and of `relink`'s).
    pub(super) fn disc_world() -> (Space, [Point; 5]) {
        let mut space = Space::new(
            Bounds::new(point(0.0, 0.0), point(20.0, 20.0)),
            0.3,
            CostParams::default(),
        );
        space.add_obstacle(&Shape::Circle {
            center: point(10.0, 10.0),
            radius: 3.0,
        });
        let landmarks = [
            point(2.0, 2.0),
            point(18.0, 18.0),
            point(2.0, 18.0),
            point(18.0, 2.0),
            point(10.0, 1.0),
        ];
        (space, landmarks)
    }

    /// Two rooms, one behind a wall: once the trees of the open room are joined, the walled-in tree takes
    /// the extra turns of every cycle; with no extra turns every tree has one turn per cycle.
    #[test]
    fn trees_outside_the_largest_component_get_extra_turns() {
        let (mut space, mut landmarks) = disc_world();
        space.add_obstacle(&tpp_geom::Shape::Rect {
            min: tpp_geom::point(6.0, 0.0),
            max: tpp_geom::point(6.5, 6.0),
        });
        space.add_obstacle(&tpp_geom::Shape::Rect {
            min: tpp_geom::point(0.0, 5.5),
            max: tpp_geom::point(6.5, 6.0),
        });
        landmarks[0] = point(3.0, 3.0);
        for turns in [0, 3] {
            let mut config = Config::for_space(&space);
            config.isolated_turns = turns;
            let mut planner = MultiTree::new(config, &landmarks, &space).unwrap();
            let mut rng = ChaCha8Rng::seed_from_u64(2);
            planner.run_iterations(4000, &space, &mut rng);
            let mut count = [0usize; 5];
            // 20 cycles of 5 + turns steps, begun anywhere in a cycle.
            for _ in 0..(5 + turns) * 20 {
                count[planner.step(&space, &mut rng).tree.index()] += 1;
            }
            assert!(!planner.is_connected(), "the box has no door");
            assert!(count[1..].iter().all(|&c| (19..=21).contains(&c)), "{count:?}");
            let boxed = (1 + turns) * 19..=(1 + turns) * 21;
            assert!(boxed.contains(&count[0]), "{count:?}");
        }
    }

    /// Regression: a link's pair cost was summed `g_v + (g_u + c)` when made and `(g_lo + c) + g_hi` when
    /// recomputed, so a refresh could raise a pair's cost by one ulp. Both now sum in one order.
    #[test]
    fn link_costs_are_summed_as_recomputation_sums_them() {
        let (space, landmarks) = disc_world();
        let mut checked = 0;
        for seed in 0..12 {
            let mut planner = MultiTree::new(Config::for_space(&space), &landmarks, &space).unwrap();
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            for _ in 0..800 {
                planner.step(&space, &mut rng);
                for pair in &planner.pairs {
                    if pair.best_link.is_none() {
                        continue;
                    }
                    let (lo, hi) = (&planner.trees[pair.lo].tree, &planner.trees[pair.hi].tree);
                    let mut fresh = pair.clone();
                    fresh.recompute(|x| lo.cost(x), |x| hi.cost(x), 1.0e9, usize::MAX, false);
                    if pair.epochs == (lo.cost_epoch(), hi.cost_epoch()) {
                        // No rewiring since the cached value was made: it must be the recomputed one exactly.
                        assert_eq!(fresh.best.to_bits(), pair.best.to_bits());
                        checked += 1;
                    } else {
                        assert!(fresh.best <= pair.best);
                    }
                }
            }
        }
        assert!(checked > 10, "{checked}");
    }
}
