//! The path follower of a velocity-driven robot: regulated pure pursuit (Macenski, Singh, Martin and Gines,
//! "Regulated Pure Pursuit for Robot Path Tracking", Autonomous Robots 2023; Nav2's controller), turning the
//! executive's path into `(v, omega)` at `robot.control_rate` (`docs/ALGORITHMS.md` section 12).
//!
//! Each control period, from the robot's pose and speed and the path ahead (it starts at the robot's
//! projection on the path):
//! 1. The look-ahead is `v * LOOKAHEAD_TIME` clamped to `[MIN_LOOKAHEAD, MAX_LOOKAHEAD]`. Its *carrot* is
//!    the point that far along the path. Where the path between the robot and the carrot strays more than
//!    [`MAX_CUT`] from the straight line to the carrot, or that line is not free in the robot's map, the
//!    look-ahead is halved (a corner is near); below [`MIN_LOOKAHEAD`] the carrot is the corner itself and
//!    the robot must stand there (a *corner stop*), then turn in place onto the next leg. So the robot never
//!    cuts a corner by more than [`MAX_CUT`], nor through what its map holds.
//! 2. When the heading error to the carrot exceeds [`ROTATE_ABOVE`] the robot stops and turns in place until it
//!    is below [`ROTATE_BELOW`] (hysteresis).
//! 3. Otherwise pure pursuit: curvature `kappa = 2 sin(alpha) / l` to the carrot at distance `l`, heading
//!    error `alpha`. The speed is regulated: cut on a tight curve (radius below [`MIN_RADIUS`], scaled by
//!    `r / MIN_RADIUS`), near obstacles of the robot's map (clearance below [`PROXIMITY`], scaled by
//!    `clearance / PROXIMITY`), never below [`MIN_SPEED`] while moving, and never more than lets it stand
//!    within the stop after one control period at that speed and braking at its deceleration (the stop rules
//!    of `CONTRACTS.md` section 5: a hold, the guard's limit, the move's target, a corner stop). The turn
//!    rate is `v * kappa`; past `max_turn_rate` the speed is cut so that the curvature is kept.

use tpp_geom::{Point, Real, Space};

use super::robot::{Pose, Twist};

/// Seconds of travel the look-ahead spans (Nav2's `lookahead_time`).
pub const LOOKAHEAD_TIME: Real = 1.5;
/// Shortest look-ahead, metres (Nav2's `min_lookahead_dist`).
pub const MIN_LOOKAHEAD: Real = 0.3;
/// Longest look-ahead, metres (Nav2's `max_lookahead_dist`).
pub const MAX_LOOKAHEAD: Real = 0.9;
/// The most the straight line to the carrot may stray from the path, metres.
pub const MAX_CUT: Real = 0.05;
/// Turn at a vertex above which the robot stands at the vertex and turns in place, radians: the pursuit at
/// its shortest look-ahead cuts a corner of turn `theta` by about `MIN_LOOKAHEAD / 2 * sin(theta / 2)`,
/// [`MAX_CUT`] at this turn.
pub const SHARP_TURN: Real = 0.68;
/// Heading error above which the robot stops and turns in place, radians.
pub const ROTATE_ABOVE: Real = 0.4;
/// Heading error below which a turn in place ends, radians.
pub const ROTATE_BELOW: Real = 0.05;
/// Radius below which the speed is cut in proportion, metres (Nav2's `regulated_linear_scaling_min_radius`).
pub const MIN_RADIUS: Real = 0.9;
/// Clearance below which the speed is cut in proportion, metres.
pub const PROXIMITY: Real = 0.5;
/// The least speed the regulation leaves while moving, m/s (Nav2's `regulated_linear_scaling_min_speed`).
pub const MIN_SPEED: Real = 0.1;
/// Gain of the turn in place: turn rate per radian of heading error, 1/s.
pub const ROTATE_GAIN: Real = 3.0;
/// How close to a stop the robot counts as standing at it, metres.
pub const STOP_TOLERANCE: Real = 0.02;
/// The bound the follower keeps: the most the robot's centre leaves the path it follows, metres. Made of
/// the corner cut and the pursuit arc's bulge (each at most [`MAX_CUT`]) and the drift while it stops to
/// turn in place; checked on random paths by a property test (`tests/unicycle.rs`; the worst of 3,000
/// random paths strayed less than 0.08 m).
pub const MAX_DEVIATION: Real = 0.1;

/// The limits of the body the follower commands.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyLimits {
    /// Top forward speed, m/s.
    pub speed: Real,
    /// Top turn rate, rad/s.
    pub max_turn_rate: Real,
    /// Deceleration it can always apply, m/s^2.
    pub deceleration: Real,
    /// Seconds between two commands.
    pub period: Real,
}

impl BodyLimits {
    /// The limits of `world`'s robot.
    pub fn of(robot: &tpp_geom::Robot) -> Self {
        Self {
            speed: robot.speed,
            max_turn_rate: robot.max_turn_rate,
            deceleration: robot.deceleration(),
            period: 1.0 / robot.control_rate,
        }
    }

    /// The highest speed from which the robot, driving one period at it and then braking, stands within
    /// `stop` metres.
    pub fn stop_speed(&self, stop: Real) -> Real {
        if !stop.is_finite() {
            return self.speed;
        }
        let (b, t) = (self.deceleration, self.period);
        (b * (-t + (t * t + 2.0 * stop.max(0.0) / b).sqrt())).min(self.speed)
    }
}

/// The follower's state between control periods.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Pursuit {
    /// Turning in place.
    rotating: bool,
}

/// What the follower decided in one period, for the executive and for tests.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Command {
    /// The velocity command.
    pub twist: Twist,
    /// The carrot.
    pub carrot: Point,
    /// The distance along the path at which the robot must stand (a corner stop or the given stop).
    pub stop: Real,
}

impl Pursuit {
    /// The command for one period: the robot at `pose` driving at `speed`, `ahead` the path from its
    /// projection on it, to stand `stop` metres along `ahead` (infinite: no stop), `map` the robot's map.
    pub fn command(
        &mut self,
        pose: Pose,
        speed: Real,
        ahead: &[Point],
        stop: Real,
        map: &Space,
        limits: &BodyLimits,
    ) -> Command {
        let length = tpp_geom::math::polyline_length(ahead);
        let (sharp, cap) = corners(ahead, speed, limits);
        let stop = stop.min(length).min(sharp);
        let (carrot, corner) = carrot(pose, ahead, lookahead(speed), stop, map);
        let stop = corner.map_or(stop, |c| c.min(stop));
        let to = carrot - pose.position;
        let distance = to.norm();
        let standing = stop <= STOP_TOLERANCE && distance <= STOP_TOLERANCE;
        let alpha = if distance > 1e-9 {
            wrap(to.y.atan2(to.x) - pose.heading)
        } else {
            0.0
        };
        if standing {
            self.rotating = false;
            return Command {
                twist: Twist::default(),
                carrot,
                stop,
            };
        }
        if alpha.abs() > ROTATE_ABOVE {
            self.rotating = true;
        } else if alpha.abs() < ROTATE_BELOW {
            self.rotating = false;
        }
        let kappa = if distance > 1e-9 {
            2.0 * alpha.sin() / distance
        } else {
            0.0
        };
        if self.rotating {
            // Stand first (still steering toward the carrot while it slows), then turn in place.
            let omega = if speed > 1e-6 {
                speed * kappa
            } else {
                ROTATE_GAIN * alpha
            };
            let omega = omega.clamp(-limits.max_turn_rate, limits.max_turn_rate);
            return Command {
                twist: Twist { v: 0.0, omega },
                carrot,
                stop,
            };
        }
        let v = regulated_speed(kappa, map.clearance(pose.position), stop, limits).min(cap);
        let mut omega = v * kappa;
        let mut v = v;
        if omega.abs() > limits.max_turn_rate {
            omega = limits.max_turn_rate.copysign(omega);
            v = limits.max_turn_rate / kappa.abs();
        }
        Command {
            twist: Twist { v, omega },
            carrot,
            stop,
        }
    }
}

/// What the corners ahead ask of the robot driving at `v` along `ahead`: the distance to the first corner it
/// must stand at (turning by more than [`SHARP_TURN`]; infinite: none within its braking horizon), and the
/// speed it may have now so that it can slow, braking at its deceleration, to the speed at which the
/// pursuit passes each gentler corner within [`MAX_CUT`] (its look-ahead then spans at most
/// `2 MAX_CUT / sin(turn / 2)`).
fn corners(ahead: &[Point], v: Real, limits: &BodyLimits) -> (Real, Real) {
    let b = limits.deceleration;
    let horizon = v * v / (2.0 * b) + v * limits.period + 2.0 * MAX_LOOKAHEAD;
    let mut along = 0.0;
    let mut cap = limits.speed;
    for w in ahead.windows(3) {
        along += (w[1] - w[0]).norm();
        if along > horizon {
            break;
        }
        let (d_in, d_out) = (w[1] - w[0], w[2] - w[1]);
        if d_in.norm() < 1e-9 || d_out.norm() < 1e-9 {
            continue;
        }
        let turn = wrap(d_out.y.atan2(d_out.x) - d_in.y.atan2(d_in.x)).abs();
        // A corner the robot stands at is behind it: it turns in place onto the next leg.
        if turn > SHARP_TURN && along > STOP_TOLERANCE {
            return (along, cap);
        }
        let reach = if turn > 1e-9 {
            2.0 * MAX_CUT / (turn / 2.0).sin()
        } else {
            Real::INFINITY
        };
        let v_corner = (reach / LOOKAHEAD_TIME).max(MIN_SPEED);
        let before = (along - reach / 2.0).max(0.0);
        cap = cap.min((v_corner * v_corner + 2.0 * b * before).sqrt());
    }
    (Real::INFINITY, cap)
}

/// The look-ahead at speed `v`.
fn lookahead(v: Real) -> Real {
    (v * LOOKAHEAD_TIME).clamp(MIN_LOOKAHEAD, MAX_LOOKAHEAD)
}

/// The speed for curvature `kappa` with `clearance` to the nearest obstacle of the robot's map and `stop`
/// metres to stand in (see the module docs, step 3).
fn regulated_speed(kappa: Real, clearance: Real, stop: Real, limits: &BodyLimits) -> Real {
    let mut v = limits.speed;
    let radius = if kappa.abs() > 1e-9 {
        1.0 / kappa.abs()
    } else {
        Real::INFINITY
    };
    if radius < MIN_RADIUS {
        v *= radius / MIN_RADIUS;
    }
    if clearance < PROXIMITY {
        v *= clearance.max(0.0) / PROXIMITY;
    }
    v = v.max(MIN_SPEED.min(limits.speed));
    v.min(limits.stop_speed(stop))
}

/// The carrot for look-ahead `look` from the robot at `pose` along `ahead` (clamped to `stop`), and a
/// corner stop when one is needed: the distance along `ahead` of the corner the robot must stand at (see the
/// module docs). A look-ahead longer than the shortest is also halved while the pursuit's arc to the carrot
/// would bulge more than [`MAX_CUT`] from the straight line to it (`l / 2 * tan(alpha / 2)` at heading error
/// `alpha`).
fn carrot(pose: Pose, ahead: &[Point], look: Real, stop: Real, map: &Space) -> (Point, Option<Real>) {
    let q = pose.position;
    let mut l = look;
    while l >= MIN_LOOKAHEAD * (1.0 - 1e-9) {
        let (c, between) = walk(ahead, l.min(stop));
        let to = c - q;
        let alpha = wrap(to.y.atan2(to.x) - pose.heading)
            .abs()
            .min(std::f64::consts::FRAC_PI_2);
        let shortest = l < 2.0 * MIN_LOOKAHEAD;
        let bulge = to.norm() / 2.0 * (alpha / 2.0).tan();
        if straight_enough(q, c, &between) && map.segment_valid(q, c) && (shortest || bulge <= MAX_CUT) {
            return (c, None);
        }
        l *= 0.5;
    }
    // A corner within the shortest look-ahead: stand at the first vertex past the robot, then turn.
    let mut along = 0.0;
    for w in ahead.windows(2) {
        along += (w[1] - w[0]).norm();
        if along > STOP_TOLERANCE {
            return (w[1], Some(along.min(stop)));
        }
    }
    let end = ahead.last().copied().unwrap_or(q);
    (end, Some(0.0))
}

/// The point `s` metres along `path` (its end when shorter) and the vertices passed on the way.
fn walk(path: &[Point], s: Real) -> (Point, Vec<Point>) {
    let mut left = s.max(0.0);
    let mut passed = Vec::new();
    for w in path.windows(2) {
        let gap = (w[1] - w[0]).norm();
        if gap >= left {
            let p = if gap > 0.0 {
                w[0] + (w[1] - w[0]) * (left / gap)
            } else {
                w[0]
            };
            return (p, passed);
        }
        left -= gap;
        passed.push(w[1]);
    }
    (
        path.last().copied().unwrap_or_else(|| tpp_geom::point(0.0, 0.0)),
        passed,
    )
}

/// True when every point of `between` lies within [`MAX_CUT`] of the segment `a`-`b`.
fn straight_enough(a: Point, b: Point, between: &[Point]) -> bool {
    between.iter().all(|&p| segment_distance(a, b, p) <= MAX_CUT)
}

/// Distance from `p` to the segment `a`-`b`.
pub fn segment_distance(a: Point, b: Point, p: Point) -> Real {
    let ab = b - a;
    let len2 = ab.norm_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(&ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a + ab * t - p).norm()
}

/// An angle in `(-pi, pi]`.
pub fn wrap(a: Real) -> Real {
    let tau = std::f64::consts::TAU;
    let r = a.rem_euclid(tau);
    if r > std::f64::consts::PI {
        r - tau
    } else {
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tpp_geom::{point, Bounds, CostParams};

    fn open() -> Space {
        Space::new(
            Bounds::new(point(-50.0, -50.0), point(50.0, 50.0)),
            0.3,
            CostParams::default(),
        )
    }

    fn limits() -> BodyLimits {
        BodyLimits {
            speed: 1.0,
            max_turn_rate: 1.5,
            deceleration: 1.0,
            period: 0.05,
        }
    }

    #[test]
    fn drives_straight_at_speed_and_slows_for_the_stop() {
        let mut f = Pursuit::default();
        let ahead = [point(0.0, 0.0), point(10.0, 0.0)];
        let c = f.command(
            Pose::new(point(0.0, 0.0), 0.0),
            1.0,
            &ahead,
            Real::INFINITY,
            &open(),
            &limits(),
        );
        assert!((c.twist.v - 1.0).abs() < 1e-12 && c.twist.omega.abs() < 1e-12, "{c:?}");
        assert!((c.carrot - point(1.5f64.min(MAX_LOOKAHEAD), 0.0)).norm() < 1e-12);
        let c = f.command(Pose::new(point(0.0, 0.0), 0.0), 1.0, &ahead, 0.2, &open(), &limits());
        // Within the stop after one period at v and braking: v T + v^2 / 2b <= 0.2.
        let v = c.twist.v;
        assert!(v * 0.05 + v * v / 2.0 <= 0.2 + 1e-12 && v > 0.5, "{v}");
    }

    #[test]
    fn stops_at_a_sharp_corner_and_turns_in_place() {
        let mut f = Pursuit::default();
        let ahead = [point(0.0, 0.0), point(0.4, 0.0), point(0.4, 5.0)];
        let c = f.command(
            Pose::new(point(0.0, 0.0), 0.0),
            1.0,
            &ahead,
            Real::INFINITY,
            &open(),
            &limits(),
        );
        assert_eq!(c.carrot, point(0.4, 0.0), "the corner itself");
        assert!((c.stop - 0.4).abs() < 1e-12);
        // At the corner, facing +x: stand, then turn left.
        let at = [point(0.4, 0.0), point(0.4, 5.0)];
        let c = f.command(
            Pose::new(point(0.4, 0.0), 0.0),
            0.0,
            &at,
            Real::INFINITY,
            &open(),
            &limits(),
        );
        assert_eq!(c.twist.v, 0.0);
        assert!(c.twist.omega > 1.0, "{c:?}");
        let c = f.command(
            Pose::new(point(0.4, 0.0), 0.0),
            0.3,
            &at,
            Real::INFINITY,
            &open(),
            &limits(),
        );
        assert_eq!(c.twist, Twist::default(), "still moving: stand first");
    }

    #[test]
    fn the_turn_rate_limit_keeps_the_curvature() {
        let mut f = Pursuit::default();
        let ahead = [point(0.0, 0.0), point(0.3, 0.15), point(0.6, 0.3)];
        let c = f.command(
            Pose::new(point(0.0, 0.0), 0.0),
            1.0,
            &ahead,
            Real::INFINITY,
            &open(),
            &limits(),
        );
        assert!(c.twist.omega.abs() <= 1.5 + 1e-12);
        assert!(c.twist.v <= 1.0 && c.twist.v > 0.0);
        assert!((wrap(3.5 * std::f64::consts::PI) + 0.5 * std::f64::consts::PI).abs() < 1e-12);
    }
}
