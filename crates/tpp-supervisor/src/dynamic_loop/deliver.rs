//! Results of the dynamic loop arriving in simulated time: a pending local correction or global re-plan is
//! delivered when its charge has passed, checked against the map of that moment, and handed to the robot.

use tpp_geom::{Point, Real};

use super::{needs_global_replan, splice};
use crate::executive::motion::blocked_at;
use crate::executive::path::Follower;
use crate::executive::trace::{Event, EventKind};
use crate::executive::{names, Executive};
use crate::plan::{Action, ActionSequence};

/// A correction or re-plan being computed: what it found and when it reaches the robot.
#[derive(Clone, Debug)]
pub(crate) struct PendingFix {
    /// Simulated time of delivery.
    pub ready_at: Real,
    /// The scan that called for it.
    pub scan_t: Real,
    /// Wall-clock seconds spent on it since that scan.
    pub wall_s: Real,
    /// What it is.
    pub kind: FixKind,
}

/// The two kinds of result.
#[derive(Clone, Debug)]
pub(crate) enum FixKind {
    /// A local correction from the hold to the move's goal (`None`: no path in `T_new`).
    Local {
        path: Option<Vec<Point>>,
        c_prime: Real,
        c_corr: Real,
        threshold: Real,
        /// Wall seconds and units of the exact scoring of `c_prime` and `c_corr` (after the hand-over; added
        /// to the charge of a global re-plan that eq. 3 starts).
        scoring: (Real, u64),
    },
    /// A global re-plan from the hold (`None`: the task planner found nothing).
    Global {
        plan: Option<ActionSequence>,
        order: Option<Vec<String>>,
        c_before: Real,
        made_permanent: Vec<usize>,
        solve_wall: Real,
    },
}

impl Executive<'_> {
    /// Delivers the pending result when its time has come.
    pub(crate) fn deliver_due(&mut self) {
        while self.fixes.fix.as_ref().is_some_and(|f| f.ready_at <= self.now() + 1e-9) {
            let Some(fix) = self.fixes.fix.take() else {
                return;
            };
            match fix.kind {
                FixKind::Local {
                    path,
                    c_prime,
                    c_corr,
                    threshold,
                    scoring,
                } => self.deliver_local(fix.scan_t, fix.wall_s, path, (c_prime, c_corr, threshold), scoring),
                FixKind::Global {
                    plan,
                    order,
                    c_before,
                    made_permanent,
                    solve_wall,
                } => self.deliver_global(
                    fix.scan_t,
                    fix.wall_s,
                    plan,
                    order,
                    (c_before, made_permanent, solve_wall),
                ),
            }
        }
    }

    /// The robot's way to its hold (its position alone without a move).
    fn bridge_now(&self) -> Vec<Point> {
        self.path_ahead()
    }

    /// A local correction arrives: the robot follows it at once when it is valid in today's map, then eq.
    /// (3) decides on a global re-plan (only on a map newer than the last firing).
    fn deliver_local(
        &mut self,
        scan_t: Real,
        wall: Real,
        path: Option<Vec<Point>>,
        costs: (Real, Real, Real),
        scoring: (Real, u64),
    ) {
        let (c_prime, c_corr, threshold) = costs;
        let Some(active) = self.tasks.current.as_ref() else {
            return;
        };
        let from_name = active.mv.from.name(self.world).to_string();
        let to_name = self.world.landmark(active.mv.to).name.clone();
        let goal = active.mv.to;
        let full = path.as_ref().map(|p| splice(&self.bridge_now(), p));
        let valid = full
            .as_ref()
            .is_some_and(|f| f.len() >= 2 && blocked_at(f, &self.map.memory).is_none());
        if path.is_some() && !valid {
            // The map changed while it was computed: correct again from the new hold.
            self.start_local(scan_t);
            return;
        }
        let now = self.now();
        let mut e = Event::new(now, EventKind::LocalCorrection)
            .between(&from_name, &to_name)
            .at_position(self.body.position)
            .costs(Some(c_prime), Some(c_corr))
            .latency(wall);
        e.threshold = Some(threshold);
        e.reaction_s = valid.then_some(now - scan_t);
        self.rec.event(e);
        self.fixes.expect_local = 0.5 * self.fixes.expect_local + 0.5 * (now - scan_t);
        if let (Some(full), Some(active)) = (full.filter(|_| valid), self.tasks.current.as_mut()) {
            active.follower = Follower::new(full.clone());
            active.given = full;
            active.held = false;
            self.log_path();
        }
        let eta_d = self.world.planner.eta_d;
        if needs_global_replan(c_corr, c_prime, eta_d) && self.map.eq3_version != Some(self.map.version) {
            self.map.eq3_version = Some(self.map.version);
            self.start_global(scan_t, c_corr, path.map(|p| (goal, p)), wall + scoring.0);
            // The eq. (3) test waited for the exact scoring.
            let delay = self.charge.seconds(scoring.0, scoring.1);
            if let Some(fix) = self.fixes.fix.as_mut() {
                fix.ready_at += delay;
            }
        } else if !valid {
            self.start_waiting();
        }
    }

    /// A global re-plan arrives: the robot switches to the new plan (its way to the hold first), even
    /// mid-move.
    fn deliver_global(
        &mut self,
        scan_t: Real,
        wall: Real,
        plan: Option<ActionSequence>,
        order: Option<Vec<String>>,
        facts: (Real, Vec<usize>, Real),
    ) {
        let (c_before, made_permanent, solve_wall) = facts;
        let now = self.now();
        let after = plan.as_ref().map_or(Real::INFINITY, |p| p.total_cost());
        let mut e = Event::new(now, EventKind::GlobalReplan)
            .at_position(self.body.position)
            .costs(Some(c_before), Some(after))
            .latency(wall);
        e.obstacles = Some(made_permanent);
        e.reaction_s = plan.is_some().then_some(now - scan_t);
        self.rec.event(e);
        self.fixes.expect_global = 0.5 * self.fixes.expect_global + 0.5 * (now - scan_t);
        let Some(plan) = plan else {
            self.start_waiting();
            return;
        };
        let mut e = Event::new(now, EventKind::TaskReplan)
            .at_position(self.body.position)
            .costs(Some(c_before), Some(after))
            .latency(solve_wall);
        e.reason = Some("global");
        e.order = order;
        e.unreachable = Some(names(self.world, &plan.unreachable));
        self.rec.event(e);
        self.tasks.bridge = self.tasks.current.as_ref().map(|_| self.bridge_now());
        self.tasks.pending = None;
        self.tasks.current = None;
        // The wait for a way forward ends when nothing is lost or the plan has tasks to do: a landmark not
        // yet connected does not count the minutes while the robot drives to the others (it did, and the
        // wait limit gave up the whole mission part-way).
        let lost = self.loses_work(&plan.unreachable);
        let serves = plan.steps.iter().any(|s| matches!(s, Action::Task(_)));
        self.adopt(plan);
        if !lost || serves {
            self.waiting.since = None;
        }
        self.start_next_action();
    }

    /// Starts waiting (or goes on waiting) for a way forward.
    pub(crate) fn start_waiting(&mut self) {
        if self.waiting.since.is_none() {
            self.waiting.since = Some(self.now());
            self.waiting.next_retry = self.now() + crate::defaults::SIM_RETRY_PERIOD_S;
        }
    }

    /// True when `unreachable` holds a landmark with tasks still to do, or the goal.
    pub(crate) fn loses_work(&self, unreachable: &[tpp_geom::LandmarkId]) -> bool {
        unreachable
            .iter()
            .any(|&id| !self.tasks.book.pending_at(id).is_empty() || Some(id) == self.world.mission.goal)
    }

    /// Records the followed path in the run log.
    pub(crate) fn log_path(&mut self) {
        let t = self.now();
        if let (Some(log), Some(a)) = (self.rec.log.as_mut(), self.tasks.current.as_ref()) {
            log.path(t, &a.follower.remaining());
        }
    }
}
