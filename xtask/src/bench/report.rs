//! Trial records and the report: CSV and JSON of every trial, and `REPORT.md` with medians and IQRs per size,
//! kind and planner, how often each planner had the lowest cost, and DA-TPP's cost ratio to each baseline.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use serde::{Deserialize, Serialize};

/// One planner's run on one world.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Trial {
    /// World size in metres (S x S).
    pub size: u32,
    /// `cluttered` or `structured`.
    pub kind: String,
    /// World seed.
    pub seed: u64,
    /// Planner name (`da-tpp`, `isolated-tp` (equal total work), `isolated-tp-pair` (equal work per pair),
    /// `up2ta`).
    pub planner: String,
    /// Wall-clock planning time in seconds, preprocessing excluded.
    pub planning_time_s: f64,
    /// Wall-clock preprocessing time in seconds (UP2TA's grid build), for planners that have one.
    #[serde(default)]
    pub preprocessing_s: Option<f64>,
    /// Exact eq. (1) plan cost; `None` when the plan failed.
    pub cost: Option<f64>,
    /// Plan length in metres; `None` when the plan failed.
    pub length: Option<f64>,
    /// True when the plan obeyed every rule.
    pub valid: bool,
    /// Why the plan failed, when it did.
    pub failure: Option<String>,
}

/// The median and the interquartile range of a sample (linear interpolation between order statistics).
pub fn median_iqr(values: &[f64]) -> Option<(f64, f64, f64)> {
    if values.is_empty() {
        return None;
    }
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let q = |p: f64| {
        let x = p * (v.len() - 1) as f64;
        let (lo, hi) = (x.floor() as usize, x.ceil() as usize);
        v[lo] + (v[hi] - v[lo]) * (x - lo as f64)
    };
    Some((q(0.5), q(0.25), q(0.75)))
}

/// The trials as CSV with a header row.
pub fn to_csv(trials: &[Trial]) -> String {
    let mut out = String::from("size,kind,seed,planner,planning_time_s,cost,length,valid,failure,preprocessing_s\n");
    let opt = |x: Option<f64>| x.map_or(String::new(), |v| format!("{v}"));
    for t in trials {
        let failure = t.failure.as_deref().unwrap_or("").replace('"', "'");
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{},\"{}\",{}",
            t.size,
            t.kind,
            t.seed,
            t.planner,
            t.planning_time_s,
            opt(t.cost),
            opt(t.length),
            t.valid,
            failure,
            opt(t.preprocessing_s)
        );
    }
    out
}

type Group = (u32, String);

fn groups(trials: &[Trial]) -> BTreeMap<Group, Vec<&Trial>> {
    let mut map: BTreeMap<Group, Vec<&Trial>> = BTreeMap::new();
    for t in trials {
        map.entry((t.size, t.kind.clone())).or_default().push(t);
    }
    map
}

/// Per world (size, kind, seed): the planner with the lowest valid cost (ties to the first in `planners`).
fn winners<'a>(trials: &'a [Trial], planners: &[String]) -> BTreeMap<(u32, String, u64), &'a str> {
    let mut best: BTreeMap<(u32, String, u64), (f64, usize, &str)> = BTreeMap::new();
    for t in trials {
        let (Some(cost), true) = (t.cost, t.valid) else {
            continue;
        };
        let rank = planners.iter().position(|p| *p == t.planner).unwrap_or(usize::MAX);
        let key = (t.size, t.kind.clone(), t.seed);
        let entry = best.entry(key).or_insert((cost, rank, t.planner.as_str()));
        if cost < entry.0 || (cost == entry.0 && rank < entry.1) {
            *entry = (cost, rank, t.planner.as_str());
        }
    }
    best.into_iter().map(|(k, (_, _, p))| (k, p)).collect()
}

/// Summary figures the report states and the claims section checks.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Summary {
    /// Fraction of worlds where DA-TPP had the lowest cost among valid plans (DA-TPP failing counts as not lowest).
    pub da_tpp_lowest: f64,
    /// Fraction of 300 m worlds where DA-TPP planned faster than UP2TA.
    pub da_tpp_faster_than_up2ta_300: Option<f64>,
    /// Median over worlds of cost(DA-TPP) / cost(baseline), per baseline.
    pub cost_ratio: BTreeMap<String, f64>,
    /// Median planning time per planner over all trials.
    pub median_time: BTreeMap<String, f64>,
    /// Worlds in the suite.
    pub worlds: usize,
}

/// Computes the [`Summary`] of a set of trials.
pub fn summarise(trials: &[Trial], planners: &[String]) -> Summary {
    let win = winners(trials, planners);
    let mut worlds: Vec<(u32, String, u64)> = trials.iter().map(|t| (t.size, t.kind.clone(), t.seed)).collect();
    worlds.sort();
    worlds.dedup();
    let lowest = worlds.iter().filter(|w| win.get(*w).copied() == Some("da-tpp")).count();
    let find = |w: &(u32, String, u64), p: &str| {
        trials
            .iter()
            .find(|t| t.size == w.0 && t.kind == w.1 && t.seed == w.2 && t.planner == p)
    };
    let mut cost_ratio = BTreeMap::new();
    for p in planners.iter().filter(|p| p.as_str() != "da-tpp") {
        let ratios: Vec<f64> = worlds
            .iter()
            .filter_map(|w| Some(find(w, "da-tpp")?.cost? / find(w, p)?.cost?))
            .collect();
        if let Some((m, _, _)) = median_iqr(&ratios) {
            cost_ratio.insert(p.clone(), m);
        }
    }
    let big: Vec<&(u32, String, u64)> = worlds.iter().filter(|w| w.0 == 300).collect();
    let faster = big
        .iter()
        .filter_map(|w| Some(find(w, "da-tpp")?.planning_time_s < find(w, "up2ta")?.planning_time_s))
        .collect::<Vec<bool>>();
    let median_time = planners
        .iter()
        .filter_map(|p| {
            let times: Vec<f64> = trials
                .iter()
                .filter(|t| &t.planner == p)
                .map(|t| t.planning_time_s)
                .collect();
            Some((p.clone(), median_iqr(&times)?.0))
        })
        .collect();
    Summary {
        da_tpp_lowest: if worlds.is_empty() {
            0.0
        } else {
            lowest as f64 / worlds.len() as f64
        },
        da_tpp_faster_than_up2ta_300: (!faster.is_empty())
            .then(|| faster.iter().filter(|f| **f).count() as f64 / faster.len() as f64),
        cost_ratio,
        median_time,
        worlds: worlds.len(),
    }
}

/// The table of medians per size, kind and planner.
fn group_table(trials: &[Trial], planners: &[String]) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "| size | kind | planner | valid | time s (IQR) | preprocessing s (IQR) | cost (IQR) |"
    );
    let _ = writeln!(out, "| ---: | --- | --- | ---: | --- | --- | --- |");
    for ((size, kind), ts) in groups(trials) {
        for p in planners {
            let mine: Vec<&&Trial> = ts.iter().filter(|t| &t.planner == p).collect();
            if mine.is_empty() {
                continue;
            }
            let valid = mine.iter().filter(|t| t.valid).count();
            let times: Vec<f64> = mine.iter().map(|t| t.planning_time_s).collect();
            let costs: Vec<f64> = mine.iter().filter_map(|t| t.cost).collect();
            let prep: Vec<f64> = mine.iter().filter_map(|t| t.preprocessing_s).collect();
            let fmt = |m: Option<(f64, f64, f64)>, prec: usize| match m {
                Some((m, a, b)) => format!("{m:.prec$} [{a:.prec$}, {b:.prec$}]"),
                None => "-".to_owned(),
            };
            let _ = writeln!(
                out,
                "| {size} | {kind} | {p} | {valid}/{} | {} | {} | {} |",
                mine.len(),
                fmt(median_iqr(&times), 3),
                fmt(median_iqr(&prep), 3),
                fmt(median_iqr(&costs), 1)
            );
        }
    }
    out
}

/// `REPORT.md`: configuration, per-group tables, win counts and ratios.
pub fn to_markdown(trials: &[Trial], planners: &[String], header: &str) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "# DA-TPP benchmark report\n\n{header}\n");
    let _ = writeln!(out, "## Planning time and plan cost per size, kind and planner\n");
    let _ = writeln!(
        out,
        "Medians with the interquartile range in brackets; cost is the exact eq. (1) cost of valid plans only. \
         `isolated-tp` gets DA-TPP's total iterations spread over the moves it plans, `isolated-tp-pair` for each \
         move the iterations DA-TPP's two trees of a pair get. Time excludes preprocessing (UP2TA's grid build), \
         which has its own column.\n"
    );
    out.push_str(&group_table(trials, planners));
    let win = winners(trials, planners);
    let _ = writeln!(
        out,
        "\n## Lowest cost\n\nWorlds on which each planner's valid plan was the cheapest.\n"
    );
    let _ = writeln!(out, "| planner | worlds won |");
    let _ = writeln!(out, "| --- | ---: |");
    let total = win.len();
    for p in planners {
        let n = win.values().filter(|w| **w == p.as_str()).count();
        let _ = writeln!(out, "| {p} | {n} / {total} |");
    }
    let s = summarise(trials, planners);
    let _ = writeln!(out, "\n## DA-TPP against the baselines\n");
    let _ = writeln!(out, "| baseline | median cost ratio DA-TPP / baseline |");
    let _ = writeln!(out, "| --- | ---: |");
    for (p, r) in &s.cost_ratio {
        let _ = writeln!(out, "| {p} | {r:.4} |");
    }
    let _ = writeln!(
        out,
        "\n- DA-TPP lowest cost: {:.1}% of {} worlds",
        100.0 * s.da_tpp_lowest,
        s.worlds
    );
    if let Some(f) = s.da_tpp_faster_than_up2ta_300 {
        let _ = writeln!(out, "- DA-TPP faster than UP2TA at 300 m: {:.1}% of worlds", 100.0 * f);
    }
    let failures: Vec<&Trial> = trials.iter().filter(|t| !t.valid).collect();
    if !failures.is_empty() {
        let _ = writeln!(out, "\n## Failures\n");
        for t in failures {
            let _ = writeln!(
                out,
                "- {} {} seed {} {}: {}",
                t.size,
                t.kind,
                t.seed,
                t.planner,
                t.failure.as_deref().unwrap_or("invalid")
            );
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn trial(seed: u64, planner: &str, time: f64, cost: Option<f64>) -> Trial {
        Trial {
            size: 300,
            kind: "cluttered".into(),
            seed,
            planner: planner.into(),
            planning_time_s: time,
            preprocessing_s: (planner == "up2ta").then_some(0.5),
            cost,
            length: cost,
            valid: cost.is_some(),
            failure: cost.is_none().then(|| "no path".into()),
        }
    }

    #[test]
    fn median_and_quartiles() {
        assert_eq!(median_iqr(&[3.0, 1.0, 2.0]), Some((2.0, 1.5, 2.5)));
        assert_eq!(median_iqr(&[5.0]), Some((5.0, 5.0, 5.0)));
        assert_eq!(median_iqr(&[]), None);
    }

    #[test]
    fn summary_counts_wins_ratios_and_speed() {
        let planners: Vec<String> = ["da-tpp", "isolated-tp", "up2ta"].map(String::from).to_vec();
        let trials = vec![
            trial(1, "da-tpp", 1.0, Some(100.0)),
            trial(1, "isolated-tp", 0.1, Some(120.0)),
            trial(1, "up2ta", 2.0, Some(150.0)),
            trial(2, "da-tpp", 3.0, Some(110.0)),
            trial(2, "isolated-tp", 0.1, Some(100.0)),
            trial(2, "up2ta", 2.0, None),
        ];
        let s = summarise(&trials, &planners);
        assert_eq!(s.worlds, 2);
        assert_eq!(s.da_tpp_lowest, 0.5);
        assert_eq!(s.da_tpp_faster_than_up2ta_300, Some(0.5));
        assert!(
            (s.cost_ratio["up2ta"] - 100.0 / 150.0).abs() < 1e-12,
            "failed plans have no ratio"
        );
        let md = to_markdown(&trials, &planners, "test");
        assert!(md.contains("| da-tpp | 1 / 2 |") && md.contains("## Failures"));
        assert!(
            md.contains("| up2ta | 1/2 | 2.000 [2.000, 2.000] | 0.500 [0.500, 0.500] |"),
            "{md}"
        );
        assert!(md.contains("| da-tpp | 2/2 | 2.000 [1.500, 2.500] | - |"), "{md}");
        assert!(to_csv(&trials).lines().nth(3).is_some_and(|l| l.ends_with(",0.5")));
        let csv = to_csv(&trials);
        assert_eq!(csv.lines().count(), 7);
    }
}
