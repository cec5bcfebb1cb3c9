//! The simulated robot's bodies: how a motion command moves them in one tick.
//!
//! - The *point* body (`[robot] kinematics = "point"`, the default) is an ideal point on polylines: it takes
//!   a path to follow ([`Motion::Follow`](crate::executive::robot::Motion)), stands on its first point, and
//!   drives along it at `robot.speed`, braking at most `robot.braking` toward its stop
//!   ([`brake_advance`]).
//! - The *unicycle* body (`"unicycle"`) is a differential-drive base: it takes velocity commands `(v,
//!   omega)`, clamps them to `0 <= v <= speed`, `|omega| <= max_turn_rate`, and changes its speed by at most
//!   `accel` per second; it integrates exactly (straight lines and circular arcs, [`arc`]), never by Euler
//!   steps.

use tpp_geom::{point, Point, Real};

/// Sub-steps of one tick's braking integration.
const SUB_STEPS: usize = 10;

/// The distance driven in `dt` seconds from speed `v` toward a stop `ahead` metres away (infinite: no
/// stop), at top speed `v_max` and braking at most `braking`; returns `(distance, speed at the end)`. The
/// speed never exceeds `sqrt(2 * braking * left)`, so the robot can always stop in what is left.
pub fn brake_advance(v: Real, v_max: Real, braking: Real, ahead: Real, dt: Real) -> (Real, Real) {
    if !ahead.is_finite() {
        return ((v_max * dt).max(0.0), v_max);
    }
    let h = dt / SUB_STEPS as Real;
    let mut driven = 0.0;
    let mut speed = v;
    for _ in 0..SUB_STEPS {
        let left = (ahead - driven).max(0.0);
        speed = v_max.min((2.0 * braking * left).sqrt());
        driven = (driven + speed * h).min(ahead);
    }
    if ahead - driven <= 1e-9 {
        speed = 0.0;
    }
    (driven, speed)
}

/// Where a unicycle at `(position, heading)` is after `dt` seconds at constant forward speed `v` and turn
/// rate `omega`: a straight line when `omega` is 0, else the arc of radius `v / omega` (a turn in place when
/// `v` is 0). Exact.
pub fn arc(position: Point, heading: Real, v: Real, omega: Real, dt: Real) -> (Point, Real) {
    let turned = heading + omega * dt;
    if omega.abs() < 1e-12 {
        let d = v * dt;
        return (
            point(position.x + d * heading.cos(), position.y + d * heading.sin()),
            heading,
        );
    }
    let r = v / omega;
    let p = point(
        position.x + r * (turned.sin() - heading.sin()),
        position.y - r * (turned.cos() - heading.cos()),
    );
    (p, turned)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn braking_stops_in_the_distance_left_and_never_past_it() {
        let (braking, v_max) = (1.0, 1.0);
        let mut v = 1.0;
        let mut left = 0.5; // exactly the stopping distance
        let mut ticks = 0;
        while left > 0.0 && ticks < 100 {
            let (d, s) = brake_advance(v, v_max, braking, left, 0.1);
            assert!(d <= left + 1e-12);
            assert!(s <= v + 1e-12, "never speeds up while braking");
            // Deceleration stays near the limit (Euler slack of the sub-steps).
            assert!((v - s) / 0.1 <= braking * 1.2 || s == 0.0);
            left -= d;
            v = s;
            ticks += 1;
        }
        assert!(
            left.abs() <= 1e-9 && v == 0.0,
            "stops at the hold: left {left}, speed {v}"
        );
        let (d, s) = brake_advance(1.0, 1.0, 1.0, Real::INFINITY, 0.1);
        assert_eq!((d, s), (0.1, 1.0));
    }

    #[test]
    fn arcs_are_exact_circles() {
        // A quarter turn at 1 m/s and pi/2 rad/s for 1 s: a quarter circle of radius 2/pi.
        let half_pi = std::f64::consts::FRAC_PI_2;
        let (p, h) = arc(point(0.0, 0.0), 0.0, 1.0, half_pi, 1.0);
        let r = 1.0 / half_pi;
        assert!(
            (p - point(r, r)).norm() < 1e-12 && (h - half_pi).abs() < 1e-12,
            "{p:?} {h}"
        );
        let (p, h) = arc(point(1.0, 1.0), 0.3, 0.0, 1.0, 0.5);
        assert_eq!((p, h), (point(1.0, 1.0), 0.8), "a turn in place");
        let (p, _) = arc(point(0.0, 0.0), half_pi, 2.0, 0.0, 0.5);
        assert!((p - point(0.0, 1.0)).norm() < 1e-12, "straight ahead");
    }
}
