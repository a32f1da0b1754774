//! Forged commands: an unsigned Land and a Land signed with a wrong key, sent to the downlink
//! group mid-patrol, are refused by every payload (no UAV lands early), and the rejections are
//! counted and recorded.

mod common;

use std::net::SocketAddr;
use std::time::{Duration, Instant};

use proto::gcs_to_uav::{Command, GcsCommand, Target};
use proto::uav_to_uav::UavMode;
use proto::{Message, Signer};

/// Forgeries of each kind.
const ROUNDS: u64 = 3;

#[test]
fn forged_land_commands_are_rejected_and_the_patrol_completes() {
    let scenario = scenario::builtin(scenario::DEFAULT_SCENARIO).expect("default scenario");
    let ids: Vec<u32> = scenario.uavs.iter().map(|u| u.id).collect();
    let out = common::out_dir("forged");
    let mut uplink: Option<common::Uplink> = None;
    let mut sent = 0u64;
    let mut last_sent = Instant::now();
    let wrong_key = net::generate_key().expect("a key");
    let mut unsigned = Signer::new(gcs_core::GCS_ID, None);
    let mut wrong = Signer::new(gcs_core::GCS_ID, Some(wrong_key));
    let socket = net::multicast_sender(std::net::Ipv4Addr::LOCALHOST).expect("sender");
    let r = common::run_hil_watching(
        &common::run_args(None, &out, &[]),
        &out,
        Duration::from_secs(600),
        |out| {
            if sent >= ROUNDS {
                return;
            }
            let Some(p) = common::processes(out) else {
                return;
            };
            let up = uplink.get_or_insert_with(|| common::Uplink::join(common::uplink_of(&p)));
            up.poll();
            if !(up.t_s >= 50.0 && up.all_in(&ids, UavMode::Mission)) {
                return;
            }
            if sent > 0 && last_sent.elapsed() < Duration::from_millis(500) {
                return;
            }
            let group = SocketAddr::V4(common::downlink_of(&p));
            for signer in [&mut unsigned, &mut wrong] {
                let msg = Message::Gcs(GcsCommand {
                    target: Target::All,
                    command_seq: 9_000 + sent as u32,
                    command: Command::Land,
                });
                let bytes = signer.seal(net::wall_us(), &msg).expect("sealing");
                socket.send_to(&bytes, group).expect("sending a forgery");
            }
            sent += 1;
            last_sent = Instant::now();
        },
    );
    assert_eq!(
        sent, ROUNDS,
        "the forgeries were not all sent (the swarm never was on mission?)"
    );
    assert!(
        r.status.success(),
        "hil run exited {} after forged Land commands:\n{}\n{}",
        r.status,
        r.stdout,
        common::tail(&r.stderr, 20)
    );
    common::assert_run_left_nothing(&out);
    let s = common::summary(&out);
    assert_eq!(s["all_completed"], true, "{s:#}");
    let cycles = scenario
        .gcs
        .recover_after_patrols
        .expect("the patrol recovers");
    for e in s["uavs"].as_array().expect("uavs") {
        assert!(e["cycles_done"].as_u64() >= Some(u64::from(cycles)), "{e}");
        assert_eq!(e["landed"], true, "{e}");
    }

    // No UAV went to Land before it was recovered.
    let messages = common::recording(&out);
    for id in &ids {
        let topic = record::topics::uav_status(*id);
        let modes: Vec<UavMode> = messages
            .iter()
            .filter(|m| m.topic == topic)
            .map(|m| {
                m.json::<proto::uav_to_gcs::UavStatus>()
                    .expect("status")
                    .mode
            })
            .collect();
        let first = |mode| modes.iter().position(|m| *m == mode);
        let (recover, land) = (first(UavMode::Recover), first(UavMode::Land));
        assert!(
            recover.is_some() && land > recover,
            "UAV {id}: Land at status #{land:?}, Recover at #{recover:?}"
        );
    }

    // The recorder recorded each forgery on /net/rejected with its reason, and notes them.
    let reasons: Vec<String> = messages
        .iter()
        .filter(|m| m.topic == record::topics::NET_REJECTED)
        .map(|m| {
            let v: serde_json::Value = m.json().expect("rejected JSON");
            v["reason"].as_str().unwrap_or("").to_string()
        })
        .collect();
    let n = |r: &str| reasons.iter().filter(|x| *x == r).count() as u64;
    let unsigned_reason = proto::Reject::Unsigned.to_string();
    let bad_tag_reason = proto::Reject::BadTag.to_string();
    assert_eq!(
        n(&unsigned_reason),
        ROUNDS,
        "/net/rejected reasons: {reasons:?}"
    );
    assert_eq!(
        n(&bad_tag_reason),
        ROUNDS,
        "/net/rejected reasons: {reasons:?}"
    );
    let notes = s["notes"].to_string();
    for reason in [&unsigned_reason, &bad_tag_reason] {
        assert!(
            notes.contains(&format!(
                "{ROUNDS} datagram(s) rejected by the recorder: {reason}"
            )),
            "notes: {notes}"
        );
    }
    // Every payload refused every forgery.
    for id in &ids {
        let c = common::read_json(&out.join(format!("counters/payload-{id}.json")));
        let rej = &c["counters"]["rejected"];
        assert_eq!(rej["unsigned"], ROUNDS, "UAV {id}: {rej}");
        assert_eq!(rej["bad_tag"], ROUNDS, "UAV {id}: {rej}");
    }
    assert_eq!(
        s["messages"]["gcs_command"]["rejected"].as_u64(),
        Some(2 * ROUNDS * ids.len() as u64),
        "the payloads' rejections in the summary: {:#}",
        s["messages"]
    );
    let _ = std::fs::remove_dir_all(&out);
}
