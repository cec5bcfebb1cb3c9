//! The simulated disc robot's motion: a follower that drives along a polyline at constant speed, reporting
//! every piece of motion (so each can be checked against the true world), and the projection of a point
//! onto a polyline (for the remaining cost `c_p'` of eq. 3).

use tpp_geom::{Point, Real};

/// How far ahead along the path [`Follower::track`] looks for the robot's projection, metres (a robot moves
/// a few centimetres between two looks).
pub const TRACK_WINDOW: Real = 1.0;

/// Drives along a polyline, one distance at a time.
#[derive(Clone, Debug, PartialEq)]
pub struct Follower {
    path: Vec<Point>,
    /// Index of the segment the robot is on (`path[seg]` to `path[seg + 1]`).
    seg: usize,
    pos: Point,
}

/// A point the robot reached while advancing, with the distance driven to get there in this call.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Waypoint {
    /// Where.
    pub at: Point,
    /// Distance driven since the start of the call, metres.
    pub driven: Real,
    /// True when it is a vertex of the path (a corner), false for the point where the call stopped.
    pub vertex: bool,
}

impl Follower {
    /// A follower at the first point of `path` (a path of one point is already done).
    pub fn new(path: Vec<Point>) -> Self {
        let pos = path.first().copied().unwrap_or_else(|| tpp_geom::point(0.0, 0.0));
        Self { path, seg: 0, pos }
    }

    /// The robot's position.
    pub fn position(&self) -> Point {
        self.pos
    }

    /// The whole path being followed.
    pub fn path(&self) -> &[Point] {
        &self.path
    }

    /// True when the robot stands at the last point.
    pub fn is_done(&self) -> bool {
        self.seg + 1 >= self.path.len()
    }

    /// What is left to drive: the robot's position, then the vertices ahead.
    pub fn remaining(&self) -> Vec<Point> {
        let mut out = vec![self.pos];
        if self.seg + 1 < self.path.len() {
            out.extend_from_slice(&self.path[self.seg + 1..]);
        }
        out
    }

    /// Moves the follower to the point of the path closest to `q` among the segments from its own on that
    /// begin within [`TRACK_WINDOW`] of it along the path (a robot that does not drive the path exactly is
    /// tracked by its projection; it never goes back, and never jumps to a later stretch of a path that
    /// comes back near itself).
    pub fn track(&mut self, q: Point) {
        let mut best: Option<(Real, usize, Point)> = None;
        let mut along = 0.0;
        for i in self.seg..self.path.len().saturating_sub(1) {
            if along > TRACK_WINDOW {
                break;
            }
            let (a, b) = (if i == self.seg { self.pos } else { self.path[i] }, self.path[i + 1]);
            along += (b - a).norm();
            let ab = b - a;
            let len2 = ab.norm_squared();
            let t = if len2 > 0.0 {
                ((q - a).dot(&ab) / len2).clamp(0.0, 1.0)
            } else {
                1.0
            };
            let p = a + ab * t;
            let d = (q - p).norm();
            if best.is_none_or(|(bd, _, _)| d < bd - 1e-12) {
                best = Some((d, i, p));
            }
        }
        if let Some((_, i, p)) = best {
            if p == self.path[i + 1] {
                (self.seg, self.pos) = (i + 1, p);
            } else {
                (self.seg, self.pos) = (i, p);
            }
        }
    }

    /// Length of what is left to drive.
    pub fn remaining_length(&self) -> Real {
        tpp_geom::math::polyline_length(&self.remaining())
    }

    /// Drives `distance` metres along the path (less when the path ends first) and returns the points
    /// reached in order: every vertex passed, then the stopping point when it is not a vertex. Consecutive
    /// returned points (starting from the position before the call) are the straight pieces of motion.
    pub fn advance(&mut self, distance: Real) -> Vec<Waypoint> {
        let mut out = Vec::new();
        let mut left = distance.max(0.0);
        let mut driven = 0.0;
        while self.seg + 1 < self.path.len() {
            let next = self.path[self.seg + 1];
            let gap = (next - self.pos).norm();
            if gap <= left {
                left -= gap;
                driven += gap;
                self.pos = next;
                self.seg += 1;
                out.push(Waypoint {
                    at: next,
                    driven,
                    vertex: true,
                });
                continue;
            }
            if left > 0.0 {
                self.pos += (next - self.pos) * (left / gap);
                driven += left;
                out.push(Waypoint {
                    at: self.pos,
                    driven,
                    vertex: false,
                });
            }
            break;
        }
        out
    }
}

/// The point of `path` closest to `q` and the index of the segment it lies on (the first such segment on
/// ties). `None` for an empty path.
pub fn project(path: &[Point], q: Point) -> Option<(usize, Point)> {
    if path.len() == 1 {
        return Some((0, path[0]));
    }
    let mut best: Option<(Real, usize, Point)> = None;
    for (i, w) in path.windows(2).enumerate() {
        let ab = w[1] - w[0];
        let len2 = ab.norm_squared();
        let t = if len2 > 0.0 {
            ((q - w[0]).dot(&ab) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let p = w[0] + ab * t;
        let d = (q - p).norm();
        if best.is_none_or(|(bd, _, _)| d < bd) {
            best = Some((d, i, p));
        }
    }
    best.map(|(_, i, p)| (i, p))
}

/// The rest of `path` from the point closest to `q`: that point, then the vertices after it.
pub fn remainder_from(path: &[Point], q: Point) -> Vec<Point> {
    let Some((seg, p)) = project(path, q) else {
        return Vec::new();
    };
    let mut out = vec![p];
    let rest = path.get(seg + 1..).unwrap_or(&[]);
    for &v in rest {
        if out.last() != Some(&v) {
            out.push(v);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use tpp_geom::point;

    #[test]
    fn advances_across_vertices() {
        let mut f = Follower::new(vec![point(0.0, 0.0), point(1.0, 0.0), point(1.0, 2.0)]);
        let w = f.advance(0.5);
        assert_eq!(
            w,
            vec![Waypoint {
                at: point(0.5, 0.0),
                driven: 0.5,
                vertex: false
            }]
        );
        let w = f.advance(1.0);
        assert_eq!(w.len(), 2);
        assert_eq!(
            w[0],
            Waypoint {
                at: point(1.0, 0.0),
                driven: 0.5,
                vertex: true
            }
        );
        assert_eq!(w[1].at, point(1.0, 0.5));
        assert_eq!(f.remaining(), vec![point(1.0, 0.5), point(1.0, 2.0)]);
        assert_eq!(f.remaining_length(), 1.5);
        let w = f.advance(10.0);
        assert_eq!(
            w,
            vec![Waypoint {
                at: point(1.0, 2.0),
                driven: 1.5,
                vertex: true
            }]
        );
        assert!(f.is_done());
        assert!(f.advance(1.0).is_empty());
    }

    #[test]
    fn tracking_projects_forward_only() {
        let mut f = Follower::new(vec![point(0.0, 0.0), point(2.0, 0.0), point(2.0, 2.0), point(0.0, 2.0)]);
        f.track(point(1.0, 0.1));
        assert_eq!(f.remaining()[0], point(1.0, 0.0));
        f.track(point(2.1, 1.0));
        assert_eq!(f.remaining(), vec![point(2.0, 1.0), point(2.0, 2.0), point(0.0, 2.0)]);
        // Near the start again: the follower keeps its progress on the segments from its own on.
        f.track(point(0.2, 0.5));
        assert!(f.remaining()[0].x >= 2.0 - 1e-12 || f.remaining()[0].y >= 1.0);
        f.track(point(0.0, 2.0));
        assert!(f.is_done());
    }

    #[test]
    fn projection_and_remainder() {
        let path = [point(0.0, 0.0), point(10.0, 0.0), point(10.0, 10.0)];
        assert_eq!(project(&path, point(4.0, 3.0)), Some((0, point(4.0, 0.0))));
        assert_eq!(
            remainder_from(&path, point(4.0, 3.0)),
            vec![point(4.0, 0.0), point(10.0, 0.0), point(10.0, 10.0)]
        );
        assert_eq!(
            remainder_from(&path, point(12.0, 5.0)),
            vec![point(10.0, 5.0), point(10.0, 10.0)]
        );
        assert_eq!(
            remainder_from(&path, point(10.0, 0.0)),
            vec![point(10.0, 0.0), point(10.0, 10.0)]
        );
        assert_eq!(project(&[], point(0.0, 0.0)), None);
    }
}
