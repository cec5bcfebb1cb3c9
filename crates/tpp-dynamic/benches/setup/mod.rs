//! Shared setup of the repair benchmarks: a cluttered 100 m world (the paper's kind, seeded), T-RRT* trees
//! of a given size grown in it once (tpp-trrt), their repair states, and obstacles of a given size placed
//! across the current root-to-goal path.

#![allow(dead_code)]

use std::time::{Duration, Instant};

use rand::SeedableRng;
use tpp_dynamic::{ObstacleChange, Rrtx, RrtxConfig};
use tpp_geom::generate::{generate, GeneratorConfig, WorldKind};
use tpp_geom::{point, ObstacleSet, Point, Real, Shape, Space};
use tpp_trrt::Planner;
use tpp_trrt::{field_spacing, ChaCha8Rng, Config, Tree, TrrtStar, VertexId};

/// Side of the benchmark world, metres.
pub const WORLD_SIZE: Real = 100.0;
/// Tree sizes benchmarked.
pub const SIZES: [usize; 3] = [5_000, 20_000, 100_000];
/// Obstacle sizes benchmarked (side of a square), metres.
pub const OBSTACLES: [Real; 3] = [1.0, 5.0, 20.0];

/// The world: known obstacles of a seeded cluttered world, the clearance field built, and the two landmarks
/// farthest apart as start and goal.
pub fn world() -> (Space, Point, Point) {
    let mut config = GeneratorConfig::for_size(WorldKind::Cluttered, WORLD_SIZE);
    config.landmarks = 8;
    config.seed = 1;
    let world = generate(&config).expect("the generator makes a 100 m cluttered world");
    let mut space = Space::from_world(&world, ObstacleSet::Known);
    space.build_field(field_spacing(&world.bounds));
    let mut best = (0.0, point(0.0, 0.0), point(0.0, 0.0));
    for a in &world.landmarks {
        for b in &world.landmarks {
            let d = (a.at - b.at).norm();
            if d > best.0 {
                best = (d, a.at, b.at);
            }
        }
    }
    (space, best.1, best.2)
}

/// The path layer's configuration for `space`.
pub fn trrt_config(space: &Space) -> Config {
    Config::for_space(&space.fast())
}

/// A grown tree with its repair state and the goal vertex.
pub struct Scenario {
    /// The space before any obstacle appears.
    pub space: Space,
    /// Start (root) and goal.
    pub start: Point,
    /// The goal landmark.
    pub goal: Point,
    /// The tree, consistent over its neighbour graph.
    pub tree: Tree,
    /// Its repair state.
    pub rrtx: Rrtx,
    /// The goal's vertex.
    pub goal_vertex: VertexId,
    /// T-RRT* iterations the growth took.
    pub iterations: u64,
    /// Time to grow the tree.
    pub grow_time: Duration,
    /// Time to build the repair state.
    pub build_time: Duration,
}

/// Grows a T-RRT* tree of at least `n` vertices that reaches the goal, numbers its vertices along a Hilbert
/// curve as the local corrector numbers the `T_new` it assembles (`Tree::spatially_ordered`), and builds its
/// repair state.
pub fn scenario(n: usize) -> Scenario {
    scenario_with(n, true)
}

/// [`scenario`] with the vertices left in growth order, as the landmark trees of a multi-tree planner are
/// (global re-planning repairs those).
pub fn scenario_in_growth_order(n: usize) -> Scenario {
    scenario_with(n, false)
}

fn scenario_with(n: usize, along_the_curve: bool) -> Scenario {
    let (space, start, goal) = world();
    let config = trrt_config(&space);
    let fast = space.fast();
    let t0 = Instant::now();
    let mut planner = TrrtStar::new(config, start, goal, &fast).expect("free landmarks");
    let mut rng = ChaCha8Rng::seed_from_u64(n as u64);
    while planner.tree().len() < n || planner.best_cost().is_none() {
        planner.run_iterations(500, &fast, &mut rng);
    }
    let grow_time = t0.elapsed();
    let iterations = planner.iterations();
    let mut tree = if along_the_curve {
        planner.tree().spatially_ordered().0
    } else {
        planner.tree().clone()
    };
    let t0 = Instant::now();
    let rrtx_config = RrtxConfig::for_tree(&config, tree.valid_count());
    let rrtx = Rrtx::new(&mut tree, rrtx_config, &fast).expect("valid config");
    let build_time = t0.elapsed();
    let goal_vertex = tree.nearest(goal).expect("the goal is a vertex").id;
    assert!(tree.cost(goal_vertex).is_finite());
    Scenario {
        space,
        start,
        goal,
        tree,
        rrtx,
        goal_vertex,
        iterations,
        grow_time,
        build_time,
    }
}

/// The root-to-goal path of the scenario's tree (goal first).
pub fn current_path(s: &Scenario) -> Vec<Point> {
    let mut points = Vec::new();
    s.tree.extend_with_path_points(s.goal_vertex, &mut points);
    points
}

/// The point at fraction `t` of the arc length of the current path, from the goal (the root-far end): with
/// `t < 0.5` upstream of [`obstacle_across`], so the robot's own path runs through the obstacle.
pub fn robot_on_path(s: &Scenario, t: Real) -> Point {
    let path = current_path(s);
    let total: Real = path.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
    let mut left = t * total;
    for w in path.windows(2) {
        let l = (w[1] - w[0]).norm();
        if left <= l {
            return w[0] + (w[1] - w[0]) * (left / l.max(1e-12));
        }
        left -= l;
    }
    path[path.len() - 1]
}

/// A square of side `size` centred at the arc-length midpoint of the current path.
pub fn obstacle_across(s: &Scenario, size: Real) -> Shape {
    let path = current_path(s);
    let total: Real = path.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
    let mut left = 0.5 * total;
    let mut centre = path[0];
    for w in path.windows(2) {
        let l = (w[1] - w[0]).norm();
        if left <= l {
            centre = w[0] + (w[1] - w[0]) * (left / l.max(1e-12));
            break;
        }
        left -= l;
    }
    let h = 0.5 * size;
    Shape::Rect {
        min: point(centre.x - h, centre.y - h),
        max: point(centre.x + h, centre.y + h),
    }
}

/// The scenario's space with `shape` added, and the change to hand to the repair.
pub fn with_obstacle(s: &Scenario, shape: &Shape) -> (Space, ObstacleChange) {
    let mut space = s.space.clone();
    let (_, change) = tpp_dynamic::add_obstacle(&mut space, shape);
    (space, change)
}

/// The comma-separated values of environment variable `var` (for example `TPP_BENCH_SIZES`), or `default`
/// when it is unset, empty or holds nothing that parses.
pub fn list<T: std::str::FromStr + Copy>(var: &str, default: &[T]) -> Vec<T> {
    std::env::var(var)
        .ok()
        .map(|v| v.split(',').filter_map(|x| x.trim().parse().ok()).collect())
        .filter(|v: &Vec<T>| !v.is_empty())
        .unwrap_or_else(|| default.to_vec())
}

/// The median of `xs` (sorted in place).
pub fn median(xs: &mut [Real]) -> Real {
    xs.sort_by(|a, b| a.total_cmp(b));
    let n = xs.len();
    if n == 0 {
        Real::NAN
    } else if n % 2 == 1 {
        xs[n / 2]
    } else {
        0.5 * (xs[n / 2 - 1] + xs[n / 2])
    }
}
