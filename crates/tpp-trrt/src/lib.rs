//! # tpp-trrt
//!
//! The path layer of DA-TPP (Wong, Yang, Yan and Gu, "Dynamic, Anytime Task and Path Planning for Mobile
//! Robots"): T-RRT* in the eq. (1) cost space of `tpp-geom`, a bidirectional T-RRT* between two points, and
//! the multi-tree T-RRT* of the paper's reference \[7\] that finds good paths between every pair of landmarks
//! at once and keeps improving them (anytime).
//!
//! Use it when you need paths that trade length against clearance (`c(q) = 1/delta^2`) for a 2-D disc
//! robot: [`MultiTree`] for many landmarks, [`BiTrrtStar`] or [`TrrtStar`] for one start and goal. The
//! [`Tree`] underneath is an arena with an R-tree index; `tpp-dynamic` repairs these same trees with RRT^X
//! when obstacles appear.
//!
//! - [`tree`]: the arena, its queries, mutators for repair and the `validate` invariant checker;
//! - [`transition`]: the transition test and temperature of T-RRT (Devaurs' form);
//! - [`extend`]: one T-RRT* extension (steer, transition test, choose-parent, rewire);
//! - [`trrt_star`], [`bidirectional`], [`multi`]: the planners, all grown through one face, [`Planner`]
//!   (iterate until a [`tpp_geom::Termination`] is met);
//! - eq. (1) segment costs with early exit above a bound come from [`tpp_geom::cost::segment_cost_below`];
//! - [`path`]: path extraction and cost-based post-processing in exact costs;
//! - [`config`] and [`defaults`]: every tunable, with units and defaults.
//!
//! Planners hold no reference to the space: every call takes the [`tpp_geom::CostSpace`] to search in
//! (usually [`tpp_geom::Space::fast`], the interpolated clearance field), and everything that leaves the
//! planner as a path is re-scored with the exact [`tpp_geom::Space`]. Every random choice comes from the
//! [`ChaCha8Rng`] the caller passes in: same seed, same trees.
//!
//! ```
//! use rand::SeedableRng;
//! use tpp_geom::{point, Bounds, CostParams, Shape, Space};
//! use tpp_trrt::{ChaCha8Rng, Config, LandmarkId, MultiTree, Planner};
//!
//! let mut space = Space::new(Bounds::new(point(0.0, 0.0), point(30.0, 20.0)), 0.4, CostParams::default());
//! space.add_obstacle(&Shape::Rect { min: point(14.0, 4.0), max: point(16.0, 20.0) });
//! space.build_field(0.1);
//! let landmarks = [point(3.0, 15.0), point(27.0, 15.0), point(15.0, 1.5)];
//! let mut planner = MultiTree::new(Config::for_space(&space), &landmarks, &space.fast()).unwrap();
//! let mut rng = ChaCha8Rng::seed_from_u64(1);
//! planner.run_iterations(6000, &space.fast(), &mut rng);
//! assert!(planner.is_connected());
//! for pair in planner.best_paths(&space) {
//!     let path = pair.path.expect("every pair is reachable here");
//!     // Paths leave with their exact eq. (1) cost, and are valid.
//!     let score = space.score_path(&path.points);
//!     assert!(score.valid && (score.cost - path.cost).abs() <= 1e-9 * path.cost);
//! }
//! // The wall forces the pair (0, 1) below it.
//! assert!(planner.best_path(LandmarkId(0), LandmarkId(1), &space).unwrap().length > 24.0);
//! ```
//!
//! References: Jaillet, Cortés and Siméon, "Sampling-based path planning on configuration-space costmaps",
//! IEEE T-RO 2010 (T-RRT); Devaurs, Siméon and Cortés, "Enhancing the transition-based RRT to deal with
//! complex cost spaces", ICRA 2013, and "Optimal path planning in complex cost spaces with sampling-based
//! algorithms", IEEE T-ASE 2016 (T-RRT*, BiTRRT); Karaman and Frazzoli, "Sampling-based algorithms for optimal
//! motion planning", IJRR 2011 (RRT*); Wong et al. 2018 (multi-tree T-RRT*, cost-based shortcutting).
//!
//! Runnable example: `examples/all_pairs.rs`, the multi-tree T-RRT*'s best path between every pair of landmarks
//! (`cargo run -p tpp-trrt --example all_pairs`).

pub mod bidirectional;
pub mod config;
pub mod defaults;
pub mod extend;
pub mod multi;
pub mod path;
pub mod planner;
pub mod transition;
pub mod tree;
pub mod trrt_star;
pub mod watch;

pub use bidirectional::BiTrrtStar;
pub use config::{field_spacing, Config, ConfigError, NeighbourRule, PathConfig, TransitionConfig};
pub use extend::{Extension, GrowingTree, Rejection};
pub use multi::{ForestDefect, Improvement, LandmarkId, Link, MultiTree, PairCost, PairPath, SearchPath, Step};
pub use path::PlannedPath;
pub use planner::{Planner, Progress};
pub use rand_chacha::ChaCha8Rng;
pub use transition::TransitionTest;
pub use tree::{Neighbour, Tree, TreeDefect, TreeError, VertexId};
pub use trrt_star::TrrtStar;
