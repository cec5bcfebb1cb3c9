//! `cargo xtask dynamic`: DA-TPP on dynamic worlds (issue 12): every fixture, and generated worlds of both
//! kinds (100 m and 300 m by default) with moving and transient obstacles and a fifth of the standing ones
//! unknown, a few seeds each. Each run is the simulator under an iteration budget, so a row is the same on
//! any machine and the runs may go in parallel. Reports per world the runs, collisions, completed runs,
//! the local corrections, global re-plans and scans that changed the map (per run), and the driven cost
//! against the initial plan's, as markdown and JSON in `target/bench/dynamic/`.
//!
//! The door pairs come last (with the fixtures): `fixtures/pallet-removed.toml` (a pallet across the short way, gone at t = 60)
//! and `fixtures/doors.toml`, each against the same world with every obstacle that goes away removed (the
//! door never closed). The ratio is the driven cost of the moves that began after the last obstacle went
//! away, over the driven cost of the same last moves in the reference run (issue 12: within 10%).

use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::Context as _;
use clap::Args;
use rayon::prelude::*;
use serde::Serialize;
use tpp_geom::generate::{generate, GeneratorConfig, Layout, WorldKind};
use tpp_geom::World;
use tpp_supervisor::base::{BaseConfig, PlanBudget};
use tpp_supervisor::sim::trace::{EventKind, Trace};
use tpp_supervisor::sim::{simulate, SimConfig};
use tpp_supervisor::solver::{TaskPlannerKind, TaskSolver};

/// Arguments of `cargo xtask dynamic`.
#[derive(Debug, Args)]
pub struct DynamicArgs {
    /// Seeds per world.
    #[arg(long, default_value_t = 3)]
    seeds: u64,
    /// Sides of the generated worlds, metres.
    #[arg(long, value_delimiter = ',', default_value = "100,300")]
    sizes: Vec<f64>,
    /// Moving obstacles per generated world, per 100 m of side.
    #[arg(long, default_value_t = 3)]
    movers: usize,
    /// Transient obstacles per generated world, per 100 m of side.
    #[arg(long, default_value_t = 3)]
    transient: usize,
    /// Multi-tree iterations of the initial plan.
    #[arg(long, default_value_t = 20_000)]
    iterations: u64,
    /// Leave out the fixtures.
    #[arg(long)]
    no_fixtures: bool,
    /// Leave out the generated worlds.
    #[arg(long)]
    no_generated: bool,
    /// Only the door pairs.
    #[arg(long)]
    doors_only: bool,
    /// Where the report goes.
    #[arg(long, default_value = "target/bench/dynamic")]
    out: PathBuf,
}

/// One row: a world over its seeds.
#[derive(Debug, Serialize)]
struct Row {
    world: String,
    runs: usize,
    collisions: u64,
    completed: usize,
    local_corrections: f64,
    global_replans: f64,
    map_changes: f64,
    /// Driven cost over the initial plan's cost, median over the runs.
    cost_ratio: Option<f64>,
    /// The seeds whose run collided or did not complete.
    failed_seeds: Vec<u64>,
}

fn per_run(traces: &[Trace], kind: EventKind) -> f64 {
    let n: usize = traces.iter().map(|t| t.events_of(kind).count()).sum();
    n as f64 / traces.len().max(1) as f64
}

fn median(mut v: Vec<f64>) -> Option<f64> {
    v.sort_by(f64::total_cmp);
    (!v.is_empty()).then(|| v[(v.len() - 1) / 2])
}

fn row(name: &str, runs: &[(u64, Trace, f64)]) -> Row {
    let traces: Vec<Trace> = runs.iter().map(|(_, t, _)| t.clone()).collect();
    Row {
        world: name.to_string(),
        runs: runs.len(),
        collisions: traces.iter().map(|t| t.collisions).sum(),
        completed: traces.iter().filter(|t| t.completed).count(),
        local_corrections: per_run(&traces, EventKind::LocalCorrection),
        global_replans: per_run(&traces, EventKind::GlobalReplan),
        map_changes: per_run(&traces, EventKind::ObstacleDetected),
        cost_ratio: median(
            runs.iter()
                .filter(|(_, _, planned)| *planned > 0.0)
                .map(|(_, t, planned)| t.executed_cost / planned)
                .collect(),
        ),
        failed_seeds: runs
            .iter()
            .filter(|(_, t, _)| t.collisions > 0 || !t.completed)
            .map(|(s, _, _)| *s)
            .collect(),
    }
}

/// A door pair's figures.
#[derive(Debug, Serialize)]
struct DoorRow {
    world: String,
    seed: u64,
    /// When the last obstacle that goes away went, simulated seconds.
    reopened_at: f64,
    /// Moves that began after it.
    moves: usize,
    driven_after: f64,
    reference: f64,
    ratio: f64,
}

/// The driven costs of the moves in `trace`, each with the time it began.
fn moves(trace: &Trace) -> Vec<(f64, f64)> {
    let mut began = 0.0;
    let mut out = Vec::new();
    for e in &trace.events {
        if e.kind == EventKind::ActionDone {
            if e.action.as_deref() == Some("move") {
                out.push((began, e.cost_after.unwrap_or(f64::INFINITY)));
            }
            began = e.t;
        }
    }
    out
}

/// The door pair of the fixture `file` for `seed`.
fn door_pair(file: &str, seed: u64, iterations: u64) -> anyhow::Result<DoorRow> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../fixtures").join(file);
    let world = tpp_geom::load_world(&path).with_context(|| path.display().to_string())?;
    let ends = |o: &tpp_geom::Obstacle| o.present.and_then(|p| p.until);
    let reopened_at = world.obstacles.iter().filter_map(ends).fold(0.0, f64::max);
    let mut reference = world.clone();
    reference.obstacles.retain(|o| ends(o).is_none());
    let (_, door, _) = run_one(&world, seed, iterations)?;
    let (_, open, _) = run_one(&reference, seed, iterations)?;
    let after: Vec<f64> = moves(&door)
        .into_iter()
        .filter(|&(t, _)| t >= reopened_at)
        .map(|(_, c)| c)
        .collect();
    let open = moves(&open);
    let reference_cost: f64 = open[open.len().saturating_sub(after.len())..].iter().map(|m| m.1).sum();
    let driven_after: f64 = after.iter().sum();
    Ok(DoorRow {
        world: world.name.clone(),
        seed,
        reopened_at,
        moves: after.len(),
        driven_after,
        reference: reference_cost,
        ratio: driven_after / reference_cost,
    })
}

/// The fixtures (every world file of `fixtures/`), then the generated dynamic worlds.
/// Every fixture world, in file-name order.
pub(crate) fn fixture_worlds() -> anyhow::Result<Vec<World>> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../fixtures");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&root)?
        .filter_map(|e| Some(e.ok()?.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    files
        .iter()
        .map(|path| tpp_geom::load_world(path).with_context(|| path.display().to_string()))
        .collect()
}

fn worlds(args: &DynamicArgs) -> anyhow::Result<Vec<World>> {
    let mut out = if args.no_fixtures {
        Vec::new()
    } else {
        fixture_worlds()?
    };
    let sizes: &[f64] = if args.no_generated { &[] } else { &args.sizes };
    for &size in sizes {
        for kind in [WorldKind::Cluttered, WorldKind::Structured(Layout::Rooms)] {
            let mut config = GeneratorConfig::for_size(kind, size);
            let per = (size / 100.0).ceil().max(1.0) as usize;
            config.unknown_fraction = 0.2;
            config.movers = args.movers * per;
            config.transients = args.transient * per;
            let mut world = generate(&config).map_err(|e| anyhow::anyhow!("generating a {size} m world: {e}"))?;
            world.name = format!(
                "{} (+{} movers, +{} transient)",
                world.name, config.movers, config.transients
            );
            out.push(world);
        }
    }
    Ok(out)
}

/// One run: its trace and the initial plan's cost.
fn run_one(world: &World, seed: u64, iterations: u64) -> anyhow::Result<(u64, Trace, f64)> {
    let base = BaseConfig {
        budget: PlanBudget::Iterations(iterations),
        seed,
    };
    let solver = TaskSolver::new(TaskPlannerKind::Native, seed);
    let out = simulate(world, &SimConfig::new(base), &solver)
        .map_err(|e| anyhow::anyhow!("{} seed {seed}: {e}", world.name))?;
    eprintln!(
        "{} seed {seed}: completed {}, {} collisions",
        world.name, out.trace.completed, out.trace.collisions
    );
    Ok((seed, out.trace, out.initial.total_cost()))
}

fn markdown(rows: &[Row], args: &DynamicArgs) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# Dynamic worlds\n\n{} seeds per generated world (fixtures: the same seeds), initial plan {} iterations.\n",
        args.seeds, args.iterations
    );
    let _ = writeln!(
        s,
        "| world | runs | collisions | completed | local / run | global / run | map changes / run | driven / planned cost | failed seeds |"
    );
    let _ = writeln!(s, "| --- | --- | --- | --- | --- | --- | --- | --- | --- |");
    for r in rows {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {}/{} | {:.1} | {:.1} | {:.1} | {} | {:?} |",
            r.world,
            r.runs,
            r.collisions,
            r.completed,
            r.runs,
            r.local_corrections,
            r.global_replans,
            r.map_changes,
            r.cost_ratio.map_or_else(|| "-".to_string(), |c| format!("{c:.3}")),
            r.failed_seeds
        );
    }
    s
}

fn door_markdown(rows: &[DoorRow]) -> String {
    let mut s = String::from(
        "\n## Door pairs\n\n| world | seed | reopened at s | moves after | driven cost after | door never closed | ratio |\n| --- | --- | --- | --- | --- | --- | --- |\n",
    );
    for r in rows {
        let _ = writeln!(
            s,
            "| {} | {} | {:.1} | {} | {:.3} | {:.3} | {:.3} |",
            r.world, r.seed, r.reopened_at, r.moves, r.driven_after, r.reference, r.ratio
        );
    }
    s
}

/// Runs `cargo xtask dynamic`.
pub fn run(args: &DynamicArgs) -> anyhow::Result<()> {
    let worlds = if args.doors_only { Vec::new() } else { worlds(args)? };
    let jobs: Vec<(usize, u64)> = (0..worlds.len())
        .flat_map(|w| (1..=args.seeds).map(move |s| (w, s)))
        .collect();
    let results: Vec<anyhow::Result<(u64, Trace, f64)>> = jobs
        .par_iter()
        .map(|&(w, seed)| run_one(&worlds[w], seed, args.iterations))
        .collect();
    let mut by_world: Vec<Vec<(u64, Trace, f64)>> = vec![Vec::new(); worlds.len()];
    for (&(w, _), r) in jobs.iter().zip(results) {
        by_world[w].push(r?);
    }
    let rows: Vec<Row> = worlds
        .iter()
        .zip(&by_world)
        .map(|(w, runs)| row(&w.name, runs))
        .collect();
    std::fs::create_dir_all(&args.out)?;
    let files: &[&str] = if args.no_fixtures {
        &[]
    } else {
        &["pallet-removed.toml", "doors.toml"]
    };
    let pairs: Vec<(&str, u64)> = files
        .iter()
        .copied()
        .flat_map(|f| (1..=args.seeds).map(move |s| (f, s)))
        .collect();
    let doors: Vec<DoorRow> = pairs
        .par_iter()
        .map(|&(f, seed)| door_pair(f, seed, args.iterations))
        .collect::<anyhow::Result<_>>()?;
    let md = markdown(&rows, args) + &door_markdown(&doors);
    std::fs::write(args.out.join("dynamic.md"), &md)?;
    let json = serde_json::json!({ "worlds": rows, "door_pairs": doors });
    std::fs::write(args.out.join("dynamic.json"), serde_json::to_string_pretty(&json)?)?;
    print!("{md}");
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn median_of_odd_and_even_counts() {
        assert_eq!(median(vec![3.0, 1.0, 2.0]), Some(2.0));
        assert_eq!(median(vec![4.0, 1.0, 2.0, 3.0]), Some(2.0));
        assert_eq!(median(vec![]), None);
    }
}
