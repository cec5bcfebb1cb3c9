//! The ROS 2 messages the node speaks, field for field as `common_interfaces` and `rcl_interfaces` define
//! them (`sensor_msgs/msg/LaserScan`, `nav_msgs/msg/{Odometry, OccupancyGrid, Path}`,
//! `geometry_msgs/msg/{PoseWithCovarianceStamped, Twist, TwistStamped}`, `std_msgs/msg/String`,
//! `rosgraph_msgs/msg/Clock`, with `std_msgs/Header` and `builtin_interfaces/Time`), each with its DDS type
//! name (`pkg::msg::dds_::Name_`, what rmw_cyclonedds and rmw_fastrtps register) and its CDR encoding
//! ([`super::cdr`]).

use super::cdr::{CdrError, CdrReader, CdrWriter};

/// A message type: its names and its CDR encoding.
pub trait Message: Sized {
    /// The DDS type name (`sensor_msgs::msg::dds_::LaserScan_`).
    const DDS_TYPE: &'static str;
    /// The ROS 2 type name (`sensor_msgs/msg/LaserScan`).
    const ROS_TYPE: &'static str;
    /// Appends the fields in order.
    fn write(&self, w: &mut CdrWriter);
    /// Reads the fields in order.
    ///
    /// # Errors
    /// A [`CdrError`] when the payload is short or a field is malformed.
    fn read(r: &mut CdrReader<'_>) -> Result<Self, CdrError>;

    /// The CDR payload (without the encapsulation header).
    fn encode(&self) -> Vec<u8> {
        let mut w = CdrWriter::new();
        self.write(&mut w);
        w.into_bytes()
    }

    /// Decodes a payload of the given byte order.
    ///
    /// # Errors
    /// As [`Message::read`].
    fn decode(bytes: &[u8], big_endian: bool) -> Result<Self, CdrError> {
        Self::read(&mut CdrReader::new(bytes, big_endian))
    }
}

/// `builtin_interfaces/msg/Time`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Time {
    /// Whole seconds.
    pub sec: i32,
    /// Nanoseconds, 0 to 999 999 999.
    pub nanosec: u32,
}

impl Time {
    /// The time `t` seconds (rounded to the nanosecond; negative or huge values saturate).
    pub fn from_secs(t: f64) -> Self {
        let ns = (t.max(0.0) * 1e9).round().min(i32::MAX as f64 * 1e9) as u64;
        Self {
            sec: (ns / 1_000_000_000) as i32,
            nanosec: (ns % 1_000_000_000) as u32,
        }
    }

    /// Seconds as a real number.
    pub fn secs(&self) -> f64 {
        f64::from(self.sec) + f64::from(self.nanosec) * 1e-9
    }

    fn write(&self, w: &mut CdrWriter) {
        w.i32(self.sec);
        w.u32(self.nanosec);
    }

    fn read(r: &mut CdrReader<'_>) -> Result<Self, CdrError> {
        Ok(Self {
            sec: r.i32()?,
            nanosec: r.u32()?,
        })
    }
}

/// `std_msgs/msg/Header`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Header {
    /// Acquisition time.
    pub stamp: Time,
    /// The coordinate frame (`map`, `odom`, `base_scan`).
    pub frame_id: String,
}

impl Header {
    /// A header at `t` seconds in `frame`.
    pub fn new(t: f64, frame: &str) -> Self {
        Self {
            stamp: Time::from_secs(t),
            frame_id: frame.to_owned(),
        }
    }

    fn write(&self, w: &mut CdrWriter) {
        self.stamp.write(w);
        w.string(&self.frame_id);
    }

    fn read(r: &mut CdrReader<'_>) -> Result<Self, CdrError> {
        Ok(Self {
            stamp: Time::read(r)?,
            frame_id: r.string()?,
        })
    }
}

/// `geometry_msgs/msg/Pose`: a position and a unit quaternion `(x, y, z, w)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose3 {
    /// `geometry_msgs/Point`.
    pub position: [f64; 3],
    /// `geometry_msgs/Quaternion`, `[x, y, z, w]`.
    pub orientation: [f64; 4],
}

impl Default for Pose3 {
    fn default() -> Self {
        Self {
            position: [0.0; 3],
            orientation: [0.0, 0.0, 0.0, 1.0],
        }
    }
}

impl Pose3 {
    /// A planar pose: at `(x, y)`, turned `yaw` about +z.
    pub fn planar(x: f64, y: f64, yaw: f64) -> Self {
        let h = 0.5 * yaw;
        Self {
            position: [x, y, 0.0],
            orientation: [0.0, 0.0, h.sin(), h.cos()],
        }
    }

    /// The rotation about +z (the yaw of the quaternion; any roll and pitch are ignored).
    pub fn yaw(&self) -> f64 {
        let [x, y, z, w] = self.orientation;
        (2.0 * (w * z + x * y)).atan2(1.0 - 2.0 * (y * y + z * z))
    }

    fn write(&self, w: &mut CdrWriter) {
        w.f64_array(&self.position);
        w.f64_array(&self.orientation);
    }

    fn read(r: &mut CdrReader<'_>) -> Result<Self, CdrError> {
        Ok(Self {
            position: r.f64_array::<3>()?,
            orientation: r.f64_array::<4>()?,
        })
    }
}

/// `geometry_msgs/msg/Twist`: linear and angular velocity (`Vector3` each).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Twist3 {
    /// m/s along x, y, z of the child frame.
    pub linear: [f64; 3],
    /// rad/s about x, y, z.
    pub angular: [f64; 3],
}

impl Twist3 {
    /// A planar twist: forward `v`, turn rate `omega`.
    pub fn planar(v: f64, omega: f64) -> Self {
        Self {
            linear: [v, 0.0, 0.0],
            angular: [0.0, 0.0, omega],
        }
    }
}

impl Message for Twist3 {
    const DDS_TYPE: &'static str = "geometry_msgs::msg::dds_::Twist_";
    const ROS_TYPE: &'static str = "geometry_msgs/msg/Twist";
    fn write(&self, w: &mut CdrWriter) {
        w.f64_array(&self.linear);
        w.f64_array(&self.angular);
    }
    fn read(r: &mut CdrReader<'_>) -> Result<Self, CdrError> {
        Ok(Self {
            linear: r.f64_array::<3>()?,
            angular: r.f64_array::<3>()?,
        })
    }
}

/// `geometry_msgs/msg/TwistStamped`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TwistStamped {
    /// Stamp and frame (`base_link`).
    pub header: Header,
    /// The command.
    pub twist: Twist3,
}

impl Message for TwistStamped {
    const DDS_TYPE: &'static str = "geometry_msgs::msg::dds_::TwistStamped_";
    const ROS_TYPE: &'static str = "geometry_msgs/msg/TwistStamped";
    fn write(&self, w: &mut CdrWriter) {
        self.header.write(w);
        self.twist.write(w);
    }
    fn read(r: &mut CdrReader<'_>) -> Result<Self, CdrError> {
        Ok(Self {
            header: Header::read(r)?,
            twist: Twist3::read(r)?,
        })
    }
}

/// `sensor_msgs/msg/LaserScan`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LaserScan {
    /// Time of the first beam, frame of the laser.
    pub header: Header,
    /// Angle of the first beam, rad.
    pub angle_min: f32,
    /// Angle of the last beam, rad.
    pub angle_max: f32,
    /// Angle between beams, rad.
    pub angle_increment: f32,
    /// Time between beams, s.
    pub time_increment: f32,
    /// Time between scans, s.
    pub scan_time: f32,
    /// Shortest valid range, m.
    pub range_min: f32,
    /// Longest valid range, m.
    pub range_max: f32,
    /// Ranges, m (outside `[range_min, range_max]` or not finite: no return).
    pub ranges: Vec<f32>,
    /// Intensities (empty when the laser has none).
    pub intensities: Vec<f32>,
}

impl Message for LaserScan {
    const DDS_TYPE: &'static str = "sensor_msgs::msg::dds_::LaserScan_";
    const ROS_TYPE: &'static str = "sensor_msgs/msg/LaserScan";
    fn write(&self, w: &mut CdrWriter) {
        self.header.write(w);
        for v in [
            self.angle_min,
            self.angle_max,
            self.angle_increment,
            self.time_increment,
            self.scan_time,
            self.range_min,
            self.range_max,
        ] {
            w.f32(v);
        }
        w.f32_seq(&self.ranges);
        w.f32_seq(&self.intensities);
    }
    fn read(r: &mut CdrReader<'_>) -> Result<Self, CdrError> {
        Ok(Self {
            header: Header::read(r)?,
            angle_min: r.f32()?,
            angle_max: r.f32()?,
            angle_increment: r.f32()?,
            time_increment: r.f32()?,
            scan_time: r.f32()?,
            range_min: r.f32()?,
            range_max: r.f32()?,
            ranges: r.f32_seq()?,
            intensities: r.f32_seq()?,
        })
    }
}

/// `geometry_msgs/msg/PoseWithCovariance` and the pose half of `nav_msgs/msg/Odometry`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PoseWithCovariance {
    /// The pose.
    pub pose: Pose3,
    /// Row-major 6x6 covariance of (x, y, z, roll, pitch, yaw).
    pub covariance: [f64; 36],
}

impl Default for PoseWithCovariance {
    fn default() -> Self {
        Self {
            pose: Pose3::default(),
            covariance: [0.0; 36],
        }
    }
}

impl PoseWithCovariance {
    fn write(&self, w: &mut CdrWriter) {
        self.pose.write(w);
        w.f64_array(&self.covariance);
    }
    fn read(r: &mut CdrReader<'_>) -> Result<Self, CdrError> {
        Ok(Self {
            pose: Pose3::read(r)?,
            covariance: r.f64_array::<36>()?,
        })
    }
}

/// `geometry_msgs/msg/PoseWithCovarianceStamped` (what AMCL publishes on `/amcl_pose`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PoseWithCovarianceStamped {
    /// Stamp and frame (`map`).
    pub header: Header,
    /// The pose estimate.
    pub pose: PoseWithCovariance,
}

impl Message for PoseWithCovarianceStamped {
    const DDS_TYPE: &'static str = "geometry_msgs::msg::dds_::PoseWithCovarianceStamped_";
    const ROS_TYPE: &'static str = "geometry_msgs/msg/PoseWithCovarianceStamped";
    fn write(&self, w: &mut CdrWriter) {
        self.header.write(w);
        self.pose.write(w);
    }
    fn read(r: &mut CdrReader<'_>) -> Result<Self, CdrError> {
        Ok(Self {
            header: Header::read(r)?,
            pose: PoseWithCovariance::read(r)?,
        })
    }
}

/// `nav_msgs/msg/Odometry`.
#[derive(Clone, Debug, PartialEq)]
pub struct Odometry {
    /// Stamp and the frame of the pose (`odom`, or `map` for a simulator's ground truth).
    pub header: Header,
    /// The frame of the twist (`base_link`).
    pub child_frame_id: String,
    /// The pose in `header.frame_id`.
    pub pose: PoseWithCovariance,
    /// The velocity in `child_frame_id`.
    pub twist: Twist3,
    /// Row-major 6x6 covariance of the twist.
    pub twist_covariance: [f64; 36],
}

impl Default for Odometry {
    fn default() -> Self {
        Self {
            header: Header::default(),
            child_frame_id: String::new(),
            pose: PoseWithCovariance::default(),
            twist: Twist3::default(),
            twist_covariance: [0.0; 36],
        }
    }
}

impl Message for Odometry {
    const DDS_TYPE: &'static str = "nav_msgs::msg::dds_::Odometry_";
    const ROS_TYPE: &'static str = "nav_msgs/msg/Odometry";
    fn write(&self, w: &mut CdrWriter) {
        self.header.write(w);
        w.string(&self.child_frame_id);
        self.pose.write(w);
        self.twist.write(w);
        w.f64_array(&self.twist_covariance);
    }
    fn read(r: &mut CdrReader<'_>) -> Result<Self, CdrError> {
        Ok(Self {
            header: Header::read(r)?,
            child_frame_id: r.string()?,
            pose: PoseWithCovariance::read(r)?,
            twist: Twist3::read(r)?,
            twist_covariance: r.f64_array::<36>()?,
        })
    }
}

/// `nav_msgs/msg/OccupancyGrid` with its `MapMetaData` inline.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct OccupancyGrid {
    /// Stamp and frame (`map`).
    pub header: Header,
    /// `info.map_load_time`.
    pub map_load_time: Time,
    /// `info.resolution`, metres per cell.
    pub resolution: f32,
    /// `info.width`, cells along x.
    pub width: u32,
    /// `info.height`, cells along y.
    pub height: u32,
    /// `info.origin`: the pose of cell (0, 0)'s outer corner.
    pub origin: Pose3,
    /// Row-major from (0, 0): -1 unknown, 0 free to 100 occupied.
    pub data: Vec<i8>,
}

impl Message for OccupancyGrid {
    const DDS_TYPE: &'static str = "nav_msgs::msg::dds_::OccupancyGrid_";
    const ROS_TYPE: &'static str = "nav_msgs/msg/OccupancyGrid";
    fn write(&self, w: &mut CdrWriter) {
        self.header.write(w);
        self.map_load_time.write(w);
        w.f32(self.resolution);
        w.u32(self.width);
        w.u32(self.height);
        self.origin.write(w);
        w.i8_seq(&self.data);
    }
    fn read(r: &mut CdrReader<'_>) -> Result<Self, CdrError> {
        Ok(Self {
            header: Header::read(r)?,
            map_load_time: Time::read(r)?,
            resolution: r.f32()?,
            width: r.u32()?,
            height: r.u32()?,
            origin: Pose3::read(r)?,
            data: r.i8_seq()?,
        })
    }
}

/// `nav_msgs/msg/Path`: a sequence of `geometry_msgs/PoseStamped`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PathMsg {
    /// Stamp and frame (`map`).
    pub header: Header,
    /// The poses, each with its own header.
    pub poses: Vec<(Header, Pose3)>,
}

impl Message for PathMsg {
    const DDS_TYPE: &'static str = "nav_msgs::msg::dds_::Path_";
    const ROS_TYPE: &'static str = "nav_msgs/msg/Path";
    fn write(&self, w: &mut CdrWriter) {
        self.header.write(w);
        w.len(self.poses.len());
        for (h, p) in &self.poses {
            h.write(w);
            p.write(w);
        }
    }
    fn read(r: &mut CdrReader<'_>) -> Result<Self, CdrError> {
        let header = Header::read(r)?;
        // A PoseStamped is at least 8 + 4 + 1 + 56 bytes.
        let n = r.len(69)?;
        let poses = (0..n)
            .map(|_| Ok((Header::read(r)?, Pose3::read(r)?)))
            .collect::<Result<_, CdrError>>()?;
        Ok(Self { header, poses })
    }
}

/// `std_msgs/msg/String`.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct StringMsg {
    /// The text.
    pub data: String,
}

impl Message for StringMsg {
    const DDS_TYPE: &'static str = "std_msgs::msg::dds_::String_";
    const ROS_TYPE: &'static str = "std_msgs/msg/String";
    fn write(&self, w: &mut CdrWriter) {
        w.string(&self.data);
    }
    fn read(r: &mut CdrReader<'_>) -> Result<Self, CdrError> {
        Ok(Self { data: r.string()? })
    }
}

/// `rosgraph_msgs/msg/Clock`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Clock {
    /// The simulation time.
    pub clock: Time,
}

impl Message for Clock {
    const DDS_TYPE: &'static str = "rosgraph_msgs::msg::dds_::Clock_";
    const ROS_TYPE: &'static str = "rosgraph_msgs/msg/Clock";
    fn write(&self, w: &mut CdrWriter) {
        self.clock.write(w);
    }
    fn read(r: &mut CdrReader<'_>) -> Result<Self, CdrError> {
        Ok(Self { clock: Time::read(r)? })
    }
}

#[cfg(test)]
#[path = "msgs_tests.rs"]
mod tests;
