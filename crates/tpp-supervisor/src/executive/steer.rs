//! One tick of driving a robot that takes velocity commands (a differential-drive base): the path follower
//! ([`super::follower`]) turns the path ahead into `(v, omega)`, the robot runs for the tick, and the
//! executive tracks it on its path by projection. The stops are those of a path-following robot: a hold,
//! the guard's limit, and the move's target, where the robot stands (within [`STOP_TOLERANCE`]) before the
//! move is done.

use tpp_geom::Real;

use super::follower::{BodyLimits, Pursuit, STOP_TOLERANCE};
use super::robot::{Motion, Robot};
use super::Executive;

impl Executive<'_> {
    /// True when the robot stands at `at`: exactly, for a body that drives paths exactly (its moves end on
    /// their landmarks, up to rounding), within [`STOP_TOLERANCE`] for one steered by velocity commands.
    pub(crate) fn stands_at(&self, at: tpp_geom::Point) -> bool {
        match self.steering {
            Some(_) => (self.body.position - at).norm() <= STOP_TOLERANCE,
            None => self.body.position == at,
        }
    }

    /// The velocity-command counterpart of [`Executive::drive`].
    pub(crate) fn steer(&mut self, robot: &mut dyn Robot, guard: Real) {
        let t0 = self.now();
        let dt = self.clock.tick;
        let limits = BodyLimits::of(&self.world.robot);
        let pose = robot.pose();
        let Some(active) = self.tasks.current.as_mut() else {
            robot.send(Motion::Stop);
            let progress = robot.advance(dt);
            self.finish_tick(progress, dt, robot.speed());
            return;
        };
        active.follower.track(pose.position);
        // For display (a ROS 2 robot publishes it on `/plan` when it changed).
        robot.show_path(active.follower.path());
        let ahead = active.follower.remaining();
        // A move ends standing on its target; a hold and the guard's limit are stops as for a point body.
        let stop = active.follower.remaining_length().min(guard);
        let pursuit = self.steering.get_or_insert_with(Pursuit::default);
        let command = pursuit.command(pose, robot.speed(), &ahead, stop, &self.map.memory, &limits);
        robot.send(Motion::Velocity(command.twist));
        let progress = robot.advance(dt);
        let driven = self.finish_tick(progress, dt, robot.speed());
        let Some(active) = self.tasks.current.as_mut() else {
            return;
        };
        active.follower.track(self.body.position);
        let end = *active.follower.path().last().unwrap_or(&self.body.position);
        let arrived = !active.held && (self.body.position - end).norm() <= STOP_TOLERANCE;
        if let Some(hold) = self.guard.hold.as_mut() {
            hold.left = (hold.left - driven).max(0.0);
        }
        if arrived {
            self.clock.arrival = Some(t0 + dt);
            self.arrive();
            self.clock.arrival = None;
        }
    }

    /// Takes in what the robot did in a tick of velocity commands: its poses (the last one recorded, with its
    /// heading: a tick is at most one control period, so the driven path keeps a point at least every 0.1 s
    /// and 0.1 m) and its speed; counts standing still. Returns the distance it drove.
    fn finish_tick(&mut self, progress: super::robot::Progress, dt: Real, speed: Real) -> Real {
        let t0 = self.now();
        self.clock.time += dt;
        let mut driven = 0.0;
        let mut last = self.body.position;
        for &(_, pose) in &progress.poses {
            driven += (pose.position - last).norm();
            last = pose.position;
        }
        if let Some(&(t, pose)) = progress.poses.last() {
            self.rec.pose(t, pose.position, Some(pose.heading), &self.map.memory);
            self.body.position = pose.position;
            self.body.heading = pose.heading;
        }
        self.body.speed = speed;
        if driven <= 1e-12 {
            if !self.status.finished {
                self.rec.stopped_s += dt;
            }
            self.rec
                .pose(t0 + dt, self.body.position, Some(self.body.heading), &self.map.memory);
        }
        driven
    }
}
