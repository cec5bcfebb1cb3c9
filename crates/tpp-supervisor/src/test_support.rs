//! What the unit tests of the crate share: a fixture world, an iteration budget, the native task planner.

use tpp_geom::World;

use crate::base::{BaseConfig, PlanBudget};
use crate::solver::{TaskPlannerKind, TaskSolver};

/// The fixture `name` (a file of `fixtures/`).
pub(crate) fn fixture(name: &str) -> World {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures")
        .join(name);
    tpp_geom::load_world(&path).unwrap()
}

/// A base-planner configuration of `n` iterations, seed 1.
pub(crate) fn iterations(n: u64) -> BaseConfig {
    BaseConfig {
        budget: PlanBudget::Iterations(n),
        seed: 1,
    }
}

/// The native task planner, seed 1.
pub(crate) fn native() -> TaskSolver {
    TaskSolver::new(TaskPlannerKind::Native, 1)
}
