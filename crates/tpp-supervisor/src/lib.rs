//! # tpp-supervisor
//!
//! DA-TPP itself, as Fig. 1 and Fig. 2 of Wong et al. draw it, and the `da-tpp` command line.

pub mod anytime;
pub mod base;
pub mod cli;
pub mod defaults;
pub mod dynamic_loop;
pub mod mission;
pub mod plan;
pub mod sensor;
pub mod sim;
pub mod solver;
pub mod svg;
