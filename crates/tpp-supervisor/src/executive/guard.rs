//! The mover guard: the robot's braking test against what moves (`ALGORITHMS.md` section 11).
//!
//! The robot sees only cells; `tpp_geom::sensed::Motion` tags the cells it infers to be moving (cells that
//! appear where the previous scan saw free space, and the clusters that carry on from them scan to scan).
//! After each scan the tags of the last [`MOVER_MEMORY_S`] seconds near the robot are its *movers*. Every
//! tick, before driving, the robot asks whether it may go on at full speed for one more scan period: the
//! path ahead up to where it would then stand after braking at `robot.braking` (the commit horizon
//! `L = v T + v^2 / 2b`) must keep, at each point `s`, more than [`MOVER_SPEED`] times `tau(s)` (the time the
//! robot takes to get there) between its disc and every mover (plus half a cell diagonal): nothing moving
//! at up to that speed can reach the robot before it stands. When the test fails the robot brakes at once,
//! at its limit, and stands (a *yield*, no planning at all) until the test passes again: a person passing
//! by is waited for, not re-planned around. A path blocked in the map only by a mover's cells starts no
//! local correction ([`Sim::blocked_by_mover`]); when the tags age out (a mover that stopped) the cells are
//! a standing obstacle like any other, and the next scan corrects around them.
//!
//! A yield never deadlocks the mission: after [`YIELD_LIMIT_S`] seconds held by the guard, it *eases* for
//! [`GUARD_REST_S`]: the test assumes [`REST_MOVER_SPEED`] (a walking person) instead of [`MOVER_SPEED`],
//! and a path that the movers' cells block is corrected for at once (local correction, then eq. (3)). The
//! robot then gets past a person who keeps near its path (one pacing across it), but still does not drive
//! on while one walks at it: the eased test is applied in the tick of the time-out already, so the robot
//! never starts at full speed toward a person the eased test would hold it for. (The first version dropped
//! the movers' tags and stood the guard down; the robot then drove on blind and, on a pacing person,
//! braked into it.) The time-out of a yield begun while the guard eased drops the tags of the movers that
//! hold the robot (they are believed standing until new evidence tags them again): no mover holds it for
//! ever.

use tpp_geom::{Point, Real};

use super::motion::blocked_at;
use super::Executive;

/// The top speed assumed for anything that moves, m/s (the generator's forklifts drive at up to 2 m/s).
pub(crate) const MOVER_SPEED: Real = 2.0;
/// How long a motion tag is believed, simulated seconds: a mover that stood still longer is a standing
/// obstacle.
pub(crate) const MOVER_MEMORY_S: Real = 8.0;
/// The longest yield, simulated seconds: past it the guard eases ([`GUARD_REST_S`]), and past a yield begun
/// while it eased the cells that hold the robot are believed standing.
pub(crate) const YIELD_LIMIT_S: Real = 15.0;
/// The speed assumed for what moves while the guard eases after a time-out, m/s (a walking person).
pub(crate) const REST_MOVER_SPEED: Real = 0.5;
/// Step of the guard's samples along the path, metres.
const GUARD_STEP: Real = 0.05;

/// How long the guard eases after a yield timed out, simulated seconds: the robot gets past what held it,
/// braking for what its map shows (as for standing obstacles) and for what moves toward it since.
pub(crate) const GUARD_REST_S: Real = MOVER_MEMORY_S;

/// The guard's state in a run.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Guard {
    /// The yield in progress, if any.
    pub hold: Option<Yield>,
    /// Until when the guard eases (after a yield that timed out), simulated seconds.
    pub rest_until: Real,
}

/// A yield in progress.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Yield {
    /// When the guard first held the robot, simulated seconds.
    pub since: Real,
    /// The distance the robot may still drive (its stopping distance then, braking at the limit).
    pub left: Real,
    /// True when it began while the guard eased (after an earlier time-out).
    pub eased: bool,
}

/// The robot's motion limits: top speed, braking, scan period.
#[derive(Clone, Copy, Debug)]
struct Limits {
    v: Real,
    b: Real,
    period: Real,
}

impl Limits {
    /// The commit horizon: driven at full speed for one scan period, then braking to a stop.
    fn horizon(self) -> Real {
        self.v * self.period + self.v * self.v / (2.0 * self.b)
    }

    /// Seconds to reach arc length `s` along the commit (full speed, then braking); the stop time beyond.
    fn tau(self, s: Real) -> Real {
        let cruise = self.v * self.period;
        if s <= cruise {
            return s / self.v;
        }
        let left = self.v * self.v - 2.0 * self.b * (s - cruise);
        self.period + (self.v - left.max(0.0).sqrt()) / self.b
    }
}

/// The points of `path` every `step` metres up to `length` (its end included when shorter), with their
/// arc lengths.
fn samples(path: &[Point], length: Real, step: Real) -> Vec<(Real, Point)> {
    let mut out = Vec::new();
    let Some(&first) = path.first() else {
        return out;
    };
    out.push((0.0, first));
    let mut along = 0.0;
    let mut next = step;
    for w in path.windows(2) {
        let gap = (w[1] - w[0]).norm();
        while next <= along + gap && next <= length {
            out.push((next, w[0] + (w[1] - w[0]) * ((next - along) / gap)));
            next += step;
        }
        along += gap;
        if along >= length {
            return out;
        }
        out.push((along, w[1]));
    }
    out
}

impl Executive<'_> {
    /// The robot's limits for the guard.
    fn limits(&self) -> Limits {
        Limits {
            v: self.world.robot.speed,
            b: self.world.robot.deceleration(),
            period: self.clock.scan_period,
        }
    }

    /// Slack for a cell given by its centre: half its diagonal.
    fn cell_slack(&self) -> Real {
        self.world.robot.sensor_cell * std::f64::consts::FRAC_1_SQRT_2
    }

    /// After a scan: the movers believed now (cells tagged moving in the last [`MOVER_MEMORY_S`] seconds),
    /// those near enough to matter before the next scan.
    pub(crate) fn refresh_movers(&mut self) {
        let limits = self.limits();
        let back = (MOVER_MEMORY_S / self.clock.scan_period).ceil() as u64;
        let map = self.map.mapper.map();
        let since = map.motion().scans().saturating_sub(back);
        let reach = 2.0 * limits.horizon()
            + MOVER_SPEED * (limits.period + limits.v / limits.b)
            + self.world.robot.radius
            + 2.0 * self.cell_slack();
        let here = self.body.position;
        self.map.movers = map
            .motion()
            .moving_since(since)
            .into_iter()
            .map(|(i, j)| ((i, j), map.cell_center(i, j)))
            .filter(|(_, c)| (c - here).norm() <= reach)
            .collect();
    }

    /// True while the guard eases after a yield that timed out.
    fn resting(&self) -> bool {
        self.now() < self.guard.rest_until
    }

    /// True when the robot may not go on along `ahead` for one more scan period (see the module docs).
    pub(crate) fn guard_fails(&self, ahead: &[Point]) -> bool {
        if self.map.movers.is_empty() {
            return false;
        }
        let limits = self.limits();
        let (radius, slack) = (self.world.robot.radius, self.cell_slack());
        let speed = if self.resting() { REST_MOVER_SPEED } else { MOVER_SPEED };
        samples(ahead, limits.horizon(), GUARD_STEP).into_iter().any(|(s, q)| {
            let margin = radius + slack + speed * limits.tau(s);
            self.map.movers.iter().any(|(_, c)| (c - q).norm() < margin)
        })
    }

    /// True when the point `s` metres along `ahead` (its first blocked point) is blocked by a mover's cells.
    pub(crate) fn blocked_by_mover(&self, ahead: &[Point], s: Real) -> bool {
        let q = super::motion::prefix(ahead, s)
            .last()
            .copied()
            .unwrap_or(self.body.position);
        let reach = self.world.robot.radius + self.cell_slack() + 1e-9;
        self.map.movers.iter().any(|(_, c)| (c - q).norm() <= reach)
    }

    /// The guard's say on this tick's drive: the distance the robot may still go (its stopping distance,
    /// braking at the limit, while the guard holds it) or infinity. A hold ends as soon as the test passes,
    /// or after [`YIELD_LIMIT_S`] ([`Sim::end_yield`]).
    pub(crate) fn guard_limit(&mut self) -> Real {
        let ahead = self.path_ahead();
        let fails = ahead.len() >= 2 && self.guard_fails(&ahead);
        if !fails {
            self.guard.hold = None;
            return Real::INFINITY;
        }
        let now = self.now();
        let stop = self.stopping_distance();
        let eased = self.resting();
        let hold = *self.guard.hold.get_or_insert(Yield {
            since: now,
            left: stop,
            eased,
        });
        if now - hold.since < YIELD_LIMIT_S {
            return hold.left;
        }
        self.end_yield(hold.eased);
        // The same tick under the eased test: a mover that walks at the robot still holds it.
        self.guard_limit()
    }

    /// Ends a yield that lasted too long: the guard eases for [`GUARD_REST_S`] (the time-out of a yield begun
    /// while it eased, `eased`, drops the holding movers' tags), and when the movers' cells block the path
    /// ahead, a correction starts at once (its hold lies before the block, so the robot still never drives
    /// into what its map shows).
    fn end_yield(&mut self, eased: bool) {
        if eased {
            // A yield begun while the guard eased timed out too: the movers that still hold the robot are
            // believed standing (a scan tags them again only on new evidence), so that none holds it for ever.
            let cells: Vec<(i64, i64)> = self.map.movers.iter().map(|&(c, _)| c).collect();
            self.map.mapper.forget_motion(&cells);
            self.map.movers.clear();
        }
        self.guard = Guard {
            hold: None,
            rest_until: self.now() + GUARD_REST_S,
        };
        self.map.mover_block = false;
        if blocked_at(&self.path_ahead(), &self.map.memory).is_some() {
            self.obstructed(self.now());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tpp_geom::point;

    #[test]
    fn commit_horizon_and_time_along_it() {
        let l = Limits {
            v: 1.0,
            b: 1.0,
            period: 0.2,
        };
        assert!((l.horizon() - 0.7).abs() < 1e-12);
        assert!((l.tau(0.1) - 0.1).abs() < 1e-12);
        assert!((l.tau(0.2) - 0.2).abs() < 1e-12);
        // The square root near the stop turns rounding of 1e-16 into 1e-8.
        assert!((l.tau(0.7) - 1.2).abs() < 1e-6, "stands after T + v/b");
        assert!(l.tau(0.45) > l.tau(0.3) && l.tau(0.45) < 1.2);
    }

    #[test]
    fn samples_follow_the_path_and_stop_at_the_length() {
        let path = [point(0.0, 0.0), point(0.12, 0.0), point(0.12, 1.0)];
        let s = samples(&path, 0.3, 0.05);
        assert_eq!(s.first(), Some(&(0.0, point(0.0, 0.0))));
        assert!(s.iter().any(|&(_, p)| p == point(0.12, 0.0)), "the corner is a sample");
        assert!(s.iter().all(|&(a, _)| a <= 0.3 + 1e-12));
        assert!(s.windows(2).all(|w| w[1].0 >= w[0].0));
        let last = s.last().unwrap();
        assert!((last.0 - 0.3).abs() < 1e-9 && (last.1 - point(0.12, 0.18)).norm() < 1e-9);
        let short = samples(&path[..2], 5.0, 0.05);
        assert_eq!(short.last(), Some(&(0.12, point(0.12, 0.0))));
    }
}
