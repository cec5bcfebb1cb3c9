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
//! [`GROW_SHARE`] of it (earlier with many pairs, [`grow_share`]); then every connected pair's raw path (its roadmap route or tree path, the one its
//! post-processing starts from) is scored exactly, side by side (cut at [`RAW_SHARE`] as a last resort), so
//! no connected pair is printed `null`; then the pairs are post-processed side by side in `priority`
//! order (each landmark's cheapest pairs first: what a tour of the landmarks uses) until [`PAIRS_SHARE`],
//! each keeping the cheaper of its raw and its post-processed path. `--iterations N` grows exactly `N` iterations and post-processes
//! every pair: the same world, flags and seed print the same output byte for byte except the `time_to_`
//! fields. `time_to_connected_s` is the wall-clock time from the start of the command to the iteration that
//! connected the landmark graph, `time_to_all_pairs_s` to the one that connected the last of all pairs
//! (`null` when that did not happen).

use std::path::PathBuf;
use std::time::{Duration, Instant};

use clap::Args;
use rayon::prelude::*;
use serde::Serialize;
use tpp_geom::{Space, World};
use tpp_trrt::{LandmarkId, PlannedPath};

use super::load::load_plannable_world_and_space;
use super::planner_flags::{print_stdout, BudgetArgs};
use super::watchdog::{self, Watchdog};
use super::{CliError, CliResult, EXIT_OK};
use crate::base::{Deadline, PathLayer, PlanBudget, GROW_SHARE};

/// Share of the deadline after which no pair's post-processing starts or goes on.
pub const PAIRS_SHARE: f64 = 0.8;

/// Share of the deadline after which pairs not post-processed get no raw path either (a last resort: the
/// growth leaves [`RAW_RESERVE_PER_PAIR_S`] for them).
pub const RAW_SHARE: f64 = 0.95;

/// Time kept per landmark pair for scoring its raw path exactly: growth ends early enough that every
/// connected pair gets a cost. On a 300 m cluttered world with 100 landmarks (4,950 pairs, 2 cores,
/// loaded) scoring every raw path took 0.81 s.
pub const RAW_RESERVE_PER_PAIR_S: f64 = 0.0002;

/// Most landmarks for which pairs without a raw path get one through other landmarks.
pub const COMPOSE_MAX_LANDMARKS: usize = 400;

/// Most share of the deadline kept for scoring raw paths.
pub const RAW_RESERVE_MAX: f64 = 0.5;

/// The share of the deadline after which growth stops for `pairs` pairs and a budget of `budget_s`
/// seconds: [`GROW_SHARE`], or earlier so that [`RAW_RESERVE_PER_PAIR_S`] per pair is left before
/// [`PAIRS_SHARE`].
pub fn grow_share(pairs: usize, budget_s: f64) -> f64 {
    let reserve = (pairs as f64 * RAW_RESERVE_PER_PAIR_S / budget_s.max(f64::MIN_POSITIVE)).min(RAW_RESERVE_MAX);
    GROW_SHARE.min(PAIRS_SHARE - reserve)
}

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

/// Pairs handed to one post-processing call: small enough that the priority order holds across the two
/// threads, large enough that rayon keeps both busy.
const POST_CHUNK: usize = 32;

/// The order in which pairs are post-processed: each landmark's cheapest pairs first (a pair's rank is the
/// lower of its places in its two landmarks' lists by raw search cost: the near-neighbour pairs a tour of
/// the landmarks uses), then by raw cost, then by pair order. `raw[k]` is pair `k`'s raw search cost,
/// `None` when unconnected (left out).
fn priority(pairs: &[(LandmarkId, LandmarkId)], raw: &[Option<f64>], landmarks: usize) -> Vec<usize> {
    let mut by_landmark: Vec<Vec<usize>> = vec![Vec::new(); landmarks];
    for (k, &(a, b)) in pairs.iter().enumerate() {
        if raw[k].is_some() {
            by_landmark[a.index()].push(k);
            by_landmark[b.index()].push(k);
        }
    }
    let mut rank = vec![usize::MAX; pairs.len()];
    for list in &mut by_landmark {
        list.sort_by(|&x, &y| {
            raw[x]
                .unwrap_or(f64::INFINITY)
                .total_cmp(&raw[y].unwrap_or(f64::INFINITY))
                .then(x.cmp(&y))
        });
        for (place, &k) in list.iter().enumerate() {
            rank[k] = rank[k].min(place);
        }
    }
    let mut order: Vec<usize> = (0..pairs.len()).filter(|&k| raw[k].is_some()).collect();
    order.sort_by(|&x, &y| {
        (rank[x].cmp(&rank[y]))
            .then(
                raw[x]
                    .unwrap_or(f64::INFINITY)
                    .total_cmp(&raw[y].unwrap_or(f64::INFINITY)),
            )
            .then(x.cmp(&y))
    });
    order
}

/// Gives every pair without a raw path whose landmarks the connected pairs join a raw path through other
/// landmarks: the cheapest chain of raw pair paths (Dijkstra over the landmarks, by raw search cost, ties
/// to the lower landmark), joined end to end. Each piece is valid, so the chain is. `slot(a, b)` (`a < b`)
/// indexes `raws`, whose paths run from the lower landmark to the higher.
fn compose_through_landmarks(
    raws: &mut [Option<tpp_trrt::SearchPath>],
    m: usize,
    slot: impl Fn(LandmarkId, LandmarkId) -> usize,
) {
    // Dijkstra from every landmark costs `m^3`: fine for the hundreds of landmarks a user asks all pairs of.
    if m > COMPOSE_MAX_LANDMARKS || raws.iter().all(Option::is_some) {
        return;
    }
    let l = LandmarkId::from_index;
    let key = |a: usize, b: usize| slot(l(a.min(b)), l(a.max(b)));
    let mut composed: Vec<(usize, tpp_trrt::SearchPath)> = Vec::new();
    for from in 0..m {
        // A dense scan for the next landmark: simple, and fast enough at this size.
        let mut dist = vec![f64::INFINITY; m];
        let mut prev = vec![usize::MAX; m];
        let mut done = vec![false; m];
        dist[from] = 0.0;
        while let Some(u) = (0..m)
            .filter(|&u| !done[u] && dist[u].is_finite())
            .min_by(|&x, &y| dist[x].total_cmp(&dist[y]).then(x.cmp(&y)))
        {
            done[u] = true;
            for v in 0..m {
                if v == u || done[v] {
                    continue;
                }
                if let Some(r) = &raws[key(u, v)] {
                    if dist[u] + r.cost < dist[v] {
                        dist[v] = dist[u] + r.cost;
                        prev[v] = u;
                    }
                }
            }
        }
        for to in from + 1..m {
            if raws[key(from, to)].is_some() || !dist[to].is_finite() {
                continue;
            }
            let mut chain = vec![to];
            while *chain.last().unwrap_or(&from) != from {
                chain.push(prev[*chain.last().unwrap_or(&from)]);
            }
            chain.reverse();
            let mut points: Vec<tpp_geom::Point> = Vec::new();
            for w in chain.windows(2) {
                let Some(piece) = &raws[key(w[0], w[1])] else { break };
                let mut pts = piece.points.clone();
                if w[0] > w[1] {
                    pts.reverse();
                }
                if !points.is_empty() {
                    pts.remove(0);
                }
                points.extend(pts);
            }
            composed.push((key(from, to), tpp_trrt::SearchPath { points, cost: dist[to] }));
        }
    }
    for (k, path) in composed {
        raws[k] = Some(path);
    }
}

/// Every pair's best path (pairs in the order of section 6). Every connected pair first gets its raw path
/// (the one its post-processing starts from) scored exactly, side by side, until `raw_until`; then pairs
/// are post-processed in [`priority`] order until `until`, each replacing its raw score when cheaper.
fn pair_paths(
    layer: &mut PathLayer,
    until: Option<Instant>,
    raw_until: Option<Instant>,
) -> Vec<(usize, usize, Option<PlannedPath>)> {
    let m = layer.landmark_count();
    let pairs: Vec<(LandmarkId, LandmarkId)> = (0..m)
        .flat_map(|a| (a + 1..m).map(move |b| (LandmarkId::from_index(a), LandmarkId::from_index(b))))
        .collect();
    // The raw paths, all after one refresh (pair by pair would be quadratic in the pair count), by pair.
    let mut raws: Vec<Option<tpp_trrt::SearchPath>> = vec![None; pairs.len()];
    let slot =
        |a: LandmarkId, b: LandmarkId| a.index() * m - a.index() * (a.index() + 1) / 2 + (b.index() - a.index() - 1);
    for (a, b, raw) in layer.planner.search_paths() {
        let (lo, hi) = if a < b { (a, b) } else { (b, a) };
        raws[slot(lo, hi)] = raw.map(|mut r| {
            if a > b {
                r.points.reverse();
            }
            r
        });
    }
    compose_through_landmarks(&mut raws, m, slot);
    let space = &layer.space;
    let mut best: Vec<Option<PlannedPath>> = raws
        .par_iter()
        .map(|raw| {
            if raw_until.is_some_and(|r| Instant::now() >= r) {
                return None;
            }
            // Raw paths are made of tree edges and links, valid when made: only the cost is scored.
            let points = raw.as_ref()?.points.clone();
            let cost = space.path_cost(&points);
            cost.is_finite().then(|| PlannedPath {
                length: tpp_geom::math::polyline_length(&points),
                points,
                cost,
            })
        })
        .collect();
    let raw_costs: Vec<Option<f64>> = raws.iter().map(|r| r.as_ref().map(|r| r.cost)).collect();
    let order = priority(&pairs, &raw_costs, m);
    let chunk = if until.is_some() {
        POST_CHUNK
    } else {
        order.len().max(1)
    };
    for ks in order.chunks(chunk) {
        if until.is_some_and(|u| Instant::now() >= u) {
            break;
        }
        let selected: Vec<(LandmarkId, LandmarkId)> = ks.iter().map(|&k| pairs[k]).collect();
        let done = layer.planner.best_paths_of(&selected, &layer.space, until);
        for (&k, path) in ks.iter().zip(done) {
            if let Some(p) = path {
                if best[k].as_ref().is_none_or(|old| p.cost < old.cost) {
                    best[k] = Some(p);
                }
            }
        }
    }
    pairs
        .iter()
        .zip(best)
        .map(|(&(a, b), path)| (a.index(), b.index(), path))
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
    let m = layer.landmark_count();
    let share = args
        .budget
        .time_s()
        .map_or(GROW_SHARE, |t| grow_share(m * m.saturating_sub(1) / 2, t));
    let seen = grow(&mut layer, budget, deadline.at(share), start);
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

#[cfg(test)]
mod tests {
    use super::*;
    use tpp_geom::point;
    use tpp_trrt::SearchPath;

    fn l(i: usize) -> LandmarkId {
        LandmarkId::from_index(i)
    }

    #[test]
    fn pairs_without_a_path_go_through_the_cheapest_chain_of_landmarks() {
        // Pairs of 4 landmarks in slot order: 01 02 03 12 13 23; only 01, 12 and 13 have paths.
        let slot =
            |a: LandmarkId, b: LandmarkId| a.index() * 4 - a.index() * (a.index() + 1) / 2 + b.index() - a.index() - 1;
        let path = |pts: &[(f64, f64)], cost: f64| SearchPath {
            points: pts.iter().map(|&(x, y)| point(x, y)).collect(),
            cost,
        };
        let mut raws = vec![
            Some(path(&[(0.0, 0.0), (1.0, 0.0)], 1.0)),
            None,
            None,
            Some(path(&[(1.0, 0.0), (1.0, 1.0)], 2.0)),
            Some(path(&[(1.0, 0.0), (2.0, 0.0)], 5.0)),
            None,
        ];
        compose_through_landmarks(&mut raws, 4, slot);
        let p02 = raws[1].as_ref().expect("0 and 2 meet through 1");
        assert_eq!(p02.points, vec![point(0.0, 0.0), point(1.0, 0.0), point(1.0, 1.0)]);
        assert_eq!(p02.cost, 3.0);
        let p23 = raws[5].as_ref().expect("2 and 3 meet through 1");
        assert_eq!(p23.points, vec![point(1.0, 1.0), point(1.0, 0.0), point(2.0, 0.0)]);
        assert_eq!(p23.cost, 7.0);
    }

    #[test]
    fn each_landmarks_cheapest_pairs_come_first() {
        let pairs = [(l(0), l(1)), (l(0), l(2)), (l(1), l(2))];
        // Pair 12 is landmark 2's cheapest and 1's second: rank 0 like pair 01 (0's and 1's cheapest).
        let order = priority(&pairs, &[Some(1.0), Some(9.0), Some(4.0)], 3);
        assert_eq!(order, vec![0, 2, 1]);
        assert_eq!(priority(&pairs, &[None, Some(9.0), None], 3), vec![1]);
    }
}
