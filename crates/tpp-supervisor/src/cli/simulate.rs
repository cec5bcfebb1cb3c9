//! `da-tpp simulate WORLD [--seed K] [--trace FILE] [--svg FILE] [--time SECS] [--task-planner P]
//! [--html FILE] [--mcap FILE] [--realtime]`: the full DA-TPP in simulation (`CONTRACTS.md` sections 2 and 5).
//!
//! Prints a summary on stdout; `--trace FILE` writes the trace JSON of section 5 (`-` for stdout, then the
//! summary goes to stderr); `--svg FILE` draws the run over the world: the initial plan, the driven path,
//! the unknown obstacles, and where local corrections and global re-plans happened; `--html FILE` and
//! `--mcap FILE` write the views of section 7 ([`crate::views`]). Simulated time runs as
//! fast as the machine allows and the run replays exactly for the same world, flags and seed (time fields
//! aside, under `--iterations`); `--realtime` paces it to the wall clock. `--anytime-rate UNITS` is the
//! anytime growth's budget per simulated second (default [`SIM_ITERATIONS_PER_SECOND`]). Exit code 0 when
//! the trace says `completed` (landmarks found sealed are excused), 3 otherwise; the trace is written either
//! way.

use std::fmt::Write as _;
use std::path::PathBuf;

use clap::Args;
use tpp_geom::World;

use super::load::load_plannable_world;
use super::planner_flags::{print_stdout, write_output, PlanningArgs};
use super::{CliError, CliResult, EXIT_NO_PLAN, EXIT_OK};
use crate::defaults::{ANYTIME_PERIOD_S, SIM_ITERATIONS_PER_SECOND};
use crate::sim::trace::EventKind;
use crate::sim::{simulate_with, SimConfig, SimHooks, SimOutcome};
use crate::solver::TaskSolver;
use crate::svg::plan::MovePath;
use crate::svg::run::{draw_run, mover_tracks, RunOverlay};
use crate::svg::{render_world, RenderOptions};

/// Simulated seconds between two points of a moving obstacle's track in the SVG.
const MOVER_TRACK_STEP_S: f64 = 0.25;

/// The largest `--anytime-rate`, units per simulated second.
const MAX_ANYTIME_RATE: f64 = 10_000_000.0;

/// Arguments of `da-tpp simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// The world file (TOML).
    pub world: PathBuf,
    /// Budget of the initial plan, seed and task planner.
    #[command(flatten)]
    pub planning: PlanningArgs,
    /// Write the trace JSON (CONTRACTS.md section 5) to this file (`-` for stdout).
    #[arg(long, value_name = "FILE")]
    pub trace: Option<PathBuf>,
    /// Draw the run over the world into this SVG file.
    #[arg(long, value_name = "FILE")]
    pub svg: Option<PathBuf>,
    /// Write the run as a self-contained HTML replay page (CONTRACTS.md section 7).
    #[arg(long, value_name = "FILE")]
    pub html: Option<PathBuf>,
    /// Write the run as an MCAP file for Foxglove (CONTRACTS.md section 7).
    #[arg(long, value_name = "FILE")]
    pub mcap: Option<PathBuf>,
    /// Pace simulated time to the wall clock.
    #[arg(long)]
    pub realtime: bool,
    /// Units of work (multi-tree iterations) the anytime growth gets per simulated second, beside the robot.
    #[arg(long, value_name = "UNITS", default_value_t = SIM_ITERATIONS_PER_SECOND as f64,
          alias = "iterations-per-second", allow_negative_numbers = true)]
    pub anytime_rate: f64,
    /// Simulated seconds between two looks of the anytime loop at the path layer's improvements.
    #[arg(long, value_name = "SECS", default_value_t = ANYTIME_PERIOD_S)]
    pub anytime_period: f64,
}

/// The simulation settings and task solver `args` ask for on `world` (the world file itself is not read).
///
/// # Errors
/// Bad input (exit 2) for a flag out of range.
pub fn sim_config(args: &SimulateArgs, world: &World) -> Result<(SimConfig, TaskSolver), CliError> {
    let base = args.planning.config(world)?;
    let rate = args.anytime_rate;
    if !(rate.is_finite() && (0.0..=MAX_ANYTIME_RATE).contains(&rate) && rate.fract() == 0.0) {
        return Err(CliError::bad_input(format!(
            "--anytime-rate {rate} is out of range: allowed a whole number of units per second from 0 to 10000000"
        )));
    }
    if !(args.anytime_period.is_finite() && (0.01..=3600.0).contains(&args.anytime_period)) {
        return Err(CliError::bad_input(format!(
            "--anytime-period {} is out of range: allowed 0.01 to 3600 seconds",
            args.anytime_period
        )));
    }
    let solver = TaskSolver::new(args.planning.task_planner.into(), base.seed);
    let config = SimConfig {
        iterations_per_second: rate as u64,
        anytime_period_s: args.anytime_period,
        realtime: args.realtime,
        ..SimConfig::new(base)
    };
    Ok((config, solver))
}

/// Runs `da-tpp simulate`.
pub fn run(args: &SimulateArgs) -> CliResult {
    let world = load_plannable_world(&args.world)?;
    let (config, solver) = sim_config(args, &world)?;
    let views = super::views::ViewArgs::checked(args.html.as_deref(), args.mcap.as_deref(), &args.world)?;
    let progress = crate::progress::Reporter::mission("simulate", world.task_count());
    let stop = crate::interrupt::requested;
    let hooks = SimHooks {
        should_stop: Some(&stop),
        record: views.wanted(),
    };
    let out = simulate_with(&world, &config, &solver, hooks).map_err(|e| CliError::failure(e.to_string()))?;
    drop(progress);
    views.write(&world, &out)?;
    if let Some(note) = &out.trace.task_planner_note {
        eprintln!("da-tpp: {note}; the native solver planned the tasks instead");
    }
    let json = out.trace.to_json_string();
    if let Some(file) = &args.svg {
        write_output(file, &run_svg(&world, &out), "SVG")?;
    }
    let text = summary(&out);
    match &args.trace {
        Some(file) if file.as_os_str() == "-" => {
            print_stdout(&json)?;
            eprint!("{text}");
        }
        Some(file) => {
            write_output(file, &json, "trace")?;
            print_stdout(&text)?;
        }
        None => print_stdout(&text)?,
    }
    Ok(if out.trace.completed { EXIT_OK } else { EXIT_NO_PLAN })
}

/// The SVG of a run over `world`.
pub fn run_svg(world: &World, out: &SimOutcome) -> String {
    let mut scene = render_world(world, &RenderOptions::default());
    let planned: Vec<MovePath> = out
        .initial
        .moves()
        .map(|m| MovePath {
            from: m.from.name(world).to_string(),
            to: world.landmark(m.to).name.clone(),
            path: m.path.clone(),
        })
        .collect();
    let movers = mover_tracks(world, out.trace.mission_duration, MOVER_TRACK_STEP_S);
    let overlay = RunOverlay {
        planned: &planned,
        executed: &out.executed,
        events: &out.trace.events,
        // The robot learns no true obstacle, only sensed cells: none is outlined as discovered.
        discovered: &[],
        sensed: &out.sensed,
        movers: &movers,
    };
    draw_run(&mut scene, world, &overlay);
    scene.to_string()
}

pub(crate) fn summary(out: &SimOutcome) -> String {
    let t = &out.trace;
    let count = |k: EventKind| t.events_of(k).count();
    let mut s = String::new();
    let status = if t.completed { "completed" } else { "NOT completed" };
    let _ = writeln!(
        s,
        "simulated \"{}\" (seed {}): {status} in {:.1} s simulated, {}/{} tasks, {} collisions",
        t.world, t.seed, t.mission_duration, t.tasks_done, t.tasks_total, t.collisions
    );
    let _ = writeln!(
        s,
        "driven: cost {:.3}, length {:.3} m (initial plan: cost {:.3}, length {:.3} m)",
        t.executed_cost,
        t.executed_length,
        out.initial.total_cost(),
        out.initial.total_length()
    );
    let _ = writeln!(
        s,
        "events: {} obstacles detected, {} local corrections, {} global re-plans, {} anytime improvements, {} task re-plans",
        count(EventKind::ObstacleDetected),
        count(EventKind::LocalCorrection),
        count(EventKind::GlobalReplan),
        count(EventKind::AnytimeImprovement),
        count(EventKind::TaskReplan)
    );
    let _ = writeln!(
        s,
        "path layer: {} iterations; wall time {:.2} s",
        t.iterations, t.wall_time_s
    );
    if !t.unreachable.is_empty() {
        let _ = writeln!(s, "unreachable: {}", t.unreachable.join(", "));
    }
    s
}
