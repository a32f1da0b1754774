//! Payload side of the UDP bridge, on the remote board.

use std::io::ErrorKind;
use std::net::{Ipv4Addr, Ipv6Addr, SocketAddr, UdpSocket};
use std::time::{Duration, Instant};

use proto::Key;

use super::bridge::is_transient;
use super::codec::{Incoming, Opener, Sealer};
use super::{HELLO_INTERVAL, RECV_BUF};
use crate::error::{LinkError, OpenError};
use crate::{LinkStats, PayloadLink, StateSample, VelocityCommand, time_left};

/// Payload side of one UAV's link to a plant's [`UdpBridge`](super::UdpBridge).
#[derive(Debug)]
pub struct UdpPayloadLink {
    /// Connected to the bridge, so the OS drops datagrams from anyone else.
    socket: UdpSocket,
    id: u32,
    key: Option<Key>,
    opener: Opener,
    sealer: Sealer,
    hello_sealer: Sealer,
    hellos: u64,
    last_hello: Instant,
    stats: LinkStats,
}

impl UdpPayloadLink {
    /// Connects UAV `id` to the bridge at `plant` from an ephemeral local port, and says hello.
    pub fn connect(plant: SocketAddr, id: u32, key: Option<Key>) -> Result<Self, OpenError> {
        let any: SocketAddr = match plant {
            SocketAddr::V4(_) => (Ipv4Addr::UNSPECIFIED, 0).into(),
            SocketAddr::V6(_) => (Ipv6Addr::UNSPECIFIED, 0).into(),
        };
        Self::connect_from(any, plant, id, key)
    }

    /// Like [`connect`](Self::connect), from a given local address (e.g. one interface).
    pub fn connect_from(
        local: SocketAddr,
        plant: SocketAddr,
        id: u32,
        key: Option<Key>,
    ) -> Result<Self, OpenError> {
        let sock_err = |addr: SocketAddr| {
            move |source| OpenError::Socket {
                addr: addr.to_string(),
                source,
            }
        };
        let socket = UdpSocket::bind(local).map_err(sock_err(local))?;
        socket.connect(plant).map_err(sock_err(plant))?;
        let mut link = Self {
            socket,
            id,
            opener: Opener::new(key.clone()),
            key,
            sealer: Sealer::default(),
            hello_sealer: Sealer::default(),
            hellos: 0,
            last_hello: Instant::now(),
            stats: LinkStats::default(),
        };
        // The bridge may not be up yet: a refused hello is repeated later, not an error.
        if let Err(e) = link.say_hello() {
            tracing::debug!(uav = id, "first hello to the plant bridge failed: {e}");
        }
        Ok(link)
    }

    /// The local address the board sends from.
    pub fn local_addr(&self) -> Result<SocketAddr, LinkError> {
        Ok(self.socket.local_addr()?)
    }

    /// Datagrams dropped by the verifier, by reason.
    pub fn rejects(&self) -> proto::RejectCounters {
        self.opener.rejects()
    }

    fn say_hello(&mut self) -> Result<(), LinkError> {
        let bytes = self
            .hello_sealer
            .hello(self.id, self.hellos, self.key.as_ref())?;
        self.hellos += 1;
        self.last_hello = Instant::now();
        match self.socket.send(&bytes) {
            Ok(_) => Ok(()),
            Err(e) if is_transient(&e) => Ok(()),
            Err(e) => Err(e.into()),
        }
    }

    fn hello_if_due(&mut self) -> Result<(), LinkError> {
        if self.last_hello.elapsed() >= HELLO_INTERVAL {
            self.say_hello()?;
        }
        Ok(())
    }

    /// Reads everything the socket holds and returns the newest valid state sample.
    fn drain(&mut self) -> Result<Option<StateSample>, LinkError> {
        self.socket.set_nonblocking(true)?;
        let mut latest = None;
        let mut buf = [0u8; RECV_BUF];
        loop {
            match self.socket.recv(&mut buf) {
                Ok(n) => {
                    if let Some(s) = self.accept(&buf[..n]) {
                        if latest.is_some() {
                            self.stats.superseded += 1;
                        }
                        latest = Some(s);
                    }
                }
                Err(e) if e.kind() == ErrorKind::WouldBlock => break,
                Err(e) if is_transient(&e) => {}
                Err(e) => return Err(e.into()),
            }
        }
        Ok(latest)
    }

    /// The state sample in a datagram, if it verifies and is this UAV's.
    fn accept(&mut self, bytes: &[u8]) -> Option<StateSample> {
        match self.opener.open(bytes) {
            Ok((sender, Incoming::State(s))) if sender == self.id => Some(s),
            Ok(_) => {
                self.stats.rejected += 1;
                None
            }
            Err(_) => {
                self.stats.rejected += 1;
                None
            }
        }
    }

    fn deliver(&mut self, s: Option<StateSample>) -> Option<StateSample> {
        if s.is_some() {
            self.stats.received += 1;
            // Samples flow, so the bridge knows us: push the next hello a full interval out.
            self.last_hello = Instant::now();
        }
        s
    }
}

impl PayloadLink for UdpPayloadLink {
    fn try_recv_state(&mut self) -> Result<Option<StateSample>, LinkError> {
        let s = self.drain()?;
        if s.is_none() {
            self.hello_if_due()?;
        }
        Ok(self.deliver(s))
    }

    fn wait_state(&mut self, timeout: Duration) -> Result<Option<StateSample>, LinkError> {
        let deadline = Instant::now().checked_add(timeout);
        let mut buf = [0u8; RECV_BUF];
        loop {
            if let Some(s) = self.drain()? {
                return Ok(self.deliver(Some(s)));
            }
            self.hello_if_due()?;
            let Some(left) = time_left(deadline) else {
                return Ok(None);
            };
            // Sleep in the socket until a datagram, the deadline or the next hello.
            let until_hello = HELLO_INTERVAL.saturating_sub(self.last_hello.elapsed());
            let nap = left.min(until_hello).max(Duration::from_millis(1));
            self.socket.set_nonblocking(false)?;
            self.socket.set_read_timeout(Some(nap))?;
            match self.socket.recv(&mut buf) {
                Ok(n) => {
                    if let Some(first) = self.accept(&buf[..n]) {
                        // Newer ones may have arrived meanwhile.
                        let newest = match self.drain()? {
                            Some(newer) => {
                                self.stats.superseded += 1;
                                newer
                            }
                            None => first,
                        };
                        return Ok(self.deliver(Some(newest)));
                    }
                }
                Err(e) if is_transient(&e) => {}
                Err(e) => return Err(e.into()),
            }
        }
    }

    fn send_command(&mut self, cmd: &VelocityCommand) -> Result<(), LinkError> {
        let bytes = self.sealer.command(self.id, cmd, self.key.as_ref())?;
        match self.socket.send(&bytes) {
            Ok(_) => self.stats.sent += 1,
            // The plant is not listening (yet): like a lost datagram.
            Err(e) if is_transient(&e) => self.stats.unsent += 1,
            Err(e) => return Err(e.into()),
        }
        Ok(())
    }

    fn stats(&self) -> LinkStats {
        self.stats
    }
}
