#!/usr/bin/env python3
"""An independent ROS 2 peer for the interop tests of the `ros2` feature (tests/ros2_interop.rs).

It is Eclipse Cyclone DDS (the `cyclonedds` Python binding, the DDS of ROS 2's rmw_cyclonedds_cpp) with the
ROS 2 message types declared from their .msg definitions under their DDS names
(`sensor_msgs::msg::dds_::LaserScan_` on `rt/scan`, ...) and ROS 2's QoS profiles. It plays a robot in a
10 m x 6 m room with one 1 m x 2 m box, [4.5, 2] - [5.5, 4], standing at (2, 3) facing 0.5 rad:
  - /map (nav_msgs/OccupancyGrid, reliable, transient local) once, 0.1 m cells;
  - /odom (nav_msgs/Odometry, frame map) at 50 Hz;
  - /scan (sensor_msgs/LaserScan, best effort, volatile, depth 5) at 10 Hz, 360 beams, stamped with the
    wall clock, angle_min = -pi in the laser frame; silent from --silence-from to --silence-until seconds;
  - one malformed LaserScan (a header alone) at 1 s.
It listens to /cmd_vel (geometry_msgs/Twist, or TwistStamped with --stamped), /plan (nav_msgs/Path),
/da_tpp/events (std_msgs/String) and /da_tpp/sensed (OccupancyGrid, transient local), and prints one JSON
object on stdout at the end: what it received, decoded, with receipt times on the wall clock.

With --drive it plays the other side instead: a ROS 2 client of `da-tpp sim-robot --ros2` (see drive()).
"""
import argparse
import json
import math
import time
from dataclasses import dataclass

from cyclonedds.core import Policy, Qos
from cyclonedds.domain import DomainParticipant
from cyclonedds.idl import IdlStruct
from cyclonedds.idl.types import array, float32, float64, int8, int32, sequence, uint32
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader, InvalidSample
from cyclonedds.topic import Topic
from cyclonedds.util import duration


@dataclass
class Time(IdlStruct, typename="builtin_interfaces::msg::dds_::Time_"):
    sec: int32
    nanosec: uint32


@dataclass
class Header(IdlStruct, typename="std_msgs::msg::dds_::Header_"):
    stamp: Time
    frame_id: str


@dataclass
class Point(IdlStruct, typename="geometry_msgs::msg::dds_::Point_"):
    x: float64
    y: float64
    z: float64


@dataclass
class Quaternion(IdlStruct, typename="geometry_msgs::msg::dds_::Quaternion_"):
    x: float64
    y: float64
    z: float64
    w: float64


@dataclass
class Pose(IdlStruct, typename="geometry_msgs::msg::dds_::Pose_"):
    position: Point
    orientation: Quaternion


@dataclass
class PoseWithCovariance(IdlStruct, typename="geometry_msgs::msg::dds_::PoseWithCovariance_"):
    pose: Pose
    covariance: array[float64, 36]


@dataclass
class Vector3(IdlStruct, typename="geometry_msgs::msg::dds_::Vector3_"):
    x: float64
    y: float64
    z: float64


@dataclass
class Twist(IdlStruct, typename="geometry_msgs::msg::dds_::Twist_"):
    linear: Vector3
    angular: Vector3


@dataclass
class TwistStamped(IdlStruct, typename="geometry_msgs::msg::dds_::TwistStamped_"):
    header: Header
    twist: Twist


@dataclass
class TwistWithCovariance(IdlStruct, typename="geometry_msgs::msg::dds_::TwistWithCovariance_"):
    twist: Twist
    covariance: array[float64, 36]


@dataclass
class Odometry(IdlStruct, typename="nav_msgs::msg::dds_::Odometry_"):
    header: Header
    child_frame_id: str
    pose: PoseWithCovariance
    twist: TwistWithCovariance


@dataclass
class LaserScan(IdlStruct, typename="sensor_msgs::msg::dds_::LaserScan_"):
    header: Header
    angle_min: float32
    angle_max: float32
    angle_increment: float32
    time_increment: float32
    scan_time: float32
    range_min: float32
    range_max: float32
    ranges: sequence[float32]
    intensities: sequence[float32]


@dataclass
class BrokenScan(IdlStruct, typename="sensor_msgs::msg::dds_::LaserScan_"):
    header: Header


@dataclass
class MapMetaData(IdlStruct, typename="nav_msgs::msg::dds_::MapMetaData_"):
    map_load_time: Time
    resolution: float32
    width: uint32
    height: uint32
    origin: Pose


@dataclass
class OccupancyGrid(IdlStruct, typename="nav_msgs::msg::dds_::OccupancyGrid_"):
    header: Header
    info: MapMetaData
    data: sequence[int8]


@dataclass
class PoseStamped(IdlStruct, typename="geometry_msgs::msg::dds_::PoseStamped_"):
    header: Header
    pose: Pose


@dataclass
class Path(IdlStruct, typename="nav_msgs::msg::dds_::Path_"):
    header: Header
    poses: sequence[PoseStamped]


@dataclass
class String(IdlStruct, typename="std_msgs::msg::dds_::String_"):
    data: str


ROOM = (10.0, 6.0)
BOX = ((4.5, 2.0), (5.5, 4.0))
START = (2.0, 3.0, 0.5)
BEAMS = 360
RANGE = 10.0


def take(reader, n):
    """The data samples among the next `n` (Cyclone also hands out InvalidSample state notifications)."""
    return [m for m in reader.take(n) if not isinstance(m, InvalidSample)]


def stamp(t):
    return Time(sec=int(t), nanosec=int((t - int(t)) * 1e9))


def ray_box(ox, oy, dx, dy, lo, hi):
    """Distance along the ray to the box [lo, hi] from outside (slabs), or None."""
    tmin, tmax = -math.inf, math.inf
    for o, d, a, b in ((ox, dx, lo[0], hi[0]), (oy, dy, lo[1], hi[1])):
        if abs(d) < 1e-12:
            if o < a or o > b:
                return None
            continue
        t1, t2 = (a - o) / d, (b - o) / d
        tmin, tmax = max(tmin, min(t1, t2)), min(tmax, max(t1, t2))
    return tmin if tmax >= tmin and tmin >= 0 else None


def ray_walls(ox, oy, dx, dy):
    ts = []
    for o, d, size in ((ox, dx, ROOM[0]), (oy, dy, ROOM[1])):
        if d > 1e-12:
            ts.append((size - o) / d)
        elif d < -1e-12:
            ts.append(-o / d)
    return min(ts)


def scan(t):
    x, y, h = START
    inc = 2 * math.pi / BEAMS
    ranges = []
    for k in range(BEAMS):
        a = h - math.pi + k * inc
        dx, dy = math.cos(a), math.sin(a)
        r = min(r for r in (ray_box(x, y, dx, dy, *BOX), ray_walls(x, y, dx, dy)) if r is not None)
        ranges.append(r if r <= RANGE else math.inf)
    return LaserScan(header=Header(stamp=stamp(t), frame_id="base_scan"), angle_min=-math.pi,
                     angle_max=-math.pi + (BEAMS - 1) * inc, angle_increment=inc, time_increment=0.0,
                     scan_time=0.1, range_min=0.05, range_max=RANGE, ranges=ranges, intensities=[])


def grid(t):
    res = 0.1
    w, h = int(ROOM[0] / res), int(ROOM[1] / res)
    data = []
    for j in range(h):
        for i in range(w):
            cx, cy = (i + 0.5) * res, (j + 0.5) * res
            inside = BOX[0][0] <= cx <= BOX[1][0] and BOX[0][1] <= cy <= BOX[1][1]
            data.append(100 if inside else 0)
    q = Quaternion(x=0.0, y=0.0, z=0.0, w=1.0)
    info = MapMetaData(map_load_time=stamp(t), resolution=res, width=w, height=h,
                       origin=Pose(position=Point(x=0.0, y=0.0, z=0.0), orientation=q))
    return OccupancyGrid(header=Header(stamp=stamp(t), frame_id="map"), info=info, data=data)


def odom(t):
    x, y, h = START
    q = Quaternion(x=0.0, y=0.0, z=math.sin(h / 2), w=math.cos(h / 2))
    zero = [0.0] * 36
    return Odometry(header=Header(stamp=stamp(t), frame_id="map"), child_frame_id="base_link",
                    pose=PoseWithCovariance(pose=Pose(position=Point(x=x, y=y, z=0.0), orientation=q), covariance=zero),
                    twist=TwistWithCovariance(twist=Twist(linear=Vector3(x=0.0, y=0.0, z=0.0),
                                                          angular=Vector3(x=0.0, y=0.0, z=0.0)), covariance=zero))


def drive(dp, seconds, join_late):
    """The other role: a ROS 2 client of a simulated robot. It subscribes to /scan, /odom and /clock, joins
    /map `join_late` seconds after start (the latched map must still come), drives /cmd_vel at 0.5 m/s for
    1 s from its first odometry and then 0, and reports what it decoded."""
    reliable = Policy.Reliability.Reliable(duration(milliseconds=100))
    default = Qos(reliable, Policy.Durability.Volatile, Policy.History.KeepLast(10))
    sensor = Qos(Policy.Reliability.BestEffort, Policy.Durability.Volatile, Policy.History.KeepLast(5))
    latched = Qos(reliable, Policy.Durability.TransientLocal, Policy.History.KeepLast(1))
    clock_qos = Qos(Policy.Reliability.BestEffort, Policy.History.KeepLast(1))
    r_scan = DataReader(dp, Topic(dp, "rt/scan", LaserScan, qos=sensor), qos=sensor)
    r_odom = DataReader(dp, Topic(dp, "rt/odom", Odometry, qos=default), qos=default)
    r_clock = DataReader(dp, Topic(dp, "rt/clock", Clock, qos=clock_qos), qos=clock_qos)
    w_cmd = DataWriter(dp, Topic(dp, "rt/cmd_vel", Twist, qos=default), qos=default)
    r_map = None
    out = {"scans": 0, "odom": [], "clock": 0.0, "map": None, "first_scan": None}
    t0 = time.time()
    drive_from = None
    while time.time() - t0 < seconds:
        el = time.time() - t0
        if r_map is None and el >= join_late:
            r_map = DataReader(dp, Topic(dp, "rt/map", OccupancyGrid, qos=latched), qos=latched)
        for m in take(r_scan, 16):
            out["scans"] += 1
            if out["first_scan"] is None:
                out["first_scan"] = {"frame": m.header.frame_id, "n": len(m.ranges), "angle_min": m.angle_min,
                                     "angle_increment": m.angle_increment, "range_max": m.range_max,
                                     "ranges": list(m.ranges)}
        for m in take(r_odom, 256):
            p = m.pose.pose
            yaw = 2 * math.atan2(p.orientation.z, p.orientation.w)
            out["odom"].append([m.header.stamp.sec + m.header.stamp.nanosec * 1e-9, p.position.x, p.position.y, yaw,
                                m.header.frame_id, m.child_frame_id])
            # Drive once a scan has come too: the first scan is then one taken standing at the start.
            if drive_from is None and out["first_scan"] is not None:
                drive_from = el
        for m in take(r_clock, 256):
            out["clock"] = max(out["clock"], m.clock.sec + m.clock.nanosec * 1e-9)
        if r_map is not None:
            for m in take(r_map, 1):
                out["map"] = {"width": m.info.width, "height": m.info.height, "resolution": m.info.resolution,
                              "frame": m.header.frame_id, "occupied": sum(1 for c in m.data if c == 100),
                              "joined_at": join_late, "received_at": el}
        v = 0.5 if drive_from is not None and el - drive_from < 1.0 else 0.0
        w_cmd.write(Twist(linear=Vector3(x=v, y=0.0, z=0.0), angular=Vector3(x=0.0, y=0.0, z=0.0)))
        time.sleep(0.02)
    out["odom"] = out["odom"][-1:]
    print(json.dumps(out))


@dataclass
class Clock(IdlStruct, typename="rosgraph_msgs::msg::dds_::Clock_"):
    clock: Time


# The --robot role's world (the node reads the same as a world file: tests/ros2_interop.rs ROBOT_ROOM): a
# known box, and a wall across the room that the laser sees from WALL_FROM seconds on (it is not on the map).
ROBOT_ROOM = (12.0, 6.0)
ROBOT_BOX = ((4.5, 0.0), (5.5, 2.0))
WALL = ((8.0, 0.0), (8.4, 6.0))
WALL_FROM = 3.0


def room_scan(t, pose, wall):
    x, y, h = pose
    inc = 2 * math.pi / BEAMS
    ranges = []
    for k in range(BEAMS):
        a = h - math.pi + k * inc
        dx, dy = math.cos(a), math.sin(a)
        hits = [ray_box(x, y, dx, dy, *ROBOT_BOX)]
        if wall:
            hits.append(ray_box(x, y, dx, dy, *WALL))
        ts = [(ROBOT_ROOM[0] - x) / dx if dx > 1e-12 else (-x / dx if dx < -1e-12 else math.inf),
              (ROBOT_ROOM[1] - y) / dy if dy > 1e-12 else (-y / dy if dy < -1e-12 else math.inf)]
        r = min([r for r in hits if r is not None] + ts)
        ranges.append(r if r <= RANGE else math.inf)
    return LaserScan(header=Header(stamp=stamp(t), frame_id="base_scan"), angle_min=-math.pi,
                     angle_max=-math.pi + (BEAMS - 1) * inc, angle_increment=inc, time_increment=0.0,
                     scan_time=0.1, range_min=0.05, range_max=RANGE, ranges=ranges, intensities=[])


def moving_odom(t, pose, v, omega):
    x, y, h = pose
    q = Quaternion(x=0.0, y=0.0, z=math.sin(h / 2), w=math.cos(h / 2))
    zero = [0.0] * 36
    return Odometry(header=Header(stamp=stamp(t), frame_id="map"), child_frame_id="base_link",
                    pose=PoseWithCovariance(pose=Pose(position=Point(x=x, y=y, z=0.0), orientation=q), covariance=zero),
                    twist=TwistWithCovariance(twist=Twist(linear=Vector3(x=v, y=0.0, z=0.0),
                                                          angular=Vector3(x=0.0, y=0.0, z=omega)), covariance=zero))


def robot(dp, seconds, start):
    """The third role: a ROS 2 robot for the node (`da-tpp ros2`). An ideal unicycle driven by the plain Twist
    on /cmd_vel (v clamped to [0, 1], omega to [-1.5, 1.5], exact arcs every 10 ms), /odom of its pose at 50 Hz,
    /scan of the room from its pose at 10 Hz (the wall from WALL_FROM s on); it reports every /plan and every
    command with its pose then."""
    reliable = Policy.Reliability.Reliable(duration(milliseconds=100))
    default = Qos(reliable, Policy.Durability.Volatile, Policy.History.KeepLast(10))
    sensor = Qos(Policy.Reliability.BestEffort, Policy.Durability.Volatile, Policy.History.KeepLast(5))
    w_scan = DataWriter(dp, Topic(dp, "rt/scan", LaserScan, qos=sensor), qos=sensor)
    w_odom = DataWriter(dp, Topic(dp, "rt/odom", Odometry, qos=default), qos=default)
    r_cmd = DataReader(dp, Topic(dp, "rt/cmd_vel", Twist, qos=default), qos=default)
    r_plan = DataReader(dp, Topic(dp, "rt/plan", Path, qos=default), qos=default)
    out = {"cmd": [], "plans": [], "poses": [], "wall_from": WALL_FROM}
    pose, v, omega = list(start), 0.0, 0.0
    t0 = time.time()
    last, next_scan, next_odom = t0, 0.0, 0.0
    while True:
        now = time.time()
        el = now - t0
        if el >= seconds:
            break
        for m in take(r_cmd, 64):
            v, omega = min(max(m.linear.x, 0.0), 1.0), min(max(m.angular.z, -1.5), 1.5)
            out["cmd"].append({"t": el, "v": m.linear.x, "omega": m.angular.z, "x": pose[0], "y": pose[1]})
        dt = now - last
        last = now
        x, y, h = pose
        if abs(omega) < 1e-12:
            pose = [x + v * dt * math.cos(h), y + v * dt * math.sin(h), h]
        else:
            r = v / omega
            nh = h + omega * dt
            pose = [x + r * (math.sin(nh) - math.sin(h)), y - r * (math.cos(nh) - math.cos(h)), nh]
        if el >= next_odom:
            w_odom.write(moving_odom(now, pose, v, omega))
            out["poses"].append([el, pose[0], pose[1]])
            next_odom += 0.02
        if el >= next_scan:
            w_scan.write(room_scan(now, pose, el >= WALL_FROM))
            next_scan += 0.1
        for m in take(r_plan, 16):
            out["plans"].append({"t": el, "frame": m.header.frame_id,
                                 "points": [[p.pose.position.x, p.pose.position.y] for p in m.poses]})
        time.sleep(0.002)
    print(json.dumps(out))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--drive", action="store_true", help="be the client of a simulated robot (see drive())")
    ap.add_argument("--robot", action="store_true", help="be a robot for the node (see robot())")
    ap.add_argument("--seconds", type=float, default=6.0)
    ap.add_argument("--silence-from", type=float, default=2.5)
    ap.add_argument("--silence-until", type=float, default=4.0)
    ap.add_argument("--stamped", action="store_true")
    ap.add_argument("--domain", type=int, default=0)
    args = ap.parse_args()

    dp = DomainParticipant(args.domain)
    if args.drive:
        drive(dp, args.seconds, 1.0)
        return
    if args.robot:
        robot(dp, args.seconds, (2.0, 3.0, 0.0))
        return
    reliable = Policy.Reliability.Reliable(duration(milliseconds=100))
    default = Qos(reliable, Policy.Durability.Volatile, Policy.History.KeepLast(10))
    sensor = Qos(Policy.Reliability.BestEffort, Policy.Durability.Volatile, Policy.History.KeepLast(5))
    latched = Qos(reliable, Policy.Durability.TransientLocal, Policy.History.KeepLast(1))

    w_scan = DataWriter(dp, Topic(dp, "rt/scan", LaserScan, qos=sensor), qos=sensor)
    # The broken writer is a participant of its own: one participant holds one type per topic name.
    dp_bad = DomainParticipant(args.domain)
    w_bad = DataWriter(dp_bad, Topic(dp_bad, "rt/scan", BrokenScan, qos=sensor), qos=sensor)
    w_odom = DataWriter(dp, Topic(dp, "rt/odom", Odometry, qos=default), qos=default)
    w_map = DataWriter(dp, Topic(dp, "rt/map", OccupancyGrid, qos=latched), qos=latched)
    cmd_type = TwistStamped if args.stamped else Twist
    r_cmd = DataReader(dp, Topic(dp, "rt/cmd_vel", cmd_type, qos=default), qos=default)
    r_plan = DataReader(dp, Topic(dp, "rt/plan", Path, qos=default), qos=default)
    r_events = DataReader(dp, Topic(dp, "rt/da_tpp/events", String, qos=default), qos=default)
    r_sensed = DataReader(dp, Topic(dp, "rt/da_tpp/sensed", OccupancyGrid, qos=latched), qos=latched)

    out = {"cmd": [], "plans": [], "events": [], "sensed": [], "scans_sent": 0,
           "silence": [args.silence_from, args.silence_until]}
    t0 = time.time()
    w_map.write(grid(t0))
    next_scan, next_odom, sent_bad = 0.0, 0.0, False
    while True:
        now = time.time()
        el = now - t0
        if el >= args.seconds:
            break
        if el >= next_odom:
            w_odom.write(odom(now))
            next_odom += 0.02
        if el >= next_scan:
            if not (args.silence_from <= el < args.silence_until):
                w_scan.write(scan(now))
                out["scans_sent"] += 1
            next_scan += 0.1
        if el >= 1.0 and not sent_bad:
            w_bad.write(BrokenScan(header=Header(stamp=stamp(now), frame_id="base_scan")))
            sent_bad = True
        for m in take(r_cmd, 64):
            tw = m.twist if args.stamped else m
            rec = {"t": el, "v": tw.linear.x, "omega": tw.angular.z}
            if args.stamped:
                rec["stamp"] = m.header.stamp.sec + m.header.stamp.nanosec * 1e-9
                rec["frame"] = m.header.frame_id
                rec["wall"] = now
            out["cmd"].append(rec)
        for m in take(r_plan, 16):
            out["plans"].append({"t": el, "frame": m.header.frame_id,
                                 "points": [[p.pose.position.x, p.pose.position.y] for p in m.poses]})
        for m in take(r_events, 64):
            out["events"].append({"t": el, "line": m.data})
        for m in take(r_sensed, 4):
            out["sensed"].append({"width": m.info.width, "height": m.info.height,
                                  "occupied": sum(1 for c in m.data if c == 100)})
        time.sleep(0.002)
    print(json.dumps(out))


if __name__ == "__main__":
    main()
