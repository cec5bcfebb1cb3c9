//! The isolated-TP baseline of the DA-TPP paper: task planning on straight-line (Euclidean) distances, then
//! one bidirectional T-RRT* per chosen move. The task planner never sees walls or the cost map, so it can pick
//! orders whose moves are long or costly; the path planner only runs for the moves it picked.
//!
//! How much sampling each move gets is the fairness question of the comparison ([`Work`]): the benchmark
//! runs it at DA-TPP's total work spread over the moves, and at the work DA-TPP's two trees of a pair get.

use rand::SeedableRng;
use tpp_geom::{LandmarkId, Space, World};
use tpp_trrt::{BiTrrtStar, ChaCha8Rng, Config};

use tpp_supervisor::solver::TaskSolver;

use crate::bench::mission::solve_order;
use crate::bench::score::PlannedMove;
use tpp_trrt::Planner;

/// The iteration budget of the isolated planner's bidirectional T-RRT*s.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Work {
    /// This many iterations in all, split evenly over the moves of the chosen order (at least 100 each).
    Total(u64),
    /// This many iterations for every move.
    PerMove(u64),
}

impl Work {
    /// Iterations per move for an order of `moves` moves.
    pub fn per_move(self, moves: usize) -> u64 {
        match self {
            Work::Total(total) => (total / moves.max(1) as u64).max(100),
            Work::PerMove(n) => n.max(1),
        }
    }
}

/// Plans `world` the isolated way. Each move's planner runs the iterations `work` gives it, and on past that
/// (up to `max_factor` times as many) until it has a path. Returns the moves, or why it failed.
pub fn plan(
    world: &World,
    space: &Space,
    solver: &TaskSolver,
    work: Work,
    max_factor: u64,
    seed: u64,
) -> Result<Vec<PlannedMove>, String> {
    let dist = |i: usize, j: usize| (world.landmarks[i].at - world.landmarks[j].at).norm();
    let order = solve_order(world, dist, solver)?;
    let iterations_per_move = work.per_move(order.len());
    let fast = space.fast();
    let config = Config::for_space(&fast);
    let mut moves = Vec::with_capacity(order.len());
    for (k, (from, to)) in order.into_iter().enumerate() {
        let (a, b) = (world.landmark(from).at, world.landmark(to).at);
        let mut planner = BiTrrtStar::new(config, a, b, &fast).map_err(|e| e.to_string())?;
        let mut rng = ChaCha8Rng::seed_from_u64(seed.wrapping_mul(1_000_003).wrapping_add(k as u64));
        planner.run_iterations(iterations_per_move, &fast, &mut rng);
        let mut spent = iterations_per_move;
        while !planner.is_solved() && spent < iterations_per_move * max_factor {
            planner.run_iterations(iterations_per_move, &fast, &mut rng);
            spent += iterations_per_move;
        }
        let path = planner.best_path(space).ok_or_else(|| {
            format!(
                "no path for move {} -> {}",
                world.landmark(from).name,
                world.landmark(to).name
            )
        })?;
        moves.push(PlannedMove {
            from,
            to,
            path: path.points,
        });
    }
    Ok(moves)
}

/// The moves of a landmark order, for callers that already have paths per pair.
pub fn moves_from_paths(
    order: &[(LandmarkId, LandmarkId)],
    path: impl Fn(LandmarkId, LandmarkId) -> Option<Vec<tpp_geom::Point>>,
) -> Option<Vec<PlannedMove>> {
    order
        .iter()
        .map(|&(from, to)| {
            Some(PlannedMove {
                from,
                to,
                path: path(from, to)?,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::Work;

    #[test]
    fn total_work_is_spread_over_the_moves_and_per_move_work_is_not() {
        assert_eq!(Work::Total(8000).per_move(8), 1000);
        assert_eq!(Work::Total(8000).per_move(0), 8000);
        assert_eq!(Work::Total(500).per_move(8), 100, "at least 100 per move");
        assert_eq!(Work::PerMove(2000).per_move(8), 2000);
    }
}
