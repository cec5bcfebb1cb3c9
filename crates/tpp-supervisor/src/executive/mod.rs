//! The executive of DA-TPP (the paper's Fig. 2) apart from any one robot: it drives a robot through the
//! [`robot::Robot`] interface.

pub mod robot;
