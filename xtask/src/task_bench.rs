//! `cargo xtask task-bench`: the native task solvers against the real planners, side by side in one run.
//!
//! Problems come from `tpp_task::generate` (landmarks uniform in a 100 m square, asymmetric costs, 10% of
//! moves missing, one task per landmark, round trip), one per size and seed. Small sizes (default 5 to 20 task
//! landmarks) run `Exact`, `Heuristic`, `Auto`, LPG-td `-quality` and ENHSP (default greedy search); large
//! sizes (default 50 and 100) run `Heuristic`, `Auto` and LPG-td `-speed` (and ENHSP). Every plan is checked
//! against the problem and its cost recomputed from the matrix. The reference cost of a problem is the exact
//! optimum where it was computed, else the best cost any solver found. Trials run one after another so the
//! times do not disturb each other. The report (Markdown, on stdout) gives per size and solver the median
//! time, the mean and worst cost ratio to the reference, and failures; `--json FILE` keeps every trial.
//!
//! `--versus-lkh` runs the other table instead: the native planner against LKH-3 through the Python package
//! `elkai` on symmetric, skewed and uniform random problems of 10 to 1,000 task landmarks (see the `lkh`
//! module).

use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::{Duration, Instant};

use anyhow::Context as _;
use clap::Args;
use serde::Serialize;
mod lkh;

use tpp_task::generate::{random_problem, GeneratorConfig};
use tpp_task::heuristic::rng_from_seed;
use tpp_task::{
    Auto, Budget, Enhsp, EnhspConfig, Exact, Heuristic, Lpg, LpgConfig, LpgMode, MetricFf, MetricFfConfig, TaskPlanner,
    TaskProblem,
};

/// Arguments of `cargo xtask task-bench`.
#[derive(Debug, Clone, Args)]
pub struct TaskBenchArgs {
    /// Small sizes (task landmarks), solved exactly and by LPG-td -quality.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "5,6,7,8,9,10,11,12,13,14,15,16,17,18,19,20"
    )]
    pub sizes: Vec<usize>,
    /// Large sizes, against LPG-td -speed.
    #[arg(long, value_delimiter = ',', default_value = "50,100")]
    pub large: Vec<usize>,
    /// Problems per size.
    #[arg(long, default_value_t = 5)]
    pub seeds: u64,
    /// Time limit per external planner run, in seconds.
    #[arg(long, default_value_t = 60.0)]
    pub external_time: f64,
    /// Skip the external planners (native solvers only).
    #[arg(long)]
    pub no_external: bool,
    /// Skip ENHSP on the large sizes.
    #[arg(long)]
    pub no_enhsp_large: bool,
    /// Write every trial as JSON to this file.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Instead: the native planner against LKH-3 (Python package `elkai`; skipped with a message when absent).
    #[arg(long)]
    pub versus_lkh: bool,
    /// Sizes (task landmarks) of `--versus-lkh`.
    #[arg(long, value_delimiter = ',', default_value = "10,15,20,25,50,100,200,1000")]
    pub lkh_sizes: Vec<usize>,
    /// Problems per size and kind of `--versus-lkh`.
    #[arg(long, default_value_t = 3)]
    pub lkh_seeds: u64,
    /// The native planner's deadline in `--versus-lkh`, in seconds.
    #[arg(long, default_value_t = 1.0)]
    pub native_time: f64,
    /// Kinds of problem of `--versus-lkh` (`euclid`, `skewed`, `uniform`).
    #[arg(long, value_delimiter = ',', default_value = "euclid,skewed,uniform")]
    pub lkh_kinds: Vec<String>,
    /// LKH-3 results of `--versus-lkh` kept in this JSON file: read when present (problems found there are not
    /// given to LKH again), written with the new ones, so before/after runs of the native side share one LKH run.
    #[arg(long)]
    pub lkh_cache: Option<PathBuf>,
}

/// One solver on one problem.
#[derive(Debug, Clone, Serialize)]
struct Trial {
    size: usize,
    seed: u64,
    solver: String,
    time_s: f64,
    cost: Option<f64>,
    optimal: bool,
    error: Option<String>,
}

/// Runs the benchmark and prints the report.
pub fn run(args: &TaskBenchArgs) -> anyhow::Result<()> {
    if args.versus_lkh {
        let time = Duration::try_from_secs_f64(args.native_time).context("--native-time must be a positive number")?;
        let rows = lkh::run(
            &args.lkh_sizes,
            args.lkh_seeds,
            time,
            &args.lkh_kinds,
            args.lkh_cache.as_deref(),
        )?;
        if let Some(path) = &args.json {
            std::fs::write(path, serde_json::to_string_pretty(&rows)?)
                .with_context(|| format!("{}", path.display()))?;
        }
        print!("{}", lkh::report(&rows));
        return Ok(());
    }
    let limit = Duration::try_from_secs_f64(args.external_time).context("--external-time must be a positive number")?;
    let mut trials = Vec::new();
    let small: Vec<(usize, bool)> = args.sizes.iter().map(|&s| (s, true)).collect();
    let large: Vec<(usize, bool)> = args.large.iter().map(|&s| (s, false)).collect();
    for (size, is_small) in small.into_iter().chain(large) {
        for seed in 0..args.seeds {
            let problem = random_problem(
                &GeneratorConfig::new(size),
                &mut rng_from_seed(1000 * size as u64 + seed),
            );
            for (name, planner) in planners(is_small, args, limit) {
                let trial = run_trial(&problem, &*planner, &name, size, seed);
                eprintln!(
                    "task-bench: size {size:3} seed {seed} {name:18} {:>10.4} s  {}",
                    trial.time_s,
                    trial
                        .cost
                        .map_or_else(|| trial.error.clone().unwrap_or_default(), |c| format!("{c:.3}"))
                );
                trials.push(trial);
            }
        }
    }
    if let Some(path) = &args.json {
        std::fs::write(path, serde_json::to_string_pretty(&trials)?).with_context(|| format!("{}", path.display()))?;
    }
    print!("{}", report(&trials, args));
    Ok(())
}

fn planners(small: bool, args: &TaskBenchArgs, limit: Duration) -> Vec<(String, Box<dyn TaskPlanner>)> {
    let mut v: Vec<(String, Box<dyn TaskPlanner>)> = Vec::new();
    if small {
        v.push(("exact".into(), Box::new(Exact::default())));
    }
    v.push(("heuristic".into(), Box::new(Heuristic::default())));
    v.push(("auto".into(), Box::new(Auto::default())));
    if args.no_external {
        return v;
    }
    let mode = if small { LpgMode::Quality } else { LpgMode::Speed };
    let lpg_name = if small { "lpg-quality" } else { "lpg-speed" };
    v.push((
        lpg_name.into(),
        Box::new(Lpg::new(LpgConfig {
            mode,
            time_limit: limit,
            ..LpgConfig::default()
        })),
    ));
    if small || !args.no_enhsp_large {
        v.push((
            "enhsp".into(),
            Box::new(Enhsp::new(EnhspConfig {
                time_limit: limit,
                ..EnhspConfig::default()
            })),
        ));
    }
    if std::env::var_os("TPP_METRIC_FF").is_some() {
        let config = MetricFfConfig {
            time_limit: limit,
            ..MetricFfConfig::default()
        };
        v.push(("metric-ff".into(), Box::new(MetricFf::new(config))));
    }
    v
}

fn run_trial(problem: &TaskProblem, planner: &dyn TaskPlanner, name: &str, size: usize, seed: u64) -> Trial {
    let started = Instant::now();
    let result = planner.solve(problem, &Budget::unlimited());
    let time_s = started.elapsed().as_secs_f64();
    let (cost, optimal, error) = match result {
        Ok(plan) => match plan.check(problem) {
            Ok(()) if plan.is_feasible() => (Some(plan.move_cost), plan.optimal, None),
            Ok(()) => (None, false, Some("infeasible".to_string())),
            Err(e) => (None, false, Some(format!("invalid plan: {e}"))),
        },
        Err(e) => (None, false, Some(e.to_string())),
    };
    Trial {
        size,
        seed,
        solver: name.to_string(),
        time_s,
        cost,
        optimal,
        error,
    }
}

fn median(mut v: Vec<f64>) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    Some(if n % 2 == 1 {
        v[n / 2]
    } else {
        (v[n / 2 - 1] + v[n / 2]) / 2.0
    })
}

/// The reference cost of each (size, seed): the proven optimum, else the best cost found.
fn reference(trials: &[Trial], size: usize, seed: u64) -> Option<f64> {
    let same = || trials.iter().filter(move |t| t.size == size && t.seed == seed);
    same()
        .find(|t| t.optimal && t.cost.is_some())
        .and_then(|t| t.cost)
        .or_else(|| same().filter_map(|t| t.cost).min_by(f64::total_cmp))
}

fn report(trials: &[Trial], args: &TaskBenchArgs) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Host: {} cores, {}; git {}.",
        crate::host::cores(),
        crate::host::cpu_model(),
        crate::host::git_revision()
    );
    let _ = writeln!(
        s,
        "Problems: `tpp_task::generate`, {} seeds per size; external limit {} s; times are wall-clock medians of one \
         solve per problem (closure and reduction included; JVM start-up included for ENHSP).\n",
        args.seeds, args.external_time
    );
    let mut solvers: Vec<String> = Vec::new();
    for t in trials {
        if !solvers.contains(&t.solver) {
            solvers.push(t.solver.clone());
        }
    }
    let mut sizes: Vec<usize> = trials.iter().map(|t| t.size).collect();
    sizes.dedup();
    s += "| task landmarks | solver | median time | mean cost / ref | worst cost / ref | failed |\n";
    s += "| ---: | --- | ---: | ---: | ---: | ---: |\n";
    for &size in &sizes {
        for solver in &solvers {
            let rows: Vec<&Trial> = trials
                .iter()
                .filter(|t| t.size == size && &t.solver == solver)
                .collect();
            if rows.is_empty() {
                continue;
            }
            let time = median(rows.iter().map(|t| t.time_s).collect()).unwrap_or(f64::NAN);
            let ratios: Vec<f64> = rows
                .iter()
                .filter_map(|t| Some(t.cost? / reference(trials, t.size, t.seed)?))
                .collect();
            let failed = rows.iter().filter(|t| t.cost.is_none()).count();
            let mean = if ratios.is_empty() {
                f64::NAN
            } else {
                ratios.iter().sum::<f64>() / ratios.len() as f64
            };
            let worst = ratios.iter().copied().fold(f64::NAN, f64::max);
            let ratio = |r: f64| {
                if r.is_finite() {
                    format!("{r:.4}")
                } else {
                    "-".to_string()
                }
            };
            let _ = writeln!(
                s,
                "| {size} | {solver} | {} | {} | {} | {failed} |",
                fmt_time(time),
                ratio(mean),
                ratio(worst)
            );
        }
    }
    s += "\n";
    s += &comparison(trials, &sizes);
    s
}

/// Native against LPG-td on every problem: cost never above, and the speed-up of the median times.
fn comparison(trials: &[Trial], sizes: &[usize]) -> String {
    let mut s = String::from(
        "| task landmarks | LPG-td mode | native solver | native cost <= LPG-td on | LPG-td time / native time |\n",
    );
    s += "| ---: | --- | --- | ---: | ---: |\n";
    for &size in sizes {
        let lpg = trials
            .iter()
            .filter(|t| t.size == size && t.solver.starts_with("lpg"))
            .collect::<Vec<_>>();
        let Some(mode) = lpg.first().map(|t| t.solver.clone()) else {
            continue;
        };
        let native = "auto";
        let mut better = 0;
        let mut total = 0;
        for l in &lpg {
            let n = trials
                .iter()
                .find(|t| t.size == size && t.seed == l.seed && t.solver == native);
            if let (Some(n), Some(lc)) = (n, l.cost) {
                total += 1;
                if n.cost.is_some_and(|nc| nc <= lc + 1e-9 * lc.max(1.0)) {
                    better += 1;
                }
            }
        }
        let lt = median(lpg.iter().map(|t| t.time_s).collect());
        let nt = median(
            trials
                .iter()
                .filter(|t| t.size == size && t.solver == native)
                .map(|t| t.time_s)
                .collect(),
        );
        let speedup = match (lt, nt) {
            (Some(l), Some(n)) if n > 0.0 => format!("{:.0}x", l / n),
            _ => "-".to_string(),
        };
        let _ = writeln!(s, "| {size} | {mode} | {native} | {better}/{total} | {speedup} |");
    }
    s
}

fn fmt_time(t: f64) -> String {
    if !t.is_finite() {
        "-".into()
    } else if t < 1e-3 {
        format!("{:.1} us", t * 1e6)
    } else if t < 1.0 {
        format!("{:.2} ms", t * 1e3)
    } else {
        format!("{t:.2} s")
    }
}
