//! The supervisor's run-wide defaults, with their units and where they come from. Two groups live beside
//! the code they tune instead: the base planner's budget shares and reserves in `base/budget.rs`, and
//! the mover guard's speeds and times in the simulator's `sim/guard.rs`.
//!
//! # Work, not wall time, when a run must replay
//! `CONTRACTS.md` section 2 demands the same output, byte for byte, for the same world, flags and seed under
//! `--iterations N`: a planning budget in wall-clock seconds cannot give that (a busy machine runs fewer
//! iterations), so that mode counts multi-tree iterations. `--time SECS` is a wall-clock deadline and is not
//! reproducible. Where work must be turned into time (the simulator charging a planning step under an
//! iteration budget, the bench's iteration budgets), `NOMINAL_ITERATIONS_PER_SECOND` is the rate. The
//! simulator grants the planner a fixed number of iterations per simulated second for the same reason.

use tpp_geom::Real;

/// Multi-tree iterations per second of work: the throughput of the multi-tree T-RRT* measured on
/// `fixtures/cluttered-100.toml` (median over seeds 1 to 5, release build, with a `plan` flag since removed
/// that spent the whole second on growth; see `docs/PERFORMANCE.md`).
pub const NOMINAL_ITERATIONS_PER_SECOND: u64 = 110_000;

/// Default path-planning budget of `da-tpp plan` and `da-tpp simulate`, in seconds of `--time`.
pub const DEFAULT_TIME_S: Real = 1.0;

/// The planner keeps iterating past its budget until the landmark graph is connected, but stops at this
/// many times the budget; pairs still unconnected then stay infinite.
pub const CONNECT_CAP_FACTOR: u64 = 20;

/// The budget behind the cap is at least this many iterations, so `--time 0` ("stop as soon as connected")
/// still has a cap.
pub const MIN_CAP_BASE_ITERATIONS: u64 = 5_000;

/// Iterations run between two looks at connectivity while the base planner waits for it.
pub const CONNECT_CHUNK_ITERATIONS: u64 = 64;

/// Largest `--time` accepted, seconds (a day).
pub const MAX_TIME_S: Real = 86_400.0;

/// Multi-tree iterations the simulator grants the path layer per simulated second (the anytime loop's
/// work rate; fixed so that a run replays exactly).
pub const SIM_ITERATIONS_PER_SECOND: u64 = 400;
/// Multi-tree iterations per simulated second while the robot stands waiting for the trees to find it a way
/// (a tenth of the nominal rate).
pub const SIM_WAIT_ITERATIONS_PER_SECOND: u64 = 11_000;
/// The most iterations one wait grows on [`SIM_WAIT_ITERATIONS_PER_SECOND`] (about 5.5 s of it), so that a
/// long wait stays bounded in time and memory; the anytime budget goes on after it.
pub const SIM_WAIT_BURST_ITERATIONS: u64 = 60_000;

/// Length of one simulator tick, simulated seconds: the robot moves, the laser scans and the planner works
/// once per tick.
pub const SIM_TICK_S: Real = 0.2;

/// A tick never moves the robot farther than this, metres (fast robots get shorter ticks).
pub const SIM_MAX_TICK_DISTANCE: Real = 0.25;

/// The anytime loop looks at the improvements of the path layer once every this many simulated seconds.
pub const ANYTIME_PERIOD_S: Real = 2.0;

/// While the robot waits for a way forward, the mission is re-planned from its position once every this many
/// simulated seconds.
pub const SIM_RETRY_PERIOD_S: Real = 2.0;

/// When the robot has no valid way forward it waits, letting the trees grow, for at most this many
/// simulated seconds before it gives up (the trace then says `completed: false`).
pub const SIM_WAIT_LIMIT_S: Real = 30.0;

/// A simulation stops, incomplete, after this many simulated seconds per metre of the bounds' diagonal
/// (a guard against a robot that never arrives; 20 s per metre is far beyond any sane mission at 1 m/s).
pub const SIM_TIME_LIMIT_PER_METRE: Real = 20.0;

/// Name of the temporary landmark at the robot's position after a global re-plan (a suffix is added when a
/// landmark of the world already has this name).
pub const TEMPORARY_LANDMARK_NAME: &str = "robot";

/// Longest an external task planner (LPG-td, ENHSP, Metric-FF) may run before it is killed and the native
/// solver answers instead, seconds.
pub const EXTERNAL_PLANNER_TIME_LIMIT_S: Real = 30.0;
