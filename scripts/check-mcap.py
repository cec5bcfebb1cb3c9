#!/usr/bin/env python3
"""Reads a `da-tpp simulate --mcap` file with the `mcap` package and checks it against the run's trace.

Usage: check-mcap.py RUN.mcap TRACE.json

Checks (CONTRACTS.md section 7): the five channels /robot, /scan, /map, /plan, /events with their Foxglove
schema names and the json message encoding; one /robot message per executed_path point and one /events
message per trace event; log times non-decreasing, in nanoseconds of simulated time; /robot positions equal
the trace's points. Prints one line per channel; exit 0 when all hold, 1 with the reason otherwise, 2 when the
`mcap` package is missing.
"""

import json
import sys

try:
    from mcap.reader import make_reader
except ImportError:
    print("check-mcap.py needs the Python package `mcap` (pip install -r requirements-test.txt)", file=sys.stderr)
    sys.exit(2)

SCHEMAS = {
    "/robot": "foxglove.PoseInFrame",
    "/scan": "foxglove.LaserScan",
    "/map": "foxglove.SceneUpdate",
    "/plan": "foxglove.SceneUpdate",
    "/events": "foxglove.Log",
}


def fail(message):
    print(f"check-mcap.py: {message}", file=sys.stderr)
    sys.exit(1)


def main(mcap_path, trace_path):
    with open(trace_path) as f:
        trace = json.load(f)
    counts = {topic: 0 for topic in SCHEMAS}
    robot = []
    last_time = -1
    with open(mcap_path, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        topics = {c.topic: c for c in summary.channels.values()}
        if set(topics) != set(SCHEMAS):
            fail(f"channels {sorted(topics)}, expected {sorted(SCHEMAS)}")
        for topic, channel in topics.items():
            schema = summary.schemas[channel.schema_id]
            if schema.name != SCHEMAS[topic] or schema.encoding != "jsonschema":
                fail(f"{topic} has schema {schema.name} ({schema.encoding}), expected {SCHEMAS[topic]}")
            if channel.message_encoding != "json":
                fail(f"{topic} messages are {channel.message_encoding}, expected json")
        for schema, channel, message in reader.iter_messages(log_time_order=False):
            if message.log_time < last_time:
                fail(f"log time goes back at {channel.topic}: {message.log_time} < {last_time}")
            last_time = message.log_time
            counts[channel.topic] += 1
            body = json.loads(message.data)
            if channel.topic == "/robot":
                p = body["pose"]["position"]
                robot.append((message.log_time, p["x"], p["y"]))
    path = trace["executed_path"]
    if counts["/robot"] != len(path):
        fail(f"/robot has {counts['/robot']} messages, the trace {len(path)} points")
    if counts["/events"] != len(trace["events"]):
        fail(f"/events has {counts['/events']} messages, the trace {len(trace['events'])} events")
    for name in ("/scan", "/map", "/plan"):
        if counts[name] == 0:
            fail(f"{name} has no message")
    for (t_ns, x, y), (t, px, py) in zip(robot, path):
        if t_ns != round(t * 1e9) or abs(x - px) > 1e-9 or abs(y - py) > 1e-9:
            fail(f"/robot message at {t_ns} ns ({x}, {y}) differs from the trace point [{t}, {px}, {py}]")
    for topic in SCHEMAS:
        print(f"{topic}: {counts[topic]} messages, {SCHEMAS[topic]}")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        sys.exit(2)
    main(sys.argv[1], sys.argv[2])
