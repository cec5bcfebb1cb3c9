//! Tidy checks of the workspace, run as ordinary tests (after rust-analyzer's `tidy.rs`).
//!
//! The crate ladder of `docs/ARCHITECTURE.md`: each crate depends only on crates below it, and `tpp-task` on no
//! geometry crate. The test reads `cargo metadata`, so a new edge that breaks the ladder fails CI.

use std::process::Command;

/// Rungs of the ladder, bottom first. `tpp-task` sits above the path crates but must not use them.
const LADDER: [&str; 7] = [
    "tpp-termination",
    "tpp-geom",
    "tpp-trrt",
    "tpp-dynamic",
    "tpp-task",
    "tpp-supervisor",
    "xtask",
];
const GEOMETRY: [&str; 3] = ["tpp-geom", "tpp-trrt", "tpp-dynamic"];

fn metadata() -> serde_json::Value {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_owned());
    let out = Command::new(cargo)
        .args(["metadata", "--format-version", "1", "--no-deps", "--offline"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cargo metadata runs");
    assert!(
        out.status.success(),
        "cargo metadata failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("cargo metadata prints JSON")
}

/// (crate, dependency) edges between workspace crates, normal and build dependencies only (dev-dependencies may
/// reach up for tests, as tests of a low crate may use a higher one's fixtures).
fn ladder_violations(meta: &serde_json::Value) -> Vec<String> {
    let rank = |name: &str| LADDER.iter().position(|n| *n == name);
    let mut problems = Vec::new();
    for package in meta["packages"].as_array().expect("packages is a list") {
        let name = package["name"].as_str().unwrap_or_default();
        let Some(own) = rank(name) else { continue };
        for dep in package["dependencies"].as_array().expect("dependencies is a list") {
            let dep_name = dep["name"].as_str().unwrap_or_default();
            let kind = dep["kind"].as_str();
            if kind == Some("dev") {
                continue;
            }
            if let Some(theirs) = rank(dep_name) {
                if theirs >= own {
                    problems.push(format!(
                        "{name} depends on {dep_name}, which is not below it on the ladder"
                    ));
                }
            }
            if name == "tpp-task" && GEOMETRY.contains(&dep_name) {
                problems.push(format!(
                    "tpp-task depends on {dep_name}: the task layer must stay free of geometry"
                ));
            }
        }
    }
    problems
}

#[test]
fn crates_respect_the_ladder() {
    let problems = ladder_violations(&metadata());
    assert!(
        problems.is_empty(),
        "the crate ladder is broken:\n{}",
        problems.join("\n")
    );
}

#[test]
fn ladder_check_catches_a_violation() {
    // The checker itself must be able to fail: feed it a fabricated edge that breaks the ladder.
    let fake = serde_json::json!({
        "packages": [
            {"name": "tpp-geom", "dependencies": [{"name": "tpp-trrt", "kind": null}]},
            {"name": "tpp-task", "dependencies": [{"name": "tpp-geom", "kind": null}]},
            {"name": "tpp-trrt", "dependencies": [{"name": "tpp-supervisor", "kind": "dev"}]}
        ]
    });
    let problems = ladder_violations(&fake);
    assert_eq!(problems.len(), 2, "{problems:?}");
    assert!(problems[0].contains("tpp-geom depends on tpp-trrt"));
    assert!(problems.iter().any(|p| p.contains("free of geometry")));
}

#[test]
fn one_version_of_each_math_crate() {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_owned());
    let out = Command::new(cargo)
        .args(["tree", "--workspace", "-d", "--depth", "0", "--offline", "-e", "normal"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cargo tree runs");
    assert!(
        out.status.success(),
        "cargo tree failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    for name in ["nalgebra", "parry2d-f64", "rstar", "simba"] {
        let dups: Vec<&str> = text.lines().filter(|l| l.starts_with(&format!("{name} v"))).collect();
        assert!(dups.is_empty(), "two versions of {name} in the tree: {dups:?}");
    }
}
