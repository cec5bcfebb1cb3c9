//! `simulate --mcap`: the file read back with the `mcap` crate's reader and with the Python `mcap` package
//! (`scripts/check-mcap.py`): channels, Foxglove schema names, message counts against the trace, log times
//! in simulated nanoseconds and never going back.

mod views_support;

use std::collections::BTreeMap;
use std::process::Command;

use views_support::{executed, run, s};

/// Every channel has its JSON schema, named after the Foxglove type its topic carries.
fn check_channels(bytes: &[u8]) {
    let summary = mcap::Summary::read(bytes).unwrap().expect("a summary section");
    let mut schemas: BTreeMap<String, String> = BTreeMap::new();
    for channel in summary.channels.values() {
        let schema = channel.schema.as_ref().expect("every channel has a schema");
        assert_eq!(schema.encoding, "jsonschema");
        assert_eq!(channel.message_encoding, "json");
        let text: serde_json::Value = serde_json::from_slice(&schema.data).expect("the schema is JSON");
        assert_eq!(text["title"], schema.name.as_str());
        schemas.insert(channel.topic.clone(), schema.name.clone());
    }
    let expected: BTreeMap<String, String> = [
        ("/robot", "foxglove.PoseInFrame"),
        ("/scan", "foxglove.LaserScan"),
        ("/map", "foxglove.SceneUpdate"),
        ("/plan", "foxglove.SceneUpdate"),
        ("/events", "foxglove.Log"),
    ]
    .into_iter()
    .map(|(a, b)| (a.to_string(), b.to_string()))
    .collect();
    assert_eq!(schemas, expected);
}

#[test]
fn the_mcap_crate_reads_back_every_channel_and_message() {
    let run = run();
    let bytes = std::fs::read(&run.mcap).unwrap();
    check_channels(&bytes);

    let path = executed(&run.trace);
    let events = run.trace["events"].as_array().unwrap();
    let mut counts: BTreeMap<String, usize> = BTreeMap::new();
    let mut last = 0u64;
    let mut robot = Vec::new();
    let mut logs = Vec::new();
    for message in mcap::MessageStream::new(&bytes).unwrap() {
        let message = message.unwrap();
        assert!(
            message.log_time >= last,
            "log time goes back on {}",
            message.channel.topic
        );
        last = message.log_time;
        assert_eq!(message.publish_time, message.log_time);
        *counts.entry(message.channel.topic.clone()).or_default() += 1;
        let body: serde_json::Value = serde_json::from_slice(&message.data).unwrap();
        match message.channel.topic.as_str() {
            "/robot" => robot.push((message.log_time, body)),
            "/events" => logs.push((message.log_time, body)),
            "/scan" => {
                let ranges = body["ranges"].as_array().unwrap();
                assert_eq!(ranges.len(), 360, "one range per beam");
                assert!(body["end_angle"].as_f64().unwrap() > body["start_angle"].as_f64().unwrap());
            }
            topic => {
                let entities = body["entities"].as_array().unwrap();
                let deletions = body["deletions"].as_array().unwrap();
                assert!(
                    !entities.is_empty() || !deletions.is_empty(),
                    "an empty update on {topic}"
                );
                for e in entities {
                    assert_eq!(e["frame_id"], "map");
                    assert!(e["id"].as_str().is_some_and(|id| !id.is_empty()));
                }
            }
        }
    }
    assert_eq!(counts["/robot"], path.len());
    assert_eq!(counts["/events"], events.len());
    assert!(
        counts["/scan"] >= 10 && counts["/map"] >= 2 && counts["/plan"] >= 2,
        "{counts:?}"
    );
    for ((ns, body), p) in robot.iter().zip(&path) {
        assert_eq!(*ns, (p[0] * 1e9).round() as u64);
        assert_eq!(body["frame_id"], "map");
        assert_eq!(body["pose"]["position"]["x"].as_f64().unwrap(), p[1]);
        assert_eq!(body["pose"]["position"]["y"].as_f64().unwrap(), p[2]);
        let q = &body["pose"]["orientation"];
        let norm: f64 = ["x", "y", "z", "w"]
            .iter()
            .map(|k| q[k].as_f64().unwrap().powi(2))
            .sum();
        assert!((norm - 1.0).abs() < 1e-9, "unit quaternion");
    }
    for ((ns, body), e) in logs.iter().zip(events) {
        assert_eq!(*ns, (e["t"].as_f64().unwrap() * 1e9).round() as u64);
        assert!(body["message"]
            .as_str()
            .unwrap()
            .starts_with(e["kind"].as_str().unwrap()));
    }
    assert_eq!(
        last,
        (path.last().unwrap()[0] * 1e9).round() as u64,
        "the file ends with the run"
    );
}

#[test]
fn the_python_mcap_package_reads_it_too() {
    let run = run();
    let script = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scripts/check-mcap.py");
    let trace = run.dir.path().join("run.json");
    let out = Command::new("python3")
        .arg(&script)
        .arg(s(&run.mcap))
        .arg(s(&trace))
        .output()
        .unwrap_or_else(|e| {
            panic!(
                "this test needs python3 with the `mcap` package (requirements-test.txt) and python3 did not run: {e}"
            )
        });
    let err = String::from_utf8_lossy(&out.stderr);
    assert_ne!(
        out.status.code(),
        Some(2),
        "python3 lacks the `mcap` package: pip install -r requirements-test.txt ({err})"
    );
    assert!(out.status.success(), "check-mcap.py: {err}");
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(text.lines().count(), 5, "one line per channel: {text}");
}
