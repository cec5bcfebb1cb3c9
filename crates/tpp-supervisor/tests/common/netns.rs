//! Tests that start networked processes run inside a network namespace of their own (`unshare --net`,
//! `lo` up): nothing they send can leave the machine.

use std::process::Command;

/// Set in the environment of a test re-run inside its namespace.
const INSIDE: &str = "DA_TPP_TEST_NETNS";

/// True when this process is inside the test's namespace (run the body). Otherwise re-runs this one test
/// under `unshare --net` with `lo` up, asserts that it passed, and returns false; without root it prints
/// why it skips and returns false.
pub fn inside_netns(test: &str) -> bool {
    if std::env::var_os(INSIDE).is_some() {
        return true;
    }
    let uid = Command::new("id")
        .arg("-u")
        .output()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_owned());
    if uid.ok().as_deref() != Some("0") {
        eprintln!("skipped {test}: it needs root to make a network namespace (unshare --net)");
        return false;
    }
    let exe = std::env::current_exe().unwrap();
    let status = Command::new("unshare")
        .args(["--net", "--", "sh", "-c", "ip link set lo up && exec \"$0\" \"$@\""])
        .arg(exe)
        .args([test, "--exact", "--nocapture", "--test-threads=1", "--include-ignored"])
        .env(INSIDE, "1")
        .status()
        .expect("unshare runs");
    assert!(status.success(), "{test} failed inside its network namespace");
    false
}
