//! The simulated 2-D laser of `CONTRACTS.md` section 1: `sensor_rays` beams over a full turn, each the exact
//! range to the nearest obstacle of the true world at that moment (or a wall) within `sensor_range`, plus
//! Gaussian noise of standard deviation `sensor_noise` drawn from the caller's seeded generator.
//!
//! Beam `k` points at angle `2 pi k / rays`, counter-clockwise from +x. A scan casts all its beams at once
//! ([`TrueWorld::cast_fan`]): one query of the [`TrueWorld`]'s R-tree for what lies within range, then each
//! obstacle against only the beams its bounding box spans, never a loop over all obstacles.

use rand::Rng;
use rand_chacha::ChaCha8Rng;

use crate::math::{Point, Real, Vector};
use crate::timed::TrueWorld;
use crate::world::Robot;

/// A laser scanner: its beam directions, range and noise.
#[derive(Clone, Debug, PartialEq)]
pub struct Laser {
    dirs: Vec<Vector>,
    range: Real,
    noise: Real,
}

impl Laser {
    /// A laser of `rays` beams (at least 1 is used), range `range` (> 0) and range noise `noise` (>= 0).
    pub fn new(rays: u32, range: Real, noise: Real) -> Self {
        let n = rays.max(1);
        let dirs = (0..n)
            .map(|k| {
                let a = std::f64::consts::TAU * Real::from(k) / Real::from(n);
                Vector::new(a.cos(), a.sin())
            })
            .collect();
        Self {
            dirs,
            range,
            noise: noise.max(0.0),
        }
    }

    /// The laser of `robot` (`sensor_rays`, `sensor_range`, `sensor_noise`).
    pub fn of_robot(robot: &Robot) -> Self {
        Self::new(robot.sensor_rays, robot.sensor_range, robot.sensor_noise)
    }

    /// The unit direction of every beam, in beam order.
    pub fn directions(&self) -> &[Vector] {
        &self.dirs
    }

    /// The range in metres.
    pub fn range(&self) -> Real {
        self.range
    }

    /// The noise's standard deviation in metres.
    pub fn noise(&self) -> Real {
        self.noise
    }

    /// One scan from `origin` at time `t`: per beam, the measured range of its return, or `None` when nothing
    /// lies within range. With noise, every return draws one Gaussian from `rng` (in beam order) and the
    /// measured range is clamped to `[0, range]`; without noise nothing is drawn.
    pub fn scan(&self, truth: &TrueWorld, origin: Point, t: Real, rng: &mut ChaCha8Rng) -> Vec<Option<Real>> {
        let mut out = Vec::with_capacity(self.dirs.len());
        self.scan_into(truth, origin, t, rng, &mut out);
        out
    }

    /// [`Laser::scan`] into a reused buffer (cleared first).
    pub fn scan_into(
        &self,
        truth: &TrueWorld,
        origin: Point,
        t: Real,
        rng: &mut ChaCha8Rng,
        out: &mut Vec<Option<Real>>,
    ) {
        truth.cast_fan(origin, &self.dirs, self.range, t, out);
        if self.noise > 0.0 {
            for r in out.iter_mut().flatten() {
                *r = (*r + self.noise * gaussian(rng)).clamp(0.0, self.range);
            }
        }
    }
}

/// A standard normal draw (Box-Muller, one of the pair).
fn gaussian(rng: &mut ChaCha8Rng) -> Real {
    // u1 in (0, 1]: the logarithm stays finite.
    let u1: Real = 1.0 - rng.random::<Real>();
    let u2: Real = rng.random::<Real>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    fn hall() -> TrueWorld {
        let text = "[bounds]\nmin = [0, 0]\nmax = [40, 20]\n[[obstacles]]\nshape = \"rect\"\nmin = [20, 8]\nmax = [22, 12]\nknown = false\n[[landmarks]]\nname = \"a\"\nat = [10, 10]\n[mission]\nstart = \"a\"\n";
        TrueWorld::new(&crate::parse_world(text, std::path::Path::new("hall.toml")).unwrap())
    }

    #[test]
    fn beams_return_exact_ranges_to_obstacles_and_walls() {
        let truth = hall();
        let laser = Laser::new(4, 30.0, 0.0);
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let r = laser.scan(&truth, crate::point(10.0, 10.0), 0.0, &mut rng);
        // East: the box at 10 m; north and south: the walls at 10 m; west: the wall at 10 m.
        assert_eq!(r.len(), 4);
        assert!((r[0].unwrap() - 10.0).abs() < 1e-12);
        for (k, beam) in r.iter().enumerate().skip(1) {
            assert!((beam.unwrap() - 10.0).abs() < 1e-9, "beam {k}: {beam:?}");
        }
        let short = Laser::new(4, 5.0, 0.0).scan(&truth, crate::point(10.0, 10.0), 0.0, &mut rng);
        assert!(short.iter().all(Option::is_none));
    }

    #[test]
    fn noise_is_seeded_and_about_the_right_size() {
        let truth = hall();
        let laser = Laser::new(2000, 30.0, 0.05);
        let scan = |seed| {
            laser.scan(
                &truth,
                crate::point(10.0, 10.0),
                0.0,
                &mut ChaCha8Rng::seed_from_u64(seed),
            )
        };
        assert_eq!(scan(7), scan(7));
        assert_ne!(scan(7), scan(8));
        let exact =
            Laser::new(2000, 30.0, 0.0).scan(&truth, crate::point(10.0, 10.0), 0.0, &mut ChaCha8Rng::seed_from_u64(7));
        let errs: Vec<Real> = scan(7)
            .iter()
            .zip(&exact)
            .filter_map(|(a, b)| Some(a.as_ref()? - b.as_ref()?))
            .collect();
        let n = errs.len() as Real;
        let mean = errs.iter().sum::<Real>() / n;
        let sd = (errs.iter().map(|e| (e - mean).powi(2)).sum::<Real>() / n).sqrt();
        assert!(mean.abs() < 0.01 && (sd - 0.05).abs() < 0.01, "mean {mean}, sd {sd}");
    }
}
