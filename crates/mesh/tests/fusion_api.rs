//! One behaviour of `Fusion` per test: gates, own id, valency, drop, heartbeat shape.

mod harness;

use harness::entry;
use mesh::{ConfigError, DuplicateId, Fusion, FusionConfig};
use proto::uav_to_uav::status;

const CONFIG: FusionConfig = FusionConfig {
    max_age_s: 5.0,
    interval_s: 1.0,
};

fn fusion(id: u32) -> Fusion {
    Fusion::new(id, CONFIG).unwrap()
}

#[test]
fn bad_configs_are_refused() {
    let bad = |max_age_s, interval_s| {
        Fusion::new(
            1,
            FusionConfig {
                max_age_s,
                interval_s,
            },
        )
        .err()
    };
    assert_eq!(bad(5.0, 0.0), Some(ConfigError::BadInterval(0.0)));
    assert!(matches!(
        bad(5.0, f64::NAN),
        Some(ConfigError::BadInterval(_))
    ));
    assert_eq!(
        bad(f64::INFINITY, 1.0),
        Some(ConfigError::BadMaxAge(f64::INFINITY))
    );
    assert_eq!(bad(-1.0, 1.0), Some(ConfigError::BadMaxAge(-1.0)));
    assert_eq!(
        bad(0.5, 1.0),
        Some(ConfigError::MaxAgeBelowInterval {
            max_age_s: 0.5,
            interval_s: 1.0
        })
    );
    assert!(bad(1.0, 1.0).is_none());
}

#[test]
fn received_entries_are_usable_before_the_interval_ends() {
    let mut f = fusion(1);
    let r = f.receive(10.2, 2, &[entry(2, 10.0, [5.0, 0.0, 0.0])]);
    assert_eq!(r.updated, 1);
    let got: Vec<(u32, f64)> = f.neighbours(10.5).map(|(e, age)| (e.id, age)).collect();
    assert_eq!(got, vec![(2, 0.5)]);
    // ... but the valency is the last completed interval's.
    assert_eq!(f.valency(), 0);
    f.end_interval(11.0);
    assert_eq!(f.valency(), 1);
}

#[test]
fn valency_counts_distinct_senders_of_the_last_interval() {
    let mut f = fusion(1);
    for sender in [2, 3, 2, 2, 4] {
        f.receive(1.0, sender, &[entry(sender, 1.0, [0.0; 3])]);
    }
    let r = f.end_interval(1.5);
    assert_eq!((r.valency, r.total_known, r.entries_received), (3, 4, 5));
    // A silent interval: nobody heard, entries still known (not too old yet).
    let r = f.end_interval(2.5);
    assert_eq!((r.valency, r.total_known, r.entries_received), (0, 4, 0));
}

#[test]
fn older_entries_never_replace_newer_ones_across_intervals() {
    let mut f = fusion(1);
    f.receive(3.0, 2, &[entry(9, 3.0, [3.0, 0.0, 0.0])]);
    f.end_interval(3.5);
    let r = f.receive(4.0, 3, &[entry(9, 2.0, [2.0, 0.0, 0.0])]);
    assert_eq!((r.updated, r.not_newer), (0, 1));
    f.end_interval(4.5);
    assert_eq!(f.get(9).map(|e| e.position[0]), Some(3.0));
}

#[test]
fn stale_future_and_non_finite_entries_are_refused() {
    let mut f = fusion(1);
    let mut nan = entry(5, 10.0, [0.0; 3]);
    nan.velocity[1] = f64::NAN;
    let r = f.receive(
        10.0,
        2,
        &[
            entry(3, 4.9, [0.0; 3]),  // 5.1 s old > 5 s
            entry(4, 11.5, [0.0; 3]), // 1.5 s ahead > one interval
            nan,
            entry(6, 5.0, [0.0; 3]),  // exactly max age: kept
            entry(7, 10.9, [0.0; 3]), // a sender slightly ahead: kept
        ],
    );
    assert_eq!((r.stale, r.future, r.invalid, r.updated), (1, 1, 1, 2));
    assert!(f.get(3).is_none() && f.get(4).is_none() && f.get(5).is_none());
    let ages: Vec<(u32, f64)> = {
        let mut v: Vec<_> = f.neighbours(10.0).map(|(e, a)| (e.id, a)).collect();
        v.sort_by_key(|p| p.0);
        v
    };
    assert_eq!(ages, vec![(6, 5.0), (7, 10.0 - 10.9)]);
}

#[test]
fn entries_older_than_max_age_are_dropped_and_not_revived() {
    let mut f = fusion(1);
    f.receive(0.0, 2, &[entry(2, 0.0, [0.0; 3]), entry(3, 1.0, [0.0; 3])]);
    assert!(f.end_interval(5.0).dropped.is_empty());
    assert_eq!(f.end_interval(5.5).dropped, vec![2]);
    assert_eq!(f.total_known(), 2);
    // A late relay of the dropped entry is refused, even with a clock that went back.
    let r = f.receive(4.0, 3, &[entry(2, 0.0, [0.0; 3])]);
    assert_eq!(r.stale, 1);
    assert!(f.get(2).is_none());
    assert_eq!(f.now_s(), 5.5);
    // Between intervals, neighbours() already hides entries past the age.
    assert_eq!(f.neighbours(6.5).count(), 0);
    assert_eq!(f.end_interval(6.5).dropped, vec![3]);
}

#[test]
fn own_entry_always_wins_and_relayed_copies_are_no_conflict() {
    let mut f = fusion(1);
    f.update_own(entry(99, 1.0, [1.0, 0.0, 0.0])); // id is forced to the own id
    assert_eq!(f.get(1).map(|e| e.id), Some(1));
    let mut mine = f.heartbeat(10)[0];
    mine.valency = 3; // fields filled by the heartbeat do not matter
    let r = f.receive(1.5, 2, &[entry(2, 1.5, [0.0; 3]), mine]);
    assert_eq!((r.own_relayed, r.updated, r.conflict), (1, 1, None));
    assert_eq!(f.get(1).map(|e| e.position[0]), Some(1.0));
    assert!(!f.duplicate_id_conflict());
}

#[test]
fn another_board_with_the_own_id_is_a_conflict() {
    let mut f = fusion(1);
    f.update_own(entry(1, 1.0, [1.0, 0.0, 0.0]));
    let r = f.receive(1.5, 2, &[entry(1, 1.4, [50.0, 0.0, 0.0])]);
    assert_eq!(
        r.conflict,
        Some(DuplicateId::ForeignOwnEntry { gps_time_s: 1.4 })
    );
    assert_eq!(f.get(1).map(|e| e.position[0]), Some(1.0), "own entry kept");
    assert!(f.duplicate_id_conflict());
    f.update_own(entry(1, 2.0, [1.0, 0.0, 0.0]));
    assert_ne!(f.heartbeat(5)[0].status & status::DUPLICATE_ID, 0);
    // The flag clears max_age_s after the last conflict.
    f.end_interval(6.6);
    assert!(!f.duplicate_id_conflict());
    assert_eq!(f.heartbeat(5)[0].status & status::DUPLICATE_ID, 0);
}

#[test]
fn own_entries_from_before_a_restart_are_no_conflict() {
    let mut f = fusion(1);
    f.update_own(entry(1, 10.0, [1.0, 0.0, 0.0]));
    // A neighbour still relays what this UAV sent before it restarted.
    let r = f.receive(10.2, 2, &[entry(1, 9.0, [0.0; 3])]);
    assert_eq!((r.own_relayed, r.conflict), (1, None));
}

#[test]
fn datagram_from_the_own_id() {
    let mut f = fusion(1);
    f.update_own(entry(1, 1.0, [1.0, 0.0, 0.0]));
    let hb = f.heartbeat(10);
    // The own broadcast looped back (multicast loopback): ignored, no conflict, not a neighbour.
    let r = f.receive(1.1, 1, &hb);
    assert!(r.own_echo && r.conflict.is_none());
    // Someone else sending as id 1.
    let r = f.receive(
        1.2,
        1,
        &[entry(1, 1.2, [9.0, 0.0, 0.0]), entry(4, 1.2, [0.0; 3])],
    );
    assert_eq!(r.conflict, Some(DuplicateId::SenderIsOwnId));
    assert_eq!(r.updated, 1, "its other entries are still used");
    assert_eq!(f.end_interval(1.5).valency, 0);
}

#[test]
fn heartbeat_shape() {
    let mut f = fusion(1);
    assert!(
        f.heartbeat(10).is_empty(),
        "no own state yet: nothing to send"
    );
    f.update_own(entry(1, 3.0, [0.0; 3]));
    for id in [40, 20, 30] {
        f.receive(3.0, id, &[entry(id, 3.0, [0.0; 3])]);
    }
    f.end_interval(3.5);
    let hb = f.heartbeat(10);
    let ids: Vec<u32> = hb.iter().map(|e| e.id).collect();
    assert_eq!(ids, vec![1, 20, 30, 40]);
    assert_eq!((hb[0].valency, hb[0].total_known), (3, 4));
    assert_eq!(f.heartbeat(1).len(), 1);
    assert!(f.heartbeat(0).is_empty());
    assert_eq!(f.heartbeat(3).len(), 3);
}

#[test]
fn non_finite_own_state_keeps_the_last_good_one() {
    let mut f = fusion(1);
    f.update_own(entry(1, 3.0, [2.0, 0.0, 0.0]));
    f.update_own(entry(1, 4.0, [f64::NAN, 0.0, 0.0]));
    assert_eq!(f.get(1).map(|e| e.gps_time_s), Some(3.0));
}
