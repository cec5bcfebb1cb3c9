//! The node's latency from message stamps (issue 23's targets): a scan whose change blocks the path ahead
//! to the first `/cmd_vel` that answers it (the command the executive computed after folding that scan in),
//! and to the first `/plan` after the correction or re-plan it started. Each is a stamp difference on the
//! robot's clock (ROS time: `/clock` with sim time, else the wall clock).

use tpp_geom::Real;

/// Stamp differences collected during a run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Latency {
    /// Stamp of the last scan handed to the executive.
    pub last_scan: Option<Real>,
    /// The scan that blocked the path ahead, until a command answers it.
    pub cmd_pending: Option<Real>,
    /// The scan that blocked the path ahead, until a correction or re-plan is delivered.
    blocked: Option<Real>,
    /// The blocking scan of a delivered correction, until its `/plan` goes out.
    plan_pending: Option<Real>,
    /// Seconds from a blocking scan to its answering `/cmd_vel`.
    pub scan_to_cmd: Vec<Real>,
    /// Seconds from a blocking scan to the `/plan` of its correction or re-plan.
    pub scan_to_plan: Vec<Real>,
}

impl Latency {
    /// The executive found the path ahead blocked by its latest scan.
    pub fn blocked(&mut self) {
        if let Some(s) = self.last_scan {
            self.cmd_pending.get_or_insert(s);
            self.blocked.get_or_insert(s);
        }
    }

    /// A correction or re-plan was delivered: the next `/plan` answers the blocking scan.
    pub fn corrected(&mut self) {
        if let Some(s) = self.blocked.take() {
            self.plan_pending = Some(s);
        }
    }

    /// A `/cmd_vel` computed by the executive went out stamped `t`.
    pub fn command(&mut self, t: Real) {
        if let Some(s) = self.cmd_pending.take() {
            self.scan_to_cmd.push(t - s);
        }
    }

    /// A `/plan` went out stamped `t`.
    pub fn plan(&mut self, t: Real) {
        if let Some(s) = self.plan_pending.take() {
            self.scan_to_plan.push(t - s);
        }
    }

    /// One line: count, median and 95th percentile of each, milliseconds.
    pub fn summary(&self) -> String {
        format!(
            "latency from stamps: blocking scan to /cmd_vel {}; to /plan {}",
            stats(&self.scan_to_cmd),
            stats(&self.scan_to_plan)
        )
    }
}

/// `n N, median M ms, p95 P ms` (nearest rank), or `n 0`.
fn stats(v: &[Real]) -> String {
    if v.is_empty() {
        return "n 0".into();
    }
    let mut s = v.to_vec();
    s.sort_by(Real::total_cmp);
    let rank = |p: Real| s[((p * s.len() as Real).ceil() as usize).clamp(1, s.len()) - 1];
    format!(
        "n {}, median {:.1} ms, p95 {:.1} ms",
        s.len(),
        1e3 * rank(0.5),
        1e3 * rank(0.95)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_blocking_scan_is_answered_once_by_the_next_command_and_the_next_plan_after_a_correction() {
        let mut l = Latency::default();
        l.command(1.0);
        l.blocked();
        assert!(l.scan_to_cmd.is_empty(), "no scan yet: nothing to answer");
        l.last_scan = Some(2.0);
        l.blocked();
        l.last_scan = Some(2.1);
        l.blocked();
        l.plan(2.2);
        l.command(2.03);
        l.command(2.08);
        assert_eq!(l.scan_to_cmd.len(), 1);
        assert!((l.scan_to_cmd[0] - 0.03).abs() < 1e-12);
        assert!(l.scan_to_plan.is_empty(), "no correction delivered yet");
        l.corrected();
        l.plan(2.5);
        l.plan(2.6);
        assert_eq!(l.scan_to_plan.len(), 1);
        assert!((l.scan_to_plan[0] - 0.5).abs() < 1e-12);
        assert_eq!(stats(&[0.01, 0.02, 0.03]), "n 3, median 20.0 ms, p95 30.0 ms");
        assert_eq!(stats(&[]), "n 0");
    }
}
