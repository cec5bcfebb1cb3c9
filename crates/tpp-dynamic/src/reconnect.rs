//! Connecting a free point (the robot) to a tree: RRT^X's robot reconnection (Otte's `findNewTarget`,
//! `ALGORITHMS.md` section 4c), and the path-polyline helpers the supervisor's eq. (3) test needs.
//!
//! [`connect_point`] searches the vertices within `R` of the point for the one minimising
//! `cost(u) + c(q, u)` over a free segment, candidates taken in order of the lower bound
//! `cost(u) + w_b |q - u|` so most are never costed; when none connects, `R` doubles, up to the map's
//! diagonal (each ring is searched once).

use tpp_geom::{math::point_segment_distance, CostSpace, Point, Real};
use tpp_trrt::{Neighbour, Tree, VertexId};

/// How a point joins a tree.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Connection {
    /// The tree vertex the point connects to.
    pub vertex: VertexId,
    /// Search cost of the segment from the point to the vertex.
    pub edge_cost: Real,
    /// `edge_cost + cost(vertex)`: the point's cost-to-root through the tree.
    pub cost: Real,
}

/// The cheapest connection of `q` to `tree` within `start_radius` (doubled until one is found or the radius
/// covers the map's diagonal); `None` when no vertex with a finite cost has a free segment to `q`.
///
/// Complexity: one radius query per doubling and one `motion_cost` per candidate whose lower bound beats
/// the best found.
pub fn connect_point(tree: &Tree, q: Point, start_radius: Real, space: &impl CostSpace) -> Option<Connection> {
    let diagonal = space.bounds().diagonal();
    let w_b = space.cost_params().w_b;
    let mut radius = if start_radius > 0.0 {
        start_radius.min(diagonal)
    } else {
        diagonal
    };
    let mut inner = Real::NEG_INFINITY;
    let mut near: Vec<Neighbour> = Vec::new();
    let mut candidates: Vec<(Real, VertexId, Real)> = Vec::new();
    loop {
        tree.within(q, radius, &mut near);
        candidates.clear();
        for n in &near {
            let g = tree.cost(n.id);
            if n.distance > inner && g.is_finite() {
                candidates.push((g + w_b * n.distance, n.id, g));
            }
        }
        candidates.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let mut best: Option<Connection> = None;
        for &(lower_bound, u, g) in &candidates {
            if best.is_some_and(|b| lower_bound >= b.cost) {
                break;
            }
            let c = space.motion_cost(q, tree.point(u));
            if c.is_finite() && best.is_none_or(|b| g + c < b.cost) {
                best = Some(Connection {
                    vertex: u,
                    edge_cost: c,
                    cost: g + c,
                });
            }
        }
        if best.is_some() || radius >= diagonal {
            return best;
        }
        inner = radius;
        radius = (2.0 * radius).min(diagonal);
    }
}

/// The polyline from `q` through `connection.vertex` up to the tree's root (`q` first; the vertex is left
/// out when it coincides with `q`).
pub fn connection_path(tree: &Tree, q: Point, connection: &Connection) -> Vec<Point> {
    let mut points = vec![q];
    let mut rest = Vec::new();
    tree.extend_with_path_points(connection.vertex, &mut rest);
    for p in rest {
        if points.last() != Some(&p) {
            points.push(p);
        }
    }
    points
}

/// The segment of `path` nearest to `q` (the first of equals) and `q`'s projection onto it; `None` for a
/// path of fewer than two points.
pub fn project_onto(path: &[Point], q: Point) -> Option<(usize, Point)> {
    let mut best: Option<(usize, Real)> = None;
    for (k, w) in path.windows(2).enumerate() {
        let d = point_segment_distance(q, w[0], w[1]);
        if best.is_none_or(|(_, bd)| d < bd) {
            best = Some((k, d));
        }
    }
    let (k, _) = best?;
    let (a, b) = (path[k], path[k + 1]);
    let ab = b - a;
    let len2 = ab.norm_squared();
    let t = if len2 > 0.0 {
        ((q - a).dot(&ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    Some((k, a + ab * t))
}

/// What remains of `path` for a robot at `q`: `q`, then the points of `path` after the segment nearest to
/// `q` (consecutive duplicates dropped). A path of one point gives `[q, that point]`; an empty one, nothing.
pub fn remaining_path(path: &[Point], q: Point) -> Vec<Point> {
    let start = match path.len() {
        0 => return Vec::new(),
        1 => 0,
        _ => project_onto(path, q).map_or(0, |(k, _)| k + 1),
    };
    let mut out = vec![q];
    for &p in &path[start..] {
        if out.last() != Some(&p) {
            out.push(p);
        }
    }
    out
}

/// The search cost of a polyline in `space`: the sum of its segments' `motion_cost` (`+inf` when a segment
/// is blocked; 0 for fewer than two points).
pub fn polyline_cost(path: &[Point], space: &impl CostSpace) -> Real {
    path.windows(2).map(|w| space.motion_cost(w[0], w[1])).sum()
}

/// `c_p'` of eq. (3): the cost in `space` of the rest of `path` from the projection of `q_rob` onto it (pass
/// the space *before* the obstruction, as `ALGORITHMS.md` section 7 proposes). 0 for fewer than two points.
pub fn remaining_cost(path: &[Point], q_rob: Point, space: &impl CostSpace) -> Real {
    match project_onto(path, q_rob) {
        Some((_, at)) => polyline_cost(&remaining_path(path, at), space),
        None => 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tpp_geom::{point, Bounds, CostParams, Shape, Space};

    #[test]
    fn remaining_path_starts_at_the_robot() {
        let path = [point(0.0, 0.0), point(4.0, 0.0), point(4.0, 4.0)];
        assert_eq!(
            remaining_path(&path, point(1.0, 0.2)),
            vec![point(1.0, 0.2), point(4.0, 0.0), point(4.0, 4.0)]
        );
        assert_eq!(
            remaining_path(&path, point(4.1, 2.0)),
            vec![point(4.1, 2.0), point(4.0, 4.0)]
        );
        assert_eq!(
            remaining_path(&path[..1], point(1.0, 0.0)),
            vec![point(1.0, 0.0), point(0.0, 0.0)]
        );
        assert!(remaining_path(&[], point(1.0, 0.0)).is_empty());
        assert_eq!(project_onto(&path, point(2.0, -1.0)), Some((0, point(2.0, 0.0))));
    }

    #[test]
    fn remaining_cost_is_the_cost_of_the_rest() {
        let space = Space::new(
            Bounds::new(point(-5.0, -5.0), point(10.0, 10.0)),
            0.2,
            CostParams::default(),
        );
        let path = [point(0.0, 0.0), point(4.0, 0.0), point(4.0, 4.0)];
        let c = remaining_cost(&path, point(2.0, 0.3), &space);
        let expected = space.segment_cost(point(2.0, 0.0), point(4.0, 0.0)) + space.segment_cost(path[1], path[2]);
        assert!((c - expected).abs() < 1e-12, "{c} vs {expected}");
        assert_eq!(polyline_cost(&path, &space), space.score_path(&path).cost);
    }

    #[test]
    fn connection_doubles_the_radius_around_a_wall() {
        let mut space = Space::new(
            Bounds::new(point(0.0, 0.0), point(20.0, 20.0)),
            0.2,
            CostParams::default(),
        );
        let mut tree = Tree::new(point(2.0, 10.0));
        let c = space.segment_cost(point(2.0, 10.0), point(5.0, 10.0));
        let a = tree.insert(point(5.0, 10.0), VertexId::ROOT, c).unwrap();
        space.add_obstacle(&Shape::Rect {
            min: point(5.5, 9.0),
            max: point(6.0, 11.0),
        });
        // From (7, 12) the wall hides a (2.8 m away); the root, 5.4 m away, is found after doubling 1, 2, 4, 8.
        let q = point(7.0, 12.0);
        let conn = connect_point(&tree, q, 1.0, &space).unwrap();
        assert_eq!(conn.vertex, VertexId::ROOT);
        assert_eq!(conn.cost, space.segment_cost(q, point(2.0, 10.0)));
        assert_eq!(connection_path(&tree, q, &conn), vec![q, point(2.0, 10.0)]);
        // Right next to a, a is the cheapest.
        let conn = connect_point(&tree, point(5.0, 11.5), 1.0, &space).unwrap();
        assert_eq!(conn.vertex, a);
        // Inside the wall nothing connects.
        assert_eq!(connect_point(&tree, point(5.7, 10.0), 1.0, &space), None);
    }
}
