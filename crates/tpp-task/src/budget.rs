//! [`Budget`]: how long a solver may run. This is the crate's only termination condition, and the only place
//! in its algorithms that reads the clock.

use std::time::{Duration, Instant};

/// A wall-clock limit for one solve, fixed when the budget is made.
///
/// Native solvers also stop on their own iteration budgets (so results do not depend on the machine's speed
/// when the time limit is generous); the time limit is a cap. External planners are killed when it runs out.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Budget {
    limit: Option<Duration>,
    deadline: Option<Instant>,
}

impl Budget {
    /// No time limit.
    pub fn unlimited() -> Self {
        Self::default()
    }

    /// A limit of `limit` from now.
    pub fn with_time_limit(limit: Duration) -> Self {
        Self {
            limit: Some(limit),
            deadline: Instant::now().checked_add(limit),
        }
    }

    /// A limit of `seconds` from now; `None` for a value that is not a positive finite number of seconds.
    pub fn from_secs_f64(seconds: f64) -> Option<Self> {
        (seconds.is_finite() && seconds > 0.0)
            .then(|| Duration::try_from_secs_f64(seconds).ok())
            .flatten()
            .map(Self::with_time_limit)
    }

    /// The limit it was made with.
    pub fn time_limit(&self) -> Option<Duration> {
        self.limit
    }

    /// Time left; `None` when unlimited.
    pub fn remaining(&self) -> Option<Duration> {
        self.deadline.map(|d| d.saturating_duration_since(Instant::now()))
    }

    /// A budget for one stage of a solve: `fraction` (clamped to `[0, 1]`) of the time left, from now; unlimited
    /// when this budget is.
    pub fn share(&self, fraction: f64) -> Budget {
        match self.remaining() {
            None => Self::unlimited(),
            Some(left) => Self::with_time_limit(left.mul_f64(fraction.clamp(0.0, 1.0))),
        }
    }

    /// True once the limit has passed.
    pub fn is_exhausted(&self) -> bool {
        self.deadline.is_some_and(|d| Instant::now() >= d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits() {
        assert!(!Budget::unlimited().is_exhausted());
        assert_eq!(Budget::unlimited().remaining(), None);
        assert!(Budget::with_time_limit(Duration::ZERO).is_exhausted());
        let b = Budget::from_secs_f64(100.0).unwrap();
        assert!(!b.is_exhausted());
        assert!(b.remaining().unwrap() <= Duration::from_secs(100));
        assert_eq!(b.time_limit(), Some(Duration::from_secs(100)));
        assert!(Budget::from_secs_f64(0.0).is_none());
        assert!(Budget::from_secs_f64(f64::NAN).is_none());
        assert!(Budget::from_secs_f64(-1.0).is_none());
        assert_eq!(Budget::unlimited().share(0.5), Budget::unlimited());
        assert!(b.share(0.25).time_limit().unwrap() <= Duration::from_secs(25));
        assert!(b.share(0.0).is_exhausted());
    }
}
