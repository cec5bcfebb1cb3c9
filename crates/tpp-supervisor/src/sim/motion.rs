//! The robot's motion in simulated time: where the path ahead is blocked in its map, the point it commits
//! to (a *hold*: it may drive there and no further until the planner hands it a new path), and one tick of
//! driving with braking toward a hold at no more than `robot.braking`.

use tpp_geom::{PlacedShape, Point, Real, Space, World};

use super::trace::{Event, EventKind};
use super::Sim;

/// Step of the search for the first blocked point on an invalid segment, metres.
const BLOCK_STEP: Real = 0.02;
/// How far before the first blocked point a hold is placed, metres.
pub(crate) const HOLD_MARGIN: Real = 0.05;
/// Step between the true-world collision checks along a piece of motion, metres.
const COLLISION_STEP: Real = 0.02;
/// Sub-steps of one tick's braking integration.
const SUB_STEPS: usize = 10;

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

/// The distance driven in `dt` seconds from speed `v` toward a stop `ahead` metres away (infinite: no
/// stop), at top speed `v_max` and braking at most `braking`; returns `(distance, speed at the end)`. The
/// speed never exceeds `sqrt(2 * braking * left)`, so the robot can always stop in what is left.
pub fn brake_advance(v: Real, v_max: Real, braking: Real, ahead: Real, dt: Real) -> (Real, Real) {
    if !ahead.is_finite() {
        return ((v_max * dt).max(0.0), v_max);
    }
    let h = dt / SUB_STEPS as Real;
    let mut driven = 0.0;
    let mut speed = v;
    for _ in 0..SUB_STEPS {
        let left = (ahead - driven).max(0.0);
        speed = v_max.min((2.0 * braking * left).sqrt());
        driven = (driven + speed * h).min(ahead);
    }
    if ahead - driven <= 1e-9 {
        speed = 0.0;
    }
    (driven, speed)
}

/// True when the robot disc at `q` touches, at time `t`, a standing obstacle that came into being (its
/// `present` start) less than one stopping time plus one scan period earlier, and no wall and no other
/// standing obstacle: contact the robot could not have avoided, not counted as a collision (`CONTRACTS.md`
/// section 5). Called only on contact, so it may look at every obstacle.
fn newly_there(world: &World, q: Point, t: Real) -> bool {
    let robot = &world.robot;
    let grace = robot.speed / robot.braking + 1.0 / robot.scan_rate;
    let radius = robot.radius;
    if world.bounds.wall_distance(q) <= radius {
        return false;
    }
    let mut fresh = false;
    for o in world.obstacles.iter().filter(|o| o.route.is_none()) {
        let there = o.present.as_ref().is_none_or(|p| p.contains(t));
        if !there || PlacedShape::new(&o.shape).distance_to_point(q) > radius {
            continue;
        }
        match o.present.as_ref() {
            Some(p) if t - p.from < grace => fresh = true,
            _ => return false,
        }
    }
    fresh
}

impl Sim<'_> {
    /// Stopping distance at the current speed.
    pub(crate) fn stopping_distance(&self) -> Real {
        self.speed_now * self.speed_now / (2.0 * self.world.robot.braking)
    }

    /// Drives the robot for one tick along its path (braking toward a hold), counting collisions with the
    /// true world, time stood still, and recording the driven path.
    pub(crate) fn drive(&mut self) {
        let t0 = self.now();
        let dt = self.tick;
        let (v_max, braking) = (self.world.robot.speed, self.world.robot.braking);
        let v = self.speed_now;
        // The mover guard's limit (`guard.rs`): braking at the limit while something moving is near.
        let guard = if self.current.is_some() {
            self.guard_limit()
        } else {
            Real::INFINITY
        };
        let Some(active) = self.current.as_mut() else {
            self.speed_now = 0.0;
            self.stood(t0 + dt);
            return;
        };
        let held = if active.held {
            active.follower.remaining_length()
        } else {
            Real::INFINITY
        };
        let ahead = held.min(guard);
        let (distance, speed) = brake_advance(v, v_max, braking, ahead, dt);
        let mut from = active.follower.position();
        let waypoints = active.follower.advance(distance);
        let arrived = !active.held && active.follower.is_done();
        let mut points = Vec::with_capacity(waypoints.len());
        // Time along the tick: at constant speed when not braking, else proportional to distance.
        let pace = if distance > 0.0 { dt / distance } else { 0.0 };
        let at_speed = if ahead.is_finite() { pace } else { 1.0 / v_max };
        // Braking at the limit toward a hold is not counted (`CONTRACTS.md` section 5).
        let braking_hard = ahead.is_finite() && speed < v;
        let mut t_from = t0;
        for w in waypoints {
            // Within the tick (no rounding past its end, where the next scan is).
            let t = (t0 + w.driven * at_speed).min(t0 + dt);
            if !braking_hard && self.hits_truth((from, t_from), (w.at, t)) {
                self.collisions += 1;
            }
            from = w.at;
            t_from = t;
            points.push((t, w.at));
        }
        let arrival = points.last().map_or(t0, |&(t, _)| t);
        self.speed_now = speed;
        if let Some(hold) = self.guard.hold.as_mut() {
            hold.left = (hold.left - distance).max(0.0);
        }
        for &(t, p) in &points {
            self.record(t, p);
        }
        self.position = from;
        if arrived {
            self.arrival = Some(arrival);
            self.arrive();
            self.arrival = None;
            // The rest of the tick at the landmark (keeps the driven path's points 0.1 s apart).
            self.record(t0 + dt, self.position);
        } else if distance <= 1e-12 {
            self.stood(t0 + dt);
        }
    }

    /// True when the true robot disc, driven from `a` to `b` (each `(position, time)`, linearly between),
    /// touches an obstacle of the true world at its moment (moving ones included) or a wall.
    fn hits_truth(&self, (a, ta): (Point, Real), (b, tb): (Point, Real)) -> bool {
        let truth = self.perception.truth();
        let radius = self.world.robot.radius;
        let steps = ((b - a).norm() / COLLISION_STEP).ceil().max(1.0) as usize;
        (1..=steps).any(|k| {
            let s = k as Real / steps as Real;
            let (q, t) = (a + (b - a) * s, ta + (tb - ta) * s);
            truth.disc_hits(q, radius, t) && !newly_there(self.world, q, t)
        })
    }

    /// The robot stood still until `t`: counts it as waiting (tasks take no time, so all standing is).
    fn stood(&mut self, t: Real) {
        if !self.finished {
            self.stopped_s += self.tick;
        }
        self.record(t, self.position);
    }

    /// Appends a point to the driven path (a repeated position is kept when time moved on: a stop is a run
    /// of equal positions).
    pub fn record(&mut self, t: Real, p: Point) {
        if let Some(&(lt, lp)) = self.executed.last() {
            if lp == p && t <= lt + 1e-12 {
                return;
            }
            if lp != p {
                self.driven_cost += self.memory.segment_cost(lp, p);
            }
        }
        if let Some(log) = self.log.as_mut() {
            log.pose(t, p);
        }
        self.executed.push((t, p));
    }

    /// Stands the robot at its position for the initial plan's `seconds` (points every tick).
    pub(crate) fn wait_for_initial_plan(&mut self, seconds: Real) {
        let steps = (seconds / self.tick).ceil() as u64;
        for k in 1..=steps {
            let t = (k as Real * self.tick).min(seconds);
            self.record(t, self.position);
        }
        self.time = seconds;
        self.stopped_s += seconds;
    }

    /// Emits a `goal_reached` event when the robot stands at the goal (complete or not).
    pub(crate) fn goal_event(&mut self) {
        let Some(goal) = self.world.mission.goal else {
            if self.completed {
                self.push_goal_event(None);
            }
            return;
        };
        if self.position == self.world.landmark(goal).at {
            self.push_goal_event(Some(self.world.landmark(goal).name.clone()));
        }
    }

    fn push_goal_event(&mut self, at: Option<String>) {
        let first = self.events.first().and_then(|e| e.cost_after);
        let cost = self.executed_cost();
        let mut e = Event::new(self.now(), EventKind::GoalReached)
            .at_position(self.position)
            .costs(first, Some(cost));
        e.at = at;
        self.events.push(e);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tpp_geom::{point, Bounds, CostParams, Shape};

    #[test]
    fn braking_stops_in_the_distance_left_and_never_past_it() {
        let (braking, v_max) = (1.0, 1.0);
        let mut v = 1.0;
        let mut left = 0.5; // exactly the stopping distance
        let mut ticks = 0;
        while left > 0.0 && ticks < 100 {
            let (d, s) = brake_advance(v, v_max, braking, left, 0.1);
            assert!(d <= left + 1e-12);
            assert!(s <= v + 1e-12, "never speeds up while braking");
            // Deceleration stays near the limit (Euler slack of the sub-steps).
            assert!((v - s) / 0.1 <= braking * 1.2 || s == 0.0);
            left -= d;
            v = s;
            ticks += 1;
        }
        assert!(
            left.abs() <= 1e-9 && v == 0.0,
            "stops at the hold: left {left}, speed {v}"
        );
        let (d, s) = brake_advance(1.0, 1.0, 1.0, Real::INFINITY, 0.1);
        assert_eq!((d, s), (0.1, 1.0));
    }

    #[test]
    fn contact_with_an_obstacle_that_just_appeared_is_excused_for_a_while() {
        let text = "[bounds]\nmin = [0, 0]\nmax = [40, 20]\n[[obstacles]]\nshape = \"rect\"\nmin = [10, 0]\nmax = [11, 10]\nknown = false\npresent = [5]\n[[obstacles]]\nshape = \"rect\"\nmin = [11, 0]\nmax = [12, 3]\nknown = false\n[[landmarks]]\nname = \"a\"\nat = [2, 5]\n[mission]\nstart = \"a\"\n";
        let world = tpp_geom::parse_world(text, std::path::Path::new("p.toml")).unwrap();
        // Grace: 1 s to stop at 1 m/s and 1 m/s^2, plus a scan period of 0.2 s.
        let q = point(9.8, 5.0);
        assert!(newly_there(&world, q, 5.0) && newly_there(&world, q, 6.1));
        assert!(!newly_there(&world, q, 6.3), "after the grace it counts");
        assert!(!newly_there(&world, point(11.5, 3.2), 5.1), "the old box touches too");
        assert!(!newly_there(&world, point(0.3, 5.0), 5.1), "a wall is never new");
        assert!(
            !newly_there(&world, point(20.0, 10.0), 5.1),
            "no contact: nothing to excuse"
        );
    }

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
