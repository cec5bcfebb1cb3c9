//! The base planner of the paper's Fig. 1: the multi-tree T-RRT* until the landmark graph is connected and
//! the budget is spent, the cost matrix of the best pair paths, the task planner, and the action-motion
//! sequence with the real paths.
//!
//! # Budget
//! The budget counts multi-tree iterations ([`PlanBudget::Iterations`]; `--time SECS` buys
//! `SECS * NOMINAL_ITERATIONS_PER_SECOND`, see [`crate::defaults`]), so a run is reproducible; the planner keeps
//! iterating past it until the landmarks the mission needs (the start, the goal and every landmark with a
//! task) lie in one component of the graph of found pairs, but never past [`CONNECT_CAP_FACTOR`] times the
//! budget. Pairs still unconnected then stay infinite and the task planner reports the landmarks it cannot
//! serve as unreachable. [`PlanBudget::WallClock`] does the same in wall-clock time (not reproducible).
//!
//! Landmarks without tasks are not needed for connectivity: the robot may pass through them, but a walled-in
//! landmark that nobody must visit does not hold the plan back.
//!
//! # Costs
//! The trees search in the clearance field ([`tpp_geom::Space::fast`]); the pair paths are post-processed and
//! re-scored with the exact [`Space`], and those exact costs fill the task planner's matrix, so every cost
//! in the plan is the section-1 cost of its path.

use std::time::{Duration, Instant};

use rand::SeedableRng;
use tpp_geom::{LandmarkId, ObstacleSet, Point, Real, Space, World};
use tpp_task::{ProblemError, TaskError, TaskPlan, TaskProblem};
use tpp_trrt::{field_spacing, ChaCha8Rng, Config, ConfigError, LandmarkIndex, MultiTree};

use crate::defaults::{
    CONNECT_CAP_FACTOR, CONNECT_CHUNK_ITERATIONS, MIN_CAP_BASE_ITERATIONS, NOMINAL_ITERATIONS_PER_SECOND,
};
use crate::mission::{expand, task_problem, ExpandError, PairPaths, RobotAt, TaskBook};
use crate::plan::{ActionSequence, PlanMeta};
use crate::solver::{Solved, TaskSolver};

/// Why the base planner gave no plan. An unreachable landmark is not an error: the plan lists it.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum BaseError {
    /// The path layer could not be set up (a landmark that is not free, a configuration out of range).
    #[error("the path planner could not start: {0}")]
    Config(#[from] ConfigError),
    /// The task problem could not be built.
    #[error("the task problem is malformed: {0}")]
    Problem(#[from] ProblemError),
    /// The task planner failed (and so did the native fallback).
    #[error("the task planner failed: {0}")]
    Task(#[from] TaskError),
    /// The task plan could not be expanded into moves.
    #[error("{0}")]
    Expand(#[from] ExpandError),
}

/// How long the path layer grows before the first plan.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PlanBudget {
    /// This many multi-tree iterations (reproducible).
    Iterations(u64),
    /// This much wall-clock time (not reproducible).
    WallClock(Duration),
}

impl PlanBudget {
    /// The budget `--time secs` buys: `secs * NOMINAL_ITERATIONS_PER_SECOND` iterations, or `secs` of wall
    /// time when `wall_clock`. `secs` must be finite and >= 0 (the command line checks it); anything else
    /// counts as 0.
    pub fn from_secs(secs: Real, wall_clock: bool) -> Self {
        let secs = if secs.is_finite() && secs > 0.0 { secs } else { 0.0 };
        if wall_clock {
            PlanBudget::WallClock(Duration::try_from_secs_f64(secs).unwrap_or(Duration::ZERO))
        } else {
            PlanBudget::Iterations((secs * NOMINAL_ITERATIONS_PER_SECOND as Real).round() as u64)
        }
    }
}

/// What growing the path layer did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Growth {
    /// Iterations run in this call.
    pub iterations: u64,
    /// True when the landmarks the mission needs are connected.
    pub connected: bool,
}

/// The path layer: one T-RRT* tree per landmark, the map it grows in, and its random stream.
///
/// Trees `0..n` are the world's landmarks in file order; trees added later (temporary landmarks of global
/// re-planning) come after them.
#[derive(Clone, Debug)]
pub struct PathLayer {
    /// The multi-tree planner.
    pub planner: MultiTree,
    /// The map the trees grow in: the known obstacles (plus those made permanent by global re-planning),
    /// with a clearance field for the search.
    pub space: Space,
    /// The random stream of the growth.
    pub rng: ChaCha8Rng,
    landmarks: usize,
    required: Vec<usize>,
}

impl PathLayer {
    /// One tree per landmark of `world`, in the space of its known obstacles, seeded with `seed`.
    ///
    /// # Errors
    /// [`BaseError::Config`] when a landmark is not free in the known map.
    pub fn new(world: &World, seed: u64) -> Result<Self, BaseError> {
        let mut space = Space::from_world(world, ObstacleSet::Known);
        space.build_field(field_spacing(&world.bounds));
        let points: Vec<Point> = world.landmarks.iter().map(|l| l.at).collect();
        let planner = MultiTree::new(Config::for_space(&space), &points, &space.fast())?;
        let mut required: Vec<usize> = world
            .landmarks
            .iter()
            .enumerate()
            .filter(|(_, l)| !l.tasks.is_empty())
            .map(|(i, _)| i)
            .collect();
        required.push(world.mission.start.index());
        required.extend(world.mission.goal.map(LandmarkId::index));
        required.sort_unstable();
        required.dedup();
        Ok(Self {
            planner,
            space,
            rng: ChaCha8Rng::seed_from_u64(seed),
            landmarks: world.landmarks.len(),
            required,
        })
    }

    /// Number of world landmarks (the first trees).
    pub fn landmark_count(&self) -> usize {
        self.landmarks
    }

    /// Runs `n` iterations of the multi-tree planner.
    pub fn grow(&mut self, n: u64) {
        let fast = self.space.fast();
        self.planner.run_iterations(n, &fast, &mut self.rng);
    }

    /// True when the start, the goal and every task landmark lie in one component of the found pairs.
    pub fn required_connected(&mut self) -> bool {
        if self.planner.is_connected() {
            return true;
        }
        let n = self.landmarks;
        let mut parent: Vec<usize> = (0..self.planner.landmark_count()).collect();
        fn root(parent: &mut [usize], mut i: usize) -> usize {
            while parent[i] != i {
                parent[i] = parent[parent[i]];
                i = parent[i];
            }
            i
        }
        for pc in self.planner.best_costs() {
            if pc.cost.is_some() {
                let (a, b) = (
                    root(&mut parent, pc.pair.0.index()),
                    root(&mut parent, pc.pair.1.index()),
                );
                parent[a.max(b)] = a.min(b);
            }
        }
        let Some(&first) = self.required.first() else {
            return true;
        };
        let r = root(&mut parent, first);
        self.required
            .clone()
            .into_iter()
            .filter(|&i| i < n)
            .all(|i| root(&mut parent, i) == r)
    }

    /// Grows the trees for `budget`, then on until the needed landmarks are connected, but at most
    /// [`CONNECT_CAP_FACTOR`] times the budget (see the module docs).
    pub fn grow_for_plan(&mut self, budget: PlanBudget) -> Growth {
        let before = self.planner.iterations();
        match budget {
            PlanBudget::Iterations(n) => {
                self.grow(n);
                let cap = CONNECT_CAP_FACTOR.saturating_mul(n.max(MIN_CAP_BASE_ITERATIONS));
                while !self.required_connected() && self.planner.iterations() - before < cap {
                    let left = cap - (self.planner.iterations() - before);
                    self.grow(left.min(CONNECT_CHUNK_ITERATIONS));
                }
            }
            PlanBudget::WallClock(d) => {
                let start = Instant::now();
                let fast = self.space.fast();
                self.planner.run_for(d, &fast, &mut self.rng);
                let cap = d.saturating_mul(CONNECT_CAP_FACTOR as u32);
                while !self.required_connected() && start.elapsed() < cap {
                    self.grow(CONNECT_CHUNK_ITERATIONS);
                }
            }
        }
        Growth {
            iterations: self.planner.iterations() - before,
            connected: self.required_connected(),
        }
    }

    /// The best path of every pair of world landmarks, post-processed and scored exactly in [`PathLayer::space`].
    pub fn pair_paths(&mut self) -> PairPaths {
        let n = self.landmarks;
        let mut pairs = PairPaths::new(n);
        for pp in self.planner.best_paths(&self.space) {
            let (a, b) = (pp.pair.0.index(), pp.pair.1.index());
            if a < n && b < n {
                pairs.set(a, b, pp.path);
            }
        }
        pairs
    }

    /// The best path between landmarks `a` and `b` (tree indices), oriented from `a` to `b`.
    pub fn pair_path(&mut self, a: usize, b: usize) -> Option<tpp_trrt::PlannedPath> {
        if a == b {
            return None;
        }
        self.planner
            .best_path(LandmarkIndex::from_index(a), LandmarkIndex::from_index(b), &self.space)
    }
}

/// Settings of one base-planner run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BaseConfig {
    /// How long the path layer grows.
    pub budget: PlanBudget,
    /// Seed of the path layer and of the task planner.
    pub seed: u64,
}

/// Everything a base-planner run produced.
#[derive(Debug)]
pub struct BasePlan {
    /// The action-motion sequence.
    pub sequence: ActionSequence,
    /// The task problem that was solved.
    pub problem: TaskProblem,
    /// The task planner's answer.
    pub task_plan: TaskPlan,
    /// The pair paths behind the cost matrix.
    pub pairs: PairPaths,
    /// The path layer, ready to keep growing (anytime).
    pub layer: PathLayer,
    /// Figures for the JSON.
    pub meta: PlanMeta,
}

/// Runs the base planner on `world` (see the module docs).
///
/// # Errors
/// A [`BaseError`] when the path layer cannot start or the task layer fails; an unreachable task landmark is
/// not an error (the sequence lists it in `unreachable`).
pub fn plan(world: &World, config: &BaseConfig, solver: &TaskSolver) -> Result<BasePlan, BaseError> {
    let start = Instant::now();
    let mut layer = PathLayer::new(world, config.seed)?;
    let growth = layer.grow_for_plan(config.budget);
    let pairs = layer.pair_paths();
    let book = TaskBook::new(world);
    let at = RobotAt::Landmark(world.mission.start);
    let problem = task_problem(world, &pairs, &book, &at)?;
    let Solved {
        plan: task_plan,
        planner,
        note,
    } = solver.solve(&problem, None)?;
    let sequence = expand(world, &task_plan, &pairs, &book, &at, &layer.space)?;
    let meta = PlanMeta {
        seed: config.seed,
        task_planner: planner.to_string(),
        task_planner_note: note,
        planning_time_s: start.elapsed().as_secs_f64(),
        iterations: growth.iterations,
        vertices: layer.planner.vertex_count(),
    };
    Ok(BasePlan {
        sequence,
        problem,
        task_plan,
        pairs,
        layer,
        meta,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::Action;
    use crate::solver::TaskPlannerKind;

    const WORLD: &str = r#"
        name = "wall"
        [bounds]
        min = [0.0, 0.0]
        max = [30.0, 20.0]
        [[obstacles]]
        shape = "rect"
        min = [14.0, 4.0]
        max = [16.0, 20.0]
        [[landmarks]]
        name = "base"
        at = [3.0, 15.0]
        [[landmarks]]
        name = "a"
        at = [27.0, 15.0]
        tasks = ["pick"]
        [[landmarks]]
        name = "b"
        at = [15.0, 1.5]
        tasks = ["drop"]
        [mission]
        start = "base"
        goal = "base"
    "#;

    #[test]
    fn budgets_from_seconds() {
        assert_eq!(
            PlanBudget::from_secs(0.5, false),
            PlanBudget::Iterations(NOMINAL_ITERATIONS_PER_SECOND / 2)
        );
        assert_eq!(PlanBudget::from_secs(f64::NAN, false), PlanBudget::Iterations(0));
        assert_eq!(
            PlanBudget::from_secs(2.0, true),
            PlanBudget::WallClock(Duration::from_secs(2))
        );
    }

    #[test]
    fn plans_round_a_wall_with_exact_costs() {
        let world = tpp_geom::parse_world(WORLD, std::path::Path::new("wall.toml")).unwrap();
        let config = BaseConfig {
            budget: PlanBudget::Iterations(3000),
            seed: 1,
        };
        let out = plan(&world, &config, &TaskSolver::new(TaskPlannerKind::Native, 1)).unwrap();
        assert!(out.sequence.is_feasible());
        let exact = Space::from_world(&world, ObstacleSet::Known);
        let mut at = world.landmark(world.mission.start).at;
        let mut tasks = 0;
        for step in &out.sequence.steps {
            match step {
                Action::Move(m) => {
                    assert_eq!(m.path[0], at);
                    let score = exact.score_path(&m.path);
                    assert!(score.valid);
                    assert_eq!(score.cost, m.cost);
                    at = *m.path.last().unwrap();
                }
                Action::Task(t) => {
                    assert_eq!(world.landmark(t.at).at, at);
                    tasks += 1;
                }
            }
        }
        assert_eq!(tasks, 2);
        assert_eq!(at, world.landmark(world.mission.start).at);
    }
}
