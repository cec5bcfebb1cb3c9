//! [`Budget`]: how long a solver may run. It is the workspace's one termination condition,
//! [`tpp_termination::Termination`], under the name the task layer's API has always used; solvers ask it
//! for the time left ([`Termination::remaining`]), split it between stages ([`Termination::share`]) and
//! poll it ([`Termination::is_exhausted`]). Native solvers also stop on their own iteration budgets (so
//! results do not depend on the machine's speed when the time limit is generous); the time limit is a cap.
//! External planners are killed when it runs out.

pub use tpp_termination::Termination;

/// The time a solve may take: the workspace's [`Termination`].
pub type Budget = Termination;

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    #[test]
    fn a_share_of_nothing_left_is_exhausted() {
        let b = Budget::from_secs_f64(100.0).unwrap();
        assert!(b.share(0.0).is_exhausted());
        assert!(!b.share(0.5).is_exhausted());
        assert!(b.share(0.5).time_limit().unwrap() <= Duration::from_secs(50));
    }
}
