//! Random task problems for tests and benchmarks: landmarks uniform in a square, move costs the Euclidean
//! distance times a random per-direction surcharge (so costs are asymmetric), some moves missing.

use rand::Rng;

use crate::heuristic::ChaCha8Rng;
use crate::matrix::CostMatrix;
use crate::problem::TaskProblem;

/// What [`random_problem`] makes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeneratorConfig {
    /// Landmarks with one task each (besides the start `base`, which has none).
    pub task_landmarks: usize,
    /// Landmarks without tasks (the robot may pass them).
    pub extra_landmarks: usize,
    /// Side of the square, in metres. Default 100.
    pub side: f64,
    /// Each direction of a move costs the distance times `1 + u`, `u` uniform in `[0, asymmetry)`. Default 0.2.
    pub asymmetry: f64,
    /// Probability that a pair of landmarks has no direct move (both directions). Default 0.1.
    pub missing: f64,
    /// True to require the robot back at `base`. Default true.
    pub round_trip: bool,
}

impl GeneratorConfig {
    /// Defaults with `task_landmarks` task landmarks.
    pub fn new(task_landmarks: usize) -> Self {
        Self {
            task_landmarks,
            extra_landmarks: 0,
            side: 100.0,
            asymmetry: 0.2,
            missing: 0.1,
            round_trip: true,
        }
    }
}

/// A random problem: landmark 0 is `base` (start, and goal when `round_trip`), then `t1..` with a task
/// `visit` each, then `x1..` without tasks.
///
/// # Example
/// ```
/// use tpp_task::generate::{random_problem, GeneratorConfig};
/// use tpp_task::heuristic::rng_from_seed;
/// let p = random_problem(&GeneratorConfig::new(5), &mut rng_from_seed(1));
/// assert_eq!(p.landmarks().len(), 6);
/// assert_eq!(p.tasks().len(), 5);
/// ```
pub fn random_problem(config: &GeneratorConfig, rng: &mut ChaCha8Rng) -> TaskProblem {
    let n = 1 + config.task_landmarks + config.extra_landmarks;
    let side = if config.side > 0.0 { config.side } else { 100.0 };
    let pts: Vec<(f64, f64)> = (0..n)
        .map(|_| (rng.random_range(0.0..side), rng.random_range(0.0..side)))
        .collect();
    let mut cost = vec![f64::INFINITY; n * n];
    for i in 0..n {
        for j in i + 1..n {
            if rng.random::<f64>() < config.missing {
                continue;
            }
            let dist = (pts[i].0 - pts[j].0).hypot(pts[i].1 - pts[j].1);
            for (a, b) in [(i, j), (j, i)] {
                let surcharge = if config.asymmetry > 0.0 {
                    rng.random_range(0.0..config.asymmetry)
                } else {
                    0.0
                };
                cost[a * n + b] = dist * (1.0 + surcharge);
            }
        }
    }
    let mut names = vec!["base".to_string()];
    names.extend((1..=config.task_landmarks).map(|i| format!("t{i}")));
    names.extend((1..=config.extra_landmarks).map(|i| format!("x{i}")));
    // Every cost is a finite non-negative product or infinity, and the names are distinct.
    let matrix = CostMatrix::from_fn(n, |i, j| if i == j { 0.0 } else { cost[i * n + j] }).expect("valid costs");
    let mut problem = TaskProblem::new(names, matrix, "base").expect("valid problem");
    if config.round_trip {
        problem.set_goal(Some("base")).expect("base exists");
    }
    for i in 1..=config.task_landmarks {
        problem.add_task(&format!("t{i}"), "visit", 0.0).expect("new task");
    }
    problem
}
