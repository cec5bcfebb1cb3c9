//! `cargo xtask realtime`: the real-time figures of DA-TPP's execution (issue 11): on the fixtures with
//! unknown obstacles and generated worlds of both kinds with unknown obstacles (one world per seed), a few
//! seeds each, one run at a time (no parallel trials while latency is measured), the simulator under a
//! wall-clock budget (so every planning step costs its measured time). Reports per world the local-correction
//! and global re-plan `latency_s` median / p95 / max against the targets, the local-correction median of the
//! from-scratch baseline (a new T-RRT* from the robot at each correction instead of the repair,
//! `SimConfig::local_from_scratch`, the same seeds) and the repair's speed-up over it, `stopped_s` against the
//! mission's duration, collisions and completion, as markdown, JSON and a latency plot (SVG) in `target/bench/realtime/`.
//!
//! `cargo xtask bench` runs it as a section ([`section`]): in full, or, under `--quick`, the fixtures with one
//! seed.

mod table;

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::Context as _;
use clap::Args;
use tpp_geom::generate::{generate, GeneratorConfig, Layout, WorldKind};
use tpp_geom::World;
use tpp_supervisor::base::{BaseConfig, PlanBudget};
use tpp_supervisor::sim::trace::Trace;
use tpp_supervisor::sim::{simulate, SimConfig};
use tpp_supervisor::solver::{TaskPlannerKind, TaskSolver};

pub use table::Row;

/// The fixtures with unknown obstacles that every run covers.
const FIXTURES: [&str; 3] = ["small-obstacle.toml", "blocked-corridor.toml", "warehouse.toml"];

/// Arguments of `cargo xtask realtime`.
#[derive(Debug, Args)]
pub struct RealtimeArgs {
    /// Seeds per world (generated worlds: one world per seed).
    #[arg(long, default_value_t = 3)]
    seeds: u64,
    /// Sides of the generated worlds, metres (`--sizes` with no value: the fixtures only).
    #[arg(long, value_delimiter = ',', num_args = 0.., default_value = "100,300")]
    sizes: Vec<f64>,
    /// Wall-clock budget of the initial plan, seconds.
    #[arg(long, default_value_t = 1.0)]
    time: f64,
    /// Where the report goes.
    #[arg(long, default_value = "target/bench/realtime")]
    out: PathBuf,
}

/// What to run: seeds, generated sizes, the initial plan's budget.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// Seeds per world.
    pub seeds: u64,
    /// Sides of the generated worlds, metres.
    pub sizes: Vec<f64>,
    /// Wall-clock budget of the initial plan, seconds.
    pub time: f64,
}

impl Plan {
    /// The plan of `cargo xtask bench`'s section: the full one, or the fixtures with one seed (`quick`).
    pub fn for_bench(quick: bool) -> Self {
        if quick {
            Self {
                seeds: 1,
                sizes: Vec::new(),
                time: 1.0,
            }
        } else {
            Self {
                seeds: 3,
                sizes: vec![100.0, 300.0],
                time: 1.0,
            }
        }
    }
}

/// One row's worlds: a fixture run under every seed, or a generated kind and size, one world per seed.
struct Case {
    name: String,
    size: f64,
    runs: Vec<(u64, World)>,
}

fn side(world: &World) -> f64 {
    let b = world.bounds;
    (b.max.x - b.min.x).max(b.max.y - b.min.y)
}

/// The worlds: the fixtures with unknown obstacles, then generated ones with a fifth of them unknown.
fn cases(plan: &Plan) -> anyhow::Result<Vec<Case>> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../fixtures");
    let mut out = Vec::new();
    for f in FIXTURES {
        let path = root.join(f);
        let world = tpp_geom::load_world(&path).with_context(|| path.display().to_string())?;
        out.push(Case {
            name: world.name.clone(),
            size: side(&world),
            runs: (1..=plan.seeds).map(|s| (s, world.clone())).collect(),
        });
    }
    for &size in &plan.sizes {
        for kind in [WorldKind::Cluttered, WorldKind::Structured(Layout::Rooms)] {
            let mut runs = Vec::new();
            for seed in 1..=plan.seeds {
                let mut config = GeneratorConfig::for_size(kind, size);
                config.unknown_fraction = 0.2;
                config.seed = seed;
                let world = generate(&config).map_err(|e| anyhow::anyhow!("generating a {size} m world: {e}"))?;
                runs.push((seed, world));
            }
            out.push(Case {
                name: format!("{}-{size}", kind.name()),
                size,
                runs,
            });
        }
    }
    Ok(out)
}

/// One simulation with the initial plan under `time` seconds of wall clock; the trace and its wall time.
/// `from_scratch` turns on the from-scratch baseline of local correction (`SimConfig::local_from_scratch`).
fn simulate_once(world: &World, seed: u64, time: f64, from_scratch: bool) -> anyhow::Result<(Trace, f64)> {
    let base = BaseConfig {
        budget: PlanBudget::WallClock(Duration::from_secs_f64(time)),
        seed,
    };
    let solver = TaskSolver::new(TaskPlannerKind::Native, seed);
    let started = Instant::now();
    let config = SimConfig {
        local_from_scratch: from_scratch,
        ..SimConfig::new(base)
    };
    let out = simulate(world, &config, &solver).map_err(|e| anyhow::anyhow!("{} seed {seed}: {e}", world.name))?;
    let wall = started.elapsed().as_secs_f64();
    let mode = if from_scratch { " (from scratch)" } else { "" };
    eprintln!(
        "{} seed {seed}{mode}: completed {}, {} collisions, {wall:.1} s",
        world.name, out.trace.completed, out.trace.collisions
    );
    Ok((out.trace, wall))
}

/// Runs `plan` one simulation at a time; the rows and the total wall time.
pub fn measure(plan: &Plan) -> anyhow::Result<(Vec<Row>, f64)> {
    let started = Instant::now();
    let mut rows = Vec::new();
    for case in cases(plan)? {
        let mut traces = Vec::new();
        let mut scratch = Vec::new();
        let mut walls = Vec::new();
        for (seed, world) in &case.runs {
            let (trace, wall) = simulate_once(world, *seed, plan.time, false)?;
            traces.push(trace);
            walls.push(wall);
            scratch.push(simulate_once(world, *seed, plan.time, true)?.0);
        }
        rows.push(table::row(&case.name, case.size, &traces, &scratch, &walls));
    }
    Ok((rows, started.elapsed().as_secs_f64()))
}

/// The report's opening paragraph.
fn header(plan: &Plan, total_s: f64, revision: &str) -> String {
    format!(
        "{} seeds per world (generated worlds: {:?} m, cluttered and structured rooms, a fifth of the obstacles \
         unknown, one world per seed), initial plan {} s wall clock, simulations one at a time, {:.0} s in all; \
         git {revision}; host: {}, {} cores, load average {}. Latencies are wall-clock `latency_s`; targets \
         (issue 11): local correction median / p95 / max <= 20 / 50 / 100 ms, global re-plan p95 <= 1 s up to \
         100 m and <= 3 s beyond, stopped <= 2% of the mission, 0 collisions.",
        plan.seeds,
        plan.sizes,
        plan.time,
        total_s,
        crate::host::cpu_model(),
        crate::host::cores(),
        crate::host::load_average()
    )
}

/// Writes `realtime.md`, `realtime.json` and `realtime-latency.svg` into `dir`; returns the markdown.
fn write_report(dir: &Path, rows: &[Row], header: &str) -> anyhow::Result<String> {
    std::fs::create_dir_all(dir)?;
    let md = table::markdown(rows, header);
    std::fs::write(dir.join("realtime.md"), &md)?;
    std::fs::write(dir.join("realtime.json"), serde_json::to_string_pretty(rows)?)?;
    std::fs::write(dir.join("realtime-latency.svg"), table::plot(rows))?;
    Ok(md)
}

/// The section of `cargo xtask bench`: runs [`Plan::for_bench`] and writes its report into `dir`; returns
/// the markdown.
pub fn section(quick: bool, dir: &Path, revision: &str) -> anyhow::Result<String> {
    let plan = Plan::for_bench(quick);
    let (rows, total) = measure(&plan)?;
    write_report(dir, &rows, &header(&plan, total, revision))
}

/// Runs `cargo xtask realtime`.
pub fn run(args: &RealtimeArgs) -> anyhow::Result<()> {
    if !(args.time.is_finite() && args.time > 0.0) || args.seeds == 0 {
        anyhow::bail!("--time must be a positive number of seconds and --seeds at least 1");
    }
    let plan = Plan {
        seeds: args.seeds,
        sizes: args.sizes.clone(),
        time: args.time,
    };
    let (rows, total) = measure(&plan)?;
    let md = write_report(&args.out, &rows, &header(&plan, total, &crate::host::git_revision()))?;
    print!("{md}");
    Ok(())
}
