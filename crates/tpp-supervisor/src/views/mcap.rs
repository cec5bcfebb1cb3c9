//! `simulate --mcap FILE`: the run as an MCAP file Foxglove opens with no setup (`CONTRACTS.md` section 7).
//!
//! Written with the `mcap` crate; every channel uses a Foxglove schema (see [`super::schemas`]) in JSON
//! Schema encoding with JSON messages, all in frame `map` (the world's metres, z up). Log and publish time
//! are the simulated time in nanoseconds; messages are written in log-time order.
//!
//! | topic | schema | messages |
//! |---|---|---|
//! | `/robot` | `foxglove.PoseInFrame` | one per `executed_path` point, heading along the motion |
//! | `/scan` | `foxglove.LaserScan` | one per scan; a beam that hit nothing has range 0 |
//! | `/map` | `foxglove.SceneUpdate` | entity `known` at t = 0 (the known obstacles, occupancy maps included), then at every map change one update: an entity per obstacle the laser added (`obstacle/I`) and per sensed cell (`cell/...`), deletions for cells cleared |
//! | `/plan` | `foxglove.SceneUpdate` | entity `plan`, the path being followed, at every change |
//! | `/events` | `foxglove.Log` | one per trace event: the kind, then the event's JSON |

use std::collections::BTreeMap;
use std::io::Cursor;

use serde_json::{json, Value};
use tpp_geom::{Point, Real, Shape};

use super::{schemas, Replay};

/// The topics, in the order their channels are added.
pub const TOPICS: [&str; 5] = ["/robot", "/scan", "/map", "/plan", "/events"];

/// Simulated seconds to nanoseconds of log time.
pub fn log_time_ns(t: Real) -> u64 {
    (t.max(0.0) * 1e9).round() as u64
}

/// The MCAP bytes of a replay.
///
/// # Errors
/// The `mcap` crate's error, which an in-memory buffer never raises in practice.
pub fn mcap_bytes(replay: &Replay<'_>) -> Result<Vec<u8>, ::mcap::McapError> {
    let mut messages = Vec::new();
    robot_messages(replay, &mut messages);
    scan_messages(replay, &mut messages);
    map_messages(replay, &mut messages);
    plan_messages(replay, &mut messages);
    event_messages(replay, &mut messages);
    // Stable: messages of one time keep their channel's order.
    messages.sort_by_key(|m| m.time);
    let options = ::mcap::WriteOptions::new()
        .compression(None)
        .profile("")
        .library(concat!("da-tpp ", env!("CARGO_PKG_VERSION")));
    let mut writer = options.create(Cursor::new(Vec::new()))?;
    let defs = [
        ("foxglove.PoseInFrame", schemas::pose_in_frame()),
        ("foxglove.LaserScan", schemas::laser_scan()),
        ("foxglove.SceneUpdate", schemas::scene_update()),
        ("foxglove.SceneUpdate", schemas::scene_update()),
        ("foxglove.Log", schemas::log()),
    ];
    let mut channels = [0u16; 5];
    for (k, (name, schema)) in defs.iter().enumerate() {
        let text = serde_json::to_vec(schema).unwrap_or_default();
        let schema_id = writer.add_schema(name, "jsonschema", &text)?;
        channels[k] = writer.add_channel(schema_id, TOPICS[k], "json", &BTreeMap::new())?;
    }
    let mut sequence = [0u32; 5];
    for m in &messages {
        sequence[m.topic] += 1;
        let header = ::mcap::records::MessageHeader {
            channel_id: channels[m.topic],
            sequence: sequence[m.topic],
            log_time: m.time,
            publish_time: m.time,
        };
        writer.write_to_known_channel(&header, &m.data)?;
    }
    writer.finish()?;
    Ok(writer.into_inner().into_inner())
}

/// One message before writing: topic index into [`TOPICS`], log time, JSON bytes.
struct Out {
    topic: usize,
    time: u64,
    data: Vec<u8>,
}

fn push(out: &mut Vec<Out>, topic: usize, t: Real, value: &Value) {
    out.push(Out {
        topic,
        time: log_time_ns(t),
        data: serde_json::to_vec(value).unwrap_or_default(),
    });
}

fn stamp(t: Real) -> Value {
    let ns = log_time_ns(t);
    json!({"sec": ns / 1_000_000_000, "nsec": ns % 1_000_000_000})
}

fn pose(x: Real, y: Real, yaw: Real) -> Value {
    json!({"position": {"x": x, "y": y, "z": 0.0},
           "orientation": {"x": 0.0, "y": 0.0, "z": (yaw / 2.0).sin(), "w": (yaw / 2.0).cos()}})
}

fn robot_messages(replay: &Replay<'_>, out: &mut Vec<Out>) {
    let path = &replay.trace.executed_path;
    let mut yaw = 0.0;
    for (k, p) in path.iter().enumerate() {
        // Heading: towards the next point that differs (a standing robot keeps its heading).
        if let Some(q) = path[k + 1..].iter().find(|q| q[1] != p[1] || q[2] != p[2]) {
            yaw = (q[2] - p[2]).atan2(q[1] - p[1]);
        }
        let msg = json!({"timestamp": stamp(p[0]), "frame_id": "map", "pose": pose(p[1], p[2], yaw)});
        push(out, 0, p[0], &msg);
    }
}

fn scan_messages(replay: &Replay<'_>, out: &mut Vec<Out>) {
    for s in &replay.scans {
        let n = s.ranges.len().max(1) as Real;
        // Millimetres are plenty; no hit becomes 0 (JSON has no infinity).
        let ranges: Vec<Value> = s
            .ranges
            .iter()
            .map(|&r| {
                if r.is_finite() {
                    json!((f64::from(r) * 1000.0).round() / 1000.0)
                } else {
                    json!(0)
                }
            })
            .collect();
        let msg = json!({
            "timestamp": stamp(s.t), "frame_id": "map", "pose": pose(s.origin.x, s.origin.y, 0.0),
            "start_angle": s.angle_min, "end_angle": s.angle_min + s.angle_increment * (n - 1.0),
            "ranges": ranges, "intensities": []
        });
        push(out, 1, s.t, &msg);
    }
}

fn rgba(r: f64, g: f64, b: f64, a: f64) -> Value {
    json!({"r": r, "g": g, "b": b, "a": a})
}

fn point3(p: Point) -> Value {
    json!({"x": p.x, "y": p.y, "z": 0.0})
}

/// Cubes, cylinders and outlines drawing `shapes` in `color`.
fn shapes_entity(t: Real, id: &str, shapes: &[&Shape], cells: &[super::Rect], color: &Value) -> Value {
    let (mut cubes, mut cylinders, mut lines) = (Vec::new(), Vec::new(), Vec::new());
    let mut cube = |min: Point, max: Point| {
        let c = tpp_geom::point((min.x + max.x) / 2.0, (min.y + max.y) / 2.0);
        cubes.push(json!({"pose": pose(c.x, c.y, 0.0),
            "size": {"x": max.x - min.x, "y": max.y - min.y, "z": 0.5}, "color": color}));
    };
    for cell in cells {
        cube(cell.min, cell.max);
    }
    for shape in shapes {
        match shape {
            Shape::Rect { min, max } => cube(*min, *max),
            Shape::Circle { center, radius } => cylinders.push(json!({
                "pose": pose(center.x, center.y, 0.0), "size": {"x": 2.0 * radius, "y": 2.0 * radius, "z": 0.5},
                "bottom_scale": 1.0, "top_scale": 1.0, "color": color})),
            Shape::Polygon { points } => lines.push(json!({
                "type": 1, "pose": pose(0.0, 0.0, 0.0), "thickness": 0.1, "scale_invariant": false,
                "points": points.iter().map(|&p| point3(p)).collect::<Vec<_>>(), "color": color,
                "colors": [], "indices": []})),
        }
    }
    entity(t, id, cubes, cylinders, lines)
}

fn entity(t: Real, id: &str, cubes: Vec<Value>, cylinders: Vec<Value>, lines: Vec<Value>) -> Value {
    json!({"timestamp": stamp(t), "frame_id": "map", "id": id, "lifetime": {"sec": 0, "nsec": 0},
        "frame_locked": false, "metadata": [], "arrows": [], "cubes": cubes, "spheres": [],
        "cylinders": cylinders, "lines": lines, "triangles": [], "texts": [], "models": []})
}

fn map_messages(replay: &Replay<'_>, out: &mut Vec<Out>) {
    let world = replay.world;
    let known: Vec<&Shape> = world.known_obstacles().map(|o| &o.shape).collect();
    let grey = rgba(0.62, 0.62, 0.62, 1.0);
    let start = json!({"deletions": [], "entities": [shapes_entity(0.0, "known", &known, &[], &grey)]});
    push(out, 2, 0.0, &start);
    let blue = rgba(0.13, 0.59, 0.95, 0.8);
    // One update per change, holding only the change: new obstacles and cells as entities of their own,
    // removed cells as deletions of theirs, so the file grows with the changes, not with the map.
    let cell_id = |r: &super::Rect| format!("cell/{:.3}/{:.3}/{:.3}/{:.3}", r.min.x, r.min.y, r.max.x, r.max.y);
    for change in &replay.map_changes {
        let deletions: Vec<Value> = change
            .removed
            .iter()
            .map(|r| json!({"timestamp": stamp(change.t), "type": 0, "id": cell_id(r)}))
            .collect();
        let mut entities: Vec<Value> = change
            .obstacles
            .iter()
            .filter_map(|&i| world.obstacles.get(i).map(|o| (i, &o.shape)))
            .map(|(i, shape)| shapes_entity(change.t, &format!("obstacle/{i}"), &[shape], &[], &blue))
            .collect();
        entities.extend(
            change
                .added
                .iter()
                .map(|r| shapes_entity(change.t, &cell_id(r), &[], std::slice::from_ref(r), &blue)),
        );
        push(out, 2, change.t, &json!({"deletions": deletions, "entities": entities}));
    }
}

fn plan_messages(replay: &Replay<'_>, out: &mut Vec<Out>) {
    for plan in &replay.plans {
        let line = json!({"type": 0, "pose": pose(0.0, 0.0, 0.0), "thickness": 0.15, "scale_invariant": false,
            "points": plan.path.iter().map(|&p| point3(p)).collect::<Vec<_>>(),
            "color": rgba(0.3, 0.69, 0.31, 1.0), "colors": [], "indices": []});
        let msg = json!({"deletions": [], "entities": [entity(plan.t, "plan", vec![], vec![], vec![line])]});
        push(out, 3, plan.t, &msg);
    }
}

fn event_messages(replay: &Replay<'_>, out: &mut Vec<Out>) {
    for e in &replay.trace.events {
        let figures = serde_json::to_string(e).unwrap_or_default();
        let kind = serde_json::to_value(e.kind).unwrap_or_default();
        let kind = kind.as_str().unwrap_or("event");
        let msg = json!({"timestamp": stamp(e.t), "level": 2, "message": format!("{kind} {figures}"),
            "name": "da-tpp", "file": "", "line": 0});
        push(out, 4, e.t, &msg);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::trace::{Event, EventKind, Trace};
    use crate::views::{MapChange, PlanChange, Rect};
    use tpp_geom::point;

    fn trace() -> Trace {
        Trace {
            world: "w".into(),
            seed: 1,
            task_planner: "native".into(),
            task_planner_note: None,
            completed: true,
            goal_reached: true,
            collisions: 0,
            executed_cost: 1.0,
            executed_length: 1.0,
            mission_duration: 2.0,
            stopped_s: 0.0,
            tasks_done: 0,
            tasks_total: 0,
            unreachable: vec![],
            end_reason: None,
            interrupted: None,
            iterations: 0,
            wall_time_s: 0.0,
            executed_path: vec![vec![0.0, 1.0, 1.0], vec![1.0, 2.0, 1.0], vec![2.0, 2.0, 2.0]],
            events: vec![
                Event::new(0.0, EventKind::InitialPlan),
                Event::new(2.0, EventKind::GoalReached),
            ],
        }
    }

    #[test]
    fn map_changes_add_and_delete_cells_by_id_and_times_never_go_back() {
        let world = tpp_geom::parse_world(
            "[bounds]\nmin = [0.0, 0.0]\nmax = [10.0, 10.0]\n[[landmarks]]\nname = \"a\"\nat = [1.0, 1.0]\n\
             [mission]\nstart = \"a\"\n",
            std::path::Path::new("w.toml"),
        )
        .unwrap();
        let trace = trace();
        let cell = Rect {
            min: point(5.0, 5.0),
            max: point(5.25, 5.25),
        };
        let replay = Replay {
            world: &world,
            trace: &trace,
            scans: vec![],
            map_changes: vec![
                MapChange {
                    t: 0.5,
                    added: vec![cell],
                    ..MapChange::default()
                },
                MapChange {
                    t: 1.5,
                    removed: vec![cell],
                    ..MapChange::default()
                },
            ],
            plans: vec![PlanChange {
                t: 0.0,
                path: vec![point(1.0, 1.0), point(2.0, 2.0)],
            }],
        };
        let mut out = Vec::new();
        map_messages(&replay, &mut out);
        assert_eq!(out.len(), 3);
        let added: Value = serde_json::from_slice(&out[1].data).unwrap();
        let removed: Value = serde_json::from_slice(&out[2].data).unwrap();
        let id = added["entities"][0]["id"].as_str().unwrap();
        assert_eq!(id, "cell/5.000/5.000/5.250/5.250");
        assert_eq!(added["entities"][0]["cubes"][0]["size"]["x"], 0.25);
        assert_eq!(removed["deletions"][0]["id"], id);
        assert_eq!(out[2].time, 1_500_000_000);
        let bytes = mcap_bytes(&replay).unwrap();
        let times: Vec<u64> = ::mcap::MessageStream::new(&bytes)
            .unwrap()
            .map(|m| m.unwrap().log_time)
            .collect();
        assert_eq!(times.len(), 3 + 3 + 1 + 2);
        assert!(times.windows(2).all(|w| w[0] <= w[1]));
    }
}
