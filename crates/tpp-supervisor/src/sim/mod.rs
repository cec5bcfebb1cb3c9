//! The simulator of the full DA-TPP (the paper's Fig. 2): the executive ([`crate::executive`]) drives a
//! simulated robot ([`robot::SimRobot`]) through the same interface a real robot offers. The simulated robot
//! is a disc in the true world: its laser scans the true world at each moment (moving obstacles where they
//! are then), its body ([`body`]: an ideal point on polylines, or a differential-drive unicycle) moves as
//! commanded, and every piece of its motion is checked against the true world and counted as a collision
//! when it touches it (not while braking at the limit toward a hold). Everything DA-TPP decides, and the
//! robot's own map, stay with the executive.
//!
//! Simulated time advances in the executive's ticks; planning the robot waits for is charged in simulated
//! time ([`Charge`]). `--realtime` paces simulated time to the wall clock.

pub mod body;
pub mod robot;

use std::time::Instant;

use tpp_geom::{Point, Real, Shape, World};

use crate::base::{BaseConfig, BaseError};
use crate::executive::robot::Pose;
pub use crate::executive::{log, trace, Charge, ExecConfig};
use crate::plan::ActionSequence;
use crate::solver::TaskSolver;
pub use log::RunLog;
use robot::SimRobot;
use trace::Trace;

/// Settings of a simulation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimConfig {
    /// The base planner's budget and seed (the initial plan). Its variant also sets how planning steps are
    /// charged in simulated time ([`Charge`]).
    pub base: BaseConfig,
    /// The anytime growth's budget: multi-tree iterations per simulated second (`--anytime-rate`). Default
    /// [`crate::defaults::SIM_ITERATIONS_PER_SECOND`].
    pub iterations_per_second: u64,
    /// Simulated seconds between two looks of the anytime loop. Default [`crate::defaults::ANYTIME_PERIOD_S`].
    pub anytime_period_s: Real,
    /// Pace simulated time to the wall clock.
    pub realtime: bool,
    /// The from-scratch baseline of local correction (a bench option, no CLI flag): each correction grows a
    /// new T-RRT* from the hold to the move's target instead of repairing `T_new`
    /// ([`crate::dynamic_loop`]). Default false.
    pub local_from_scratch: bool,
}

impl SimConfig {
    /// The defaults around a base-planner configuration.
    pub fn new(base: BaseConfig) -> Self {
        let exec = ExecConfig::new(base);
        Self {
            base,
            iterations_per_second: exec.iterations_per_second,
            anytime_period_s: exec.anytime_period_s,
            realtime: false,
            local_from_scratch: exec.local_from_scratch,
        }
    }

    /// The executive's part of the settings.
    pub fn executive(&self) -> ExecConfig {
        ExecConfig {
            base: self.base,
            iterations_per_second: self.iterations_per_second,
            anytime_period_s: self.anytime_period_s,
            local_from_scratch: self.local_from_scratch,
        }
    }
}

/// What the caller may hook into a run.
#[derive(Clone, Copy, Default)]
pub struct SimHooks<'a> {
    /// Asked once per tick; `true` ends the run early (the trace then says `"interrupted": true`).
    pub should_stop: Option<&'a dyn Fn() -> bool>,
    /// Record a [`RunLog`] (scans, map changes, followed paths) for replays.
    pub record: bool,
}

/// Why a simulation could not run at all. A robot that does not finish is not an error: the trace says so.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// The initial plan failed.
    #[error(transparent)]
    Base(#[from] BaseError),
}

/// What a simulation produced.
#[derive(Clone, Debug)]
pub struct SimOutcome {
    /// The trace of `CONTRACTS.md` section 5.
    pub trace: Trace,
    /// The initial plan.
    pub initial: ActionSequence,
    /// The driven path (the points of `trace.executed_path`).
    pub executed: Vec<Point>,
    /// The recording, when [`SimHooks::record`] asked for one.
    pub log: Option<RunLog>,
    /// The sensed cells on the robot's map at the end, as merged rect shapes.
    pub sensed: Vec<Shape>,
}

/// Runs the full DA-TPP on `world`: the base planner, then execution in simulation (see the module docs).
///
/// # Errors
/// [`SimError::Base`] when the initial plan cannot be made at all.
pub fn simulate(world: &World, config: &SimConfig, solver: &TaskSolver) -> Result<SimOutcome, SimError> {
    simulate_with(world, config, solver, SimHooks::default())
}

/// [`simulate`] with hooks: an early stop and a recording.
///
/// # Errors
/// [`SimError::Base`] when the initial plan cannot be made at all.
pub fn simulate_with(
    world: &World,
    config: &SimConfig,
    solver: &TaskSolver,
    hooks: SimHooks<'_>,
) -> Result<SimOutcome, SimError> {
    let wall_start = Instant::now();
    let (mut exec, base) =
        crate::executive::start(world, &config.executive(), solver, hooks.should_stop, hooks.record)?;
    let pose = Pose::new(exec.position(), exec.heading());
    let mut robot = SimRobot::new(
        world,
        exec.static_map(),
        config.base.seed,
        (exec.now(), pose),
        config.realtime,
    );
    exec.run(&mut robot);
    let trace = exec.trace(&base, robot.collisions(), wall_start.elapsed().as_secs_f64());
    Ok(SimOutcome {
        trace,
        initial: base.sequence,
        executed: exec.driven_points(),
        log: exec.take_log(),
        sensed: exec.sensed_shapes(),
    })
}
