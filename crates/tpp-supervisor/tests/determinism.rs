//! Same world, flags and seed, same JSON bytes, time fields aside (`CONTRACTS.md` section 2): for
//! `da-tpp plan --json` and for the trace of `da-tpp simulate`. A different seed gives a different run.

mod common;

use common::{da_tpp, fixture, strip_time_fields};
use serde_json::Value;

fn plan_json(world: &str, seed: &str) -> Value {
    let path = fixture(world);
    let out = da_tpp(&[
        "plan",
        path.to_str().unwrap(),
        "--iterations",
        "20000",
        "--seed",
        seed,
        "--json",
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "stderr {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut v: Value = serde_json::from_slice(&out.stdout).unwrap();
    strip_time_fields(&mut v);
    v
}

fn trace_json(world: &str, seed: &str) -> Value {
    let dir = tempfile::tempdir().unwrap();
    let trace = dir.path().join("trace.json");
    let path = fixture(world);
    let out = da_tpp(&[
        "simulate",
        path.to_str().unwrap(),
        "--iterations",
        "20000",
        "--iterations-per-second",
        "100",
        "--seed",
        seed,
        "--trace",
        trace.to_str().unwrap(),
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "stderr {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut v: Value = serde_json::from_str(&std::fs::read_to_string(&trace).unwrap()).unwrap();
    strip_time_fields(&mut v);
    v
}

#[test]
fn plan_json_is_the_same_for_the_same_seed() {
    let a = plan_json("cluttered-50.toml", "7");
    let b = plan_json("cluttered-50.toml", "7");
    assert_eq!(serde_json::to_string(&a).unwrap(), serde_json::to_string(&b).unwrap());
    assert_eq!(a["seed"], 7);
    let c = plan_json("cluttered-50.toml", "8");
    assert_ne!(a["steps"], c["steps"], "another seed grows other trees");
}

#[test]
fn trace_is_the_same_for_the_same_seed() {
    let a = trace_json("warehouse.toml", "5");
    let b = trace_json("warehouse.toml", "5");
    assert_eq!(serde_json::to_string(&a).unwrap(), serde_json::to_string(&b).unwrap());
    assert!(a["events"]
        .as_array()
        .unwrap()
        .iter()
        .all(|e| e.get("latency_s").is_none()));
}

#[test]
fn time_fields_are_the_only_ones_stripped() {
    let mut v = serde_json::json!({"planning_time_s": 1.0, "t": 2.0, "events": [{"latency_s": 0.1, "t": 3.0}], "wall_time_s": 4.0});
    strip_time_fields(&mut v);
    assert_eq!(v, serde_json::json!({"t": 2.0, "events": [{"t": 3.0}]}));
}
