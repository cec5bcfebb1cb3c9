//! Properties of the differential-drive body and its path follower: the body never exceeds its speed, turn
//! rate or acceleration and integrates exactly (arcs compose as the closed form says); the follower keeps
//! within its deviation bound on random paths and stands at their ends.

use std::path::Path;

use proptest::prelude::*;
use tpp_geom::{point, Point, Real, Space, World};
use tpp_supervisor::executive::follower::{BodyLimits, Pursuit, MAX_DEVIATION, STOP_TOLERANCE};
use tpp_supervisor::executive::path::Follower;
use tpp_supervisor::executive::robot::{Motion, Pose, Robot, Twist};
use tpp_supervisor::sim::body::arc;
use tpp_supervisor::sim::robot::SimRobot;

/// An empty 200 m hall with a unicycle robot.
fn hall() -> World {
    let text = "[bounds]\nmin = [-100, -100]\nmax = [100, 100]\n[robot]\nkinematics = \"unicycle\"\nspeed = 1.2\n\
                max_turn_rate = 1.5\naccel = 0.8\nbraking = 1.0\n[[landmarks]]\nname = \"a\"\nat = [0, 0]\n\
                [mission]\nstart = \"a\"\n";
    tpp_geom::parse_world(text, Path::new("hall.toml")).expect("a valid world")
}

fn distance_to_path(path: &[Point], q: Point) -> Real {
    path.windows(2)
        .map(|w| tpp_supervisor::executive::follower::segment_distance(w[0], w[1], q))
        .fold(Real::INFINITY, Real::min)
}

/// A random polyline from the origin: legs of 0.5 to 8 m turning by up to 170 degrees either way.
fn polyline() -> impl Strategy<Value = Vec<Point>> {
    proptest::collection::vec((0.5..8.0f64, -2.97..2.97f64), 1..6).prop_map(|legs| {
        let mut out = vec![point(0.0, 0.0)];
        let mut heading: Real = 0.0;
        for (len, turn) in legs {
            heading += turn;
            let last = *out.last().unwrap();
            out.push(point(last.x + len * heading.cos(), last.y + len * heading.sin()));
        }
        out
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Whatever it is told, the body keeps `0 <= v <= speed`, `|omega| <= max_turn_rate` and
    /// `|dv/dt| <= accel`.
    #[test]
    fn the_body_never_exceeds_its_limits(commands in proptest::collection::vec((-3.0..3.0f64, -5.0..5.0f64, 0.01..0.3f64), 1..40)) {
        let world = hall();
        let statics = Space::from_world(&world, tpp_geom::ObstacleSet::Known);
        let mut robot = SimRobot::new(&world, &statics, 1, (0.0, Pose::new(point(0.0, 0.0), 0.0)), false);
        let r = &world.robot;
        for (v, omega, dt) in commands {
            let (v0, pose0) = (robot.speed(), robot.pose());
            robot.send(Motion::Velocity(Twist { v, omega }));
            let progress = robot.advance(dt);
            let v1 = robot.speed();
            prop_assert!((0.0..=r.speed + 1e-12).contains(&v1));
            prop_assert!((v1 - v0).abs() <= r.accel * dt + 1e-9, "{v0} -> {v1} in {dt}");
            let mut last = (0.0, pose0);
            for &(t, pose) in &progress.poses {
                let turned = (pose.heading - last.1.heading).abs();
                prop_assert!(turned <= r.max_turn_rate * (t - last.0) + 1e-9);
                last = (t, pose);
            }
        }
        prop_assert_eq!(robot.collisions(), 0);
    }

    /// Integration is exact: an arc of `h1 + h2` seconds is the arc of `h1` followed by that of `h2`, and a
    /// full turn at constant command comes back to its start.
    #[test]
    fn arcs_compose_exactly(x in -5.0..5.0f64, y in -5.0..5.0f64, h in -3.0..3.0f64, v in 0.0..2.0f64, w in -2.0..2.0f64, h1 in 0.0..2.0f64, h2 in 0.0..2.0f64) {
        let (p, a) = arc(point(x, y), h, v, w, h1);
        let (p, a) = arc(p, a, v, w, h2);
        let (q, b) = arc(point(x, y), h, v, w, h1 + h2);
        prop_assert!((p - q).norm() < 1e-9 && (a - b).abs() < 1e-9);
        if w.abs() > 0.1 {
            let (p, _) = arc(point(x, y), h, v, w, std::f64::consts::TAU / w.abs());
            prop_assert!((p - point(x, y)).norm() < 1e-9);
        }
    }

    /// On a random path in open space the follower keeps the robot within [`MAX_DEVIATION`] of the path
    /// and stands at its end.
    #[test]
    fn the_follower_keeps_within_its_bound(path in polyline()) {
        let world = hall();
        let statics = Space::from_world(&world, tpp_geom::ObstacleSet::Known);
        let heading = (path[1].y - path[0].y).atan2(path[1].x - path[0].x);
        let mut robot = SimRobot::new(&world, &statics, 1, (0.0, Pose::new(path[0], heading)), false);
        let limits = BodyLimits::of(&world.robot);
        let mut follower = Follower::new(path.clone());
        let mut pursuit = Pursuit::default();
        let end = *path.last().unwrap();
        let mut worst: Real = 0.0;
        for _ in 0..20_000 {
            let pose = robot.pose();
            follower.track(pose.position);
            let ahead = follower.remaining();
            let stop = follower.remaining_length();
            if (pose.position - end).norm() <= STOP_TOLERANCE {
                break;
            }
            let command = pursuit.command(pose, robot.speed(), &ahead, stop, &statics, &limits);
            robot.send(Motion::Velocity(command.twist));
            for (_, p) in robot.advance(limits.period).poses {
                worst = worst.max(distance_to_path(&path, p.position));
            }
        }
        prop_assert!((robot.pose().position - end).norm() <= STOP_TOLERANCE, "stood at {:?}, not {end:?}", robot.pose());
        prop_assert!(worst <= MAX_DEVIATION, "strayed {worst} m from {path:?}");
    }
}
