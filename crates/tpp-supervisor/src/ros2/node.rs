//! [`Ros2Robot`]: a ROS 2 robot behind the executive's [`Robot`] interface. It subscribes to `/scan`
//! (sensor-data QoS), the pose (`/odom`, or `/amcl_pose`), `/clock` with sim time and `/map` when asked;
//! it publishes `/cmd_vel` (Twist, or TwistStamped) at the control rate from its own thread, `/plan` on
//! every [`Robot::show_path`], and `/da_tpp/sensed` and `/da_tpp/events` for the recorder. Topics, QoS and
//! frames: `CONTRACTS.md` section 8.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use tpp_geom::{Point, Real};

use super::io::{lock, robot_time, CmdOutput, Io, PoseInput, Shared};
use super::latency::Latency;
use super::msgs::{Header, OccupancyGrid, PathMsg, Pose3, StringMsg};
use super::transport::{Participant, Pub, QosProfile, TransportError};
use super::watchdog::Watchdog;
use crate::executive::record::EventSink;
use crate::executive::robot::{Motion, Pose, Progress, Robot, Scan, Twist};
use crate::executive::trace::{Event, EventKind};

/// Wall time after which [`Robot::advance`] gives up on a clock that does not move.
pub const CLOCK_STALL: Duration = Duration::from_millis(500);

/// The node's settings (the flags of `da-tpp ros2`).
#[derive(Clone, Debug, PartialEq)]
pub struct NodeOptions {
    /// `ROS_DOMAIN_ID`.
    pub domain_id: u16,
    /// Take the time from `/clock` (`--use-sim-time`).
    pub use_sim_time: bool,
    /// Publish `geometry_msgs/TwistStamped` on `/cmd_vel` (`--stamped`).
    pub stamped: bool,
    /// Take the pose from `/amcl_pose` instead of `/odom`.
    pub amcl_pose: bool,
    /// Subscribe to `/map` (`--map-topic`).
    pub map_topic: bool,
    /// `/cmd_vel` messages per second.
    pub control_rate: Real,
    /// The laser's scan period, seconds (the watchdog allows 3 of them).
    pub scan_period: Real,
    /// Where the robot stands before the first pose arrives (the mission's start).
    pub start: Pose,
}

/// A ROS 2 robot.
pub struct Ros2Robot {
    participant: Participant,
    shared: Arc<Mutex<Shared>>,
    quit: Arc<AtomicBool>,
    io: Option<JoinHandle<()>>,
    plan: Pub<PathMsg>,
    sensed: Pub<OccupancyGrid>,
    events: Arc<Pub<StringMsg>>,
    options: NodeOptions,
    /// The robot's clock at the mission's `t = 0` ([`Ros2Robot::set_origin`]; 0 until then).
    origin: Real,
    /// The latest mission time the executive's clock can have reached: the largest [`Robot::now`] it was
    /// given, plus each tick's `dt` ([`Robot::advance`]).
    exec_clock: std::cell::Cell<Option<Real>>,
    /// Poses stamped at or before this are not reported (the executive may have recorded a stand there).
    floor: Real,
    /// The path last published on `/plan`.
    shown: Vec<Point>,
}

impl std::fmt::Debug for Ros2Robot {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Ros2Robot({:?}, {:?})", self.participant, self.options)
    }
}

impl Ros2Robot {
    /// Joins the domain, makes every endpoint and starts the input/output thread.
    ///
    /// # Errors
    /// When the transport cannot be set up.
    pub fn start(options: NodeOptions) -> Result<Self, TransportError> {
        let participant = Participant::new(options.domain_id)?;
        let pose = if options.amcl_pose {
            PoseInput::Amcl(participant.subscription("/amcl_pose", QosProfile::Default)?)
        } else {
            PoseInput::Odom(participant.subscription("/odom", QosProfile::Default)?)
        };
        let cmd = if options.stamped {
            CmdOutput::Stamped(participant.publisher("/cmd_vel", QosProfile::Default)?)
        } else {
            CmdOutput::Plain(participant.publisher("/cmd_vel", QosProfile::Default)?)
        };
        let events = Arc::new(participant.publisher("/da_tpp/events", QosProfile::Default)?);
        let io = Io {
            scan: participant.subscription("/scan", QosProfile::SensorData)?,
            pose,
            clock: if options.use_sim_time {
                Some(participant.subscription("/clock", QosProfile::Clock)?)
            } else {
                None
            },
            map: if options.map_topic {
                Some(participant.subscription("/map", QosProfile::Latched)?)
            } else {
                None
            },
            cmd,
            events: Arc::clone(&events),
            watchdog: Watchdog::new(options.scan_period),
            control_period: 1.0 / options.control_rate,
            epoch: Instant::now(),
        };
        // Every endpoint before the thread starts: a failure leaves no thread behind.
        let plan = participant.publisher("/plan", QosProfile::Default)?;
        let sensed = participant.publisher("/da_tpp/sensed", QosProfile::Latched)?;
        let shared = Arc::new(Mutex::new(Shared::default()));
        let quit = Arc::new(AtomicBool::new(false));
        let (s, q, sim) = (Arc::clone(&shared), Arc::clone(&quit), options.use_sim_time);
        let handle = std::thread::Builder::new()
            .name("ros2-io".into())
            .spawn(move || io.run(&s, &q, sim))
            .map_err(|e| TransportError(format!("cannot start the I/O thread: {e}")))?;
        Ok(Self {
            plan,
            sensed,
            participant,
            shared,
            quit,
            io: Some(handle),
            events,
            options,
            origin: 0.0,
            exec_clock: std::cell::Cell::new(None),
            floor: Real::NEG_INFINITY,
            shown: Vec::new(),
        })
    }

    /// Waits up to `timeout` for a pose and a scan (and a map, with `--map-topic`); true when they came.
    pub fn wait_for_inputs(&self, timeout: Duration) -> bool {
        let until = Instant::now() + timeout;
        while Instant::now() < until {
            {
                let s = lock(&self.shared);
                if s.pose.is_some() && s.scan_at.is_some() && (!self.options.map_topic || s.map.is_some()) {
                    return true;
                }
            }
            std::thread::sleep(Duration::from_millis(5));
        }
        false
    }

    /// The `/map` received, when one was.
    pub fn map(&self) -> Option<OccupancyGrid> {
        lock(&self.shared).map.clone()
    }

    /// True while the watchdog holds the robot at zero velocity.
    pub fn safety_stopped(&self) -> bool {
        lock(&self.shared).stopped
    }

    /// `/cmd_vel` messages published so far.
    pub fn commands_sent(&self) -> u64 {
        lock(&self.shared).commands_sent
    }

    /// Makes the robot's clock now the mission's `t = 0`: from then on [`Robot::now`], the scans' stamps and
    /// the poses of [`Robot::advance`] are mission seconds (the trace's), while the messages keep ROS time.
    /// The poses and scans received before are dropped.
    pub fn set_origin(&mut self) {
        let mut s = lock(&self.shared);
        self.origin = robot_time(&s, self.options.use_sim_time);
        s.poses.clear();
        s.scans.clear();
        self.exec_clock.set(None);
        self.floor = Real::NEG_INFINITY;
    }

    /// A sink for the executive's recorder: each trace event as one JSON line on `/da_tpp/events` (the
    /// fields of `CONTRACTS.md` section 5) as it happens; a blocking `obstacle_detected` and the correction
    /// or re-plan that answers it start the latency measurements ([`Ros2Robot::latency`]).
    pub fn event_sink(&self) -> EventSink<'static> {
        let (events, shared) = (Arc::clone(&self.events), Arc::clone(&self.shared));
        Box::new(move |e: &Event| {
            match e.kind {
                EventKind::ObstacleDetected if e.blocks_path == Some(true) => lock(&shared).latency.blocked(),
                EventKind::LocalCorrection | EventKind::GlobalReplan => lock(&shared).latency.corrected(),
                _ => {}
            }
            if let Ok(line) = serde_json::to_string(e) {
                let _ = events.publish(&StringMsg { data: line });
            }
        })
    }

    /// The latencies measured so far.
    pub fn latency(&self) -> Latency {
        lock(&self.shared).latency.clone()
    }

    /// Publishes one trace event (a JSON line, CONTRACTS.md section 5) on `/da_tpp/events`.
    ///
    /// # Errors
    /// When DDS cannot queue it.
    pub fn publish_event(&self, json_line: &str) -> Result<(), TransportError> {
        self.events.publish(&StringMsg {
            data: json_line.to_owned(),
        })
    }

    /// Publishes the robot's sensed cells on `/da_tpp/sensed`.
    ///
    /// # Errors
    /// When DDS cannot queue it.
    pub fn publish_sensed(&self, grid: &OccupancyGrid) -> Result<(), TransportError> {
        self.sensed.publish(grid)
    }

    fn now_of(&self, s: &Shared) -> Real {
        robot_time(s, self.options.use_sim_time) - self.origin
    }
}

impl Drop for Ros2Robot {
    fn drop(&mut self) {
        self.quit.store(true, Ordering::Relaxed);
        if let Some(handle) = self.io.take() {
            let _ = handle.join();
        }
    }
}

/// `nav_msgs/Path` of a polyline in the map frame at time `t`, each pose facing along its segment.
pub fn path_message(path: &[Point], t: Real) -> PathMsg {
    let header = Header::new(t, "map");
    let poses = path
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let d = match (path.get(k + 1), k.checked_sub(1).map(|j| path[j])) {
                (Some(next), _) => *next - *p,
                (None, Some(prev)) => *p - prev,
                (None, None) => tpp_geom::Vector::zeros(),
            };
            let yaw = if d.norm() > 0.0 { d.y.atan2(d.x) } else { 0.0 };
            (header.clone(), Pose3::planar(p.x, p.y, yaw))
        })
        .collect();
    PathMsg { header, poses }
}

impl Robot for Ros2Robot {
    fn now(&self) -> Real {
        let now = self.now_of(&lock(&self.shared));
        self.exec_clock
            .set(Some(self.exec_clock.get().map_or(now, |c| c.max(now))));
        now
    }

    fn pose(&self) -> Pose {
        lock(&self.shared).pose.map_or(self.options.start, |p| p.1)
    }

    fn speed(&self) -> Real {
        lock(&self.shared).speed
    }

    fn follows_paths(&self) -> bool {
        false
    }

    fn scans(&mut self) -> Vec<Scan> {
        let mut s = lock(&self.shared);
        let mut scans = std::mem::take(&mut s.scans);
        if let Some(last) = scans.last() {
            s.latency.last_scan = Some(last.stamp);
        }
        drop(s);
        for scan in &mut scans {
            scan.stamp -= self.origin;
        }
        scans
    }

    fn send(&mut self, motion: Motion) {
        let command = match motion {
            Motion::Velocity(t) if t.v.is_finite() && t.omega.is_finite() => t,
            Motion::Velocity(_) | Motion::Stop => Twist::default(),
            Motion::Follow { .. } => {
                // This robot takes velocity commands only (follows_paths is false): stand rather than guess.
                let _ = self.publish_event(
                    r#"{"kind":"refused_motion","reason":"a ROS 2 robot takes velocity commands, not paths"}"#,
                );
                Twist::default()
            }
        };
        let mut s = lock(&self.shared);
        s.command = command;
        s.dirty = true;
    }

    /// Waits on the robot's clock for the end of the tick: `dt` after the executive's clock (its largest
    /// [`Robot::now`] plus the ticks since), which is at once when a tick planned past it (the ticks do not
    /// pile up). The poses come in mission time, each later than the last tick's end (a pose that arrives
    /// after its tick is dropped: the executive may have recorded the robot standing then). When the clock
    /// stands still for [`CLOCK_STALL`] of wall time (no `/clock` any more), it returns early so that the
    /// executive is not stuck.
    fn advance(&mut self, dt: Real) -> Progress {
        let now = self.now_of(&lock(&self.shared));
        let until = self.exec_clock.get().unwrap_or(now) + dt;
        self.exec_clock.set(Some(until));
        let mut progress = Progress::default();
        let (mut last, mut moved) = (now, Instant::now());
        loop {
            {
                let mut s = lock(&self.shared);
                let (origin, floor) = (self.origin, self.floor);
                progress.poses.extend(
                    s.poses
                        .drain(..)
                        .map(|(t, p)| (t - origin, p))
                        .filter(|&(t, _)| t > floor),
                );
                if let Some(&(t, _)) = progress.poses.last() {
                    self.floor = t;
                }
                let now = self.now_of(&s);
                if now >= until || moved.elapsed() > CLOCK_STALL {
                    self.floor = self.floor.max(until);
                    return progress;
                }
                if now > last {
                    (last, moved) = (now, Instant::now());
                }
            }
            std::thread::sleep(Duration::from_micros(500));
        }
    }

    /// Publishes `path` on `/plan` when it differs from the last one published.
    fn show_path(&mut self, path: &[Point]) {
        if path == self.shown.as_slice() {
            return;
        }
        self.shown = path.to_vec();
        let mut s = lock(&self.shared);
        let t = robot_time(&s, self.options.use_sim_time);
        if self.plan.publish(&path_message(path, t)).is_ok() {
            s.latency.plan(t);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ros2::io::scan_of;
    use crate::ros2::msgs::LaserScan;
    use tpp_geom::point;

    #[test]
    fn a_path_message_faces_along_each_segment_in_the_map_frame() {
        let m = path_message(&[point(0.0, 0.0), point(1.0, 1.0), point(1.0, 3.0)], 2.5);
        assert_eq!(m.header.frame_id, "map");
        assert_eq!(m.header.stamp.secs(), 2.5);
        let yaws: Vec<f64> = m.poses.iter().map(|p| p.1.yaw()).collect();
        let q = std::f64::consts::FRAC_PI_4;
        assert!((yaws[0] - q).abs() < 1e-12 && (yaws[1] - 2.0 * q).abs() < 1e-12 && (yaws[2] - 2.0 * q).abs() < 1e-12);
        assert_eq!(m.poses[2].1.position, [1.0, 3.0, 0.0]);
        assert!(path_message(&[], 0.0).poses.is_empty());
        assert_eq!(path_message(&[point(4.0, 5.0)], 0.0).poses[0].1.yaw(), 0.0);
    }

    #[test]
    fn a_scan_keeps_its_fan_and_a_broken_one_is_refused() {
        let msg = LaserScan {
            angle_min: -1.0,
            angle_increment: 0.5,
            range_min: 0.1,
            range_max: 5.0,
            ranges: vec![1.0, f32::INFINITY, 0.05],
            ..LaserScan::default()
        };
        let pose = Pose::new(point(1.0, 2.0), 0.5);
        let scan = scan_of(&msg, pose).unwrap();
        assert_eq!(scan.returns(), vec![Some(1.0), None, None]);
        assert_eq!(scan.pose, pose);
        assert!(scan_of(
            &LaserScan {
                ranges: vec![],
                ..msg.clone()
            },
            pose
        )
        .is_err());
        assert!(scan_of(
            &LaserScan {
                angle_increment: f32::NAN,
                ..msg.clone()
            },
            pose
        )
        .is_err());
        assert!(scan_of(&LaserScan { range_max: 0.0, ..msg }, pose).is_err());
    }
}
