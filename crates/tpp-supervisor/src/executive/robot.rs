//! The one interface between the executive and a robot ([`Robot`]): the time, the pose and speed, each laser
//! scan as `sensor_msgs/LaserScan` carries it, and motion out (a path to follow, a velocity command, stop).
//!
//! The executive learns about the world through this trait and nothing else. What is true about the world
//! (its obstacles, collisions, sensor noise, the movers) stays behind it, on the robot's side: the simulator
//! is one robot behind it, the scripted robot of the tests another, a ROS 2 robot a third.

use tpp_geom::{Point, Real, Vector};

/// A pose in the map frame: position in metres, heading in radians counter-clockwise from +x.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// Where the robot's centre is.
    pub position: Point,
    /// Which way it faces (a point body reports 0).
    pub heading: Real,
}

impl Pose {
    /// A pose at `position` facing `heading`.
    pub fn new(position: Point, heading: Real) -> Self {
        Self { position, heading }
    }
}

/// One laser scan, the fields of `sensor_msgs/msg/LaserScan` that planning reads, in SI units.
///
/// Beam `k` (of `ranges.len()`) points at `pose.heading + angle_min + k * angle_increment` in the map frame.
/// A range that is not finite, below `range_min` or above `range_max` is no return (REP 117).
#[derive(Clone, Debug, PartialEq)]
pub struct Scan {
    /// When the scan was taken, seconds on the robot's clock ([`Robot::now`]).
    pub stamp: Real,
    /// Where it was taken from (the laser sits at the robot's centre).
    pub pose: Pose,
    /// Angle of the first beam relative to the heading, radians.
    pub angle_min: Real,
    /// Angle between consecutive beams, radians.
    pub angle_increment: Real,
    /// Shortest range that is a return, metres.
    pub range_min: Real,
    /// Longest range that is a return, metres.
    pub range_max: Real,
    /// The measured range of each beam, metres.
    pub ranges: Vec<Real>,
}

impl Scan {
    /// The range of beam `k` when it is a return.
    pub fn range(&self, k: usize) -> Option<Real> {
        let r = *self.ranges.get(k)?;
        (r.is_finite() && r >= self.range_min && r <= self.range_max).then_some(r)
    }

    /// Every beam's range, `None` where it is no return.
    pub fn returns(&self) -> Vec<Option<Real>> {
        (0..self.ranges.len()).map(|k| self.range(k)).collect()
    }

    /// The unit direction of every beam in the map frame. A fan whose span (`angle_increment` times the beam
    /// count) is a full turn to within 1e-9 rad is spread as `2 pi k / n`, so that the beams do not drift by the
    /// rounding of the increment.
    pub fn directions(&self) -> Vec<Vector> {
        beam_directions(
            self.pose.heading + self.angle_min,
            self.angle_increment,
            self.ranges.len(),
        )
    }
}

/// The unit directions of `count` beams from angle `first`, `increment` apart (see [`Scan::directions`]).
pub fn beam_directions(first: Real, increment: Real, count: usize) -> Vec<Vector> {
    let n = count as Real;
    let mut span = increment * n;
    if (span - std::f64::consts::TAU).abs() <= 1e-9 {
        span = std::f64::consts::TAU;
    }
    (0..count)
        .map(|k| {
            let a = first + span * k as Real / n;
            Vector::new(a.cos(), a.sin())
        })
        .collect()
}

/// A velocity command in the robot's frame, as `geometry_msgs/Twist` carries it for a planar base.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Twist {
    /// Forward speed, m/s.
    pub v: Real,
    /// Turn rate, rad/s, counter-clockwise positive.
    pub omega: Real,
}

/// What the executive tells the robot to do.
#[derive(Clone, Debug, PartialEq)]
pub enum Motion {
    /// Follow `path` (it starts where the robot is) at up to the robot's speed, braking so as to stand still
    /// `stop_within` metres along it (infinite: drive through to its end at speed, the target of a move).
    /// Only robots that [`Robot::follows_paths`] take it; the others get [`Motion::Velocity`].
    Follow {
        /// The polyline to drive.
        path: Vec<Point>,
        /// Distance along `path` at which to stand, metres.
        stop_within: Real,
    },
    /// Drive with this velocity until the next command.
    Velocity(Twist),
    /// Stop at once (braking at the robot's limit) and stand.
    Stop,
}

/// What the robot did while the executive waited ([`Robot::advance`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Progress {
    /// The poses passed, each with its time, in order (the corners of a followed path among them).
    pub poses: Vec<(Real, Pose)>,
    /// Distance driven along the followed path ([`Motion::Follow`] only; 0 otherwise).
    pub along: Real,
    /// When the end of a followed path was reached without a stop (the move's target), if it was.
    pub arrived: Option<Real>,
}

/// A robot the executive drives.
pub trait Robot {
    /// The time now, seconds on the robot's clock (simulated, wall or ROS time).
    fn now(&self) -> Real;

    /// The robot's pose now.
    fn pose(&self) -> Pose;

    /// The robot's forward speed now, m/s (>= 0).
    fn speed(&self) -> Real;

    /// True when the robot takes [`Motion::Follow`] (it drives a path itself); false when it takes velocity
    /// commands only (the executive's path follower turns paths into them).
    fn follows_paths(&self) -> bool;

    /// The scans taken since the last call, oldest first (a simulated laser scans when one is due).
    fn scans(&mut self) -> Vec<Scan>;

    /// Sends a motion command; it holds until the next one.
    fn send(&mut self, motion: Motion);

    /// Lets `dt` seconds pass (the simulator drives its body for them; a real robot waits on its clock), and
    /// says what the robot did meanwhile.
    fn advance(&mut self, dt: Real) -> Progress;

    /// The path being followed, each tick of velocity steering (for display: a ROS 2 robot publishes it on
    /// `/plan` when it changed). Does nothing by default.
    fn show_path(&mut self, _path: &[Point]) {}
}

#[cfg(test)]
mod tests {
    use super::*;
    use tpp_geom::point;

    #[test]
    fn a_full_turn_fan_is_spread_exactly_and_no_returns_are_dropped() {
        let n = 360;
        let dirs = beam_directions(0.0, std::f64::consts::TAU / n as Real, n);
        for (k, d) in dirs.iter().enumerate() {
            let a = std::f64::consts::TAU * k as Real / n as Real;
            assert_eq!(*d, Vector::new(a.cos(), a.sin()), "beam {k}");
        }
        let scan = Scan {
            stamp: 0.0,
            pose: Pose::new(point(0.0, 0.0), 0.0),
            angle_min: 0.0,
            angle_increment: 0.5,
            range_min: 0.1,
            range_max: 10.0,
            ranges: vec![1.0, Real::INFINITY, 0.05, 11.0, Real::NAN, 10.0],
        };
        assert_eq!(scan.returns(), vec![Some(1.0), None, None, None, None, Some(10.0)]);
    }
}
