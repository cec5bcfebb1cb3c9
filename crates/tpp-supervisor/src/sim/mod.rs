//! The simulator of the full DA-TPP (the paper's Fig. 2): a disc robot follows the plan at `robot.speed` in
//! simulated time, its laser marks and clears sensed cells in its map, the dynamic loop repairs its path or
//! re-plans the mission, and the anytime loop keeps improving the plan while it drives.
//!
//! # Time is honest
//! Simulated time advances in ticks of at most 0.1 s, 0.1 m of driving and one scan period. Every planning
//! step the robot waits for costs simulated time ([`Charge`]): its measured wall time under a wall-clock
//! budget (`--time`), or its work in units at [`NOMINAL_ITERATIONS_PER_SECOND`] under an iteration budget
//! (`--iterations`, reproducible byte for byte); `docs/CONTRACTS.md` ("Units of work") says how each step
//! counts its work. The robot stands still for the initial plan (from `t = 0`). While a correction or a
//! re-plan is being computed its result is *pending*: it arrives `charge` seconds after it started, and
//! meanwhile the robot keeps following the last valid path up to a *hold*, the point the planner plans from
//! (a look-ahead of the expected latency plus a stopping distance, never past the first point its map shows
//! blocked). It brakes toward the hold (at most `robot.braking`) and stands there when the result is late;
//! it never drives into what its map shows.
//!
//! The states of Fig. 2, each tick: *follow* (no pending result), *correct* (a local correction pending),
//! *re-plan* (a global re-plan pending), *brake* (nearing a hold with the result still pending), *wait* (no
//! way forward: re-planned when the map changes or the trees connect more pairs). In order each tick:
//! 1. a scan, when one is due (`robot.scan_rate` per second): the perception step (`Sim::perceive`) returns
//!    what changed in the map; a change that blocks the path ahead starts a local correction;
//! 2. pending results whose time has come are delivered ([`crate::dynamic_loop`]): a local correction is
//!    followed at once, then eq. (3) may start a global re-plan; a global re-plan switches the robot to the
//!    new plan, even mid-move;
//! 3. the path layer grows by `--anytime-rate` units per simulated second, and every
//!    [`SimConfig::anytime_period_s`] the anytime loop looks at the improvements ([`crate::anytime`]); its
//!    task re-plans never delay the robot and are adopted when the current move ends;
//! 4. the robot drives ([`motion`]); every straight piece of motion is checked against the true world at
//!    its moment (moving obstacles where they are then) and each piece that touches it counts as a collision
//!    (not while braking at the limit toward a hold).
//!
//! Tasks take no time. `completed` is true when the robot stands at the goal with every task done except at
//! landmarks given up (`landmark_sealed`). `--realtime` paces simulated time to the wall clock.

mod executive;
mod freed;
mod guard;
pub mod log;
pub mod motion;
mod perceive;
pub mod robot;
mod seal;
mod setup;
pub mod trace;

use std::collections::{BTreeMap, VecDeque};
use std::time::Instant;

use rand_chacha::ChaCha8Rng;
use tpp_geom::{LandmarkId, ObstacleId, Point, Real, Shape, Space, World};

use crate::base::{BaseConfig, BaseError, PlanBudget};
use crate::defaults::{
    ANYTIME_PERIOD_S, NOMINAL_ITERATIONS_PER_SECOND, SIM_ITERATIONS_PER_SECOND, SIM_RETRY_PERIOD_S,
    SIM_TIME_LIMIT_PER_METRE, SIM_WAIT_BURST_ITERATIONS, SIM_WAIT_ITERATIONS_PER_SECOND, SIM_WAIT_LIMIT_S,
};
use crate::dynamic_loop::{LocalRepair, PendingFix};
use crate::mission::TaskBook;
use crate::plan::{Action, ActionSequence, Move};
use crate::planning::Planning;
use crate::sensor::Perception;
use crate::solver::TaskSolver;
pub use log::RunLog;
use robot::Follower;
use trace::{Event, Trace};

/// Settings of a simulation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimConfig {
    /// The base planner's budget and seed (the initial plan). Its variant also sets how planning steps are
    /// charged in simulated time ([`Charge`]).
    pub base: BaseConfig,
    /// The anytime growth's budget: multi-tree iterations per simulated second (`--anytime-rate`). Default
    /// [`SIM_ITERATIONS_PER_SECOND`].
    pub iterations_per_second: u64,
    /// Simulated seconds between two looks of the anytime loop. Default [`ANYTIME_PERIOD_S`].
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
        Self {
            base,
            iterations_per_second: SIM_ITERATIONS_PER_SECOND,
            anytime_period_s: ANYTIME_PERIOD_S,
            realtime: false,
            local_from_scratch: false,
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

/// How a planning step the robot waits for is charged in simulated time.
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

    /// Simulated seconds of a step that took `wall` seconds and did `units` of work.
    pub fn seconds(self, wall: Real, units: u64) -> Real {
        match self {
            Charge::Wall => wall,
            Charge::Work => units as Real / NOMINAL_ITERATIONS_PER_SECOND as Real,
        }
    }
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

/// The move in progress.
#[derive(Clone, Debug)]
pub(crate) struct Active {
    /// The move as planned (its path is the *original* path of eq. 3, its cost that path's exact cost in
    /// the trees' map).
    pub mv: Move,
    /// What the robot follows: the original path, a correction, or either cut at a hold.
    pub follower: Follower,
    /// The last path handed to the follower, uncut by a hold: what a quick detour rejoins.
    pub given: Vec<Point>,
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

/// The state of a running simulation.
pub(crate) struct Sim<'w> {
    pub world: &'w World,
    pub config: SimConfig,
    pub hooks: SimHooks<'w>,
    pub charge: Charge,
    /// The laser, the sensed cells and the true world at time `t` (collisions are checked against it).
    pub perception: Perception,
    /// The laser's noise, seeded from the run's seed.
    pub rng: ChaCha8Rng,
    /// The robot's map: the static map plus the sensed rectangles held now.
    pub memory: Space,
    /// Every sensed rectangle that ever entered the robot's map, in the order sensed (its index is the
    /// rectangle's number for the repair layer).
    pub sensed: Vec<Sensed>,
    /// Sensed rectangle number of each obstacle of `memory` beyond the static map, by its id's index.
    pub memory_ids: BTreeMap<usize, usize>,
    /// Bumped at every change of the robot's map.
    pub map_version: u64,
    /// The map version when eq. (3) last fired (it fires again only on a newer map).
    pub eq3_version: Option<u64>,
    /// The planning half: trees, repair states, pair paths, the anytime monitor and the task planner.
    pub planner: Planning<'w>,
    pub book: TaskBook,
    /// The actions after the current one.
    pub steps: VecDeque<Action>,
    /// A plan made by the anytime loop, adopted when the current move ends.
    pub pending: Option<ActionSequence>,
    /// A correction or re-plan being computed, and when it arrives.
    pub fix: Option<PendingFix>,
    /// The robot's way to the point a delivered re-plan starts from (prepended to its first move).
    pub bridge: Option<Vec<Point>>,
    pub current: Option<Active>,
    pub unreachable: Vec<LandmarkId>,
    /// Landmarks given up (`landmark_sealed`): the only tasks a completed run may leave undone.
    pub sealed: Vec<LandmarkId>,
    pub position: Point,
    pub speed_now: Real,
    /// The moving cells believed now near the robot, and their centres (`guard.rs`).
    pub movers: Vec<((i64, i64), Point)>,
    /// The mover guard: the yield in progress, and until when the guard stands down.
    pub guard: guard::Guard,
    /// The last scan found the path ahead blocked only by a mover's cells (no local correction started).
    pub mover_block: bool,
    pub tick: Real,
    pub time: Real,
    pub scan_period: Real,
    pub next_scan: Real,
    /// Expected simulated latency of a local correction and of a global re-plan (for the hold's look-ahead).
    pub expect_local: Real,
    pub expect_global: Real,
    /// The exact moment of the arrival being handled (within the current tick).
    pub arrival: Option<Real>,
    pub waiting_since: Option<Real>,
    /// Iterations grown on the waiting budget in the current wait (`u64::MAX`: none are, every landmark with
    /// work left is sealed off in the robot's map); `None` outside a wait ([`Sim::plan_work`]).
    pub wait_growth: Option<u64>,
    /// What the last wait retry saw: the map version and the path layer's iterations.
    pub retry_seen: (u64, usize),
    pub next_anytime: Real,
    pub next_retry: Real,
    pub finished: bool,
    /// The wait limit passed once: what is left is given up.
    pub gave_up: bool,
    pub completed: bool,
    pub interrupted: bool,
    pub end_reason: Option<String>,
    pub collisions: u64,
    pub stopped_s: Real,
    pub executed: Vec<(Real, Point)>,
    pub events: Vec<Event>,
    pub log: Option<RunLog>,
    /// Cost of the driven path so far, each piece scored against the map of its moment.
    pub driven_cost: Real,
    /// When execution began: the initial plan's simulated time, and that moment on the wall clock.
    pub exec_offset: Real,
    pub exec_start: Instant,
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
    let (mut sim, base) = setup::start(world, config, solver, hooks)?;
    sim.run();
    let trace = sim.trace(&base, wall_start.elapsed().as_secs_f64());
    Ok(SimOutcome {
        trace,
        initial: base.sequence,
        executed: sim.executed.iter().map(|&(_, p)| p).collect(),
        log: sim.log.take(),
        sensed: sim.perception.sensed_shapes(),
    })
}

/// Names of landmarks.
pub(crate) fn names(world: &World, ids: &[LandmarkId]) -> Vec<String> {
    ids.iter().map(|&id| world.landmark(id).name.clone()).collect()
}

impl Sim<'_> {
    /// Simulated time now: the start of the current tick, or the moment of an arrival within it while the
    /// arrival is handled.
    pub fn now(&self) -> Real {
        self.arrival.unwrap_or(self.time)
    }

    fn time_limit(&self) -> Real {
        SIM_TIME_LIMIT_PER_METRE * self.world.bounds.diagonal() + self.exec_offset
    }

    /// The tick loop.
    fn run(&mut self) {
        self.start_next_action();
        while !self.finished {
            if self.now() >= self.time_limit() {
                self.end_reason = Some("time limit reached".to_string());
                break;
            }
            if self.hooks.should_stop.is_some_and(|f| f()) {
                self.interrupted = true;
                self.end_reason = Some("interrupted".to_string());
                break;
            }
            if self.now() + 1e-9 >= self.next_scan {
                self.next_scan += self.scan_period;
                self.scan();
            }
            self.deliver_due();
            self.plan_work();
            self.anytime_tick();
            self.wait_tick();
            if self.finished {
                break;
            }
            self.drive();
            self.time += self.tick;
            crate::progress::mission(self.now(), self.book.done_count(), self.book.len());
            if self.config.realtime {
                self.pace();
            }
        }
        self.record(self.now(), self.position);
    }

    /// Grows the path layer for one tick: on the anytime budget beside the robot, or, while it stands waiting
    /// for a way forward (no result pending, no mover to yield to), on the waiting budget
    /// [`SIM_WAIT_ITERATIONS_PER_SECOND`], at most [`SIM_WAIT_BURST_ITERATIONS`] per wait, when the robot's
    /// map leaves a way open to some landmark with work left (the trees are what it waits for then). On a
    /// large world the anytime budget alone did not regrow the trees round a sensed wall within the wait
    /// limit: the generated structured 300 m dynamic world, seed 1, gave up every landmark at its base, whose
    /// room had a known door the trees had never grown through.
    fn plan_work(&mut self) {
        if self.waiting_since.is_none() {
            // The wait is over (a retry's re-plan pending does not end it).
            self.wait_growth = None;
        }
        let per_tick = |rate: u64| (rate as Real * self.tick).round() as u64;
        let anytime = per_tick(self.config.iterations_per_second);
        let standing =
            self.waiting_since.is_some() && self.fix.is_none() && self.speed_now <= 0.0 && self.guard.hold.is_none();
        let burst = if standing {
            let grown = match self.wait_growth {
                Some(grown) => grown,
                None if self.way_left_open() => 0,
                None => u64::MAX,
            };
            let burst = per_tick(SIM_WAIT_ITERATIONS_PER_SECOND).min(SIM_WAIT_BURST_ITERATIONS.saturating_sub(grown));
            self.wait_growth = Some(grown.saturating_add(burst));
            burst
        } else {
            0
        };
        let units = anytime.max(burst);
        if units > 0 {
            self.planner.grow(units);
        }
    }

    /// Sleeps until the wall clock catches up with simulated time.
    fn pace(&self) {
        let left = self.now() - self.exec_offset - self.exec_start.elapsed().as_secs_f64();
        if left > 0.0 {
            std::thread::sleep(std::time::Duration::from_secs_f64(left));
        }
    }

    /// The anytime loop's periodic look (skipped while the robot waits or a fix is pending).
    fn anytime_tick(&mut self) {
        if self.now() + 1e-9 < self.next_anytime || self.waiting_since.is_some() || self.fix.is_some() {
            return;
        }
        self.next_anytime = self.now() + self.config.anytime_period_s;
        // Once the laser has found something the map did not show, a global re-plan may come: its repair
        // state is built (and then kept up) here, beside the robot, not inside the re-plan it waits for.
        if self.planner.global.is_some() || !self.sensed.is_empty() {
            self.planner.prepare_global();
        }
        self.anytime_look();
    }

    /// While the robot waits for a way forward (or for a path to a landmark the mission needs): re-plans from
    /// its position when its map changed or the trees grew since the last try (at most once a period); after
    /// the wait limit it gives up what it cannot reach (see [`Sim::give_up`]).
    fn wait_tick(&mut self) {
        let Some(since) = self.waiting_since else {
            return;
        };
        // A yield to a mover (`guard.rs`) is not a wait for a way forward.
        if self.fix.is_some() || self.speed_now > 0.0 || self.guard.hold.is_some() {
            return;
        }
        if self.now() - since > SIM_WAIT_LIMIT_S {
            self.waiting_since = None;
            self.give_up();
            return;
        }
        if self.now() + 1e-9 >= self.next_retry {
            self.next_retry = self.now() + SIM_RETRY_PERIOD_S;
            let seen = (self.map_version, self.planner.iterations());
            if seen != self.retry_seen {
                self.retry_seen = seen;
                self.start_global(self.now(), Real::INFINITY, None, 0.0);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::{fixture, iterations, native};
    use tpp_geom::point;

    /// The global re-planner's repair states are built beside the robot at the first anytime look after the
    /// laser found something, so that the first global re-plan waits only for the repair; a run that sensed
    /// nothing is spared them.
    #[test]
    fn repair_states_are_built_at_the_first_look_after_something_was_sensed() {
        let (world, solver) = (fixture("small-obstacle.toml"), native());
        let config = SimConfig::new(iterations(500));
        let (mut sim, _) = setup::start(&world, &config, &solver, SimHooks::default()).unwrap();
        sim.next_anytime = sim.now();
        sim.anytime_tick();
        assert!(sim.planner.global.is_none(), "nothing sensed: not built");
        sim.sensed.push(Sensed {
            shape: Shape::Rect {
                min: point(20.0, 1.0),
                max: point(20.4, 1.4),
            },
            alive: true,
            layer: None,
        });
        sim.next_anytime = sim.now();
        sim.anytime_tick();
        assert!(
            sim.planner.global.is_some(),
            "built at the first look after a sensed rectangle"
        );
    }

    /// A robot standing in a wait grows the trees on the waiting budget, at most its burst per wait, and not
    /// at all when its map shows every landmark with work left sealed off.
    #[test]
    fn a_waiting_robot_grows_the_trees_faster_unless_every_landmark_left_is_sealed() {
        let (world, solver) = (fixture("small-obstacle.toml"), native());
        let config = SimConfig::new(iterations(500));
        let (mut sim, _) = setup::start(&world, &config, &solver, SimHooks::default()).unwrap();
        let grown = |sim: &mut Sim| {
            let before = sim.planner.iterations();
            sim.plan_work();
            (sim.planner.iterations() - before) as u64
        };
        let per_tick = |rate: u64| (rate as Real * sim.tick).round() as u64;
        let (anytime, waiting) = (
            per_tick(SIM_ITERATIONS_PER_SECOND),
            per_tick(SIM_WAIT_ITERATIONS_PER_SECOND),
        );
        assert!(waiting > anytime);
        assert_eq!(grown(&mut sim), anytime, "driving: the anytime budget");
        sim.waiting_since = Some(sim.now());
        let mut total = 0;
        for _ in 0..SIM_WAIT_BURST_ITERATIONS / waiting {
            assert_eq!(grown(&mut sim), waiting, "standing: the waiting budget");
            total += waiting;
        }
        while total < SIM_WAIT_BURST_ITERATIONS {
            total += grown(&mut sim).min(SIM_WAIT_BURST_ITERATIONS - total);
        }
        assert_eq!(grown(&mut sim), anytime, "the burst is spent");
        // A new wait, with the one landmark that has work left walled in on the robot's map.
        sim.waiting_since = None;
        grown(&mut sim);
        sim.memory.add_obstacle(&Shape::Rect {
            min: point(74.0, 3.0),
            max: point(80.0, 9.0),
        });
        sim.waiting_since = Some(sim.now());
        assert_eq!(grown(&mut sim), anytime, "nothing to grow for");
    }
}
