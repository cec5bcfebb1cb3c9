//! DA-TPP on ROS 2 (the `ros2` feature): the messages of `common_interfaces` in CDR ([`msgs`], [`cdr`]),
//! the transport ([`transport`]: DDS/RTPS in pure Rust through RustDDS, so no ROS install is needed to build
//! or run), a ROS 2 robot behind the executive's [`crate::executive::robot::Robot`] interface ([`node`]) with
//! its safety watchdog ([`watchdog`]), and the simulator's world, laser and body behind the same topics
//! ([`sim_robot`], `da-tpp sim-robot --ros2`). Topics, QoS and frames: `CONTRACTS.md` section 8;
//! the middleware choice and how a ROS 2 user matches it: `INTEROP.md` section 4.

pub mod cdr;
pub mod grid;
pub mod history;
pub mod io;
pub mod latency;
pub mod msgs;
pub mod node;
pub mod sim_robot;
pub mod transport;
pub mod watchdog;
