//! The one conformance suite, run against every implementation of the plant link.

mod suite;

use std::time::Duration;

use link::{Namespace, mem, shm, udp};
use suite::Fixture;

/// The same UAV id everywhere: isolation must come from the namespace, not the id.
const UAV: u32 = 25600;

fn mem_fixture() -> Fixture<mem::MemPayloadLink, mem::MemPlantEndpoint> {
    let (payload, plant) = mem::pair();
    Fixture {
        payload,
        plant,
        resources: Box::new(Vec::new),
        has_files: false,
    }
}

fn shm_fixture() -> Fixture<shm::ShmPayloadLink, shm::ShmPlantEndpoint> {
    let ns = Namespace::unique();
    let plant = shm::ShmPlantEndpoint::create(&ns, UAV).unwrap();
    let payload = shm::ShmPayloadLink::open(&ns, UAV).unwrap();
    Fixture {
        payload,
        plant,
        resources: Box::new(move || ns.resource_files()),
        has_files: true,
    }
}

fn udp_fixture() -> Fixture<udp::UdpPayloadLink, udp::UdpPlantEndpoint> {
    let key = proto::Key::from_bytes([0x5a; 32]);
    let bridge = udp::UdpBridge::bind("127.0.0.1:0".parse().unwrap(), Some(key.clone())).unwrap();
    let mut plant = bridge.endpoint(UAV).unwrap();
    let payload =
        udp::UdpPayloadLink::connect(bridge.local_addr().unwrap(), UAV, Some(key)).unwrap();
    // The bridge learns where the board is from its hello.
    let peer = plant.wait_peer(Duration::from_secs(20)).unwrap();
    let board_port = payload.local_addr().unwrap().port();
    assert_eq!(peer.map(|p| p.port()), Some(board_port));
    Fixture {
        payload,
        plant,
        resources: Box::new(Vec::new),
        has_files: false,
    }
}

conformance!(mem_link, mem_fixture);
conformance!(udp_link, udp_fixture);
conformance!(shm_link, shm_fixture);
