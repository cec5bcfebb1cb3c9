//! The executive of the simulator: starting and finishing actions, sensing, watching the path ahead, and the
//! anytime loop's task re-plans (which the robot adopts when its current move ends: it always commits to the
//! first action).

use std::time::Instant;

use tpp_geom::{PlacedShape, Point, Real};

use super::robot::Follower;
use super::trace::{Event, EventKind};
use super::{names, Active, Sim};
use crate::mission::{expand, task_problem, RobotAt};
use crate::plan::{Action, ActionSequence, Move, Place};

impl Sim<'_> {
    /// A new action-motion sequence from `at` with the current pair paths and tasks done (the task problem,
    /// the task planner, closure moves expanded); `None` when any step fails.
    pub(crate) fn plan_from(&self, at: &RobotAt) -> Option<ActionSequence> {
        let problem = task_problem(self.world, &self.pairs, &self.book, at).ok()?;
        let solved = self.solver.solve(&problem, None).ok()?;
        expand(self.world, &solved.plan, &self.pairs, &self.book, at, &self.layer.space).ok()
    }

    /// Starts what comes after the current action: tasks are done at once, then the next move begins. When
    /// the plan is used up the run ends.
    pub(crate) fn start_next_action(&mut self) {
        loop {
            match self.steps.pop_front() {
                None => {
                    self.finish_plan();
                    return;
                }
                Some(Action::Task(task)) => {
                    self.book.mark_done(task.at, task.index);
                    let mut e = Event::new(self.now(), EventKind::ActionDone).at_position(self.position);
                    e.action = Some(task.name.clone());
                    e.at = Some(self.world.landmark(task.at).name.clone());
                    self.events.push(e);
                }
                Some(Action::Move(mv)) => {
                    self.begin_move(mv);
                    return;
                }
            }
        }
    }

    /// Begins a move: from a landmark it takes the pair's current best path when the anytime loop has found a
    /// cheaper one since the plan was made, then checks the path against the robot's map.
    fn begin_move(&mut self, mut mv: Move) {
        if let Place::Landmark(a) = mv.from {
            if let Some(best) = self.layer.pair_path(a.index(), mv.to.index()) {
                let better = Move::scored(mv.from.clone(), mv.to, best.points, &self.layer.space);
                if better.cost < mv.cost {
                    mv = better;
                }
            }
        }
        let follower = Follower::new(mv.path.clone());
        self.followed.push((self.now(), mv.path.clone()));
        self.current = Some(Active {
            mv,
            follower,
            repair: None,
            started_at: self.executed.len().saturating_sub(1),
        });
        self.check_path();
    }

    /// The robot stands on the target of its move: the move is done; a plan made by the anytime loop during
    /// the move replaces the rest of the old one; the next action starts.
    pub(crate) fn arrive(&mut self) {
        let Some(active) = self.current.take() else {
            return;
        };
        // Every path of a move ends on its landmark; snap away any rounding of a repaired path's end.
        let target = self.world.landmark(active.mv.to).at;
        if (self.position - target).norm() <= 1e-9 {
            self.position = target;
        }
        let driven: Vec<Point> = self.executed[active.started_at..].iter().map(|&(_, p)| p).collect();
        let mut e = Event::new(self.now(), EventKind::ActionDone)
            .between(active.mv.from.name(self.world), &self.world.landmark(active.mv.to).name)
            .at_position(self.position)
            .costs(Some(active.mv.cost), Some(self.memory.score_path(&driven).cost));
        e.action = Some("move".to_string());
        self.events.push(e);
        if let Some(plan) = self.pending.take() {
            self.adopt(plan);
        }
        self.start_next_action();
    }

    /// Makes `plan` the plan to follow from now on.
    pub(crate) fn adopt(&mut self, plan: ActionSequence) {
        self.unreachable = plan.unreachable;
        self.steps = plan.steps.into();
    }

    /// Every action is done: the run ends, completed when every task is done (but those at landmarks the
    /// initial plan could not reach) and the robot stands at the goal.
    fn finish_plan(&mut self) {
        self.current = None;
        self.finished = true;
        let goal = self.world.mission.goal;
        let at_goal = goal.is_none_or(|g| self.position == self.world.landmark(g).at);
        let excused = &self.initially_unreachable;
        let tasks_done = self
            .world
            .landmark_ids()
            .all(|id| excused.contains(&id) || self.book.pending_at(id).is_empty());
        self.completed = at_goal && tasks_done;
        if self.completed {
            let first = self.events.first().and_then(|e| e.cost_after);
            let driven: Vec<Point> = self.executed.iter().map(|&(_, p)| p).collect();
            let mut e = Event::new(self.now(), EventKind::GoalReached)
                .at_position(self.position)
                .costs(first, Some(self.memory.score_path(&driven).cost));
            e.at = goal.map(|g| self.world.landmark(g).name.clone());
            self.events.push(e);
        }
    }

    /// Scans from the robot's position; every unknown obstacle a beam hits enters the robot's map whole.
    /// Returns the world indices of the obstacles found now.
    pub(crate) fn sense(&mut self) -> Vec<usize> {
        let started = Instant::now();
        let seen = self.laser.seen_obstacles(&self.truth, self.position);
        let new: Vec<usize> = seen
            .into_iter()
            .map(|id| id.index())
            .filter(|&k| !self.in_memory[k])
            .collect();
        if new.is_empty() {
            return new;
        }
        let ahead = self
            .current
            .as_ref()
            .map(|a| a.follower.remaining())
            .unwrap_or_default();
        let radius = self.world.robot.radius;
        for &k in &new {
            let shape = &self.world.obstacles[k].shape;
            self.memory.add_obstacle(shape);
            self.in_memory[k] = true;
            self.discovered.push(k);
            let placed = PlacedShape::new(shape);
            let blocks = ahead
                .windows(2)
                .any(|w| placed.distance_to_segment(w[0], w[1]) <= radius);
            let mut e = Event::new(self.now(), EventKind::ObstacleDetected)
                .at_position(self.position)
                .latency(started.elapsed().as_secs_f64());
            e.obstacle = Some(k);
            e.blocks_path = Some(blocks);
            self.events.push(e);
        }
        new
    }

    /// When the path ahead is no longer valid in the robot's map, runs the dynamic loop.
    pub(crate) fn check_path(&mut self) {
        let Some(active) = &self.current else {
            return;
        };
        let ahead = active.follower.remaining();
        if ahead.windows(2).all(|w| self.memory.segment_valid(w[0], w[1])) {
            return;
        }
        self.obstruction();
    }

    /// The anytime loop (eq. 2): takes the path layer's improvements, and when one beats its bound re-plans
    /// the tasks from the state after the current move; the new plan waits in `pending` until the move ends.
    pub(crate) fn anytime_look(&mut self) {
        let Some(active) = &self.current else {
            return;
        };
        let target = active.mv.to;
        let started = Instant::now();
        let triggers = self.monitor.look(&mut self.layer, &mut self.pairs);
        let look = started.elapsed().as_secs_f64();
        if triggers.is_empty() {
            return;
        }
        for t in &triggers {
            let mut e = Event::new(self.now(), EventKind::AnytimeImprovement)
                .between(&self.world.landmarks[t.a].name, &self.world.landmarks[t.b].name)
                .costs(Some(t.reference), Some(t.cost))
                .latency(look);
            e.threshold = Some(t.bound);
            self.events.push(e);
        }
        let started = Instant::now();
        let at = RobotAt::Landmark(target);
        let Some(plan) = self.plan_from(&at) else {
            return;
        };
        self.monitor.reset(&self.pairs, &mut self.layer);
        let before: Real = self
            .steps
            .iter()
            .map(|s| if let Action::Move(m) = s { m.cost } else { 0.0 })
            .sum();
        let mut e = Event::new(self.now(), EventKind::TaskReplan)
            .at_position(self.position)
            .costs(Some(before), Some(plan.total_cost()))
            .latency(started.elapsed().as_secs_f64());
        e.reason = Some("anytime");
        e.order = Some(plan.order_names(self.world, &Place::Landmark(target)));
        e.unreachable = Some(names(self.world, &plan.unreachable));
        self.events.push(e);
        self.pending = Some(plan);
    }
}
