#!/usr/bin/env python3
"""Writes the CDR bytes that the `rosbags` package (an independent ROS 2 codec, pure Python) produces for
the messages of crates/tpp-supervisor/src/ros2/msgs_tests.rs, with the same values, as JSON
{type: hex of the payload after the 4-byte encapsulation header}. The Rust unit tests compare their own
encoding with these bytes and decode them. Regenerate with:

    python3 scripts/ros2-cdr-fixtures.py > crates/tpp-supervisor/src/ros2/testdata/rosbags-cdr.json
"""
import json

import numpy as np
from rosbags.typesys import Stores, get_typestore

ts = get_typestore(Stores.ROS2_JAZZY)
T = ts.types


def time(sec, nsec):
    return T["builtin_interfaces/msg/Time"](sec=sec, nanosec=nsec)


def header(sec, nsec, frame):
    return T["std_msgs/msg/Header"](stamp=time(sec, nsec), frame_id=frame)


def pose(x, y, z, qx, qy, qz, qw):
    return T["geometry_msgs/msg/Pose"](
        position=T["geometry_msgs/msg/Point"](x=x, y=y, z=z),
        orientation=T["geometry_msgs/msg/Quaternion"](x=qx, y=qy, z=qz, w=qw),
    )


def vec3(x, y, z):
    return T["geometry_msgs/msg/Vector3"](x=x, y=y, z=z)


def twist(v, w):
    return T["geometry_msgs/msg/Twist"](linear=vec3(v, 0.0, 0.0), angular=vec3(0.0, 0.0, w))


COV = np.array([0.01 * k for k in range(36)], dtype=np.float64)

msgs = {
    "sensor_msgs/msg/LaserScan": T["sensor_msgs/msg/LaserScan"](
        header=header(12, 500000000, "base_scan"),
        angle_min=-1.5, angle_max=1.5, angle_increment=0.75, time_increment=0.0, scan_time=0.1,
        range_min=0.05, range_max=30.0,
        ranges=np.array([1.0, 2.5, float("inf"), 0.25, 30.5], dtype=np.float32),
        intensities=np.array([], dtype=np.float32),
    ),
    "nav_msgs/msg/Odometry": T["nav_msgs/msg/Odometry"](
        header=header(3, 7, "map"), child_frame_id="base_link",
        pose=T["geometry_msgs/msg/PoseWithCovariance"](pose=pose(1.5, -2.0, 0.0, 0.0, 0.0, 0.6, 0.8), covariance=COV),
        twist=T["geometry_msgs/msg/TwistWithCovariance"](twist=twist(0.4, -0.2), covariance=COV),
    ),
    "nav_msgs/msg/OccupancyGrid": T["nav_msgs/msg/OccupancyGrid"](
        header=header(1, 0, "map"),
        info=T["nav_msgs/msg/MapMetaData"](map_load_time=time(1, 2), resolution=0.1, width=3, height=2,
                                           origin=pose(-1.0, -2.0, 0.0, 0.0, 0.0, 0.0, 1.0)),
        data=np.array([0, 100, -1, 0, 0, 100], dtype=np.int8),
    ),
    "geometry_msgs/msg/PoseWithCovarianceStamped": T["geometry_msgs/msg/PoseWithCovarianceStamped"](
        header=header(5, 250, "map"),
        pose=T["geometry_msgs/msg/PoseWithCovariance"](pose=pose(4.0, 5.0, 0.0, 0.0, 0.0, 0.0, 1.0), covariance=COV),
    ),
    "geometry_msgs/msg/Twist": twist(0.75, 0.5),
    "geometry_msgs/msg/TwistStamped": T["geometry_msgs/msg/TwistStamped"](
        header=header(9, 1, "base_link"), twist=twist(-0.1, 1.25)),
    "nav_msgs/msg/Path": T["nav_msgs/msg/Path"](
        header=header(2, 0, "map"),
        poses=[T["geometry_msgs/msg/PoseStamped"](header=header(2, 0, "map"), pose=pose(float(k), 2.0 * k, 0.0, 0.0, 0.0, 0.0, 1.0))
               for k in range(3)],
    ),
    "std_msgs/msg/String": T["std_msgs/msg/String"](data='{"kind":"safety_stop","t":1.5}'),
    "rosgraph_msgs/msg/Clock": T["rosgraph_msgs/msg/Clock"](clock=time(42, 999999999)),
}

out = {}
for name, msg in msgs.items():
    raw = bytes(ts.serialize_cdr(msg, name))
    assert raw[:4] == b"\x00\x01\x00\x00", name  # CDR little-endian encapsulation
    out[name] = raw[4:].hex()
print(json.dumps(out, indent=1, sort_keys=True))
