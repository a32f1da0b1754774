//! Paper Case 3: UAV 1's radio fails from 75 s to 77 s. The air emulator must drop exactly the
//! copies that involve UAV 1 in that window, and deliver them outside it; the swarm keeps its
//! separation through the outage.

mod common;

use std::time::Duration;

#[test]
fn case3_outage_drops_uav1_heartbeats_only_in_its_window() {
    let out = common::out_dir("case3");
    let r = common::run_hil(
        &common::run_args(Some("paper-case3"), &out, &[]),
        &out,
        Duration::from_secs(400),
    );
    common::assert_run_left_nothing(&out);
    let s = common::summary(&out);
    assert_eq!(
        s["violations"].as_array().map(Vec::len),
        Some(0),
        "{:#}",
        s["violations"]
    );
    let min = s["min_separation_m"]["horizontal"]
        .as_f64()
        .expect("a minimum separation");
    assert!(min >= 15.0, "minimum separation {min} m");

    let (window_from, window_to) = (75.0, 77.0);
    // Reports at the window's edges (within one plant step) may go either way.
    let edge = 0.11;
    let mut dropped_from = 0;
    let mut dropped_to = 0;
    let mut delivered_around = 0;
    use proto::air_to_recorder::{AirReport, DropReason, Outcome};
    let reports: Vec<AirReport> = common::recording(&out)
        .iter()
        .filter(|m| m.topic == record::topics::AIR_DELIVERY)
        .map(|m| m.json().expect("air report JSON"))
        .collect();
    // The air learns a UAV's address from the UAV's own first heartbeat: until then a copy for
    // it cannot be addressed, and only until then.
    let mut first_heard = std::collections::BTreeMap::new();
    for r in &reports {
        first_heard.entry(r.from).or_insert(r.t_s);
    }
    for r in reports {
        if r.outcome == Outcome::Dropped(DropReason::ReceiverUnknown) {
            let heard = first_heard.get(&r.to).copied().unwrap_or(f64::INFINITY);
            assert!(heard >= r.t_s, "{} was heard at {heard} s: {r:?}", r.to);
            continue;
        }
        if r.from != 1 && r.to != 1 {
            continue;
        }
        let inside = r.t_s > window_from + edge && r.t_s < window_to - edge;
        let outside = r.t_s < window_from - edge || r.t_s > window_to + edge;
        if inside {
            let want = if r.from == 1 {
                DropReason::SenderOutage
            } else {
                DropReason::ReceiverOutage
            };
            assert_eq!(r.outcome, Outcome::Dropped(want), "in the outage: {r:?}");
            if r.from == 1 {
                dropped_from += 1;
            } else {
                dropped_to += 1;
            }
        } else if outside {
            assert!(
                matches!(r.outcome, Outcome::Delivered { .. }),
                "outside the outage (full topology, no loss): {r:?}"
            );
            if (r.t_s - window_from).abs() < 10.0 || (r.t_s - window_to).abs() < 10.0 {
                delivered_around += 1;
            }
        }
    }
    assert!(
        dropped_from >= 9,
        "UAV 1's heartbeats in the window: {dropped_from} dropped copies"
    );
    assert!(
        dropped_to >= 9,
        "copies to UAV 1 in the window: {dropped_to} dropped"
    );
    assert!(
        delivered_around > 0,
        "no delivery involving UAV 1 around the window"
    );
    assert!(
        r.status.success(),
        "hil run paper-case3 exited {}:\n{}\n{}",
        r.status,
        r.stdout,
        common::tail(&r.stderr, 20)
    );
    // Kept only when an assertion failed, for the diagnosis.
    let _ = std::fs::remove_dir_all(&out);
}
