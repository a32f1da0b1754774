//! iceoryx2-specific behaviour beyond the conformance suite.

use std::time::Duration;

use link::shm::{ShmPayloadLink, ShmPlantEndpoint};
use link::{Namespace, OpenError, PayloadLink, PlantEndpoint, StateSample};

const WATCHDOG: Duration = Duration::from_secs(20);

fn sample(seq: u64) -> StateSample {
    StateSample {
        t_s: seq as f64 * 0.1,
        position: [1.0, 2.0, 3.0],
        velocity: [0.0; 3],
        seq,
    }
}

#[test]
fn second_plant_or_payload_for_one_uav_is_refused() {
    let ns = Namespace::unique();
    let _plant = ShmPlantEndpoint::create(&ns, 110).unwrap();
    let _payload = ShmPayloadLink::open(&ns, 110).unwrap();
    assert!(matches!(
        ShmPlantEndpoint::create(&ns, 110),
        Err(OpenError::AlreadyTaken {
            side: "plant",
            id: 110,
            ..
        })
    ));
    assert!(matches!(
        ShmPayloadLink::open(&ns, 110),
        Err(OpenError::AlreadyTaken {
            side: "payload",
            id: 110,
            ..
        })
    ));
    // Other UAVs of the run are unaffected.
    let _other = ShmPlantEndpoint::create(&ns, 111).unwrap();
}

#[test]
fn payload_may_start_before_the_plant() {
    let ns = Namespace::unique();
    let mut payload = ShmPayloadLink::open(&ns, 102).unwrap();
    assert_eq!(payload.try_recv_state().unwrap(), None);
    let mut plant = ShmPlantEndpoint::create(&ns, 102).unwrap();
    plant.publish_state(&sample(1)).unwrap();
    assert_eq!(payload.wait_state(WATCHDOG).unwrap(), Some(sample(1)));
}

#[test]
fn latest_sample_is_exact_in_shared_memory() {
    // Unlike UDP, shared memory has no latency: the first read after three sends is the third.
    let ns = Namespace::unique();
    let mut plant = ShmPlantEndpoint::create(&ns, 1).unwrap();
    let mut payload = ShmPayloadLink::open(&ns, 1).unwrap();
    for seq in 1..=3 {
        plant.publish_state(&sample(seq)).unwrap();
    }
    assert_eq!(payload.try_recv_state().unwrap(), Some(sample(3)));
    assert_eq!(payload.stats().superseded, 2);
}

#[test]
fn endpoints_can_move_between_threads() {
    fn is_send<T: Send>(_: &T) {}
    let ns = Namespace::unique();
    let plant = ShmPlantEndpoint::create(&ns, 5).unwrap();
    let payload = ShmPayloadLink::open(&ns, 5).unwrap();
    is_send(&plant);
    is_send(&payload);
}

#[test]
fn the_namespace_files_are_private_to_the_user() {
    use std::os::unix::fs::PermissionsExt;
    let ns = Namespace::unique();
    let _plant = ShmPlantEndpoint::create(&ns, 7).unwrap();
    let _payload = ShmPayloadLink::open(&ns, 7).unwrap();
    let files = ns.resource_files();
    assert!(!files.is_empty());
    let open: Vec<_> = files
        .iter()
        .filter_map(|f| {
            let mode = std::fs::metadata(f).ok()?.permissions().mode() & 0o777;
            (mode & 0o077 != 0).then(|| format!("{} {mode:o}", f.display()))
        })
        .collect();
    assert!(open.is_empty(), "files others may open: {open:#?}");
}
