//! The baselines of the paper's evaluation: isolated TP (Euclidean task planning, then a bidirectional T-RRT*
//! per move) and UP2TA (a blocked-cell grid and Basic Theta*).

pub mod grid;
pub mod isolated;
pub mod theta_star;
pub mod up2ta;
