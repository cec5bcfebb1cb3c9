//! The first valid corrected path, before any repair ([`find_detour`]): a vertex near the robot whose tree
//! path to the root already avoids the new obstacles. [`crate::LocalCorrector::detour`] hands it to the
//! robot at once, and the repair of `T_new` runs afterwards (the issue's "hand the robot the first valid
//! corrected path at once, and improve it afterwards").
//!
//! Candidates are the vertices within `R` of the robot (doubled [`DETOUR_DOUBLINGS`] times when none fits),
//! taken in order of the lower bound `cost(u) + w_b |q - u|` of their tree costs *before* the changes; the
//! first whose segment from the robot and whose every tree edge are free wins. Only an edge whose bounding
//! box meets an added shape's reach (its box grown by the robot radius) is tested exactly: every other edge
//! was free before the changes and stays free (removals only free space). The path's cost is not the
//! repaired tree's optimum; the caller scores it exactly in the space of the moment.

use tpp_geom::{CostSpace, Point, Real};
use tpp_trrt::{Neighbour, Tree, VertexId};

use crate::reconnect::Connection;
use crate::rrtx::{ChangeKind, ObstacleChange};

/// Times the candidate radius doubles before the detour gives up (and the caller repairs first).
pub const DETOUR_DOUBLINGS: usize = 3;

/// Candidates whose tree path is checked, per radius, before the detour gives up (each vertex is walked
/// once at most over all of them).
pub const DETOUR_CANDIDATES: usize = 4096;

type Aabb = (Point, Point);

fn meets((lo, hi): Aabb, a: Point, b: Point) -> bool {
    a.x.min(b.x) <= hi.x && a.x.max(b.x) >= lo.x && a.y.min(b.y) <= hi.y && a.y.max(b.y) >= lo.y
}

/// What is known of a vertex's tree path.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Known {
    Unknown,
    Free,
    Blocked,
}

/// True when the tree path from `v` to the root is free in `space`, given that it was before `reach` (the
/// added shapes' boxes grown by the robot radius) appeared; `known` caches what the walks found (every
/// vertex walked shares the answer), so checking many candidates costs one walk per vertex at most. `work`
/// counts the edges walked.
fn tree_path_free(
    tree: &Tree,
    v: VertexId,
    space: &impl CostSpace,
    reach: &[Aabb],
    known: &mut [Known],
    work: &mut u64,
) -> bool {
    let mut walked = Vec::new();
    let mut x = v;
    let ok = loop {
        match known[x.index()] {
            Known::Free => break true,
            Known::Blocked => break false,
            Known::Unknown => {}
        }
        *work += 1;
        walked.push(x);
        let Some(p) = tree.parent(x) else {
            break x == VertexId::ROOT;
        };
        let (a, b) = (tree.point(x), tree.point(p));
        if !tree.edge_cost(x).is_finite() || (reach.iter().any(|&r| meets(r, a, b)) && !space.segment_valid(a, b)) {
            break false;
        }
        x = p;
    };
    let answer = if ok { Known::Free } else { Known::Blocked };
    for w in walked {
        known[w.index()] = answer;
    }
    ok
}

/// The cheapest (by tree cost before `changes`) connection of `q` within `radius` (doubled up to
/// [`DETOUR_DOUBLINGS`] times) whose segment and tree path are free in `space` (the space *with* the
/// changes); `None` when the first [`DETOUR_CANDIDATES`] candidates of every radius are blocked. Also returns
/// its work in units: one per candidate and per tree edge walked.
pub fn find_detour(
    tree: &Tree,
    q: Point,
    radius: Real,
    space: &impl CostSpace,
    changes: &[ObstacleChange],
) -> (Option<Connection>, u64) {
    let mut work = 0;
    let rr = space.robot_radius();
    let reach: Vec<Aabb> = changes
        .iter()
        .filter(|c| c.kind == ChangeKind::Added)
        .map(|c| {
            let (lo, hi) = c.shape.bounding_box();
            (
                tpp_geom::point(lo.x - rr, lo.y - rr),
                tpp_geom::point(hi.x + rr, hi.y + rr),
            )
        })
        .collect();
    let w_b = space.cost_params().w_b;
    let mut known = vec![Known::Unknown; tree.len()];
    let mut near: Vec<Neighbour> = Vec::new();
    let mut r = radius;
    for _ in 0..=DETOUR_DOUBLINGS {
        tree.within(q, r, &mut near);
        let mut candidates: Vec<(Real, VertexId)> = near
            .iter()
            .filter(|n| tree.cost(n.id).is_finite())
            .map(|n| (tree.cost(n.id) + w_b * n.distance, n.id))
            .collect();
        candidates.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        for &(_, u) in candidates.iter().take(DETOUR_CANDIDATES) {
            work += 1;
            // The cached walk first: most candidates near a blockage fail there, before any segment is costed.
            if !tree_path_free(tree, u, space, &reach, &mut known, &mut work) {
                continue;
            }
            let c = space.motion_cost(q, tree.point(u));
            if c.is_finite() {
                let connection = Connection {
                    vertex: u,
                    edge_cost: c,
                    cost: c + tree.cost(u),
                };
                return (Some(connection), work);
            }
        }
        r *= 2.0;
    }
    (None, work)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rrtx::add_obstacle;
    use tpp_geom::{point, Bounds, CostParams, Shape, Space};

    /// A root at (18, 2) reached from near the robot two ways: straight along y = 2 (cheaper) or over y = 6.
    fn two_ways(space: &Space) -> (Tree, VertexId, VertexId) {
        let mut tree = Tree::new(point(18.0, 2.0));
        let add = |tree: &mut Tree, p: Point, parent: VertexId| {
            let c = space.segment_cost(p, tree.point(parent));
            tree.insert(p, parent, c).unwrap()
        };
        let a = add(&mut tree, point(10.0, 2.0), VertexId::ROOT);
        let straight = add(&mut tree, point(2.0, 2.0), a);
        let c = add(&mut tree, point(10.0, 6.0), VertexId::ROOT);
        let over = add(&mut tree, point(2.0, 3.0), c);
        (tree, straight, over)
    }

    #[test]
    fn the_cheapest_tree_path_that_avoids_the_new_cell() {
        let mut space = Space::new(
            Bounds::new(point(0.0, 0.0), point(20.0, 10.0)),
            0.3,
            CostParams::default(),
        );
        let (tree, straight, over) = two_ways(&space);
        let q = point(1.5, 2.2);
        // Nothing new: the cheaper way (eq. 1 prefers the one farther from the wall at y = 0).
        let first = find_detour(&tree, q, 2.0, &space, &[])
            .0
            .expect("both ways are free")
            .vertex;
        let (other, min_y) = if first == straight {
            (over, 1.5)
        } else {
            (straight, 4.0)
        };
        // A cell across the first way's path (x = 6: y = 2 on the straight way, y = 4.5 over).
        let (_, change) = add_obstacle(
            &mut space,
            &Shape::Rect {
                min: point(6.0, min_y),
                max: point(6.2, min_y + 1.0),
            },
        );
        let (found, work) = find_detour(&tree, q, 2.0, &space, std::slice::from_ref(&change));
        let found = found.expect("the other way is free");
        assert_eq!(found.vertex, other);
        assert_eq!(found.cost, found.edge_cost + tree.cost(other));
        assert!(work > 0);
        // A wall across both ways: no detour.
        let (_, wall) = add_obstacle(
            &mut space,
            &Shape::Rect {
                min: point(14.0, 0.0),
                max: point(14.5, 9.0),
            },
        );
        assert_eq!(find_detour(&tree, q, 2.0, &space, &[change, wall]).0, None);
    }
}
