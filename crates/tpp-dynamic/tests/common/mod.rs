//! Helpers shared by the integration tests: small random worlds, grown trees, random obstacles, and the
//! Dijkstra oracle over the neighbour graph (independent of the crate's own graph).

#![allow(dead_code)]

use std::cmp::Reverse;
use std::collections::{BTreeMap, BTreeSet, BinaryHeap};

use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use tpp_geom::math::Ordered;
use tpp_geom::{point, Bounds, CostParams, CostSpace, Point, Real, Shape, Space};
use tpp_trrt::Planner;
use tpp_trrt::{ChaCha8Rng, Config, Tree, VertexId};

/// Side of the square test worlds, metres.
pub const SIZE: Real = 20.0;
/// Robot radius of the test worlds.
pub const ROBOT: Real = 0.3;

/// A `SIZE` x `SIZE` world with `count` random boxes that keep every point of `keep_free` clear.
pub fn world(seed: u64, count: usize, keep_free: &[Point]) -> Space {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut space = Space::new(
        Bounds::new(point(0.0, 0.0), point(SIZE, SIZE)),
        ROBOT,
        CostParams::default(),
    );
    let mut placed = 0;
    while placed < count {
        let (x, y) = (rng.random_range(2.0..SIZE - 4.0), rng.random_range(2.0..SIZE - 4.0));
        let (w, h) = (rng.random_range(0.5..3.0), rng.random_range(0.5..3.0));
        let shape = Shape::Rect {
            min: point(x, y),
            max: point(x + w, y + h),
        };
        let mut trial = space.clone();
        trial.add_obstacle(&shape);
        if keep_free.iter().all(|&p| trial.clearance(p) > 0.5) {
            space = trial;
            placed += 1;
        }
    }
    space
}

/// A T-RRT* tree from `start` grown for `iterations` iterations (seeded), with the transition test off so
/// the tree covers the map.
pub fn grown_tree(space: &impl CostSpace, start: Point, goal: Point, iterations: u64, seed: u64) -> Tree {
    let mut config = Config::for_space(space);
    config.step_size = 1.0;
    config.transition.init_temperature = Real::INFINITY;
    config.transition.max_temperature = Real::INFINITY;
    let mut planner = tpp_trrt::TrrtStar::new(config, start, goal, space).expect("free start and goal");
    planner.run_iterations(iterations, space, &mut ChaCha8Rng::seed_from_u64(seed));
    planner.tree().clone()
}

/// Every parent edge of `tree`, as `(min id, max id)`.
pub fn parent_edges(tree: &Tree) -> BTreeSet<(u32, u32)> {
    tree.ids()
        .filter_map(|v| tree.parent(v).map(|p| (v.0.min(p.0), v.0.max(p.0))))
        .collect()
}

/// The neighbour graph the repair must use: every pair of vertices within `radius` (valid or not) plus the
/// `n0` edges, found by brute force.
pub fn expected_edges(tree: &Tree, radius: Real, n0: &BTreeSet<(u32, u32)>) -> BTreeSet<(u32, u32)> {
    let n = tree.len() as u32;
    let mut out = n0.clone();
    for a in 0..n {
        for b in a + 1..n {
            if (tree.point(VertexId(a)) - tree.point(VertexId(b))).norm() <= radius {
                out.insert((a, b));
            }
        }
    }
    out
}

/// Dijkstra from the root over the valid vertices and the valid `edges`, costed by `space.motion_cost`.
pub fn dijkstra(tree: &Tree, edges: &BTreeSet<(u32, u32)>, space: &impl CostSpace) -> Vec<Real> {
    let n = tree.len();
    let mut adjacency: BTreeMap<u32, Vec<(u32, Real)>> = BTreeMap::new();
    for &(a, b) in edges {
        let (va, vb) = (VertexId(a), VertexId(b));
        if !tree.is_valid(va) || !tree.is_valid(vb) {
            continue;
        }
        let c = space.motion_cost(tree.point(va), tree.point(vb));
        if c.is_finite() {
            adjacency.entry(a).or_default().push((b, c));
            adjacency.entry(b).or_default().push((a, c));
        }
    }
    let mut dist = vec![Real::INFINITY; n];
    dist[0] = 0.0;
    let mut heap = BinaryHeap::new();
    heap.push(Reverse((Ordered(0.0), 0u32)));
    while let Some(Reverse((Ordered(d), v))) = heap.pop() {
        if d > dist[v as usize] {
            continue;
        }
        for &(u, c) in adjacency.get(&v).map_or(&[][..], |l| &l[..]) {
            let nd = d + c;
            if nd < dist[u as usize] {
                dist[u as usize] = nd;
                heap.push(Reverse((Ordered(nd), u)));
            }
        }
    }
    dist
}

/// True when `a` and `b` agree within `1e-9 * max(1, |a|)` (both infinite counts as equal).
pub fn close(a: Real, b: Real) -> bool {
    if a.is_infinite() || b.is_infinite() {
        return a == b;
    }
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
}

/// Checks every valid vertex's cost against the oracle; the first mismatch as text.
pub fn check_oracle(tree: &Tree, edges: &BTreeSet<(u32, u32)>, space: &impl CostSpace) -> Result<(), String> {
    let dist = dijkstra(tree, edges, space);
    for v in tree.ids().filter(|&v| tree.is_valid(v)) {
        if !close(tree.cost(v), dist[v.index()]) {
            return Err(format!(
                "vertex {v}: tree cost {} but Dijkstra gives {}",
                tree.cost(v),
                dist[v.index()]
            ));
        }
    }
    Ok(())
}

/// The points of the tree path from `v` to the root.
pub fn path_points(tree: &Tree, v: VertexId) -> Vec<Point> {
    let mut out = Vec::new();
    tree.extend_with_path_points(v, &mut out);
    out
}

/// A random obstacle in the test worlds: a box or a disc, of random size, centred at `centre` or, when
/// `across` is set, at a point of `path` (at fraction `t` of its vertices).
#[derive(Clone, Debug)]
pub struct ObstacleSpec {
    /// Disc when true, box otherwise.
    pub circle: bool,
    /// Centre when not placed on a path.
    pub centre: (Real, Real),
    /// Half-extent, metres.
    pub size: Real,
    /// Place it across the path.
    pub across: bool,
    /// Where along the path.
    pub t: Real,
}

impl ObstacleSpec {
    /// The shape, placed on `path` when `across` and the path has points.
    pub fn shape(&self, path: &[Point]) -> Shape {
        let c = if self.across && path.len() >= 2 {
            let k = ((path.len() - 1) as Real * self.t).floor() as usize;
            path[k.min(path.len() - 1)]
        } else {
            point(self.centre.0, self.centre.1)
        };
        if self.circle {
            Shape::Circle {
                center: c,
                radius: self.size,
            }
        } else {
            Shape::Rect {
                min: point(c.x - self.size, c.y - self.size),
                max: point(c.x + self.size, c.y + self.size),
            }
        }
    }
}

/// Random obstacles, half of them across the path.
pub fn obstacle_spec() -> impl Strategy<Value = ObstacleSpec> {
    (
        any::<bool>(),
        (1.0..SIZE - 1.0, 1.0..SIZE - 1.0),
        0.2..1.6f64,
        any::<bool>(),
        0.05..0.95f64,
    )
        .prop_map(|(circle, centre, size, across, t)| ObstacleSpec {
            circle,
            centre,
            size,
            across,
            t,
        })
}

/// True when the shape leaves every point of `keep` free in `space` once added.
pub fn keeps_free(space: &Space, shape: &Shape, keep: &[Point]) -> bool {
    let mut trial = space.clone();
    trial.add_obstacle(shape);
    keep.iter().all(|&p| trial.is_free(p))
}

/// A multi-tree planner over `landmarks` grown for `iterations` iterations (seeded), transition test off.
pub fn grown_forest(space: &impl CostSpace, landmarks: &[Point], iterations: u64, seed: u64) -> tpp_trrt::MultiTree {
    let mut config = Config::for_space(space);
    config.step_size = 1.0;
    config.transition.init_temperature = Real::INFINITY;
    config.transition.max_temperature = Real::INFINITY;
    let mut multi = tpp_trrt::MultiTree::new(config, landmarks, space).expect("free landmarks");
    multi.run_iterations(iterations, space, &mut ChaCha8Rng::seed_from_u64(seed));
    multi
}

/// The point at arc length `s` along `path` (its end when `s` exceeds the length).
pub fn along(path: &[Point], mut s: Real) -> Point {
    for w in path.windows(2) {
        let l = (w[1] - w[0]).norm();
        if s <= l && l > 0.0 {
            return w[0] + (w[1] - w[0]) * (s / l);
        }
        s -= l;
    }
    *path.last().expect("a non-empty path")
}
