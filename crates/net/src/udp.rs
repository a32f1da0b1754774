//! UDP sockets for the swarm: unicast endpoints and multicast groups.

use std::io;
use std::net::{Ipv4Addr, SocketAddr, SocketAddrV4, UdpSocket};

use socket2::{Domain, Protocol, SockAddr, Socket, Type};

use crate::source_limit::{Limiter, SourceLimit};

/// Largest UDP payload over IPv4: the size of every receive buffer. A swarm message is at most
/// [`proto::MAX_DATAGRAM`] (smaller), so a longer datagram arrives whole and is rejected as too
/// big by the decoder instead of being silently truncated to a valid-looking prefix.
pub const MAX_UDP_PAYLOAD: usize = 65_507;
const _: () = assert!(proto::MAX_DATAGRAM < MAX_UDP_PAYLOAD);

/// Receive buffers are large so a burst (a heartbeat to every UAV at once) is not dropped.
const RECV_BUFFER: usize = 4 << 20;

/// A unicast socket bound to `addr` (port 0: any free port).
pub fn unicast(addr: SocketAddr) -> io::Result<UdpSocket> {
    let socket = Socket::new(Domain::for_address(addr), Type::DGRAM, Some(Protocol::UDP))?;
    socket.set_recv_buffer_size(RECV_BUFFER)?;
    socket.bind(&SockAddr::from(addr))?;
    Ok(socket.into())
}

/// A socket that receives the multicast `group` on the interface with address `interface`.
///
/// Several processes on one host join the same group (SO_REUSEADDR + SO_REUSEPORT), which is how
/// eight payloads on a bench PC all hear the GCS. The socket is bound to the group's address, not
/// to 0.0.0.0: it takes only what is sent to the group, never unicast to its port from any
/// interface.
pub fn multicast_receiver(group: SocketAddrV4, interface: Ipv4Addr) -> io::Result<UdpSocket> {
    let socket = Socket::new(Domain::IPV4, Type::DGRAM, Some(Protocol::UDP))?;
    socket.set_reuse_address(true)?;
    socket.set_reuse_port(true)?;
    socket.set_recv_buffer_size(RECV_BUFFER)?;
    socket.bind(&SockAddr::from(group))?;
    socket.join_multicast_v4(group.ip(), &interface)?;
    Ok(socket.into())
}

/// A socket that sends to multicast groups out of the interface with address `interface`.
pub fn multicast_sender(interface: Ipv4Addr) -> io::Result<UdpSocket> {
    let socket = Socket::new(Domain::IPV4, Type::DGRAM, Some(Protocol::UDP))?;
    socket.set_multicast_if_v4(&interface)?;
    // Receivers on the same host (the bench PC) must hear it too.
    socket.set_multicast_loop_v4(true)?;
    socket.set_multicast_ttl_v4(1)?;
    socket.bind(&SockAddr::from(SocketAddrV4::new(interface, 0)))?;
    Ok(socket.into())
}

/// Datagrams a receiver thread holds for its process's main loop. A flood fills it and the
/// rest is dropped and counted at the socket, instead of queueing without bound: memory stays
/// flat, and what the main loop does get is fresh (a real heartbeat behind a million forged
/// ones would arrive seconds late and be rejected as stale anyway).
pub const RECEIVE_QUEUE: usize = 4096;

/// A bounded channel of [`RECEIVE_QUEUE`] datagrams for [`spawn_receiver`].
pub fn receive_queue<T>() -> (std::sync::mpsc::SyncSender<T>, std::sync::mpsc::Receiver<T>) {
    std::sync::mpsc::sync_channel(RECEIVE_QUEUE)
}

/// What a receiver thread dropped instead of queueing: shared with the thread, read any time.
#[derive(Clone, Debug, Default)]
pub struct ReceiverCounters {
    /// The main loop's queue was full (a flood it could not keep up with).
    pub queue_full: std::sync::Arc<std::sync::atomic::AtomicU64>,
    /// The datagram's source was over its [`SourceLimit`].
    pub rate_limited: std::sync::Arc<std::sync::atomic::AtomicU64>,
}

impl ReceiverCounters {
    /// Datagrams dropped because the queue was full.
    pub fn queue_full(&self) -> u64 {
        self.queue_full.load(std::sync::atomic::Ordering::Relaxed)
    }

    /// Datagrams dropped because their source was over its limit.
    pub fn rate_limited(&self) -> u64 {
        self.rate_limited.load(std::sync::atomic::Ordering::Relaxed)
    }
}

/// Receives on `socket` in a thread of its own, handing each datagram (with its source) to
/// `tx` after `wrap`; the thread ends when the receiving side is dropped or the socket fails.
/// With a `limit`, a datagram from a source over it is dropped first (see
/// [`crate::source_limit`]); when `tx` is full the datagram is dropped. Both are counted in the
/// returned counters.
pub fn spawn_receiver<T: Send + 'static>(
    name: &str,
    socket: UdpSocket,
    tx: std::sync::mpsc::SyncSender<T>,
    wrap: fn(Vec<u8>, SocketAddr) -> T,
    limit: Option<SourceLimit>,
) -> io::Result<ReceiverCounters> {
    use std::sync::atomic::Ordering;
    use std::sync::mpsc::TrySendError;
    let counters = ReceiverCounters::default();
    let kept = counters.clone();
    let mut limiter = limit.map(Limiter::new);
    std::thread::Builder::new()
        .name(name.to_string())
        .spawn(move || {
            let mut buf = vec![0u8; MAX_UDP_PAYLOAD];
            while let Ok((n, src)) = socket.recv_from(&mut buf) {
                if let Some(l) = limiter.as_mut()
                    && !l.admit(src, std::time::Instant::now())
                {
                    kept.rate_limited.fetch_add(1, Ordering::Relaxed);
                    continue;
                }
                match tx.try_send(wrap(buf[..n].to_vec(), src)) {
                    Ok(()) => {}
                    Err(TrySendError::Full(_)) => {
                        kept.queue_full.fetch_add(1, Ordering::Relaxed);
                    }
                    Err(TrySendError::Disconnected(_)) => return,
                }
            }
        })?;
    Ok(counters)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    #[test]
    fn a_full_queue_drops_and_counts_instead_of_growing() {
        let rx = unicast("127.0.0.1:0".parse().unwrap()).unwrap();
        let addr = rx.local_addr().unwrap();
        let (tx, inbox) = std::sync::mpsc::sync_channel(4);
        let dropped = spawn_receiver("test", rx, tx, |b, _| b, None).unwrap();
        let sender = UdpSocket::bind("127.0.0.1:0").unwrap();
        for i in 0..20u8 {
            sender.send_to(&[i], addr).unwrap();
        }
        // Nothing is taken: four wait, the rest is dropped once the thread has read them all.
        let deadline = std::time::Instant::now() + Duration::from_secs(30);
        while dropped.queue_full() < 16 {
            assert!(std::time::Instant::now() < deadline, "never dropped");
            std::thread::sleep(Duration::from_millis(5));
        }
        let kept: Vec<Vec<u8>> = inbox.try_iter().collect();
        assert_eq!(kept, vec![vec![0], vec![1], vec![2], vec![3]]);
    }

    #[test]
    fn a_group_socket_takes_no_unicast_to_its_port() {
        let port = 40_000 + (std::process::id() % 20_000) as u16 + 1;
        let group = SocketAddrV4::new(Ipv4Addr::new(239, 255, 71, 10), port);
        let rx = multicast_receiver(group, Ipv4Addr::LOCALHOST).unwrap();
        rx.set_read_timeout(Some(Duration::from_secs(5))).unwrap();
        let tx = multicast_sender(Ipv4Addr::LOCALHOST).unwrap();
        tx.send_to(b"unicast", (Ipv4Addr::LOCALHOST, port)).unwrap();
        tx.send_to(b"group", group).unwrap();
        // The group's datagram was sent second: had the unicast one been taken, it came first.
        let mut buf = [0u8; 16];
        let (n, _) = rx.recv_from(&mut buf).unwrap();
        assert_eq!(&buf[..n], b"group");
    }

    #[test]
    fn two_receivers_hear_one_multicast_datagram() {
        let port = 40_000 + (std::process::id() % 20_000) as u16;
        let group = SocketAddrV4::new(Ipv4Addr::new(239, 255, 71, 9), port);
        let a = multicast_receiver(group, Ipv4Addr::LOCALHOST).unwrap();
        let b = multicast_receiver(group, Ipv4Addr::LOCALHOST).unwrap();
        let tx = multicast_sender(Ipv4Addr::LOCALHOST).unwrap();
        tx.send_to(b"launch", group).unwrap();
        for rx in [a, b] {
            rx.set_read_timeout(Some(Duration::from_secs(5))).unwrap();
            let mut buf = [0u8; 16];
            let (n, _) = rx.recv_from(&mut buf).unwrap();
            assert_eq!(&buf[..n], b"launch");
        }
    }
}
