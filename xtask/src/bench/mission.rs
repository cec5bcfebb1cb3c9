//! From pair costs to an ordered mission: the task problem of a world over a cost matrix, solved by the chosen
//! task planner, as the list of direct landmark moves. Used by the baselines, which get their move costs
//! elsewhere (Euclidean distances, grid search) and their paths afterwards.

use anyhow::Result;
use tpp_geom::World;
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
