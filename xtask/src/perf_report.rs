//! `cargo xtask report`: the generated tables of `docs/PERFORMANCE.md`, remade from the bench outputs under
//! `target/bench/` (nothing is run).
//!
//! It reads the newest `cargo xtask bench` folder (`run-*` with `trials.json` and `REPORT.md`), and writes one
//! table per area, each row the measure, the target, the figure, the commit and the machine's load (both
//! from the run's `REPORT.md` header), between the markers [`BEGIN`] and [`END`] of the document; the rest of
//! the document (figures measured by hand, each with its command) is left as it is.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use clap::Args;

use crate::bench::report::{median_iqr, Trial};

/// The line that opens the generated part of the document.
pub const BEGIN: &str = "<!-- cargo xtask report: generated from here -->";
/// The line that closes it.
pub const END: &str = "<!-- cargo xtask report: generated up to here -->";

/// Arguments of `cargo xtask report`.
#[derive(Debug, Args)]
pub struct ReportArgs {
    /// The folder the benches write to.
    #[arg(long, default_value = "target/bench")]
    pub bench: PathBuf,
    /// The document whose generated part is rewritten.
    #[arg(long, default_value = "docs/PERFORMANCE.md")]
    pub doc: PathBuf,
}

/// The newest folder under `bench` that a `cargo xtask bench` run finished (`REPORT.md` and `trials.json`).
fn newest_run(bench: &Path) -> Result<PathBuf> {
    let entries = std::fs::read_dir(bench).with_context(|| format!("reading {}", bench.display()))?;
    let mut runs: Vec<(std::time::SystemTime, PathBuf)> = entries
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.file_name().is_some_and(|n| n.to_string_lossy().starts_with("run-")))
        .filter(|p| p.join("REPORT.md").is_file() && p.join("trials.json").is_file())
        .filter_map(|p| Some((p.join("REPORT.md").metadata().ok()?.modified().ok()?, p)))
        .collect();
    runs.sort();
    match runs.pop() {
        Some((_, p)) => Ok(p),
        None => bail!(
            "no finished `cargo xtask bench` run under {}; run it first",
            bench.display()
        ),
    }
}

/// The text after `key` in `header` up to the next `;`, `,` or `.` followed by a space (or the end).
fn field<'a>(header: &'a str, key: &str) -> &'a str {
    let Some(at) = header.find(key) else { return "unknown" };
    let rest = &header[at + key.len()..];
    let end = [";", ", ", ". "]
        .iter()
        .filter_map(|s| rest.find(s))
        .min()
        .unwrap_or(rest.len());
    rest[..end].trim_end_matches('.').trim()
}

/// The median over worlds of `a`'s cost over `b`'s, on the worlds where both plans are valid.
fn cost_ratio(trials: &[Trial], size: u32, a: &str, b: &str) -> Option<(f64, usize)> {
    let cost = |planner: &str, t: &Trial| {
        trials
            .iter()
            .find(|u| u.planner == planner && u.size == t.size && u.kind == t.kind && u.seed == t.seed)
            .and_then(|u| u.cost.filter(|_| u.valid))
    };
    let ratios: Vec<f64> = trials
        .iter()
        .filter(|t| t.size == size && t.planner == a)
        .filter_map(|t| Some(cost(a, t)? / cost(b, t)?))
        .collect();
    median_iqr(&ratios).map(|(m, _, _)| (m, ratios.len()))
}

/// The suite's table: one row per size and measure.
fn suite_table(trials: &[Trial], commit: &str, load: &str) -> String {
    let mut sizes: Vec<u32> = trials.iter().map(|t| t.size).collect();
    sizes.sort_unstable();
    sizes.dedup();
    let mut out = String::from(
        "### The paper's suite (`cargo xtask bench`)\n\n| measure | target | figure | commit | load |\n| --- | --- | --- | --- | --- |\n",
    );
    for size in sizes {
        let da: Vec<&Trial> = trials
            .iter()
            .filter(|t| t.size == size && t.planner == "da-tpp")
            .collect();
        let valid = da.iter().filter(|t| t.valid).count();
        out += &format!(
            "| {size} m: DA-TPP valid plans | all | {valid}/{} | {commit} | {load} |\n",
            da.len()
        );
        for (other, name) in [("isolated-tp", "isolated TP (equal total work)"), ("up2ta", "UP2TA")] {
            if let Some((ratio, n)) = cost_ratio(trials, size, "da-tpp", other) {
                out += &format!(
                    "| {size} m: DA-TPP cost / {name}, median over {n} worlds | < 1 (the paper) | {ratio:.3} | {commit} | {load} |\n"
                );
            }
        }
        let times: Vec<f64> = da.iter().map(|t| t.planning_time_s).collect();
        if let Some((m, q1, q3)) = median_iqr(&times) {
            out += &format!(
                "| {size} m: DA-TPP planning time, median [IQR] | none (a work budget) | {m:.3} s [{q1:.3}, {q3:.3}] | {commit} | {load} |\n"
            );
        }
    }
    out
}

/// The generated part of the document from the run in `dir`.
pub fn generated(dir: &Path) -> Result<String> {
    let report = std::fs::read_to_string(dir.join("REPORT.md")).context("reading REPORT.md")?;
    let header = report.lines().find(|l| l.starts_with("Run of")).unwrap_or_default();
    let (commit, load) = (field(header, "git "), field(header, "load average "));
    let trials: Vec<Trial> =
        serde_json::from_str(&std::fs::read_to_string(dir.join("trials.json")).context("reading trials.json")?)
            .context("parsing trials.json")?;
    let run = dir
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    Ok(format!(
        "{BEGIN}\n\nMade by `cargo xtask report` from `target/bench/{run}` (do not edit by hand; re-run the bench and \
         the report instead). Load is the machine's load average over 1, 5 and 15 minutes once the suite and its figures were done.\n\n{}\n{END}",
        suite_table(&trials, commit, load)
    ))
}

/// `doc` with its generated part replaced by `part` (inserted after the first heading when absent).
pub fn splice(doc: &str, part: &str) -> String {
    match (doc.find(BEGIN), doc.find(END)) {
        (Some(b), Some(e)) if b < e => format!("{}{part}{}", &doc[..b], &doc[e + END.len()..]),
        _ => {
            let at = doc.find('\n').map_or(doc.len(), |i| i + 1);
            format!("{}\n{part}\n{}", &doc[..at], &doc[at..])
        }
    }
}

/// Runs `cargo xtask report`.
pub fn run(args: &ReportArgs) -> Result<()> {
    let dir = newest_run(&args.bench)?;
    let part = generated(&dir)?;
    let doc = std::fs::read_to_string(&args.doc).with_context(|| format!("reading {}", args.doc.display()))?;
    std::fs::write(&args.doc, splice(&doc, &part)).with_context(|| format!("writing {}", args.doc.display()))?;
    println!("{} from {}", args.doc.display(), dir.display());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn trial(size: u32, seed: u64, planner: &str, cost: f64) -> Trial {
        Trial {
            size,
            kind: "cluttered".into(),
            seed,
            planner: planner.into(),
            planning_time_s: 1.0,
            preprocessing_s: None,
            cost: Some(cost),
            length: Some(cost),
            valid: true,
            failure: None,
        }
    }

    #[test]
    fn the_table_and_the_splice() {
        let trials = [
            trial(50, 1, "da-tpp", 90.0),
            trial(50, 1, "isolated-tp", 100.0),
            trial(50, 2, "da-tpp", 80.0),
            trial(50, 2, "isolated-tp", 100.0),
        ];
        let table = suite_table(&trials, "abc1234", "1.0 0.5 0.2");
        assert!(
            table.contains("| 50 m: DA-TPP valid plans | all | 2/2 | abc1234 | 1.0 0.5 0.2 |"),
            "{table}"
        );
        assert!(
            table.contains("median over 2 worlds | < 1 (the paper) | 0.850 |"),
            "{table}"
        );
        assert!(!table.contains("UP2TA"), "no UP2TA trials, no row");
        let header = "Run of `cargo xtask bench`: 2 jobs; git 57da4fb; host: AMD, 2 cores, load average 1.5 2.0 2.5.";
        assert_eq!(field(header, "git "), "57da4fb");
        assert_eq!(field(header, "load average "), "1.5 2.0 2.5");
        let doc = "# Performance\n\nhand text\n";
        let once = splice(doc, &format!("{BEGIN}\nA\n{END}"));
        assert!(
            once.starts_with("# Performance\n\n<!--") && once.ends_with("hand text\n"),
            "{once}"
        );
        let twice = splice(&once, &format!("{BEGIN}\nB\n{END}"));
        assert!(
            twice.contains("\nB\n") && !twice.contains("\nA\n") && twice.ends_with("hand text\n"),
            "{twice}"
        );
    }
}
