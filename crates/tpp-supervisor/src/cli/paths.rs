//! `da-tpp paths WORLD [--time SECS] [--seed K] [--json]`: the path layer alone (`CONTRACTS.md` section 6).
//!
//! Builds the path layer of the world exactly as the base planner does ([`crate::base::PathLayer`]: the known
//! obstacles, a clearance field for the search, one T-RRT* tree per landmark), grows the multi-tree for the
//! budget, and prints the best path of every unordered landmark pair, post-processed and scored exactly.
//!
//! The budget follows `da-tpp plan`: `--time SECS` buys `SECS * NOMINAL_ITERATIONS_PER_SECOND` iterations
//! (see [`crate::defaults`]), so the same world, flags and seed print the same output byte for byte except the
//! two time fields; `--wall-clock` spends `SECS` of real time instead (not reproducible). Unlike `plan`, the
//! growth stops at the budget whether or not the landmarks are connected: pairs not found are `null`.
//! `time_to_connected_s` is the wall-clock time from the start of path planning (building the clearance field
//! included) to the iteration that connected the landmark graph, `null` if that never happened.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use clap::Args;
use serde::Serialize;
use tpp_geom::World;

use super::common::load_world_arg;
use super::planning::print_stdout;
use super::{CliError, CliResult, EXIT_OK};
use crate::base::{PathLayer, PlanBudget};
use crate::defaults::MAX_TIME_S;

/// Default `--time` of `da-tpp paths`, seconds.
pub const DEFAULT_PATHS_TIME_S: f64 = 2.0;

/// Arguments of `da-tpp paths`.
#[derive(Debug, Args)]
pub struct PathsArgs {
    /// The world file (TOML).
    pub world: PathBuf,
    /// Path-planning budget in seconds. It buys a fixed amount of work (multi-tree iterations at the nominal
    /// rate of docs/PERFORMANCE.md), so runs are reproducible; see --wall-clock.
    #[arg(long, value_name = "SECS", default_value_t = DEFAULT_PATHS_TIME_S)]
    pub time: f64,
    /// Seed of every random choice (default: the world's planner.seed).
    #[arg(long, value_name = "K")]
    pub seed: Option<u64>,
    /// Print the JSON of CONTRACTS.md section 6 instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Spend --time in wall-clock seconds instead of a fixed amount of work (NOT reproducible).
    #[arg(long)]
    pub wall_clock: bool,
}

/// One landmark pair, as printed.
#[derive(Debug, Serialize)]
struct PairOut<'a> {
    from: &'a str,
    to: &'a str,
    cost: Option<f64>,
    length: Option<f64>,
    path: Option<Vec<[f64; 2]>>,
}

/// The JSON of `CONTRACTS.md` section 6.
#[derive(Debug, Serialize)]
struct PathsOut<'a> {
    world: &'a str,
    seed: u64,
    time_budget_s: f64,
    connected: bool,
    time_to_connected_s: Option<f64>,
    iterations: u64,
    vertices: usize,
    pairs: Vec<PairOut<'a>>,
}

/// Grows `layer` for `budget`, returning the wall-clock time (since `start`) at which the landmark graph
/// became connected.
fn grow(layer: &mut PathLayer, budget: PlanBudget, start: Instant) -> Option<Duration> {
    let fast = layer.space.fast();
    let mut connected_at = layer.planner.is_connected().then(|| start.elapsed());
    let mut step = |layer_planner: &mut tpp_trrt::MultiTree, rng: &mut tpp_trrt::ChaCha8Rng| {
        layer_planner.step(&fast, rng);
        if connected_at.is_none() && layer_planner.is_connected() {
            connected_at = Some(start.elapsed());
        }
    };
    match budget {
        PlanBudget::Iterations(n) => {
            for _ in 0..n {
                step(&mut layer.planner, &mut layer.rng);
            }
        }
        PlanBudget::WallClock(d) => {
            let begin = Instant::now();
            while begin.elapsed() < d {
                step(&mut layer.planner, &mut layer.rng);
            }
        }
    }
    connected_at
}

/// Checks `--time`.
fn check_time(time: f64) -> Result<(), CliError> {
    if time.is_finite() && (0.0..=MAX_TIME_S).contains(&time) {
        Ok(())
    } else {
        Err(CliError::bad_input(format!(
            "--time {time} is out of range: allowed 0 to {MAX_TIME_S} seconds"
        )))
    }
}

/// The readable table printed without `--json`.
fn table(out: &PathsOut<'_>) -> String {
    let mut s = format!(
        "{}: seed {}, budget {} s, {} iterations, {} vertices; landmark graph {}\n",
        out.world,
        out.seed,
        out.time_budget_s,
        out.iterations,
        out.vertices,
        match out.time_to_connected_s {
            Some(t) => format!("connected after {t:.3} s"),
            None => "not connected".to_string(),
        }
    );
    let w = out
        .pairs
        .iter()
        .map(|p| p.from.len().max(p.to.len()))
        .max()
        .unwrap_or(4)
        .max(4);
    s.push_str(&format!(
        "{:<w$}  {:<w$}  {:>12}  {:>10}  {:>6}\n",
        "from", "to", "cost", "length", "points"
    ));
    for p in &out.pairs {
        match (p.cost, p.length, &p.path) {
            (Some(c), Some(l), Some(path)) => s.push_str(&format!(
                "{:<w$}  {:<w$}  {c:>12.3}  {l:>10.3}  {:>6}\n",
                p.from,
                p.to,
                path.len()
            )),
            _ => s.push_str(&format!(
                "{:<w$}  {:<w$}  {:>12}  {:>10}  {:>6}\n",
                p.from, p.to, "-", "-", "-"
            )),
        }
    }
    s
}

/// Plans and formats; the output text.
fn paths_output(world: &World, args: &PathsArgs) -> Result<String, CliError> {
    check_time(args.time)?;
    let seed = args.seed.unwrap_or(world.planner.seed);
    let start = Instant::now();
    let mut layer = PathLayer::new(world, seed).map_err(|e| CliError::failure(e.to_string()))?;
    let progress = crate::progress::Reporter::deadline("paths", args.time);
    let connected_at = grow(&mut layer, PlanBudget::from_secs(args.time, args.wall_clock), start);
    drop(progress);
    let best = layer.planner.best_paths(&layer.space);
    let pairs = best
        .iter()
        .map(|pp| {
            let (from, to) = (
                &world.landmarks[pp.pair.0.index()].name,
                &world.landmarks[pp.pair.1.index()].name,
            );
            PairOut {
                from,
                to,
                cost: pp.path.as_ref().map(|p| p.cost),
                length: pp.path.as_ref().map(|p| p.length),
                path: pp.path.as_ref().map(|p| p.points.iter().map(|q| [q.x, q.y]).collect()),
            }
        })
        .collect();
    let out = PathsOut {
        world: &world.name,
        seed,
        time_budget_s: args.time,
        connected: layer.planner.is_connected(),
        time_to_connected_s: connected_at.map(|d| d.as_secs_f64()),
        iterations: layer.planner.iterations(),
        vertices: layer.planner.vertex_count(),
        pairs,
    };
    if args.json {
        let mut text =
            serde_json::to_string(&out).map_err(|e| CliError::failure(format!("cannot write the JSON: {e}")))?;
        text.push('\n');
        Ok(text)
    } else {
        Ok(table(&out))
    }
}

/// Runs `da-tpp paths`.
pub fn run(args: &PathsArgs) -> CliResult {
    let world = load_world_arg(&args.world)?;
    let text = paths_output(&world, args)?;
    print_stdout(&text)?;
    Ok(EXIT_OK)
}
