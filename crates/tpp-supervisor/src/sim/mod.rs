//! The simulator of the full DA-TPP (the paper's Fig. 2): a disc robot follows the plan at `robot.speed` in
//! simulated time, its laser finds the obstacles its map did not show, the dynamic loop repairs its path or
//! re-plans the mission, and the anytime loop keeps improving the plan while it drives.
//!
//! # Time and work
//! Simulated time advances in ticks of [`SIM_TICK_S`] (shorter for fast robots, so a tick never drives more
//! than [`SIM_MAX_TICK_DISTANCE`]). Each tick, in this order:
//! 1. the laser scans from the robot's true position against the true world (`sensor_rays` beams out to
//!    `sensor_range`); an unknown obstacle hit by any beam enters the robot's map *whole*
//!    (see [`crate::sensor`]) and an `obstacle_detected` event is written;
//! 2. when the path ahead is no longer valid in the robot's map, the dynamic loop runs
//!    ([`crate::dynamic_loop`]: local correction, and global re-planning by eq. 3);
//! 3. the path layer grows by a fixed number of iterations ([`SIM_ITERATIONS_PER_SECOND`] per simulated
//!    second), and every [`SimConfig::anytime_period_s`] the anytime loop looks at the improvements
//!    ([`crate::anytime`]);
//! 4. the robot drives along its path; every straight piece of motion is checked against the true world
//!    ([`tpp_geom::Space::segment_valid`] on all obstacles) and each invalid piece counts as a collision.
//!
//! Planning work takes no simulated time and is fixed per tick, so the same world, flags and seed replay
//! exactly; `latency_s` fields measure the wall time the work took. In [`SimConfig::realtime`] mode a
//! simulated second lasts a wall second and the path layer grows for whatever wall time each tick leaves
//! (not reproducible).
//!
//! Tasks take no time. A move ends when the robot stands on its target landmark (events carry the exact
//! moment of arrival within the tick); the next action starts at once, the next move's driving on the next
//! tick. At the start of a move from a landmark the robot takes the pair's current best path when the
//! anytime loop has found a cheaper one than the plan's (path quality improves without a task re-plan).
//!
//! When the robot has no valid way forward, or a global re-plan leaves a landmark with tasks (or the goal)
//! without a path, it waits: the trees keep growing and the mission is re-planned from its position every
//! [`SIM_RETRY_PERIOD_S`]; after [`SIM_WAIT_LIMIT_S`] it follows what the last plan can still do, and the run
//! ends with `completed: false` when that leaves tasks undone. It never drives through an obstacle of its
//! map. `completed` is true when every task is done, except those at landmarks the initial plan could not
//! reach, and the robot stands at the goal.

mod executive;
pub mod robot;
pub mod trace;

use std::collections::VecDeque;
use std::time::Instant;

use tpp_geom::{LandmarkId, ObstacleSet, Point, Real, Space, World};

use crate::anytime::AnytimeMonitor;
use crate::base::{plan, BaseConfig, BaseError, PathLayer};
use crate::defaults::{
    ANYTIME_PERIOD_S, SIM_ITERATIONS_PER_SECOND, SIM_MAX_TICK_DISTANCE, SIM_RETRY_PERIOD_S, SIM_TICK_S,
    SIM_TIME_LIMIT_PER_METRE, SIM_WAIT_LIMIT_S,
};
use crate::dynamic_loop::LocalRepair;
use crate::mission::{PairPaths, TaskBook};
use crate::plan::{Action, ActionSequence, Move};
use crate::sensor::Laser;
use crate::solver::TaskSolver;
use robot::Follower;
use trace::{Event, EventKind, Trace};

/// Settings of a simulation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimConfig {
    /// The base planner's budget and seed (the initial plan).
    pub base: BaseConfig,
    /// Multi-tree iterations granted per simulated second. Default [`SIM_ITERATIONS_PER_SECOND`].
    pub iterations_per_second: u64,
    /// Simulated seconds between two looks of the anytime loop. Default [`ANYTIME_PERIOD_S`].
    pub anytime_period_s: Real,
    /// Pace simulated time to the wall clock, the path layer growing for the wall time each tick leaves.
    pub realtime: bool,
}

impl SimConfig {
    /// The defaults around a base-planner configuration.
    pub fn new(base: BaseConfig) -> Self {
        Self {
            base,
            iterations_per_second: SIM_ITERATIONS_PER_SECOND,
            anytime_period_s: ANYTIME_PERIOD_S,
            realtime: false,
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
    /// Each path the robot began to follow, with the simulated time it did (for the views).
    pub followed: Vec<(Real, Vec<Point>)>,
}

/// The move in progress.
#[derive(Clone, Debug)]
pub(crate) struct Active {
    /// The move as planned (its path is the *original* path of eq. 3, its cost that path's exact cost in
    /// the trees' map).
    pub mv: Move,
    /// What the robot follows: the original path or a correction.
    pub follower: Follower,
    /// The local repair state `T_new` of this move, built at its first obstruction.
    pub repair: Option<LocalRepair>,
    /// Index in the driven path where this move began.
    pub started_at: usize,
}

/// The state of a running simulation.
pub(crate) struct Sim<'w> {
    pub world: &'w World,
    pub config: SimConfig,
    pub solver: &'w TaskSolver,
    /// The true world (every obstacle; ids are indices into `world.obstacles`).
    pub truth: Space,
    /// The robot's map: the known obstacles and every one discovered so far (whole).
    pub memory: Space,
    /// Obstacles discovered, by world index, in the order found.
    pub discovered: Vec<usize>,
    /// Per world obstacle: on the robot's map.
    pub in_memory: Vec<bool>,
    /// Per world obstacle: made permanent in every tree (global re-planning).
    pub permanent: Vec<bool>,
    pub layer: PathLayer,
    /// The repair state of every landmark tree, built at the first global re-plan.
    pub global: Option<tpp_dynamic::GlobalReplanner>,
    pub pairs: PairPaths,
    pub monitor: AnytimeMonitor,
    pub book: TaskBook,
    /// The actions after the current one.
    pub steps: VecDeque<Action>,
    /// A plan made by the anytime loop, adopted when the current move ends.
    pub pending: Option<ActionSequence>,
    pub current: Option<Active>,
    pub unreachable: Vec<LandmarkId>,
    /// What the initial plan could not reach: the only tasks a completed run may leave undone.
    pub initially_unreachable: Vec<LandmarkId>,
    pub position: Point,
    pub laser: Laser,
    pub tick: Real,
    pub ticks: u64,
    /// The exact moment of the arrival being handled (within the current tick).
    pub arrival: Option<Real>,
    pub waiting_since: Option<Real>,
    pub next_anytime: Real,
    pub next_retry: Real,
    pub finished: bool,
    pub completed: bool,
    pub collisions: u64,
    pub executed: Vec<(Real, Point)>,
    pub events: Vec<Event>,
    /// Each path the robot began to follow, with the simulated time (for the views).
    pub followed: Vec<(Real, Vec<Point>)>,
    /// When execution began (after the initial plan): simulated time 0 on the wall clock, for `realtime`.
    pub exec_start: Instant,
}

/// Runs the full DA-TPP on `world`: the base planner, then execution in simulation (see the module docs).
///
/// # Errors
/// [`SimError::Base`] when the initial plan cannot be made at all.
pub fn simulate(world: &World, config: &SimConfig, solver: &TaskSolver) -> Result<SimOutcome, SimError> {
    let wall_start = Instant::now();
    let base = plan(world, &config.base, solver)?;
    let truth = Space::from_world(world, ObstacleSet::All);
    let memory = Space::from_world(world, ObstacleSet::Known);
    let start = world.landmark(world.mission.start).at;
    let base_planner = base.meta.task_planner.clone();
    let base_note = base.meta.task_planner_note.clone();
    let mut layer = base.layer;
    let monitor = AnytimeMonitor::new(&base.pairs, &mut layer, world.planner.eta_a);
    let tick = SIM_TICK_S.min(SIM_MAX_TICK_DISTANCE / world.robot.speed);
    let in_memory = world.obstacles.iter().map(|o| o.known).collect();
    let mut sim = Sim {
        world,
        config: *config,
        solver,
        truth,
        memory,
        discovered: Vec::new(),
        in_memory,
        permanent: vec![false; world.obstacles.len()],
        layer,
        global: None,
        pairs: base.pairs,
        monitor,
        book: TaskBook::new(world),
        steps: base.sequence.steps.iter().cloned().collect(),
        pending: None,
        current: None,
        unreachable: base.sequence.unreachable.clone(),
        initially_unreachable: base.sequence.unreachable.clone(),
        position: start,
        laser: Laser {
            rays: world.robot.sensor_rays,
            range: world.robot.sensor_range,
        },
        tick,
        ticks: 0,
        arrival: None,
        waiting_since: None,
        next_anytime: config.anytime_period_s,
        next_retry: 0.0,
        finished: false,
        completed: false,
        collisions: 0,
        executed: vec![(0.0, start)],
        events: Vec::new(),
        followed: Vec::new(),
        exec_start: Instant::now(),
    };
    let mut first = Event::new(0.0, EventKind::InitialPlan)
        .at_position(start)
        .costs(None, Some(base.sequence.total_cost()))
        .latency(base.meta.planning_time_s);
    first.order = Some(
        base.sequence
            .order_names(world, &crate::plan::Place::Landmark(world.mission.start)),
    );
    first.unreachable = Some(names(world, &base.sequence.unreachable));
    first.iterations = Some(base.meta.iterations);
    sim.events.push(first);
    sim.run();
    let executed: Vec<Point> = sim.executed.iter().map(|&(_, p)| p).collect();
    let score = sim.memory.score_path(&executed);
    let trace = Trace {
        world: world.name.clone(),
        seed: config.base.seed,
        task_planner: base_planner,
        task_planner_note: base_note,
        completed: sim.completed,
        collisions: sim.collisions,
        // `+ 0.0` turns the -0.0 of an empty sum into 0.0.
        executed_cost: score.cost + 0.0,
        executed_length: score.length + 0.0,
        mission_duration: sim.now(),
        tasks_done: sim.book.done_count(),
        tasks_total: sim.book.len(),
        unreachable: names(world, &sim.unreachable),
        discovered: sim.discovered.clone(),
        iterations: sim.layer.planner.iterations(),
        wall_time_s: wall_start.elapsed().as_secs_f64(),
        executed_path: sim.executed.iter().map(|&(t, p)| [t, p.x, p.y]).collect(),
        events: std::mem::take(&mut sim.events),
    };
    Ok(SimOutcome {
        trace,
        initial: base.sequence,
        executed,
        followed: sim.followed,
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
        self.arrival.unwrap_or(self.ticks as Real * self.tick)
    }

    fn time_limit(&self) -> Real {
        SIM_TIME_LIMIT_PER_METRE * self.world.bounds.diagonal()
    }

    /// The tick loop.
    fn run(&mut self) {
        self.start_next_action();
        while !self.finished {
            if self.now() >= self.time_limit() {
                break;
            }
            let new = self.sense();
            if !new.is_empty() {
                self.check_path();
            }
            self.plan_work();
            self.anytime_tick();
            self.wait_tick();
            if self.finished {
                break;
            }
            self.drive();
            self.ticks += 1;
            crate::progress::mission(self.now(), self.book.done_count(), self.book.len());
            if self.config.realtime {
                self.pace();
            }
        }
        self.record(self.now(), self.position);
    }

    /// Grows the path layer for one tick.
    fn plan_work(&mut self) {
        if self.config.realtime {
            let deadline = (self.now() + self.tick).max(0.0);
            let left = deadline - self.exec_start.elapsed().as_secs_f64();
            if left > 0.0 {
                let fast = self.layer.space.fast();
                let d = std::time::Duration::from_secs_f64(left * 0.8);
                self.layer.planner.run_for(d, &fast, &mut self.layer.rng);
            }
            return;
        }
        let per_tick = (self.config.iterations_per_second as Real * self.tick).round() as u64;
        self.layer.grow(per_tick.max(1));
    }

    /// Sleeps until the wall clock catches up with simulated time.
    fn pace(&self) {
        let left = self.now() - self.exec_start.elapsed().as_secs_f64();
        if left > 0.0 {
            std::thread::sleep(std::time::Duration::from_secs_f64(left));
        }
    }

    /// The anytime loop's periodic look (skipped while the robot waits or has no move).
    fn anytime_tick(&mut self) {
        if self.now() + 1e-9 < self.next_anytime || self.waiting_since.is_some() {
            return;
        }
        self.next_anytime = self.now() + self.config.anytime_period_s;
        self.anytime_look();
    }

    /// While the robot waits for a way forward (or for a path to a landmark the mission needs): re-plans from
    /// its position every period; after the wait limit it follows what the last plan can still do, or ends
    /// the run when that is nothing.
    fn wait_tick(&mut self) {
        let Some(since) = self.waiting_since else {
            return;
        };
        if self.now() - since > SIM_WAIT_LIMIT_S {
            self.waiting_since = None;
            self.start_next_action();
            return;
        }
        if self.now() + 1e-9 >= self.next_retry {
            self.next_retry = self.now() + SIM_RETRY_PERIOD_S;
            self.global_replan(Real::INFINITY, None);
        }
    }

    /// Appends a point to the driven path (skipping repeats).
    pub fn record(&mut self, t: Real, p: Point) {
        if self.executed.last().map(|&(_, q)| q) != Some(p) {
            self.executed.push((t, p));
        }
    }

    /// Drives the robot for one tick along its path, counting collisions with the true world.
    fn drive(&mut self) {
        let t0 = self.now();
        let speed = self.world.robot.speed;
        let Some(active) = self.current.as_mut() else {
            return;
        };
        let mut from = active.follower.position();
        let waypoints = active.follower.advance(speed * self.tick);
        let done = active.follower.is_done();
        let arrival = t0 + waypoints.last().map_or(0.0, |w| w.driven) / speed;
        let mut points = Vec::with_capacity(waypoints.len());
        for w in waypoints {
            if !self.truth.segment_valid(from, w.at) {
                self.collisions += 1;
            }
            from = w.at;
            if w.vertex {
                points.push((t0 + w.driven / speed, w.at));
            }
        }
        for (t, p) in points {
            self.record(t, p);
        }
        self.position = from;
        if done {
            self.arrival = Some(arrival);
            self.arrive();
            self.arrival = None;
        }
    }
}
