//! Where a run's traffic goes to be recorded: the MCAP recording, the judge in front of it
//! (`verdict::judging::JudgeSink`), or nowhere (campaigns, `hil sim --no-recording`,
//! benchmarks).
//!
//! `hil sim` and the `hil record` process both describe what they saw as [`Recorded`] items, so
//! one mapping to MCAP topics serves both (see `crate::mcap_sink`).

use proto::air_to_recorder::AirReport;
use proto::gcs_to_uav::GcsCommand;
use proto::plant_to_recorder::TruthSample;
use proto::plant_to_uav::StateSample;
use proto::uav_to_gcs::UavStatus;
use proto::uav_to_plant::VelocityCommand;
use proto::uav_to_uav::Heartbeat;

/// One thing seen in a run.
#[derive(Debug)]
pub enum Recorded<'a> {
    /// A plant state sample for a UAV, as the UAV was given it (GPS noise included).
    State {
        /// UAV id.
        id: u32,
        /// The sample.
        sample: &'a StateSample,
    },
    /// The plant's true state of a UAV at the same step.
    Truth {
        /// UAV id.
        id: u32,
        /// The true state.
        sample: &'a TruthSample,
    },
    /// A velocity command from a UAV's payload.
    Command {
        /// UAV id.
        id: u32,
        /// The command.
        command: &'a VelocityCommand,
    },
    /// A heartbeat as its UAV sent it, with the datagram's bytes.
    Heartbeat {
        /// UAV id.
        id: u32,
        /// Decoded.
        heartbeat: &'a Heartbeat,
        /// The exact datagram.
        bytes: &'a [u8],
    },
    /// A status report as its UAV sent it.
    Status {
        /// UAV id.
        id: u32,
        /// Decoded.
        status: &'a UavStatus,
        /// The exact datagram.
        bytes: &'a [u8],
    },
    /// A GCS command as broadcast.
    Gcs {
        /// Decoded.
        command: &'a GcsCommand,
        /// The exact datagram.
        bytes: &'a [u8],
    },
    /// What the air emulator did with one copy of a heartbeat.
    Air(&'a AirReport),
    /// One avoidance decision of a UAV.
    Decision {
        /// UAV id.
        id: u32,
        /// The decision as recorded on `/uav/<id>/decision`: the trace, what it was made from
        /// (`None`: not known, e.g. a board without inputs) and the route layer's state behind
        /// it (`None`: not following a route, or not known).
        record: &'a avoid::DecisionRecord,
    },
    /// A datagram a receiver rejected (forged, replayed, malformed...).
    Rejected {
        /// The receiving process (UAV id, or `None` for the GCS / plant).
        receiver: Option<u32>,
        /// Why (the verifier's reason).
        reason: String,
        /// The exact datagram (the last one, when `count` > 1).
        bytes: &'a [u8],
        /// How many datagrams this record stands for: 1, or a flood's surplus of one second
        /// and reason (see the recorder's sampler).
        count: u64,
    },
}

/// Receives every [`Recorded`] item with its sim time.
pub trait Sink {
    /// Record one item seen at sim time `t_s`.
    fn record(&mut self, t_s: f64, item: Recorded<'_>);
}

/// Records nothing.
pub struct NullSink;

impl Sink for NullSink {
    fn record(&mut self, _t_s: f64, _item: Recorded<'_>) {}
}
