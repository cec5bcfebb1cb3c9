//! `cargo xtask task-bench --versus-lkh`: the native `Auto` planner against LKH-3 (through the Python package
//! `elkai`) at 10 to 1,000 task landmarks, one run at a time.
//!
//! Three kinds of problem, all complete (no missing moves), round trips from `base` with one task per landmark:
//! `euclid` (symmetric: Euclidean distances in a 100 m square, the kind `plan` makes), `skewed` (each
//! direction the distance times `1 + u`, `u` uniform in [0, 0.3)) and `uniform` (every entry uniform in
//! [1, 1000), a classic random asymmetric class). Both solvers get the same reduced instance (the shortest-path
//! closure over the task landmarks); LKH-3 sees it as a cycle problem: symmetric instances add `M` to every
//! edge at the start or the end except the edge between them, asymmetric ones allow only `end -> start` out of
//! the end and into the start, so its optimal tour is the optimal route. Costs go to LKH scaled by 100 and
//! rounded; its tour is then priced with the exact costs. LKH-3 gets 10 runs below 200 landmarks and 1 from
//! 200 on. The native time includes the closure; LKH's is the Python call alone. The gap is `native / lkh - 1`.

use std::fmt::Write as _;
use std::process::Command;
use std::time::{Duration, Instant};

use rand::Rng;
use tpp_task::bnb::is_symmetric;
use tpp_task::generate::{random_problem, GeneratorConfig};
use tpp_task::heuristic::rng_from_seed;
use tpp_task::{Auto, Budget, CostMatrix, PathInstance, PreparedProblem, TaskPlanner, TaskProblem};

/// The Python side: read the matrix, solve, print the tour and the time.
const SCRIPT: &str = r#"
import json, sys, time
import elkai
m = json.load(open(sys.argv[1]))
t = time.perf_counter()
tour = elkai.DistanceMatrix(m).solve_tsp(runs=int(sys.argv[2]))
print(json.dumps({"tour": tour, "time_s": time.perf_counter() - t}))
"#;

/// One problem, both solvers.
#[derive(Debug, Clone, serde::Serialize)]
pub(super) struct Row {
    kind: &'static str,
    size: usize,
    seed: u64,
    native_s: f64,
    native_cost: f64,
    optimal: bool,
    lkh_s: Option<f64>,
    lkh_cost: Option<f64>,
}

/// LKH-3 results by `kind/size/seed`: (seconds, exact cost).
type Cache = std::collections::BTreeMap<String, (f64, f64)>;

/// Runs the comparison; `None` for LKH's columns when `elkai` cannot be imported (with a message). `kinds`
/// picks the kinds of problem; `cache` is a JSON file of LKH results reused and extended (see `--lkh-cache`).
pub(super) fn run(
    sizes: &[usize],
    seeds: u64,
    time: Duration,
    kinds: &[String],
    cache: Option<&std::path::Path>,
) -> anyhow::Result<Vec<Row>> {
    let mut known: Cache = match cache {
        Some(path) if path.exists() => serde_json::from_str(&std::fs::read_to_string(path)?)?,
        _ => Cache::new(),
    };
    let python = std::env::var("TPP_PYTHON").unwrap_or_else(|_| "python3".into());
    let have_elkai = Command::new(&python)
        .args(["-c", "import elkai"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !have_elkai {
        eprintln!("task-bench: the Python package elkai is not installed for {python}; LKH-3 comparison skipped (pip install elkai)");
    }
    let dir = std::env::temp_dir().join(format!("tpp-task-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir)?;
    let mut rows = Vec::new();
    for kind in ["euclid", "skewed", "uniform"]
        .into_iter()
        .filter(|k| kinds.iter().any(|x| x == k))
    {
        for &size in sizes {
            for seed in 0..seeds {
                let problem = make(kind, size, seed);
                let prepared = PreparedProblem::new(&problem);
                let inst = prepared.instance();
                let started = Instant::now();
                let budget = Budget::with_time_limit(time);
                let plan = Auto::default().solve(&problem, &budget)?;
                let native_s = started.elapsed().as_secs_f64();
                let key = format!("{kind}/{size}/{seed}");
                let lkh = match known.get(&key) {
                    Some(&hit) => Some(hit),
                    None if have_elkai => {
                        let fresh = lkh(&python, &inst, &dir, size)?;
                        known.insert(key, fresh);
                        if let Some(path) = cache {
                            std::fs::write(path, serde_json::to_string_pretty(&known)?)?;
                        }
                        Some(fresh)
                    }
                    None => None,
                };
                let row = Row {
                    kind,
                    size,
                    seed,
                    native_s,
                    native_cost: plan.move_cost,
                    optimal: plan.optimal,
                    lkh_s: lkh.map(|l| l.0),
                    lkh_cost: lkh.map(|l| l.1),
                };
                eprintln!("task-bench lkh: {kind:7} {size:5} seed {seed}: {row:?}");
                rows.push(row);
            }
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    Ok(rows)
}

fn make(kind: &str, size: usize, seed: u64) -> TaskProblem {
    let mut rng = rng_from_seed(77 + 1000 * size as u64 + seed);
    let mut config = GeneratorConfig::new(size);
    config.missing = 0.0;
    match kind {
        "euclid" => config.asymmetry = 0.0,
        "skewed" => config.asymmetry = 0.3,
        _ => {
            let n = size + 1;
            let costs: Vec<f64> = (0..n * n).map(|_| rng.random_range(1.0..1000.0f64).floor()).collect();
            let matrix = CostMatrix::from_fn(n, |i, j| if i == j { 0.0 } else { costs[i * n + j] }).expect("costs");
            let mut names = vec!["base".to_string()];
            names.extend((1..n).map(|i| format!("t{i}")));
            let mut p = TaskProblem::new(names, matrix, "base").expect("problem");
            p.set_goal(Some("base")).expect("goal");
            for i in 1..n {
                p.add_task(&format!("t{i}"), "visit", 0.0).expect("task");
            }
            return p;
        }
    }
    random_problem(&config, &mut rng)
}

/// LKH-3's route of `inst`: (seconds, exact cost).
fn lkh(python: &str, inst: &PathInstance, dir: &std::path::Path, size: usize) -> anyhow::Result<(f64, f64)> {
    let n = inst.len();
    let end = n - 1;
    let symmetric = is_symmetric(inst);
    // LKH multiplies explicit weights by its PRECISION (100) and keeps them in 32-bit integers.
    let scaled = |i: usize, j: usize| (inst.cost(i, j) * 100.0).round() as i64;
    let finite_max = (0..n)
        .flat_map(|i| (0..n).map(move |j| (i, j)))
        .map(|(i, j)| scaled(i, j))
        .max()
        .unwrap_or(0);
    let big = (finite_max + 1) * (n as i64 / 2 + 1);
    let w = |i: usize, j: usize| -> i64 {
        if i == j {
            return 0;
        }
        if symmetric {
            let (a, b) = (i.min(j), i.max(j));
            if a == 0 && b == end {
                0
            } else if a == 0 || b == end {
                scaled(a, b) + big
            } else {
                scaled(a, b)
            }
        } else if i == end {
            if j == 0 {
                0
            } else {
                big
            }
        } else if j == 0 {
            big
        } else {
            scaled(i, j)
        }
    };
    let matrix: Vec<Vec<i64>> = (0..n).map(|i| (0..n).map(|j| w(i, j)).collect()).collect();
    let file = dir.join("matrix.json");
    std::fs::write(&file, serde_json::to_string(&matrix)?)?;
    let runs = if size >= 200 { "1" } else { "10" };
    let out = Command::new(python)
        .args(["-c", SCRIPT])
        .arg(&file)
        .arg(runs)
        .output()?;
    anyhow::ensure!(
        out.status.success(),
        "elkai failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout)?;
    let mut tour: Vec<usize> = v["tour"]
        .as_array()
        .map(|a| a.iter().filter_map(|x| x.as_u64()).map(|x| x as usize).collect())
        .unwrap_or_default();
    tour.pop(); // the closing repeat of the first city
    let at = tour.iter().position(|&x| x == 0).unwrap_or(0);
    tour.rotate_left(at);
    if tour.get(1) == Some(&end) {
        tour[1..].reverse();
    }
    let route: Vec<u32> = tour.iter().map(|&x| x as u32).collect();
    anyhow::ensure!(
        route.last() == Some(&(end as u32)),
        "LKH's tour does not close with end -> start"
    );
    Ok((v["time_s"].as_f64().unwrap_or(f64::NAN), inst.route_cost(&route)))
}

/// The Markdown table: per kind and size, median times, mean and worst gap, proven-optimal count.
pub(super) fn report(rows: &[Row]) -> String {
    let mut out = String::from(
        "\n## Native `Auto` against LKH-3 (elkai)\n\n| kind | landmarks | runs | native median s | LKH median s | \
         mean gap | worst gap | proven optimal |\n| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n",
    );
    let mut keys: Vec<(&str, usize)> = rows.iter().map(|r| (r.kind, r.size)).collect();
    keys.dedup();
    for (kind, size) in keys {
        let group: Vec<&Row> = rows.iter().filter(|r| r.kind == kind && r.size == size).collect();
        let median = |mut v: Vec<f64>| -> String {
            if v.is_empty() {
                return "-".into();
            }
            v.sort_by(f64::total_cmp);
            format!("{:.3}", v[v.len() / 2])
        };
        let gaps: Vec<f64> = group
            .iter()
            .filter_map(|r| r.lkh_cost.map(|l| r.native_cost / l - 1.0))
            .collect();
        let (mean, worst) = if gaps.is_empty() {
            ("-".to_string(), "-".to_string())
        } else {
            let mean = gaps.iter().sum::<f64>() / gaps.len() as f64;
            let worst = gaps.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            (format!("{:+.3}%", 100.0 * mean), format!("{:+.3}%", 100.0 * worst))
        };
        let _ = writeln!(
            out,
            "| {kind} | {size} | {} | {} | {} | {mean} | {worst} | {} |",
            group.len(),
            median(group.iter().map(|r| r.native_s).collect()),
            median(group.iter().filter_map(|r| r.lkh_s).collect()),
            group.iter().filter(|r| r.optimal).count()
        );
    }
    out
}
