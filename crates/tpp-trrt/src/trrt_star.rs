//! [`TrrtStar`]: single-tree T-RRT* from a start to a goal point, anytime.
//!
//! T-RRT* (Devaurs, Siméon and Cortés, "Optimal path planning in complex cost spaces with sampling-based
//! algorithms", IEEE T-ASE 2016) is RRT* (Karaman and Frazzoli, IJRR 2011) whose extensions must pass
//! T-RRT's transition test (Jaillet, Cortés and Siméon, IEEE T-RO 2010). Each iteration samples the goal
//! with probability `landmark_bias` (goal bias), a uniform point otherwise, and makes one extension
//! ([`crate::extend`]). A vertex added within one step of the goal is followed by an extension toward the
//! goal itself; once the goal is a vertex, rewiring keeps lowering its cost.
//!
//! # Example
//! ```
//! use rand::SeedableRng;
//! use rand_chacha::ChaCha8Rng;
//! use tpp_geom::{point, Bounds, CostParams, Space};
//! use tpp_trrt::{Config, Planner, TrrtStar};
//!
//! let space = Space::new(Bounds::new(point(0.0, 0.0), point(10.0, 10.0)), 0.3, CostParams::default());
//! let mut planner = TrrtStar::new(Config::for_space(&space), point(1.0, 1.0), point(9.0, 9.0), &space).unwrap();
//! planner.run_iterations(2000, &space, &mut ChaCha8Rng::seed_from_u64(1));
//! let cost = planner.best_cost().expect("open space");
//! assert!(cost > 8.0 * 2f64.sqrt());
//! ```

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use tpp_geom::{CostSpace, Point, Real, Space};

use crate::config::{Config, ConfigError};
use crate::extend::{sample_uniform, Extender, Extension, GrowingTree};
use crate::path::{optimize_path, PlannedPath};
use crate::planner::Planner;
use crate::tree::{Tree, TreeDefect, VertexId};

/// Single-tree T-RRT*; see the module docs.
#[derive(Clone, Debug)]
pub struct TrrtStar {
    config: Config,
    tree: GrowingTree,
    extender: Extender,
    goal: Point,
    goal_vertex: Option<VertexId>,
    iterations: u64,
    iterations_to_solution: Option<u64>,
}

impl TrrtStar {
    /// A tree rooted at `start`, growing toward `goal`. Fails when `config` is out of range or either point
    /// is not free in `space`.
    pub fn new(config: Config, start: Point, goal: Point, space: &impl CostSpace) -> Result<Self, ConfigError> {
        config.validate()?;
        for (index, q) in [start, goal].into_iter().enumerate() {
            let clearance = space.clearance(q);
            if clearance.is_nan() || clearance <= 0.0 {
                return Err(ConfigError::RootNotFree {
                    index,
                    x: q.x,
                    y: q.y,
                    clearance,
                });
            }
        }
        let tree = GrowingTree::new(start, &config, space);
        let reached = (start == goal).then_some(VertexId::ROOT);
        Ok(Self {
            config,
            tree,
            extender: Extender::default(),
            goal,
            goal_vertex: reached,
            iterations: 0,
            iterations_to_solution: reached.map(|_| 0),
        })
    }

    /// One iteration; returns the extension's outcome.
    pub fn step(&mut self, space: &impl CostSpace, rng: &mut ChaCha8Rng) -> Extension {
        self.iterations += 1;
        let goal_sample = self.goal_vertex.is_none() && rng.random::<Real>() < self.config.landmark_bias;
        let q_rand = if goal_sample {
            self.goal
        } else {
            sample_uniform(space, rng)
        };
        let outcome = self.extender.extend(&mut self.tree, q_rand, &self.config, space);
        if let Extension::Added(v) = outcome {
            self.note(v);
            if self.goal_vertex.is_none() && (self.tree.tree.point(v) - self.goal).norm() <= self.config.step_size {
                if let Extension::Added(w) = self.extender.extend(&mut self.tree, self.goal, &self.config, space) {
                    self.note(w);
                }
            }
        }
        outcome
    }

    fn note(&mut self, v: VertexId) {
        if self.goal_vertex.is_none() && self.tree.tree.point(v) == self.goal {
            self.goal_vertex = Some(v);
            self.iterations_to_solution = Some(self.iterations);
        }
    }

    /// Iterations run so far.
    pub fn iterations(&self) -> u64 {
        self.iterations
    }

    /// The iteration at which the goal became a vertex.
    pub fn iterations_to_solution(&self) -> Option<u64> {
        self.iterations_to_solution
    }

    /// The goal's search cost-to-root, once reached; never rising while the space does not change.
    pub fn best_cost(&self) -> Option<Real> {
        self.goal_vertex
            .map(|v| self.tree.tree.cost(v))
            .filter(|c| c.is_finite())
    }

    /// The raw tree path from start to goal (start first, at least two points), once the goal is reached.
    pub fn tree_path(&self) -> Option<Vec<Point>> {
        let v = self.goal_vertex.filter(|&v| self.tree.tree.is_attached(v))?;
        let mut points = Vec::new();
        self.tree.tree.extend_with_path_points(v, &mut points);
        points.reverse();
        if points.len() == 1 {
            points.push(self.goal);
        }
        Some(points)
    }

    /// The tree path from start to goal, post-processed and scored exactly in `exact` (recomputed per call).
    pub fn best_path(&self, exact: &Space) -> Option<PlannedPath> {
        PlannedPath::score(optimize_path(&self.tree_path()?, exact, &self.config.path), exact)
    }

    /// The tree.
    pub fn tree(&self) -> &Tree {
        &self.tree.tree
    }

    /// The tree, for repair (`tpp-dynamic`).
    pub fn tree_mut(&mut self) -> &mut Tree {
        &mut self.tree.tree
    }

    /// The tree with its transition-test state.
    pub fn growing_tree(&self) -> &GrowingTree {
        &self.tree
    }

    /// Checks the tree against `space` ([`Tree::validate`]).
    pub fn validate(&self, space: &impl CostSpace) -> Result<(), TreeDefect> {
        self.tree.tree.validate(space)
    }
}

impl Planner for TrrtStar {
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
