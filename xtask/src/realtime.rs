//! `cargo xtask realtime`: the real-time figures of DA-TPP's execution (issue 11): on the fixtures with
//! unknown obstacles and generated worlds of both kinds with unknown obstacles, a few seeds each, one run
//! at a time (no parallel trials while latency is measured), the simulator under a wall-clock budget (so
//! every planning step costs its measured time). Reports per world the local-correction `latency_s`
//! median / p95 / max, the same median with the from-scratch baseline (a new T-RRT* from the robot at each
//! correction instead of the repair, `SimConfig::local_from_scratch`, the same seeds) and the ratio of the
//! two, the global re-plan p95, `stopped_s` against the mission's duration, collisions and
//! completion, as markdown and JSON in `target/bench/realtime/`.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Duration;

use anyhow::Context as _;
use clap::Args;
use serde::Serialize;
use tpp_geom::generate::{generate, GeneratorConfig, Layout, WorldKind};
use tpp_geom::World;
use tpp_supervisor::base::{BaseConfig, PlanBudget};
use tpp_supervisor::sim::trace::{EventKind, Trace};
use tpp_supervisor::sim::{simulate, SimConfig};
use tpp_supervisor::solver::{TaskPlannerKind, TaskSolver};

/// Arguments of `cargo xtask realtime`.
#[derive(Debug, Args)]
pub struct RealtimeArgs {
    /// Seeds per world.
    #[arg(long, default_value_t = 3)]
    seeds: u64,
    /// Sides of the generated worlds, metres.
    #[arg(long, value_delimiter = ',', default_value = "100")]
    sizes: Vec<f64>,
    /// Wall-clock budget of the initial plan, seconds.
    #[arg(long, default_value_t = 1.0)]
    time: f64,
    /// Where the report goes.
    #[arg(long, default_value = "target/bench/realtime")]
    out: PathBuf,
}

/// One row: a world over its seeds.
#[derive(Debug, Serialize)]
struct Row {
    world: String,
    runs: usize,
    local_corrections: usize,
    local_median_s: Option<f64>,
    local_p95_s: Option<f64>,
    local_max_s: Option<f64>,
    /// The from-scratch baseline (`SimConfig::local_from_scratch`, the same seeds): its corrections' count
    /// and median `latency_s`, and that median over the repair's.
    scratch_corrections: usize,
    scratch_median_s: Option<f64>,
    scratch_ratio: Option<f64>,
    global_replans: usize,
    global_p95_s: Option<f64>,
    stopped_fraction: f64,
    collisions: u64,
    completed: usize,
}

/// The `q` quantile (nearest rank) of sorted values.
fn quantile(sorted: &[f64], q: f64) -> Option<f64> {
    if sorted.is_empty() {
        return None;
    }
    let rank = ((q * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len());
    Some(sorted[rank - 1])
}

fn latencies(traces: &[Trace], kind: EventKind) -> Vec<f64> {
    let mut v: Vec<f64> = traces
        .iter()
        .flat_map(|t| t.events_of(kind).filter_map(|e| e.latency_s))
        .collect();
    v.sort_by(f64::total_cmp);
    v
}

fn row(name: &str, traces: &[Trace], scratch: &[Trace]) -> Row {
    let local = latencies(traces, EventKind::LocalCorrection);
    let from_scratch = latencies(scratch, EventKind::LocalCorrection);
    let scratch_median_s = quantile(&from_scratch, 0.5);
    let global = latencies(traces, EventKind::GlobalReplan);
    let stopped: f64 = traces.iter().map(|t| t.stopped_s).sum();
    let duration: f64 = traces.iter().map(|t| t.mission_duration).sum();
    Row {
        world: name.to_string(),
        runs: traces.len(),
        local_corrections: local.len(),
        local_median_s: quantile(&local, 0.5),
        local_p95_s: quantile(&local, 0.95),
        local_max_s: local.last().copied(),
        scratch_corrections: from_scratch.len(),
        scratch_median_s,
        scratch_ratio: scratch_median_s.zip(quantile(&local, 0.5)).map(|(s, r)| s / r),
        global_replans: global.len(),
        global_p95_s: quantile(&global, 0.95),
        stopped_fraction: if duration > 0.0 { stopped / duration } else { 0.0 },
        collisions: traces.iter().map(|t| t.collisions).sum(),
        completed: traces.iter().filter(|t| t.completed).count(),
    }
}

/// The worlds: the fixtures with unknown obstacles, then generated ones with a fifth of them unknown.
fn worlds(args: &RealtimeArgs) -> anyhow::Result<Vec<World>> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../fixtures");
    let mut out = Vec::new();
    for f in ["small-obstacle.toml", "blocked-corridor.toml", "warehouse.toml"] {
        let path = root.join(f);
        out.push(tpp_geom::load_world(&path).with_context(|| path.display().to_string())?);
    }
    for &size in &args.sizes {
        for kind in [WorldKind::Cluttered, WorldKind::Structured(Layout::Rooms)] {
            let mut config = GeneratorConfig::for_size(kind, size);
            config.unknown_fraction = 0.2;
            out.push(generate(&config).map_err(|e| anyhow::anyhow!("generating a {size} m world: {e}"))?);
        }
    }
    Ok(out)
}

fn ms(v: Option<f64>) -> String {
    v.map_or_else(|| "-".to_string(), |s| format!("{:.1}", s * 1e3))
}

fn markdown(rows: &[Row], args: &RealtimeArgs) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# Real-time execution\n\n{} seeds per world, initial plan {} s wall clock, runs one at a time.\n",
        args.seeds, args.time
    );
    let _ = writeln!(
        s,
        "| world | runs | local n | local median ms | local p95 ms | local max ms | scratch n | scratch median ms | scratch / repair | global n | global p95 ms | stopped / duration | collisions | completed |"
    );
    let _ = writeln!(
        s,
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
    );
    for r in rows {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {:.2}% | {} | {}/{} |",
            r.world,
            r.runs,
            r.local_corrections,
            ms(r.local_median_s),
            ms(r.local_p95_s),
            ms(r.local_max_s),
            r.scratch_corrections,
            ms(r.scratch_median_s),
            r.scratch_ratio.map_or_else(|| "-".to_string(), |x| format!("{x:.1}x")),
            r.global_replans,
            ms(r.global_p95_s),
            100.0 * r.stopped_fraction,
            r.collisions,
            r.completed,
            r.runs
        );
    }
    s
}

/// The runs of `world` over the seeds, one at a time; `from_scratch` turns on the from-scratch baseline of
/// local correction.
fn runs(world: &World, args: &RealtimeArgs, from_scratch: bool) -> anyhow::Result<Vec<Trace>> {
    let mut traces = Vec::new();
    for seed in 1..=args.seeds {
        let base = BaseConfig {
            budget: PlanBudget::WallClock(Duration::from_secs_f64(args.time)),
            seed,
        };
        let solver = TaskSolver::new(TaskPlannerKind::Native, seed);
        let config = SimConfig {
            local_from_scratch: from_scratch,
            ..SimConfig::new(base)
        };
        let out = simulate(world, &config, &solver).map_err(|e| anyhow::anyhow!("{} seed {seed}: {e}", world.name))?;
        let mode = if from_scratch { " (from scratch)" } else { "" };
        eprintln!("{} seed {seed}{mode}: completed {}", world.name, out.trace.completed);
        traces.push(out.trace);
    }
    Ok(traces)
}

/// Runs `cargo xtask realtime`.
pub fn run(args: &RealtimeArgs) -> anyhow::Result<()> {
    let mut rows = Vec::new();
    for world in worlds(args)? {
        let traces = runs(&world, args, false)?;
        let scratch = runs(&world, args, true)?;
        rows.push(row(&world.name, &traces, &scratch));
    }
    std::fs::create_dir_all(&args.out)?;
    let md = markdown(&rows, args);
    std::fs::write(args.out.join("realtime.md"), &md)?;
    std::fs::write(args.out.join("realtime.json"), serde_json::to_string_pretty(&rows)?)?;
    print!("{md}");
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_rank_quantiles() {
        let v = [1.0, 2.0, 3.0, 4.0];
        assert_eq!(quantile(&v, 0.5), Some(2.0));
        assert_eq!(quantile(&v, 0.95), Some(4.0));
        assert_eq!(quantile(&[], 0.5), None);
    }
}
