//! The one place in this crate that reads the clock: the wall-clock termination condition of the planners'
//! `run_for`, `run_until` and the deadlines of post-processing. Everything else stops on iteration counts.
//! The loops also end when the thread's [`crate::watch::Watch`] was stopped.

use std::time::{Duration, Instant};

/// Calls `step` in batches of 8 until `budget` of wall-clock time has passed; returns how many steps ran.
pub(crate) fn run_for(budget: Duration, mut step: impl FnMut()) -> u64 {
    let start = Instant::now();
    let mut done = 0;
    while start.elapsed() < budget && !crate::watch::stop_requested() {
        for _ in 0..8 {
            step();
        }
        done += 8;
    }
    done
}

/// True when `deadline` is given and has passed.
pub(crate) fn passed(deadline: Option<Instant>) -> bool {
    deadline.is_some_and(|d| Instant::now() >= d)
}

/// Calls `step` in batches of 8 until `deadline` has passed; returns how many steps ran.
pub(crate) fn run_until(deadline: Instant, mut step: impl FnMut()) -> u64 {
    let mut done = 0;
    while Instant::now() < deadline && !crate::watch::stop_requested() {
        for _ in 0..8 {
            step();
        }
        done += 8;
    }
    done
}
