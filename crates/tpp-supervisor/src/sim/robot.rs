//! The simulated robot behind the executive's [`Robot`] interface: the true world (moving obstacles where
//! they are at each moment), the laser with its seeded noise, the body ([`super::body`]), collision
//! accounting, and pacing to the wall clock (`--realtime`). The executive learns nothing else of it.

use std::time::Instant;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use tpp_geom::{Kinematics, Laser, PlacedShape, Point, Real, Space, TrueWorld, World};

use super::body::{arc, brake_advance};
use crate::executive::path::Follower;
use crate::executive::robot::{Motion, Pose, Progress, Robot, Scan, Twist};

/// Mixed into the run's seed for the laser's noise (so it does not replay the planner's random stream).
const LASER_SEED_SALT: u64 = 0x6c61_7365_725f_6e6f;
/// Step between the true-world collision checks along a piece of motion, metres.
const COLLISION_STEP: Real = 0.02;
/// Longest sub-step of a unicycle's integration, seconds (its speed changes between sub-steps).
const UNICYCLE_STEP_S: Real = 0.01;

/// The simulated robot; see the module docs.
pub struct SimRobot<'w> {
    world: &'w World,
    truth: TrueWorld,
    laser: Laser,
    rng: ChaCha8Rng,
    t: Real,
    next_scan: Real,
    scan_period: Real,
    pose: Pose,
    speed: Real,
    motion: Motion,
    collisions: u64,
    /// The wall clock at the start and the robot time then, when paced to the wall clock.
    paced: Option<(Instant, Real)>,
}

impl<'w> SimRobot<'w> {
    /// The robot of `world` at `pose` at time `t` (its first scan is due then), its true world sharing
    /// `statics` (the known obstacles' space), its laser's noise seeded from `seed`; `realtime` paces it to
    /// the wall clock.
    pub fn new(world: &'w World, statics: &Space, seed: u64, (t, pose): (Real, Pose), realtime: bool) -> Self {
        Self {
            world,
            truth: TrueWorld::sharing(world, statics),
            laser: Laser::of_robot(&world.robot),
            rng: ChaCha8Rng::seed_from_u64(seed ^ LASER_SEED_SALT),
            t,
            next_scan: t,
            scan_period: 1.0 / world.robot.scan_rate,
            pose,
            speed: 0.0,
            motion: Motion::Stop,
            collisions: 0,
            paced: realtime.then(|| (Instant::now(), t)),
        }
    }

    /// Pieces of motion on which the true disc touched the true world (braking at the limit aside).
    pub fn collisions(&self) -> u64 {
        self.collisions
    }

    /// The true world.
    pub fn truth(&self) -> &TrueWorld {
        &self.truth
    }

    /// The point body along a path: brakes toward `stop_within`, every corner and the end point reported
    /// with its time; each piece checked against the true world (not while braking at the limit).
    fn follow(&mut self, path: &[Point], stop_within: Real, dt: Real) -> Progress {
        let (v_max, braking) = (self.world.robot.speed, self.world.robot.braking);
        let t0 = self.t;
        let v = self.speed;
        // An ideal point: it stands on the path's first point (where the executive believes it is).
        let mut follower = Follower::new(path.to_vec());
        let (distance, speed) = brake_advance(v, v_max, braking, stop_within, dt);
        let mut from = follower.position();
        let waypoints = follower.advance(distance);
        // Time along the tick: at constant speed when not braking, else proportional to distance.
        let pace = if distance > 0.0 { dt / distance } else { 0.0 };
        let at_speed = if stop_within.is_finite() { pace } else { 1.0 / v_max };
        // Braking at the limit toward a hold is not counted (`CONTRACTS.md` section 5).
        let braking_hard = stop_within.is_finite() && speed < v;
        let mut t_from = t0;
        let mut poses = Vec::with_capacity(waypoints.len());
        for w in waypoints {
            // Within the tick (no rounding past its end, where the next scan is).
            let t = (t0 + w.driven * at_speed).min(t0 + dt);
            if !braking_hard && self.hits_truth((from, t_from), (w.at, t)) {
                self.collisions += 1;
            }
            from = w.at;
            t_from = t;
            poses.push((t, Pose::new(w.at, self.pose.heading)));
        }
        self.speed = speed;
        self.pose.position = from;
        // The command holds: the rest of the path, the stop as far ahead as it still is.
        self.motion = Motion::Follow {
            path: follower.remaining(),
            stop_within: stop_within - distance,
        };
        let arrived = (!stop_within.is_finite() && follower.is_done()).then(|| poses.last().map_or(t0, |p| p.0));
        Progress {
            poses,
            along: distance,
            arrived,
        }
    }

    /// The unicycle body under a velocity command for `dt`: the command clamped to the body's limits, the
    /// speed ramped by at most `accel` per second between sub-steps of at most [`UNICYCLE_STEP_S`], each
    /// sub-step an exact arc checked against the true world.
    fn roll(&mut self, command: Twist, dt: Real) -> Progress {
        let r = &self.world.robot;
        let (v_cmd, w_cmd) = (
            command.v.clamp(0.0, r.speed),
            command.omega.clamp(-r.max_turn_rate, r.max_turn_rate),
        );
        let steps = (dt / UNICYCLE_STEP_S).ceil().max(1.0) as usize;
        let h = dt / steps as Real;
        let mut poses = Vec::with_capacity(steps);
        for k in 0..steps {
            let dv = (v_cmd - self.speed).clamp(-r.accel * h, r.accel * h);
            let v = self.speed + dv;
            // Slowing at the deceleration limit is braking (`CONTRACTS.md` section 5).
            let braking_hard = dv < 0.0 && -dv >= r.deceleration() * h * (1.0 - 1e-9);
            let t0 = self.t + h * k as Real;
            let (p, heading) = arc(self.pose.position, self.pose.heading, v, w_cmd, h);
            if !braking_hard && self.hits_arc(self.pose, v, w_cmd, (t0, h)) {
                self.collisions += 1;
            }
            self.pose = Pose::new(p, heading);
            self.speed = v;
            poses.push((t0 + h, self.pose));
        }
        Progress {
            poses,
            along: 0.0,
            arrived: None,
        }
    }

    /// True when the true disc, driven from `a` to `b` (each `(position, time)`, linearly between), touches
    /// an obstacle of the true world at its moment (moving ones included) or a wall.
    fn hits_truth(&self, (a, ta): (Point, Real), (b, tb): (Point, Real)) -> bool {
        let radius = self.world.robot.radius;
        let steps = ((b - a).norm() / COLLISION_STEP).ceil().max(1.0) as usize;
        (1..=steps).any(|k| {
            let s = k as Real / steps as Real;
            let (q, t) = (a + (b - a) * s, ta + (tb - ta) * s);
            self.truth.disc_hits(q, radius, t) && !newly_there(self.world, q, t)
        })
    }

    /// [`SimRobot::hits_truth`] along the exact arc from `pose` at speed `v` and turn rate `omega`, over
    /// `(t0, h)`.
    fn hits_arc(&self, pose: Pose, v: Real, omega: Real, (t0, h): (Real, Real)) -> bool {
        let radius = self.world.robot.radius;
        let steps = ((v * h) / COLLISION_STEP).ceil().max(1.0) as usize;
        (1..=steps).any(|k| {
            let s = h * k as Real / steps as Real;
            let (q, _) = arc(pose.position, pose.heading, v, omega, s);
            let t = t0 + s;
            self.truth.disc_hits(q, radius, t) && !newly_there(self.world, q, t)
        })
    }

    /// Sleeps until the wall clock catches up with robot time.
    fn pace(&self) {
        if let Some((start, t_start)) = self.paced {
            let left = self.t - t_start - start.elapsed().as_secs_f64();
            if left > 0.0 {
                std::thread::sleep(std::time::Duration::from_secs_f64(left));
            }
        }
    }
}

impl Robot for SimRobot<'_> {
    fn now(&self) -> Real {
        self.t
    }

    fn pose(&self) -> Pose {
        self.pose
    }

    fn speed(&self) -> Real {
        self.speed
    }

    fn follows_paths(&self) -> bool {
        self.world.robot.kinematics == Kinematics::Point
    }

    /// A scan of the true world when one is due (`robot.scan_rate` per second): the full turn of beams as the
    /// laser casts them (beam `k` at `2 pi k / n` in the map frame), no return as infinity.
    fn scans(&mut self) -> Vec<Scan> {
        if self.t + 1e-9 < self.next_scan {
            return Vec::new();
        }
        self.next_scan += self.scan_period;
        let ranges = self.laser.scan(&self.truth, self.pose.position, self.t, &mut self.rng);
        let n = ranges.len();
        vec![Scan {
            stamp: self.t,
            pose: self.pose,
            angle_min: -self.pose.heading,
            angle_increment: std::f64::consts::TAU / n as Real,
            range_min: 0.0,
            range_max: self.laser.range(),
            ranges: ranges.into_iter().map(|r| r.unwrap_or(Real::INFINITY)).collect(),
        }]
    }

    fn send(&mut self, motion: Motion) {
        self.motion = motion;
    }

    fn advance(&mut self, dt: Real) -> Progress {
        let motion = self.motion.clone();
        let progress = match (&motion, self.world.robot.kinematics) {
            (Motion::Follow { path, stop_within }, Kinematics::Point) => self.follow(path, *stop_within, dt),
            (Motion::Velocity(command), Kinematics::Unicycle) => self.roll(*command, dt),
            (_, Kinematics::Unicycle) => self.roll(Twist::default(), dt),
            (_, Kinematics::Point) => {
                // A point body stops at once.
                self.speed = 0.0;
                Progress::default()
            }
        };
        self.t += dt;
        self.pace();
        progress
    }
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

#[cfg(test)]
mod tests {
    use super::*;
    use tpp_geom::point;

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
}
