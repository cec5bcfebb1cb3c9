//! The ROS 2 node against implementations no one here wrote, each test inside a network namespace of its
//! own (`unshare --net`, `lo` up): nothing it sends can leave the machine.
//!
//! - Eclipse Cyclone DDS (PyPI `cyclonedds`, the DDS of `rmw_cyclonedds_cpp`) as a ROS 2 robot
//!   (scripts/ros2-peer.py): it publishes a map, odometry and scans of a small room with ROS 2's type
//!   names and QoS, and decodes what the node publishes.
//! - `da-tpp sim-robot --ros2` (RustDDS on both sides) as a second process.
//!
//! Run as root (CI is); elsewhere each test prints why it is skipped.
#![cfg(feature = "ros2")]

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use serde_json::Value;
use tpp_geom::point;
use tpp_supervisor::cli::ros2::world_from_map_topic;
use tpp_supervisor::executive::robot::{Motion, Pose, Robot, Twist};
use tpp_supervisor::ros2::grid::known_map;
use tpp_supervisor::ros2::node::{NodeOptions, Ros2Robot};

mod common;
use common::netns::inside_netns;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn options(stamped: bool, map_topic: bool) -> NodeOptions {
    NodeOptions {
        domain_id: 0,
        use_sim_time: false,
        stamped,
        amcl_pose: false,
        map_topic,
        control_rate: 20.0,
        scan_period: 0.1,
        start: Pose::new(point(2.0, 3.0), 0.0),
    }
}

fn wall() -> f64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap()
        .as_secs_f64()
}

fn percentile(mut v: Vec<f64>, p: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * p).round() as usize]
}

/// Drives the node beside the Cyclone DDS peer for its 6 s; returns the peer's report and the scan
/// latencies (peer stamp to the node's hands, seconds).
fn run_beside_peer() -> (Value, Vec<f64>) {
    let peer = Command::new("python3")
        .arg(repo().join("scripts/ros2-peer.py"))
        .args([
            "--seconds",
            "6",
            "--silence-from",
            "2.5",
            "--silence-until",
            "4",
            "--stamped",
        ])
        .stdout(Stdio::piped())
        .spawn()
        .expect("python3 runs the peer (scripts/install-test-deps.sh installs cyclonedds)");
    let mut robot = Ros2Robot::start(options(true, true)).unwrap();
    assert!(
        robot.wait_for_inputs(Duration::from_secs(5)),
        "no map, pose and scan from Cyclone DDS"
    );
    let map = robot.map().unwrap();
    assert_eq!((map.width, map.height, map.resolution), (100, 60, 0.1));
    assert_eq!(map.data.iter().filter(|&&c| c == 100).count(), 10 * 20);
    // --map-topic: Cyclone's map becomes the world's static map, one merged box, checked as a world file is.
    let room = tpp_geom::parse_world(ROOM, Path::new("room.toml")).unwrap();
    let from_topic = world_from_map_topic(&room, &map, Path::new("room.toml")).unwrap();
    let boxes: Vec<_> = from_topic.obstacles.iter().map(|o| o.shape.bounding_box()).collect();
    assert_eq!(boxes.len(), 1, "{boxes:?}");
    assert!((boxes[0].0 - point(4.5, 2.0)).norm() < 1e-6 && (boxes[0].1 - point(5.5, 4.0)).norm() < 1e-6);
    robot.send(Motion::Velocity(Twist { v: 0.3, omega: 0.1 }));
    let (started, mut latencies, mut checked_scan, mut shown) = (Instant::now(), Vec::new(), false, false);
    while started.elapsed() < Duration::from_secs(7) {
        for scan in robot.scans() {
            latencies.push(wall() - scan.stamp);
            if !checked_scan {
                // In the map frame: the robot stands at (2, 3) facing 0.5; the box's face is 2.5 m east.
                assert!((scan.pose.position - point(2.0, 3.0)).norm() < 1e-9);
                assert!((scan.pose.heading - 0.5).abs() < 1e-9);
                let dirs = scan.directions();
                let east = (0..dirs.len())
                    .max_by(|&a, &b| dirs[a].x.total_cmp(&dirs[b].x))
                    .unwrap();
                let r = scan.range(east).unwrap();
                assert!((r - 2.5).abs() < 0.01, "east beam {r}");
                checked_scan = true;
            }
        }
        if !shown && started.elapsed() > Duration::from_millis(500) {
            robot.show_path(&[point(2.0, 3.0), point(3.0, 1.5), point(7.0, 1.0), point(8.0, 3.0)]);
            let world = tpp_geom::parse_world(ROOM, Path::new("room.toml")).unwrap();
            robot.publish_sensed(&known_map(&world, 0.1, wall())).unwrap();
            robot.publish_event(r#"{"t":0.5,"kind":"initial_plan"}"#).unwrap();
            shown = true;
        }
        std::thread::sleep(Duration::from_millis(1));
    }
    let out = peer.wait_with_output().unwrap();
    assert!(out.status.success(), "the peer failed");
    (serde_json::from_slice(&out.stdout).expect("the peer's JSON"), latencies)
}

/// The peer's room as a world file (for the grid the node publishes back).
const ROOM: &str = "[bounds]\nmin = [0, 0]\nmax = [10, 6]\n[[obstacles]]\nshape = \"rect\"\nmin = [4.5, 2]\nmax = [5.5, 4]\n[[landmarks]]\nname = \"a\"\nat = [2, 3]\n[mission]\nstart = \"a\"\n";

/// Starts `da-tpp sim-robot ROOM ARGS` (the room written to a temporary folder, kept while it runs).
fn spawn_sim_robot(args: &[&str]) -> (tempfile::TempDir, std::process::Child) {
    let dir = tempfile::tempdir().unwrap();
    let world = dir.path().join("room.toml");
    std::fs::write(&world, ROOM).unwrap();
    let sim = Command::new(env!("CARGO_BIN_EXE_da-tpp"))
        .arg("sim-robot")
        .arg(&world)
        .args(args)
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    (dir, sim)
}

fn cmds_between(report: &Value, from: f64, to: f64) -> Vec<(f64, f64)> {
    report["cmd"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| (c["t"].as_f64().unwrap(), c["v"].as_f64().unwrap()))
        .filter(|&(t, _)| t >= from && t < to)
        .collect()
}

#[test]
fn a_cyclone_dds_peer_and_the_node_exchange_every_topic() {
    if !inside_netns("a_cyclone_dds_peer_and_the_node_exchange_every_topic") {
        return;
    }
    let (report, latencies) = run_beside_peer();
    let events: Vec<Value> = report["events"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| serde_json::from_str(e["line"].as_str().unwrap()).unwrap())
        .collect();
    let kinds: Vec<&str> = events.iter().map(|e| e["kind"].as_str().unwrap()).collect();
    eprintln!("events: {kinds:?}");
    // The malformed scan: one warning, and the node went on.
    assert_eq!(kinds.iter().filter(|k| **k == "malformed_message").count(), 1);
    assert!(kinds.contains(&"initial_plan"));
    // Driving while scans come: the command as sent, at about the control rate, stamped, frame base_link.
    let before = cmds_between(&report, 1.5, 2.5);
    assert!(before.len() >= 15, "{} commands in 1 s", before.len());
    assert!(before.iter().all(|&(_, v)| (v - 0.3).abs() < 1e-12), "{before:?}");
    // The scans stop at 2.5 s: zero velocity within 3 scan periods (and the polling), and an event.
    let stop_at = cmds_between(&report, 2.5, 4.0)
        .into_iter()
        .find(|&(_, v)| v == 0.0)
        .map(|c| c.0);
    let stop_at = stop_at.expect("a zero /cmd_vel while the scans were silent");
    assert!(
        stop_at - 2.5 <= 0.3 + 0.1 + 0.05,
        "stopped {:.3} s after the last scan",
        stop_at - 2.5
    );
    assert!(cmds_between(&report, stop_at, 4.0).iter().all(|&(_, v)| v == 0.0));
    let stop = events
        .iter()
        .find(|e| e["kind"] == "safety_stop" && e["reason"].as_str().unwrap().starts_with("no scan"));
    assert!(stop.is_some(), "{events:?}");
    // They resume at 4 s: so does the robot.
    assert!(kinds.contains(&"safety_resume"));
    let after = cmds_between(&report, 4.3, 6.0);
    assert!(
        !after.is_empty() && after.iter().all(|&(_, v)| (v - 0.3).abs() < 1e-12),
        "{after:?}"
    );
    // /plan decoded by Cyclone DDS: the polyline shown, in the map frame.
    let plans = report["plans"].as_array().unwrap();
    assert_eq!(plans.len(), 1);
    assert_eq!(plans[0]["frame"], "map");
    assert_eq!(
        plans[0]["points"],
        serde_json::json!([[2.0, 3.0], [3.0, 1.5], [7.0, 1.0], [8.0, 3.0]])
    );
    let sensed = &report["sensed"][0];
    assert_eq!(
        (sensed["width"].as_u64(), sensed["height"].as_u64()),
        (Some(100), Some(60))
    );
    assert!(sensed["occupied"].as_u64().unwrap() >= 200);
    let cmd_lat: Vec<f64> = report["cmd"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["wall"].as_f64().unwrap() - c["stamp"].as_f64().unwrap())
        .collect();
    assert!(report["cmd"]
        .as_array()
        .unwrap()
        .iter()
        .all(|c| c["frame"] == "base_link"));
    eprintln!(
        "latency, Cyclone /scan stamp -> node: p50 {:.2} ms, p95 {:.2} ms ({} scans); node /cmd_vel stamp -> Cyclone: p50 {:.2} ms, p95 {:.2} ms ({} commands)",
        1e3 * percentile(latencies.clone(), 0.5),
        1e3 * percentile(latencies.clone(), 0.95),
        latencies.len(),
        1e3 * percentile(cmd_lat.clone(), 0.5),
        1e3 * percentile(cmd_lat.clone(), 0.95),
        cmd_lat.len()
    );
}

#[test]
fn sim_robot_and_the_node_drive_over_ros2_between_two_processes() {
    if !inside_netns("sim_robot_and_the_node_drive_over_ros2_between_two_processes") {
        return;
    }
    let (_dir, sim) = spawn_sim_robot(&["--ros2", "--real-time", "--duration", "5"]);
    let mut robot = Ros2Robot::start(options(false, true)).unwrap();
    assert!(
        robot.wait_for_inputs(Duration::from_secs(4)),
        "no map, pose and scan from sim-robot"
    );
    let map = robot.map().unwrap();
    assert_eq!(
        map.data.iter().filter(|&&c| c == 100).count(),
        10 * 20,
        "the box's cells"
    );
    let p0 = robot.pose();
    assert!((p0.position - point(2.0, 3.0)).norm() < 1e-9);
    let scan = robot.scans().pop().unwrap();
    let dirs = scan.directions();
    let east = (0..dirs.len())
        .max_by(|&a, &b| dirs[a].x.total_cmp(&dirs[b].x))
        .unwrap();
    assert!((scan.range(east).unwrap() - 2.5).abs() < 1e-4, "the box 2.5 m east");
    robot.send(Motion::Velocity(Twist { v: 0.5, omega: 0.0 }));
    let moving = robot.advance(1.0);
    robot.send(Motion::Stop);
    let _ = robot.advance(0.8);
    let p1 = robot.pose();
    assert!(moving.poses.len() > 20, "{} poses in 1 s", moving.poses.len());
    // 1 s at 0.5 m/s with 1 m/s^2 of acceleration and braking: about 0.5 m east, none north.
    let d = p1.position - p0.position;
    assert!((0.3..0.7).contains(&d.x) && d.y.abs() < 1e-6, "moved {d:?}");
    assert!(robot.speed() < 1e-9, "standing after the stop");
    drop(robot);
    let out = sim.wait_with_output().unwrap();
    let summary = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success() && summary.contains(" 0 collisions"), "{summary}");
}

#[test]
fn lock_step_sim_robot_runs_on_the_nodes_commands_and_sim_time() {
    if !inside_netns("lock_step_sim_robot_runs_on_the_nodes_commands_and_sim_time") {
        return;
    }
    let (_dir, sim) = spawn_sim_robot(&["--ros2", "--stamped", "--duration", "2.5"]);
    let mut robot = Ros2Robot::start(NodeOptions {
        use_sim_time: true,
        ..options(true, false)
    })
    .unwrap();
    assert!(
        robot.wait_for_inputs(Duration::from_secs(4)),
        "no pose and scan from sim-robot"
    );
    let t0 = robot.now();
    assert!(t0 < 1.0, "sim time starts at 0 and moves with the commands: {t0}");
    robot.send(Motion::Velocity(Twist { v: 0.4, omega: 0.0 }));
    let p0 = robot.pose();
    let progress = robot.advance(1.0);
    let t1 = robot.now();
    assert!(t1 >= t0 + 1.0 && t1 < t0 + 1.2, "sim time {t0} -> {t1}");
    // Poses stamped on the simulated clock, in order.
    assert!(progress.poses.windows(2).all(|w| w[0].0 <= w[1].0));
    assert!(progress.poses.last().unwrap().0 <= t1 + 1e-9);
    let d = robot.pose().position - p0.position;
    assert!((0.15..0.45).contains(&d.x), "moved {d:?} in 1 simulated second");
    // Simulated time moves only on commands: the node stays up (sending them) until sim-robot is done.
    let mut sim = sim;
    let deadline = Instant::now() + Duration::from_secs(10);
    while sim.try_wait().unwrap().is_none() {
        if Instant::now() > deadline {
            let _ = sim.kill();
            panic!("sim-robot did not reach its 2.5 s on the node's commands");
        }
        let _ = robot.advance(0.1);
    }
    drop(robot);
    let out = sim.wait_with_output().unwrap();
    let summary = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success() && summary.contains(" 0 collisions"), "{summary}");
}

#[test]
fn a_cyclone_dds_client_drives_sim_robot() {
    if !inside_netns("a_cyclone_dds_client_drives_sim_robot") {
        return;
    }
    let (_dir, sim) = spawn_sim_robot(&["--ros2", "--real-time", "--duration", "7"]);
    let peer = Command::new("python3")
        .arg(repo().join("scripts/ros2-peer.py"))
        .args(["--drive", "--seconds", "6"])
        .stdout(Stdio::piped())
        .output()
        .unwrap();
    assert!(
        peer.status.success(),
        "the peer failed: {}",
        String::from_utf8_lossy(&peer.stderr)
    );
    let r: Value = serde_json::from_slice(&peer.stdout).unwrap();
    // The latched map reaches a reader that joined 1 s late.
    let map = &r["map"];
    assert_eq!(
        (map["width"].as_u64(), map["height"].as_u64(), map["frame"].as_str()),
        (Some(100), Some(60), Some("map"))
    );
    assert_eq!(map["occupied"].as_u64(), Some(200));
    eprintln!(
        "latched /map: reader made at {} s, map in its hands at {:.3} s",
        map["joined_at"], map["received_at"]
    );
    // Best-effort scans at the world's 5 Hz: the beam at map angle 0 (k = 0, heading 0) hits the box at 2.5 m.
    assert!(r["scans"].as_u64().unwrap() >= 10, "{} scans", r["scans"]);
    let scan = &r["first_scan"];
    assert_eq!(
        (scan["frame"].as_str(), scan["n"].as_u64()),
        (Some("base_link"), Some(360))
    );
    assert!((scan["ranges"][0].as_f64().unwrap() - 2.5).abs() < 1e-5);
    assert!((scan["angle_increment"].as_f64().unwrap() - std::f64::consts::TAU / 360.0).abs() < 1e-6);
    // Its Twist drove the body: 1 s at 0.5 m/s, accelerating and braking at 1 m/s^2, along +x.
    let last = &r["odom"][0];
    assert_eq!((last[4].as_str(), last[5].as_str()), (Some("map"), Some("base_link")));
    let (x, y) = (last[1].as_f64().unwrap(), last[2].as_f64().unwrap());
    assert!((2.3..2.7).contains(&x) && (y - 3.0).abs() < 1e-9, "ended at ({x}, {y})");
    assert!(r["clock"].as_f64().unwrap() > 2.0, "/clock {}", r["clock"]);
    let out = sim.wait_with_output().unwrap();
    let summary = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success() && summary.contains(" 0 collisions"), "{summary}");
}

/// The world of `ros2-peer.py --robot`: a known box; the wall across the room at x 8 to 8.4 that its laser
/// sees from 3 s on is on no map.
const ROBOT_ROOM: &str = r#"name = "peer-room"
[bounds]
min = [0, 0]
max = [12, 6]
[robot]
kinematics = "unicycle"
radius = 0.3
speed = 1.0
sensor_range = 10.0
sensor_rays = 360
[[obstacles]]
shape = "rect"
min = [4.5, 0]
max = [5.5, 2]
[[landmarks]]
name = "base"
at = [2, 3]
[[landmarks]]
name = "target"
at = [10.5, 3]
tasks = ["inspect"]
[mission]
start = "base"
goal = "target"
"#;

/// `da-tpp ros2` drives Cyclone DDS's robot (`ros2-peer.py --robot`): every `/plan` it decodes is a valid
/// path in the world, and when a wall the map does not show comes into the scans across the way, `/cmd_vel`
/// brings the robot to a stand before it.
#[test]
fn the_node_drives_a_cyclone_dds_robot_and_stops_before_a_wall_it_scans() {
    if !inside_netns("the_node_drives_a_cyclone_dds_robot_and_stops_before_a_wall_it_scans") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let world_file = dir.path().join("peer-room.toml");
    std::fs::write(&world_file, ROBOT_ROOM).unwrap();
    let peer = Command::new("python3")
        .arg(repo().join("scripts/ros2-peer.py"))
        .args(["--robot", "--seconds", "9"])
        .stdout(Stdio::piped())
        .spawn()
        .expect("python3 runs the peer (scripts/install-test-deps.sh installs cyclonedds)");
    let node = Command::new(env!("CARGO_BIN_EXE_da-tpp"))
        .arg("ros2")
        .arg(&world_file)
        .args(["--iterations", "2000"])
        .stdout(Stdio::null())
        .spawn()
        .unwrap();
    let report: Value = serde_json::from_slice(&peer.wait_with_output().unwrap().stdout).unwrap();
    let _ = Command::new("kill").args(["-INT", &node.id().to_string()]).status();
    let _ = node.wait_with_output();
    let world = tpp_geom::parse_world(ROBOT_ROOM, Path::new("peer-room.toml")).unwrap();
    let known = tpp_geom::Space::from_world(&world, tpp_geom::ObstacleSet::Known);
    let plans = report["plans"].as_array().unwrap();
    assert!(!plans.is_empty(), "no /plan decoded");
    for plan in plans {
        assert_eq!(plan["frame"], "map");
        let points: Vec<_> = plan["points"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| point(p[0].as_f64().unwrap(), p[1].as_f64().unwrap()))
            .collect();
        assert!(points.len() >= 2, "{plan}");
        for w in points.windows(2) {
            assert!(known.segment_valid(w[0], w[1]), "an invalid /plan segment {w:?}");
        }
    }
    let poses: Vec<(f64, f64, f64)> = report["poses"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| (p[0].as_f64().unwrap(), p[1].as_f64().unwrap(), p[2].as_f64().unwrap()))
        .collect();
    let at = |t: f64| poses.iter().rfind(|p| p.0 <= t).copied().unwrap();
    assert!(
        at(3.0).1 > 2.5,
        "the robot drove toward the target before the wall came: {:?}",
        at(3.0)
    );
    let furthest = poses.iter().map(|p| p.1).fold(f64::MIN, f64::max);
    println!(
        "furthest x {furthest:.3}; at 7 s {:?}, at the end {:?}",
        at(7.0),
        poses.last()
    );
    assert!(
        furthest + 0.3 < 8.0,
        "the robot's disc reached the wall at x 8 (centre {furthest})"
    );
    let (a, b) = (at(7.0), *poses.last().unwrap());
    assert!(
        ((b.1 - a.1).powi(2) + (b.2 - a.2).powi(2)).sqrt() < 0.02,
        "still moving: {a:?} {b:?}"
    );
    let last_v = report["cmd"].as_array().unwrap().last().unwrap()["v"].as_f64().unwrap();
    assert!(last_v.abs() < 1e-9, "the last /cmd_vel is not a stand: v {last_v}");
}
