//! The ROS 2 subcommands (the `ros2` feature): `da-tpp sim-robot WORLD --ros2 [--real-time]`, the simulator
//! behind ROS 2 topics, and the flags of `da-tpp ros2 WORLD` (the node), which [`node_options`] checks and
//! turns into the [`NodeOptions`] of a [`crate::ros2::node::Ros2Robot`].

use std::io::Write as _;
use std::path::{Path, PathBuf};

use clap::Args;
use tpp_geom::World;

use super::common::load_plannable_world;
use super::{CliError, CliResult, EXIT_OK};
use crate::executive::robot::Pose;
use crate::ros2::grid::world_with_map;
use crate::ros2::msgs::OccupancyGrid;
use crate::ros2::node::NodeOptions;
use crate::ros2::sim_robot::{self, SimRobotOptions};

/// The highest ROS domain id (the RTPS port mapping's limit).
pub const MAX_DOMAIN_ID: u16 = 232;

/// The default control rate, Hz (Nav2's controller frequency).
pub const DEFAULT_CONTROL_RATE: f64 = 20.0;

/// Flags both commands share.
#[derive(Debug, Args)]
pub struct Ros2Common {
    /// ROS domain id (default: `ROS_DOMAIN_ID`, else 0).
    #[arg(long, value_name = "ID")]
    pub domain_id: Option<u16>,
    /// `geometry_msgs/TwistStamped` on `/cmd_vel` instead of `Twist` (Jazzy's Nav2 default).
    #[arg(long)]
    pub stamped: bool,
    /// `/cmd_vel` messages per second.
    #[arg(long, value_name = "HZ", default_value_t = DEFAULT_CONTROL_RATE, allow_negative_numbers = true)]
    pub control_rate: f64,
}

impl Ros2Common {
    /// The domain id: the flag, else `ROS_DOMAIN_ID`, else 0.
    ///
    /// # Errors
    /// Bad input when it is not a whole number from 0 to [`MAX_DOMAIN_ID`].
    pub fn domain(&self) -> Result<u16, CliError> {
        let id = match self.domain_id {
            Some(id) => id,
            None => match std::env::var("ROS_DOMAIN_ID") {
                Ok(v) if !v.trim().is_empty() => v.trim().parse::<u16>().map_err(|_| {
                    CliError::bad_input(format!(
                        "ROS_DOMAIN_ID {v:?} is not a domain id: allowed 0 to {MAX_DOMAIN_ID}"
                    ))
                })?,
                _ => 0,
            },
        };
        if id > MAX_DOMAIN_ID {
            return Err(CliError::bad_input(format!(
                "domain id {id} is out of range: allowed 0 to {MAX_DOMAIN_ID}"
            )));
        }
        Ok(id)
    }

    /// The control rate.
    ///
    /// # Errors
    /// Bad input unless finite and within 1 to 1000 Hz.
    pub fn rate(&self) -> Result<f64, CliError> {
        let r = self.control_rate;
        if !(r.is_finite() && (1.0..=1000.0).contains(&r)) {
            return Err(CliError::bad_input(format!(
                "--control-rate {r} is out of range: allowed 1 to 1000 Hz"
            )));
        }
        Ok(r)
    }
}

/// Arguments of `da-tpp sim-robot`.
#[derive(Debug, Args)]
pub struct SimRobotArgs {
    /// The world file (TOML).
    pub world: PathBuf,
    /// Serve the robot over ROS 2 (the only transport so far; required).
    #[arg(long)]
    pub ros2: bool,
    /// Pace simulated time to the wall clock (else one control period per `/cmd_vel` received).
    #[arg(long)]
    pub real_time: bool,
    /// Stop after this many simulated seconds (default: run until interrupted).
    #[arg(long, value_name = "SECS", allow_negative_numbers = true)]
    pub duration: Option<f64>,
    /// Seed of the laser's noise.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Transport flags.
    #[command(flatten)]
    pub common: Ros2Common,
}

/// Runs `da-tpp sim-robot`: exit 0 at `--duration`, 130 when interrupted (the summary printed either way;
/// `main` installs the signal handler that only sets the flag for this command).
pub fn run_sim_robot(args: &SimRobotArgs) -> CliResult {
    if !args.ros2 {
        return Err(CliError::bad_input(
            "sim-robot needs --ros2 (the simulated robot is served over ROS 2 topics)",
        ));
    }
    let world = load_plannable_world(&args.world)?;
    let duration = args.duration.unwrap_or(f64::INFINITY);
    if duration.is_nan() || duration <= 0.0 {
        return Err(CliError::bad_input(format!(
            "--duration {duration} must be a positive number of seconds"
        )));
    }
    let options = SimRobotOptions {
        domain_id: args.common.domain()?,
        real_time: args.real_time,
        stamped: args.common.stamped,
        control_period: 1.0 / args.common.rate()?,
        duration,
        seed: args.seed,
    };
    if !options.real_time {
        eprintln!("sim-robot: lock-step: simulated time moves one control period per /cmd_vel received");
    }
    let world = sim_robot::unicycle_world(&world);
    let s = sim_robot::run(&world, &options).map_err(|e| CliError::failure(e.to_string()))?;
    let pose = s.pose.map_or_else(String::new, |p| {
        format!(
            ", ended at ({:.3}, {:.3}) heading {:.3}",
            p.position.x, p.position.y, p.heading
        )
    });
    // A closed stdout (the reader went away) is no reason to fail a finished run.
    let _ = writeln!(
        std::io::stdout(),
        "sim-robot: {:.2} s simulated, {} scans out, {} commands in, {} collisions{pose}",
        s.t,
        s.scans,
        s.commands,
        s.collisions
    );
    Ok(if crate::interrupt::requested() {
        super::EXIT_INTERRUPTED
    } else {
        EXIT_OK
    })
}

/// Arguments of `da-tpp ros2` (the node).
#[derive(Debug, Args)]
pub struct Ros2Args {
    /// The world file (TOML): landmarks, tasks, mission, robot, cost weights, and the static map.
    pub world: PathBuf,
    /// Write the trace JSON (CONTRACTS.md section 5).
    #[arg(long, value_name = "FILE")]
    pub trace: Option<PathBuf>,
    /// Write the run as an HTML replay page.
    #[arg(long, value_name = "FILE")]
    pub html: Option<PathBuf>,
    /// Write the run as an MCAP file.
    #[arg(long, value_name = "FILE")]
    pub mcap: Option<PathBuf>,
    /// Take the static map from the first `/map` received instead of the world file.
    #[arg(long)]
    pub map_topic: bool,
    /// Take the time from `/clock`.
    #[arg(long)]
    pub use_sim_time: bool,
    /// Take the pose from `/amcl_pose` (PoseWithCovarianceStamped) instead of `/odom`.
    #[arg(long)]
    pub amcl_pose: bool,
    /// Seconds to wait for the first pose and scan (and map, with `--map-topic`) before giving up.
    #[arg(long, value_name = "SECS", default_value_t = 10.0, allow_negative_numbers = true)]
    pub input_timeout: f64,
    /// Budget of the initial plan, seed and task planner.
    #[command(flatten)]
    pub planning: super::planner_flags::PlanningArgs,
    /// Transport flags.
    #[command(flatten)]
    pub common: Ros2Common,
}

/// With `--map-topic`: the world with its static map from the `/map` received ([`world_with_map`]), checked
/// as a world file is (every landmark free for the planner).
///
/// # Errors
/// Bad input (exit 2) in one sentence naming the world file and the topic.
pub fn world_from_map_topic(world: &World, map: &OccupancyGrid, file: &Path) -> Result<World, CliError> {
    let shown = file.display();
    let merged = world_with_map(world, map).map_err(|e| CliError::bad_input(format!("{shown} with /map: {e}")))?;
    super::load::planner_can_start(&merged, file)?;
    Ok(merged)
}

/// Checks the world and the flags of `da-tpp ros2` and gives the node's settings.
///
/// # Errors
/// Bad input (exit 2) in one sentence naming the file or flag.
pub fn node_options(args: &Ros2Args) -> Result<(World, NodeOptions), CliError> {
    let world = load_plannable_world(&args.world)?;
    let start = world.landmarks[world.mission.start.index()].at;
    let options = NodeOptions {
        domain_id: args.common.domain()?,
        use_sim_time: args.use_sim_time,
        stamped: args.common.stamped,
        amcl_pose: args.amcl_pose,
        map_topic: args.map_topic,
        control_rate: args.common.rate()?,
        scan_period: 1.0 / world.robot.scan_rate,
        start: Pose::new(start, 0.0),
    };
    Ok((world, options))
}
