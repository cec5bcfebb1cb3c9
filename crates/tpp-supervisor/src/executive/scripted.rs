//! A scripted robot: the executive's logic without the simulator. It is an ideal point that drives the
//! paths it is sent at its speed and stands dead at their stops (no braking, no collisions, no noise), and
//! its scans come from a script: recorded scans replayed at their stamps, or a function of the time and
//! the pose (a test casts them against a few shapes). It keeps every command it was sent.

use std::collections::VecDeque;

use tpp_geom::{Point, Real};

use super::path::Follower;
use super::robot::{Motion, Pose, Progress, Robot, Scan};

/// A script of scans: what the robot hands the executive.
pub enum ScanScript {
    /// Recorded scans, each handed out once its stamp has come (its pose as recorded).
    Recorded(VecDeque<Scan>),
    /// Scans made on the spot, every scan period, from the robot's time and pose.
    Live(Box<dyn FnMut(Real, Pose) -> Option<Scan>>),
}

/// The scripted robot; see the module docs.
pub struct ScriptedRobot {
    t: Real,
    pose: Pose,
    top_speed: Real,
    speed: Real,
    scan_period: Real,
    next_scan: Real,
    script: ScanScript,
    motion: Motion,
    /// Every command received, with the time it came.
    pub sent: Vec<(Real, Motion)>,
}

impl ScriptedRobot {
    /// A robot at `pose` at time `t`, driving at `speed`, scanning every `scan_period` seconds from `t` on
    /// (live scripts) or at the recorded stamps.
    pub fn new(t: Real, pose: Pose, speed: Real, scan_period: Real, script: ScanScript) -> Self {
        Self {
            t,
            pose,
            top_speed: speed,
            speed: 0.0,
            scan_period,
            next_scan: t,
            script,
            motion: Motion::Stop,
            sent: Vec::new(),
        }
    }

    /// Drives `path` for `dt` at top speed, standing at `stop_within`.
    fn follow(&mut self, path: &[Point], stop_within: Real, dt: Real) -> Progress {
        let mut follower = Follower::new(path.to_vec());
        let distance = (self.top_speed * dt).min(stop_within.max(0.0));
        let t0 = self.t;
        let poses: Vec<(Real, Pose)> = follower
            .advance(distance)
            .into_iter()
            .map(|w| (t0 + w.driven / self.top_speed, Pose::new(w.at, self.pose.heading)))
            .collect();
        self.pose.position = follower.position();
        self.speed = if distance > 0.0 { self.top_speed } else { 0.0 };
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
}

impl Robot for ScriptedRobot {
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
        true
    }

    fn scans(&mut self) -> Vec<Scan> {
        match &mut self.script {
            ScanScript::Recorded(queue) => {
                let mut out = Vec::new();
                while queue.front().is_some_and(|s| s.stamp <= self.t + 1e-9) {
                    out.extend(queue.pop_front());
                }
                out
            }
            ScanScript::Live(make) => {
                if self.t + 1e-9 < self.next_scan {
                    return Vec::new();
                }
                self.next_scan += self.scan_period;
                make(self.t, self.pose).into_iter().collect()
            }
        }
    }

    fn send(&mut self, motion: Motion) {
        self.sent.push((self.t, motion.clone()));
        self.motion = motion;
    }

    fn advance(&mut self, dt: Real) -> Progress {
        let progress = match self.motion.clone() {
            Motion::Follow { path, stop_within } => self.follow(&path, stop_within, dt),
            Motion::Velocity(_) | Motion::Stop => {
                self.speed = 0.0;
                Progress::default()
            }
        };
        self.t += dt;
        progress
    }
}
