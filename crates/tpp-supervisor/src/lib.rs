//! # tpp-supervisor
//!
//! DA-TPP itself, as Fig. 1 and Fig. 2 of Wong et al. draw it, and the `da-tpp` command line.

pub mod cli;
