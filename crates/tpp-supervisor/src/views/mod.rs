//! Views of a simulated run (`CONTRACTS.md` section 7): a self-contained HTML replay ([`html`]) and an MCAP
//! file for Foxglove ([`mcap`]).
//!
//! Both writers read a [`Replay`]: the world, the trace, and what the trace does not hold: the laser scans,
//! the changes of the robot's map and the paths the robot followed. [`Replay::from_outcome`] fills it from a
//! [`SimOutcome`]; a simulator that records more (sensed cells, scans with moving obstacles) fills the same
//! fields and both views draw it unchanged.

pub mod html;
pub mod mcap;
pub mod schemas;

use tpp_geom::{ObstacleSet, Point, Real, Space, World};

use crate::sensor::Laser;
use crate::sim::trace::Trace;
use crate::sim::SimOutcome;

/// Simulated seconds between two scans that [`Replay::from_outcome`] reconstructs (the simulator's tick).
pub const SCAN_PERIOD_S: Real = crate::defaults::SIM_TICK_S;

/// One laser scan: beams spread evenly over a full turn from `angle_min`.
#[derive(Clone, Debug, PartialEq)]
pub struct Scan {
    /// Simulated time, seconds.
    pub t: Real,
    /// Where the sensor stood.
    pub origin: Point,
    /// Angle of the first beam, radians counter-clockwise from +x.
    pub angle_min: Real,
    /// Angle between two beams, radians.
    pub angle_increment: Real,
    /// The sensor's range, metres: beams that hit nothing report `Real::INFINITY`.
    pub range_max: Real,
    /// Distance per beam, metres (`Real::INFINITY` for no hit).
    pub ranges: Vec<f32>,
}

/// An axis-aligned rectangle (a sensed cell).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rect {
    /// Lower-left corner.
    pub min: Point,
    /// Upper-right corner.
    pub max: Point,
}

/// A change of the robot's map at time `t`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MapChange {
    /// Simulated time, seconds.
    pub t: Real,
    /// World obstacles (indices into `World::obstacles`) that entered the map whole.
    pub obstacles: Vec<usize>,
    /// Sensed cells that became occupied.
    pub added: Vec<Rect>,
    /// Sensed cells that became free again.
    pub removed: Vec<Rect>,
}

/// The path the robot began to follow at time `t`.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanChange {
    /// Simulated time, seconds.
    pub t: Real,
    /// The polyline.
    pub path: Vec<Point>,
}

/// Everything the views draw.
#[derive(Clone, Debug)]
pub struct Replay<'a> {
    /// The world simulated.
    pub world: &'a World,
    /// The trace of section 5.
    pub trace: &'a Trace,
    /// Laser scans, in time order.
    pub scans: Vec<Scan>,
    /// Changes of the robot's map, in time order.
    pub map_changes: Vec<MapChange>,
    /// Paths followed, in time order.
    pub plans: Vec<PlanChange>,
}

impl<'a> Replay<'a> {
    /// The replay of a run of today's simulator: map changes from the `obstacle_detected` events (whole
    /// obstacles), the paths followed as the simulator recorded them, and scans re-cast every
    /// [`SCAN_PERIOD_S`] from the driven path against the true world (which stands still, so they are what
    /// the laser saw).
    pub fn from_outcome(world: &'a World, out: &'a SimOutcome) -> Self {
        let trace = &out.trace;
        let Some(log) = &out.log else {
            return Self {
                world,
                trace,
                scans: recast_scans(world, &trace.executed_path, SCAN_PERIOD_S),
                map_changes: Vec::new(),
                plans: Vec::new(),
            };
        };
        let rays = world.robot.sensor_rays.max(1) as usize;
        let increment = std::f64::consts::TAU / rays as Real;
        let scans = log
            .scans
            .iter()
            .map(|s| Scan {
                t: s.t,
                origin: s.pose,
                angle_min: 0.0,
                angle_increment: increment,
                range_max: world.robot.sensor_range,
                // The recording marks "no return" with NaN; the views use infinity for it.
                ranges: s
                    .ranges
                    .iter()
                    .map(|&r| if r.is_nan() { f32::INFINITY } else { r })
                    .collect(),
            })
            .collect();
        let rects = |list: &[(Point, Point)]| list.iter().map(|&(min, max)| Rect { min, max }).collect();
        let map_changes = log
            .map_changes
            .iter()
            .map(|c| MapChange {
                t: c.t,
                obstacles: Vec::new(),
                added: rects(&c.added),
                removed: rects(&c.removed),
            })
            .collect();
        let plans = log
            .paths
            .iter()
            .map(|p| PlanChange {
                t: p.t,
                path: p.path.clone(),
            })
            .collect();
        Self {
            world,
            trace,
            scans,
            map_changes,
            plans,
        }
    }

    /// The simulated time the run ended: the last point of the driven path.
    pub fn end_time(&self) -> Real {
        self.trace.executed_path.last().map_or(0.0, |p| p[0])
    }
}

/// The robot's position at `t` on a driven path of `[t, x, y]` points, interpolated linearly (clamped to
/// the first and last points; `None` for an empty path).
pub fn position_at(path: &[Vec<Real>], t: Real) -> Option<Point> {
    let first = path.first()?;
    let last = path.last()?;
    if t <= first[0] {
        return Some(Point::new(first[1], first[2]));
    }
    if t >= last[0] {
        return Some(Point::new(last[1], last[2]));
    }
    // The first point later than t; the one before it is at or before t.
    let k = path.partition_point(|p| p[0] <= t);
    let (a, b) = (&path[k - 1], &path[k]);
    let span = b[0] - a[0];
    let s = if span > 0.0 { (t - a[0]) / span } else { 1.0 };
    Some(Point::new(a[1] + s * (b[1] - a[1]), a[2] + s * (b[2] - a[2])))
}

/// Scans every `period` seconds along a driven path, cast against the true world.
fn recast_scans(world: &World, path: &[Vec<Real>], period: Real) -> Vec<Scan> {
    let Some(end) = path.last().map(|p| p[0]) else {
        return Vec::new();
    };
    let truth = Space::from_world(world, ObstacleSet::All);
    let laser = Laser {
        rays: world.robot.sensor_rays.max(1),
        range: world.robot.sensor_range,
    };
    let rays = laser.rays as usize;
    let increment = std::f64::consts::TAU / rays as Real;
    let count = (end / period).floor() as usize + 1;
    (0..count)
        .filter_map(|k| {
            let t = k as Real * period;
            let origin = position_at(path, t)?;
            let mut ranges = vec![f32::INFINITY; rays];
            for hit in laser.scan(&truth, origin) {
                let beam = ((hit.angle / increment).round() as usize).min(rays - 1);
                ranges[beam] = hit.distance as f32;
            }
            Some(Scan {
                t,
                origin,
                angle_min: 0.0,
                angle_increment: increment,
                range_max: laser.range,
                ranges,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn position_interpolates_between_points_and_clamps_outside() {
        let path = [[0.0, 0.0, 0.0], [1.0, 1.0, 0.0], [1.0, 1.0, 0.0], [3.0, 1.0, 4.0]].map(|p| p.to_vec());
        assert_eq!(position_at(&path, -1.0), Some(Point::new(0.0, 0.0)));
        assert_eq!(position_at(&path, 0.5), Some(Point::new(0.5, 0.0)));
        assert_eq!(position_at(&path, 1.0), Some(Point::new(1.0, 0.0)));
        assert_eq!(position_at(&path, 2.0), Some(Point::new(1.0, 2.0)));
        assert_eq!(position_at(&path, 9.0), Some(Point::new(1.0, 4.0)));
        assert_eq!(position_at(&[], 1.0), None);
    }
}
