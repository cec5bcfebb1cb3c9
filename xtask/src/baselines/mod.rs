//! The baselines of the paper's evaluation: UP2TA's grid search (a blocked-cell grid and Basic Theta*).

pub mod grid;
pub mod theta_star;
