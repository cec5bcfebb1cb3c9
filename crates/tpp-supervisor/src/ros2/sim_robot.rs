//! `da-tpp sim-robot WORLD --ros2`: the simulator's true world ([`TrueWorld`], movers included), its laser
//! ([`Laser`]) and a unicycle body behind ROS 2 topics, for trying the node without a robot. It publishes
//! `/scan` (sensor-data QoS, frame `base_link`), `/odom` (the true pose, frame `map`, child `base_link`),
//! `/map` (the world's known obstacles, latched) and `/clock`, and drives the body with the `/cmd_vel` it
//! receives (Twist, or TwistStamped with `--stamped`). With `--real-time` simulated time follows the wall
//! clock; without it, time moves one control period per `/cmd_vel` received (lock-step with the node).

use std::time::{Duration, Instant};

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use tpp_geom::{point, Laser, Real, TrueWorld, World};

use super::grid::known_map;
use super::msgs::{Clock, Header, LaserScan, OccupancyGrid, Odometry, Pose3, PoseWithCovariance, Time};
use super::msgs::{Twist3, TwistStamped};
use super::transport::{Participant, Pub, QosProfile, Sub, TransportError};
use crate::executive::robot::{Pose, Twist};

/// The body's turn-rate limit, rad/s (issue 22's default `max_turn_rate`).
pub const MAX_TURN_RATE: Real = 1.5;
/// Seconds without a `/cmd_vel` after which the body brakes to a stand (real-time mode).
pub const CMD_TIMEOUT_S: Real = 0.5;
/// Simulated seconds per physics tick.
pub const TICK_S: Real = 0.01;

/// A unicycle's state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Body {
    /// Where and which way.
    pub pose: Pose,
    /// Forward speed, m/s.
    pub v: Real,
    /// Turn rate, rad/s.
    pub omega: Real,
}

/// One tick of the body: the command is clamped to `0 <= v <= max_speed`, `|omega| <= max_turn`, the speed
/// changes by at most `accel * dt`, then the body drives the exact arc of `(v, omega)` for `dt`. The one
/// function to swap for the executive's body model when it lands.
pub fn integrate(body: &mut Body, cmd: Twist, dt: Real, max_speed: Real, max_turn: Real, accel: Real) {
    let target = if cmd.v.is_finite() {
        cmd.v.clamp(0.0, max_speed)
    } else {
        0.0
    };
    let step = accel * dt;
    body.v = (body.v + (target - body.v).clamp(-step, step)).clamp(0.0, max_speed);
    body.omega = if cmd.omega.is_finite() {
        cmd.omega.clamp(-max_turn, max_turn)
    } else {
        0.0
    };
    let th = body.pose.heading;
    let (x, y) = (body.pose.position.x, body.pose.position.y);
    let (nx, ny, nth) = if body.omega.abs() < 1e-9 {
        (x + body.v * dt * th.cos(), y + body.v * dt * th.sin(), th)
    } else {
        let r = body.v / body.omega;
        let nth = th + body.omega * dt;
        (x + r * (nth.sin() - th.sin()), y - r * (nth.cos() - th.cos()), nth)
    };
    let nth = (nth + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
    body.pose = Pose::new(point(nx, ny), nth);
}

/// Settings of `sim-robot --ros2`.
#[derive(Clone, Debug, PartialEq)]
pub struct SimRobotOptions {
    /// `ROS_DOMAIN_ID`.
    pub domain_id: u16,
    /// Pace to the wall clock.
    pub real_time: bool,
    /// Take `geometry_msgs/TwistStamped` on `/cmd_vel`.
    pub stamped: bool,
    /// Simulated seconds per received command in lock-step mode.
    pub control_period: Real,
    /// Stop after this many simulated seconds (infinite: until interrupted).
    pub duration: Real,
    /// Seed of the laser's noise.
    pub seed: u64,
}

/// What a `sim-robot` run did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SimRobotSummary {
    /// Simulated seconds run.
    pub t: Real,
    /// Contacts with the true world begun.
    pub collisions: u32,
    /// Scans published.
    pub scans: u64,
    /// `/cmd_vel` messages received.
    pub commands: u64,
    /// Where the body ended.
    pub pose: Option<Pose>,
}

enum CmdInput {
    Plain(Sub<Twist3>),
    Stamped(Sub<TwistStamped>),
}

impl CmdInput {
    fn take(&mut self) -> Vec<Twist> {
        let planar = |t: Twist3| Twist {
            v: t.linear[0],
            omega: t.angular[2],
        };
        match self {
            Self::Plain(s) => s.take().into_iter().flatten().map(planar).collect(),
            Self::Stamped(s) => s.take().into_iter().flatten().map(|m| planar(m.twist)).collect(),
        }
    }
}

struct Outputs {
    scan: Pub<LaserScan>,
    odom: Pub<Odometry>,
    clock: Pub<Clock>,
    _map: Pub<OccupancyGrid>,
}

/// The `LaserScan` of one scan of the world-frame laser from `pose`: beam `k` points at `2 pi k / n` in the
/// map frame, so in the robot's frame the fan starts at `-heading`. No return is `+inf` (REP 117).
pub fn laser_message(laser: &Laser, ranges: &[Option<Real>], pose: Pose, t: Real, scan_period: Real) -> LaserScan {
    let n = ranges.len().max(1);
    let inc = std::f64::consts::TAU / n as Real;
    let start = -pose.heading;
    LaserScan {
        header: Header::new(t, "base_link"),
        angle_min: start as f32,
        angle_max: (start + inc * (n - 1) as Real) as f32,
        angle_increment: inc as f32,
        time_increment: 0.0,
        scan_time: scan_period as f32,
        range_min: 0.0,
        range_max: laser.range() as f32,
        ranges: ranges.iter().map(|r| r.map_or(f32::INFINITY, |r| r as f32)).collect(),
        intensities: Vec::new(),
    }
}

fn odometry(body: &Body, t: Real) -> Odometry {
    let p = body.pose;
    Odometry {
        header: Header::new(t, "map"),
        child_frame_id: "base_link".into(),
        pose: PoseWithCovariance {
            pose: Pose3::planar(p.position.x, p.position.y, p.heading),
            covariance: [0.0; 36],
        },
        twist: Twist3::planar(body.v, body.omega),
        twist_covariance: [0.0; 36],
    }
}

/// Runs the simulated robot until `options.duration` or an interrupt.
///
/// # Errors
/// When the transport cannot be set up.
pub fn run(world: &World, options: &SimRobotOptions) -> Result<SimRobotSummary, TransportError> {
    let dds = Participant::new(options.domain_id)?;
    let mut cmd_in = if options.stamped {
        CmdInput::Stamped(dds.subscription("/cmd_vel", QosProfile::Default)?)
    } else {
        CmdInput::Plain(dds.subscription("/cmd_vel", QosProfile::Default)?)
    };
    let out = Outputs {
        scan: dds.publisher("/scan", QosProfile::SensorData)?,
        odom: dds.publisher("/odom", QosProfile::Default)?,
        clock: dds.publisher("/clock", QosProfile::Default)?,
        _map: dds.publisher("/map", QosProfile::Latched)?,
    };
    out._map.publish(&known_map(world, world.robot.sensor_cell, 0.0))?;
    let truth = TrueWorld::new(world);
    let laser = Laser::of_robot(&world.robot);
    let mut rng = ChaCha8Rng::seed_from_u64(options.seed);
    let start = world.landmarks[world.mission.start.index()].at;
    let mut body = Body {
        pose: Pose::new(start, 0.0),
        v: 0.0,
        omega: 0.0,
    };
    let robot = world.robot;
    let scan_period = 1.0 / robot.scan_rate;
    let (mut t, mut next_scan, mut budget) = (0.0, 0.0, 0.0);
    let (mut cmd, mut cmd_at) = (Twist::default(), 0.0);
    let (mut summary, mut touching) = (SimRobotSummary::default(), false);
    let wall = Instant::now();
    while t < options.duration && !crate::interrupt::requested() {
        let got = cmd_in.take();
        summary.commands += got.len() as u64;
        if let Some(last) = got.last() {
            (cmd, cmd_at) = (*last, t);
        }
        if options.real_time {
            let ahead = t - wall.elapsed().as_secs_f64();
            if ahead > 0.0 {
                std::thread::sleep(Duration::from_secs_f64(ahead.min(TICK_S)));
                continue;
            }
            if t - cmd_at > CMD_TIMEOUT_S {
                cmd = Twist::default();
            }
        } else {
            budget += got.len() as Real * options.control_period;
            if budget < TICK_S {
                std::thread::sleep(Duration::from_millis(1));
                continue;
            }
            budget -= TICK_S;
        }
        if t >= next_scan {
            let ranges = laser.scan(&truth, body.pose.position, t, &mut rng);
            out.scan
                .publish(&laser_message(&laser, &ranges, body.pose, t, scan_period))?;
            summary.scans += 1;
            next_scan += scan_period;
        }
        integrate(&mut body, cmd, TICK_S, robot.speed, MAX_TURN_RATE, robot.braking);
        t += TICK_S;
        let hit = truth.disc_hits(body.pose.position, robot.radius, t);
        summary.collisions += u32::from(hit && !touching);
        touching = hit;
        out.odom.publish(&odometry(&body, t))?;
        out.clock.publish(&Clock {
            clock: Time::from_secs(t),
        })?;
    }
    summary.t = t;
    summary.pose = Some(body.pose);
    Ok(summary)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn body(heading: Real) -> Body {
        Body {
            pose: Pose::new(point(1.0, 2.0), heading),
            v: 0.0,
            omega: 0.0,
        }
    }

    #[test]
    fn a_quarter_turn_ends_on_the_circle_exactly() {
        // Already at speed: v = 1, omega = 1 for pi/2 s is a quarter circle of radius 1.
        let mut b = Body { v: 1.0, ..body(0.0) };
        let steps = 1000;
        for _ in 0..steps {
            integrate(
                &mut b,
                Twist { v: 1.0, omega: 1.0 },
                std::f64::consts::FRAC_PI_2 / steps as Real,
                2.0,
                1.5,
                1.0,
            );
        }
        assert!((b.pose.position - point(2.0, 3.0)).norm() < 1e-12, "{b:?}");
        assert!((b.pose.heading - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    }

    proptest! {
        #[test]
        fn limits_hold_and_a_straight_line_is_exact(v in -5.0..5.0f64, w in -5.0..5.0f64, h in -3.0..3.0f64) {
            let mut b = body(h);
            let before = b;
            integrate(&mut b, Twist { v, omega: w }, 0.1, 1.0, 1.5, 2.0);
            prop_assert!(b.v >= 0.0 && b.v <= 1.0 && b.v <= 0.2 + 1e-12);
            prop_assert!(b.omega.abs() <= 1.5);
            let travelled = (b.pose.position - before.pose.position).norm();
            prop_assert!(travelled <= b.v * 0.1 + 1e-12);
            let mut s = body(h);
            s.v = 0.5;
            integrate(&mut s, Twist { v: 0.5, omega: 0.0 }, 0.2, 1.0, 1.5, 2.0);
            let want = point(1.0 + 0.1 * h.cos(), 2.0 + 0.1 * h.sin());
            prop_assert!((s.pose.position - want).norm() < 1e-12);
        }
    }
}
