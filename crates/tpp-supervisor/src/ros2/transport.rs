//! The ROS 2 transport: DDS over RTPS in pure Rust (RustDDS), speaking to the DDS that a ROS 2 install runs
//! under `rmw_cyclonedds_cpp` (or `rmw_fastrtps_cpp`) with no bridge. A ROS 2 topic `/scan` is the DDS
//! topic `rt/scan` of type `sensor_msgs::msg::dds_::LaserScan_`; payloads are CDR ([`super::msgs`]), which
//! this module hands to RustDDS as raw bytes so that a malformed message is a decoding error of ours (one
//! warning, the message dropped), never the transport's. QoS profiles as `rmw` defines them ([`QosProfile`]).

use std::marker::PhantomData;

use rustdds::no_key::{DataReader, DataWriter, Decode, DefaultDecoder, DeserializerAdapter, SerializerAdapter};
use rustdds::policy::{Durability, History, Reliability};
use rustdds::{
    DomainParticipant, DomainParticipantBuilder, QosPolicies, QosPolicyBuilder, RepresentationIdentifier, TopicKind,
};

use super::cdr::CdrError;
use super::msgs::Message;

/// A ROS 2 QoS profile (`rmw_qos_profile_*`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum QosProfile {
    /// `rmw_qos_profile_default`: reliable, volatile, keep last 10.
    Default,
    /// `rmw_qos_profile_sensor_data`: best effort, volatile, keep last 5 (`/scan`).
    SensorData,
    /// A latched map (`map_server`'s): reliable, transient local, keep last 1 (`/map`).
    Latched,
    /// `/clock` (rclcpp's `ClockQoS`): best effort, volatile, keep last 1.
    Clock,
}

impl QosProfile {
    /// The DDS QoS policies of the profile.
    pub fn policies(self) -> QosPolicies {
        let reliable = Reliability::Reliable {
            max_blocking_time: rustdds::Duration::from_millis(100),
        };
        let (reliability, durability, depth) = match self {
            Self::Default => (reliable, Durability::Volatile, 10),
            Self::SensorData => (Reliability::BestEffort, Durability::Volatile, 5),
            Self::Latched => (reliable, Durability::TransientLocal, 1),
            Self::Clock => (Reliability::BestEffort, Durability::Volatile, 1),
        };
        QosPolicyBuilder::new()
            .reliability(reliability)
            .durability(durability)
            .history(History::KeepLast { depth })
            .build()
    }
}

/// A CDR payload as it came off the wire (after the encapsulation header), with its byte order.
#[derive(Clone, Debug)]
pub struct RawCdr {
    bytes: Vec<u8>,
    big_endian: bool,
}

/// The RustDDS adapter that passes [`RawCdr`] through unchanged.
#[derive(Clone, Copy, Debug)]
pub struct RawAdapter;

/// The adapter's error (raw bytes never fail).
#[derive(Debug)]
pub struct NeverFails;

impl std::fmt::Display for NeverFails {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("raw payload")
    }
}

impl std::error::Error for NeverFails {}

impl SerializerAdapter<RawCdr> for RawAdapter {
    type Error = NeverFails;
    fn output_encoding() -> RepresentationIdentifier {
        RepresentationIdentifier::CDR_LE
    }
    fn to_bytes(value: &RawCdr) -> Result<rustdds::bytes::Bytes, NeverFails> {
        Ok(rustdds::bytes::Bytes::copy_from_slice(&value.bytes))
    }
}

impl<'de> Decode<'de, RawCdr> for RawAdapter {
    type Error = NeverFails;
    fn decode_bytes(self, bytes: &'de [u8], encoding: RepresentationIdentifier) -> Result<RawCdr, NeverFails> {
        Ok(RawCdr {
            bytes: bytes.to_vec(),
            big_endian: encoding == RepresentationIdentifier::CDR_BE,
        })
    }
}

impl DeserializerAdapter<RawCdr> for RawAdapter {
    type Error = NeverFails;
    type Decoded = RawCdr;
    fn supported_encodings() -> &'static [RepresentationIdentifier] {
        &[RepresentationIdentifier::CDR_LE, RepresentationIdentifier::CDR_BE]
    }
    fn transform_decoded(decoded: RawCdr) -> RawCdr {
        decoded
    }
}

impl DefaultDecoder<RawCdr> for RawAdapter {
    type Decoder = RawAdapter;
    const DECODER: RawAdapter = RawAdapter;
}

/// Why the transport could not be set up or could not send.
#[derive(Debug, thiserror::Error)]
#[error("ROS 2 transport: {0}")]
pub struct TransportError(pub String);

/// One DDS participant on a ROS domain, with a publisher and a subscriber.
pub struct Participant {
    dp: DomainParticipant,
    publisher: rustdds::Publisher,
    subscriber: rustdds::Subscriber,
}

impl std::fmt::Debug for Participant {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Participant(domain {})", self.dp.domain_id())
    }
}

/// The DDS topic name of a ROS 2 topic (`/scan` -> `rt/scan`).
pub fn dds_topic(ros_topic: &str) -> String {
    format!("rt/{}", ros_topic.trim_start_matches('/'))
}

impl Participant {
    /// Joins ROS domain `domain_id` (`ROS_DOMAIN_ID`, 0 to 232).
    ///
    /// # Errors
    /// When the sockets cannot be opened.
    pub fn new(domain_id: u16) -> Result<Self, TransportError> {
        let err = |e: &dyn std::fmt::Debug| TransportError(format!("{e:?}"));
        let dp = DomainParticipantBuilder::new(domain_id).build().map_err(|e| err(&e))?;
        let qos = QosProfile::Default.policies();
        let publisher = dp.create_publisher(&qos).map_err(|e| err(&e))?;
        let subscriber = dp.create_subscriber(&qos).map_err(|e| err(&e))?;
        Ok(Self {
            dp,
            publisher,
            subscriber,
        })
    }

    fn topic<M: Message>(&self, ros_topic: &str, qos: &QosPolicies) -> Result<rustdds::Topic, TransportError> {
        self.dp
            .create_topic(dds_topic(ros_topic), M::DDS_TYPE.to_owned(), qos, TopicKind::NoKey)
            .map_err(|e| TransportError(format!("topic {ros_topic}: {e:?}")))
    }

    /// A publisher of `M` on `ros_topic` with `profile`.
    ///
    /// # Errors
    /// When DDS refuses the topic or the writer.
    pub fn publisher<M: Message>(&self, ros_topic: &str, profile: QosProfile) -> Result<Pub<M>, TransportError> {
        let qos = profile.policies();
        let topic = self.topic::<M>(ros_topic, &qos)?;
        let writer = self
            .publisher
            .create_datawriter_no_key::<RawCdr, RawAdapter>(&topic, Some(qos))
            .map_err(|e| TransportError(format!("writer {ros_topic}: {e:?}")))?;
        Ok(Pub {
            writer,
            topic: ros_topic.to_owned(),
            _m: PhantomData,
        })
    }

    /// A subscription to `M` on `ros_topic` with `profile`.
    ///
    /// # Errors
    /// When DDS refuses the topic or the reader.
    pub fn subscription<M: Message>(&self, ros_topic: &str, profile: QosProfile) -> Result<Sub<M>, TransportError> {
        let qos = profile.policies();
        let topic = self.topic::<M>(ros_topic, &qos)?;
        let reader = self
            .subscriber
            .create_datareader_no_key::<RawCdr, RawAdapter>(&topic, Some(qos))
            .map_err(|e| TransportError(format!("reader {ros_topic}: {e:?}")))?;
        Ok(Sub {
            reader,
            topic: ros_topic.to_owned(),
            _m: PhantomData,
        })
    }

    /// How many remote readers and writers discovery has seen (for tests and diagnostics).
    pub fn discovered(&self) -> (usize, usize) {
        (self.dp.discovered_readers().len(), self.dp.discovered_writers().len())
    }
}

/// A typed publisher.
pub struct Pub<M> {
    writer: DataWriter<RawCdr, RawAdapter>,
    topic: String,
    _m: PhantomData<M>,
}

impl<M: Message> Pub<M> {
    /// Publishes `msg`.
    ///
    /// # Errors
    /// When DDS cannot queue it.
    pub fn publish(&self, msg: &M) -> Result<(), TransportError> {
        let raw = RawCdr {
            bytes: msg.encode(),
            big_endian: false,
        };
        self.writer
            .write(raw, None)
            .map_err(|e| TransportError(format!("publish on {}: {e:?}", self.topic)))
    }
}

/// A typed subscription.
pub struct Sub<M> {
    reader: DataReader<RawCdr, RawAdapter>,
    topic: String,
    _m: PhantomData<M>,
}

impl<M: Message> Sub<M> {
    /// The ROS 2 topic name.
    pub fn topic(&self) -> &str {
        &self.topic
    }

    /// Every message received since the last call, oldest first: decoded, or the reason it could not be.
    pub fn take(&mut self) -> Vec<Result<M, CdrError>> {
        let mut out = Vec::new();
        while let Ok(Some(sample)) = self.reader.take_next_sample() {
            let raw = sample.into_value();
            out.push(M::decode(&raw.bytes, raw.big_endian));
        }
        out
    }
}
