//! # tpp-termination
//!
//! [`Termination`]: when a planner or a solver must stop, the one type every layer of DA-TPP carries (the
//! role of OMPL's `PlannerTerminationCondition`). It sits at the bottom of the crate ladder, below
//! `tpp-geom` (which re-exports it), so that `tpp-task`, which depends on no geometry crate, carries the same
//! type.
//!
//! Two ways make one, and they combine:
//! - an **iteration budget**, [`Termination::iterations`]: exactly `n` iterations, reproducible (the same
//!   seed gives the same result on any machine);
//! - a **wall-clock deadline**, [`Termination::with_time_limit`] (from now) or [`Termination::at`] (an
//!   instant): not reproducible, a cap on time.
//!
//! A loop that counts its iterations runs through [`Termination::run`] or asks [`Termination::reached`]; a
//! solver that stops on its own iteration limits asks only [`Termination::is_exhausted`] (the clock). This
//! crate is the one place outside process control that reads the clock for a stop.
//!
//! ```
//! use std::time::Duration;
//! use tpp_termination::Termination;
//!
//! let mut count = 0;
//! assert_eq!(Termination::iterations(20).run(|| count += 1), 20);
//! assert_eq!(count, 20);
//! let soon = Termination::with_time_limit(Duration::from_millis(5));
//! assert!(soon.run(|| std::thread::sleep(Duration::from_micros(100))) >= 8);
//! assert!(soon.is_exhausted());
//! ```

use std::time::{Duration, Instant};

/// How many iterations [`Termination::run`] runs between two looks at the clock.
pub const CLOCK_EVERY: u64 = 8;

/// When to stop: an iteration budget, a wall-clock deadline, both (whichever comes first), or neither.
///
/// `Default` is [`Termination::unlimited`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Termination {
    limit: Option<Duration>,
    deadline: Option<Instant>,
    iterations: Option<u64>,
}

impl Termination {
    /// Never met.
    pub fn unlimited() -> Self {
        Self::default()
    }

    /// Met after `n` iterations (reproducible).
    pub fn iterations(n: u64) -> Self {
        Self {
            iterations: Some(n),
            ..Self::default()
        }
    }

    /// Met once `limit` of wall-clock time has passed from now.
    pub fn with_time_limit(limit: Duration) -> Self {
        Self {
            limit: Some(limit),
            deadline: Instant::now().checked_add(limit),
            iterations: None,
        }
    }

    /// Met at `deadline`.
    pub fn at(deadline: Instant) -> Self {
        Self {
            limit: Some(deadline.saturating_duration_since(Instant::now())),
            deadline: Some(deadline),
            iterations: None,
        }
    }

    /// Met at `deadline` when one is given, never otherwise.
    pub fn at_most(deadline: Option<Instant>) -> Self {
        deadline.map_or_else(Self::unlimited, Self::at)
    }

    /// A limit of `seconds` from now; `None` for a value that is not a positive finite number of seconds.
    pub fn from_secs_f64(seconds: f64) -> Option<Self> {
        (seconds.is_finite() && seconds > 0.0)
            .then(|| Duration::try_from_secs_f64(seconds).ok())
            .flatten()
            .map(Self::with_time_limit)
    }

    /// This condition, also met after `n` iterations.
    pub fn and_iterations(self, n: u64) -> Self {
        Self {
            iterations: Some(self.iterations.map_or(n, |m| m.min(n))),
            ..self
        }
    }

    /// The time limit it was made with (`None` without a clock).
    pub fn time_limit(&self) -> Option<Duration> {
        self.limit
    }

    /// The wall-clock deadline, if any.
    pub fn deadline(&self) -> Option<Instant> {
        self.deadline
    }

    /// The iteration budget, if any.
    pub fn iteration_limit(&self) -> Option<u64> {
        self.iterations
    }

    /// Time left; `None` without a clock.
    pub fn remaining(&self) -> Option<Duration> {
        self.deadline.map(|d| d.saturating_duration_since(Instant::now()))
    }

    /// A condition for one stage: `fraction` (clamped to `[0, 1]`) of the time left, from now; the iteration
    /// budget is kept as it is; unlimited in time when this one is.
    pub fn share(&self, fraction: f64) -> Self {
        match self.remaining() {
            None => Self {
                limit: None,
                deadline: None,
                iterations: self.iterations,
            },
            Some(left) => Self {
                iterations: self.iterations,
                ..Self::with_time_limit(left.mul_f64(fraction.clamp(0.0, 1.0)))
            },
        }
    }

    /// True once the deadline has passed (the clock alone).
    pub fn is_exhausted(&self) -> bool {
        Self::is_past(self.deadline)
    }

    /// True when `deadline` is given and has passed: the clock test of every deadline in the workspace, for
    /// loops that carry a bare instant (post-processing, the seal proof's flood).
    pub fn is_past(deadline: Option<Instant>) -> bool {
        deadline.is_some_and(|d| Instant::now() >= d)
    }

    /// True once `done` iterations meet the budget or the deadline has passed.
    pub fn reached(&self, done: u64) -> bool {
        self.iterations.is_some_and(|n| done >= n) || self.is_exhausted()
    }

    /// Calls `step` until the condition is met; returns how many steps ran. The iteration budget is exact;
    /// the clock is read every [`CLOCK_EVERY`] steps, so a deadline runs whole batches of that many.
    /// Unlimited, it never returns.
    pub fn run(&self, mut step: impl FnMut()) -> u64 {
        let mut done = 0;
        loop {
            let batch = match self.iterations {
                Some(n) if done >= n => break,
                Some(n) if self.deadline.is_none() => n - done,
                Some(n) => CLOCK_EVERY.min(n - done),
                None => CLOCK_EVERY,
            };
            if self.is_exhausted() {
                break;
            }
            for _ in 0..batch {
                step();
            }
            done += batch;
        }
        done
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits() {
        assert!(!Termination::unlimited().is_exhausted());
        assert_eq!(Termination::unlimited().remaining(), None);
        assert!(Termination::with_time_limit(Duration::ZERO).is_exhausted());
        let b = Termination::from_secs_f64(100.0).unwrap();
        assert!(!b.is_exhausted());
        assert!(b.remaining().unwrap() <= Duration::from_secs(100));
        assert_eq!(b.time_limit(), Some(Duration::from_secs(100)));
        assert!(Termination::from_secs_f64(0.0).is_none());
        assert!(Termination::from_secs_f64(f64::NAN).is_none());
        assert!(Termination::from_secs_f64(-1.0).is_none());
        assert_eq!(Termination::unlimited().share(0.5), Termination::unlimited());
        assert!(b.share(0.25).time_limit().unwrap() <= Duration::from_secs(25));
        assert_eq!(Termination::iterations(7).share(0.5), Termination::iterations(7));
        assert_eq!(Termination::at_most(None), Termination::unlimited());
    }

    #[test]
    fn an_iteration_budget_runs_exactly() {
        for n in [0, 1, 7, 8, 9, 100] {
            let mut count = 0;
            assert_eq!(Termination::iterations(n).run(|| count += 1), n);
            assert_eq!(count, n);
        }
        let t = Termination::iterations(5);
        assert!(!t.reached(4) && t.reached(5));
        assert_eq!(Termination::iterations(9).and_iterations(4).iteration_limit(), Some(4));
    }

    #[test]
    fn a_deadline_stops_in_whole_batches_and_the_first_met_wins() {
        let mut count = 0u64;
        let ran = Termination::with_time_limit(Duration::from_millis(2)).run(|| {
            count += 1;
            std::thread::sleep(Duration::from_micros(50));
        });
        assert_eq!(ran, count);
        assert!(ran >= CLOCK_EVERY && ran % CLOCK_EVERY == 0, "{ran}");
        assert_eq!(
            Termination::at(Instant::now()).run(|| ()),
            0,
            "a past deadline runs nothing"
        );
        let both = Termination::with_time_limit(Duration::from_secs(3600)).and_iterations(13);
        assert_eq!(both.run(|| ()), 13);
        assert!(!both.reached(12) && both.reached(13));
    }
}
