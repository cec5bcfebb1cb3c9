//! The Foxglove schemas the MCAP file uses, as JSON Schema (encoding `jsonschema`, messages `json`): the
//! fields of `foxglove.PoseInFrame`, `foxglove.LaserScan`, `foxglove.SceneUpdate` and `foxglove.Log` that
//! the writer fills. Foxglove picks its panels by the schema name; the schema text documents the fields.

use serde_json::{json, Value};

fn time() -> Value {
    json!({"type": "object", "properties": {
        "sec": {"type": "integer", "minimum": 0},
        "nsec": {"type": "integer", "minimum": 0, "maximum": 999_999_999}
    }})
}

fn vector3() -> Value {
    json!({"type": "object", "properties": {
        "x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}
    }})
}

fn pose() -> Value {
    json!({"type": "object", "properties": {
        "position": vector3(),
        "orientation": {"type": "object", "properties": {
            "x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}, "w": {"type": "number"}
        }}
    }})
}

fn color() -> Value {
    json!({"type": "object", "properties": {
        "r": {"type": "number"}, "g": {"type": "number"}, "b": {"type": "number"}, "a": {"type": "number"}
    }})
}

fn array_of(items: Value) -> Value {
    json!({"type": "array", "items": items})
}

/// `foxglove.PoseInFrame`.
pub fn pose_in_frame() -> Value {
    json!({"title": "foxglove.PoseInFrame", "type": "object", "properties": {
        "timestamp": time(), "frame_id": {"type": "string"}, "pose": pose()
    }})
}

/// `foxglove.LaserScan`.
pub fn laser_scan() -> Value {
    json!({"title": "foxglove.LaserScan", "type": "object", "properties": {
        "timestamp": time(), "frame_id": {"type": "string"}, "pose": pose(),
        "start_angle": {"type": "number"}, "end_angle": {"type": "number"},
        "ranges": array_of(json!({"type": "number"})),
        "intensities": array_of(json!({"type": "number"}))
    }})
}

/// `foxglove.Log`.
pub fn log() -> Value {
    json!({"title": "foxglove.Log", "type": "object", "properties": {
        "timestamp": time(),
        "level": {"type": "integer", "description": "1 debug, 2 info, 3 warning, 4 error, 5 fatal"},
        "message": {"type": "string"}, "name": {"type": "string"},
        "file": {"type": "string"}, "line": {"type": "integer", "minimum": 0}
    }})
}

/// `foxglove.SceneUpdate` with the primitives the writer uses (cubes, cylinders, lines).
pub fn scene_update() -> Value {
    let cube = json!({"type": "object", "properties": {"pose": pose(), "size": vector3(), "color": color()}});
    let cylinder = json!({"type": "object", "properties": {
        "pose": pose(), "size": vector3(), "bottom_scale": {"type": "number"},
        "top_scale": {"type": "number"}, "color": color()
    }});
    let line = json!({"type": "object", "properties": {
        "type": {"type": "integer", "description": "0 line strip, 1 line loop, 2 line list"},
        "pose": pose(), "thickness": {"type": "number"}, "scale_invariant": {"type": "boolean"},
        "points": array_of(vector3()), "color": color(), "colors": array_of(color()),
        "indices": array_of(json!({"type": "integer"}))
    }});
    let entity = json!({"type": "object", "properties": {
        "timestamp": time(), "frame_id": {"type": "string"}, "id": {"type": "string"},
        "lifetime": time(), "frame_locked": {"type": "boolean"},
        "metadata": array_of(json!({"type": "object"})),
        "arrows": array_of(json!({"type": "object"})), "cubes": array_of(cube),
        "spheres": array_of(json!({"type": "object"})), "cylinders": array_of(cylinder),
        "lines": array_of(line), "triangles": array_of(json!({"type": "object"})),
        "texts": array_of(json!({"type": "object"})), "models": array_of(json!({"type": "object"}))
    }});
    let deletion = json!({"type": "object", "properties": {
        "timestamp": time(), "type": {"type": "integer"}, "id": {"type": "string"}
    }});
    json!({"title": "foxglove.SceneUpdate", "type": "object", "properties": {
        "deletions": array_of(deletion), "entities": array_of(entity)
    }})
}
