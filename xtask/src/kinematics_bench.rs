//! `cargo xtask kinematics`: the differential-drive body against the point body (issue 22). Every fixture
//! and generated dynamic worlds (both kinds, `--sizes`, `--worlds` generator seeds each, with moving and
//! transient obstacles and a fifth of the standing ones unknown) run under `--seeds` simulation seeds, once
//! with `kinematics = "point"` and once with `"unicycle"`, the same seed and iteration budget. Reports per
//! world the runs completed and the collisions of each body, the local corrections' wall-clock latency
//! (median and p95 over every correction of the row), and the unicycle's mission duration over the point
//! body's (median and worst run), as markdown and JSON in `target/bench/kinematics/`. One run at a time by
//! default (`--jobs`), so that the latencies are not run against each other.

use std::fmt::Write as _;
use std::path::PathBuf;

use clap::Args;
use rayon::prelude::*;
use serde::Serialize;
use tpp_geom::generate::{generate, GeneratorConfig, Layout, WorldKind};
use tpp_geom::{Kinematics, World};
use tpp_supervisor::base::{BaseConfig, PlanBudget};
use tpp_supervisor::sim::trace::{EventKind, Trace};
use tpp_supervisor::sim::{simulate, SimConfig};
use tpp_supervisor::solver::{TaskPlannerKind, TaskSolver};

/// Arguments of `cargo xtask kinematics`.
#[derive(Debug, Args)]
pub struct KinematicsArgs {
    /// Simulation seeds per world.
    #[arg(long, default_value_t = 3)]
    seeds: u64,
    /// Generator seeds per generated kind and size.
    #[arg(long, default_value_t = 3)]
    worlds: u64,
    /// Sides of the generated worlds, metres (none: fixtures only).
    #[arg(long, value_delimiter = ',', default_value = "100,300")]
    sizes: Vec<f64>,
    /// Multi-tree iterations of the initial plan.
    #[arg(long, default_value_t = 20_000)]
    iterations: u64,
    /// Leave out the fixtures.
    #[arg(long)]
    no_fixtures: bool,
    /// Runs at once.
    #[arg(long, default_value_t = 1)]
    jobs: usize,
    /// Where the report goes.
    #[arg(long, default_value = "target/bench/kinematics")]
    out: PathBuf,
}

/// One world's figures over its seeds.
#[derive(Debug, Serialize)]
struct Row {
    world: String,
    runs: usize,
    completed: [usize; 2],
    collisions: [u64; 2],
    /// Local-correction latency, seconds: median and p95 of each body (`None` without corrections).
    local_median: [Option<f64>; 2],
    local_p95: [Option<f64>; 2],
    /// Unicycle duration over point duration: median and the worst run.
    duration_ratio: Option<f64>,
    worst_ratio: Option<f64>,
}

fn quantile(mut v: Vec<f64>, q: f64) -> Option<f64> {
    v.sort_by(f64::total_cmp);
    (!v.is_empty()).then(|| v[((v.len() - 1) as f64 * q).round() as usize])
}

fn with_body(world: &World, kinematics: Kinematics) -> World {
    let mut w = world.clone();
    w.robot.kinematics = kinematics;
    w
}

fn run_one(world: &World, seed: u64, iterations: u64) -> anyhow::Result<Trace> {
    let base = BaseConfig {
        budget: PlanBudget::Iterations(iterations),
        seed,
    };
    let solver = TaskSolver::new(TaskPlannerKind::Native, seed);
    let out = simulate(world, &SimConfig::new(base), &solver)
        .map_err(|e| anyhow::anyhow!("{} seed {seed}: {e}", world.name))?;
    let t = &out.trace;
    eprintln!(
        "{} [{}] seed {seed}: completed {}, {} collisions, {:.1} s",
        world.name,
        world.robot.kinematics.name(),
        t.completed,
        t.collisions,
        t.mission_duration
    );
    Ok(out.trace)
}

fn row(name: &str, runs: &[(Trace, Trace)]) -> Row {
    let latencies = |pick: fn(&(Trace, Trace)) -> &Trace| {
        runs.iter()
            .flat_map(|r| {
                pick(r)
                    .events_of(EventKind::LocalCorrection)
                    .filter_map(|e| e.latency_s)
            })
            .collect::<Vec<f64>>()
    };
    let (point, unicycle) = (latencies(|r| &r.0), latencies(|r| &r.1));
    let ratios: Vec<f64> = runs
        .iter()
        .filter(|(p, _)| p.mission_duration > 0.0)
        .map(|(p, u)| u.mission_duration / p.mission_duration)
        .collect();
    Row {
        world: name.to_string(),
        runs: runs.len(),
        completed: [
            runs.iter().filter(|r| r.0.completed).count(),
            runs.iter().filter(|r| r.1.completed).count(),
        ],
        collisions: [
            runs.iter().map(|r| r.0.collisions).sum(),
            runs.iter().map(|r| r.1.collisions).sum(),
        ],
        local_median: [quantile(point.clone(), 0.5), quantile(unicycle.clone(), 0.5)],
        local_p95: [quantile(point, 0.95), quantile(unicycle, 0.95)],
        duration_ratio: quantile(ratios.clone(), 0.5),
        worst_ratio: ratios.into_iter().reduce(f64::max),
    }
}

fn worlds(args: &KinematicsArgs) -> anyhow::Result<Vec<World>> {
    let mut out = if args.no_fixtures {
        Vec::new()
    } else {
        crate::dynamic_bench::fixture_worlds()?
    };
    for &size in &args.sizes {
        for kind in [WorldKind::Cluttered, WorldKind::Structured(Layout::Rooms)] {
            for seed in 1..=args.worlds {
                let mut config = GeneratorConfig::for_size(kind, size);
                let per = (size / 100.0).ceil().max(1.0) as usize;
                (config.unknown_fraction, config.movers, config.transients, config.seed) =
                    (0.2, 3 * per, 3 * per, seed);
                out.push(generate(&config).map_err(|e| anyhow::anyhow!("generating a {size} m world: {e}"))?);
            }
        }
    }
    Ok(out)
}

fn fmt_s(v: Option<f64>) -> String {
    v.map_or_else(|| "-".to_string(), |s| format!("{:.1}", s * 1000.0))
}

fn markdown(rows: &[Row], args: &KinematicsArgs, load: &str) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# Point and unicycle bodies\n\n{} simulation seeds per world, {} generator seeds per generated kind and \
         size, initial plan {} iterations, {} run(s) at a time, load average {load}.\n",
        args.seeds, args.worlds, args.iterations, args.jobs
    );
    s.push_str(
        "| world | runs | completed point / unicycle | collisions point / unicycle | local median ms point / unicycle \
         | local p95 ms point / unicycle | duration unicycle / point (median, worst) |\n| --- | --- | --- | --- | --- | --- | --- |\n",
    );
    for r in rows {
        let _ = writeln!(
            s,
            "| {} | {} | {} / {} | {} / {} | {} / {} | {} / {} | {} ({}) |",
            r.world,
            r.runs,
            r.completed[0],
            r.completed[1],
            r.collisions[0],
            r.collisions[1],
            fmt_s(r.local_median[0]),
            fmt_s(r.local_median[1]),
            fmt_s(r.local_p95[0]),
            fmt_s(r.local_p95[1]),
            r.duration_ratio.map_or_else(|| "-".into(), |x| format!("{x:.3}")),
            r.worst_ratio.map_or_else(|| "-".into(), |x| format!("{x:.3}")),
        );
    }
    s
}

/// Runs `cargo xtask kinematics`.
pub fn run(args: &KinematicsArgs) -> anyhow::Result<()> {
    let worlds = worlds(args)?;
    let jobs: Vec<(usize, u64)> = (0..worlds.len())
        .flat_map(|w| (1..=args.seeds).map(move |s| (w, s)))
        .collect();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(args.jobs.max(1)).build()?;
    let results: Vec<anyhow::Result<(Trace, Trace)>> = pool.install(|| {
        jobs.par_iter()
            .map(|&(w, seed)| {
                let point = run_one(&with_body(&worlds[w], Kinematics::Point), seed, args.iterations)?;
                let unicycle = run_one(&with_body(&worlds[w], Kinematics::Unicycle), seed, args.iterations)?;
                Ok((point, unicycle))
            })
            .collect()
    });
    let mut by_world: Vec<Vec<(Trace, Trace)>> = (0..worlds.len()).map(|_| Vec::new()).collect();
    for (&(w, _), r) in jobs.iter().zip(results) {
        by_world[w].push(r?);
    }
    let rows: Vec<Row> = worlds
        .iter()
        .zip(&by_world)
        .map(|(w, runs)| row(&w.name, runs))
        .collect();
    let load = std::fs::read_to_string("/proc/loadavg")
        .map(|l| l.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_else(|_| "unknown".to_string());
    std::fs::create_dir_all(&args.out)?;
    let md = markdown(&rows, args, &load);
    std::fs::write(args.out.join("kinematics.md"), &md)?;
    std::fs::write(args.out.join("kinematics.json"), serde_json::to_string_pretty(&rows)?)?;
    print!("{md}");
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_pick_the_nearest_rank() {
        assert_eq!(quantile(vec![3.0, 1.0, 2.0], 0.5), Some(2.0));
        assert_eq!(quantile((1..=20).map(f64::from).collect(), 0.95), Some(19.0));
        assert_eq!(quantile(Vec::new(), 0.5), None);
    }
}
