//! The UDP plant bridge, for a payload on a remote board.
//!
//! The plant binds one [`UdpBridge`] socket and takes a [`UdpPlantEndpoint`] per remote UAV from
//! it. The board's [`UdpPayloadLink`] sends a `BridgeHello` to the bridge (again every
//! [`HELLO_INTERVAL`] while no state arrives, since UDP may lose it), which tells the bridge the
//! board's address; from then on the bridge sends that UAV's state samples there, and the board
//! sends its commands to the bridge. Every datagram is a proto envelope, HMAC-signed when a swarm
//! key is given; a datagram that fails to decode or verify is dropped and counted, never a panic
//! nor an error for the caller.
//!
//! With a key, only authenticated datagrams can set where a UAV's samples go. Without one, anyone
//! on the network can redirect them: use a key on a shared LAN.

mod board;
mod bridge;
mod codec;

use std::time::Duration;

pub use board::UdpPayloadLink;
pub use bridge::{BridgeStats, UdpBridge, UdpPlantEndpoint};

/// How often a board repeats its hello while it receives no state.
pub const HELLO_INTERVAL: Duration = Duration::from_secs(1);

/// Largest datagram the bridge reads; its messages are about 100 bytes.
const RECV_BUF: usize = 2048;
