//! The flags of the ROS 2 commands (the `ros2` feature): bad input is one sentence and exit 2, before any
//! socket is opened (so these tests need no network namespace).
#![cfg(feature = "ros2")]

use std::path::Path;
use std::process::Command;

use clap::Parser;
use tpp_supervisor::cli::ros2::{node_options, Ros2Args};

const ROOM: &str = "[bounds]\nmin = [0, 0]\nmax = [10, 6]\n[robot]\nscan_rate = 8\n[[landmarks]]\nname = \"a\"\nat = [2, 3]\n[[landmarks]]\nname = \"b\"\nat = [8, 3]\ntasks = [\"t\"]\n[mission]\nstart = \"a\"\n";

fn sim_robot(args: &[&str], env: Option<(&str, &str)>) -> (i32, String) {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_da-tpp"));
    cmd.arg("sim-robot").args(args).env_remove("ROS_DOMAIN_ID");
    if let Some((k, v)) = env {
        cmd.env(k, v);
    }
    let out = cmd.output().unwrap();
    (
        out.status.code().unwrap(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Arguments, an environment variable, and what stderr must say.
type Case<'a> = (&'a [&'a str], Option<(&'a str, &'a str)>, &'a str);

#[test]
fn sim_robot_refuses_bad_flags_with_one_sentence_and_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let world = dir.path().join("room.toml");
    std::fs::write(&world, ROOM).unwrap();
    let w = world.to_str().unwrap();
    let cases: [Case; 6] = [
        (&[w], None, "sim-robot needs --ros2"),
        (
            &[w, "--ros2", "--domain-id", "233"],
            None,
            "domain id 233 is out of range",
        ),
        (
            &[w, "--ros2"],
            Some(("ROS_DOMAIN_ID", "seven")),
            "ROS_DOMAIN_ID \"seven\" is not a domain id",
        ),
        (
            &[w, "--ros2", "--control-rate", "0"],
            None,
            "--control-rate 0 is out of range",
        ),
        (
            &[w, "--ros2", "--duration", "-1"],
            None,
            "--duration -1 must be a positive",
        ),
        (&["/no/such/world.toml", "--ros2"], None, "/no/such/world.toml"),
    ];
    for (args, env, want) in cases {
        let (code, err) = sim_robot(args, env);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(want) && err.lines().count() == 1, "{args:?}: {err}");
    }
}

#[derive(Parser)]
struct Node {
    #[command(flatten)]
    args: Ros2Args,
}

#[test]
fn the_node_flags_become_its_options() {
    let dir = tempfile::tempdir().unwrap();
    let world = dir.path().join("room.toml");
    std::fs::write(&world, ROOM).unwrap();
    let w = world.to_str().unwrap();
    let parsed = Node::try_parse_from([
        "ros2",
        w,
        "--stamped",
        "--use-sim-time",
        "--amcl-pose",
        "--map-topic",
        "--domain-id",
        "42",
        "--control-rate",
        "10",
    ])
    .unwrap();
    let (world, o) = node_options(&parsed.args).unwrap();
    assert_eq!(world.landmarks.len(), 2);
    assert!(o.stamped && o.use_sim_time && o.amcl_pose && o.map_topic);
    assert_eq!((o.domain_id, o.control_rate), (42, 10.0));
    assert_eq!(o.scan_period, 1.0 / 8.0, "the watchdog's period is the world's laser's");
    assert_eq!(o.start.position, tpp_geom::point(2.0, 3.0));
    let bad = Node::try_parse_from(["ros2", w, "--control-rate", "5000"]).unwrap();
    let err = node_options(&bad.args).unwrap_err();
    assert_eq!(err.code, 2);
    assert!(err.message.contains("--control-rate 5000"), "{}", err.message);
    let missing = Node::try_parse_from(["ros2", "/no/such.toml"]).unwrap();
    assert_eq!(node_options(&missing.args).unwrap_err().code, 2);
    assert!(Path::new(w).exists());
}

#[test]
fn sim_robot_stops_on_sigint_with_its_summary_and_exit_130() {
    // It opens sockets: only inside a network namespace of its own (root), else skipped.
    let uid = Command::new("id").arg("-u").output().unwrap();
    if String::from_utf8_lossy(&uid.stdout).trim() != "0" {
        eprintln!("skipped: it needs root to make a network namespace (unshare --net)");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let world = dir.path().join("room.toml");
    std::fs::write(&world, ROOM).unwrap();
    let script = format!(
        "ip link set lo up && {} sim-robot {} --ros2 --real-time & sleep 1.5; kill -INT $!; wait $!",
        env!("CARGO_BIN_EXE_da-tpp"),
        world.display()
    );
    let out = Command::new("unshare")
        .args(["--net", "--", "sh", "-c", &script])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        out.status.code(),
        Some(130),
        "{stdout} {}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.starts_with("sim-robot: ") && stdout.contains(" 0 collisions"),
        "{stdout}"
    );
}
