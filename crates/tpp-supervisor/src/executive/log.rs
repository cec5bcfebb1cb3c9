//! What a run can record for replays (HTML, MCAP): per scan the robot's pose and ranges, per map change the
//! rectangles added and removed, and every change of the followed path. Off by default
//! ([`super::SimHooks::record`]).

use tpp_geom::{Point, Real};

/// One laser scan.
#[derive(Clone, Debug, PartialEq)]
pub struct ScanRecord {
    /// Simulated time, seconds.
    pub t: Real,
    /// The robot's position.
    pub pose: Point,
    /// Range of each beam in beam order (beam `k` at angle `2 pi k / rays` from +x); `f32::NAN` where the
    /// beam returned nothing within `sensor_range`.
    pub ranges: Vec<f32>,
}

/// One change of the robot's map: axis-aligned rectangles `(min, max)` added and removed.
#[derive(Clone, Debug, PartialEq)]
pub struct MapChangeRecord {
    /// Simulated time, seconds.
    pub t: Real,
    /// Rectangles that entered the map.
    pub added: Vec<(Point, Point)>,
    /// Rectangles that left the map.
    pub removed: Vec<(Point, Point)>,
}

/// The path the robot follows from `t` on.
#[derive(Clone, Debug, PartialEq)]
pub struct PathRecord {
    /// Simulated time, seconds.
    pub t: Real,
    /// The polyline, from the robot's position.
    pub path: Vec<Point>,
}

/// Everything recorded during a run, each list in time order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RunLog {
    /// Every scan.
    pub scans: Vec<ScanRecord>,
    /// Every change of the robot's map.
    pub map_changes: Vec<MapChangeRecord>,
    /// Every change of the followed path.
    pub paths: Vec<PathRecord>,
    /// The robot's positions `(t, position)` as driven (the points of the trace's `executed_path`).
    pub poses: Vec<(Real, Point)>,
}

impl RunLog {
    /// Records a pose.
    pub fn pose(&mut self, t: Real, p: Point) {
        self.poses.push((t, p));
    }

    /// Records a new followed path.
    pub fn path(&mut self, t: Real, path: &[Point]) {
        self.paths.push(PathRecord { t, path: path.to_vec() });
    }
}
