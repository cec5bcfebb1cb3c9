//! Moving and transient obstacles for generated worlds (`--movers N`, `--transient N`).
//!
//! Movers alternate between people (discs of 0.3 m radius walking at 0.6 to 1.4 m/s) and forklifts (1.2 x 2 m
//! boxes driving at 1 to 2 m/s). Each shuttles back and forth on a route of one or two axis-aligned legs (an
//! aisle, or an aisle and a turn) through the free space of the standing obstacles, kept clear of every
//! landmark by the robot's diameter, so no landmark is ever covered.
//! Transients alternate between pallets (1.2 m boxes, there from the start and taken away at a random time,
//! `present = [0, t1]`) and doors (0.3 x 2 m panels closed for a while, `present = [t0, t1]`), placed in free
//! space away from the landmarks. Every transient goes away in the end, so the world stays solvable.
//!
//! They are drawn from their own stream of the seed, after the standing world is made, so a world with
//! `movers = transients = 0` is the world the generator made before, byte for byte.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::GeneratorConfig;
use crate::math::{point, point_segment_distance, Point, Real};
use crate::shape::Shape;
use crate::space::Space;
use crate::world::{Bounds, CostParams, Obstacle, ObstacleSource, Presence, Route};

/// Tries to place one mover or transient before it is left out.
const TRIES: usize = 200;

/// Rounds to centimetres, as the other generators do.
fn cm(x: Real) -> Real {
    (x * 100.0).round() / 100.0
}

/// The moving and transient obstacles of `config` in the world of `standing` obstacles and `landmarks`.
pub(super) fn obstacles(
    config: &GeneratorConfig,
    bounds: Bounds,
    standing: &[Shape],
    landmarks: &[Point],
) -> Vec<Obstacle> {
    if config.movers == 0 && config.transients == 0 {
        return Vec::new();
    }
    let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
    rng.set_stream(u64::MAX);
    let keep_off = 2.0 * config.robot.radius + 0.5;
    let mut out = Vec::new();
    for k in 0..config.movers {
        let person = k % 2 == 0;
        let (reach, speed) = if person { (0.3, 0.6..1.4) } else { (1.2, 1.0..2.0) };
        let space = Space::new(bounds, reach + 0.1, CostParams::default());
        let space = standing.iter().fold(space, |mut s, sh| {
            s.add_obstacle(sh);
            s
        });
        if let Some(route) = route(&space, bounds, landmarks, reach + keep_off, &mut rng) {
            let c = route[0];
            let shape = if person {
                Shape::Circle { center: c, radius: 0.3 }
            } else {
                Shape::Rect {
                    min: point(cm(c.x - 0.6), cm(c.y - 1.0)),
                    max: point(cm(c.x + 0.6), cm(c.y + 1.0)),
                }
            };
            let mut o = Obstacle::fixed(shape, false, ObstacleSource::Generated);
            o.route = Some(Route {
                points: route,
                speed: cm(rng.random_range(speed)),
            });
            out.push(o);
        }
    }
    let space = standing
        .iter()
        .fold(Space::new(bounds, 0.0, CostParams::default()), |mut s, sh| {
            s.add_obstacle(sh);
            s
        });
    for k in 0..config.transients {
        let pallet = k % 2 == 0;
        let half = if pallet { point(0.6, 0.6) } else { point(0.15, 1.0) };
        if let Some(c) = free_spot(&space, bounds, landmarks, half.x.hypot(half.y) + keep_off, &mut rng) {
            let shape = Shape::Rect {
                min: point(cm(c.x - half.x), cm(c.y - half.y)),
                max: point(cm(c.x + half.x), cm(c.y + half.y)),
            };
            let mut o = Obstacle::fixed(shape, false, ObstacleSource::Generated);
            let from = if pallet { 0.0 } else { cm(rng.random_range(5.0..60.0)) };
            o.present = Some(Presence {
                from,
                until: Some(cm(from + rng.random_range(20.0..120.0))),
            });
            out.push(o);
        }
    }
    out
}

/// A random point at least `margin` inside the bounds.
fn random_point(bounds: Bounds, margin: Real, rng: &mut ChaCha8Rng) -> Point {
    point(
        cm(rng.random_range(bounds.min.x + margin..bounds.max.x - margin)),
        cm(rng.random_range(bounds.min.y + margin..bounds.max.y - margin)),
    )
}

/// A route of one or two axis-aligned legs whose swept disc (the space's radius) is free and which keeps
/// `keep_off` from every landmark.
fn route(
    space: &Space,
    bounds: Bounds,
    landmarks: &[Point],
    keep_off: Real,
    rng: &mut ChaCha8Rng,
) -> Option<Vec<Point>> {
    let margin = space.robot_radius() + 0.5;
    let clear = |a: Point, b: Point| {
        bounds.wall_distance(b) > margin
            && space.segment_valid(a, b)
            && landmarks.iter().all(|&l| point_segment_distance(l, a, b) > keep_off)
    };
    let span = (bounds.max_extent() / 3.0).clamp(4.0, 40.0);
    let leg = |from: Point, rng: &mut ChaCha8Rng| {
        let len = rng.random_range(0.4 * span..span);
        let sign = if rng.random_bool(0.5) { 1.0 } else { -1.0 };
        let to = if rng.random_bool(0.5) {
            point(cm(from.x + sign * len), from.y)
        } else {
            point(from.x, cm(from.y + sign * len))
        };
        clear(from, to).then_some(to)
    };
    for _ in 0..TRIES {
        let a = random_point(bounds, margin, rng);
        if !clear(a, a) {
            continue;
        }
        let Some(b) = leg(a, rng) else { continue };
        let mut pts = vec![a, b];
        if rng.random_bool(0.5) {
            if let Some(c) = leg(b, rng) {
                pts.push(c);
            }
        }
        return Some(pts);
    }
    None
}

/// A free point at least `keep_off` from every landmark and `reach` from the standing obstacles and walls.
fn free_spot(
    space: &Space,
    bounds: Bounds,
    landmarks: &[Point],
    keep_off: Real,
    rng: &mut ChaCha8Rng,
) -> Option<Point> {
    let reach = 1.2;
    (0..TRIES)
        .map(|_| random_point(bounds, reach + 0.5, rng))
        .find(|&c| space.clearance(c) > reach && landmarks.iter().all(|&l| (l - c).norm() > keep_off))
}
