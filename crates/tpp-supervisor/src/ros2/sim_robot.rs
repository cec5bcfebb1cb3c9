//! `da-tpp sim-robot WORLD --ros2`: the simulator's robot ([`SimRobot`]: the true world, movers included,
//! its laser and noise, the unicycle body of [`crate::sim::body`] with the world's speed, turn-rate and
//! acceleration limits, and its collision count) behind ROS 2 topics, for trying the node without a robot. It publishes
//! `/scan` (sensor-data QoS, frame `base_link`), `/odom` (the true pose, frame `map`, child `base_link`),
//! `/map` (the world's known obstacles, latched) and `/clock`, and drives the body with the `/cmd_vel` it
//! receives (Twist, or TwistStamped with `--stamped`). With `--real-time` simulated time follows the wall
//! clock; without it, time moves one control period per `/cmd_vel` received (lock-step with the node).

use std::time::Duration;

use tpp_geom::{Kinematics, ObstacleSet, Real, Space, World};

use super::grid::known_map;
use super::msgs::{Clock, Header, LaserScan, OccupancyGrid, Odometry, Pose3, PoseWithCovariance, Time};
use super::msgs::{Twist3, TwistStamped};
use super::transport::{Participant, Pub, QosProfile, Sub, TransportError};
use crate::executive::robot::{Motion, Pose, Robot, Scan, Twist};
use crate::sim::robot::SimRobot;

/// Seconds without a `/cmd_vel` after which the body brakes to a stand (real-time mode).
pub const CMD_TIMEOUT_S: Real = 0.5;
/// Simulated seconds per physics tick (the simulator's unicycle sub-step).
pub const TICK_S: Real = 0.01;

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
    pub collisions: u64,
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

/// The `LaserScan` of one scan of the simulated laser (its fan is given relative to the heading, as
/// `LaserScan` wants it). No return is `+inf` (REP 117).
pub fn laser_message(scan: &Scan, scan_period: Real) -> LaserScan {
    let n = scan.ranges.len().max(1);
    LaserScan {
        header: Header::new(scan.stamp, "base_link"),
        angle_min: scan.angle_min as f32,
        angle_max: (scan.angle_min + scan.angle_increment * (n - 1) as Real) as f32,
        angle_increment: scan.angle_increment as f32,
        time_increment: 0.0,
        scan_time: scan_period as f32,
        range_min: scan.range_min as f32,
        range_max: scan.range_max as f32,
        ranges: scan.ranges.iter().map(|&r| r as f32).collect(),
        intensities: Vec::new(),
    }
}

fn odometry(p: Pose, v: Real, omega: Real, t: Real) -> Odometry {
    Odometry {
        header: Header::new(t, "map"),
        child_frame_id: "base_link".into(),
        pose: PoseWithCovariance {
            pose: Pose3::planar(p.position.x, p.position.y, p.heading),
            covariance: [0.0; 36],
        },
        twist: Twist3::planar(v, omega),
        twist_covariance: [0.0; 36],
    }
}

/// The world `sim-robot` simulates: `world` with a unicycle body (a ROS 2 base takes velocity commands).
pub fn unicycle_world(world: &World) -> World {
    let mut w = world.clone();
    w.robot.kinematics = Kinematics::Unicycle;
    w
}

/// Runs the simulated robot until `options.duration` or an interrupt. `world` should have a unicycle body
/// ([`unicycle_world`]); a point body takes no velocity commands and stands.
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
    let statics = Space::from_world(world, ObstacleSet::Known);
    let start = world.landmarks[world.mission.start.index()].at;
    let pose = Pose::new(start, world.mission.start_heading.unwrap_or(0.0));
    let mut robot = SimRobot::new(world, &statics, options.seed, (0.0, pose), options.real_time);
    let scan_period = 1.0 / world.robot.scan_rate;
    let (mut budget, mut cmd, mut cmd_at) = (0.0, Twist::default(), 0.0);
    let mut summary = SimRobotSummary::default();
    while robot.now() < options.duration && !crate::interrupt::requested() {
        let t = robot.now();
        let got = cmd_in.take();
        summary.commands += got.len() as u64;
        if let Some(last) = got.last() {
            // A command that is not finite is a stop.
            let ok = last.v.is_finite() && last.omega.is_finite();
            (cmd, cmd_at) = (if ok { *last } else { Twist::default() }, t);
        }
        if options.real_time {
            if t - cmd_at > CMD_TIMEOUT_S {
                cmd = Twist::default();
            }
        } else {
            budget += got.len() as Real * options.control_period;
            if budget < TICK_S - 1e-12 {
                std::thread::sleep(Duration::from_millis(1));
                continue;
            }
            budget -= TICK_S;
        }
        for scan in robot.scans() {
            out.scan.publish(&laser_message(&scan, scan_period))?;
            summary.scans += 1;
        }
        robot.send(Motion::Velocity(cmd));
        // Paced to the wall clock by the simulated robot itself in real-time mode.
        robot.advance(TICK_S);
        let omega = cmd.omega.clamp(-world.robot.max_turn_rate, world.robot.max_turn_rate);
        out.odom
            .publish(&odometry(robot.pose(), robot.speed(), omega, robot.now()))?;
        out.clock.publish(&Clock {
            clock: Time::from_secs(robot.now()),
        })?;
    }
    summary.t = robot.now();
    summary.collisions = robot.collisions();
    summary.pose = Some(robot.pose());
    Ok(summary)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::fixture;

    /// The simulated laser's fan, relative to the heading, comes out as `LaserScan` has it.
    #[test]
    fn a_scan_message_keeps_the_fan_and_no_returns_are_infinite() {
        let world = unicycle_world(&fixture("warehouse.toml"));
        let statics = Space::from_world(&world, ObstacleSet::Known);
        let start = world.landmarks[world.mission.start.index()].at;
        let mut robot = SimRobot::new(&world, &statics, 1, (0.0, Pose::new(start, 0.5)), false);
        let scan = robot.scans().pop().expect("a scan is due at the start");
        let msg = laser_message(&scan, 0.1);
        assert_eq!(msg.ranges.len(), scan.ranges.len());
        assert_eq!(Real::from(msg.angle_min), Real::from(-0.5f32));
        assert!(msg
            .ranges
            .iter()
            .all(|r| r.is_infinite() || (*r >= 0.0 && *r <= msg.range_max)));
        assert_eq!(msg.header.frame_id, "base_link");
    }
}
