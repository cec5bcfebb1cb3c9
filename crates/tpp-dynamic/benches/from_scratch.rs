//! Repair against re-planning from scratch to the same cost: for each tree size and obstacle size, the
//! median latency of one repair (as in `benches/repair.rs`, timed here with the clock over 15 runs) and the
//! median time a fresh T-RRT* (tpp-trrt, three seeds) needs in the space with the obstacle to reach the
//! repaired root-to-goal cost, capped at `TPP_SCRATCH_CAP_S` seconds (default 60). Prints a Markdown table.
//! The early-stop column times `Rrtx::apply_toward` the same way, the robot on the current path 25% of its
//! length from the goal (upstream of the obstacle), reconnecting within the repair radius; its ratio is
//! against the same from-scratch time (the robot's cost it gives equals the exhaustive repair's).
//! The trees are numbered along a Hilbert curve, as in `repair.rs`.
//!
//! `TPP_BENCH_SIZES` (comma-separated vertex counts, default `5000,20000,100000`), `TPP_BENCH_OBSTACLES`
//! (metres, default `1,5,20`) and `TPP_REPAIR_RUNS` (default 15) select the cases. Run with `cargo bench -p tpp-dynamic --bench from_scratch`.

#[path = "setup/mod.rs"]
mod setup;

use std::time::{Duration, Instant};

use rand::SeedableRng;
use setup::{list, median, obstacle_across, robot_on_path, scenario, trrt_config, with_obstacle, OBSTACLES, SIZES};
use tpp_dynamic::RobotTarget;
use tpp_geom::Real;
use tpp_trrt::Planner;
use tpp_trrt::{ChaCha8Rng, TrrtStar};

fn main() {
    if std::env::args().any(|a| a == "--list") {
        return;
    }
    let sizes: Vec<usize> = list("TPP_BENCH_SIZES", &SIZES);
    let obstacles: Vec<Real> = list("TPP_BENCH_OBSTACLES", &OBSTACLES);
    let cap = Duration::from_secs_f64(list("TPP_SCRATCH_CAP_S", &[60.0])[0]);
    println!("| vertices | obstacle | repair median | orphans | popped | cost before | repaired cost | scratch median | scratch reached | ratio | early-stop median | early popped | early ratio |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for &n in &sizes {
        let s = scenario(n);
        eprintln!(
            "{} vertices: grown in {:.2?} ({} iterations), repair state built in {:.2?}, radius {:.2} m, {} edges, {:.0} MB",
            s.tree.len(),
            s.grow_time,
            s.iterations,
            s.build_time,
            s.rrtx.radius(),
            s.rrtx.edge_count(),
            s.rrtx.memory_bytes() as f64 / 1e6
        );
        for &size in &obstacles {
            print_row(&s, size, cap);
        }
    }
}

/// Times the exhaustive repair, the early-stop repair and the from-scratch re-plan for one obstacle size and
/// prints the table row.
fn print_row(s: &setup::Scenario, size: Real, cap: Duration) {
    let before = s.tree.cost(s.goal_vertex);
    let shape = obstacle_across(s, size);
    let (space, change) = with_obstacle(s, &shape);
    let fast = space.fast();
    let runs = list("TPP_REPAIR_RUNS", &[15usize])[0];
    let mut repaired = Real::NAN;
    let mut stats = Default::default();
    let repair = median_of_runs(runs, || {
        let (mut tree, mut rrtx) = (s.tree.clone(), s.rrtx.clone());
        let t0 = Instant::now();
        stats = rrtx
            .apply(&mut tree, &fast, std::slice::from_ref(&change))
            .expect("in sync");
        let elapsed = t0.elapsed().as_secs_f64();
        repaired = tree.cost(s.goal_vertex);
        elapsed
    });
    let target = RobotTarget {
        point: robot_on_path(s, 0.25),
        radius: s.rrtx.radius(),
    };
    let mut early_popped = 0;
    let early = median_of_runs(runs, || {
        let (mut tree, mut rrtx) = (s.tree.clone(), s.rrtx.clone());
        let t0 = Instant::now();
        early_popped = rrtx
            .apply_toward(&mut tree, &fast, std::slice::from_ref(&change), &target)
            .expect("in sync")
            .popped;
        t0.elapsed().as_secs_f64()
    });
    let (scratch_median, reached) = scratch_time(s, &space, repaired, cap);
    let at_least = if reached < 2 { ">= " } else { "" };
    println!(
        "| {} | {size} m | {:.3} ms | {} | {} | {before:.2} | {repaired:.2} | {at_least}{:.3} s | {reached}/3 | {at_least}{:.0}x | {:.3} ms | {early_popped} | {at_least}{:.0}x |",
        s.tree.len(),
        repair * 1e3,
        stats.orphans,
        stats.popped,
        scratch_median,
        scratch_median / repair,
        early * 1e3,
        scratch_median / early
    );
}

/// The median of `runs` timings, each in seconds as `run` returns it.
fn median_of_runs(runs: usize, mut run: impl FnMut() -> f64) -> f64 {
    let mut times: Vec<f64> = (0..runs).map(|_| run()).collect();
    median(&mut times)
}

/// The median time three fresh T-RRT*s (seeds 1 to 3) need to reach `repaired`, capped at `cap`, and how many
/// reached it.
fn scratch_time(s: &setup::Scenario, space: &tpp_geom::Space, repaired: Real, cap: Duration) -> (f64, usize) {
    let fast = space.fast();
    let config = trrt_config(space);
    let mut scratch = Vec::new();
    let mut reached = 0;
    for seed in 1..=3u64 {
        let mut planner = TrrtStar::new(config, s.start, s.goal, &fast).expect("free landmarks");
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let t0 = Instant::now();
        let hit = loop {
            planner.run_iterations(200, &fast, &mut rng);
            if planner.best_cost().is_some_and(|c| c <= repaired * (1.0 + 1e-9)) {
                break true;
            }
            if t0.elapsed() >= cap {
                break false;
            }
        };
        reached += usize::from(hit);
        scratch.push(t0.elapsed().as_secs_f64());
    }
    (median(&mut scratch), reached)
}
