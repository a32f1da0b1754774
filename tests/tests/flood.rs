//! Floods without the key against a live crossing patrol, from loopback only and bounded in
//! rate, count and time: garbage at every port of the run (the air, the bridge, the recorder's
//! socket, both multicast groups), and heartbeats with the swarm's real UAV ids sealed with the
//! wrong key (at the air, which would forward them, and on the uplink, where the GCS and the
//! progress line listen). The swarm completes its mission with no failsafe and no violation,
//! the verdict names the floods as reject storms (and nothing else), and the recording stays
//! bounded: per sim second and reason at most a few records, however many datagrams came.
//!
//! The rate and the duration are small enough for a debug build on a shared CI core; the
//! issue's target (100,000 datagrams/s for 30 s) is measured with the same test in release:
//! `FLOOD_RATE=100000 FLOOD_S=30 cargo test --release -p swarm-hil-tests --test flood -- --nocapture`.

mod common;

use std::net::{SocketAddr, UdpSocket};
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use proto::uav_to_uav::{Entry, Heartbeat, UavMode};
use proto::{Key, Message, Signer};

/// Datagrams per second of each flood (both floods together send twice this).
fn rate() -> u64 {
    env_or("FLOOD_RATE", 5_000)
}

/// Wall seconds of each flood.
fn flood_s() -> u64 {
    env_or("FLOOD_S", 8)
}

fn env_or(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// Sends `next(i)` to the targets in turn at `rate()` per second for `flood_s()`; returns the
/// count sent.
fn flood(
    targets: Vec<SocketAddr>,
    next: impl Fn(u64) -> Vec<u8> + Send + 'static,
) -> JoinHandle<u64> {
    std::thread::spawn(move || {
        let socket = UdpSocket::bind("127.0.0.1:0").expect("flood socket");
        let (rate, secs) = (rate(), flood_s());
        let total = rate * secs;
        let started = Instant::now();
        let mut sent = 0u64;
        while sent < total && started.elapsed() < Duration::from_secs(secs + 5) {
            let datagram = next(sent);
            let to = targets[sent as usize % targets.len()];
            if socket.send_to(&datagram, to).is_ok() {
                sent += 1;
            }
            // Paced: never more than the rate, never a burst beyond it.
            let due = Duration::from_secs_f64(sent as f64 / rate as f64);
            if let Some(ahead) = due.checked_sub(started.elapsed())
                && ahead > Duration::from_millis(2)
            {
                std::thread::sleep(ahead);
            }
        }
        sent
    })
}

/// A heartbeat of UAV `id` at a made-up position, as a forger without the key would send it.
fn forged_heartbeat(id: u32, seq: u64) -> Heartbeat {
    let entry = Entry {
        id,
        valency: 1,
        total_known: 1,
        position: [seq as f64 % 400.0, 0.0, 50.0],
        velocity: [0.0; 3],
        gps_time_s: 0.0,
        mode: UavMode::Mission,
        replacement_id: 0,
        target_id: 0,
        want_target_id: 0,
        cost: 0.0,
        status: 0,
        priority: 1,
    };
    Heartbeat {
        entries: vec![entry],
    }
}

fn address(procs: &serde_json::Value, key: &str) -> SocketAddr {
    procs[key]
        .as_str()
        .and_then(|a| a.parse().ok())
        .unwrap_or_else(|| panic!("no {key} address in processes.json: {procs}"))
}

#[test]
fn floods_without_the_key_cannot_disturb_the_swarm() {
    let scenario = scenario::builtin(scenario::DEFAULT_SCENARIO).expect("default scenario");
    let ids: Vec<u32> = scenario.uavs.iter().map(|u| u.id).collect();
    let out = common::out_dir("flood");
    let floods: Arc<std::sync::Mutex<Vec<JoinHandle<u64>>>> = Arc::default();
    let (r, started_at) = common::run_hil_acting_on_mission(
        &common::run_args(None, &out, &[]),
        &out,
        &ids,
        60.0,
        |p| {
            let every_port: Vec<SocketAddr> = ["air", "bridge", "recorder", "downlink", "uplink"]
                .iter()
                .map(|k| address(p, k))
                .collect();
            let garbage = flood(every_port, |i| {
                let mut d = vec![0u8; 64 + (i % 200) as usize];
                d.iter_mut()
                    .enumerate()
                    .for_each(|(j, b)| *b = (i as usize * 31 + j * 7) as u8);
                d
            });
            let forged_ids = ids.clone();
            let forgers = Arc::new(std::sync::Mutex::new(
                forged_ids
                    .iter()
                    .map(|&id| Signer::new(id, Some(Key::from_bytes([0x5A; 32]))))
                    .collect::<Vec<_>>(),
            ));
            let wrong_key = flood(vec![address(p, "air"), address(p, "uplink")], move |i| {
                let mut forgers = forgers.lock().unwrap();
                let n = forgers.len();
                let signer = &mut forgers[i as usize % n];
                let id = signer.sender();
                signer
                    .seal(net::wall_us(), &Message::Heartbeat(forged_heartbeat(id, i)))
                    .expect("sealing a forged heartbeat")
            });
            floods.lock().unwrap().extend([garbage, wrong_key]);
        },
    );
    let started_at = started_at.expect("the swarm never was on mission after 60 s: no flood");
    let sent: Vec<u64> = std::mem::take(&mut *floods.lock().unwrap())
        .into_iter()
        .map(|h| h.join().expect("a flood thread panicked"))
        .collect();
    eprintln!(
        "floods from t = {started_at:.1} s: {sent:?} datagrams (rate {} /s each, {} s)",
        rate(),
        flood_s()
    );
    assert!(
        sent.iter().all(|&n| n >= rate() * flood_s() / 2),
        "the floods did not get out: {sent:?}"
    );
    common::assert_run_left_nothing(&out);
    let s = common::summary(&out);
    assert_eq!(s["all_completed"], true, "{s:#}");
    assert_eq!(
        s["violations"].as_array().map(Vec::len),
        Some(0),
        "{:#}",
        s["violations"]
    );
    // The floods are the only thing that happened: no failsafe, no stale plant, no lost UAV.
    let events = s["events"].as_array().expect("events");
    let storms = events
        .iter()
        .filter(|e| e["kind"] == "reject_storm")
        .count();
    let others: Vec<_> = events
        .iter()
        .filter(|e| e["kind"] != "reject_storm")
        .collect();
    assert!(others.is_empty(), "events besides the floods: {others:#?}");
    assert!(
        storms >= 1,
        "the floods are not in the verdict: {events:#?}"
    );
    // A storm nobody scripted is unexpected: the run says FAIL because of it, and only it.
    assert!(
        !r.status.success(),
        "hil run passed a flooded run:\n{}",
        r.stdout
    );

    // Bounded evidence: per sim second and reason, at most the sampler's 32 records plus one
    // for the surplus; and the records stand for at least what the recorder's socket and the
    // groups it listens to took in (its counters count every rejection).
    let messages = common::recording(&out);
    let mut per_second: std::collections::BTreeMap<(i64, String), u64> = Default::default();
    let mut represented = 0u64;
    for m in messages
        .iter()
        .filter(|m| m.topic == record::topics::NET_REJECTED)
    {
        let v: serde_json::Value = m.json().expect("a /net/rejected record");
        let second = (m.log_time_ns / 1_000_000_000) as i64;
        let reason = v["reason"].as_str().unwrap_or("").to_string();
        *per_second.entry((second, reason)).or_default() += 1;
        represented += v["count"].as_u64().expect("a count");
    }
    let worst = per_second.values().copied().max().unwrap_or(0);
    assert!(
        worst <= 33,
        "{worst} /net/rejected records in one second and reason"
    );
    let recorder = common::read_json(&out.join("counters/recorder.json"));
    let rejected: u64 = recorder["rejected"]
        .as_object()
        .expect("the recorder's rejections")
        .values()
        .filter_map(|v| v.as_u64())
        .sum();
    assert_eq!(
        represented, rejected,
        "the records stand for every rejection the recorder counted: {recorder:#}"
    );
    // Each flood comes from one socket: the air and the GCS cut it to a payload's rate before
    // verifying anything, and the summary says so.
    let plant = common::read_json(&out.join("counters/plant.json"));
    let gcs = common::read_json(&out.join("counters/gcs.json"));
    let air_limited = plant["air_rate_limited"]
        .as_u64()
        .expect("air_rate_limited");
    let uplink_limited = gcs["uplink_rate_limited"]
        .as_u64()
        .expect("uplink_rate_limited");
    eprintln!(
        "rate-limited: {air_limited} at the air, {uplink_limited} at the GCS's uplink; the air rejected {}",
        plant["air"]["rejected"]
    );
    assert!(air_limited > 0 && uplink_limited > 0, "{plant:#}\n{gcs:#}");
    let notes = s["notes"].as_array().expect("notes");
    assert!(
        notes
            .iter()
            .any(|n| n.as_str().is_some_and(|n| n.contains("rate limit"))),
        "{notes:#?}"
    );
    let _ = std::fs::remove_dir_all(&out);
}
