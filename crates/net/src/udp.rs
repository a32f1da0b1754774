//! UDP sockets for the swarm: unicast endpoints and multicast groups.

use std::io;
use std::net::{Ipv4Addr, SocketAddr, SocketAddrV4, UdpSocket};

use socket2::{Domain, Protocol, SockAddr, Socket, Type};

/// Largest datagram any swarm-hil process sends or accepts (a UDP payload over IPv4).
pub const MAX_DATAGRAM: usize = 65_507;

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
/// eight payloads on a bench PC all hear the GCS.
pub fn multicast_receiver(group: SocketAddrV4, interface: Ipv4Addr) -> io::Result<UdpSocket> {
    let socket = Socket::new(Domain::IPV4, Type::DGRAM, Some(Protocol::UDP))?;
    socket.set_reuse_address(true)?;
    socket.set_reuse_port(true)?;
    socket.set_recv_buffer_size(RECV_BUFFER)?;
    socket.bind(&SockAddr::from(SocketAddrV4::new(
        Ipv4Addr::UNSPECIFIED,
        group.port(),
    )))?;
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

/// Receives on `socket` in a thread of its own, handing each datagram (with its source) to
/// `tx` after `wrap`; the thread ends when the receiving side is dropped or the socket fails.
pub fn spawn_receiver<T: Send + 'static>(
    name: &str,
    socket: UdpSocket,
    tx: std::sync::mpsc::Sender<T>,
    wrap: fn(Vec<u8>, SocketAddr) -> T,
) -> io::Result<()> {
    std::thread::Builder::new()
        .name(name.to_string())
        .spawn(move || {
            let mut buf = vec![0u8; MAX_DATAGRAM];
            while let Ok((n, src)) = socket.recv_from(&mut buf) {
                if tx.send(wrap(buf[..n].to_vec(), src)).is_err() {
                    return;
                }
            }
        })?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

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
