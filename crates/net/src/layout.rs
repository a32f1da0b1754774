//! Where each process of a run listens. `hil run` derives it from one base port, so two runs
//! (or two parallel tests) with different base ports never hear each other.

use std::net::{Ipv4Addr, SocketAddr, SocketAddrV4};

/// The addresses of one run.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RunLayout {
    /// The air emulator (in the plant process): payloads send heartbeats here.
    pub air: SocketAddr,
    /// The plant's UDP bridge for remote boards.
    pub bridge: SocketAddr,
    /// The recorder: TCP for the recorder links (plant tap, decisions, copies of what the
    /// payloads and the GCS send), UDP for plain datagrams.
    pub recorder: SocketAddr,
    /// GCS → UAVs multicast group.
    pub downlink: SocketAddrV4,
    /// UAVs → GCS (status and heartbeats as sent) multicast group.
    pub uplink: SocketAddrV4,
    /// Interface of the multicast groups.
    pub interface: Ipv4Addr,
}

impl RunLayout {
    /// Everything on loopback, on the five ports from `base`. The groups' addresses carry the
    /// base port too, so runs differ in group and port.
    pub fn local(base: u16) -> Self {
        Self::on(Ipv4Addr::LOCALHOST, base)
    }

    /// The same on the interface with address `interface` (the bench PC's LAN address, so
    /// boards on the LAN reach the air, the bridge and the groups).
    pub fn on(interface: Ipv4Addr, base: u16) -> Self {
        let [hi, low] = base.to_be_bytes();
        Self {
            air: SocketAddr::from((interface, base)),
            bridge: SocketAddr::from((interface, base + 1)),
            recorder: SocketAddr::from((interface, base + 2)),
            downlink: SocketAddrV4::new(Ipv4Addr::new(239, 255, hi, low), base + 3),
            uplink: SocketAddrV4::new(Ipv4Addr::new(239, 254, hi, low), base + 4),
            interface,
        }
    }
}
