//! [`BiTrrtStar`]: bidirectional T-RRT* between two points, anytime.
//!
//! Two trees, rooted at the start and at the goal, take turns; each extension is a T-RRT* step
//! ([`crate::extend`]), and every new vertex looks for a connection to the other tree in its RRT* ball. The
//! best connection `g_s(u) + c(u, v) + g_g(v)` is kept and improves as both trees rewire. This is the
//! multi-tree of [`crate::MultiTree`] with two landmarks (its `landmark_bias` is the usual goal bias here),
//! so the two planners share every line of growth and connection code: the isolated-TP baseline of DA-TPP
//! runs one of these per action, and a comparison against the multi-tree measures only what sharing trees
//! between pairs buys.
//!
//! Compared with OMPL's BiTRRT (`ALGORITHMS.md` section 2a), connections are single segments inside the
//! RRT* ball rather than greedy transition-tested extension chains toward the other tree's nearest vertex,
//! and the trees rewire (it is a T-RRT*, not a T-RRT). Edge costs are symmetric (eq. 1 with midpoint
//! samples), so the goal tree needs no reversed cost evaluation.
//!
//! # Example
//! ```
//! use rand::SeedableRng;
//! use rand_chacha::ChaCha8Rng;
//! use tpp_geom::{point, Bounds, CostParams, Shape, Space};
//! use tpp_trrt::{BiTrrtStar, Config, Planner};
//!
//! let mut space = Space::new(Bounds::new(point(0.0, 0.0), point(20.0, 10.0)), 0.3, CostParams::default());
//! space.add_obstacle(&Shape::Rect { min: point(9.0, 0.0), max: point(11.0, 7.0) });
//! space.build_field(0.1);
//! let mut planner = BiTrrtStar::new(Config::for_space(&space), point(2.0, 2.0), point(18.0, 2.0), &space.fast()).unwrap();
//! let mut rng = ChaCha8Rng::seed_from_u64(7);
//! planner.run_iterations(3000, &space.fast(), &mut rng);
//! let path = planner.best_path(&space).expect("the wall leaves a gap at the top");
//! assert_eq!(path.points[0], point(2.0, 2.0));
//! assert!(space.score_path(&path.points).valid);
//! ```

use rand_chacha::ChaCha8Rng;
use tpp_geom::{CostSpace, Point, Real, Space};

use crate::config::{Config, ConfigError};
use crate::multi::{ForestDefect, LandmarkId, MultiTree, Step};
use crate::path::PlannedPath;
use crate::planner::Planner;
use crate::tree::Tree;

const START: LandmarkId = LandmarkId(0);
const GOAL: LandmarkId = LandmarkId(1);

/// Bidirectional T-RRT*; see the module docs.
#[derive(Clone, Debug)]
pub struct BiTrrtStar {
    forest: MultiTree,
}

impl BiTrrtStar {
    /// Trees at `start` and `goal`. Fails when `config` is out of range or either point is not free.
    pub fn new(config: Config, start: Point, goal: Point, space: &impl CostSpace) -> Result<Self, ConfigError> {
        Ok(Self {
            forest: MultiTree::new(config, &[start, goal], space)?,
        })
    }

    /// One iteration (the trees alternate).
    pub fn step(&mut self, space: &impl CostSpace, rng: &mut ChaCha8Rng) -> Step {
        self.forest.step(space, rng)
    }

    /// True once the trees are connected.
    pub fn is_solved(&self) -> bool {
        self.forest.is_connected()
    }

    /// Iterations run so far.
    pub fn iterations(&self) -> u64 {
        self.forest.iterations()
    }

    /// The iteration at which the trees first connected.
    pub fn iterations_to_solution(&self) -> Option<u64> {
        self.forest.iterations_to_connected()
    }

    /// Vertices in both trees.
    pub fn vertex_count(&self) -> usize {
        self.forest.vertex_count()
    }

    /// The best search cost so far, never rising while the space does not change.
    pub fn best_cost(&mut self) -> Option<Real> {
        self.forest.pair_cost(START, GOAL)
    }

    /// The best path from start to goal, post-processed and scored exactly in `exact`.
    pub fn best_path(&mut self, exact: &Space) -> Option<PlannedPath> {
        self.forest.best_path(START, GOAL, exact)
    }

    /// The start tree.
    pub fn start_tree(&self) -> &Tree {
        self.forest.tree(START)
    }

    /// The goal tree.
    pub fn goal_tree(&self) -> &Tree {
        self.forest.tree(GOAL)
    }

    /// The two-tree forest underneath (links, repair access, space changes).
    pub fn forest_mut(&mut self) -> &mut MultiTree {
        &mut self.forest
    }

    /// Bytes held by both trees and the links.
    pub fn memory_bytes(&self) -> usize {
        self.forest.memory_bytes()
    }

    /// Checks both trees and the connection bookkeeping against `space` ([`MultiTree::validate`]).
    pub fn validate(&self, space: &impl CostSpace) -> Result<(), ForestDefect> {
        self.forest.validate(space)
    }
}

impl Planner for BiTrrtStar {
    fn iterate(&mut self, space: &impl CostSpace, rng: &mut ChaCha8Rng) {
        self.step(space, rng);
    }

    fn iterations_run(&self) -> u64 {
        self.iterations()
    }

    fn solved_at(&self) -> Option<u64> {
        self.iterations_to_solution()
    }
}
