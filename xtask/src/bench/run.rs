//! Running the suite: the worlds, the three planners on each, the files and figures.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use tpp_geom::generate::{generate, GeneratorConfig, Layout, WorldKind};
use tpp_geom::World;
use tpp_supervisor::base::{self, BaseConfig, PlanBudget};
use tpp_supervisor::defaults::NOMINAL_ITERATIONS_PER_SECOND;
use tpp_supervisor::solver::{TaskPlannerKind, TaskSolver};
use tpp_trrt::field_spacing;

use super::mission::{solve_order, TaskPlannerChoice};
use super::report::Trial;
use super::score::{score_mission, scoring_space, PlannedMove, Score};
use crate::baselines::{isolated, up2ta};

/// The planners, in report order: DA-TPP; isolated TP at equal total work (DA-TPP's iterations spread over
/// the moves it plans) and at equal work per pair (each move gets what DA-TPP's two trees of a pair get);
/// UP2TA.
pub const PLANNERS: [&str; 4] = ["da-tpp", "isolated-tp", "isolated-tp-pair", "up2ta"];

/// One world of the suite.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct WorldSpec {
    /// Side in metres.
    pub size: u32,
    /// `cluttered` or `structured`.
    pub kind: String,
    /// Seed.
    pub seed: u64,
}

impl WorldSpec {
    /// Generates the world: structured worlds alternate rooms (even seeds) and blocks (odd seeds).
    pub fn world(&self, landmarks: usize) -> Result<World> {
        let kind = match self.kind.as_str() {
            "cluttered" => WorldKind::Cluttered,
            _ => WorldKind::Structured(if self.seed.is_multiple_of(2) {
                Layout::Rooms
            } else {
                Layout::Blocks
            }),
        };
        let mut config = GeneratorConfig::for_size(kind, f64::from(self.size));
        config.landmarks = landmarks;
        config.seed = self.seed;
        generate(&config).with_context(|| format!("generating {} {} seed {}", self.size, self.kind, self.seed))
    }
}

/// The suite's settings.
#[derive(Clone, Debug)]
pub struct Suite {
    /// The worlds.
    pub worlds: Vec<WorldSpec>,
    /// Landmarks per world, the base included.
    pub landmarks: usize,
    /// Task planner of every planner.
    pub task_planner: TaskPlannerChoice,
    /// Nominal seconds of DA-TPP path planning per size (converted to iterations).
    pub budget_scale: f64,
}

/// DA-TPP's path-layer budget on an `size` metre world, in multi-tree iterations: `scale * sqrt(size / 50)`
/// nominal seconds (1, 1.41 and 2.45 s at 50, 100 and 300 m for `scale` 1), at the supervisor's
/// `NOMINAL_ITERATIONS_PER_SECOND`. The square root keeps the budget growing with the map while the paper's
/// point, a multi-tree that stays fast as the map grows, is tested rather than bought with more time.
pub fn da_tpp_iterations(size: u32, scale: f64) -> u64 {
    let secs = (f64::from(size) / 50.0).sqrt() * scale;
    (secs * NOMINAL_ITERATIONS_PER_SECOND as f64).round() as u64
}

fn kind_of(choice: TaskPlannerChoice) -> TaskPlannerKind {
    match choice {
        TaskPlannerChoice::Native => TaskPlannerKind::Native,
        TaskPlannerChoice::Lpg => TaskPlannerKind::Lpg,
    }
}

/// What a planner run gives back: its moves (or why it failed) and the seconds it spent preprocessing, for a
/// planner that builds something before its queries (UP2TA's grid).
struct Outcome {
    moves: Result<Vec<PlannedMove>, String>,
    preprocessing_s: Option<f64>,
}

impl From<Result<Vec<PlannedMove>, String>> for Outcome {
    fn from(moves: Result<Vec<PlannedMove>, String>) -> Self {
        Self {
            moves,
            preprocessing_s: None,
        }
    }
}

fn trial(spec: &WorldSpec, planner: &str, time: f64, world: &World, outcome: Outcome) -> Trial {
    let space = scoring_space(world);
    let preprocessing_s = outcome.preprocessing_s;
    let score = match outcome.moves {
        Ok(m) => score_mission(world, &space, &m),
        Err(reason) => Score::Invalid(reason),
    };
    let (cost, length, failure) = match score {
        Score::Valid { cost, length } => (Some(cost), Some(length), None),
        Score::Invalid(r) => (None, None, Some(r)),
    };
    Trial {
        size: spec.size,
        kind: spec.kind.clone(),
        seed: spec.seed,
        planner: planner.to_owned(),
        planning_time_s: time - preprocessing_s.unwrap_or(0.0),
        preprocessing_s,
        valid: cost.is_some(),
        cost,
        length,
        failure,
    }
}

fn run_da_tpp(world: &World, suite: &Suite, spec: &WorldSpec) -> Outcome {
    da_tpp_moves(world, suite, spec).into()
}

fn da_tpp_moves(world: &World, suite: &Suite, spec: &WorldSpec) -> Result<Vec<PlannedMove>, String> {
    let config = BaseConfig {
        budget: PlanBudget::Iterations(da_tpp_iterations(spec.size, suite.budget_scale)),
        seed: spec.seed,
    };
    let solver = TaskSolver::new(kind_of(suite.task_planner), spec.seed);
    let plan = base::plan(world, &config, &solver).map_err(|e| e.to_string())?;
    if !plan.sequence.unreachable.is_empty() {
        return Err(format!("{} landmark(s) unreachable", plan.sequence.unreachable.len()));
    }
    plan.sequence
        .moves()
        .map(|m| match m.from {
            tpp_supervisor::plan::Place::Landmark(from) => Ok(PlannedMove {
                from,
                to: m.to,
                path: m.path.clone(),
            }),
            tpp_supervisor::plan::Place::Temporary { .. } => {
                Err("a base plan starts from a temporary landmark".to_owned())
            }
        })
        .collect()
}

fn isolated_with(world: &World, suite: &Suite, spec: &WorldSpec, work: isolated::Work) -> Outcome {
    let mut space = scoring_space(world);
    space.build_field(field_spacing(&world.bounds));
    let solver = TaskSolver::new(kind_of(suite.task_planner), spec.seed);
    isolated::plan(world, &space, &solver, work, 20, spec.seed).into()
}

/// Isolated TP at equal total work: DA-TPP's whole iteration budget, spread over the moves it plans.
fn run_isolated(world: &World, suite: &Suite, spec: &WorldSpec) -> Outcome {
    let total = da_tpp_iterations(spec.size, suite.budget_scale);
    isolated_with(world, suite, spec, isolated::Work::Total(total))
}

/// Isolated TP at equal work per pair: each move gets the iterations DA-TPP's two trees of that pair get,
/// `2 / n` of the total for `n` landmarks (the multi-tree grows its trees in turn).
fn run_isolated_pair(world: &World, suite: &Suite, spec: &WorldSpec) -> Outcome {
    let total = da_tpp_iterations(spec.size, suite.budget_scale);
    let n = world.landmarks.len().max(2) as u64;
    isolated_with(world, suite, spec, isolated::Work::PerMove((2 * total / n).max(100)))
}

/// UP2TA; the grid build is preprocessing, timed apart from the queries (all-pairs Theta*, task order).
fn run_up2ta(world: &World, suite: &Suite, spec: &WorldSpec) -> Outcome {
    let space = scoring_space(world);
    let config = up2ta::Up2taConfig::default();
    let t0 = Instant::now();
    let grid = up2ta::build_grid(&space, &config);
    let preprocessing_s = Some(t0.elapsed().as_secs_f64());
    let search = up2ta::search_all_pairs_on(&grid, world, &space, &config);
    let solver = TaskSolver::new(kind_of(suite.task_planner), spec.seed);
    let moves = solve_order(world, |i, j| search.cost(i, j), &solver)
        .map_err(|e| format!("{e} on the grid"))
        .and_then(|order| {
            isolated::moves_from_paths(&order, |a, b| search.paths[a.index()][b.index()].clone())
                .ok_or_else(|| "the task order uses a move the grid search did not find".to_owned())
        });
    Outcome { moves, preprocessing_s }
}

/// Runs every planner on one world, one after the other (so each is timed alone on its thread).
fn run_world(spec: &WorldSpec, suite: &Suite) -> Vec<Trial> {
    let world = match spec.world(suite.landmarks) {
        Ok(w) => w,
        Err(e) => {
            return PLANNERS
                .iter()
                .map(|p| Trial {
                    size: spec.size,
                    kind: spec.kind.clone(),
                    seed: spec.seed,
                    planner: (*p).to_owned(),
                    planning_time_s: 0.0,
                    preprocessing_s: None,
                    cost: None,
                    length: None,
                    valid: false,
                    failure: Some(format!("{e:#}")),
                })
                .collect()
        }
    };
    type Runner = fn(&World, &Suite, &WorldSpec) -> Outcome;
    let runners: [(&str, Runner); 4] = [
        ("da-tpp", run_da_tpp),
        ("isolated-tp", run_isolated),
        ("isolated-tp-pair", run_isolated_pair),
        ("up2ta", run_up2ta),
    ];
    runners
        .iter()
        .map(|(name, run)| {
            let t0 = Instant::now();
            let outcome = run(&world, suite, spec);
            let time = t0.elapsed().as_secs_f64();
            trial(spec, name, time, &world, outcome)
        })
        .collect()
}

/// Runs the suite on `jobs` threads with a progress bar; trials come back sorted by world and planner.
pub fn run_suite(suite: &Suite, jobs: usize) -> Result<Vec<Trial>> {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(jobs.max(1)).build()?;
    // The bar counts work, not worlds: a world weighs what its size costs (growth budgets grow with the side,
    // UP2TA's grid with the area), so the estimate of the time left holds when the large worlds come last.
    let weight = |spec: &WorldSpec| u64::from(spec.size) + u64::from(spec.size).pow(2) / 600;
    let bar = ProgressBar::new(suite.worlds.iter().map(weight).sum());
    bar.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {percent}% of the suite, about {eta} left {msg}")
            .expect("the template is valid")
            .progress_chars("=> "),
    );
    let mut trials: Vec<Trial> = pool.install(|| {
        suite
            .worlds
            .par_iter()
            .flat_map_iter(|spec| {
                let t = run_world(spec, suite);
                bar.inc(weight(spec));
                t
            })
            .collect()
    });
    bar.finish_and_clear();
    let rank = |p: &str| PLANNERS.iter().position(|q| *q == p).unwrap_or(usize::MAX);
    trials
        .sort_by(|a, b| (a.size, &a.kind, a.seed, rank(&a.planner)).cmp(&(b.size, &b.kind, b.seed, rank(&b.planner))));
    Ok(trials)
}

/// A fresh output folder under `target/bench/`.
pub fn fresh_dir(root: &Path) -> Result<PathBuf> {
    let stamp = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs())
        .unwrap_or(0);
    for k in 0.. {
        let dir = root.join(format!("run-{stamp}-{k}"));
        if !dir.exists() {
            std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
            return Ok(dir);
        }
    }
    unreachable!("some suffix is free")
}
