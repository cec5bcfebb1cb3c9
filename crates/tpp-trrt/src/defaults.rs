//! Every default of the path layer in one place, with its unit and where it comes from.
//!
//! The values that depend on the map (the step size, the free area behind the RRT* radius) are computed by
//! [`crate::Config::for_space`] from these constants.

use tpp_geom::Real;

/// Steering step `eta` as a fraction of the larger side of the bounds (so 3 m on a 100 m map).
pub const STEP_FRACTION: Real = 0.03;

/// RRT* rewire factor `rf` (OMPL's default): the ball constant is `rf` times the theoretical minimum.
pub const REWIRE_FACTOR: Real = 1.1;

/// Probability that a tree of the multi-tree samples another tree's root (a landmark) instead of a uniform
/// point; for two trees it is the usual goal bias.
pub const LANDMARK_BIAS: Real = 0.05;

/// Probability that a tree draws its sample by the bridge test (`crate::extend::sample_bridge`) instead of
/// uniformly: doorways and narrow aisles, where uniform samples starve, get samples of their own. Uniform
/// sampling keeps the rest (and every bridge test that fails falls back to it), so the T-RRT* guarantees
/// stay. Measured on structured worlds in `docs/PERFORMANCE.md`.
pub const BRIDGE_BIAS: Real = 0.1;

/// Spread `sigma` of the bridge test's second point, in robot radii (1.5 m for the default 0.5 m robot,
/// about the width of a doorway), capped by the step size.
pub const BRIDGE_SIGMA_RADII: Real = 3.0;

/// Pairs one bridge-test sample tries before it falls back to a uniform sample.
pub const BRIDGE_TRIES: usize = 8;

/// Extensions toward bridge-test samples skip the transition test: a doorway is uphill in state cost
/// (1/delta^2 with delta half its free width), and the test would turn most steps into it back while the
/// tree's temperature is low. Measured in `docs/PERFORMANCE.md`.
pub const BRIDGE_SKIPS_TRANSITION: bool = true;

/// Extra turns per round-robin cycle of a multi-tree's tree that is not in the largest component of the
/// landmark graph (when that component holds at least half the trees): a landmark behind a narrow door
/// gets more growth while the trees already joined wait a little.
pub const ISOLATED_TURNS: usize = 3;

/// Share of the samples of a tree with a guide (outside the largest component) drawn along it
/// (`Config::guide_bias`).
pub const GUIDE_BIAS: Real = 0.5;

/// Share of the uniform samples of a multi-tree's tree drawn near its own root (`Config::local_bias`). On a 300 m
/// cluttered world with 100 landmarks it lowers the cost of the task plan after 55,000 iterations from 3367
/// to 3195 (0.3) and 3128 (0.6), below that of 243,000 iterations without it (3207); on 100 m worlds with 8
/// landmarks the iterations to a connected graph do not change beyond the spread of the seeds.
pub const LOCAL_BIAS: Real = 0.5;

/// The nearest other roots whose distance sets the reach of local samples (`Config::local_neighbours`).
pub const LOCAL_NEIGHBOURS: usize = 4;

/// Reach of local samples around a root, in distances to its `LOCAL_NEIGHBOURS`-th nearest other root.
pub const LOCAL_REACH_FACTOR: Real = 1.5;

/// Local bridge tests (first points near the tree's root, a share `Config::local_bias` of the bridge
/// samples) only where a root's local reach is at most this fraction of the map's larger side: with 100
/// landmarks on a 300 m structured world they leave 1 landmark unconnected at `plan --time 2` instead of 5,
/// but with 8 landmarks on 100 m (reach 0.7 to 1.1 times the side) they slowed the connection 1.4 to 2.5
/// times (the isolated landmarks that need them most have a reach of 0.3 of the 300 m side).
pub const LOCAL_BRIDGE_REACH: Real = 0.5;

/// Links between two trees are kept while their cost is below this factor times the pair's best cost (RRT*
/// rewiring lowers link costs later, so a link slightly worse than the best may become the best).
pub const LINK_KEEP_FACTOR: Real = 1.25;

/// Links kept per landmark pair (the cheapest): the best connection changes among a few candidates as the
/// trees rewire, and 16 bytes per link add up over 45 pairs.
pub const LINKS_PER_PAIR: usize = 64;

/// Initial (and lowest) temperature of the transition test, in state-cost units (1/m^2): at first an uphill
/// step passes when it raises `c = 1/delta^2` by less than `ln 2 = 0.69` (from open space down to about
/// 1.2 m of clearance). Measured on the 100 m cluttered map (`docs/PERFORMANCE.md`): 1e-3 to 10 connect the
/// landmarks equally fast there; lower values delay narrow passages by thousands of iterations.
pub const INIT_TEMPERATURE: Real = 1.0;

/// Highest temperature of the transition test (1/m^2); log T is clamped to [log T_init, log T_max].
pub const MAX_TEMPERATURE: Real = 1e12;

/// A rejected uphill extension multiplies the temperature by `2^TEMPERATURE_RATE` (M3D's `temperatureRate`).
pub const TEMPERATURE_RATE: Real = 0.5;

/// An accepted uphill extension divides the temperature by `2^(dc / (COST_RANGE_FACTOR * range))`.
pub const COST_RANGE_FACTOR: Real = 0.1;

/// Samples closer than this to an existing vertex (metres) are rejected (pitfall 6: no zero-length edges).
pub const MIN_SEPARATION: Real = 1e-9;

/// Points of the lattice used to estimate the free area of a map (per side).
pub const FREE_AREA_LATTICE: usize = 64;

/// Cost-based shortcutting tries segments spanning at most this many vertices of a path.
pub const SHORTCUT_WINDOW: usize = 24;

/// Rounds of splitting and relaxation over a path after shortcutting.
pub const RELAX_ROUNDS: usize = 3;

/// Roots each search of the forest as one roadmap settles before it stops
/// (`MultiTree::refresh_roadmap`): a tour uses near pairs. On a 300 m structured world with 100 landmarks
/// at `plan --time 2`, 16 took 52 ms and all 232 ms, for the same plan cost.
pub const ROADMAP_NEAREST: usize = 16;

/// A pair's path is post-processed again once its search cost dropped by this fraction.
pub const REOPTIMIZE_GAIN: Real = 1e-3;

/// First trial displacement of a path vertex during relaxation, as a fraction of the step size.
pub const RELAX_INITIAL_STEP_FRACTION: Real = 0.25;

/// Smallest trial displacement of a path vertex during relaxation, metres.
pub const RELAX_MIN_STEP: Real = 0.01;

/// The clearance field is sampled with spacing `max_extent / FIELD_CELLS_PER_SIDE`, at least
/// [`FIELD_MIN_SPACING`] metres: 0.25 m on a 100 m map. Measured there (`docs/PERFORMANCE.md`): 0.125 m
/// builds in about 100 ms against 27 ms and gives the same reported costs within 0.3%.
pub const FIELD_CELLS_PER_SIDE: Real = 400.0;

/// Smallest recommended clearance-field spacing, metres.
pub const FIELD_MIN_SPACING: Real = 0.05;
