//! The budget of a plan ([`PlanBudget`]: iterations or a wall-clock deadline), the [`Deadline`] it sets,
//! and the shares of a deadline that each phase of the base planner may use (see the parent module).

use std::time::{Duration, Instant};

use tpp_geom::{Real, Termination};

/// Share of a wall-clock budget the seal proof may use at most.
pub const SEAL_SHARE: Real = 0.1;

/// Share of a wall-clock budget after which the trees stop growing.
pub const GROW_SHARE: Real = 0.55;

/// Share of a wall-clock budget up to which the trees keep growing past [`GROW_SHARE`] while the required
/// landmarks are not yet connected (post-processing then has less time, but there is something to plan).
pub const LATE_GROW_SHARE: Real = 0.7;

/// Seconds of a wall-clock budget kept for task planning and post-processing per required landmark (each
/// adds about one pair to post-process): growth, late growth included, ends this far before [`POST_SHARE`].
/// On a 300 m structured world with 100 landmarks (2 cores, loaded) post-processing the 100 pairs of the
/// order took 0.28 s and the first solve 0.09 s of a 2 s budget; late growth until [`LATE_GROW_SHARE`] left
/// 0.36 s, and the pairs whose post-processing was cut off, left as raw tree paths, cost many times more.
pub const POST_RESERVE_PER_LANDMARK_S: Real = 0.006;

/// Most share of a wall-clock budget kept for task planning and post-processing (see
/// [`POST_RESERVE_PER_LANDMARK_S`]).
pub const POST_RESERVE_MAX: Real = 0.4;

/// The shares after which growth stops, and late growth (while the required landmarks are not connected)
/// stops, for `required` landmarks and a budget of `budget_s` seconds: [`GROW_SHARE`] and
/// [`LATE_GROW_SHARE`], each at most [`POST_SHARE`] less the reserve of [`POST_RESERVE_PER_LANDMARK_S`].
pub fn growth_shares(required: usize, budget_s: Real) -> (Real, Real) {
    let reserve = required as Real * POST_RESERVE_PER_LANDMARK_S / budget_s.max(Real::MIN_POSITIVE);
    let end = POST_SHARE - reserve.min(POST_RESERVE_MAX);
    (GROW_SHARE.min(end), LATE_GROW_SHARE.min(end))
}

/// Milliseconds between two looks at the connectivity while growing past [`GROW_SHARE`].
pub const LATE_CHECK_MS: u64 = 10;

/// Share of a wall-clock budget after which post-processing and task re-planning stop. At 0.75 a 300 m
/// structured world with 100 landmarks was cut short at `plan --time 2` (cost 12,300 against 9,400 for the
/// same iterations without a clock); at 0.9 it finishes (9,500) and the run answers after 1.8 s.
pub const POST_SHARE: Real = 0.9;

/// Share of a wall-clock budget after which the task planner no longer runs again on exactly scored raw
/// paths (the parent module's `settle`: the order used pairs whose post-processing the deadline cut off).
pub const SETTLE_SHARE: Real = 0.95;

/// Times the task planner runs again at most on exactly scored raw paths.
pub const SETTLE_ROUNDS: usize = 4;

/// Times a wall-clock plan grows into time left before [`POST_SHARE`] and plans again at most.
pub const SPARE_ROUNDS: usize = 2;

/// Time kept for planning again after growing into spare time, in times what the last planning took.
pub const SPARE_MARGIN: Real = 1.2;

/// Rounds of task planning and post-processing of the pairs its order uses.
pub const POST_ROUNDS: usize = 4;

/// Share of a wall-clock budget the first solve of the task planner may use at most: it sees only the raw
/// search costs, and its order only picks the pairs to post-process (on 100 landmarks its full run took
/// 0.3 s of a 2 s budget, which post-processing then lacked).
pub const FIRST_SOLVE_SHARE: Real = 0.05;

/// Milliseconds the task planner always gets, even when post-processing used its share.
pub const TASK_MIN_MS: u64 = 20;

/// Seconds a wall-clock run grows once a required landmark is proven sealed (the plan cannot be feasible).
pub const SEALED_GROWTH_S: Real = 0.05;

/// Cells one flood of the seal proof may visit.
pub const SEAL_CELL_CAP: usize = 400_000;

/// How long the path layer grows before the first plan.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PlanBudget {
    /// This many multi-tree iterations (reproducible).
    Iterations(u64),
    /// This much wall-clock time (not reproducible): a deadline for the whole run.
    WallClock(Duration),
}

impl PlanBudget {
    /// The deadline `--time secs` sets: `secs` of wall time. `secs` must be finite and > 0 (the command
    /// line checks it); anything else counts as 0.
    pub fn from_secs(secs: Real) -> Self {
        let secs = if secs.is_finite() && secs > 0.0 { secs } else { 0.0 };
        PlanBudget::WallClock(Duration::try_from_secs_f64(secs).unwrap_or(Duration::ZERO))
    }

    /// The workspace's [`Termination`] for growth under this budget: exactly `n` iterations, or the wall-clock
    /// budget, ending at `until` when that is given (a share of the run's [`Deadline`]).
    pub fn termination(&self, until: Option<Instant>) -> Termination {
        match (*self, until) {
            (PlanBudget::Iterations(n), _) => Termination::iterations(n),
            (PlanBudget::WallClock(_), Some(end)) => Termination::at(end),
            (PlanBudget::WallClock(d), None) => Termination::with_time_limit(d),
        }
    }
}

/// A budget with the instant its clock started (the start of the command).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Deadline {
    /// When the run started.
    pub started: Instant,
    /// The budget.
    pub budget: PlanBudget,
}

impl Deadline {
    /// `budget` counted from `started`.
    pub fn new(started: Instant, budget: PlanBudget) -> Self {
        Self { started, budget }
    }

    /// The instant `share` of a wall-clock budget has passed; `None` for an iteration budget.
    pub fn at(&self, share: Real) -> Option<Instant> {
        self.after(self.started, share)
    }

    /// The instant `share` of a wall-clock budget after `from`; `None` for an iteration budget.
    pub fn after(&self, from: Instant, share: Real) -> Option<Instant> {
        match self.budget {
            PlanBudget::Iterations(_) => None,
            PlanBudget::WallClock(d) => Some(from + d.mul_f64(share.clamp(0.0, 1.0))),
        }
    }

    /// What is left of this deadline from `now` on, as a deadline of its own: its shares split the time
    /// that loading the map and building its clearance field left (a deadline already past stays past).
    /// An iteration budget is unchanged.
    pub fn rest_from(&self, now: Instant) -> Self {
        match self.budget {
            PlanBudget::Iterations(_) => *self,
            PlanBudget::WallClock(d) => Self {
                started: now,
                budget: PlanBudget::WallClock((self.started + d).saturating_duration_since(now)),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn budgets_from_seconds() {
        assert_eq!(
            PlanBudget::from_secs(2.0),
            PlanBudget::WallClock(Duration::from_secs(2))
        );
        assert_eq!(PlanBudget::from_secs(f64::NAN), PlanBudget::WallClock(Duration::ZERO));
        let t0 = Instant::now();
        let d = Deadline::new(t0, PlanBudget::from_secs(2.0));
        assert_eq!(d.at(0.5), Some(t0 + Duration::from_secs(1)));
        assert_eq!(Deadline::new(t0, PlanBudget::Iterations(5)).at(0.5), None);
    }

    #[test]
    fn many_landmarks_keep_time_for_post_processing() {
        assert_eq!(growth_shares(5, 2.0), (GROW_SHARE, LATE_GROW_SHARE));
        let (grow, late) = growth_shares(100, 2.0);
        assert!(grow <= GROW_SHARE && late < LATE_GROW_SHARE, "{grow} {late}");
        let (grow, late) = growth_shares(200, 2.0);
        assert!(grow < GROW_SHARE && late <= grow, "{grow} {late}");
        assert_eq!(growth_shares(100, 20.0), (GROW_SHARE, LATE_GROW_SHARE));
        assert_eq!(growth_shares(100_000, 2.0), growth_shares(1_000_000, 2.0));
        assert!(POST_SHARE - growth_shares(100_000, 2.0).1 <= POST_RESERVE_MAX + 1e-12);
    }

    #[test]
    fn the_rest_of_a_deadline_is_split_anew() {
        let t0 = Instant::now();
        let d = Deadline::new(t0, PlanBudget::from_secs(2.0));
        let rest = d.rest_from(t0 + Duration::from_millis(500));
        assert_eq!(rest.at(0.0), Some(t0 + Duration::from_millis(500)));
        assert_eq!(rest.at(1.0), d.at(1.0));
        assert_eq!(rest.at(0.5), Some(t0 + Duration::from_millis(1250)));
        let late = d.rest_from(t0 + Duration::from_secs(3));
        assert_eq!(late.at(0.5), Some(t0 + Duration::from_secs(3)));
        let fixed = Deadline::new(t0, PlanBudget::Iterations(5));
        assert_eq!(fixed.rest_from(t0 + Duration::from_secs(1)), fixed);
    }
}
