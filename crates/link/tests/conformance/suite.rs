//! The conformance suite: every check is a generic function over a fixture factory, and
//! `conformance!` instantiates all of them as tests for one implementation.

use std::path::PathBuf;
use std::thread;
use std::time::Duration;

use link::{PayloadLink, PlantEndpoint, StateSample, VelocityCommand};

/// Long enough to never fire on a loaded machine; it only bounds a hung test.
pub const WATCHDOG: Duration = Duration::from_secs(20);
/// How long a receiver is given to show that nothing arrives.
pub const QUIET: Duration = Duration::from_millis(150);

/// One freshly connected link (its own namespace or sockets) and a way to list its files.
pub struct Fixture<P, E> {
    pub payload: P,
    pub plant: E,
    /// Files the transport keeps on disk for this link (empty for transports without files).
    pub resources: Box<dyn Fn() -> Vec<PathBuf>>,
    /// Whether the transport keeps files while open (then the no-leftover check is meaningful).
    pub has_files: bool,
}

pub fn sample(seq: u64) -> StateSample {
    let k = seq as f64;
    StateSample {
        t_s: 0.1 * k,
        position: [k, -2.0 * k, 60.0 + 0.5 * k],
        velocity: [5.0, -0.25 * k, f64::MIN_POSITIVE],
        seq,
    }
}

pub fn command(seq: u64) -> VelocityCommand {
    let k = seq as f64;
    VelocityCommand {
        t_s: 0.25 * k,
        velocity: [4.0 - k, 1.0e-9 * k, -0.5],
        seq,
    }
}

pub fn samples_arrive_in_order<P: PayloadLink, E: PlantEndpoint>(mut f: Fixture<P, E>) {
    for seq in 1..=20 {
        f.plant.publish_state(&sample(seq)).unwrap();
        let got = f.payload.wait_state(WATCHDOG).unwrap();
        assert_eq!(got, Some(sample(seq)), "sample {seq}");
    }
    assert_eq!(f.payload.try_recv_state().unwrap(), None);
    assert_eq!(f.plant.stats().sent, 20);
    assert_eq!(f.payload.stats().received, 20);
    assert_eq!(f.payload.stats().superseded, 0);
}

pub fn latest_sample_wins<P: PayloadLink, E: PlantEndpoint>(mut f: Fixture<P, E>) {
    for seq in 1..=3 {
        f.plant.publish_state(&sample(seq)).unwrap();
    }
    // A transport with latency may hand out an older sample first, but never an older one
    // after a newer one, and every sample is either read or counted as superseded.
    let mut last = 0;
    while last < 3 {
        let s = f
            .payload
            .wait_state(WATCHDOG)
            .unwrap()
            .expect("sample 3 never came");
        assert!(s.seq > last, "sample {} after {last}", s.seq);
        assert_eq!(s, sample(s.seq));
        last = s.seq;
    }
    assert_eq!(f.payload.try_recv_state().unwrap(), None);
    let st = f.payload.stats();
    assert_eq!(st.received + st.superseded, 3, "{st:?}");
}

pub fn commands_arrive_in_order<P: PayloadLink, E: PlantEndpoint>(mut f: Fixture<P, E>) {
    for seq in 1..=10 {
        f.payload.send_command(&command(seq)).unwrap();
    }
    for seq in 1..=10 {
        let got = f.plant.wait_command(WATCHDOG).unwrap();
        assert_eq!(got, Some(command(seq)), "command {seq}");
    }
    assert_eq!(f.plant.try_recv_command().unwrap(), None);
    assert_eq!(f.payload.stats().sent, 10);
    assert_eq!(f.plant.stats().received, 10);
}

pub fn waits_time_out_when_nothing_is_sent<P: PayloadLink, E: PlantEndpoint>(mut f: Fixture<P, E>) {
    assert_eq!(f.payload.wait_state(QUIET).unwrap(), None);
    assert_eq!(f.plant.wait_command(QUIET).unwrap(), None);
    assert_eq!(f.payload.wait_state(Duration::ZERO).unwrap(), None);
    // The link still works after a timeout.
    f.plant.publish_state(&sample(1)).unwrap();
    assert_eq!(f.payload.wait_state(WATCHDOG).unwrap(), Some(sample(1)));
}

pub fn wait_wakes_when_a_sample_comes<P, E>(f: Fixture<P, E>)
where
    P: PayloadLink + Send + 'static,
    E: PlantEndpoint + Send + 'static,
{
    let Fixture {
        mut payload,
        mut plant,
        ..
    } = f;
    let sender = thread::spawn(move || {
        thread::sleep(QUIET);
        plant.publish_state(&sample(42)).unwrap();
        plant
    });
    // Returns the sample, not a timeout: the waiter was woken (the watchdog is 20 s).
    assert_eq!(payload.wait_state(WATCHDOG).unwrap(), Some(sample(42)));
    let mut plant = sender.join().unwrap();

    let sender = thread::spawn(move || {
        thread::sleep(QUIET);
        payload.send_command(&command(7)).unwrap();
        payload
    });
    assert_eq!(plant.wait_command(WATCHDOG).unwrap(), Some(command(7)));
    sender.join().unwrap();
}

pub fn links_do_not_see_each_other<P: PayloadLink, E: PlantEndpoint>(
    mut a: Fixture<P, E>,
    mut b: Fixture<P, E>,
) {
    a.plant.publish_state(&sample(1)).unwrap();
    b.plant.publish_state(&sample(2)).unwrap();
    a.payload.send_command(&command(3)).unwrap();
    b.payload.send_command(&command(4)).unwrap();
    assert_eq!(a.payload.wait_state(WATCHDOG).unwrap(), Some(sample(1)));
    assert_eq!(b.payload.wait_state(WATCHDOG).unwrap(), Some(sample(2)));
    assert_eq!(a.plant.wait_command(WATCHDOG).unwrap(), Some(command(3)));
    assert_eq!(b.plant.wait_command(WATCHDOG).unwrap(), Some(command(4)));
    assert_eq!(a.payload.wait_state(QUIET).unwrap(), None);
    assert_eq!(b.payload.wait_state(QUIET).unwrap(), None);
    assert_eq!(a.plant.wait_command(QUIET).unwrap(), None);
    assert_eq!(b.plant.wait_command(QUIET).unwrap(), None);
}

pub fn nothing_left_after_drop<P: PayloadLink, E: PlantEndpoint>(mut f: Fixture<P, E>) {
    f.plant.publish_state(&sample(1)).unwrap();
    f.payload.send_command(&command(1)).unwrap();
    assert!(f.payload.wait_state(WATCHDOG).unwrap().is_some());
    assert!(f.plant.wait_command(WATCHDOG).unwrap().is_some());
    let resources = f.resources;
    if f.has_files {
        assert!(!resources().is_empty(), "an open link should have files");
    }
    drop(f.payload);
    drop(f.plant);
    assert_eq!(resources(), Vec::<PathBuf>::new());
}

/// Instantiates every check of the suite as a test, for one fixture factory.
#[macro_export]
macro_rules! conformance {
    ($name:ident, $factory:expr) => {
        mod $name {
            use super::*;
            #[test]
            fn samples_arrive_in_order() {
                suite::samples_arrive_in_order($factory());
            }
            #[test]
            fn latest_sample_wins() {
                suite::latest_sample_wins($factory());
            }
            #[test]
            fn commands_arrive_in_order() {
                suite::commands_arrive_in_order($factory());
            }
            #[test]
            fn waits_time_out_when_nothing_is_sent() {
                suite::waits_time_out_when_nothing_is_sent($factory());
            }
            #[test]
            fn wait_wakes_when_a_sample_comes() {
                suite::wait_wakes_when_a_sample_comes($factory());
            }
            #[test]
            fn links_do_not_see_each_other() {
                suite::links_do_not_see_each_other($factory(), $factory());
            }
            #[test]
            fn nothing_left_after_drop() {
                suite::nothing_left_after_drop($factory());
            }
        }
    };
}
