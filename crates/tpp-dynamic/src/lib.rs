//! # tpp-dynamic
//!
//! What lets the robot of DA-TPP (Wong, Yang, Yan and Gu, "Dynamic, Anytime Task and Path Planning for
//! Mobile Robots", section IV) keep its plan good when its map was wrong, without planning from scratch:
//! RRT^X-style repair (Otte and Frazzoli, "RRT^X: Asymptotically optimal single-query sampling-based motion
//! planning with quick replanning", IJRR 2016) of the trees `tpp-trrt` grows.
//!
//! - [`Rrtx`]: the repair state of one tree, in side tables indexed by [`tpp_trrt::VertexId`] (growth in
//!   `tpp-trrt` pays nothing for it). [`Rrtx::apply`] takes obstacle additions and removals
//!   ([`ObstacleChange`]): finds the vertices and edges they touch (a region query of the tree's R-tree, then
//!   exact segment tests), invalidates, orphans descendants (`propagate_descendants`), and runs the queue of
//!   inconsistent vertices (`reduce_inconsistency`, `update_lmc`, `rewire_neighbors`) until it is empty;
//!   [`Rrtx::apply_toward`] stops once a robot's connection cost is final (RRT^X's early stop, what
//!   [`LocalCorrector`] uses), leaving the rest queued for later.
//!   Because `c = 1/delta^2`, an obstacle also raises the cost of edges it does not block: those are
//!   re-costed from the space's influence region and repaired too.
//! - [`LocalCorrector`]: the paper's local path correction (IV-A): `T_new` rooted at the goal of a move,
//!   assembled from the start and goal trees, repaired only when the robot's remaining path is blocked.
//! - [`GlobalReplanner`]: the paper's global re-planning (IV-B): every tree repaired for good, pairs
//!   re-linked, and a temporary landmark at the robot with a path from every landmark.
//! - [`connect_point`], [`remaining_cost`]: robot reconnection (R-doubling) and `c_p'` of eq. (3).
//!
//! Use it when obstacles appear or vanish under trees that took seconds to grow: a repair touches only
//! what the change reaches.
//!
//! # Correctness
//! The neighbour graph of a tree is every pair of vertices within the repair radius plus the edges the
//! state started from (tree edges, links). After every repair with `epsilon = 0`, each vertex's cost equals
//! its Dijkstra distance from the root over the valid edges of that graph, costed by the search space's
//! `motion_cost`. The argument: the tree's costs are exact path costs (so never below the distance), and
//! when the queue empties no edge `u -> v` offers `cost(u) + d(u, v) < cost(v)`, since an edge can start to
//! offer one only when `cost(u)` falls (then `u` is queued and rewires its neighbours), `cost(v)` rises (then
//! `v` is queued and looks for a better parent), or `d` falls (a removal: both ends look again). Costs
//! that satisfy that Bellman inequality on every edge are at most the distances. The property tests check
//! it against a Dijkstra oracle after random sequences of additions, removals and robot moves.
//!
//! With `epsilon > 0` (RRT^X's change threshold) changes up to `epsilon` are not propagated: faster, and the
//! costs stay exact path costs (never optimistic), but they may exceed the distances.
//!
//! # Example
//! ```
//! use rand::SeedableRng;
//! use tpp_dynamic::{add_obstacle, Rrtx, RrtxConfig};
//! use tpp_geom::{point, Bounds, CostParams, Shape, Space};
//! use tpp_trrt::{ChaCha8Rng, Config, TrrtStar};
//!
//! let mut space = Space::new(Bounds::new(point(0.0, 0.0), point(20.0, 10.0)), 0.3, CostParams::default());
//! let config = Config::for_space(&space);
//! let (start, goal) = (point(2.0, 5.0), point(18.0, 5.0));
//! let mut planner = TrrtStar::new(config, start, goal, &space).unwrap();
//! planner.run_iterations(1500, &space, &mut ChaCha8Rng::seed_from_u64(7));
//!
//! // The repair state makes the tree consistent over its neighbour graph.
//! let mut tree = planner.tree().clone();
//! let n = tree.valid_count();
//! let mut rrtx = Rrtx::new(&mut tree, RrtxConfig::for_tree(&config, n), &space).unwrap();
//! let goal_vertex = tree.nearest(goal).unwrap().id;
//! let before = tree.cost(goal_vertex);
//!
//! // A wall appears across the straight line; the tree is repaired around it.
//! let (_, change) = add_obstacle(&mut space, &Shape::Rect { min: point(9.0, 2.0), max: point(11.0, 8.0) });
//! let stats = rrtx.apply(&mut tree, &space, &[change]).unwrap();
//! assert!(stats.orphans > 0);
//! rrtx.validate(&tree, &space).unwrap();
//! let after = tree.cost(goal_vertex);
//! assert!(after.is_finite() && after > before);
//! // The repaired path is valid and costs what the tree says.
//! let mut path = Vec::new();
//! tree.extend_with_path_points(goal_vertex, &mut path);
//! let score = space.score_path(&path);
//! assert!(score.valid && (score.cost - after).abs() <= 1e-9 * after);
//! ```
//!
//! References: Otte and Frazzoli, IJRR 2016 (RRT^X); Wong et al., DA-TPP, section IV; Koenig, Likhachev and
//! Furcy, "Lifelong Planning A*", AIJ 2004 (the treatment of cost increases).
//!
//! Runnable example: `examples/repair_after_obstacle.rs`, repairing a tree when a wall appears, and again when it goes
//! (`cargo run -p tpp-dynamic --example repair_after_obstacle`).

mod boxes;
mod cells;
pub mod config;
pub mod defaults;
pub mod detour;
pub mod error;
pub mod global;
mod graph;
pub mod local;
mod queue;
pub mod reconnect;
pub mod rrtx;

pub use config::RrtxConfig;
pub use error::DynamicError;
pub use global::{GlobalReplan, GlobalReplanner, RobotPath, TemporaryLandmark};
pub use local::{Correction, CorrectionOutcome, LocalCorrector};
pub use reconnect::{
    connect_point, connection_path, polyline_cost, project_onto, remaining_cost, remaining_path, Connection,
};
pub use rrtx::{
    add_obstacle, add_obstacles, remove_obstacle, ChangeKind, ObstacleChange, RepairProgress, RepairStats, RobotTarget,
    Rrtx, RrtxDefect,
};
