//! The world model of `CONTRACTS.md` section 1, as checked values.
//!
//! A [`World`] is what a world file says once it has been parsed and checked (see [`crate::io`]): bounds,
//! robot, cost weights, planner settings, obstacles known and unknown, landmarks and the mission. It is plain
//! data; the geometry that answers clearance and cost queries over it is a [`crate::Space`].

use crate::ids::LandmarkId;
use crate::math::{Point, Real};
use crate::shape::Shape;

/// The axis-aligned rectangle the robot must stay in. Its sides are walls.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    /// Lower-left corner.
    pub min: Point,
    /// Upper-right corner.
    pub max: Point,
}

impl Bounds {
    /// Builds bounds from two corners.
    pub fn new(min: Point, max: Point) -> Self {
        Self { min, max }
    }

    /// Width (x extent) in metres.
    pub fn width(&self) -> Real {
        self.max.x - self.min.x
    }

    /// Height (y extent) in metres.
    pub fn height(&self) -> Real {
        self.max.y - self.min.y
    }

    /// Area in square metres.
    pub fn area(&self) -> Real {
        self.width() * self.height()
    }

    /// The larger of width and height.
    pub fn max_extent(&self) -> Real {
        self.width().max(self.height())
    }

    /// Length of the diagonal.
    pub fn diagonal(&self) -> Real {
        (self.max - self.min).norm()
    }

    /// True when `p` lies inside or on the rectangle.
    pub fn contains(&self, p: Point) -> bool {
        p.x >= self.min.x && p.x <= self.max.x && p.y >= self.min.y && p.y <= self.max.y
    }

    /// Distance from `p` to the nearest wall; 0 outside the bounds (the outside counts as solid).
    #[inline]
    pub fn wall_distance(&self, p: Point) -> Real {
        let d = (p.x - self.min.x)
            .min(self.max.x - p.x)
            .min(p.y - self.min.y)
            .min(self.max.y - p.y);
        d.max(0.0)
    }
}

/// The disc robot and its sensor (`[robot]`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Robot {
    /// Disc radius in metres (> 0).
    pub radius: Real,
    /// Driving speed in m/s (> 0), used by the simulator.
    pub speed: Real,
    /// Laser range in metres (> 0).
    pub sensor_range: Real,
    /// Beams per laser scan (>= 1).
    pub sensor_rays: u32,
    /// Side of the square cells that laser returns become in the robot's map, in metres (> 0).
    pub sensor_cell: Real,
    /// Standard deviation of each return's range, in metres (>= 0).
    pub sensor_noise: Real,
    /// Laser scans per simulated second (> 0, at most 100).
    pub scan_rate: Real,
    /// Deceleration the robot can always apply to stop, m/s^2 (> 0).
    pub braking: Real,
    /// How the body moves (`kinematics`): an ideal point on polylines, or a differential-drive base.
    pub kinematics: Kinematics,
    /// A unicycle's top turn rate, rad/s (> 0; `max_turn_rate`, default 1.5).
    pub max_turn_rate: Real,
    /// A unicycle's top change of forward speed, m/s^2 (> 0; `accel`, default `braking`).
    pub accel: Real,
    /// How often the path follower commands a unicycle, Hz (> 0, at most 1000; `control_rate`, default 20).
    pub control_rate: Real,
}

impl Robot {
    /// The deceleration the robot can always apply, m/s^2: `braking`, and for a unicycle no more than its
    /// `accel` either.
    pub fn deceleration(&self) -> Real {
        match self.kinematics {
            Kinematics::Point => self.braking,
            Kinematics::Unicycle => self.braking.min(self.accel),
        }
    }
}

/// How the robot's body moves (`[robot] kinematics`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Kinematics {
    /// An ideal point that follows polylines exactly at `speed`, braking at most `braking` (the default).
    #[default]
    Point,
    /// A differential-drive base: heading, forward speed `0 <= v <= speed`, turn rate at most
    /// `max_turn_rate`, speed changes at most `accel` per second; driven by velocity commands.
    Unicycle,
}

impl Kinematics {
    /// The names of the world file.
    pub const NAMES: &'static [&'static str] = &["point", "unicycle"];

    /// The kinematics of a name of [`Kinematics::NAMES`].
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "point" => Some(Self::Point),
            "unicycle" => Some(Self::Unicycle),
            _ => None,
        }
    }

    /// Its name in the world file.
    pub fn name(self) -> &'static str {
        match self {
            Self::Point => "point",
            Self::Unicycle => "unicycle",
        }
    }
}

impl Default for Robot {
    fn default() -> Self {
        Self {
            radius: 0.5,
            speed: 1.0,
            sensor_range: 30.0,
            sensor_rays: 360,
            sensor_cell: 0.1,
            sensor_noise: 0.0,
            scan_rate: 5.0,
            braking: 1.0,
            kinematics: Kinematics::Point,
            max_turn_rate: 1.5,
            accel: 1.0,
            control_rate: 20.0,
        }
    }
}

/// The weights and sampling step of eq. (1) (`[cost]`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CostParams {
    /// Weight of the integral of the state cost `c = 1/delta^2` (>= 0).
    pub w_a: Real,
    /// Weight of the length (>= 0; not both weights 0).
    pub w_b: Real,
    /// Sampling step along a segment in metres (> 0).
    pub resolution: Real,
}

impl Default for CostParams {
    fn default() -> Self {
        Self {
            w_a: 1.0,
            w_b: 1.0,
            resolution: 0.5,
        }
    }
}

/// Planner settings of the world file (`[planner]`); command-line flags override them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlannerParams {
    /// Seed of every random choice.
    pub seed: u64,
    /// Anytime improvement threshold of eq. (2), in [0, 1).
    pub eta_a: Real,
    /// Dynamic re-planning threshold of eq. (3), in [0, 1).
    pub eta_d: Real,
}

impl Default for PlannerParams {
    fn default() -> Self {
        Self {
            seed: 1,
            eta_a: 0.03,
            eta_d: 0.05,
        }
    }
}

/// Where an obstacle came from, for error messages and drawings.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ObstacleSource {
    /// The `index`-th `[[obstacles]]` entry of the world file (0-based).
    Listed(usize),
    /// Merged occupied cells of the `index`-th `[[occupancy]]` map (0-based).
    Occupancy(usize),
    /// Made by a program (a generator, a test, a sensor).
    Generated,
}

/// One obstacle of the world.
#[derive(Clone, Debug, PartialEq)]
pub struct Obstacle {
    /// Its geometry.
    pub shape: Shape,
    /// True when it is on the robot's map; false when only the sensor can find it.
    pub known: bool,
    /// Where it came from.
    pub source: ObstacleSource,
    /// When it exists (`present`); `None` = always.
    pub present: Option<Presence>,
    /// How it moves (`route` and `speed`); `None` = it stands still. Only unknown obstacles move.
    pub route: Option<Route>,
}

impl Obstacle {
    /// A standing obstacle that is always there.
    pub fn fixed(shape: Shape, known: bool, source: ObstacleSource) -> Self {
        Self {
            shape,
            known,
            source,
            present: None,
            route: None,
        }
    }

    /// True when it neither moves nor comes and goes: part of the true world at every time.
    pub fn is_static(&self) -> bool {
        self.present.is_none() && self.route.is_none()
    }

    /// The point of the shape that a route moves: a rect's centre, a circle's centre, a polygon's first point.
    pub fn anchor(&self) -> Point {
        match &self.shape {
            Shape::Rect { min, max } => nalgebra::center(min, max),
            Shape::Circle { center, .. } => *center,
            Shape::Polygon { points } => points.first().copied().unwrap_or(Point::origin()),
        }
    }

    /// Its shape in the true world at time `t` (seconds from the start of the mission), or `None` when it is
    /// not present then. A moving obstacle is translated so that its [`Obstacle::anchor`] sits on its route.
    pub fn shape_at(&self, t: Real) -> Option<Shape> {
        if self.present.is_some_and(|p| !p.contains(t)) {
            return None;
        }
        Some(match &self.route {
            None => self.shape.clone(),
            Some(r) => self.shape.translated(r.position_at(t) - self.anchor()),
        })
    }
}

/// When an obstacle exists: from `from` on, until `until` (exclusive) when given (`present = [t0, t1]` or
/// `[t0]`, simulated seconds from the start of the mission).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Presence {
    /// The first moment it is there (>= 0).
    pub from: Real,
    /// The moment it is gone (> `from`); `None` = it stays.
    pub until: Option<Real>,
}

impl Presence {
    /// True when the obstacle exists at time `t`: `from <= t < until`.
    #[inline]
    pub fn contains(&self, t: Real) -> bool {
        t >= self.from && self.until.is_none_or(|u| t < u)
    }
}

/// The route of a moving obstacle: its anchor walks the polyline `points` at `speed`, back and forth, from
/// `t = 0` (arc length `speed * t`, reflected at the ends).
#[derive(Clone, Debug, PartialEq)]
pub struct Route {
    /// The polyline, >= 2 points inside the bounds.
    pub points: Vec<Point>,
    /// Speed along it in m/s (> 0).
    pub speed: Real,
}

impl Route {
    /// Polyline length.
    pub fn length(&self) -> Real {
        crate::math::polyline_length(&self.points)
    }

    /// Arc length along the polyline at time `t`: `speed * t` folded back and forth into `[0, length]`.
    pub fn arc_at(&self, t: Real) -> Real {
        fold_arc(self.speed * t.max(0.0), self.length())
    }

    /// Where the anchor is at time `t`.
    pub fn position_at(&self, t: Real) -> Point {
        point_at_arc(&self.points, self.arc_at(t))
    }
}

/// `s` folded into `[0, len]` by reflection at both ends (period `2 len`).
pub(crate) fn fold_arc(s: Real, len: Real) -> Real {
    if len <= 0.0 {
        return 0.0;
    }
    let m = s.rem_euclid(2.0 * len);
    if m > len {
        2.0 * len - m
    } else {
        m
    }
}

/// The point at arc length `s` along the polyline `points` (clamped to its ends).
pub(crate) fn point_at_arc(points: &[Point], s: Real) -> Point {
    let mut left = s;
    for w in points.windows(2) {
        let l = (w[1] - w[0]).norm();
        if left <= l {
            return if l > 0.0 {
                w[0] + (w[1] - w[0]) * (left / l)
            } else {
                w[0]
            };
        }
        left -= l;
    }
    points.last().copied().unwrap_or(Point::origin())
}

/// A place the robot may have to visit.
#[derive(Clone, Debug, PartialEq)]
pub struct Landmark {
    /// Unique name.
    pub name: String,
    /// Position of the robot centre there.
    pub at: Point,
    /// Names of the actions to perform there, each once.
    pub tasks: Vec<String>,
}

/// Where the mission starts and ends (`[mission]`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mission {
    /// The landmark the robot starts at.
    pub start: LandmarkId,
    /// The landmark it must end at, if any.
    pub goal: Option<LandmarkId>,
    /// The robot's heading at the start, radians (`start_heading`; `None`: it faces its first path).
    pub start_heading: Option<Real>,
}

/// A checked world: every rule of `CONTRACTS.md` section 1 holds.
#[derive(Clone, Debug, PartialEq)]
pub struct World {
    /// Name (the file stem when the file gives none).
    pub name: String,
    /// The walls.
    pub bounds: Bounds,
    /// The robot.
    pub robot: Robot,
    /// The weights of eq. (1).
    pub cost: CostParams,
    /// Planner settings.
    pub planner: PlannerParams,
    /// All obstacles, listed ones first, then those of occupancy maps.
    pub obstacles: Vec<Obstacle>,
    /// The landmarks in file order.
    pub landmarks: Vec<Landmark>,
    /// Start and goal.
    pub mission: Mission,
}

impl World {
    /// The landmark with id `id`.
    ///
    /// # Panics
    /// When `id` is not a landmark of this world.
    pub fn landmark(&self, id: LandmarkId) -> &Landmark {
        &self.landmarks[id.index()]
    }

    /// The id of the landmark named `name`.
    pub fn landmark_id(&self, name: &str) -> Option<LandmarkId> {
        self.landmarks
            .iter()
            .position(|l| l.name == name)
            .map(LandmarkId::from_index)
    }

    /// Iterates over the ids of all landmarks, in file order.
    pub fn landmark_ids(&self) -> impl Iterator<Item = LandmarkId> + '_ {
        (0..self.landmarks.len()).map(LandmarkId::from_index)
    }

    /// The obstacles on the robot's map.
    pub fn known_obstacles(&self) -> impl Iterator<Item = &Obstacle> + '_ {
        self.obstacles.iter().filter(|o| o.known)
    }

    /// The obstacles only the sensor can find.
    pub fn unknown_obstacles(&self) -> impl Iterator<Item = &Obstacle> + '_ {
        self.obstacles.iter().filter(|o| !o.known)
    }

    /// Total number of tasks over all landmarks.
    pub fn task_count(&self) -> usize {
        self.landmarks.iter().map(|l| l.tasks.len()).sum()
    }
}
