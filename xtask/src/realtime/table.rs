//! The rows of `cargo xtask realtime`: latency statistics per world over its seeds, the targets of issue 11,
//! the markdown table and the latency plot.

use std::fmt::Write as _;

use serde::Serialize;
use tpp_supervisor::sim::trace::{EventKind, Trace};

use crate::bench::plots::{grouped_bars, Bar};
use crate::bench::report::median_iqr;

/// Local correction `latency_s` targets: median, p95, max (seconds).
pub const LOCAL_TARGETS_S: [f64; 3] = [0.020, 0.050, 0.100];
/// Largest `stopped_s` as a fraction of the mission's duration (the initial plan included).
pub const STOPPED_TARGET: f64 = 0.02;

/// The global re-plan p95 target of a world of side `size` metres: 1 s up to 100 m, 3 s beyond.
pub fn global_target_s(size: f64) -> f64 {
    if size <= 100.0 {
        1.0
    } else {
        3.0
    }
}

/// Median, p95 and max of some latencies (seconds), `None` each when there are none.
#[derive(Clone, Copy, Debug, Default, Serialize, PartialEq)]
pub struct Spread {
    /// How many.
    pub n: usize,
    /// Median (nearest rank).
    pub median_s: Option<f64>,
    /// 95th percentile (nearest rank).
    pub p95_s: Option<f64>,
    /// Largest.
    pub max_s: Option<f64>,
}

impl Spread {
    /// The spread of `values` (any order).
    pub fn of(values: &[f64]) -> Self {
        let mut v = values.to_vec();
        v.sort_by(f64::total_cmp);
        Self {
            n: v.len(),
            median_s: quantile(&v, 0.5),
            p95_s: quantile(&v, 0.95),
            max_s: v.last().copied(),
        }
    }
}

/// One row: a world (or a generated kind and size) over its seeds.
#[derive(Debug, Serialize)]
pub struct Row {
    /// The world's name (generated worlds: `KIND-SIZE`, one world per seed).
    pub world: String,
    /// Side of the world's bounds, metres (the larger one).
    pub size: f64,
    /// Simulations in the row.
    pub runs: usize,
    /// `latency_s` of the `local_correction` events.
    pub local: Spread,
    /// `latency_s` of the `local_correction` events of the from-scratch baseline (a new T-RRT* from the
    /// robot at each correction instead of the repair, `SimConfig::local_from_scratch`, the same seeds).
    pub scratch: Spread,
    /// The repair's speed-up: the from-scratch median over the repair's median.
    pub scratch_ratio: Option<f64>,
    /// `latency_s` of the `global_replan` events.
    pub global: Spread,
    /// The global re-plan p95 target of the row's size.
    pub global_target_s: f64,
    /// Sum of `stopped_s` over sum of `mission_duration`.
    pub stopped_fraction: f64,
    /// Largest `stopped_s / mission_duration` of one run.
    pub stopped_max_fraction: f64,
    /// Collisions over the runs.
    pub collisions: u64,
    /// Runs with `completed` true.
    pub completed: usize,
    /// Runs that ended at the goal.
    pub goal_reached: usize,
    /// Median mission duration (simulated seconds, the initial plan included).
    pub mission_median_s: f64,
    /// Median wall time of one run (seconds).
    pub wall_median_s: f64,
    /// Every latency in the row, seconds (for the plot): local corrections, then global re-plans.
    #[serde(skip)]
    pub samples: (Vec<f64>, Vec<f64>),
}

/// The `q` quantile (nearest rank) of sorted values.
pub fn quantile(sorted: &[f64], q: f64) -> Option<f64> {
    if sorted.is_empty() {
        return None;
    }
    let rank = ((q * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len());
    Some(sorted[rank - 1])
}

fn latencies(traces: &[Trace], kind: EventKind) -> Vec<f64> {
    traces
        .iter()
        .flat_map(|t| t.events_of(kind).filter_map(|e| e.latency_s))
        .collect()
}

fn fraction(part: f64, whole: f64) -> f64 {
    if whole > 0.0 {
        part / whole
    } else {
        0.0
    }
}

fn median(values: impl Iterator<Item = f64>) -> f64 {
    let v: Vec<f64> = values.collect();
    median_iqr(&v).map_or(0.0, |m| m.0)
}

/// The row of `traces` (the runs of world `name` of side `size`; `walls` their wall times).
pub fn row(name: &str, size: f64, traces: &[Trace], scratch: &[Trace], walls: &[f64]) -> Row {
    let local = latencies(traces, EventKind::LocalCorrection);
    let from_scratch = Spread::of(&latencies(scratch, EventKind::LocalCorrection));
    let repair = Spread::of(&local);
    let global = latencies(traces, EventKind::GlobalReplan);
    let stopped: f64 = traces.iter().map(|t| t.stopped_s).sum();
    let duration: f64 = traces.iter().map(|t| t.mission_duration).sum();
    Row {
        world: name.to_string(),
        size,
        runs: traces.len(),
        local: repair,
        scratch: from_scratch,
        scratch_ratio: from_scratch.median_s.zip(repair.median_s).map(|(s, r)| s / r),
        global: Spread::of(&global),
        global_target_s: global_target_s(size),
        stopped_fraction: fraction(stopped, duration),
        stopped_max_fraction: traces
            .iter()
            .map(|t| fraction(t.stopped_s, t.mission_duration))
            .fold(0.0, f64::max),
        collisions: traces.iter().map(|t| t.collisions).sum(),
        completed: traces.iter().filter(|t| t.completed).count(),
        goal_reached: traces.iter().filter(|t| t.goal_reached).count(),
        mission_median_s: median(traces.iter().map(|t| t.mission_duration)),
        wall_median_s: median(walls.iter().copied()),
        samples: (local, global),
    }
}

fn ms(v: Option<f64>) -> String {
    v.map_or_else(|| "-".to_string(), |s| format!("{:.1}", s * 1e3))
}

/// `ok` or `MISSED` for a value against its limit (`-` when there is no value).
fn verdict(v: Option<f64>, limit: f64) -> &'static str {
    match v {
        None => "-",
        Some(x) if x <= limit => "ok",
        Some(_) => "MISSED",
    }
}

/// The markdown table of `rows` under a `header` paragraph.
pub fn markdown(rows: &[Row], header: &str) -> String {
    let mut s = format!("# Real-time execution\n\n{header}\n\n");
    s.push_str(
        "| world | runs | local n | local median / p95 / max ms | from scratch: n, median ms | speed-up | global n | global median / p95 / max ms | global p95 target | stopped (max run) | collisions | completed | goal | mission median s | wall median s |\n",
    );
    s.push_str(
        "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | --- | ---: | ---: | ---: | ---: | ---: | ---: |\n",
    );
    for r in rows {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} / {} / {} | {}, {} | {} | {} | {} / {} / {} | {} s {} | {:.2}% ({:.2}%) {} | {} | {}/{} | {}/{} | {:.1} | {:.1} |",
            r.world,
            r.runs,
            r.local.n,
            ms(r.local.median_s),
            ms(r.local.p95_s),
            ms(r.local.max_s),
            r.scratch.n,
            ms(r.scratch.median_s),
            r.scratch_ratio.map_or_else(|| "-".to_string(), |x| format!("{x:.2}x")),
            r.global.n,
            ms(r.global.median_s),
            ms(r.global.p95_s),
            ms(r.global.max_s),
            r.global_target_s,
            verdict(r.global.p95_s, r.global_target_s),
            100.0 * r.stopped_fraction,
            100.0 * r.stopped_max_fraction,
            verdict(Some(r.stopped_max_fraction), STOPPED_TARGET),
            r.collisions,
            r.completed,
            r.runs,
            r.goal_reached,
            r.runs,
            r.mission_median_s,
            r.wall_median_s,
        );
    }
    let local: Vec<f64> = rows.iter().flat_map(|r| r.samples.0.iter().copied()).collect();
    let all = Spread::of(&local);
    let _ = writeln!(
        s,
        "\nAll local corrections: median {} ms ({} at <= {} ms), p95 {} ms ({} at <= {} ms), max {} ms ({} at <= {} ms).",
        ms(all.median_s),
        verdict(all.median_s, LOCAL_TARGETS_S[0]),
        LOCAL_TARGETS_S[0] * 1e3,
        ms(all.p95_s),
        verdict(all.p95_s, LOCAL_TARGETS_S[1]),
        LOCAL_TARGETS_S[1] * 1e3,
        ms(all.max_s),
        verdict(all.max_s, LOCAL_TARGETS_S[2]),
        LOCAL_TARGETS_S[2] * 1e3,
    );
    s
}

/// The latency plot: per world, the median latency of local corrections and of global re-plans (ms, log
/// scale) with interquartile whiskers.
pub fn plot(rows: &[Row]) -> String {
    let groups: Vec<String> = rows.iter().map(|r| r.world.clone()).collect();
    let bars = |pick: &dyn Fn(&Row) -> &Vec<f64>| -> Vec<Bar> {
        rows.iter()
            .map(|r| {
                let v: Vec<f64> = pick(r).iter().map(|s| s * 1e3).collect();
                median_iqr(&v)
            })
            .collect()
    };
    let series = vec![
        ("local correction".to_string(), bars(&|r| &r.samples.0)),
        ("global re-plan".to_string(), bars(&|r| &r.samples.1)),
    ];
    grouped_bars(
        "Latency during simulation (median, IQR whiskers)",
        "latency_s, ms",
        &groups,
        &series,
        true,
    )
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

    #[test]
    fn spread_sorts_and_targets_by_size() {
        let s = Spread::of(&[0.3, 0.1, 0.2]);
        assert_eq!(
            (s.n, s.median_s, s.p95_s, s.max_s),
            (3, Some(0.2), Some(0.3), Some(0.3))
        );
        assert_eq!(Spread::of(&[]).median_s, None);
        assert_eq!(global_target_s(100.0), 1.0);
        assert_eq!(global_target_s(300.0), 3.0);
        assert_eq!(verdict(Some(1.5), 1.0), "MISSED");
        assert_eq!(verdict(Some(0.5), 1.0), "ok");
    }
}
