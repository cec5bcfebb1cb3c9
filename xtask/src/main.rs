//! `cargo xtask`: the project's benchmark and report commands (the cargo alias lives in
//! `.cargo/config.toml`). Each command is a module with an `Args` struct and a `run` function.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod baselines;
mod bench;
mod best_first;
mod dynamic_bench;
mod grid_optimum;
mod host;
mod kinematics_bench;
mod paths_bench;
mod perf_report;
mod realtime;
mod scale_bench;
mod task_bench;

/// `cargo xtask`: benchmarks and reports for DA-TPP.
#[derive(Debug, Parser)]
#[command(name = "xtask", about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// The paper's evaluation: DA-TPP against isolated TP and UP2TA, with Fig. 3, 4 and 5 (docs/BENCHMARKS.md).
    Bench(bench::BenchArgs),
    /// The native task solvers against LPG-td and ENHSP, side by side (docs/PERFORMANCE.md).
    TaskBench(task_bench::TaskBenchArgs),
    /// The path layer against a fine-grid optimum and one bidirectional T-RRT* per pair (docs/PERFORMANCE.md).
    PathsBench(paths_bench::PathsBenchArgs),
    /// Deadlines and costs as worlds and landmark counts grow, and unreachable latency (issue #13).
    Scale(scale_bench::ScaleArgs),
    /// Real-time execution: local-correction and re-plan latency, time stood still, collisions (issue 11).
    Realtime(realtime::RealtimeArgs),
    /// Dynamic worlds: collisions and completion on every fixture and on generated worlds with moving and
    /// transient obstacles (issue 12).
    Dynamic(dynamic_bench::DynamicArgs),
    /// The differential-drive body against the point body: completion, collisions, local-correction latency
    /// and mission duration on the fixtures and generated dynamic worlds (issue 22).
    Kinematics(kinematics_bench::KinematicsArgs),
    /// The generated tables of docs/PERFORMANCE.md, remade from the bench outputs under target/bench/.
    Report(perf_report::ReportArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result: anyhow::Result<()> = match cli.command {
        Command::Bench(args) => bench::run(&args),
        Command::TaskBench(args) => task_bench::run(&args),
        Command::PathsBench(args) => paths_bench::run(&args),
        Command::Scale(args) => scale_bench::run(&args),
        Command::Realtime(args) => realtime::run(&args),
        Command::Dynamic(args) => dynamic_bench::run(&args),
        Command::Kinematics(args) => kinematics_bench::run(&args),
        Command::Report(args) => perf_report::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask: {e:#}");
            ExitCode::FAILURE
        }
    }
}
