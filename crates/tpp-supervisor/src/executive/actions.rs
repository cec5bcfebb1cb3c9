//! The executive of the simulator: starting and finishing actions, sensing, watching the path ahead, and the
//! anytime loop's task re-plans (which the robot adopts when its current move ends: it always commits to the
//! first action).

use std::time::Instant;

use tpp_geom::{LandmarkId, Point, Real};

use super::path::Follower;
use super::trace::{Event, EventKind};
use super::{names, Active, Executive};
use crate::dynamic_loop::LocalRepair;
use crate::mission::RobotAt;
use crate::plan::{Action, ActionSequence, Move, Place};

impl Executive<'_> {
    /// A new action-motion sequence from `at` with the current pair paths and tasks done (the task problem,
    /// the task planner, closure moves expanded); `None` when any step fails.
    pub(crate) fn plan_from(&self, at: &RobotAt) -> Option<ActionSequence> {
        self.planner.plan_from(&self.tasks.book, at)
    }

    /// Starts what comes after the current action: tasks are done at once, then the next move begins. When
    /// the plan is used up the run ends.
    pub(crate) fn start_next_action(&mut self) {
        loop {
            match self.tasks.steps.pop_front() {
                None => {
                    self.finish_plan();
                    return;
                }
                Some(Action::Task(task)) => {
                    self.tasks.book.mark_done(task.at, task.index);
                    let mut e = Event::new(self.now(), EventKind::ActionDone).at_position(self.body.position);
                    e.action = Some(task.name.clone());
                    e.at = Some(self.world.landmark(task.at).name.clone());
                    self.rec.event(e);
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
            // Space the scans freed since the last global re-plan goes back into the trees first.
            self.release_freed_space(self.body.position);
            if let Some(best) = self.planner.layer.pair_path(a.index(), mv.to.index()) {
                let better = Move::scored(mv.from.clone(), mv.to, best.points, &self.planner.layer.space);
                if better.cost < mv.cost {
                    mv = better;
                }
            }
        }
        let path = match self.tasks.bridge.take() {
            Some(bridge) => crate::dynamic_loop::splice(&bridge, &mv.path),
            None => mv.path.clone(),
        };
        // `T_new` is prepared now, in the background budget, so that a correction is only the repair.
        let from = match &mv.from {
            Place::Landmark(a) => Some(a.index()),
            Place::Temporary { .. } => None,
        };
        let repair = LocalRepair::new(&self.planner.layer, from, mv.to.index());
        self.tasks.current = Some(Active {
            mv,
            follower: Follower::new(path.clone()),
            given: path,
            held: false,
            repair,
            started_at: self.rec.executed.len().saturating_sub(1),
        });
        self.log_path();
        self.check_path();
    }

    /// The robot stands on the target of its move: the move is done; a plan made by the anytime loop during
    /// the move replaces the rest of the old one; the next action starts.
    pub(crate) fn arrive(&mut self) {
        let Some(active) = self.tasks.current.take() else {
            return;
        };
        // Every path of a move ends on its landmark; snap away any rounding of a repaired path's end.
        let target = self.world.landmark(active.mv.to).at;
        if self.steering.is_none() && (self.body.position - target).norm() <= 1e-9 {
            self.body.position = target;
        }
        let driven: Vec<Point> = self.rec.executed[active.started_at..].iter().map(|&(_, p)| p).collect();
        let mut e = Event::new(self.now(), EventKind::ActionDone)
            .between(active.mv.from.name(self.world), &self.world.landmark(active.mv.to).name)
            .at_position(self.body.position)
            .costs(Some(active.mv.cost), Some(self.map.memory.score_path(&driven).cost));
        e.action = Some("move".to_string());
        self.rec.event(e);
        if let Some(plan) = self.tasks.pending.take() {
            self.adopt(plan);
        }
        self.start_next_action();
    }

    /// Makes `plan` the plan to follow from now on.
    pub(crate) fn adopt(&mut self, plan: ActionSequence) {
        self.tasks.unreachable = plan.unreachable;
        self.tasks.steps = plan.steps.into();
    }

    /// Every action is done. Landmarks with tasks left (or the goal, when the robot is not there) that the
    /// robot's map shows sealed are given up (`landmark_sealed`); the run ends completed when nothing else
    /// is left, and otherwise the robot waits for the trees to connect what is left (see
    /// [`Sim::give_up`]).
    fn finish_plan(&mut self) {
        self.tasks.current = None;
        self.seal_what_is_sealed();
        let left = self.work_left();
        if left.is_empty() {
            self.status.finished = true;
            self.status.completed = true;
            self.goal_event();
        } else if self.waiting.gave_up {
            self.status.finished = true;
            self.status.end_reason = Some(format!(
                "no path found to {} within the wait limit",
                names(self.world, &left).join(", ")
            ));
            self.goal_event();
        } else {
            self.start_waiting();
        }
    }

    /// The landmarks with tasks left, then the goal when the robot is not there, leaving out those given up.
    pub(crate) fn work_left(&self) -> Vec<LandmarkId> {
        let mut left: Vec<LandmarkId> = self
            .world
            .landmark_ids()
            .filter(|&id| !self.tasks.book.pending_at(id).is_empty() && !self.tasks.sealed.contains(&id))
            .collect();
        if let Some(g) = self.world.mission.goal {
            if !self.stands_at(self.world.landmark(g).at) && !left.contains(&g) {
                left.push(g);
            }
        }
        left
    }

    /// True when the robot's map leaves a way open from where it stands to some landmark with work left
    /// (none is proven sealed off, [`super::seal::sealed_off`]).
    pub(crate) fn way_left_open(&self) -> bool {
        self.work_left()
            .into_iter()
            .any(|id| !super::seal::sealed_off(&self.map.memory, self.body.position, self.world.landmark(id).at))
    }

    /// Gives up, once each, the landmarks with work left that the robot's map shows sealed from where it
    /// stands ([`super::seal::sealed_off`]); the goal is never excused.
    fn seal_what_is_sealed(&mut self) {
        let goal = self.world.mission.goal;
        for id in self.work_left() {
            if Some(id) == goal || self.tasks.sealed.contains(&id) {
                continue;
            }
            if super::seal::sealed_off(&self.map.memory, self.body.position, self.world.landmark(id).at) {
                self.tasks.sealed.push(id);
                let mut e = Event::new(self.now(), EventKind::LandmarkSealed).at_position(self.body.position);
                e.landmark = Some(self.world.landmark(id).name.clone());
                self.rec.event(e);
            }
        }
    }

    /// The wait limit passed: the run ends with what is done.
    pub(crate) fn give_up(&mut self) {
        self.waiting.gave_up = true;
        self.tasks.current = None;
        self.tasks.steps.clear();
        self.finish_plan();
    }

    /// When the path ahead is no longer valid in the robot's map, runs the dynamic loop.
    pub(crate) fn check_path(&mut self) {
        let ahead = self.path_ahead();
        if ahead.len() >= 2 && super::motion::blocked_at(&ahead, &self.map.memory).is_some() {
            self.obstructed(self.now());
        }
    }

    /// The anytime loop (eq. 2): takes the path layer's improvements, and when one beats its bound re-plans
    /// the tasks from the state after the current move; the new plan waits in `pending` until the move ends.
    pub(crate) fn anytime_look(&mut self) {
        let Some(active) = &self.tasks.current else {
            return;
        };
        let target = active.mv.to;
        let started = Instant::now();
        let triggers = self.planner.look();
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
            self.rec.event(e);
        }
        let started = Instant::now();
        let at = RobotAt::Landmark(target);
        let Some(plan) = self.plan_from(&at) else {
            return;
        };
        self.planner.reset_monitor();
        let before: Real = self
            .tasks
            .steps
            .iter()
            .map(|s| if let Action::Move(m) = s { m.cost } else { 0.0 })
            .sum();
        let mut e = Event::new(self.now(), EventKind::TaskReplan)
            .at_position(self.body.position)
            .costs(Some(before), Some(plan.total_cost()))
            .latency(started.elapsed().as_secs_f64());
        e.reason = Some("anytime");
        e.order = Some(plan.order_names(self.world, &Place::Landmark(target)));
        e.unreachable = Some(names(self.world, &plan.unreachable));
        self.rec.event(e);
        self.tasks.pending = Some(plan);
    }
}
