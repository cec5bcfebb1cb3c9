//! The node's safety watchdog: with no scan for [`SCAN_PERIODS_STALE`] scan periods, or no pose for
//! [`POSE_STALE_S`], the robot is told zero velocity until both come back, and each stop and resume is an
//! event on `/da_tpp/events`. Ages are measured on the node's monotonic clock at receipt, never from the
//! messages' stamps (a sender with a wrong clock must not hide a silence).

use serde_json::json;

/// Scan periods without a scan after which the robot stops.
pub const SCAN_PERIODS_STALE: f64 = 3.0;
/// Seconds without a pose after which the robot stops.
pub const POSE_STALE_S: f64 = 0.5;

/// The watchdog's state.
#[derive(Clone, Debug, PartialEq)]
pub struct Watchdog {
    scan_limit: f64,
    pose_limit: f64,
    stopped: Option<String>,
}

/// A stop or a resume, for the events topic.
#[derive(Clone, Debug, PartialEq)]
pub struct SafetyEvent {
    /// On the robot's clock, seconds.
    pub t: f64,
    /// True for a stop, false for a resume.
    pub stop: bool,
    /// What was missing (empty for a resume).
    pub reason: String,
}

impl SafetyEvent {
    /// The event as one JSON line (`{"t":..,"kind":"safety_stop","reason":".."}` or `"safety_resume"`).
    pub fn json(&self) -> String {
        let kind = if self.stop { "safety_stop" } else { "safety_resume" };
        if self.stop {
            json!({"t": self.t, "kind": kind, "reason": self.reason}).to_string()
        } else {
            json!({"t": self.t, "kind": kind}).to_string()
        }
    }
}

impl Watchdog {
    /// A watchdog for a laser that scans every `scan_period` seconds.
    pub fn new(scan_period: f64) -> Self {
        Self {
            scan_limit: SCAN_PERIODS_STALE * scan_period,
            pose_limit: POSE_STALE_S,
            stopped: None,
        }
    }

    /// True while the robot is held at zero velocity.
    pub fn stopped(&self) -> bool {
        self.stopped.is_some()
    }

    /// Looks at the ages now: `mono` is the monotonic time, `scan_at` and `pose_at` when the last scan and
    /// pose arrived on the same clock (`None`: never), `t` the robot's clock for the event. Returns the
    /// event when the watchdog stops or resumes.
    pub fn check(&mut self, mono: f64, scan_at: Option<f64>, pose_at: Option<f64>, t: f64) -> Option<SafetyEvent> {
        let stale = |what: &str, at: Option<f64>, limit: f64| match at {
            None => Some(format!("no {what} yet")),
            Some(a) if mono - a > limit => Some(format!("no {what} for {:.2} s (limit {limit:.2} s)", mono - a)),
            Some(_) => None,
        };
        let missing: Vec<String> = [
            stale("scan", scan_at, self.scan_limit),
            stale("pose", pose_at, self.pose_limit),
        ]
        .into_iter()
        .flatten()
        .collect();
        match (missing.is_empty(), self.stopped.is_some()) {
            (false, false) => {
                let reason = missing.join("; ");
                self.stopped = Some(reason.clone());
                Some(SafetyEvent { t, stop: true, reason })
            }
            (true, true) => {
                self.stopped = None;
                Some(SafetyEvent {
                    t,
                    stop: false,
                    reason: String::new(),
                })
            }
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stops_once_on_a_stale_scan_or_pose_and_resumes_once_when_both_return() {
        let mut w = Watchdog::new(0.1);
        // Nothing yet: stop.
        let e = w.check(0.0, None, None, 0.0).unwrap();
        assert!(e.stop && e.reason == "no scan yet; no pose yet", "{e:?}");
        assert!(w.check(0.01, None, None, 0.0).is_none(), "one event per stop");
        // Both fresh: resume.
        assert!(!w.check(1.0, Some(1.0), Some(1.0), 1.0).unwrap().stop);
        assert!(!w.stopped());
        // 0.29 s without a scan is within 3 periods; 0.31 s is not.
        assert!(w.check(1.29, Some(1.0), Some(1.28), 1.29).is_none());
        let e = w.check(1.31, Some(1.0), Some(1.30), 1.31).unwrap();
        assert!(e.stop && e.reason.starts_with("no scan"), "{e:?}");
        assert!(w.check(1.4, Some(1.39), Some(1.39), 1.4).is_some_and(|e| !e.stop));
        // The pose alone going stale for over 0.5 s stops it too.
        assert!(w.check(1.85, Some(1.84), Some(1.39), 1.85).is_none());
        let e = w.check(1.9, Some(1.89), Some(1.39), 1.9).unwrap();
        assert!(e.stop && e.reason.starts_with("no pose"), "{e:?}");
        let line: serde_json::Value = serde_json::from_str(&e.json()).unwrap();
        assert_eq!(line["kind"], "safety_stop");
    }
}
