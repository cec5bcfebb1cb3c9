//! The executive's tick loop over a robot, and its periodic work: growth of the path layer, the anytime
//! loop's looks and the wait's retries.

use tpp_geom::Real;

use super::robot::Robot;
use super::Executive;
use crate::defaults::{
    SIM_RETRY_PERIOD_S, SIM_TIME_LIMIT_PER_METRE, SIM_WAIT_BURST_ITERATIONS, SIM_WAIT_ITERATIONS_PER_SECOND,
    SIM_WAIT_LIMIT_S,
};

impl Executive<'_> {
    /// Robot time now: the start of the current tick, or the moment of an arrival within it while the
    /// arrival is handled.
    pub fn now(&self) -> Real {
        self.clock.arrival.unwrap_or(self.clock.time)
    }

    fn time_limit(&self) -> Real {
        SIM_TIME_LIMIT_PER_METRE * self.world.bounds.diagonal() + self.clock.exec_offset
    }

    /// Drives `robot` through the mission, tick by tick (see the module docs), until it is over, the time
    /// limit passes or the stop hook asks.
    pub fn run(&mut self, robot: &mut dyn Robot) {
        if !robot.follows_paths() {
            // Steered by the path follower: a tick is at most one control period.
            self.steering = Some(super::follower::Pursuit::default());
            self.clock.tick = self.clock.tick.min(1.0 / self.world.robot.control_rate);
        }
        self.clock.time = self.clock.time.max(robot.now());
        self.start_next_action();
        while !self.status.finished {
            if self.now() >= self.time_limit() {
                self.status.end_reason = Some("time limit reached".to_string());
                break;
            }
            if self.should_stop.is_some_and(|f| f()) {
                self.status.interrupted = true;
                self.status.end_reason = Some("interrupted".to_string());
                break;
            }
            for scan in robot.scans() {
                self.scan(&scan);
            }
            self.deliver_due();
            self.plan_work();
            self.anytime_tick();
            self.wait_tick();
            if self.status.finished {
                break;
            }
            self.drive(robot);
            // A real robot's clock ran on while the tick planned: the executive takes its time (a no-op for
            // the simulator, whose clock moves by the ticks alone).
            self.clock.time = self.clock.time.max(robot.now());
            crate::progress::mission(self.now(), self.tasks.book.done_count(), self.tasks.book.len());
        }
        self.record(self.now(), self.body.position);
    }

    /// Grows the path layer for one tick: on the anytime budget beside the robot, or, while it stands waiting
    /// for a way forward (no result pending, no mover to yield to), on the waiting budget
    /// [`SIM_WAIT_ITERATIONS_PER_SECOND`], at most [`SIM_WAIT_BURST_ITERATIONS`] per wait, when the robot's
    /// map leaves a way open to some landmark with work left (the trees are what it waits for then). On a
    /// large world the anytime budget alone did not regrow the trees round a sensed wall within the wait
    /// limit: the generated structured 300 m dynamic world, seed 1, gave up every landmark at its base, whose
    /// room had a known door the trees had never grown through.
    fn plan_work(&mut self) {
        if self.waiting.since.is_none() {
            // The wait is over (a retry's re-plan pending does not end it).
            self.waiting.growth = None;
        }
        let per_tick = |rate: u64| (rate as Real * self.clock.tick).round() as u64;
        let anytime = per_tick(self.config.iterations_per_second);
        let standing = self.waiting.since.is_some()
            && self.fixes.fix.is_none()
            && self.body.speed <= 0.0
            && self.guard.hold.is_none();
        let burst = if standing {
            let grown = match self.waiting.growth {
                Some(grown) => grown,
                None if self.way_left_open() => 0,
                None => u64::MAX,
            };
            let burst = per_tick(SIM_WAIT_ITERATIONS_PER_SECOND).min(SIM_WAIT_BURST_ITERATIONS.saturating_sub(grown));
            self.waiting.growth = Some(grown.saturating_add(burst));
            burst
        } else {
            0
        };
        let units = anytime.max(burst);
        if units > 0 {
            self.planner.grow(units);
        }
    }

    /// The anytime loop's periodic look (skipped while the robot waits or a fix is pending).
    fn anytime_tick(&mut self) {
        if self.now() + 1e-9 < self.clock.next_anytime || self.waiting.since.is_some() || self.fixes.fix.is_some() {
            return;
        }
        self.clock.next_anytime = self.now() + self.config.anytime_period_s;
        // Once the laser has found something the map did not show, a global re-plan may come: its repair
        // state is built (and then kept up) here, beside the robot, not inside the re-plan it waits for.
        if self.planner.global.is_some() || !self.map.sensed.is_empty() {
            self.planner.prepare_global();
        }
        self.anytime_look();
    }

    /// While the robot waits for a way forward (or for a path to a landmark the mission needs): re-plans from
    /// its position when its map changed or the trees grew since the last try (at most once a period); after
    /// the wait limit it gives up what it cannot reach (see [`Executive::give_up`]).
    fn wait_tick(&mut self) {
        let Some(since) = self.waiting.since else {
            return;
        };
        // A yield to a mover (`guard.rs`) is not a wait for a way forward.
        if self.fixes.fix.is_some() || self.body.speed > 0.0 || self.guard.hold.is_some() {
            return;
        }
        if self.now() - since > SIM_WAIT_LIMIT_S {
            self.waiting.since = None;
            self.give_up();
            return;
        }
        if self.now() + 1e-9 >= self.waiting.next_retry {
            self.waiting.next_retry = self.now() + SIM_RETRY_PERIOD_S;
            let seen = (self.map.version, self.planner.iterations());
            if seen != self.waiting.retry_seen {
                self.waiting.retry_seen = seen;
                self.start_global(self.now(), Real::INFINITY, None, 0.0);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::defaults::SIM_ITERATIONS_PER_SECOND;
    use crate::executive::{start, ExecConfig, Sensed};
    use crate::test_support::{fixture, iterations, native};
    use tpp_geom::{point, Shape};

    /// The global re-planner's repair states are built beside the robot at the first anytime look after the
    /// laser found something, so that the first global re-plan waits only for the repair; a run that sensed
    /// nothing is spared them.
    #[test]
    fn repair_states_are_built_at_the_first_look_after_something_was_sensed() {
        let (world, solver) = (fixture("small-obstacle.toml"), native());
        let config = ExecConfig::new(iterations(500));
        let (mut sim, _) = start(&world, &config, &solver, None, false).unwrap();
        sim.clock.next_anytime = sim.now();
        sim.anytime_tick();
        assert!(sim.planner.global.is_none(), "nothing sensed: not built");
        sim.map.sensed.push(Sensed {
            shape: Shape::Rect {
                min: point(20.0, 1.0),
                max: point(20.4, 1.4),
            },
            alive: true,
            layer: None,
        });
        sim.clock.next_anytime = sim.now();
        sim.anytime_tick();
        assert!(
            sim.planner.global.is_some(),
            "built at the first look after a sensed rectangle"
        );
    }

    /// A robot standing in a wait grows the trees on the waiting budget, at most its burst per wait, and not
    /// at all when its map shows every landmark with work left sealed off.
    #[test]
    fn a_waiting_robot_grows_the_trees_faster_unless_every_landmark_left_is_sealed() {
        let (world, solver) = (fixture("small-obstacle.toml"), native());
        let config = ExecConfig::new(iterations(500));
        let (mut sim, _) = start(&world, &config, &solver, None, false).unwrap();
        let grown = |sim: &mut Executive| {
            let before = sim.planner.iterations();
            sim.plan_work();
            (sim.planner.iterations() - before) as u64
        };
        let per_tick = |rate: u64| (rate as Real * sim.clock.tick).round() as u64;
        let (anytime, waiting) = (
            per_tick(SIM_ITERATIONS_PER_SECOND),
            per_tick(SIM_WAIT_ITERATIONS_PER_SECOND),
        );
        assert!(waiting > anytime);
        assert_eq!(grown(&mut sim), anytime, "driving: the anytime budget");
        sim.waiting.since = Some(sim.now());
        let mut total = 0;
        for _ in 0..SIM_WAIT_BURST_ITERATIONS / waiting {
            assert_eq!(grown(&mut sim), waiting, "standing: the waiting budget");
            total += waiting;
        }
        while total < SIM_WAIT_BURST_ITERATIONS {
            total += grown(&mut sim).min(SIM_WAIT_BURST_ITERATIONS - total);
        }
        assert_eq!(grown(&mut sim), anytime, "the burst is spent");
        // A new wait, with the one landmark that has work left walled in on the robot's map.
        sim.waiting.since = None;
        grown(&mut sim);
        sim.map.memory.add_obstacle(&Shape::Rect {
            min: point(74.0, 3.0),
            max: point(80.0, 9.0),
        });
        sim.waiting.since = Some(sim.now());
        assert_eq!(grown(&mut sim), anytime, "nothing to grow for");
    }
}
