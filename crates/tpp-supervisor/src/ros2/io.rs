//! The node's input/output thread: it drains the subscriptions every millisecond, keeps the latest poses,
//! queues the scans (in the map frame, at the pose of their stamp), runs the [`Watchdog`], and publishes `/cmd_vel` every control
//! period and at once when the command changes. It runs apart from the executive so that a stop for stale
//! input never waits on planning.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::{Duration, Instant};

use tpp_geom::{point, Real};

use super::history::PoseHistory;
use super::msgs::{Clock, Header, LaserScan, OccupancyGrid, Odometry, PoseWithCovarianceStamped};
use super::msgs::{StringMsg, Twist3, TwistStamped};
use super::transport::{Pub, Sub};
use super::watchdog::Watchdog;
use crate::executive::robot::{Pose, Scan, Twist};

/// How often the thread looks at its inputs.
const POLL: Duration = Duration::from_millis(1);

/// What the thread shares with the executive's side.
#[derive(Debug, Default)]
pub struct Shared {
    /// Latest pose, its time on the robot's clock, and when it arrived (monotonic seconds).
    pub pose: Option<(Real, Pose, Real)>,
    /// Forward speed from the odometry.
    pub speed: Real,
    /// Poses received since the executive last asked, with their times.
    pub poses: Vec<(Real, Pose)>,
    /// The last poses by stamp, to place scans and to measure a speed the pose source does not carry.
    pub history: PoseHistory,
    /// Scans received since the executive last asked.
    pub scans: Vec<Scan>,
    /// When the last scan arrived (monotonic seconds).
    pub scan_at: Option<Real>,
    /// Latest `/clock`, seconds.
    pub clock: Option<Real>,
    /// The first (or latest) `/map`.
    pub map: Option<OccupancyGrid>,
    /// The velocity the executive asked for.
    pub command: Twist,
    /// Set by the executive's side when `command` changed (publish at once).
    pub dirty: bool,
    /// True while the watchdog holds the robot.
    pub stopped: bool,
    /// `/cmd_vel` messages published so far.
    pub commands_sent: u64,
    /// Topics whose malformed messages were warned about (one warning each).
    pub warned: Vec<String>,
    /// Stamp differences of the answers to blocking scans.
    pub latency: super::latency::Latency,
}

/// Locks the shared state (a poisoned lock is taken over: the data stays usable).
pub fn lock(shared: &Mutex<Shared>) -> MutexGuard<'_, Shared> {
    shared.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// A pose as received: its header, the pose, and the forward speed (NaN when the message has none).
type PoseReading = (Header, super::msgs::Pose3, Real);

/// Where the pose comes from.
pub enum PoseInput {
    /// `nav_msgs/Odometry` (in the map frame).
    Odom(Sub<Odometry>),
    /// `geometry_msgs/PoseWithCovarianceStamped` (AMCL).
    Amcl(Sub<PoseWithCovarianceStamped>),
}

/// How velocity goes out.
pub enum CmdOutput {
    /// `geometry_msgs/Twist`.
    Plain(Pub<Twist3>),
    /// `geometry_msgs/TwistStamped` (Jazzy's Nav2), frame `base_link`.
    Stamped(Pub<TwistStamped>),
}

/// The thread's endpoints and settings.
pub struct Io {
    /// Laser scans.
    pub scan: Sub<LaserScan>,
    /// The pose.
    pub pose: PoseInput,
    /// `/clock`, with `--use-sim-time`.
    pub clock: Option<Sub<Clock>>,
    /// `/map`, with `--map-topic`.
    pub map: Option<Sub<OccupancyGrid>>,
    /// `/cmd_vel`.
    pub cmd: CmdOutput,
    /// `/da_tpp/events`.
    pub events: Arc<Pub<StringMsg>>,
    /// The watchdog.
    pub watchdog: Watchdog,
    /// Seconds between two `/cmd_vel`.
    pub control_period: Real,
    /// The monotonic clock's origin.
    pub epoch: Instant,
}

/// The robot's clock: `/clock` when sim time is used (0 before the first), else the wall clock (Unix
/// seconds, the stamps ROS 2 writes).
pub fn robot_time(shared: &Shared, sim_time: bool) -> Real {
    if sim_time {
        shared.clock.unwrap_or(0.0)
    } else {
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0.0, |d| d.as_secs_f64())
    }
}

/// One warning per topic for a malformed message, on stderr and on the events topic.
fn warn_malformed(shared: &Arc<Mutex<Shared>>, events: &Pub<StringMsg>, topic: &str, why: &str) {
    let mut s = lock(shared);
    if s.warned.iter().any(|t| t == topic) {
        return;
    }
    s.warned.push(topic.to_owned());
    drop(s);
    eprintln!("da-tpp: dropped a malformed message on {topic} ({why}); later ones are dropped silently");
    let line = serde_json::json!({"kind": "malformed_message", "topic": topic, "error": why}).to_string();
    let _ = events.publish(&StringMsg { data: line });
}

/// A scan in the map frame, taken from `pose` (the laser at the robot's centre, facing its heading: the
/// pose of the robot at the scan's stamp, [`PoseHistory::at`]).
pub fn scan_of(msg: &LaserScan, pose: Pose) -> Result<Scan, &'static str> {
    let finite = [msg.angle_min, msg.angle_increment, msg.range_min, msg.range_max]
        .iter()
        .all(|v| v.is_finite());
    if !finite || msg.ranges.is_empty() || msg.range_max <= 0.0 {
        return Err("a LaserScan without finite angles, ranges or range limits");
    }
    Ok(Scan {
        stamp: msg.header.stamp.secs(),
        pose,
        angle_min: Real::from(msg.angle_min),
        angle_increment: Real::from(msg.angle_increment),
        range_min: Real::from(msg.range_min),
        range_max: Real::from(msg.range_max),
        ranges: msg.ranges.iter().map(|&r| Real::from(r)).collect(),
    })
}

impl Io {
    fn mono(&self) -> Real {
        self.epoch.elapsed().as_secs_f64()
    }

    /// Runs until `quit` is set.
    pub fn run(mut self, shared: &Arc<Mutex<Shared>>, quit: &AtomicBool, sim_time: bool) {
        let mut last_sent = f64::NEG_INFINITY;
        while !quit.load(Ordering::Relaxed) {
            self.drain(shared);
            let mono = self.mono();
            let (scan_at, pose_at, t) = {
                let s = lock(shared);
                (s.scan_at, s.pose.map(|p| p.2), robot_time(&s, sim_time))
            };
            if let Some(event) = self.watchdog.check(mono, scan_at, pose_at, t) {
                eprintln!("da-tpp: {}", event.json());
                let _ = self.events.publish(&StringMsg { data: event.json() });
                lock(shared).dirty = true;
            }
            let (dirty, command) = {
                let mut s = lock(shared);
                s.stopped = self.watchdog.stopped();
                (std::mem::take(&mut s.dirty), s.command)
            };
            if dirty || mono - last_sent >= self.control_period {
                let out = if self.watchdog.stopped() {
                    Twist::default()
                } else {
                    command
                };
                self.publish_cmd(out, t);
                last_sent = mono;
                let mut s = lock(shared);
                s.commands_sent += 1;
                if dirty && !self.watchdog.stopped() {
                    s.latency.command(t);
                }
            }
            std::thread::sleep(POLL);
        }
        // Leave the robot standing.
        self.publish_cmd(Twist::default(), robot_time(&lock(shared), sim_time));
    }

    fn publish_cmd(&self, cmd: Twist, t: Real) {
        let twist = Twist3::planar(cmd.v, cmd.omega);
        let _ = match &self.cmd {
            CmdOutput::Plain(p) => p.publish(&twist),
            CmdOutput::Stamped(p) => p.publish(&TwistStamped {
                header: Header::new(t, "base_link"),
                twist,
            }),
        };
    }

    fn drain(&mut self, shared: &Arc<Mutex<Shared>>) {
        let mono = self.mono();
        if let Some(clock) = &mut self.clock {
            for m in clock.take() {
                match m {
                    Ok(c) => lock(shared).clock = Some(c.clock.secs()),
                    Err(e) => warn_malformed(shared, &self.events, "/clock", &e.to_string()),
                }
            }
        }
        self.drain_pose(shared, mono);
        let topic = self.scan.topic().to_owned();
        for m in self.scan.take() {
            let stamp = m.as_ref().map_or(0.0, |msg| msg.header.stamp.secs());
            let pose = lock(shared).history.at(stamp);
            match (m, pose) {
                (Ok(msg), Some(pose)) => match scan_of(&msg, pose) {
                    Ok(scan) => {
                        let mut s = lock(shared);
                        s.scans.push(scan);
                        s.scan_at = Some(mono);
                    }
                    Err(why) => warn_malformed(shared, &self.events, &topic, why),
                },
                // A scan before any pose cannot be placed in the map: it is not counted.
                (Ok(_), None) => {}
                (Err(e), _) => warn_malformed(shared, &self.events, &topic, &e.to_string()),
            }
        }
        if let Some(map) = &mut self.map {
            let topic = map.topic().to_owned();
            for m in map.take() {
                match m {
                    Ok(g) if g.data.len() as u64 == u64::from(g.width) * u64::from(g.height) => {
                        lock(shared).map = Some(g);
                    }
                    Ok(_) => warn_malformed(shared, &self.events, &topic, "data is not width x height"),
                    Err(e) => warn_malformed(shared, &self.events, &topic, &e.to_string()),
                }
            }
        }
    }

    fn drain_pose(&mut self, shared: &Arc<Mutex<Shared>>, mono: Real) {
        let (topic, got): (String, Vec<Result<PoseReading, String>>) = match &mut self.pose {
            PoseInput::Odom(sub) => (
                sub.topic().to_owned(),
                sub.take()
                    .into_iter()
                    .map(|m| {
                        m.map(|o| (o.header, o.pose.pose, o.twist.linear[0]))
                            .map_err(|e| e.to_string())
                    })
                    .collect(),
            ),
            PoseInput::Amcl(sub) => (
                sub.topic().to_owned(),
                sub.take()
                    .into_iter()
                    .map(|m| m.map(|p| (p.header, p.pose.pose, Real::NAN)).map_err(|e| e.to_string()))
                    .collect(),
            ),
        };
        for m in got {
            match m {
                Ok((header, p, v)) => {
                    let pose = Pose::new(point(p.position[0], p.position[1]), p.yaw());
                    if !(pose.position.x.is_finite() && pose.position.y.is_finite() && pose.heading.is_finite()) {
                        warn_malformed(shared, &self.events, &topic, "a pose that is not finite");
                        continue;
                    }
                    let t = header.stamp.secs();
                    let mut s = lock(shared);
                    s.pose = Some((t, pose, mono));
                    s.poses.push((t, pose));
                    s.history.push(t, pose);
                    if v.is_finite() {
                        s.speed = v.abs();
                    } else if let Some(speed) = s.history.speed() {
                        s.speed = speed;
                    }
                }
                Err(e) => warn_malformed(shared, &self.events, &topic, &e),
            }
        }
    }
}
