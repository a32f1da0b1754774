//! The wire of swarm-hil: every message between GCS, UAVs, plant, air and recorder, one
//! envelope, one `encode`/`decode`, strict bounded decoding, and HMAC-SHA256 signing with
//! replay protection.
//!
//! Modules are named by direction: [`gcs_to_uav`], [`uav_to_uav`] (the heartbeat of the
//! paper's Table 2), [`uav_to_gcs`], [`plant_to_uav`] and [`uav_to_plant`] (the UDP plant
//! bridge of remote boards), [`uav_to_recorder`] (avoidance decision traces),
//! [`plant_to_recorder`] (ground truth) and [`air_to_recorder`]. The envelope layout is in [`envelope`].
//!
//! The crate is pure: it opens no socket and reads no clock. Time comes in as `now_us`,
//! microseconds of whatever clock the driver uses (wall clock in real processes, virtual time
//! in `hil sim`).
//!
//! ```
//! use proto::{Key, Message, Signer, Verifier, VerifyConfig, uav_to_plant::VelocityCommand};
//!
//! let key = Key::from_bytes([7; 32]);
//! let mut signer = Signer::new(113, Some(key.clone()));
//! let mut verifier = Verifier::new(Some(key), VerifyConfig::default());
//! let msg = Message::VelocityCommand(VelocityCommand { t_s: 1.5, velocity: [5.0, 0.0, 0.0] });
//!
//! let datagram = signer.seal(1_000_000, &msg).unwrap();
//! let (header, got) = verifier.open(1_000_100, &datagram).unwrap();
//! assert_eq!((header.sender, got), (113, msg));
//! // The same datagram again is a replay.
//! assert_eq!(verifier.open(1_000_200, &datagram).unwrap_err(), proto::Reject::Replay);
//! assert_eq!(verifier.counters().replay, 1);
//! ```

pub mod air_to_recorder;
pub mod envelope;
mod error;
pub mod gcs_to_uav;
mod key;
pub mod plant_to_recorder;
pub mod plant_to_uav;
mod sign;
pub mod uav_to_gcs;
pub mod uav_to_plant;
pub mod uav_to_recorder;
pub mod uav_to_uav;
mod validate;
mod verify;

use serde::{Deserialize, Serialize};

pub use envelope::{HEADER_LEN, Header, decode, decode_header, encode};
pub use error::{DecodeError, EncodeError, Invalid};
pub use key::{Key, KeyError};
pub use sign::{Signer, TAG_LEN, heartbeat_datagram_len, heartbeat_entries_for_budget};
pub use verify::{ClockOffset, Reject, RejectCounters, Verifier, VerifyConfig};

/// First four bytes of every datagram.
pub const MAGIC: [u8; 4] = *b"SWHL";
/// Protocol version; any other is rejected.
pub const VERSION: u8 = 1;
/// Largest datagram encoded or decoded (below the 65,507-byte UDP payload limit).
pub const MAX_DATAGRAM: usize = 65_000;
/// Default heartbeat budget: under a 1500-byte Ethernet MTU minus IP/UDP headers, so a
/// heartbeat is never IP-fragmented on a real LAN. 15 entries fit.
pub const DEFAULT_HEARTBEAT_BUDGET: usize = 1400;

/// Every message that travels in an envelope.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Message {
    /// GCS → UAV command.
    Gcs(gcs_to_uav::GcsCommand),
    /// UAV → UAV heartbeat.
    Heartbeat(uav_to_uav::Heartbeat),
    /// UAV → GCS status.
    Status(uav_to_gcs::UavStatus),
    /// Plant → UAV state sample.
    State(plant_to_uav::StateSample),
    /// UAV → plant velocity command.
    VelocityCommand(uav_to_plant::VelocityCommand),
    /// UAV → plant bridge hello.
    BridgeHello(uav_to_plant::BridgeHello),
    /// Air → recorder delivery report.
    Air(air_to_recorder::AirReport),
    /// UAV → recorder avoidance decision trace.
    Decision(uav_to_recorder::DecisionTrace),
    /// Plant → recorder ground truth of one UAV.
    Truth(plant_to_recorder::TruthSample),
}

/// The kind byte of the envelope, one per [`Message`] variant.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[repr(u8)]
pub enum Kind {
    /// [`Message::Gcs`].
    Gcs = 1,
    /// [`Message::Heartbeat`].
    Heartbeat = 2,
    /// [`Message::Status`].
    Status = 3,
    /// [`Message::State`].
    State = 4,
    /// [`Message::VelocityCommand`].
    VelocityCommand = 5,
    /// [`Message::BridgeHello`].
    BridgeHello = 6,
    /// [`Message::Air`].
    Air = 7,
    /// [`Message::Decision`].
    Decision = 8,
    /// [`Message::Truth`].
    Truth = 9,
}

impl Kind {
    /// Every kind, in wire order.
    pub const ALL: [Kind; 9] = [
        Kind::Gcs,
        Kind::Heartbeat,
        Kind::Status,
        Kind::State,
        Kind::VelocityCommand,
        Kind::BridgeHello,
        Kind::Air,
        Kind::Decision,
        Kind::Truth,
    ];

    /// The kind with this wire byte.
    pub fn from_u8(b: u8) -> Option<Kind> {
        Kind::ALL.into_iter().find(|k| *k as u8 == b)
    }

    /// Its name in the summary's message counts and in the processes' counters (`velocity_command`
    /// for [`Kind::VelocityCommand`], `gcs_command` for [`Kind::Gcs`], `air_delivery` for [`Kind::Air`]).
    pub fn name(self) -> &'static str {
        match self {
            Kind::Gcs => "gcs_command",
            Kind::Heartbeat => "heartbeat",
            Kind::Status => "status",
            Kind::State => "state",
            Kind::VelocityCommand => "velocity_command",
            Kind::BridgeHello => "bridge_hello",
            Kind::Air => "air_delivery",
            Kind::Decision => "decision",
            Kind::Truth => "truth",
        }
    }
}

impl Message {
    /// The envelope kind of this message.
    pub fn kind(&self) -> Kind {
        match self {
            Message::Gcs(_) => Kind::Gcs,
            Message::Heartbeat(_) => Kind::Heartbeat,
            Message::Status(_) => Kind::Status,
            Message::State(_) => Kind::State,
            Message::VelocityCommand(_) => Kind::VelocityCommand,
            Message::BridgeHello(_) => Kind::BridgeHello,
            Message::Air(_) => Kind::Air,
            Message::Decision(_) => Kind::Decision,
            Message::Truth(_) => Kind::Truth,
        }
    }
}
