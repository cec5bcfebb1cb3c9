//! From pair costs to an ordered mission: the task problem of a world over a cost matrix, solved by the chosen
//! task planner, as the list of direct landmark moves. Used by the baselines, which get their move costs
//! elsewhere (Euclidean distances, grid search) and their paths afterwards.

use anyhow::Result;
use tpp_geom::{LandmarkId, World};
use tpp_supervisor::solver::TaskSolver;
use tpp_task::{CostMatrix, TaskProblem};

/// Which task planner the suite uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum TaskPlannerChoice {
    /// The native solver (exact when it fits, heuristic beyond).
    Native,
    /// LPG-td, the paper's planner, through PDDL.
    Lpg,
}

/// The task problem of `world` with move costs `cost(i, j)` (`f64::INFINITY` where there is no move).
pub fn task_problem(world: &World, cost: impl Fn(usize, usize) -> f64) -> Result<TaskProblem> {
    let n = world.landmarks.len();
    let matrix = CostMatrix::from_fn(n, |i, j| if i == j { 0.0 } else { cost(i, j) })?;
    let names = world.landmarks.iter().map(|l| l.name.clone()).collect();
    let mut problem = TaskProblem::new(names, matrix, &world.landmark(world.mission.start).name)?;
    problem.set_goal(world.mission.goal.map(|g| world.landmark(g).name.as_str()))?;
    for l in &world.landmarks {
        for t in &l.tasks {
            problem.add_task(&l.name, t, 0.0)?;
        }
    }
    Ok(problem)
}

/// Orders the visits of `world` with move costs `cost(i, j)`: the task problem solved by `solver`, as the
/// direct moves in order. Fails (with the reason) when a task landmark is unreachable at those costs.
pub fn solve_order(
    world: &World,
    cost: impl Fn(usize, usize) -> f64,
    solver: &TaskSolver,
) -> Result<Vec<(LandmarkId, LandmarkId)>, String> {
    let problem = task_problem(world, cost).map_err(|e| format!("{e:#}"))?;
    let solved = solver.solve(&problem, None).map_err(|e| e.to_string())?;
    if !solved.plan.unreachable.is_empty() {
        return Err(format!(
            "{} task landmark(s) unreachable",
            solved.plan.unreachable.len()
        ));
    }
    Ok(solved
        .plan
        .order
        .windows(2)
        .map(|w| (LandmarkId(w[0].0), LandmarkId(w[1].0)))
        .collect())
}
