//! [`Planner`]: the one face of the three T-RRT* planners ([`crate::TrrtStar`], [`crate::BiTrrtStar`],
//! [`crate::MultiTree`]): iterate until a [`Termination`] is met, and report the progress made. Callers
//! (the supervisor's base planner, the benchmark baselines, the repairs' tests) grow any planner through
//! [`Planner::solve`]; `run_iterations`, `run_for` and `run_until` are its three common terminations, written
//! once here.

use std::time::{Duration, Instant};

use rand_chacha::ChaCha8Rng;
use tpp_geom::{CostSpace, Termination, CLOCK_EVERY};

/// What a [`Planner::solve`] call did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Progress {
    /// Iterations this call ran.
    pub iterations: u64,
    /// Iterations the planner has run in all.
    pub total_iterations: u64,
    /// The iteration at which the planner first had a solution (its goal reached, its trees or its
    /// landmarks connected), if it has one.
    pub solved_at: Option<u64>,
}

/// A sampling-based planner grown one iteration at a time.
pub trait Planner {
    /// One iteration (one extension attempt of one tree, and its links).
    fn iterate(&mut self, space: &impl CostSpace, rng: &mut ChaCha8Rng);

    /// Iterations run so far.
    fn iterations_run(&self) -> u64;

    /// The iteration at which the planner first had a solution, if it has one.
    fn solved_at(&self) -> Option<u64>;

    /// Iterates until `until` is met (an iteration budget exactly; a deadline checked every
    /// 8 iterations, `CLOCK_EVERY` of `tpp-termination`) and reports what was done.
    fn solve(&mut self, until: &Termination, space: &impl CostSpace, rng: &mut ChaCha8Rng) -> Progress {
        let iterations = if until.deadline().is_some() {
            // A deadline also ends when the thread's watch was stopped ([`crate::watch`]: the Python
            // bindings' Ctrl-C), checked with the clock.
            let mut done = 0;
            while !until.reached(done) && !crate::watch::stop_requested() {
                let batch = until
                    .iteration_limit()
                    .map_or(CLOCK_EVERY, |n| CLOCK_EVERY.min(n - done));
                for _ in 0..batch {
                    self.iterate(space, rng);
                }
                done += batch;
            }
            done
        } else {
            until.run(|| self.iterate(space, rng))
        };
        Progress {
            iterations,
            total_iterations: self.iterations_run(),
            solved_at: self.solved_at(),
        }
    }

    /// Runs `n` iterations ([`Termination::iterations`]).
    fn run_iterations(&mut self, n: u64, space: &impl CostSpace, rng: &mut ChaCha8Rng) {
        self.solve(&Termination::iterations(n), space, rng);
    }

    /// Runs iterations until `budget` of wall-clock time has passed ([`Termination::with_time_limit`]);
    /// returns how many ran.
    fn run_for(&mut self, budget: Duration, space: &impl CostSpace, rng: &mut ChaCha8Rng) -> u64 {
        self.solve(&Termination::with_time_limit(budget), space, rng).iterations
    }

    /// Runs iterations until `deadline` ([`Termination::at`]); returns how many ran.
    fn run_until(&mut self, deadline: Instant, space: &impl CostSpace, rng: &mut ChaCha8Rng) -> u64 {
        self.solve(&Termination::at(deadline), space, rng).iterations
    }
}
