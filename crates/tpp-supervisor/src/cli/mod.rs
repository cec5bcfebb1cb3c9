//! The `da-tpp` subcommands. Each lives in its own module with an `Args` struct and a `run` function that
//! returns the process exit code, or a [`CliError`] carrying the code and one sentence for stderr.

use clap::{Parser, Subcommand};

pub mod common;
pub mod cost;
pub mod generate;
pub mod load;
pub mod output;
pub mod paths;
pub mod plan;
pub mod planner_flags;
pub mod render;
#[cfg(feature = "ros2")]
pub mod ros2;
#[cfg(feature = "ros2")]
pub mod ros2_node;
pub mod simulate;
pub mod task;
pub mod validate;
pub mod views;
pub mod watchdog;

/// Exit code: success.
pub const EXIT_OK: u8 = 0;
/// Exit code: any failure that is not bad input and not "no plan exists".
pub const EXIT_FAILURE: u8 = 1;
/// Exit code: bad input (file, flag or value).
pub const EXIT_BAD_INPUT: u8 = 2;
/// Exit code: no plan exists (for example an unreachable task landmark).
pub const EXIT_NO_PLAN: u8 = 3;
/// Exit code: interrupted by SIGINT or SIGTERM (see [`crate::interrupt`]).
pub const EXIT_INTERRUPTED: u8 = crate::interrupt::EXIT_INTERRUPTED;

/// A failure of a subcommand: the exit code and one sentence for stderr.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CliError {
    /// Process exit code.
    pub code: u8,
    /// One clear sentence, printed after `da-tpp: `.
    pub message: String,
}

impl CliError {
    /// Bad input (exit 2).
    pub fn bad_input(message: impl Into<String>) -> Self {
        Self {
            code: EXIT_BAD_INPUT,
            message: message.into(),
        }
    }

    /// Any other failure (exit 1).
    pub fn failure(message: impl Into<String>) -> Self {
        Self {
            code: EXIT_FAILURE,
            message: message.into(),
        }
    }
}

impl std::fmt::Display for CliError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for CliError {}

/// Result of a subcommand: the exit code on success paths (0, or 3 for "no plan" with JSON printed).
pub type CliResult = Result<u8, CliError>;

/// `da-tpp`: dynamic, anytime task and path planning for mobile robots.
#[derive(Debug, Parser)]
#[command(name = "da-tpp", version, about, long_about = None)]
pub struct Cli {
    /// The subcommand.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands of `CONTRACTS.md` section 2.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Parse and check a world; print a one-line summary, or the error (exit 2).
    Validate(validate::ValidateArgs),
    /// Score polylines: print valid, cost, length and min_clearance of each path by the rules of the world file.
    Cost(cost::CostArgs),
    /// Print a random world (TOML) of the paper's kinds: cluttered or structured, S x S metres.
    Generate(generate::GenerateArgs),
    /// Draw a world, and a plan over it, as SVG.
    Render(render::RenderArgs),
    /// The base planner: all landmark-pair paths, then the task plan (CONTRACTS.md section 3 with --json).
    Plan(plan::PlanArgs),
    /// The full DA-TPP in simulation: plan, execute with anytime improvement, sensing, local correction and global re-planning.
    Simulate(simulate::SimulateArgs),
    /// The task layer alone on a cost matrix (CONTRACTS.md section 4).
    Task(task::TaskArgs),
    /// The path layer alone: the multi-tree T-RRT* between every landmark pair (CONTRACTS.md section 6 with --json).
    Paths(paths::PathsArgs),
    /// The simulator's world, laser and body behind ROS 2 topics (/scan, /odom, /map, /clock; takes /cmd_vel).
    #[cfg(feature = "ros2")]
    SimRobot(ros2::SimRobotArgs),
    /// DA-TPP as a ROS 2 node: plans the mission and drives a ROS 2 robot (/scan, /odom, /map; /cmd_vel, /plan).
    #[cfg(feature = "ros2")]
    Ros2(ros2::Ros2Args),
}

/// Runs a parsed command line.
pub fn run(cli: Cli) -> CliResult {
    match cli.command {
        Command::Validate(args) => validate::run(&args),
        Command::Cost(args) => cost::run(args),
        Command::Generate(args) => generate::run(&args),
        Command::Render(args) => render::run(&args),
        Command::Plan(args) => plan::run(&args),
        Command::Simulate(args) => simulate::run(&args),
        Command::Task(args) => task::run(args),
        Command::Paths(args) => paths::run(&args),
        #[cfg(feature = "ros2")]
        Command::SimRobot(args) => ros2::run_sim_robot(&args),
        #[cfg(feature = "ros2")]
        Command::Ros2(args) => ros2_node::run(&args),
    }
}
