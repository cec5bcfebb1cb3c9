//! Setting the executive up (the initial plan, charged in robot time while the robot stands) and writing its
//! trace at the end.

use std::collections::VecDeque;

use tpp_geom::{Real, Space, World};

use super::record::Recorder;
use super::state::{BodyState, Clock, Fixes, RobotMap, Status, Tasks, Waiting};
use super::trace::{Event, EventKind, Trace};
use super::{names, Charge, ExecConfig, Executive};
use crate::anytime::AnytimeMonitor;
use crate::base::{plan, BaseError, BasePlan};
use crate::defaults::SIM_MAX_TICK_DISTANCE;
use crate::mission::TaskBook;
use crate::plan::{ActionSequence, PlanMeta};
use crate::planning::Planning;
use crate::sensor::Mapper;
use crate::solver::TaskSolver;

/// The longest tick, simulated seconds (the trace's `executed_path` needs a point every 0.1 s).
const MAX_TICK_S: Real = 0.1;
/// What the trace needs of the initial plan.
#[derive(Clone, Debug)]
pub struct Initial {
    /// The initial plan.
    pub sequence: ActionSequence,
    /// How it was made.
    pub meta: PlanMeta,
}

/// Plans the mission and builds the executive at the moment the initial plan is ready (the robot stood at
/// the start meanwhile). `should_stop` is asked once per tick; `record` keeps a [`super::log::RunLog`].
///
/// # Errors
/// [`BaseError`] when the initial plan cannot be made at all.
pub fn start<'w>(
    world: &'w World,
    config: &ExecConfig,
    solver: &'w TaskSolver,
    should_stop: Option<&'w dyn Fn() -> bool>,
    record: bool,
) -> Result<(Executive<'w>, Initial), BaseError> {
    let BasePlan {
        sequence,
        pairs,
        mut layer,
        meta,
        ..
    } = plan(world, &config.base, solver)?;
    let base = Initial { sequence, meta };
    let monitor = AnytimeMonitor::new(&pairs, &mut layer, world.planner.eta_a);
    let mut sim = fresh(world, config, solver, (layer, pairs, monitor), &base.sequence);
    sim.should_stop = should_stop;
    sim.rec = Recorder::new(sim.body.position, record);
    let ready = sim.charge.seconds(base.meta.planning_time_s, base.meta.iterations);
    sim.rec.event(initial_event(world, &base, ready));
    sim.wait_for_initial_plan(ready);
    sim.clock.exec_offset = ready;
    sim.clock.next_anytime = ready + config.anytime_period_s;
    Ok((sim, base))
}

/// The `initial_plan` event, at the moment the plan is ready.
fn initial_event(world: &World, base: &Initial, ready: Real) -> Event {
    let start = world.landmark(world.mission.start).at;
    let mut first = Event::new(ready, EventKind::InitialPlan)
        .at_position(start)
        .costs(None, Some(base.sequence.total_cost()))
        .latency(base.meta.planning_time_s);
    first.order = Some(
        base.sequence
            .order_names(world, &crate::plan::Place::Landmark(world.mission.start)),
    );
    first.unreachable = Some(names(world, &base.sequence.unreachable));
    first.iterations = Some(base.meta.iterations);
    first
}

/// The robot's heading at the start: `mission.start_heading`, or for a body that turns the direction of the
/// first path of the plan (0 for a point body, whose heading means nothing).
fn start_heading(world: &World, sequence: &ActionSequence) -> Real {
    if let Some(h) = world.mission.start_heading {
        return h;
    }
    if world.robot.kinematics == tpp_geom::Kinematics::Point {
        return 0.0;
    }
    sequence
        .moves()
        .flat_map(|m| m.path.windows(2))
        .find(|w| w[0] != w[1])
        .map_or(0.0, |w| (w[1].y - w[0].y).atan2(w[1].x - w[0].x))
}

/// The executive at `t = 0` with the robot at the start and the initial plan's steps to do.
fn fresh<'w>(
    world: &'w World,
    config: &ExecConfig,
    solver: &'w TaskSolver,
    (layer, pairs, monitor): (crate::base::PathLayer, crate::mission::PairPaths, AnytimeMonitor),
    sequence: &ActionSequence,
) -> Executive<'w> {
    let start = world.landmark(world.mission.start).at;
    let robot = &world.robot;
    let scan_period = 1.0 / robot.scan_rate;
    let tick = MAX_TICK_S
        .min(SIM_MAX_TICK_DISTANCE.min(0.1) / robot.speed)
        .min(scan_period);
    // The static map and the robot's map start as the path layer's obstacles, shared until changed.
    let statics: Space = layer.space.without_field();
    Executive {
        world,
        config: *config,
        charge: Charge::for_budget(config.base.budget),
        should_stop: None,
        map: RobotMap {
            mapper: Mapper::new(world, statics.clone()),
            memory: statics,
            sensed: Vec::new(),
            memory_ids: Default::default(),
            version: 0,
            eq3_version: None,
            movers: Vec::new(),
            mover_block: false,
            beams: Default::default(),
        },
        planner: Planning::new(world, solver, layer, pairs, monitor),
        tasks: Tasks {
            book: TaskBook::new(world),
            steps: sequence.steps.iter().cloned().collect::<VecDeque<_>>(),
            pending: None,
            bridge: None,
            current: None,
            unreachable: sequence.unreachable.clone(),
            sealed: Vec::new(),
        },
        fixes: Fixes {
            fix: None,
            expect_local: 0.05,
            expect_global: 0.5,
        },
        guard: super::guard::Guard::default(),
        waiting: Waiting::default(),
        clock: Clock {
            tick,
            time: 0.0,
            scan_period,
            next_anytime: 0.0,
            exec_offset: 0.0,
            arrival: None,
        },
        body: BodyState {
            position: start,
            heading: start_heading(world, sequence),
            speed: 0.0,
        },
        steering: None,
        status: Status::default(),
        rec: Recorder::new(start, false),
    }
}

impl Executive<'_> {
    /// The exact cost of the driven path so far, each piece against the map of its moment.
    pub(crate) fn executed_cost(&self) -> Real {
        self.rec.driven_cost + 0.0
    }

    /// The trace of the run, with `collisions` as the robot's side counted them (0 where nobody knows the
    /// true world) and `wall_time_s` the run's wall time.
    pub fn trace(&mut self, base: &Initial, collisions: u64, wall_time_s: Real) -> Trace {
        let executed: Vec<_> = self.rec.executed.iter().map(|&(_, p)| p).collect();
        let length = tpp_geom::math::polyline_length(&executed);
        let goal_reached = self
            .world
            .mission
            .goal
            .is_none_or(|g| self.stands_at(self.world.landmark(g).at))
            && (self.world.mission.goal.is_some() || self.status.completed);
        if !self.status.completed && self.status.end_reason.is_none() {
            self.status.end_reason = Some("the plan ended with tasks undone or away from the goal".to_string());
        }
        Trace {
            world: self.world.name.clone(),
            seed: self.config.base.seed,
            task_planner: base.meta.task_planner.clone(),
            task_planner_note: base.meta.task_planner_note.clone(),
            completed: self.status.completed,
            goal_reached,
            collisions,
            executed_cost: self.executed_cost(),
            // `+ 0.0` turns the -0.0 of an empty sum into 0.0.
            executed_length: length + 0.0,
            mission_duration: self.now(),
            stopped_s: self.rec.stopped_s,
            tasks_done: self.tasks.book.done_count(),
            tasks_total: self.tasks.book.len(),
            unreachable: names(self.world, &self.unreachable_now()),
            end_reason: if self.status.completed {
                None
            } else {
                self.status.end_reason.clone()
            },
            interrupted: self.status.interrupted.then_some(true),
            iterations: self.planner.layer.planner.iterations(),
            wall_time_s,
            executed_path: self.rec.rows(),
            events: std::mem::take(&mut self.rec.events),
        }
    }

    /// Where the executive believes the robot is.
    pub fn position(&self) -> tpp_geom::Point {
        self.body.position
    }

    /// Which way it believes the robot faces, radians.
    pub fn heading(&self) -> Real {
        self.body.heading
    }

    /// The static map (the known obstacles), shared with the path layer.
    pub fn static_map(&self) -> &Space {
        self.map.mapper.statics()
    }

    /// The driven path's points.
    pub fn driven_points(&self) -> Vec<tpp_geom::Point> {
        self.rec.executed.iter().map(|&(_, p)| p).collect()
    }

    /// The recording for replays, when one was asked for (taken out).
    pub fn take_log(&mut self) -> Option<super::log::RunLog> {
        self.rec.log.take()
    }

    /// The sensed cells on the robot's map now, as merged rect shapes.
    pub fn sensed_shapes(&self) -> Vec<tpp_geom::Shape> {
        self.map.mapper.sensed_shapes()
    }

    /// The landmarks to list as unreachable: those given up, then those the current plan cannot reach.
    fn unreachable_now(&self) -> Vec<tpp_geom::LandmarkId> {
        let mut out = self.tasks.sealed.clone();
        for &id in &self.tasks.unreachable {
            if !out.contains(&id) {
                out.push(id);
            }
        }
        out
    }
}
