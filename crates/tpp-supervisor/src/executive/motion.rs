//! The robot's motion as the executive commands it: where the path ahead is blocked in its map, the point
//! it commits to (a *hold*: it may drive there and no further until the planner hands it a new path), and
//! one tick of driving: the stop the robot brakes for (at no more than `robot.braking`), the motion sent,
//! the driven path recorded.

use tpp_geom::{Point, Real, Space};

use super::robot::{Motion, Robot};
use super::trace::{Event, EventKind};
use super::Executive;

/// Step of the search for the first blocked point on an invalid segment, metres.
const BLOCK_STEP: Real = 0.02;
/// How far before the first blocked point a hold is placed, metres.
pub(crate) const HOLD_MARGIN: Real = 0.05;

/// Arc length along `path` to its first point that is not free in `space` (`None` when the whole path is
/// valid). On an invalid segment whose samples all look free (the block lies between two samples) the start
/// of that segment is returned, which is conservative.
pub fn blocked_at(path: &[Point], space: &Space) -> Option<Real> {
    let mut along = 0.0;
    for w in path.windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = (b - a).norm();
        if space.segment_valid(a, b) {
            along += len;
            continue;
        }
        let steps = (len / BLOCK_STEP).ceil().max(1.0) as usize;
        for k in 0..=steps {
            let s = len * k as Real / steps as Real;
            let q = if len > 0.0 { a + (b - a) * (s / len) } else { a };
            if !space.is_free(q) {
                return Some(along + s);
            }
        }
        return Some(along);
    }
    None
}

/// The first `length` metres of `path` (the whole path when it is shorter), ending exactly there.
pub fn prefix(path: &[Point], length: Real) -> Vec<Point> {
    let mut out = Vec::with_capacity(path.len());
    let Some(&first) = path.first() else {
        return out;
    };
    out.push(first);
    let mut left = length.max(0.0);
    for w in path.windows(2) {
        let gap = (w[1] - w[0]).norm();
        if gap <= left {
            left -= gap;
            out.push(w[1]);
            continue;
        }
        if left > 0.0 {
            out.push(w[0] + (w[1] - w[0]) * (left / gap));
        }
        break;
    }
    out
}

impl Executive<'_> {
    /// Stopping distance at the current speed.
    pub(crate) fn stopping_distance(&self) -> Real {
        self.body.speed * self.body.speed / (2.0 * self.world.robot.deceleration())
    }

    /// One tick of driving: the guard's limit and the hold make the stop the robot brakes for; the robot is
    /// sent its motion and the tick passes; the driven path is recorded, and the move ends when the robot
    /// reached its target.
    pub(crate) fn drive(&mut self, robot: &mut dyn Robot) {
        let t0 = self.now();
        let dt = self.clock.tick;
        // The mover guard's limit (`guard.rs`): braking at the limit while something moving is near.
        let guard = if self.tasks.current.is_some() {
            self.guard_limit()
        } else {
            Real::INFINITY
        };
        if self.steering.is_some() {
            self.steer(robot, guard);
            return;
        }
        let Some(active) = self.tasks.current.as_mut() else {
            robot.send(Motion::Stop);
            robot.advance(dt);
            self.clock.time += dt;
            self.body.speed = robot.speed();
            self.stood(t0 + dt);
            return;
        };
        let held = if active.held {
            active.follower.remaining_length()
        } else {
            Real::INFINITY
        };
        robot.send(Motion::Follow {
            path: active.follower.remaining(),
            stop_within: held.min(guard),
        });
        let progress = robot.advance(dt);
        self.clock.time += dt;
        active.follower.advance(progress.along);
        let arrived = !active.held && active.follower.is_done();
        let arrival = progress.poses.last().map_or(t0, |&(t, _)| t);
        self.body.speed = robot.speed();
        if let Some(hold) = self.guard.hold.as_mut() {
            hold.left = (hold.left - progress.along).max(0.0);
        }
        for &(t, pose) in &progress.poses {
            self.record(t, pose.position);
        }
        if let Some(&(_, pose)) = progress.poses.last() {
            self.body.position = pose.position;
            self.body.heading = pose.heading;
        }
        if arrived {
            self.clock.arrival = Some(arrival);
            self.arrive();
            self.clock.arrival = None;
            // The rest of the tick at the landmark (keeps the driven path's points 0.1 s apart).
            self.record(t0 + dt, self.body.position);
        } else if progress.along <= 1e-12 {
            self.stood(t0 + dt);
        }
    }

    /// The robot stood still until `t`: counts it as waiting (tasks take no time, so all standing is).
    fn stood(&mut self, t: Real) {
        if !self.status.finished {
            self.rec.stopped_s += self.clock.tick;
        }
        self.record(t, self.body.position);
    }

    /// Appends a point to the driven path (a repeated position is kept when time moved on: a stop is a run
    /// of equal positions).
    pub(crate) fn record(&mut self, t: Real, p: Point) {
        self.rec.pose(t, p, None, &self.map.memory);
    }

    /// Stands the robot at its position for the initial plan's `seconds` (points every tick).
    pub(crate) fn wait_for_initial_plan(&mut self, seconds: Real) {
        let steps = (seconds / self.clock.tick).ceil() as u64;
        for k in 1..=steps {
            let t = (k as Real * self.clock.tick).min(seconds);
            self.record(t, self.body.position);
        }
        self.clock.time = seconds;
        self.rec.stopped_s += seconds;
    }

    /// Emits a `goal_reached` event when the robot stands at the goal (complete or not).
    pub(crate) fn goal_event(&mut self) {
        let Some(goal) = self.world.mission.goal else {
            if self.status.completed {
                self.push_goal_event(None);
            }
            return;
        };
        if self.stands_at(self.world.landmark(goal).at) {
            self.push_goal_event(Some(self.world.landmark(goal).name.clone()));
        }
    }

    fn push_goal_event(&mut self, at: Option<String>) {
        let first = self.rec.events.first().and_then(|e| e.cost_after);
        let cost = self.executed_cost();
        let mut e = Event::new(self.now(), EventKind::GoalReached)
            .at_position(self.body.position)
            .costs(first, Some(cost));
        e.at = at;
        self.rec.event(e);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tpp_geom::{point, Bounds, CostParams, Shape};

    #[test]
    fn first_blocked_point_and_prefix() {
        let mut space = Space::new(
            Bounds::new(point(0.0, 0.0), point(20.0, 10.0)),
            0.5,
            CostParams::default(),
        );
        let path = [point(1.0, 5.0), point(19.0, 5.0)];
        assert_eq!(blocked_at(&path, &space), None);
        space.add_obstacle(&Shape::Rect {
            min: point(10.0, 0.0),
            max: point(11.0, 10.0),
        });
        let at = blocked_at(&path, &space).unwrap();
        assert!((at - 8.5).abs() <= 0.03, "the disc touches the wall at x = 9.5: {at}");
        let p = prefix(&path, 4.0);
        assert_eq!(p, vec![point(1.0, 5.0), point(5.0, 5.0)]);
        assert_eq!(prefix(&path, 100.0), path.to_vec());
    }
}
