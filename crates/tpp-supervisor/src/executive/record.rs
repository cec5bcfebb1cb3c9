//! The recorder the executive reports to: every event of the trace (`CONTRACTS.md` section 5), the driven
//! path with its exact cost against the robot's map of each moment, the time stood still, and, when asked
//! for, the [`RunLog`] of scans, map changes and followed paths. A sink may watch the events as they happen
//! (a ROS 2 node publishes them on `/da_tpp/events`).

use tpp_geom::{Point, Real, Space};

use super::log::RunLog;
use super::trace::Event;

/// A callback that sees each event as it is recorded.
pub type EventSink<'a> = Box<dyn FnMut(&Event) + 'a>;

/// What a run records; see the module docs.
#[derive(Default)]
pub struct Recorder {
    /// Seconds the robot stood still waiting.
    pub stopped_s: Real,
    /// The driven path: `(t, position, heading)`.
    pub executed: Vec<(Real, Point)>,
    /// The heading at each point of `executed`, for a body that turns (empty for a point body).
    pub headings: Vec<Real>,
    /// What happened, in time order.
    pub events: Vec<Event>,
    /// The recording for replays, when asked for.
    pub log: Option<RunLog>,
    /// Cost of the driven path so far, each piece scored against the map of its moment.
    pub driven_cost: Real,
    sink: Option<EventSink<'static>>,
}

impl std::fmt::Debug for Recorder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Recorder")
            .field("events", &self.events.len())
            .field("executed", &self.executed.len())
            .field("driven_cost", &self.driven_cost)
            .finish_non_exhaustive()
    }
}

impl Recorder {
    /// A recorder with the robot at `start` at `t = 0`, keeping a [`RunLog`] when `log` is true.
    pub fn new(start: Point, log: bool) -> Self {
        Self {
            executed: vec![(0.0, start)],
            log: log.then(RunLog::default),
            ..Self::default()
        }
    }

    /// Sets a sink that sees every event from now on.
    pub fn set_sink(&mut self, sink: EventSink<'static>) {
        self.sink = Some(sink);
    }

    /// Records an event.
    pub fn event(&mut self, e: Event) {
        if let Some(sink) = self.sink.as_mut() {
            sink(&e);
        }
        self.events.push(e);
    }

    /// Appends a point to the driven path (a repeated position is kept when time moved on: a stop is a run
    /// of equal positions), scoring the piece to it against `memory`, the robot's map now. `heading` is
    /// recorded for a body that turns.
    pub fn pose(&mut self, t: Real, p: Point, heading: Option<Real>, memory: &Space) {
        if let Some(&(lt, lp)) = self.executed.last() {
            if lp == p && t <= lt + 1e-12 {
                return;
            }
            if lp != p {
                self.driven_cost += memory.segment_cost(lp, p);
            }
        }
        if let Some(log) = self.log.as_mut() {
            log.pose(t, p);
        }
        self.executed.push((t, p));
        if let Some(h) = heading {
            self.headings.resize(self.executed.len() - 1, h);
            self.headings.push(h);
        }
    }

    /// The driven path as trace rows: `[t, x, y]`, or `[t, x, y, heading]` for a body that turns.
    pub fn rows(&self) -> Vec<Vec<Real>> {
        let turning = !self.headings.is_empty();
        self.executed
            .iter()
            .enumerate()
            .map(|(i, &(t, p))| {
                let mut row = vec![t, p.x, p.y];
                if turning {
                    row.push(self.headings.get(i).copied().unwrap_or(0.0));
                }
                row
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::{Arc, Mutex};
    use tpp_geom::{point, Bounds, CostParams};

    #[test]
    fn stops_are_runs_of_equal_positions_and_the_sink_sees_every_event() {
        let space = Space::new(
            Bounds::new(point(0.0, 0.0), point(10.0, 10.0)),
            0.3,
            CostParams::default(),
        );
        let mut rec = Recorder::new(point(1.0, 1.0), false);
        rec.pose(0.0, point(1.0, 1.0), None, &space);
        rec.pose(0.1, point(1.0, 1.0), None, &space);
        rec.pose(0.2, point(2.0, 1.0), None, &space);
        assert_eq!(rec.executed.len(), 3, "the same point at the same time is kept once");
        assert!((rec.driven_cost - space.segment_cost(point(1.0, 1.0), point(2.0, 1.0))).abs() < 1e-12);
        assert_eq!(rec.rows()[2], vec![0.2, 2.0, 1.0]);
        let seen = Arc::new(Mutex::new(0));
        let counter = Arc::clone(&seen);
        rec.set_sink(Box::new(move |_| *counter.lock().unwrap() += 1));
        rec.event(Event::new(0.3, super::super::trace::EventKind::ActionDone));
        assert_eq!((*seen.lock().unwrap(), rec.events.len()), (1, 1));
        rec.pose(0.3, point(3.0, 1.0), Some(0.5), &space);
        assert_eq!(rec.rows()[0].len(), 4, "headings make a fourth column");
        assert_eq!(rec.rows()[3][3], 0.5);
    }
}
