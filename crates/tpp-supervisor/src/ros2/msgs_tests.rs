//! The encoding of every message against the bytes of an independent codec: `rosbags` (pure Python) encoded
//! the same values (scripts/ros2-cdr-fixtures.py, testdata/rosbags-cdr.json).

use super::*;

const FIXTURES: &str = include_str!("testdata/rosbags-cdr.json");

fn fixture(name: &str) -> Vec<u8> {
    let all: serde_json::Value = serde_json::from_str(FIXTURES).unwrap();
    let hex = all[name].as_str().unwrap_or_else(|| panic!("no fixture for {name}"));
    (0..hex.len())
        .step_by(2)
        .map(|i| u8::from_str_radix(&hex[i..i + 2], 16).unwrap())
        .collect()
}

/// Encodes `msg`, compares with the fixture of its type, and decodes the fixture back to `msg`.
fn agrees<M: Message + PartialEq + std::fmt::Debug>(msg: &M) {
    let theirs = fixture(M::ROS_TYPE);
    assert_eq!(msg.encode(), theirs, "{} encodes as rosbags does", M::ROS_TYPE);
    assert_eq!(&M::decode(&theirs, false).unwrap(), msg, "{} decodes", M::ROS_TYPE);
    // Every truncation is an error, never a panic.
    for cut in 0..theirs.len() {
        let _ = M::decode(&theirs[..cut], false);
    }
}

fn cov() -> [f64; 36] {
    std::array::from_fn(|k| 0.01 * k as f64)
}

fn header(sec: i32, nanosec: u32, frame: &str) -> Header {
    Header {
        stamp: Time { sec, nanosec },
        frame_id: frame.into(),
    }
}

fn pose(x: f64, y: f64, q: [f64; 4]) -> Pose3 {
    Pose3 {
        position: [x, y, 0.0],
        orientation: q,
    }
}

#[test]
fn laser_scan_matches_rosbags() {
    agrees(&LaserScan {
        header: header(12, 500_000_000, "base_scan"),
        angle_min: -1.5,
        angle_max: 1.5,
        angle_increment: 0.75,
        time_increment: 0.0,
        scan_time: 0.1,
        range_min: 0.05,
        range_max: 30.0,
        ranges: vec![1.0, 2.5, f32::INFINITY, 0.25, 30.5],
        intensities: vec![],
    });
}

#[test]
fn odometry_and_amcl_pose_match_rosbags() {
    agrees(&Odometry {
        header: header(3, 7, "map"),
        child_frame_id: "base_link".into(),
        pose: PoseWithCovariance {
            pose: pose(1.5, -2.0, [0.0, 0.0, 0.6, 0.8]),
            covariance: cov(),
        },
        twist: Twist3::planar(0.4, -0.2),
        twist_covariance: cov(),
    });
    agrees(&PoseWithCovarianceStamped {
        header: header(5, 250, "map"),
        pose: PoseWithCovariance {
            pose: pose(4.0, 5.0, [0.0, 0.0, 0.0, 1.0]),
            covariance: cov(),
        },
    });
}

#[test]
fn occupancy_grid_path_and_the_small_ones_match_rosbags() {
    agrees(&OccupancyGrid {
        header: header(1, 0, "map"),
        map_load_time: Time { sec: 1, nanosec: 2 },
        resolution: 0.1,
        width: 3,
        height: 2,
        origin: pose(-1.0, -2.0, [0.0, 0.0, 0.0, 1.0]),
        data: vec![0, 100, -1, 0, 0, 100],
    });
    agrees(&PathMsg {
        header: header(2, 0, "map"),
        poses: (0..3)
            .map(|k| {
                (
                    header(2, 0, "map"),
                    pose(k as f64, 2.0 * k as f64, [0.0, 0.0, 0.0, 1.0]),
                )
            })
            .collect(),
    });
    agrees(&Twist3::planar(0.75, 0.5));
    agrees(&TwistStamped {
        header: header(9, 1, "base_link"),
        twist: Twist3::planar(-0.1, 1.25),
    });
    agrees(&StringMsg {
        data: r#"{"kind":"safety_stop","t":1.5}"#.into(),
    });
    agrees(&Clock {
        clock: Time {
            sec: 42,
            nanosec: 999_999_999,
        },
    });
}

#[test]
fn planar_poses_and_times_round_trip() {
    for yaw in [-3.0, -1.0, 0.0, 0.5, 3.1] {
        assert!((Pose3::planar(1.0, 2.0, yaw).yaw() - yaw).abs() < 1e-12);
    }
    assert_eq!(
        Time::from_secs(12.5),
        Time {
            sec: 12,
            nanosec: 500_000_000
        }
    );
    assert!((Time::from_secs(3.25).secs() - 3.25).abs() < 1e-9);
    assert_eq!(Time::from_secs(-1.0), Time::default());
}

proptest::proptest! {
    /// Whatever arrives, decoding answers: a message or an error, never a panic.
    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(proptest::num::u8::ANY, 0..400), be in proptest::bool::ANY) {
        let _ = LaserScan::decode(&bytes, be);
        let _ = Odometry::decode(&bytes, be);
        let _ = OccupancyGrid::decode(&bytes, be);
        let _ = PoseWithCovarianceStamped::decode(&bytes, be);
        let _ = PathMsg::decode(&bytes, be);
        let _ = StringMsg::decode(&bytes, be);
        let _ = TwistStamped::decode(&bytes, be);
        let _ = Clock::decode(&bytes, be);
    }
}
