//! `da-tpp paths WORLD [--time SECS | --iterations N] [--seed K] [--json]`: the path layer alone
//! (`CONTRACTS.md` section 6).
//!
//! Builds the path layer of the world exactly as the base planner does ([`crate::base::PathLayer`]: the known
//! obstacles, a clearance field for the search, one T-RRT* tree per landmark), grows the multi-tree, and
//! prints the best path of every unordered landmark pair, post-processed and scored exactly: each starts
//! from the cheaper of its own trees' connection and its route through other trees
//! ([`tpp_trrt::MultiTree::refresh_roadmap`]), so a pair whose trees never met may still have a path.
//!
//! `--time SECS` (default 1) is a deadline from the start of the command: the trees grow until
//! [`GROW_SHARE`] of it, the pairs are post-processed side by side until [`PAIRS_SHARE`], and a pair whose
//! post-processing did not start by then is printed with its raw tree path where that is valid and time
//! allows ([`RAW_SHARE`]), else `null`. `--iterations N` grows exactly `N` iterations and post-processes
//! every pair: the same world, flags and seed print the same output byte for byte except the `time_to_`
//! fields. `time_to_connected_s` is the wall-clock time from the start of the command to the iteration that
//! connected the landmark graph, `time_to_all_pairs_s` to the one that connected the last of all pairs
//! (`null` when that did not happen).

use std::path::PathBuf;
use std::time::{Duration, Instant};

use clap::Args;
use serde::Serialize;
use tpp_geom::{Space, World};
use tpp_trrt::{LandmarkId, PlannedPath};

use super::common::load_plannable_world_and_space;
use super::planning::{print_stdout, BudgetArgs};
use super::watchdog::{self, Watchdog};
use super::{CliError, CliResult, EXIT_OK};
use crate::base::{Deadline, PathLayer, PlanBudget, GROW_SHARE};

/// Share of the deadline after which no pair's post-processing starts or goes on.
pub const PAIRS_SHARE: f64 = 0.8;

/// Share of the deadline after which pairs not post-processed get no raw path either.
pub const RAW_SHARE: f64 = 0.9;

/// Arguments of `da-tpp paths`.
#[derive(Debug, Args)]
pub struct PathsArgs {
    /// The world file (TOML).
    pub world: PathBuf,
    /// `--time` or `--iterations`.
    #[command(flatten)]
    pub budget: BudgetArgs,
    /// Seed of every random choice (default: the world's planner.seed).
    #[arg(long, value_name = "K")]
    pub seed: Option<u64>,
    /// Print the JSON of CONTRACTS.md section 6 instead of a table.
    #[arg(long)]
    pub json: bool,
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
    #[serde(skip_serializing_if = "Option::is_none")]
    time_budget_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    iterations_budget: Option<u64>,
    connected: bool,
    time_to_connected_s: Option<f64>,
    time_to_all_pairs_s: Option<f64>,
    iterations: u64,
    vertices: usize,
    pairs: Vec<PairOut<'a>>,
}

/// When the growth connected the landmark graph and when it connected every pair, since `start`.
#[derive(Clone, Copy, Debug, Default)]
struct Milestones {
    connected: Option<Duration>,
    all_pairs: Option<Duration>,
}

/// Grows `layer` for `budget` (until `until` for a wall-clock one), noting the milestones.
fn grow(layer: &mut PathLayer, budget: PlanBudget, until: Option<Instant>, start: Instant) -> Milestones {
    let fast = layer.space.fast();
    let m = layer.planner.landmark_count();
    let all = m * m.saturating_sub(1) / 2;
    let mut seen = Milestones::default();
    let mut note = |planner: &tpp_trrt::MultiTree| {
        if seen.connected.is_none() && planner.is_connected() {
            seen.connected = Some(start.elapsed());
        }
        if seen.all_pairs.is_none() && planner.connected_pair_count() == all {
            seen.all_pairs = Some(start.elapsed());
        }
    };
    note(&layer.planner);
    match (budget, until) {
        (PlanBudget::Iterations(n), _) => {
            for _ in 0..n {
                layer.planner.step(&fast, &mut layer.rng);
                note(&layer.planner);
            }
        }
        (PlanBudget::WallClock(_), end) => {
            let end = end.unwrap_or(start);
            while Instant::now() < end && !tpp_trrt::watch::stop_requested() {
                for _ in 0..8 {
                    layer.planner.step(&fast, &mut layer.rng);
                    note(&layer.planner);
                }
            }
        }
    }
    seen
}

/// Every pair's best path (pairs in the order of section 6), post-processed until `until`; pairs left
/// over get their raw tree path where valid, until `raw_until`.
fn pair_paths(
    layer: &mut PathLayer,
    until: Option<Instant>,
    raw_until: Option<Instant>,
) -> Vec<(usize, usize, Option<PlannedPath>)> {
    let m = layer.landmark_count();
    let pairs: Vec<(LandmarkId, LandmarkId)> = (0..m)
        .flat_map(|a| (a + 1..m).map(move |b| (LandmarkId::from_index(a), LandmarkId::from_index(b))))
        .collect();
    let paths = layer.planner.best_paths_of(&pairs, &layer.space, until);
    // The raw tree paths, all after one refresh (pair by pair would be quadratic in the pair count), only
    // when some pair has no post-processed path; in the order of `pairs`.
    let mut raws = if paths.iter().any(Option::is_none) {
        layer.planner.search_paths()
    } else {
        Vec::new()
    };
    pairs
        .iter()
        .zip(paths)
        .enumerate()
        .map(|(k, (&(a, b), path))| {
            let path = path.or_else(|| {
                if raw_until.is_some_and(|r| Instant::now() >= r) {
                    return None;
                }
                let (_, _, raw) = raws.get_mut(k).filter(|r| (r.0, r.1) == (a, b))?;
                PlannedPath::score(raw.take()?.points, &layer.space)
            });
            (a.index(), b.index(), path)
        })
        .collect()
}

/// The readable table printed without `--json`.
fn table(out: &PathsOut<'_>) -> String {
    let mut s = format!(
        "{}: seed {}, budget {}, {} iterations, {} vertices; landmark graph {}\n",
        out.world,
        out.seed,
        match (out.time_budget_s, out.iterations_budget) {
            (Some(t), _) => format!("{t} s"),
            (None, Some(n)) => format!("{n} iterations"),
            (None, None) => "none".to_string(),
        },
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

/// Plans (in `space`, the world's known obstacles as the check built them) and formats; the output text
/// (the JSON of section 6 with `args.json`; `args.world` is not read). `start` is when the command began:
/// the deadline and the `time_to_` fields count from it. The Python bindings print through this too.
///
/// # Errors
/// Bad input (exit 2) for a budget the flags do not allow; a failure (exit 1) when the planner cannot start.
pub fn paths_output(world: &World, space: Space, args: &PathsArgs, start: Instant) -> Result<String, CliError> {
    let budget = args.budget.budget()?;
    let seed = args.seed.unwrap_or(world.planner.seed);
    let mut layer = PathLayer::in_space(world, space, seed).map_err(|e| CliError::failure(e.to_string()))?;
    // The shares split what loading and the clearance field left (see `base::plan_in`).
    let deadline = Deadline::new(start, budget).rest_from(Instant::now());
    let progress = args
        .budget
        .time_s()
        .map(|s| crate::progress::Reporter::deadline("paths", s));
    let seen = grow(&mut layer, budget, deadline.at(GROW_SHARE), start);
    // Routes through third trees first (`tpp_trrt`'s roadmap): a pair's path starts from the cheaper one.
    layer
        .planner
        .refresh_roadmap(tpp_trrt::defaults::ROADMAP_NEAREST, deadline.at(PAIRS_SHARE));
    let best = pair_paths(&mut layer, deadline.at(PAIRS_SHARE), deadline.at(RAW_SHARE));
    drop(progress);
    let pairs = best
        .iter()
        .map(|(a, b, path)| PairOut {
            from: &world.landmarks[*a].name,
            to: &world.landmarks[*b].name,
            cost: path.as_ref().map(|p| p.cost),
            length: path.as_ref().map(|p| p.length),
            path: path.as_ref().map(|p| p.points.iter().map(|q| [q.x, q.y]).collect()),
        })
        .collect();
    let out = PathsOut {
        world: &world.name,
        seed,
        time_budget_s: args.budget.time_s(),
        iterations_budget: args.budget.iterations,
        connected: layer.planner.is_connected(),
        time_to_connected_s: seen.connected.map(|d| d.as_secs_f64()),
        time_to_all_pairs_s: seen.all_pairs.map(|d| d.as_secs_f64()),
        iterations: layer.planner.iterations(),
        vertices: layer.planner.vertex_count(),
        pairs,
    };
    let text = format_out(&out, args.json);
    // A map of a million obstacles takes a second to free; the process ends soon anyway.
    std::mem::forget(layer);
    text
}

/// The answer printed: the JSON of section 6 with `--json`, else the table.
fn format_out(out: &PathsOut<'_>, json: bool) -> Result<String, CliError> {
    if json {
        let mut text =
            serde_json::to_string(out).map_err(|e| CliError::failure(format!("cannot write the JSON: {e}")))?;
        text.push('\n');
        Ok(text)
    } else {
        Ok(table(out))
    }
}

/// The answer of a run that connected nothing by the deadline (loading a huge map took it all): no pair
/// has a path, no iteration ran.
fn nothing_connected(world: &World, args: &PathsArgs) -> Result<String, CliError> {
    let m = world.landmarks.len();
    let pairs = (0..m)
        .flat_map(|a| (a + 1..m).map(move |b| (a, b)))
        .map(|(a, b)| PairOut {
            from: &world.landmarks[a].name,
            to: &world.landmarks[b].name,
            cost: None,
            length: None,
            path: None,
        })
        .collect();
    let out = PathsOut {
        world: &world.name,
        seed: args.seed.unwrap_or(world.planner.seed),
        time_budget_s: args.budget.time_s(),
        iterations_budget: args.budget.iterations,
        connected: m < 2,
        time_to_connected_s: None,
        time_to_all_pairs_s: None,
        iterations: 0,
        vertices: 0,
        pairs,
    };
    format_out(&out, args.json)
}

/// Runs `da-tpp paths`. Under `--time`, a [`Watchdog`] prints the nothing-connected answer at the deadline if
/// loading a huge map left the planner no time to answer.
pub fn run(args: &PathsArgs) -> CliResult {
    let start = Instant::now();
    let (world, space) = load_plannable_world_and_space(&args.world)?;
    let _watchdog = match args.budget.time_s() {
        Some(time_s) => {
            let text = nothing_connected(&world, args)?;
            Some(Watchdog::arm(start, time_s, move || text, EXIT_OK))
        }
        None => None,
    };
    let text = paths_output(&world, space, args, start);
    // From here on this command answers, not the watchdog (an error is an answer too).
    let _answer = watchdog::answer();
    print_stdout(&text?)?;
    std::mem::forget(world);
    Ok(EXIT_OK)
}
