//! `da-tpp ros2 WORLD [--trace FILE] [--html FILE] [--mcap FILE] [--map-topic] [--use-sim-time] [--stamped]
//! [--amcl-pose] [--input-timeout SECS] [--time SECS | --iterations N] ...`: DA-TPP as a ROS 2 node
//! (`CONTRACTS.md` section 8). It joins the domain ([`Ros2Robot::start`]), waits for a pose and a scan (and
//! a `/map` with `--map-topic`, which then becomes the world's static map), plans the mission and runs the
//! executive on the ROS 2 robot: `/cmd_vel` from the path follower, `/plan` on every change of the path
//! ahead, each trace event as one JSON line on `/da_tpp/events` as it happens, and the robot's sensed cells
//! on `/da_tpp/sensed` (latched) when the mission ends. At the end it writes the trace (section 5, `executed_path` from
//! the poses received, `collisions` 0: no one here knows the true world) and the views, as `simulate` does.
//! Exit 0 when the mission completed, 3 when it did not, 1 when no input came in time, 2 for bad input.

use std::time::{Duration, Instant};

use super::planner_flags::{print_stdout, write_output};
use super::ros2::{node_options, world_from_map_topic, Ros2Args};
use super::{CliError, CliResult, EXIT_NO_PLAN, EXIT_OK};
use crate::executive::robot::Robot;
use crate::executive::{start, ExecConfig};
use crate::ros2::grid::sensed_map;
use crate::ros2::node::Ros2Robot;
use crate::sim::SimOutcome;
use crate::solver::TaskSolver;

/// The longest `--input-timeout`, seconds.
const MAX_INPUT_TIMEOUT_S: f64 = 3600.0;

/// Runs `da-tpp ros2`.
pub fn run(args: &Ros2Args) -> CliResult {
    let (file_world, options) = node_options(args)?;
    let wait = args.input_timeout;
    if !(wait.is_finite() && wait > 0.0 && wait <= MAX_INPUT_TIMEOUT_S) {
        return Err(CliError::bad_input(format!(
            "--input-timeout {wait} is out of range: allowed above 0 to {MAX_INPUT_TIMEOUT_S} seconds"
        )));
    }
    let base = args.planning.config(&file_world)?;
    let views = super::views::ViewArgs::checked(args.html.as_deref(), args.mcap.as_deref(), &args.world)?;
    let outputs: Vec<&std::path::Path> = args.trace.as_deref().into_iter().collect();
    super::output::check_outputs(&[args.world.as_path()], &outputs)?;
    let domain = options.domain_id;
    let mut robot = Ros2Robot::start(options.clone()).map_err(|e| CliError::failure(e.to_string()))?;
    if !robot.wait_for_inputs(Duration::from_secs_f64(wait)) {
        let pose = if options.amcl_pose { "/amcl_pose" } else { "/odom" };
        let map = if options.map_topic { ", /map" } else { "" };
        return Err(CliError::failure(format!(
            "no {pose}, /scan{map} arrived within {wait} s on ROS domain {domain} (is the robot up, with the same ROS_DOMAIN_ID and a DDS middleware?)"
        )));
    }
    let world = match robot.map() {
        Some(map) if options.map_topic => world_from_map_topic(&file_world, &map, &args.world)?,
        _ => file_world,
    };
    let solver = TaskSolver::new(args.planning.task_planner.into(), base.seed);
    let stop = crate::interrupt::requested;
    let wall = Instant::now();
    robot.set_origin();
    let (mut exec, initial) = start(&world, &ExecConfig::new(base), &solver, Some(&stop), views.wanted())
        .map_err(|e| CliError::failure(e.to_string()))?;
    // The robot stood for the initial plan; its clock catches up with a plan charged in work units.
    while robot.now() < exec.now() && !stop() {
        robot.advance(exec.now() - robot.now());
    }
    exec.rec.set_sink(robot.event_sink());
    exec.run(&mut robot);
    let sensed = sensed_map(&world, exec.map.mapper.map(), robot.now());
    let _ = robot.publish_sensed(&sensed);
    let trace = exec.trace(&initial, 0, wall.elapsed().as_secs_f64());
    let out = SimOutcome {
        trace,
        initial: initial.sequence,
        executed: exec.driven_points(),
        log: exec.take_log(),
        sensed: exec.sensed_shapes(),
    };
    eprintln!("da-tpp: {}", robot.latency().summary());
    drop(robot);
    views.write(&world, &out)?;
    let text = super::simulate::summary(&out).replacen("simulated", "drove", 1);
    match &args.trace {
        Some(file) if file.as_os_str() == "-" => {
            print_stdout(&out.trace.to_json_string())?;
            eprint!("{text}");
        }
        Some(file) => {
            write_output(file, &out.trace.to_json_string(), "trace")?;
            print_stdout(&text)?;
        }
        None => print_stdout(&text)?,
    }
    Ok(if out.trace.completed { EXIT_OK } else { EXIT_NO_PLAN })
}
