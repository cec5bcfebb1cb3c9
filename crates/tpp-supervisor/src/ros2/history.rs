//! The last poses received, by their stamps, so that a scan is placed at the pose the robot had when it was
//! taken (linear between the two poses around its stamp; the nearest end outside them, never extrapolated),
//! and the speed of a pose source that carries none (`/amcl_pose`).

use std::collections::VecDeque;

use tpp_geom::Real;

use crate::executive::robot::Pose;

/// Poses kept (at 50 Hz odometry, 2 s).
pub const KEPT: usize = 100;

/// Recent poses in stamp order.
#[derive(Clone, Debug, Default)]
pub struct PoseHistory {
    poses: VecDeque<(Real, Pose)>,
}

/// `b - a` turned into `(-pi, pi]`.
fn angle_diff(a: Real, b: Real) -> Real {
    let d = (b - a).rem_euclid(std::f64::consts::TAU);
    if d > std::f64::consts::PI {
        d - std::f64::consts::TAU
    } else {
        d
    }
}

impl PoseHistory {
    /// Adds a pose stamped `t`; one older than the newest kept is out of order and ignored.
    pub fn push(&mut self, t: Real, pose: Pose) {
        if self.poses.back().is_some_and(|&(last, _)| t < last) {
            return;
        }
        if self.poses.len() == KEPT {
            self.poses.pop_front();
        }
        self.poses.push_back((t, pose));
    }

    /// The pose at stamp `t`.
    pub fn at(&self, t: Real) -> Option<Pose> {
        let after = self.poses.iter().position(|&(s, _)| s >= t);
        match after {
            None => self.poses.back().map(|p| p.1),
            Some(0) => self.poses.front().map(|p| p.1),
            Some(k) => {
                let ((t0, a), (t1, b)) = (self.poses[k - 1], self.poses[k]);
                let f = if t1 > t0 { (t - t0) / (t1 - t0) } else { 1.0 };
                let position = a.position + (b.position - a.position) * f;
                Some(Pose::new(position, a.heading + angle_diff(a.heading, b.heading) * f))
            }
        }
    }

    /// The speed between the two newest poses, when their stamps differ.
    pub fn speed(&self) -> Option<Real> {
        let n = self.poses.len();
        if n < 2 {
            return None;
        }
        let ((t0, a), (t1, b)) = (self.poses[n - 2], self.poses[n - 1]);
        (t1 > t0).then(|| (b.position - a.position).norm() / (t1 - t0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tpp_geom::point;

    #[test]
    fn a_scan_between_two_poses_gets_the_pose_between_them() {
        let mut h = PoseHistory::default();
        assert_eq!(h.at(1.0), None);
        h.push(1.0, Pose::new(point(0.0, 0.0), 3.0));
        h.push(2.0, Pose::new(point(1.0, 2.0), -3.0));
        h.push(1.5, Pose::new(point(9.0, 9.0), 0.0)); // out of order: ignored
        let mid = h.at(1.25).unwrap();
        assert!((mid.position - point(0.25, 0.5)).norm() < 1e-12);
        // Across +-pi the short way: 3.0 -> -3.0 is +0.283 rad, a quarter of it at 1.25.
        let want = 3.0 + 0.25 * (std::f64::consts::TAU - 6.0);
        assert!((mid.heading - want).abs() < 1e-12, "{}", mid.heading);
        assert_eq!(h.at(0.5).unwrap().position, point(0.0, 0.0));
        assert_eq!(h.at(7.0).unwrap().position, point(1.0, 2.0));
        assert!((h.speed().unwrap() - 5f64.sqrt()).abs() < 1e-12);
        for k in 0..2 * KEPT {
            h.push(3.0 + k as Real, Pose::new(point(0.0, 0.0), 0.0));
        }
        assert_eq!(h.poses.len(), KEPT);
    }
}
