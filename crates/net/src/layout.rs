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

/// The five UDP ports of a run from `base` (air, bridge, recorder, downlink, uplink).
pub const RUN_PORTS: u16 = 5;

/// The ports the kernel hands to sockets bound to port 0 (Linux's
/// `/proc/sys/net/ipv4/ip_local_port_range`; its default, 32768–60999, when that cannot be
/// read). A run's fixed ports are picked outside it: inside it any process's ephemeral socket —
/// a sender, a recorder link — can take a port between the check that it is free and the bind
/// (a test run failed with "air socket …: Address already in use").
pub fn ephemeral_ports() -> std::ops::RangeInclusive<u16> {
    std::fs::read_to_string("/proc/sys/net/ipv4/ip_local_port_range")
        .ok()
        .and_then(|text| {
            let mut it = text.split_whitespace().map(str::parse::<u16>);
            match (it.next(), it.next()) {
                (Some(Ok(low)), Some(Ok(high))) if low <= high => Some(low..=high),
                _ => None,
            }
        })
        .unwrap_or(32_768..=60_999)
}

/// Picks a base port in `from..to` (a multiple of [`RUN_PORTS`] past `from`), drawn by `draw`,
/// whose run ports are free on `interface` now and clear of the ephemeral ports: `None` after
/// `tries` draws. The draw is random so that parallel runs rarely try the same range first.
pub fn free_run_base(
    interface: Ipv4Addr,
    from: u16,
    to: u16,
    tries: usize,
    mut draw: impl FnMut() -> u64,
) -> Option<u16> {
    let ephemeral = ephemeral_ports();
    // Below the ephemeral range when the window reaches into it; the whole window otherwise.
    let to = if from.saturating_add(RUN_PORTS) <= *ephemeral.start() {
        to.min(*ephemeral.start())
    } else {
        to
    };
    let slots = u64::from(to.saturating_sub(from) / RUN_PORTS);
    if slots == 0 {
        return None;
    }
    (0..tries).find_map(|_| {
        let base = from + (draw() % slots) as u16 * RUN_PORTS;
        run_ports_free(interface, base).then_some(base)
    })
}

/// Whether the run ports from `base` are free on `interface` now: the five UDP ports and the
/// recorder's TCP port.
pub fn run_ports_free(interface: Ipv4Addr, base: u16) -> bool {
    let Some(last) = base.checked_add(RUN_PORTS - 1) else {
        return false;
    };
    (base..=last).all(|p| std::net::UdpSocket::bind((interface, p)).is_ok())
        && std::net::TcpListener::bind(RunLayout::on(interface, base).recorder).is_ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_free_base_is_below_the_ephemeral_ports_and_free() {
        let mut n = 0u64;
        let base = free_run_base(Ipv4Addr::LOCALHOST, 20_000, 60_000, 64, || {
            n += 7919;
            n
        })
        .expect("a free range");
        let ephemeral = ephemeral_ports();
        assert!(base + RUN_PORTS <= *ephemeral.start() || *ephemeral.start() <= 20_005);
        assert_eq!((base - 20_000) % RUN_PORTS, 0);
        assert!(run_ports_free(Ipv4Addr::LOCALHOST, base));
    }

    #[test]
    fn a_taken_port_is_not_free_and_a_range_past_65535_never_is() {
        let held = std::net::UdpSocket::bind((Ipv4Addr::LOCALHOST, 0)).unwrap();
        let port = held.local_addr().unwrap().port();
        assert!(!run_ports_free(Ipv4Addr::LOCALHOST, port));
        assert!(!run_ports_free(Ipv4Addr::LOCALHOST, 65_533));
        assert_eq!(free_run_base(Ipv4Addr::LOCALHOST, 100, 104, 8, || 0), None);
    }
}
