//! A simulated 2-D laser scanner: `sensor_rays` beams spread evenly over a full turn, each ray-cast out to
//! `sensor_range` against the true world (known and unknown obstacles).
//!
//! What the laser reports becomes knowledge of the robot's map as **whole obstacles**: when any beam hits an
//! obstacle the robot did not know, the whole obstacle enters the map (the simulator knows the true shapes, and a
//! real robot would fit a shape to the returns). This is the simpler of the two choices and it is conservative for
//! planning: a partly seen wall is not assumed to end where the beams stop.

use tpp_geom::{ObstacleId, Point, Real, Space, Vector};

/// The scanner of a robot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Laser {
    /// Beams per scan (>= 1).
    pub rays: u32,
    /// Range in metres (> 0).
    pub range: Real,
}

/// One beam that hit an obstacle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Beam angle in radians, counter-clockwise from +x.
    pub angle: Real,
    /// Distance from the sensor to the hit point.
    pub distance: Real,
    /// The obstacle hit, as an id of the true-world space (the index into `World::obstacles` when that space
    /// was built with `ObstacleSet::All`).
    pub obstacle: ObstacleId,
}

impl Laser {
    /// Casts every beam from `origin` against `truth` and returns the hits in beam order.
    pub fn scan(&self, truth: &Space, origin: Point) -> Vec<Hit> {
        let rays = self.rays.max(1);
        let mut hits = Vec::new();
        for k in 0..rays {
            let angle = std::f64::consts::TAU * k as Real / rays as Real;
            let dir = Vector::new(angle.cos(), angle.sin());
            if let Some((distance, obstacle)) = truth.cast_ray(origin, dir, self.range) {
                hits.push(Hit {
                    angle,
                    distance,
                    obstacle,
                });
            }
        }
        hits
    }

    /// The distinct obstacles a scan from `origin` sees, in id order.
    pub fn seen_obstacles(&self, truth: &Space, origin: Point) -> Vec<ObstacleId> {
        let mut ids: Vec<ObstacleId> = self.scan(truth, origin).into_iter().map(|h| h.obstacle).collect();
        ids.sort_unstable();
        ids.dedup();
        ids
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tpp_geom::{point, Bounds, CostParams, Shape};

    #[test]
    fn sees_what_is_in_range_and_not_what_is_hidden() {
        let mut truth = Space::new(
            Bounds::new(point(0.0, 0.0), point(100.0, 100.0)),
            0.5,
            CostParams::default(),
        );
        let near = truth.add_obstacle(&Shape::Rect {
            min: point(20.0, 8.0),
            max: point(22.0, 12.0),
        });
        let hidden = truth.add_obstacle(&Shape::Circle {
            center: point(30.0, 10.0),
            radius: 1.0,
        });
        let far = truth.add_obstacle(&Shape::Circle {
            center: point(10.0, 80.0),
            radius: 2.0,
        });
        let laser = Laser { rays: 360, range: 30.0 };
        let seen = laser.seen_obstacles(&truth, point(10.0, 10.0));
        assert_eq!(
            seen,
            vec![near],
            "the circle behind the box and the far one are not seen"
        );
        let hits = laser.scan(&truth, point(10.0, 10.0));
        let straight = hits
            .iter()
            .find(|h| h.angle == 0.0)
            .expect("the beam along +x hits the box");
        assert!((straight.distance - 10.0).abs() < 1e-9);
        assert!(!seen.contains(&hidden) && !seen.contains(&far));
    }
}
