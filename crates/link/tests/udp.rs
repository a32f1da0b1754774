//! UDP-bridge behaviour beyond the conformance suite: hostile datagrams, keys, hellos.

use std::net::{SocketAddr, UdpSocket};
use std::thread;
use std::time::{Duration, SystemTime, UNIX_EPOCH};

use link::udp::{UdpBridge, UdpPayloadLink};
use link::{LinkError, OpenError, PayloadLink, PlantEndpoint, StateSample, VelocityCommand};
use proto::{Key, Message};

const WATCHDOG: Duration = Duration::from_secs(20);
const QUIET: Duration = Duration::from_millis(200);

fn key(b: u8) -> Key {
    Key::from_bytes([b; 32])
}

fn local() -> SocketAddr {
    "127.0.0.1:0".parse().unwrap()
}

fn now_us() -> u64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .unwrap()
        .as_micros() as u64
}

fn sample(seq: u64) -> StateSample {
    StateSample {
        t_s: seq as f64,
        position: [1.0, 2.0, 3.0],
        velocity: [4.0, 5.0, 6.0],
        seq,
    }
}

fn command(seq: u64) -> VelocityCommand {
    VelocityCommand {
        t_s: seq as f64,
        velocity: [1.0, 0.0, 0.0],
        seq,
    }
}

fn wire_command(sender: u32, seq: u64, k: Option<&Key>) -> Vec<u8> {
    let msg = Message::VelocityCommand(proto::uav_to_plant::VelocityCommand {
        t_s: 1.0,
        velocity: [9.0, 9.0, 9.0],
    });
    proto::encode(sender, seq, now_us(), &msg, k).unwrap()
}

#[test]
fn hostile_datagrams_to_the_bridge_are_dropped_and_counted() {
    let bridge = UdpBridge::bind(local(), Some(key(1))).unwrap();
    let mut plant = bridge.endpoint(7).unwrap();
    let addr = bridge.local_addr().unwrap();
    let rogue = UdpSocket::bind(local()).unwrap();

    let valid = wire_command(7, 1, Some(&key(1)));
    let garbage: Vec<Vec<u8>> = vec![
        vec![],
        b"SWHL".to_vec(),
        vec![0xff; 1500],
        valid[..valid.len() - 3].to_vec(), // truncated
        wire_command(7, 2, Some(&key(2))), // wrong key
        wire_command(7, 3, None),          // unsigned
    ];
    for g in &garbage {
        rogue.send_to(g, addr).unwrap();
    }
    rogue.send_to(&valid, addr).unwrap();
    rogue.send_to(&valid, addr).unwrap(); // replay

    let got = plant.wait_command(WATCHDOG).unwrap();
    assert_eq!(got.map(|c| (c.seq, c.velocity)), Some((1, [9.0; 3])));
    assert_eq!(plant.wait_command(QUIET).unwrap(), None);
    let st = bridge.stats();
    assert_eq!(st.rejects.total(), garbage.len() as u64 + 1, "{st:?}");
    assert_eq!(st.rejects.replay, 1);
    assert_eq!(st.rejects.bad_tag, 1);
    assert_eq!(st.rejects.unsigned, 1);
}

#[test]
fn hostile_datagrams_to_the_board_are_dropped_and_counted() {
    let fake_plant = UdpSocket::bind(local()).unwrap();
    fake_plant.set_read_timeout(Some(WATCHDOG)).unwrap();
    let mut board =
        UdpPayloadLink::connect(fake_plant.local_addr().unwrap(), 9, Some(key(1))).unwrap();

    // The board says hello first, signed, as UAV 9.
    let mut buf = [0u8; 2048];
    let (n, board_addr) = fake_plant.recv_from(&mut buf).unwrap();
    let (h, msg) = proto::decode(&buf[..n]).unwrap();
    assert_eq!(
        (h.sender, h.signed, msg.kind()),
        (9, true, proto::Kind::BridgeHello)
    );

    let state = |sender: u32, seq: u64, k: Option<&Key>| {
        let msg = Message::State(proto::plant_to_uav::StateSample {
            t_s: 2.0,
            position: [1.0; 3],
            velocity: [0.0; 3],
        });
        proto::encode(sender, seq, now_us(), &msg, k).unwrap()
    };
    let hostile = [
        vec![1, 2, 3],
        state(9, 1, Some(&key(3))),        // wrong key
        state(8, 2, Some(&key(1))),        // another UAV's sample
        wire_command(9, 3, Some(&key(1))), // wrong direction
    ];
    for d in &hostile {
        fake_plant.send_to(d, board_addr).unwrap();
    }
    fake_plant
        .send_to(&state(9, 4, Some(&key(1))), board_addr)
        .unwrap();
    let s = board.wait_state(WATCHDOG).unwrap().unwrap();
    assert_eq!((s.seq, s.t_s), (4, 2.0));
    assert_eq!(board.stats().rejected, hostile.len() as u64);
    assert_eq!(board.rejects().bad_tag, 1);
}

#[test]
fn board_with_the_wrong_key_is_ignored() {
    let bridge = UdpBridge::bind(local(), Some(key(1))).unwrap();
    let mut plant = bridge.endpoint(3).unwrap();
    let mut board = UdpPayloadLink::connect(bridge.local_addr().unwrap(), 3, Some(key(2))).unwrap();
    board.send_command(&command(1)).unwrap();
    assert_eq!(plant.wait_command(QUIET).unwrap(), None);
    assert_eq!(plant.peer().unwrap(), None);
    assert_eq!(bridge.stats().rejects.bad_tag, 2, "hello and command");
}

#[test]
fn unsigned_bridge_works_without_a_key() {
    let bridge = UdpBridge::bind(local(), None).unwrap();
    let mut plant = bridge.endpoint(3).unwrap();
    let mut board = UdpPayloadLink::connect(bridge.local_addr().unwrap(), 3, None).unwrap();
    assert!(plant.wait_peer(WATCHDOG).unwrap().is_some());
    plant.publish_state(&sample(5)).unwrap();
    assert_eq!(board.wait_state(WATCHDOG).unwrap(), Some(sample(5)));
}

#[test]
fn unknown_uav_is_counted_and_ignored() {
    let bridge = UdpBridge::bind(local(), None).unwrap();
    let mut plant = bridge.endpoint(1).unwrap();
    let mut stranger = UdpPayloadLink::connect(bridge.local_addr().unwrap(), 999, None).unwrap();
    stranger.send_command(&command(1)).unwrap();
    assert_eq!(plant.wait_command(QUIET).unwrap(), None);
    assert_eq!(bridge.stats().unknown_sender, 2, "hello and command");
}

#[test]
fn one_endpoint_per_uav_per_bridge() {
    let bridge = UdpBridge::bind(local(), None).unwrap();
    let first = bridge.endpoint(4).unwrap();
    assert!(matches!(
        bridge.endpoint(4),
        Err(OpenError::AlreadyTaken { id: 4, .. })
    ));
    drop(first);
    bridge.endpoint(4).unwrap();
}

#[test]
fn samples_before_the_hello_are_counted_unsent() {
    let bridge = UdpBridge::bind(local(), None).unwrap();
    let mut plant = bridge.endpoint(4).unwrap();
    plant.publish_state(&sample(1)).unwrap();
    assert_eq!((plant.stats().sent, plant.stats().unsent), (0, 1));
}

#[test]
fn non_finite_numbers_are_refused_before_the_wire() {
    let bridge = UdpBridge::bind(local(), None).unwrap();
    let mut plant = bridge.endpoint(4).unwrap();
    let mut bad = sample(1);
    bad.position[0] = f64::NAN;
    assert!(matches!(
        plant.publish_state(&bad),
        Err(LinkError::Encode(_))
    ));
}

#[test]
fn board_that_starts_before_the_plant_is_found_by_its_repeated_hello() {
    // A port nobody listens on yet.
    let addr = UdpSocket::bind(local()).unwrap().local_addr().unwrap();
    let mut board = UdpPayloadLink::connect(addr, 11, None).unwrap();
    let waiter = thread::spawn(move || board.wait_state(WATCHDOG).unwrap());

    let bridge = UdpBridge::bind(addr, None).unwrap();
    let mut plant = bridge.endpoint(11).unwrap();
    assert!(
        plant.wait_peer(WATCHDOG).unwrap().is_some(),
        "no hello came"
    );
    plant.publish_state(&sample(1)).unwrap();
    assert_eq!(waiter.join().unwrap(), Some(sample(1)));
}
