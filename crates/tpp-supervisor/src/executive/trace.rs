//! The trace of a run: `da-tpp simulate --trace FILE` (`CONTRACTS.md` section 5).
//!
//! Every event has `t` (simulated seconds) and `kind`; the figures that explain it follow, each present only
//! where it means something: `cost_before` / `cost_after` (a cost that leaves the program is exact; `null`
//! stands for infinite), `threshold` (the bound of eq. 2 or eq. 3 that was tested), `latency_s` (wall-clock
//! seconds the supervisor spent on it: a time field, not reproducible), `reaction_s` (simulated seconds from
//! the scan to the robot moving on a valid path again), and names and positions. Under `--iterations`
//! everything but the wall-clock fields (`latency_s`, `wall_time_s`) replays exactly for the same world,
//! flags and seed.

use serde::Serialize;
use tpp_geom::{Point, Real};

/// The kinds of event of section 5.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EventKind {
    /// The base planner's first plan.
    InitialPlan,
    /// A pair's path got cheaper than `(1 - eta_a)` of the cost the last task plan used (eq. 2).
    AnytimeImprovement,
    /// The task planner was called again (after anytime improvements, or in a global re-plan).
    TaskReplan,
    /// A scan changed the robot's map (sensed cells added or cleared).
    ObstacleDetected,
    /// The current path was repaired locally and the robot follows the repair.
    LocalCorrection,
    /// The repair cost more than `(1 + eta_d)` of the remaining original path (eq. 3): the obstruction was
    /// made permanent in every tree and the mission re-planned from the robot's position.
    GlobalReplan,
    /// An action (a move or a task) was completed.
    ActionDone,
    /// A landmark the robot's map shows sealed was given up.
    LandmarkSealed,
    /// The robot ended at the goal (complete or not).
    GoalReached,
}

/// One event of a run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Event {
    /// Simulated time, seconds.
    pub t: Real,
    /// What happened.
    pub kind: EventKind,
    /// For a move or a pair: where it starts.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub from: Option<String>,
    /// For a move or a pair: where it ends.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub to: Option<String>,
    /// For a task: its name; for a move: `move`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub action: Option<String>,
    /// For a task or the goal: the landmark.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub at: Option<String>,
    /// The robot's position, `[x, y]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub position: Option<[Real; 2]>,
    /// For `obstacle_detected`: sensed cells that entered the robot's map.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub added: Option<usize>,
    /// For `obstacle_detected`: sensed cells that left the robot's map.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub removed: Option<usize>,
    /// For `landmark_sealed`: the landmark given up.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub landmark: Option<String>,
    /// For `obstacle_detected`: true when it blocks the path the robot follows.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub blocks_path: Option<bool>,
    /// For `global_replan`: the numbers of the sensed rectangles made permanent (counted in the order they
    /// were sensed; never a true obstacle's index).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub obstacles: Option<Vec<usize>>,
    /// For `task_replan`: `anytime` or `global`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<&'static str>,
    /// The cost before (`null` for infinite).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cost_before: Option<Real>,
    /// The cost after (`null` for infinite).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cost_after: Option<Real>,
    /// The bound that was tested: `(1 - eta_a) c_p` (eq. 2) or `(1 + eta_d) c_p'` (eq. 3).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub threshold: Option<Real>,
    /// For plans: the places visited in order.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub order: Option<Vec<String>>,
    /// For plans: landmarks no path reaches.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub unreachable: Option<Vec<String>>,
    /// For `initial_plan`: the multi-tree iterations it ran.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub iterations: Option<u64>,
    /// Wall-clock seconds spent on it (a time field).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub latency_s: Option<Real>,
    /// For `local_correction` and `global_replan`: simulated seconds from the scan that called for it to
    /// the robot moving on a valid path again (waits included).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reaction_s: Option<Real>,
}

impl Event {
    /// An event of `kind` at `t` with no figures yet.
    pub fn new(t: Real, kind: EventKind) -> Self {
        Self {
            t,
            kind,
            from: None,
            to: None,
            action: None,
            at: None,
            position: None,
            added: None,
            removed: None,
            landmark: None,
            blocks_path: None,
            obstacles: None,
            reason: None,
            cost_before: None,
            cost_after: None,
            threshold: None,
            order: None,
            unreachable: None,
            iterations: None,
            latency_s: None,
            reaction_s: None,
        }
    }

    /// Sets the robot's position.
    pub fn at_position(mut self, q: Point) -> Self {
        self.position = Some([q.x, q.y]);
        self
    }

    /// Sets the costs before and after.
    pub fn costs(mut self, before: Option<Real>, after: Option<Real>) -> Self {
        self.cost_before = before;
        self.cost_after = after;
        self
    }

    /// Sets the latency.
    pub fn latency(mut self, seconds: Real) -> Self {
        self.latency_s = Some(seconds);
        self
    }

    /// Sets `from` and `to`.
    pub fn between(mut self, from: &str, to: &str) -> Self {
        self.from = Some(from.to_string());
        self.to = Some(to.to_string());
        self
    }
}

/// The trace JSON of section 5.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Trace {
    /// World name.
    pub world: String,
    /// Seed used.
    pub seed: u64,
    /// The task planner that produced the initial plan (`native`, `lpg`, `enhsp`, `metric-ff`).
    pub task_planner: String,
    /// Present when the requested task planner failed and the native solver planned instead: why.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub task_planner_note: Option<String>,
    /// True when the robot ended at the goal with every task done, except at landmarks it gave up
    /// (`landmark_sealed`).
    pub completed: bool,
    /// True when the robot ended at the goal (a mission without a goal: when it completed).
    pub goal_reached: bool,
    /// Pieces of motion on which the true robot disc touched the true world at that moment (braking at the
    /// limit aside). Must be 0.
    pub collisions: u64,
    /// Section-1 cost of the path driven, each piece against the robot's map at the moment it was driven.
    /// Infinite (JSON `null`, as for an invalid path in `da-tpp cost`) when a piece was driven while that map
    /// touched the robot's disc: an obstacle first seen within the stopping distance (behind a corner, say),
    /// the robot braking at its limit.
    pub executed_cost: Real,
    /// Length of the path driven, metres.
    pub executed_length: Real,
    /// Simulated seconds from `t = 0` (the start of the initial plan) to the end of the run.
    pub mission_duration: Real,
    /// Simulated seconds the robot stood still waiting (the initial plan, a blocked path).
    pub stopped_s: Real,
    /// Tasks done.
    pub tasks_done: usize,
    /// Tasks in the world.
    pub tasks_total: usize,
    /// Landmarks given up (`landmark_sealed`), then those no path reached when the run ended.
    pub unreachable: Vec<String>,
    /// Why the mission ended incomplete (absent when completed).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub end_reason: Option<String>,
    /// `true` when the run was interrupted (absent otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub interrupted: Option<bool>,
    /// Multi-tree iterations over the whole run.
    pub iterations: u64,
    /// Wall-clock seconds of the whole run (a time field).
    pub wall_time_s: Real,
    /// The driven path: `[t, x, y]` (`[t, x, y, heading]` for a body that turns), consecutive points at
    /// most 0.1 s and 0.1 m apart, stops included (a run of equal positions).
    pub executed_path: Vec<Vec<Real>>,
    /// What happened, in time order.
    pub events: Vec<Event>,
}

impl Trace {
    /// The JSON text, pretty-printed, with a final newline.
    pub fn to_json_string(&self) -> String {
        // Plain strings, numbers and vectors always serialise.
        let mut text = serde_json::to_string_pretty(self).unwrap_or_default();
        text.push('\n');
        text
    }

    /// The events of one kind.
    pub fn events_of(&self, kind: EventKind) -> impl Iterator<Item = &Event> + '_ {
        self.events.iter().filter(move |e| e.kind == kind)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tpp_geom::point;

    #[test]
    fn events_serialise_only_their_figures() {
        let e = Event::new(1.5, EventKind::LocalCorrection)
            .between("a", "b")
            .at_position(point(1.0, 2.0))
            .costs(Some(10.0), Some(f64::INFINITY))
            .latency(0.25);
        let text = serde_json::to_string(&e).unwrap();
        assert_eq!(
            text,
            r#"{"t":1.5,"kind":"local_correction","from":"a","to":"b","position":[1.0,2.0],"cost_before":10.0,"cost_after":null,"latency_s":0.25}"#
        );
    }
}
