//! The executive of DA-TPP (the paper's Fig. 2) apart from any one robot: it drives a robot through the
//! [`robot::Robot`] interface and reports what happens to a [`record::Recorder`].
//!
//! The executive follows paths, senses and decides; the planning it waits for goes through
//! [`crate::planning::Planning`], and the dynamic loop ([`crate::dynamic_loop`]) corrects and re-plans. It
//! never sees the true world: it learns the time, the pose and the speed from the robot, folds each laser
//! scan into its own map ([`crate::sensor::Mapper`]), and sends motion: a path to follow to a robot that
//! drives paths itself (the simulator's point body), velocity commands from its path follower
//! ([`follower`]) to one that does not (a differential-drive base).
//!
//! # Time is honest
//! Time advances in ticks of at most 0.1 s, 0.1 m of driving, one scan period (and one control period of
//! the follower for a velocity-driven robot). Every planning step the robot waits for costs robot time
//! ([`Charge`]): its measured wall time under a wall-clock budget (`--time`), or its work in units at
//! [`crate::defaults::NOMINAL_ITERATIONS_PER_SECOND`] under an iteration budget (`--iterations`,
//! reproducible byte for byte); `docs/CONTRACTS.md` ("Units of work") says how each step counts its work.
//! The robot stands still for the initial plan (from `t = 0`). While a correction or a re-plan is being
//! computed its result is *pending*: it arrives `charge` seconds after it started, and meanwhile the robot
//! keeps following the last valid path up to a *hold*, the point the planner plans from (a look-ahead of the
//! expected latency plus a stopping distance, never past the first point its map shows blocked). It brakes
//! toward the hold (at most `robot.braking`) and stands there when the result is late; it never drives into
//! what its map shows.
//!
//! The states of Fig. 2, each tick: *follow* (no pending result), *correct* (a local correction pending),
//! *re-plan* (a global re-plan pending), *brake* (nearing a hold with the result still pending), *wait* (no
//! way forward: re-planned when the map changes or the trees connect more pairs). In order each tick:
//! 1. the scans the robot took: the perception step ([`Executive::perceive`]) returns what changed in the
//!    map; a change that blocks the path ahead starts a local correction;
//! 2. pending results whose time has come are delivered ([`crate::dynamic_loop`]): a local correction is
//!    followed at once, then eq. (3) may start a global re-plan; a global re-plan switches the robot to the
//!    new plan, even mid-move;
//! 3. the path layer grows by `--anytime-rate` units per second, and every [`ExecConfig::anytime_period_s`]
//!    the anytime loop looks at the improvements ([`crate::anytime`]); its task re-plans never delay the
//!    robot and are adopted when the current move ends;
//! 4. the robot is sent its motion for the tick and time runs to the tick's end ([`motion`]).
//!
//! Tasks take no time. `completed` is true when the robot stands at the goal with every task done except at
//! landmarks given up (`landmark_sealed`).
//!
//! # Where the state lives
//! [`Executive`] holds one part per concern: the robot's map ([`state::RobotMap`]), the task book and the
//! steps ([`state::Tasks`]), the pending fix ([`state::Fixes`]), the mover guard ([`guard::Guard`]), the
//! wait ([`state::Waiting`]), the clock ([`state::Clock`]), what it believes of the robot's body
//! ([`state::BodyState`]), the run's status ([`state::Status`]) and the recorder.

mod actions;
pub mod follower;
mod freed;
mod guard;
pub mod log;
pub mod motion;
pub mod path;
mod perceive;
pub mod record;
pub mod robot;
mod run;
pub mod scripted;
pub mod seal;
mod setup;
pub mod state;
mod steer;
pub mod trace;

use std::collections::BTreeMap;

use tpp_geom::{LandmarkId, ObstacleId, Real, Shape, World};

use crate::base::{BaseConfig, PlanBudget};
use crate::defaults::{ANYTIME_PERIOD_S, NOMINAL_ITERATIONS_PER_SECOND, SIM_ITERATIONS_PER_SECOND};
use crate::dynamic_loop::LocalRepair;
use crate::plan::Move;
use crate::planning::Planning;
use path::Follower;
use record::Recorder;
pub use setup::{start, Initial};
use state::{BodyState, Clock, Fixes, RobotMap, Status, Tasks, Waiting};

/// Settings of the executive.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExecConfig {
    /// The base planner's budget and seed (the initial plan). Its variant also sets how planning steps are
    /// charged in robot time ([`Charge`]).
    pub base: BaseConfig,
    /// The anytime growth's budget: multi-tree iterations per second (`--anytime-rate`). Default
    /// [`SIM_ITERATIONS_PER_SECOND`].
    pub iterations_per_second: u64,
    /// Seconds between two looks of the anytime loop. Default [`ANYTIME_PERIOD_S`].
    pub anytime_period_s: Real,
    /// The from-scratch baseline of local correction (a bench option, no CLI flag): each correction grows a
    /// new T-RRT* from the hold to the move's target instead of repairing `T_new`
    /// ([`crate::dynamic_loop`]). Default false.
    pub local_from_scratch: bool,
}

impl ExecConfig {
    /// The defaults around a base-planner configuration.
    pub fn new(base: BaseConfig) -> Self {
        Self {
            base,
            iterations_per_second: SIM_ITERATIONS_PER_SECOND,
            anytime_period_s: ANYTIME_PERIOD_S,
            local_from_scratch: false,
        }
    }
}

/// How a planning step the robot waits for is charged in robot time.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Charge {
    /// Its measured wall time (a wall-clock budget; not reproducible).
    Wall,
    /// Its work in units at [`NOMINAL_ITERATIONS_PER_SECOND`] (an iteration budget; reproducible).
    Work,
}

impl Charge {
    /// The charge that goes with a base-planner budget.
    pub fn for_budget(budget: PlanBudget) -> Self {
        match budget {
            PlanBudget::Iterations(_) => Charge::Work,
            PlanBudget::WallClock(_) => Charge::Wall,
        }
    }

    /// Seconds of a step that took `wall` seconds and did `units` of work.
    pub fn seconds(self, wall: Real, units: u64) -> Real {
        match self {
            Charge::Wall => wall,
            Charge::Work => units as Real / NOMINAL_ITERATIONS_PER_SECOND as Real,
        }
    }
}

/// The move in progress.
#[derive(Clone, Debug)]
pub(crate) struct Active {
    /// The move as planned (its path is the *original* path of eq. 3, its cost that path's exact cost in
    /// the trees' map).
    pub mv: Move,
    /// What the robot follows: the original path, a correction, or either cut at a hold.
    pub follower: Follower,
    /// The last path handed to the follower, uncut by a hold: what a quick detour rejoins.
    pub given: Vec<tpp_geom::Point>,
    /// True when the follower ends at a hold (not at the move's target): the robot brakes toward it.
    pub held: bool,
    /// The local repair state `T_new` of this move, built at its first obstruction.
    pub repair: Option<LocalRepair>,
    /// Index in the driven path where this move began.
    pub started_at: usize,
}

/// One rectangle of sensed cells that entered the robot's map.
#[derive(Clone, Debug)]
pub(crate) struct Sensed {
    /// Its shape (a rect).
    pub shape: Shape,
    /// True while it is on the robot's map (a later scan may clear it).
    pub alive: bool,
    /// Its id in the trees' map once made permanent by a global re-plan (taken out again by the first global
    /// re-plan after it left the robot's map).
    pub layer: Option<ObstacleId>,
}

/// The executive of a run (see the module docs). Made by [`start`], driven by [`Executive::run`], read out
/// by [`Executive::finish`].
pub struct Executive<'w> {
    pub(crate) world: &'w World,
    pub(crate) config: ExecConfig,
    pub(crate) charge: Charge,
    /// Asked once per tick; `true` ends the run early.
    pub(crate) should_stop: Option<&'w dyn Fn() -> bool>,
    /// The planning half: trees, repair states, pair paths, the anytime monitor and the task planner.
    pub(crate) planner: Planning<'w>,
    pub(crate) map: RobotMap,
    pub(crate) tasks: Tasks,
    pub(crate) fixes: Fixes,
    /// The mover guard: the yield in progress, and until when the guard stands down.
    pub(crate) guard: guard::Guard,
    pub(crate) waiting: Waiting,
    pub(crate) clock: Clock,
    pub(crate) body: BodyState,
    /// The path follower's state when the robot is steered by velocity commands (`None`: it drives paths).
    pub(crate) steering: Option<follower::Pursuit>,
    pub(crate) status: Status,
    pub(crate) rec: Recorder,
}

/// Names of landmarks.
pub(crate) fn names(world: &World, ids: &[LandmarkId]) -> Vec<String> {
    ids.iter().map(|&id| world.landmark(id).name.clone()).collect()
}

/// The sensed rectangle numbers of the robot's map, by the obstacle id's index in it.
pub(crate) type MemoryIds = BTreeMap<usize, usize>;
