//! Setting a simulation up (the initial plan, charged in simulated time while the robot stands) and
//! writing its trace at the end.

use std::time::Instant;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use tpp_geom::{Real, World};

use super::trace::{Event, EventKind, Trace};
use super::{names, Charge, Sim, SimConfig, SimError, SimHooks};
use crate::anytime::AnytimeMonitor;
use crate::base::{plan, BasePlan};
use crate::defaults::SIM_MAX_TICK_DISTANCE;
use crate::mission::TaskBook;
use crate::plan::{ActionSequence, PlanMeta};
use crate::planning::Planning;
use crate::sensor::Perception;
use crate::solver::TaskSolver;

/// The longest tick, simulated seconds (the trace's `executed_path` needs a point every 0.1 s).
const MAX_TICK_S: Real = 0.1;
/// Mixed into the run's seed for the laser's noise (so it does not replay the planner's random stream).
const LASER_SEED_SALT: u64 = 0x6c61_7365_725f_6e6f;

/// What the trace needs of the initial plan.
pub(super) struct Initial {
    pub sequence: ActionSequence,
    pub meta: PlanMeta,
}

/// Plans the mission and builds the simulation at the moment the initial plan is ready.
pub(super) fn start<'w>(
    world: &'w World,
    config: &SimConfig,
    solver: &'w TaskSolver,
    hooks: SimHooks<'w>,
) -> Result<(Sim<'w>, Initial), SimError> {
    let BasePlan {
        sequence,
        pairs,
        mut layer,
        meta,
        ..
    } = plan(world, &config.base, solver)?;
    let base = Initial { sequence, meta };
    let monitor = AnytimeMonitor::new(&pairs, &mut layer, world.planner.eta_a);
    let mut sim = fresh(world, config, solver, hooks, (layer, pairs, monitor), &base.sequence);
    let ready = sim.charge.seconds(base.meta.planning_time_s, base.meta.iterations);
    sim.events.push(initial_event(world, &base, ready));
    sim.wait_for_initial_plan(ready);
    sim.exec_offset = ready;
    sim.next_scan = ready;
    sim.next_anytime = ready + config.anytime_period_s;
    sim.exec_start = Instant::now();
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

/// A simulation at `t = 0` with the robot at the start and the initial plan's steps to do.
fn fresh<'w>(
    world: &'w World,
    config: &SimConfig,
    solver: &'w TaskSolver,
    hooks: SimHooks<'w>,
    (layer, pairs, monitor): (crate::base::PathLayer, crate::mission::PairPaths, AnytimeMonitor),
    sequence: &ActionSequence,
) -> Sim<'w> {
    let charge = Charge::for_budget(config.base.budget);
    let start = world.landmark(world.mission.start).at;
    let robot = &world.robot;
    let scan_period = 1.0 / robot.scan_rate;
    let tick = MAX_TICK_S
        .min(SIM_MAX_TICK_DISTANCE.min(0.1) / robot.speed)
        .min(scan_period);
    Sim {
        world,
        config: *config,
        hooks,
        charge,
        // The static map and the robot's map start as the path layer's obstacles, shared until changed.
        perception: Perception::with_statics(world, layer.space.without_field()),
        rng: ChaCha8Rng::seed_from_u64(config.base.seed ^ LASER_SEED_SALT),
        memory: layer.space.without_field(),
        sensed: Vec::new(),
        memory_ids: std::collections::BTreeMap::new(),
        map_version: 0,
        eq3_version: None,
        planner: Planning::new(world, solver, layer, pairs, monitor),
        book: TaskBook::new(world),
        steps: sequence.steps.iter().cloned().collect(),
        pending: None,
        fix: None,
        bridge: None,
        current: None,
        unreachable: sequence.unreachable.clone(),
        sealed: Vec::new(),
        position: start,
        speed_now: 0.0,
        movers: Vec::new(),
        guard: super::guard::Guard::default(),
        mover_block: false,
        tick,
        time: 0.0,
        scan_period,
        next_scan: 0.0,
        expect_local: 0.05,
        expect_global: 0.5,
        arrival: None,
        waiting_since: None,
        wait_growth: None,
        retry_seen: (0, 0),
        next_anytime: 0.0,
        next_retry: 0.0,
        finished: false,
        gave_up: false,
        completed: false,
        interrupted: false,
        end_reason: None,
        collisions: 0,
        stopped_s: 0.0,
        executed: vec![(0.0, start)],
        events: Vec::new(),
        log: hooks.record.then(super::RunLog::default),
        driven_cost: 0.0,
        exec_offset: 0.0,
        exec_start: Instant::now(),
    }
}

impl Sim<'_> {
    /// The exact cost of the driven path so far, each piece against the map of its moment.
    pub(crate) fn executed_cost(&self) -> Real {
        self.driven_cost + 0.0
    }

    /// The trace of the run.
    pub(super) fn trace(&mut self, base: &Initial, wall_time_s: Real) -> Trace {
        let executed: Vec<_> = self.executed.iter().map(|&(_, p)| p).collect();
        let length = tpp_geom::math::polyline_length(&executed);
        let goal_reached = self
            .world
            .mission
            .goal
            .is_none_or(|g| self.position == self.world.landmark(g).at)
            && (self.world.mission.goal.is_some() || self.completed);
        if !self.completed && self.end_reason.is_none() {
            self.end_reason = Some("the plan ended with tasks undone or away from the goal".to_string());
        }
        Trace {
            world: self.world.name.clone(),
            seed: self.config.base.seed,
            task_planner: base.meta.task_planner.clone(),
            task_planner_note: base.meta.task_planner_note.clone(),
            completed: self.completed,
            goal_reached,
            collisions: self.collisions,
            executed_cost: self.executed_cost(),
            // `+ 0.0` turns the -0.0 of an empty sum into 0.0.
            executed_length: length + 0.0,
            mission_duration: self.now(),
            stopped_s: self.stopped_s,
            tasks_done: self.book.done_count(),
            tasks_total: self.book.len(),
            unreachable: names(self.world, &self.unreachable_now()),
            end_reason: if self.completed { None } else { self.end_reason.clone() },
            interrupted: self.interrupted.then_some(true),
            iterations: self.planner.layer.planner.iterations(),
            wall_time_s,
            executed_path: self.executed.iter().map(|&(t, p)| [t, p.x, p.y]).collect(),
            events: std::mem::take(&mut self.events),
        }
    }

    /// The landmarks to list as unreachable: those given up, then those the current plan cannot reach.
    fn unreachable_now(&self) -> Vec<tpp_geom::LandmarkId> {
        let mut out = self.sealed.clone();
        for &id in &self.unreachable {
            if !out.contains(&id) {
                out.push(id);
            }
        }
        out
    }
}
