//! The plant link: state samples from the plant to each UAV's payload (10 Hz of sim time) and
//! velocity commands back (4 Hz).
//!
//! One pair of traits, [`PayloadLink`] and [`PlantEndpoint`], and three implementations that pass
//! one conformance suite (`tests/conformance/`):
//! - [`shm`]: iceoryx2 shared memory between processes on one machine; the payload sleeps in an
//!   iceoryx2 `Listener` until the plant notifies a new sample, never polling;
//! - [`udp`]: the plant bridge for a payload on a remote board;
//! - [`mem`]: in one process, for the conformance suite and the benches (`hil sim` does not use
//!   the link at all).
//!
//! Semantics, the same for all three:
//! - state samples are a "latest value": a read returns the newest sample that arrived since the
//!   last read and discards older ones (counted in [`LinkStats::superseded`]);
//! - commands are read one by one, in the order sent; if the plant falls more than
//!   [`shm::COMMAND_QUEUE_DEPTH`] commands behind, the oldest are overwritten;
//! - each run uses its own [`Namespace`], so runs and tests on one machine never see each other;
//!   the last endpoint of a namespace to drop removes its files, and [`cleanup_dead_nodes`]
//!   (called by `hil run` before it starts) removes what ended runs' crashed or killed processes
//!   left behind, never touching a live run's namespace.
//!
//! [`StateSample`] and [`VelocityCommand`] are the link's own `repr(C)` types, proto's
//! `plant_to_uav::StateSample` and `uav_to_plant::VelocityCommand` plus a `seq`; convert with
//! their `from_wire` and `to_wire`, never field by field.
//!
//! A payload opens its side itself ([`shm::ShmPayloadLink::open`] or
//! [`udp::UdpPayloadLink::connect`], as its `--plant` option says); nothing else reads the link:
//! the plant copies the samples and commands to the recorder over the recorder's own link.
//!
//! ```
//! use std::time::Duration;
//! use link::{PayloadLink, PlantEndpoint, StateSample, VelocityCommand};
//!
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let ns = link::Namespace::unique();
//! let mut plant = link::shm::ShmPlantEndpoint::create(&ns, 113)?;
//! let mut payload = link::shm::ShmPayloadLink::open(&ns, 113)?;
//!
//! plant.publish_state(&StateSample { t_s: 0.1, position: [0.0, 0.0, 60.0], velocity: [5.0, 0.0, 0.0], seq: 1 })?;
//! let s = payload.wait_state(Duration::from_secs(1))?.expect("sample");
//! payload.send_command(&VelocityCommand { t_s: s.t_s, velocity: [4.0, 1.0, 0.0], seq: 1 })?;
//! assert_eq!(plant.wait_command(Duration::from_secs(1))?.map(|c| c.seq), Some(1));
//! # Ok(())
//! # }
//! ```

use std::time::Duration;

mod error;
pub mod mem;
mod namespace;
pub mod shm;
mod types;
pub mod udp;

pub use error::{CleanupError, LinkError, NamespaceError, OpenError};
pub use namespace::{Namespace, cleanup_dead_nodes, namespaces_on_disk};
pub use types::{StateSample, VelocityCommand};

/// Counters of one end of a link, for the run summary and diagnostics.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct LinkStats {
    /// Messages this end sent.
    pub sent: u64,
    /// Messages this end handed to its caller.
    pub received: u64,
    /// State samples that arrived but were skipped because a newer one arrived before the read.
    pub superseded: u64,
    /// Datagrams dropped because they failed to decode or verify, or were not for this UAV
    /// (UDP payload side; the plant side counts them per bridge, see
    /// [`udp::BridgeStats`]).
    pub rejected: u64,
    /// Messages not sent because no receiver is known yet: the UDP bridge before the board's
    /// hello, or a board whose plant is not listening yet.
    pub unsent: u64,
}

/// Payload side of the link for one UAV.
pub trait PayloadLink {
    /// The newest state sample that arrived since the last read, without blocking; `None` if
    /// nothing new arrived. Older unread samples are discarded.
    fn try_recv_state(&mut self) -> Result<Option<StateSample>, LinkError>;

    /// Like [`try_recv_state`](Self::try_recv_state), but sleeps (without polling) until a
    /// sample arrives or `timeout` passes; `Ok(None)` on timeout.
    fn wait_state(&mut self, timeout: Duration) -> Result<Option<StateSample>, LinkError>;

    /// Sends a velocity command to the plant.
    fn send_command(&mut self, cmd: &VelocityCommand) -> Result<(), LinkError>;

    /// This end's counters.
    fn stats(&self) -> LinkStats;
}

/// Plant side of the link: one endpoint per UAV.
pub trait PlantEndpoint {
    /// Publishes a state sample to the UAV's payload.
    fn publish_state(&mut self, s: &StateSample) -> Result<(), LinkError>;

    /// The oldest unread command, without blocking; `None` if there is none. The plant steps on
    /// its own sim-time schedule and drains this each step.
    fn try_recv_command(&mut self) -> Result<Option<VelocityCommand>, LinkError>;

    /// Like [`try_recv_command`](Self::try_recv_command), but sleeps (without polling) until a
    /// command arrives or `timeout` passes; `Ok(None)` on timeout.
    fn wait_command(&mut self, timeout: Duration) -> Result<Option<VelocityCommand>, LinkError>;

    /// This end's counters.
    fn stats(&self) -> LinkStats;
}

impl<T: PayloadLink + ?Sized> PayloadLink for Box<T> {
    fn try_recv_state(&mut self) -> Result<Option<StateSample>, LinkError> {
        (**self).try_recv_state()
    }
    fn wait_state(&mut self, timeout: Duration) -> Result<Option<StateSample>, LinkError> {
        (**self).wait_state(timeout)
    }
    fn send_command(&mut self, cmd: &VelocityCommand) -> Result<(), LinkError> {
        (**self).send_command(cmd)
    }
    fn stats(&self) -> LinkStats {
        (**self).stats()
    }
}

impl<T: PlantEndpoint + ?Sized> PlantEndpoint for Box<T> {
    fn publish_state(&mut self, s: &StateSample) -> Result<(), LinkError> {
        (**self).publish_state(s)
    }
    fn try_recv_command(&mut self) -> Result<Option<VelocityCommand>, LinkError> {
        (**self).try_recv_command()
    }
    fn wait_command(&mut self, timeout: Duration) -> Result<Option<VelocityCommand>, LinkError> {
        (**self).wait_command(timeout)
    }
    fn stats(&self) -> LinkStats {
        (**self).stats()
    }
}

/// Time left until `deadline`, `None` once it has passed. No deadline (a timeout too large to
/// represent) waits in chunks of an hour.
pub(crate) fn time_left(deadline: Option<std::time::Instant>) -> Option<Duration> {
    match deadline {
        None => Some(Duration::from_secs(3600)),
        Some(d) => d
            .checked_duration_since(std::time::Instant::now())
            .filter(|l| !l.is_zero()),
    }
}
