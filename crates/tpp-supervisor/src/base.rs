//! The base planner of the paper's Fig. 1: the multi-tree T-RRT* until the landmark graph is connected and
//! the budget is spent, the cost matrix of the best pair paths, the task planner, and the action-motion
//! sequence with the real paths.
//!
//! # Budget and deadline
//! [`PlanBudget::WallClock`] (`--time SECS`) is a deadline counted from the start of the command
//! ([`Deadline`]): the proof of sealed landmarks ([`tpp_geom::seal`]) may use the first
//! [`SEAL_SHARE`] of it, the trees grow until [`GROW_SHARE`] of it (on until [`LATE_GROW_SHARE`] while the
//! required landmarks are not connected), both ending earlier with many landmarks ([`growth_shares`]: the
//! post-processing needs time per pair), and post-processing of the pairs the task plan uses, alternating
//! with the task planner, runs until [`POST_SHARE`]; pairs whose post-processing that cut off are scored
//! exactly for a last solve until [`SETTLE_SHARE`] (`base/tasks.rs`); when planning left time before
//! [`POST_SHARE`] (a long budget), the trees grow into it and planning runs again ([`SPARE_ROUNDS`]). The
//! rest is the slack of expansion and output. Nothing grows past the deadline. [`PlanBudget::Iterations`] is the same work
//! without a clock: exactly that many iterations, then post-processing to the end, so a run is
//! reproducible byte for byte.
//!
//! A required landmark (start, goal, task landmark) proven sealed is `unreachable`; one that is not served
//! but not proven sealed is `unconnected` ([`PlanMeta::unconnected`]). When a required landmark is sealed
//! no plan can be feasible, so a wall-clock run grows only for [`SEALED_GROWTH_S`] more.
//!
//! # Post-processing that does not grow with N^2
//! The task planner first sees the search costs of the raw tree paths, each pair's the cheaper of its own
//! trees' connection and its route over the forest as one roadmap ([`MultiTree::refresh_roadmap`]: through
//! other landmarks' trees, which on maps of rooms is most of what a short budget gains); the pairs its order uses are then
//! post-processed (side by side, [`MultiTree::best_paths_of`]) and scored exactly, and the task planner runs
//! again on the improved costs (warm, from the order before), until its order uses only post-processed
//! pairs or the time is up (at most [`POST_ROUNDS`] rounds; the first solve at most [`FIRST_SOLVE_SHARE`]).
//! Only pairs that matter, and only those that changed, are post-processed.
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
use tpp_trrt::{field_spacing, ChaCha8Rng, Config, ConfigError, MultiTree, PlannedPath, Planner};

mod budget;
mod tasks;
pub use budget::{
    growth_shares, Deadline, PlanBudget, FIRST_SOLVE_SHARE, GROW_SHARE, LATE_CHECK_MS, LATE_GROW_SHARE,
    POST_RESERVE_MAX, POST_RESERVE_PER_LANDMARK_S, POST_ROUNDS, POST_SHARE, SEALED_GROWTH_S, SEAL_CELL_CAP, SEAL_SHARE,
    SETTLE_ROUNDS, SETTLE_SHARE, SPARE_MARGIN, SPARE_ROUNDS, TASK_MIN_MS,
};
use tasks::plan_with_spare_time;

use crate::mission::{expand, ExpandError, PairPaths, RobotAt, TaskBook};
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
        Self::in_space(world, Space::from_world(world, ObstacleSet::Known), seed)
    }

    /// Like [`PathLayer::new`], in `space`, the space of `world`'s known obstacles already built (its
    /// clearance field is built here).
    ///
    /// # Errors
    /// As [`PathLayer::new`].
    pub fn in_space(world: &World, mut space: Space, seed: u64) -> Result<Self, BaseError> {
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

    /// Grows the trees: exactly `n` iterations for [`PlanBudget::Iterations`], else until `until` (see the
    /// module docs). Never past the budget.
    pub fn grow_for_plan(&mut self, budget: PlanBudget, until: Option<Instant>) -> Growth {
        let fast = self.space.fast();
        let progress = self.planner.solve(&budget.termination(until), &fast, &mut self.rng);
        Growth {
            iterations: progress.iterations,
            connected: self.required_connected(),
        }
    }

    /// Grows until the required landmarks are connected or `until`, looking every [`LATE_CHECK_MS`] (or
    /// until the thread's [`tpp_trrt::watch::Watch`] is stopped); returns the iterations run.
    pub fn grow_until_connected(&mut self, until: Instant) -> u64 {
        let before = self.planner.iterations();
        while !self.required_connected() && Instant::now() < until && !tpp_trrt::watch::stop_requested() {
            let fast = self.space.fast();
            let end = until.min(Instant::now() + Duration::from_millis(LATE_CHECK_MS));
            self.planner.run_until(end, &fast, &mut self.rng);
        }
        self.planner.iterations() - before
    }

    /// The required landmarks (start, goal, task landmarks) proven unreachable from the start
    /// ([`tpp_geom::sealed_targets`] in the known map), searching until `until` at most.
    pub fn sealed_required(&self, start: usize, until: Option<Instant>) -> Vec<usize> {
        let targets: Vec<usize> = self.required.iter().copied().filter(|&i| i != start).collect();
        let points: Vec<Point> = targets
            .iter()
            .map(|&i| self.planner.landmark(LandmarkId::from_index(i)))
            .collect();
        let at = self.planner.landmark(LandmarkId::from_index(start));
        let sealed = tpp_geom::sealed_targets(&self.space, at, &points, SEAL_CELL_CAP, until);
        targets
            .into_iter()
            .zip(sealed)
            .filter(|(_, s)| *s)
            .map(|(i, _)| i)
            .collect()
    }

    /// The pair table the task planner sees: every pair's post-processed path where it has one, else its raw
    /// tree path with its search cost (an estimate; only post-processed paths leave the program).
    pub fn pair_estimates(&mut self) -> PairPaths {
        let n = self.landmarks;
        let mut pairs = PairPaths::new(n);
        // One refresh for all pairs: asking pair by pair is quadratic in the pair count.
        for (la, lb, raw) in self.planner.search_paths() {
            let (a, b) = (la.index(), lb.index());
            if a >= n || b >= n {
                continue;
            }
            let path = self.planner.processed_path(la, lb).or_else(|| {
                raw.map(|sp| PlannedPath {
                    length: sp.points.windows(2).map(|w| (w[1] - w[0]).norm()).sum(),
                    points: sp.points,
                    cost: sp.cost,
                })
            });
            pairs.set(a, b, path);
        }
        pairs
    }

    /// Post-processes `used` pairs (see [`MultiTree::best_paths_of`]) and stores them in `pairs`; returns
    /// how many were not yet current.
    pub fn process_pairs(&mut self, used: &[(usize, usize)], pairs: &mut PairPaths, until: Option<Instant>) -> usize {
        let all: Vec<(LandmarkId, LandmarkId)> = used
            .iter()
            .map(|&(a, b)| (LandmarkId::from_index(a), LandmarkId::from_index(b)))
            .collect();
        let current = self.planner.paths_current(&all);
        let idx: Vec<(LandmarkId, LandmarkId)> = all
            .into_iter()
            .zip(current)
            .filter(|&(_, c)| !c)
            .map(|(p, _)| p)
            .collect();
        if idx.is_empty() {
            return 0;
        }
        let paths = self.planner.best_paths_of(&idx, &self.space, until);
        for (&(a, b), path) in idx.iter().zip(paths) {
            if path.is_some() {
                pairs.set(a.index(), b.index(), path);
            }
        }
        idx.len()
    }

    /// The path of every pair of world landmarks as it stands after a change of the space (global
    /// re-planning): a pair whose kept path is gone (blocked) is post-processed again, side by side
    /// ([`MultiTree::best_paths_of`]); every other keeps its post-processed path, still valid and scored
    /// exactly in [`PathLayer::space`] (a cheaper one the trees found since is the anytime loop's to take).
    pub fn kept_pair_paths(&mut self) -> PairPaths {
        let n = self.landmarks;
        let mut gone = Vec::new();
        for a in (0..n).map(LandmarkId::from_index) {
            for b in (a.index() + 1..n).map(LandmarkId::from_index) {
                if !self.planner.path_is_current(a, b) && self.planner.processed_path(a, b).is_none() {
                    gone.push((a, b));
                }
            }
        }
        if !gone.is_empty() {
            self.planner.best_paths_of(&gone, &self.space, None);
        }
        let mut pairs = PairPaths::new(n);
        for a in 0..n {
            for b in a + 1..n {
                let path = self
                    .planner
                    .processed_path(LandmarkId::from_index(a), LandmarkId::from_index(b));
                pairs.set(a, b, path);
            }
        }
        pairs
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
            .best_path(LandmarkId::from_index(a), LandmarkId::from_index(b), &self.space)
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

/// Runs the base planner on `world` (see the module docs), its clock starting now.
///
/// # Errors
/// A [`BaseError`] when the path layer cannot start or the task layer fails; an unreachable task landmark is
/// not an error (the sequence lists it in `unreachable`).
pub fn plan(world: &World, config: &BaseConfig, solver: &TaskSolver) -> Result<BasePlan, BaseError> {
    plan_from(world, config, solver, Instant::now())
}

/// [`plan`] with the clock started at `started` (the start of the command, so loading counts).
///
/// # Errors
/// As [`plan`].
pub fn plan_from(
    world: &World,
    config: &BaseConfig,
    solver: &TaskSolver,
    started: Instant,
) -> Result<BasePlan, BaseError> {
    plan_in(
        world,
        Space::from_world(world, ObstacleSet::Known),
        config,
        solver,
        started,
    )
}

/// [`plan_from`] in `space`, the space of `world`'s known obstacles already built (`plan` builds it
/// once, for the check of `validate` and for the planner).
///
/// # Errors
/// As [`plan_from`].
pub fn plan_in(
    world: &World,
    space: Space,
    config: &BaseConfig,
    solver: &TaskSolver,
    started: Instant,
) -> Result<BasePlan, BaseError> {
    let mut layer = PathLayer::in_space(world, space, config.seed)?;
    // The shares split what loading and the clearance field left: on a map of half a million obstacles
    // that is most of a short deadline, and shares of the whole had all passed before growth began.
    let deadline = Deadline::new(started, config.budget).rest_from(Instant::now());
    let start = world.mission.start.index();
    let sealed = layer.sealed_required(start, deadline.at(SEAL_SHARE));
    // Many landmarks need more time for post-processing and task planning: growth ends earlier.
    let budget_s = match deadline.budget {
        PlanBudget::WallClock(d) => d.as_secs_f64(),
        PlanBudget::Iterations(_) => Real::INFINITY,
    };
    let (grow_share, late_share) = growth_shares(layer.required.len(), budget_s);
    let mut grow_until = deadline.at(grow_share);
    if !sealed.is_empty() {
        let soon = Instant::now() + Duration::from_secs_f64(SEALED_GROWTH_S);
        grow_until = grow_until.map(|g| g.min(soon));
    }
    let mut growth = layer.grow_for_plan(config.budget, grow_until);
    // The budget adapts: while the required landmarks are not connected, growth takes time from
    // post-processing (which would have nothing to work on) up to LATE_GROW_SHARE.
    if let (true, false, Some(late)) = (sealed.is_empty(), growth.connected, deadline.at(late_share)) {
        growth.iterations += layer.grow_until_connected(late);
        growth.connected = layer.required_connected();
    }
    let book = TaskBook::new(world);
    let at = RobotAt::Landmark(world.mission.start);
    let may_grow = sealed.is_empty();
    let ((pairs, problem, solved), spare) =
        plan_with_spare_time(world, &mut layer, (&book, &at), solver, &deadline, may_grow)?;
    growth.iterations += spare;
    let Solved {
        plan: task_plan,
        planner,
        note,
    } = solved;
    let sequence = expand(world, &task_plan, &pairs, &book, &at, &layer.space)?;
    let unconnected = sequence
        .unreachable
        .iter()
        .copied()
        .filter(|id| !sealed.contains(&id.index()))
        .collect();
    let meta = PlanMeta {
        seed: config.seed,
        task_planner: planner.to_string(),
        task_planner_note: note,
        planning_time_s: started.elapsed().as_secs_f64(),
        iterations: growth.iterations,
        vertices: layer.planner.vertex_count(),
        unconnected,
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
