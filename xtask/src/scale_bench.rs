//! `cargo xtask scale`: do deadlines hold as worlds and landmark counts grow (issue #13)?
//!
//! Runs the release `da-tpp` binary (`--bin`, default `target/release/da-tpp`; build it first), one process
//! at a time (no parallel trials while wall time is measured), on worlds it generates itself
//! (`da-tpp generate KIND --size S --landmarks N --seed K`):
//!
//! - `plan --time T` on 300 m worlds of both kinds with 10 ... 160 landmarks and on 100 m worlds: wall time
//!   of the process, whether it met the contract's bound `T * 1.1 + 0.2` s, exit code, total cost;
//! - at `--ratio-landmarks` (100) landmarks, the cost of `--time T` against `--time 10 T` (target <= 1.03);
//! - `paths --time T --json` on 100 m worlds: `time_to_connected_s` (target <= 0.1 s) and
//!   `time_to_all_pairs_s`;
//! - `plan --time T` on `fixtures/walled-in-*.toml`: the wall time to the exit-3 answer (target <= 0.2 s).
//!
//! Writes `target/bench/scale.md`, `target/bench/scale.json` and the plots `scale-time.svg` (wall time against
//! landmark count on 300 m worlds, median over seeds with min-max whiskers, one bar per kind) and
//! `scale-cost.svg` (total cost, the same way).

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use anyhow::{bail, Context};
use clap::Args;
use serde::Serialize;

/// Arguments of `cargo xtask scale`.
#[derive(Debug, Args)]
pub struct ScaleArgs {
    /// The da-tpp binary (a release build).
    #[arg(long, default_value = "target/release/da-tpp")]
    pub bin: PathBuf,
    /// The deadline of every timed run, seconds.
    #[arg(long, default_value_t = 2.0)]
    pub time: f64,
    /// Landmark counts on 300 m worlds.
    #[arg(long, value_delimiter = ',', default_value = "10,20,40,80,160")]
    pub landmarks: Vec<usize>,
    /// Seeds per world.
    #[arg(long, default_value_t = 2)]
    pub seeds: u64,
    /// Landmark count of the cost-ratio row (0: skip it).
    #[arg(long, default_value_t = 100)]
    pub ratio_landmarks: usize,
}

/// One timed `plan` run.
#[derive(Debug, Serialize)]
struct PlanRow {
    kind: String,
    size: u32,
    landmarks: usize,
    seed: u64,
    time_s: f64,
    wall_s: f64,
    deadline_met: bool,
    exit: i32,
    total_cost: Option<f64>,
    unconnected: usize,
}

/// One `paths` run.
#[derive(Debug, Serialize)]
struct PathsRow {
    kind: String,
    seed: u64,
    wall_s: f64,
    time_to_connected_s: Option<f64>,
    time_to_all_pairs_s: Option<f64>,
}

/// One walled-in fixture.
#[derive(Debug, Serialize)]
struct SealRow {
    fixture: String,
    wall_s: f64,
    exit: i32,
    unreachable: Vec<String>,
}

/// The whole report.
#[derive(Debug, Serialize)]
struct Report {
    time_s: f64,
    plans: Vec<PlanRow>,
    cost_ratio: Vec<(String, u64, f64)>,
    paths: Vec<PathsRow>,
    seals: Vec<SealRow>,
}

fn world_file(bin: &Path, dir: &Path, kind: &str, size: u32, n: usize, seed: u64) -> anyhow::Result<PathBuf> {
    let file = dir.join(format!("{kind}-{size}-{n}-{seed}.toml"));
    let args = [
        "generate".to_string(),
        kind.to_string(),
        "--size".into(),
        size.to_string(),
        "--landmarks".into(),
        n.to_string(),
        "--seed".into(),
        seed.to_string(),
    ];
    let out = Command::new(bin)
        .args(&args)
        .output()
        .context("running da-tpp generate")?;
    if !out.status.success() {
        bail!("da-tpp {}: {}", args.join(" "), String::from_utf8_lossy(&out.stderr));
    }
    std::fs::write(&file, &out.stdout)?;
    Ok(file)
}

/// Runs `da-tpp ARGS`, returning (wall seconds, exit code, stdout JSON if any).
fn timed(bin: &Path, args: &[&str]) -> anyhow::Result<(f64, i32, Option<serde_json::Value>)> {
    let started = Instant::now();
    let out = Command::new(bin).args(args).output().context("running da-tpp")?;
    let wall = started.elapsed().as_secs_f64();
    Ok((
        wall,
        out.status.code().unwrap_or(-1),
        serde_json::from_slice(&out.stdout).ok(),
    ))
}

fn plan_row(bin: &Path, file: &Path, t: f64, key: (&str, u32, usize, u64)) -> anyhow::Result<PlanRow> {
    let ts = t.to_string();
    let (wall, exit, json) = timed(bin, &["plan", file.to_str().unwrap_or(""), "--time", &ts, "--json"])?;
    let json = json.unwrap_or_default();
    Ok(PlanRow {
        kind: key.0.to_string(),
        size: key.1,
        landmarks: key.2,
        seed: key.3,
        time_s: t,
        wall_s: wall,
        deadline_met: wall <= t * 1.1 + 0.2,
        exit,
        total_cost: json["total_cost"].as_f64(),
        unconnected: json["unconnected"].as_array().map_or(0, Vec::len),
    })
}

/// Runs `cargo xtask scale`.
pub fn run(args: &ScaleArgs) -> anyhow::Result<()> {
    let dir = PathBuf::from("target/bench/scale-worlds");
    std::fs::create_dir_all(&dir)?;
    let bin = args.bin.as_path();
    let mut report = Report {
        time_s: args.time,
        plans: Vec::new(),
        cost_ratio: Vec::new(),
        paths: Vec::new(),
        seals: Vec::new(),
    };
    for kind in ["cluttered", "structured"] {
        for seed in 1..=args.seeds {
            let mut sizes: Vec<(u32, usize)> = args.landmarks.iter().map(|&n| (300, n)).collect();
            sizes.push((100, 10));
            for (size, n) in sizes {
                let file = world_file(bin, &dir, kind, size, n, seed)?;
                let row = plan_row(bin, &file, args.time, (kind, size, n, seed))?;
                eprintln!("{row:?}");
                report.plans.push(row);
            }
            let file = world_file(bin, &dir, kind, 100, 10, seed)?;
            let ts = args.time.to_string();
            let (wall, _, json) = timed(bin, &["paths", file.to_str().unwrap_or(""), "--time", &ts, "--json"])?;
            let json = json.unwrap_or_default();
            report.paths.push(PathsRow {
                kind: kind.to_string(),
                seed,
                wall_s: wall,
                time_to_connected_s: json["time_to_connected_s"].as_f64(),
                time_to_all_pairs_s: json["time_to_all_pairs_s"].as_f64(),
            });
            if args.ratio_landmarks > 0 {
                let n = args.ratio_landmarks;
                let file = world_file(bin, &dir, kind, 300, n, seed)?;
                let short = plan_row(bin, &file, args.time, (kind, 300, n, seed))?;
                let long = plan_row(bin, &file, 10.0 * args.time, (kind, 300, n, seed))?;
                if let (Some(a), Some(b)) = (short.total_cost, long.total_cost) {
                    report.cost_ratio.push((kind.to_string(), seed, a / b));
                }
            }
        }
    }
    seal_rows(bin, args.time, &mut report)?;
    write_report(&report)
}

fn seal_rows(bin: &Path, t: f64, report: &mut Report) -> anyhow::Result<()> {
    let mut files: Vec<PathBuf> = std::fs::read_dir("fixtures")?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_name()
                .is_some_and(|n| n.to_string_lossy().starts_with("walled-in-"))
        })
        .collect();
    files.sort();
    for file in files {
        let ts = t.to_string();
        let (wall, exit, json) = timed(bin, &["plan", file.to_str().unwrap_or(""), "--time", &ts, "--json"])?;
        let json = json.unwrap_or_default();
        report.seals.push(SealRow {
            fixture: file.display().to_string(),
            wall_s: wall,
            exit,
            unreachable: json["unreachable"]
                .as_array()
                .map(|a| a.iter().filter_map(|v| v.as_str().map(str::to_string)).collect())
                .unwrap_or_default(),
        });
    }
    Ok(())
}

fn write_report(report: &Report) -> anyhow::Result<()> {
    use std::fmt::Write as _;
    let mut md = format!("# Scaling: `plan --time {}` (one run at a time)\n\n", report.time_s);
    md.push_str("| kind | size | landmarks | seed | wall s | deadline met | exit | cost | unconnected |\n");
    md.push_str("| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
    for r in &report.plans {
        let cost = r.total_cost.map_or("-".to_string(), |c| format!("{c:.1}"));
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {:.3} | {} | {} | {cost} | {} |",
            r.kind, r.size, r.landmarks, r.seed, r.wall_s, r.deadline_met, r.exit, r.unconnected
        );
    }
    let met = report.plans.iter().filter(|r| r.deadline_met).count();
    let _ = writeln!(md, "\nDeadline met in {met} of {} runs.\n", report.plans.len());
    md.push_str("| kind | seed | cost(--time T) / cost(--time 10T) |\n| --- | --- | --- |\n");
    for (kind, seed, ratio) in &report.cost_ratio {
        let _ = writeln!(md, "| {kind} | {seed} | {ratio:.4} |");
    }
    md.push_str("\n| kind (100 m) | seed | wall s | time_to_connected_s | time_to_all_pairs_s |\n| --- | --- | --- | --- | --- |\n");
    for r in &report.paths {
        let f = |v: Option<f64>| v.map_or("null".to_string(), |x| format!("{x:.3}"));
        let _ = writeln!(
            md,
            "| {} | {} | {:.3} | {} | {} |",
            r.kind,
            r.seed,
            r.wall_s,
            f(r.time_to_connected_s),
            f(r.time_to_all_pairs_s)
        );
    }
    md.push_str("\n| walled-in fixture | wall s | exit | unreachable |\n| --- | --- | --- | --- |\n");
    for r in &report.seals {
        let _ = writeln!(
            md,
            "| {} | {:.3} | {} | {} |",
            r.fixture,
            r.wall_s,
            r.exit,
            r.unreachable.join(", ")
        );
    }
    std::fs::create_dir_all("target/bench")?;
    let (time_svg, cost_svg) = plots(report);
    std::fs::write("target/bench/scale-time.svg", time_svg)?;
    std::fs::write("target/bench/scale-cost.svg", cost_svg)?;
    std::fs::write("target/bench/scale.md", &md)?;
    std::fs::write("target/bench/scale.json", serde_json::to_string_pretty(report)?)?;
    print!("{md}");
    Ok(())
}

/// Median, min and max of `values` (`None` when empty).
fn spread(mut values: Vec<f64>) -> crate::bench::plots::Bar {
    values.sort_by(f64::total_cmp);
    let (first, last) = (*values.first()?, *values.last()?);
    let n = values.len();
    let median = if n % 2 == 1 {
        values[n / 2]
    } else {
        0.5 * (values[n / 2 - 1] + values[n / 2])
    };
    Some((median, first, last))
}

/// The wall-time and cost plots of the 300 m rows against landmark count.
fn plots(report: &Report) -> (String, String) {
    let mut counts: Vec<usize> = report
        .plans
        .iter()
        .filter(|r| r.size == 300)
        .map(|r| r.landmarks)
        .collect();
    counts.sort_unstable();
    counts.dedup();
    let groups: Vec<String> = counts.iter().map(|n| format!("{n} landmarks")).collect();
    let series = |value: fn(&PlanRow) -> Option<f64>| -> Vec<(String, Vec<crate::bench::plots::Bar>)> {
        ["cluttered", "structured"]
            .iter()
            .map(|&kind| {
                let bars = counts
                    .iter()
                    .map(|&n| {
                        let rows = report
                            .plans
                            .iter()
                            .filter(|r| r.size == 300 && r.kind == kind && r.landmarks == n);
                        spread(rows.filter_map(value).collect())
                    })
                    .collect();
                (kind.to_string(), bars)
            })
            .collect()
    };
    let title = format!("plan --time {} on 300 m worlds: wall time", report.time_s);
    let time = crate::bench::plots::grouped_bars(&title, "wall time, s", &groups, &series(|r| Some(r.wall_s)), false);
    let title = format!("plan --time {} on 300 m worlds: total cost", report.time_s);
    let cost = crate::bench::plots::grouped_bars(&title, "total plan cost", &groups, &series(|r| r.total_cost), false);
    (time, cost)
}
