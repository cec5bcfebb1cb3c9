//! Closed loop over ROS 2: `da-tpp sim-robot --ros2` (the simulator's robot: true world, laser, unicycle
//! body) and `da-tpp ros2` (the node: DA-TPP's executive) as two processes on a network namespace's
//! loopback complete a mission with 0 collisions, and the node's trace passes the project's trace checks
//! (tests/common `validate_trace`). All run lock-step (sim-robot's time moves one control period per
//! `/cmd_vel`, the node on `/clock`), so that a loaded machine slows them down rather than lagging the
//! commands behind the body (in real time at load 15 the robot once circled its target, never standing
//! within the follower's 2 cm). The small room runs in CI (the node's stamp latencies printed); the
//! warehouse fixture and a generated dynamic world with a mover are `#[ignore]`d (minutes
//! in a debug build; run them with `--ignored`).
//!
//! Run as root (CI is); elsewhere each test prints why it is skipped.
#![cfg(feature = "ros2")]

mod common;

use std::path::Path;
use std::process::{Command, Stdio};

use common::netns::inside_netns;
use serde_json::Value;

/// A room of 14 x 8 m: a known pillar, and an unknown box straight across the way from `base` to `target`,
/// so that the robot finds its path blocked, stops short of the box and drives round it.
const ROOM: &str = r#"name = "ros2-room"
[bounds]
min = [0, 0]
max = [14, 8]
[robot]
kinematics = "unicycle"
radius = 0.3
speed = 1.5
sensor_range = 8.0
sensor_rays = 360
[[obstacles]]
shape = "rect"
min = [10, 6]
max = [11, 8]
[[obstacles]]
shape = "rect"
min = [6.5, 2.6]
max = [7.5, 5.4]
known = false
[[landmarks]]
name = "base"
at = [2, 4]
[[landmarks]]
name = "target"
at = [12, 4]
tasks = ["inspect"]
[mission]
start = "base"
goal = "target"
"#;

/// Runs `sim-robot --ros2 SIM_FLAGS` and `ros2 --trace ... NODE_FLAGS` on `world_text`; checks the node's exit
/// 0, the simulator's 0 collisions and the trace; returns the trace and the node's stderr.
fn closed_loop(world_text: &str, sim_flags: &[&str], node_flags: &[&str]) -> (Value, String) {
    let dir = tempfile::tempdir().unwrap();
    let world_file = dir.path().join("world.toml");
    std::fs::write(&world_file, world_text).unwrap();
    let trace_file = dir.path().join("trace.json");
    let bin = env!("CARGO_BIN_EXE_da-tpp");
    let sim = Command::new(bin)
        .arg("sim-robot")
        .arg(&world_file)
        .args(["--ros2", "--stamped"])
        .args(sim_flags)
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let node = Command::new(bin)
        .arg("ros2")
        .arg(&world_file)
        .args(["--stamped", "--use-sim-time", "--trace"])
        .arg(&trace_file)
        .args(node_flags)
        .output()
        .unwrap();
    let _ = Command::new("kill").args(["-INT", &sim.id().to_string()]).status();
    let sim_out = sim.wait_with_output().unwrap();
    let (stdout, stderr) = (
        String::from_utf8_lossy(&node.stdout),
        String::from_utf8_lossy(&node.stderr).into_owned(),
    );
    let sim_text = String::from_utf8_lossy(&sim_out.stdout);
    println!("node: {stdout}{stderr}\nsim-robot: {sim_text}");
    assert_eq!(node.status.code(), Some(0), "the node completes the mission");
    assert!(sim_text.contains(", 0 collisions"), "{sim_text}");
    let trace: Value = serde_json::from_str(&std::fs::read_to_string(&trace_file).unwrap()).unwrap();
    let world = tpp_geom::parse_world(world_text, Path::new("world.toml")).unwrap();
    assert_eq!(trace["completed"], true);
    common::validate_trace(&world, &trace, None).unwrap();
    (trace, stderr)
}

#[test]
fn sim_robot_and_the_node_complete_a_room_with_an_unknown_box_lock_step() {
    if !inside_netns("sim_robot_and_the_node_complete_a_room_with_an_unknown_box_lock_step") {
        return;
    }
    let (trace, stderr) = closed_loop(ROOM, &[], &["--iterations", "3000"]);
    let events = trace["events"].as_array().unwrap();
    let blocked = events
        .iter()
        .any(|e| e["kind"] == "obstacle_detected" && e["blocks_path"] == true);
    assert!(blocked, "the unknown box blocked the path ahead");
    assert!(
        stderr.contains("latency from stamps: blocking scan to /cmd_vel n "),
        "{stderr}"
    );
}

#[test]
#[ignore = "minutes in a debug build: run with --ignored"]
fn sim_robot_and_the_node_complete_the_warehouse_lock_step() {
    if !inside_netns("sim_robot_and_the_node_complete_the_warehouse_lock_step") {
        return;
    }
    let text = std::fs::read_to_string(common::fixture("warehouse.toml")).unwrap();
    let text = text.replacen("[robot]\n", "[robot]\nkinematics = \"unicycle\"\n", 1);
    closed_loop(&text, &[], &["--iterations", "5000"]);
}

#[test]
#[ignore = "minutes in a debug build: run with --ignored"]
fn sim_robot_and_the_node_complete_a_generated_world_with_a_mover_lock_step() {
    if !inside_netns("sim_robot_and_the_node_complete_a_generated_world_with_a_mover_lock_step") {
        return;
    }
    let out = Command::new(env!("CARGO_BIN_EXE_da-tpp"))
        .args([
            "generate",
            "structured",
            "--size",
            "50",
            "--landmarks",
            "4",
            "--seed",
            "1",
        ])
        .args(["--movers", "1", "--unknown", "0.3"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let text = if text.contains("[robot]\n") {
        text.replacen("[robot]\n", "[robot]\nkinematics = \"unicycle\"\n", 1)
    } else {
        format!("{text}\n[robot]\nkinematics = \"unicycle\"\n")
    };
    closed_loop(&text, &[], &["--iterations", "5000"]);
}
