//! The isolated-TP baseline of the DA-TPP paper: task planning on straight-line (Euclidean) distances, then
//! one bidirectional T-RRT* per chosen move. The task planner never sees walls or the cost map, so it can pick
//! orders whose moves are long or costly; the path planner only runs for the moves it picked.

use rand::SeedableRng;
use tpp_geom::{LandmarkId, Space, World};
use tpp_trrt::{BiTrrtStar, ChaCha8Rng, Config};

use tpp_supervisor::solver::TaskSolver;

use crate::bench::mission::solve_order;
use crate::bench::score::PlannedMove;

/// Plans `world` the isolated way. Each move's planner runs `iterations_per_move` iterations, and on past that
/// (up to `max_factor` times as many) until it has a path. Returns the moves, or why it failed.
pub fn plan(
    world: &World,
    space: &Space,
    solver: &TaskSolver,
    iterations_per_move: u64,
    max_factor: u64,
    seed: u64,
) -> Result<Vec<PlannedMove>, String> {
    let dist = |i: usize, j: usize| (world.landmarks[i].at - world.landmarks[j].at).norm();
    let order = solve_order(world, dist, solver)?;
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
