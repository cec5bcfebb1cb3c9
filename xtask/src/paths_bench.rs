//! `cargo xtask paths-bench [--fixture F] [--seeds N] [--checkpoints 0.5,2,10]`: the quality and speed of
//! the path layer against a fine-grid optimum, and against one bidirectional T-RRT* per pair.
//!
//! Time is the CPU time of the planning thread (wall-clock time where the platform does not give it): the
//! development machine is shared, and wall-clock time under contention says little about one core. For each
//! seed, counting only growth:
//!
//! - the multi-tree T-RRT* grows from scratch; the harness records the time (and iterations) until the
//!   landmark graph is connected, the iteration rate, and at each checkpoint the sum over all pairs of the
//!   exact costs that [`tpp_trrt::MultiTree::best_paths`] reports (post-processed paths), divided by the sum of
//!   the grid optima of the same pairs ([`crate::grid_optimum`]);
//! - for each checkpoint `T`, one [`tpp_trrt::BiTrrtStar`] per pair runs for `T / pairs`, splitting the same
//!   total time, and the same ratio is taken over its best paths (pairs it did not solve are counted apart).
//!
//! Medians over seeds go to stdout as a Markdown table with the host and git revision; `--json FILE` writes
//! every trial.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::{bail, Context};
use clap::Args;
use rand::SeedableRng;
use serde::Serialize;
use tpp_geom::{ObstacleSet, Point, Real, Space, World};
use tpp_trrt::{field_spacing, BiTrrtStar, ChaCha8Rng, Config, MultiTree};

use crate::grid_optimum::{grid_optimum, CostGrid};

/// Iterations between two looks at the clock.
const CHUNK: usize = 16;

/// The CPU time of the calling thread (`clock_gettime(CLOCK_THREAD_CPUTIME_ID)` through the `cpu-time`
/// crate), or wall-clock time where the platform does not give it.
struct ThreadClock {
    wall: Instant,
    cpu: Option<cpu_time::ThreadTime>,
}

impl ThreadClock {
    fn new() -> Self {
        Self {
            wall: Instant::now(),
            cpu: cpu_time::ThreadTime::try_now().ok(),
        }
    }

    /// Time since the clock was made.
    fn elapsed(&self) -> Duration {
        match &self.cpu {
            Some(t) => t.try_elapsed().unwrap_or_else(|_| self.wall.elapsed()),
            None => self.wall.elapsed(),
        }
    }

    fn name(&self) -> &'static str {
        if self.cpu.is_some() {
            "CPU time of the planning thread"
        } else {
            "wall-clock time"
        }
    }
}

/// Arguments of `cargo xtask paths-bench`.
#[derive(Debug, Args)]
pub struct PathsBenchArgs {
    /// The world file (relative paths are tried from here, then from the workspace root).
    #[arg(long, default_value = "fixtures/cluttered-100.toml")]
    pub fixture: PathBuf,
    /// Seeds 1..=N of the planners.
    #[arg(long, default_value_t = 5)]
    pub seeds: u64,
    /// Growth times, seconds, at which pair costs are taken.
    #[arg(long, value_delimiter = ',', default_value = "0.5,2,10")]
    pub checkpoints: Vec<f64>,
    /// Grid cell side of the optimum, metres (at most 0.1 for the targets).
    #[arg(long, default_value_t = 0.1)]
    pub grid_cell: f64,
    /// Clearance-field spacing, metres (default: `tpp_trrt::field_spacing` of the bounds).
    #[arg(long)]
    pub field_spacing: Option<f64>,
    /// Initial temperature of the transition test, 1/m^2 (default: the crate's).
    #[arg(long)]
    pub init_temperature: Option<f64>,
    /// Temperature floor of the transition test, 1/m^2 (default: the initial temperature, the crate's floor;
    /// a smaller value measures T-RRT* without it, `ALGORITHMS.md` section 1b).
    #[arg(long)]
    pub min_temperature: Option<f64>,
    /// Probability of a bridge-test sample (default: the crate's; 0 measures uniform sampling alone, the
    /// random stream of the planner before bridge sampling).
    #[arg(long)]
    pub bridge_bias: Option<f64>,
    /// Run on a tree with uncommitted changes, recording the revision as `HASH-dirty`.
    #[arg(long)]
    pub allow_dirty: bool,
    /// Skip the per-pair bidirectional baseline.
    #[arg(long)]
    pub no_baseline: bool,
    /// Write every trial as JSON to this file.
    #[arg(long)]
    pub json: Option<PathBuf>,
}

/// The figures of one multi-tree run at one checkpoint.
#[derive(Debug, Clone, Serialize)]
struct Checkpoint {
    seconds: f64,
    iterations: u64,
    vertices: usize,
    /// Sum of exact reported costs over the pairs found.
    exact_sum: f64,
    /// Sum of the search (tree) costs over the pairs found, over the grid optimum of the same pairs.
    search_ratio: f64,
    /// Pairs without a path.
    missing: usize,
    /// `exact_sum` over the grid optimum of the same pairs.
    ratio: f64,
    /// Milliseconds spent in `best_paths` (not counted in `seconds`).
    post_ms: f64,
    /// `MultiTree::memory_bytes()` per vertex (an estimate; the criterion bench counts allocations).
    bytes_per_vertex: f64,
}

/// The bidirectional baseline at one total time.
#[derive(Debug, Clone, Serialize)]
struct Baseline {
    seconds: f64,
    exact_sum: f64,
    missing: usize,
    ratio: f64,
    /// The same over the search (tree) costs.
    search_ratio: f64,
}

/// One seed.
#[derive(Debug, Clone, Serialize)]
struct Trial {
    seed: u64,
    setup_ms: f64,
    connected_ms: Option<f64>,
    connected_iterations: Option<u64>,
    iterations_per_second: f64,
    checkpoints: Vec<Checkpoint>,
    baseline: Vec<Baseline>,
}

fn resolve(path: &Path) -> PathBuf {
    if path.is_relative() && !path.exists() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let candidate = root.join(path);
        if candidate.exists() {
            return candidate;
        }
    }
    path.to_path_buf()
}

/// The pairs (i < j) in order, and the grid optimum of each.
fn pairs_of(n: usize) -> Vec<(usize, usize)> {
    (0..n).flat_map(|i| (i + 1..n).map(move |j| (i, j))).collect()
}

/// Sum of `costs` over found pairs and of the optimum over the same pairs; the ratio and missing count.
fn ratio(costs: &[Option<Real>], optimum: &[Real]) -> (f64, usize, f64) {
    let (mut sum, mut opt, mut missing) = (0.0, 0.0, 0);
    for (c, o) in costs.iter().zip(optimum) {
        match c {
            Some(c) => {
                sum += c;
                opt += o;
            }
            None => missing += 1,
        }
    }
    (sum, missing, if opt > 0.0 { sum / opt } else { f64::NAN })
}

/// How the planners are set up, from the command line.
struct Settings {
    /// Clearance-field spacing, metres.
    spacing: f64,
    /// Initial temperature override.
    init_temperature: Option<f64>,
    /// Temperature floor override.
    min_temperature: Option<f64>,
    /// Bridge-test share override.
    bridge_bias: Option<f64>,
}

impl Settings {
    /// The exact space of `world` with its field built.
    fn space(&self, world: &World) -> Space {
        let mut space = Space::from_world(world, ObstacleSet::Known);
        space.build_field(self.spacing);
        space
    }

    /// The planner configuration for `space` with the overrides.
    fn config(&self, space: &Space) -> Config {
        let mut config = Config::for_space(space);
        if let Some(t) = self.init_temperature {
            config.transition.init_temperature = t;
            config.transition.max_temperature = config.transition.max_temperature.max(t);
        }
        if let Some(t) = self.min_temperature {
            config.transition.min_temperature = Some(t.min(config.transition.init_temperature));
        }
        if let Some(b) = self.bridge_bias {
            config.bridge_bias = b;
        }
        config
    }
}

fn multi_trial(
    world: &World,
    settings: &Settings,
    seed: u64,
    checkpoints: &[f64],
    optimum: &[Real],
) -> anyhow::Result<Trial> {
    let t0 = Instant::now();
    let space = settings.space(world);
    let landmarks: Vec<Point> = world.landmarks.iter().map(|l| l.at).collect();
    let mut planner = MultiTree::new(settings.config(&space), &landmarks, &space.fast())?;
    let setup_ms = t0.elapsed().as_secs_f64() * 1e3;
    let fast = space.fast();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let clock = ThreadClock::new();
    let mut paused = Duration::ZERO;
    let mut grown = Duration::ZERO;
    let mut connected: Option<(Duration, u64)> = None;
    let mut rate_at_2s: Option<f64> = None;
    let mut out = Vec::new();
    for &cp in checkpoints {
        let target = Duration::from_secs_f64(cp);
        while grown < target {
            for _ in 0..CHUNK {
                planner.step(&fast, &mut rng);
                if connected.is_none() && planner.is_connected() {
                    connected = Some((clock.elapsed() - paused, planner.iterations()));
                }
            }
            grown = clock.elapsed() - paused;
            if rate_at_2s.is_none() && grown >= Duration::from_secs(2) {
                rate_at_2s = Some(planner.iterations() as f64 / grown.as_secs_f64());
            }
        }
        let pause = clock.elapsed();
        let search: Vec<Option<Real>> = planner.best_costs().iter().map(|c| c.cost).collect();
        let post = Instant::now();
        let exact: Vec<Option<Real>> = planner
            .best_paths(&space)
            .into_iter()
            .map(|p| p.path.map(|p| p.cost))
            .collect();
        let post_ms = post.elapsed().as_secs_f64() * 1e3;
        // Checkpoint work is not growth.
        paused += clock.elapsed() - pause;
        let (exact_sum, missing, r) = ratio(&exact, optimum);
        let (_, _, search_ratio) = ratio(&search, optimum);
        out.push(Checkpoint {
            seconds: grown.as_secs_f64(),
            iterations: planner.iterations(),
            vertices: planner.vertex_count(),
            exact_sum,
            search_ratio,
            missing,
            ratio: r,
            post_ms,
            bytes_per_vertex: planner.memory_bytes() as f64 / planner.vertex_count() as f64,
        });
    }
    let rate = rate_at_2s.unwrap_or(planner.iterations() as f64 / grown.as_secs_f64());
    Ok(Trial {
        seed,
        setup_ms,
        connected_ms: connected.map(|(d, _)| d.as_secs_f64() * 1e3),
        connected_iterations: connected.map(|(_, i)| i),
        iterations_per_second: rate,
        checkpoints: out,
        baseline: Vec::new(),
    })
}

fn baseline(world: &World, settings: &Settings, seed: u64, total: f64, optimum: &[Real]) -> anyhow::Result<Baseline> {
    let space = settings.space(world);
    let fast = space.fast();
    let config = settings.config(&space);
    let pairs = pairs_of(world.landmarks.len());
    let share = Duration::from_secs_f64(total / pairs.len().max(1) as f64);
    let mut costs = Vec::with_capacity(pairs.len());
    let mut search = Vec::with_capacity(pairs.len());
    for (k, &(i, j)) in pairs.iter().enumerate() {
        let mut planner = BiTrrtStar::new(config, world.landmarks[i].at, world.landmarks[j].at, &fast)?;
        let mut rng = ChaCha8Rng::seed_from_u64(seed.wrapping_mul(1_000_003).wrapping_add(k as u64));
        let clock = ThreadClock::new();
        while clock.elapsed() < share {
            for _ in 0..CHUNK {
                planner.step(&fast, &mut rng);
            }
        }
        search.push(planner.best_cost());
        costs.push(planner.best_path(&space).map(|p| p.cost));
    }
    let (exact_sum, missing, r) = ratio(&costs, optimum);
    let (_, _, search_ratio) = ratio(&search, optimum);
    Ok(Baseline {
        seconds: total,
        exact_sum,
        missing,
        ratio: r,
        search_ratio,
    })
}

fn median(mut v: Vec<f64>) -> Option<f64> {
    v.retain(|x| x.is_finite());
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    Some(if !n.is_multiple_of(2) {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    })
}

fn row(name: &str, target: &str, values: Vec<f64>, digits: usize) -> String {
    let fmt = |x: Option<f64>| x.map_or("-".to_string(), |x| format!("{x:.digits$}"));
    let lo = values
        .iter()
        .copied()
        .filter(|x| x.is_finite())
        .fold(f64::INFINITY, f64::min);
    let hi = values
        .iter()
        .copied()
        .filter(|x| x.is_finite())
        .fold(f64::NEG_INFINITY, f64::max);
    format!(
        "| {name} | {target} | {} | {} | {} |\n",
        fmt(median(values)),
        fmt(lo.is_finite().then_some(lo)),
        fmt(hi.is_finite().then_some(hi))
    )
}

fn host(rev: &str) -> String {
    let cpu = crate::host::cpu_model();
    let load = std::fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|s| s.split_whitespace().next().map(str::to_string))
        .unwrap_or_else(|| "unknown".into());
    format!(
        "{cpu}, {} logical cores, load average {load} at the end; clock: {}; git {rev}",
        std::thread::available_parallelism().map_or(0, |n| n.get()),
        ThreadClock::new().name(),
    )
}

/// What every trial shares: the world, the grid optimum of its pairs and the planner settings.
struct Setup {
    path: PathBuf,
    world: World,
    landmarks: Vec<Point>,
    grid: CostGrid,
    grid_s: f64,
    pairs: Vec<(usize, usize)>,
    optimum: Vec<Real>,
    settings: Settings,
    checkpoints: Vec<f64>,
}

/// Step 1: checks the arguments, loads the world and computes the grid optimum of every pair.
fn prepare(args: &PathsBenchArgs) -> anyhow::Result<Setup> {
    if args.seeds == 0 || args.checkpoints.is_empty() || args.checkpoints.iter().any(|c| !(c.is_finite() && *c > 0.0)) {
        bail!("--seeds must be >= 1 and --checkpoints a list of positive seconds");
    }
    if args.min_temperature.is_some_and(|t| !(t.is_finite() && t > 0.0)) {
        bail!("--min-temperature must be a positive number");
    }
    if args.bridge_bias.is_some_and(|b| !(0.0..=0.9).contains(&b)) {
        bail!("--bridge-bias must be in [0, 0.9]");
    }
    let path = resolve(&args.fixture);
    let world = tpp_geom::load_world(&path).with_context(|| format!("loading {}", path.display()))?;
    let landmarks: Vec<Point> = world.landmarks.iter().map(|l| l.at).collect();
    let exact = Space::from_world(&world, ObstacleSet::Known);
    let t = Instant::now();
    let grid = CostGrid::build(&exact, args.grid_cell);
    let matrix = grid_optimum(&grid, &exact, &landmarks);
    let grid_s = t.elapsed().as_secs_f64();
    let pairs = pairs_of(landmarks.len());
    let optimum: Vec<Real> = pairs.iter().map(|&(i, j)| matrix[i][j].unwrap_or(f64::NAN)).collect();
    let spacing = args.field_spacing.unwrap_or_else(|| field_spacing(&world.bounds));
    if !(spacing.is_finite() && spacing > 0.0) {
        bail!("--field-spacing must be a positive number of metres");
    }
    let settings = Settings {
        spacing,
        init_temperature: args.init_temperature,
        min_temperature: args.min_temperature,
        bridge_bias: args.bridge_bias,
    };
    let mut checkpoints = args.checkpoints.clone();
    checkpoints.sort_by(f64::total_cmp);
    Ok(Setup {
        path,
        world,
        landmarks,
        grid,
        grid_s,
        pairs,
        optimum,
        settings,
        checkpoints,
    })
}

/// Step 2: the multi-tree and, unless `--no-baseline`, the per-pair baseline for every seed.
fn run_trials(args: &PathsBenchArgs, setup: &Setup) -> anyhow::Result<Vec<Trial>> {
    let mut trials = Vec::new();
    for seed in 1..=args.seeds {
        let mut trial = multi_trial(&setup.world, &setup.settings, seed, &setup.checkpoints, &setup.optimum)?;
        if !args.no_baseline {
            for &cp in &setup.checkpoints {
                trial
                    .baseline
                    .push(baseline(&setup.world, &setup.settings, seed, cp, &setup.optimum)?);
            }
        }
        eprintln!(
            "seed {seed}: connected {:?} ms, {:.0} it/s, ratios {:?}",
            trial.connected_ms,
            trial.iterations_per_second,
            trial
                .checkpoints
                .iter()
                .map(|c| (c.ratio * 1e4).round() / 1e4)
                .collect::<Vec<_>>()
        );
        trials.push(trial);
    }
    Ok(trials)
}

/// Step 3a: the rows of the table that do not depend on a checkpoint.
fn summary_rows(trials: &[Trial]) -> String {
    let mut md = String::new();
    md.push_str(&row(
        "setup (space, field, trees), ms wall-clock",
        "",
        trials.iter().map(|t| t.setup_ms).collect(),
        1,
    ));
    md.push_str(&row(
        "time to connected landmark graph, ms",
        "<= 100",
        trials.iter().map(|t| t.connected_ms.unwrap_or(f64::NAN)).collect(),
        2,
    ));
    md.push_str(&row(
        "iterations to connected",
        "",
        trials
            .iter()
            .map(|t| t.connected_iterations.map_or(f64::NAN, |i| i as f64))
            .collect(),
        0,
    ));
    md.push_str(&row(
        "iterations per second (first 2 s)",
        ">= 20000",
        trials.iter().map(|t| t.iterations_per_second).collect(),
        0,
    ));
    md
}

/// Step 3b: the rows of checkpoint `k` (at `cp` seconds).
fn checkpoint_rows(trials: &[Trial], k: usize, cp: f64, baseline: bool) -> String {
    let mut md = String::new();
    let target = if cp == 2.0 {
        "<= 1.10"
    } else if cp == 10.0 {
        "<= 1.05"
    } else {
        ""
    };
    let col = |f: &dyn Fn(&Trial) -> f64| trials.iter().map(f).collect::<Vec<f64>>();
    md.push_str(&row(
        &format!("multi-tree sum / grid optimum at {cp} s"),
        target,
        col(&|t| t.checkpoints[k].ratio),
        4,
    ));
    md.push_str(&row(
        &format!("multi-tree search sum / grid optimum at {cp} s"),
        "",
        col(&|t| t.checkpoints[k].search_ratio),
        4,
    ));
    md.push_str(&row(
        &format!("multi-tree pairs without path at {cp} s"),
        "0",
        col(&|t| t.checkpoints[k].missing as f64),
        0,
    ));
    if baseline {
        md.push_str(&row(
            &format!("bidirectional per pair sum / grid optimum at {cp} s"),
            "> multi-tree",
            col(&|t| t.baseline[k].ratio),
            4,
        ));
        md.push_str(&row(
            &format!("bidirectional per pair search sum / grid optimum at {cp} s"),
            "",
            col(&|t| t.baseline[k].search_ratio),
            4,
        ));
        md.push_str(&row(
            &format!("bidirectional pairs without path at {cp} s"),
            "",
            col(&|t| t.baseline[k].missing as f64),
            0,
        ));
    }
    md.push_str(&row(
        &format!("vertices at {cp} s"),
        "",
        col(&|t| t.checkpoints[k].vertices as f64),
        0,
    ));
    md.push_str(&row(
        &format!("memory estimate at {cp} s, bytes per vertex"),
        "<= 128",
        col(&|t| t.checkpoints[k].bytes_per_vertex),
        1,
    ));
    md.push_str(&row(
        &format!("best_paths post-processing at {cp} s, ms"),
        "",
        col(&|t| t.checkpoints[k].post_ms),
        1,
    ));
    md
}

/// Runs `cargo xtask paths-bench`.
pub fn run(args: &PathsBenchArgs) -> anyhow::Result<()> {
    let rev = crate::host::revision_for_results(args.allow_dirty)?;
    let setup = prepare(args)?;
    let trials = run_trials(args, &setup)?;
    let floor = match args.min_temperature {
        Some(t) => format!(" Temperature floor {t} (1/m^2)."),
        None => String::new(),
    };
    let mut md = format!(
        "### paths-bench: {} ({} landmarks, {} obstacles), seeds 1..={}\n\nHost: {}.\nClearance field: {} m.{floor} Grid optimum: {} x {} m cells, {} nodes, sum over {} pairs {:.2} ({:.1} s to build and search).\n\n",
        setup.path.display(),
        setup.landmarks.len(),
        setup.world.obstacles.len(),
        args.seeds,
        host(&rev),
        setup.settings.spacing,
        setup.grid.cell(),
        setup.grid.cell(),
        setup.grid.node_count(),
        setup.pairs.len(),
        setup.optimum.iter().filter(|x| x.is_finite()).sum::<f64>(),
        setup.grid_s
    );
    md.push_str("| metric | target | median | min | max |\n|---|---|---|---|---|\n");
    md.push_str(&summary_rows(&trials));
    for (k, &cp) in setup.checkpoints.iter().enumerate() {
        md.push_str(&checkpoint_rows(&trials, k, cp, !args.no_baseline));
    }
    println!("{md}");
    if let Some(file) = &args.json {
        let text = serde_json::to_string_pretty(&trials)?;
        std::fs::write(file, text).with_context(|| format!("writing {}", file.display()))?;
    }
    Ok(())
}
