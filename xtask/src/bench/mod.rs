//! `cargo xtask bench`: the paper's evaluation (section V-A) with the isolated-TP and UP2TA baselines, plus the
//! anytime (Fig. 4) and dynamic (Fig. 5) figures and the views of a run. It reports each stage on stderr with
//! the time spent, and the suite, its longest stage, with a progress bar and an estimate of the time left
//! (worlds weighted by their size). The real-time section of `cargo xtask realtime` (every simulation twice,
//! with the repair and from scratch: the longest section, `realtime.md`, `realtime-latency.svg`) runs only
//! with `--realtime`, and in `--quick`'s smoke run on the fixtures with one seed; `scale` and `dynamic` are
//! subcommands of their own.
//!
//! Worlds come from the `tpp-geom` generators (sizes x kinds x seeds). Every planner's plan is scored by the same
//! exact eq. (1) code ([`score::score_mission`]); an invalid plan is a failure in the tables, never a score.
//!
//! Budgets, and why they are fair:
//! - DA-TPP gets a work budget of multi-tree iterations, `--budget * sqrt(size / 50)` nominal seconds (see
//!   `run::da_tpp_iterations`); it also keeps iterating until the landmark graph is connected, as the base
//!   planner does.
//! - Isolated TP runs a bidirectional T-RRT* for each move it chose (and more iterations until a path is
//!   found), in two rows: `isolated-tp` at equal *total* work (DA-TPP's iterations spread evenly over its
//!   moves) and `isolated-tp-pair` at equal work *per pair* (each move gets the `2/n` of DA-TPP's iterations
//!   that the pair's two trees get, `n` landmarks). The first spends what DA-TPP spends; the second gives each
//!   path the sampling DA-TPP's path for that pair had.
//! - UP2TA's grid searches are complete and run to the end; they have no budget to set. The grid build is
//!   preprocessing and is timed apart from the queries (the `preprocessing_s` column).
//!
//! Results name the commit they measured and a run on a tree with uncommitted changes is refused unless
//! `--allow-dirty`, which records the revision as `HASH-dirty`.
//!
//! Budgets are counted in iterations, not seconds, so the costs are the same whatever `--jobs` is and whatever
//! else the machine is doing; only the measured planning times vary.

pub mod figures;
pub mod mission;
pub mod plots;
pub mod report;
pub mod run;
pub mod score;
pub mod views;

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use clap::Args;

use mission::TaskPlannerChoice;
use run::{fresh_dir, run_suite, Suite, WorldSpec, PLANNERS};

/// Arguments of `cargo xtask bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// World sizes in metres (S x S).
    #[arg(long, value_delimiter = ',', default_value = "50,100,300")]
    pub sizes: Vec<u32>,
    /// World kinds: cluttered, structured.
    #[arg(long, value_delimiter = ',', default_value = "cluttered,structured")]
    pub kinds: Vec<String>,
    /// Seeds per size and kind (seeds 1..=N).
    #[arg(long, default_value_t = 10)]
    pub seeds: u64,
    /// Landmarks per world, the base included.
    #[arg(long, default_value_t = 8)]
    pub landmarks: usize,
    /// Worlds run at once (default: the number of cores).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// A smoke run of at most two minutes: 50 and 100 m, two seeds, half budgets, small figures.
    #[arg(long)]
    pub quick: bool,
    /// The task planner of every planner: native, or lpg (the paper's configuration).
    #[arg(long, value_enum, default_value_t = TaskPlannerChoice::Native)]
    pub task_planner: TaskPlannerChoice,
    /// DA-TPP's path-planning budget: nominal seconds on a 50 m map, times sqrt(size / 50) on larger ones.
    #[arg(long, default_value_t = 1.0)]
    pub budget: f64,
    /// Output root (a fresh folder is made inside it).
    #[arg(long, default_value = "target/bench")]
    pub out: PathBuf,
    /// Run on a tree with uncommitted changes, recording the revision as `HASH-dirty`.
    #[arg(long)]
    pub allow_dirty: bool,
    /// Measure only the anytime loop's search-cost gate: the Fig. 4 run on seeds 1..=`--seeds`, with the gate
    /// and without it, alternated, printing final cost and time per seed as Markdown.
    #[arg(long)]
    pub gate_ablation: bool,
    /// Also run the real-time section (`cargo xtask realtime`'s bench plan: every fixture and generated
    /// 100 and 300 m worlds, 3 seeds, each simulated with the repair and from scratch, one at a time; long).
    /// `--quick` runs its fixtures with one seed either way.
    #[arg(long)]
    pub realtime: bool,
    /// Redraw Fig. 3 and Fig. 4 of an earlier run's folder from its `trials.json` and `fig4-anytime.csv`,
    /// running nothing.
    #[arg(long, value_name = "DIR")]
    pub replot: Option<PathBuf>,
}

/// Redraws the figures of the run in `dir` from its recorded trials and anytime samples.
fn replot(dir: &std::path::Path) -> Result<()> {
    let read = |name: &str| std::fs::read_to_string(dir.join(name)).with_context(|| format!("reading {name}"));
    let trials: Vec<report::Trial> = serde_json::from_str(&read("trials.json")?).context("parsing trials.json")?;
    let (fig3a, fig3b) = figures::fig3(&trials);
    std::fs::write(dir.join("fig3a-time.svg"), fig3a)?;
    std::fs::write(dir.join("fig3b-cost.svg"), fig3b)?;
    let mut samples = Vec::new();
    for (k, line) in read("fig4-anytime.csv")?.lines().enumerate().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let bad = || {
            anyhow::anyhow!(
                "fig4-anytime.csv line {}: expected t_s,iterations,cost,order_changed",
                k + 1
            )
        };
        if f.len() != 4 {
            return Err(bad());
        }
        samples.push(figures::AnytimeSample {
            t: f[0].parse().map_err(|_| bad())?,
            iterations: f[1].parse().map_err(|_| bad())?,
            cost: f[2].parse().map_err(|_| bad())?,
            order_changed: f[3].parse().map_err(|_| bad())?,
        });
    }
    std::fs::write(dir.join("fig4-anytime.svg"), figures::fig4(&samples))?;
    println!("{}", dir.display());
    Ok(())
}

/// Step 1: the arguments checked, and the suite they describe (with the sizes, seeds and budget scale used).
fn suite_of(args: &BenchArgs) -> Result<(Suite, Vec<u32>, u64, f64)> {
    for k in &args.kinds {
        if k != "cluttered" && k != "structured" {
            bail!("--kinds takes cluttered and structured, not {k:?}");
        }
    }
    if args.landmarks < 2 || !(args.budget.is_finite() && args.budget > 0.0) {
        bail!("--landmarks must be at least 2 and --budget a positive number of seconds");
    }
    let (sizes, seeds, scale) = if args.quick {
        (vec![50, 100], 2, args.budget * 0.5)
    } else {
        (args.sizes.clone(), args.seeds, args.budget)
    };
    let mut worlds = Vec::new();
    for &size in &sizes {
        for kind in &args.kinds {
            for seed in 1..=seeds {
                worlds.push(WorldSpec {
                    size,
                    kind: kind.clone(),
                    seed,
                });
            }
        }
    }
    let suite = Suite {
        worlds,
        landmarks: args.landmarks,
        task_planner: args.task_planner,
        budget_scale: scale,
    };
    Ok((suite, sizes, seeds, scale))
}

/// Step 3: Fig. 4, the anytime planner on the first 100 m cluttered world from its first solution (the base
/// planner stops as soon as the landmark graph is connected, budget 0, as the paper's section V-B runs it),
/// then growing in chunks; returns the SVG and the CSV of its samples.
fn fig4_files(args: &BenchArgs) -> Result<(String, String)> {
    let anytime_spec = WorldSpec {
        size: 100,
        kind: "cluttered".into(),
        seed: 1,
    };
    let anytime_world = anytime_spec.world(args.landmarks)?;
    let nominal = tpp_supervisor::defaults::NOMINAL_ITERATIONS_PER_SECOND;
    let (steps, chunk) = if args.quick {
        (12, nominal / 20)
    } else {
        (40, nominal / 10)
    };
    let samples = figures::anytime_run(&anytime_world, 1, 0, chunk, steps, 0.03)?;
    let csv: String = std::iter::once("t_s,iterations,cost,order_changed\n".to_owned())
        .chain(
            samples
                .iter()
                .map(|s| format!("{},{},{},{}\n", s.t, s.iterations, s.cost, s.order_changed)),
        )
        .collect();
    Ok((figures::fig4(&samples), csv))
}

/// `--gate-ablation`: the Fig. 4 anytime run with and without the search-cost gate, same seeds, alternated so
/// that machine load falls on both alike. Prints a Markdown table.
fn gate_ablation(args: &BenchArgs, revision: &str) -> Result<()> {
    let world = WorldSpec {
        size: 100,
        kind: "cluttered".into(),
        seed: 1,
    }
    .world(args.landmarks)?;
    let nominal = tpp_supervisor::defaults::NOMINAL_ITERATIONS_PER_SECOND;
    let (steps, chunk) = if args.quick {
        (12, nominal / 20)
    } else {
        (40, nominal / 10)
    };
    println!(
        "Anytime search-cost gate, Fig. 4 world (100 m cluttered, seed 1, {} landmarks), {steps} chunks of {chunk} \
         iterations after the first solution, eta_a 0.03; git {revision}; host: {}, {} cores.\n",
        args.landmarks,
        crate::host::cpu_model(),
        crate::host::cores()
    );
    println!("| seed | gate | final cost | first cost | task re-plans that changed the order | wall time s |");
    println!("| ---: | --- | ---: | ---: | ---: | ---: |");
    for seed in 1..=args.seeds.max(1) {
        for gate in [true, false] {
            let samples = figures::anytime_run_gated(&world, seed, 0, chunk, steps, 0.03, gate)?;
            let (first, last) = (samples.first(), samples.last());
            println!(
                "| {seed} | {} | {:.3} | {:.3} | {} | {:.3} |",
                if gate { "on" } else { "off" },
                last.map_or(f64::NAN, |s| s.cost),
                first.map_or(f64::NAN, |s| s.cost),
                samples.iter().filter(|s| s.order_changed).count(),
                last.map_or(f64::NAN, |s| s.t)
            );
        }
    }
    Ok(())
}

/// Step 6: the real-time section (issue 11) when it is wanted, one simulation at a time after the suite; else a
/// line saying how to run it.
fn realtime_section(wanted: bool, quick: bool, dir: &std::path::Path, revision: &str) -> Result<String> {
    if wanted {
        crate::realtime::section(quick, dir, revision)
    } else {
        Ok("## Real-time execution\n\nNot run: `cargo xtask bench --realtime` or `cargo xtask realtime`.\n".to_owned())
    }
}

/// Step 4: Fig. 5, the warehouse demo (unknown obstacles, eta_d 0.05, a 30 m laser) simulated at seed 1 under
/// `budget` iterations: the SVG and its summary.
fn fig5_file(budget: u64) -> Result<(String, String)> {
    let warehouse = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../fixtures/warehouse.toml");
    let world = tpp_geom::load_world(&warehouse).with_context(|| format!("loading {}", warehouse.display()))?;
    figures::fig5(&world, 1, budget)
}

/// Runs `cargo xtask bench`.
pub fn run(args: &BenchArgs) -> Result<()> {
    if let Some(dir) = &args.replot {
        return replot(dir);
    }
    let revision = crate::host::revision_for_results(args.allow_dirty)?;
    if args.gate_ablation {
        return gate_ablation(args, &revision);
    }
    let (suite, sizes, seeds, scale) = suite_of(args)?;
    let jobs = args
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let dir = fresh_dir(&args.out)?;
    eprintln!(
        "cargo xtask bench: {} worlds x {} planners on {jobs} threads",
        suite.worlds.len(),
        PLANNERS.len()
    );
    let with_realtime = args.quick || args.realtime;
    let stages = if with_realtime { 5 } else { 4 };
    let started = std::time::Instant::now();
    let stage = |k: usize, what: &str| {
        eprintln!(
            "[{k}/{stages}] {what} ({:.0} s so far)",
            started.elapsed().as_secs_f64()
        );
    };
    // Step 2: the suite and Fig. 3.
    stage(1, "the suite: every planner on every world");
    let t0 = std::time::Instant::now();
    let trials = run_suite(&suite, jobs)?;
    let suite_time = t0.elapsed().as_secs_f64();
    let planners: Vec<String> = PLANNERS.iter().map(|p| (*p).to_owned()).collect();
    let write = |name: &str, text: &str| -> Result<()> {
        std::fs::write(dir.join(name), text).with_context(|| format!("writing {name}"))
    };
    write("trials.csv", &report::to_csv(&trials))?;
    write("trials.json", &serde_json::to_string_pretty(&trials)?)?;
    let (fig3a, fig3b) = figures::fig3(&trials);
    write("fig3a-time.svg", &fig3a)?;
    write("fig3b-cost.svg", &fig3b)?;
    stage(2, "Fig. 4: the anytime run");
    let (fig4, fig4_csv) = fig4_files(args)?;
    write("fig4-anytime.svg", &fig4)?;
    write("fig4-anytime.csv", &fig4_csv)?;
    stage(3, "Fig. 5: the warehouse simulation");
    let nominal = tpp_supervisor::defaults::NOMINAL_ITERATIONS_PER_SECOND;
    let (fig5, fig5_summary) = fig5_file(nominal)?;
    write("fig5-dynamic.svg", &fig5)?;
    let header = format!(
        "Run of `cargo xtask bench{}`: sizes {:?}, kinds {:?}, {} seeds, {} landmarks, task planner {:?}, DA-TPP budget \
         {:.2} nominal s x sqrt(size / 50) ({} iterations per nominal s), {jobs} jobs, suite wall time {:.1} s; git {revision}; host: {}, {} cores, load average {}.\n\n\
         Fig. 5 run (warehouse.toml, seed 1): {fig5_summary}.",
        if args.quick { " --quick" } else { "" },
        sizes,
        args.kinds,
        seeds,
        args.landmarks,
        args.task_planner,
        scale,
        nominal,
        suite_time,
        crate::host::cpu_model(),
        crate::host::cores(),
        crate::host::load_average()
    );
    // Step 5: the views of a run (issue 15), see `views.rs`.
    stage(4, "the views of a run: page, MCAP, first frame");
    let views = views::views_markdown(&views::run_views(args.quick, &dir)?);
    write("views.md", &views)?;
    if with_realtime {
        stage(5, "the real-time section: simulations one at a time");
    }
    let realtime = realtime_section(with_realtime, args.quick, &dir, &revision)?;
    eprintln!("cargo xtask bench: done in {:.0} s", started.elapsed().as_secs_f64());
    let report = report::to_markdown(&trials, &planners, &header);
    write("REPORT.md", &format!("{report}\n{views}\n{realtime}"))?;
    println!("{}", dir.display());
    Ok(())
}
