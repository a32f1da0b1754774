//! The committed fuzz seeds (`fuzz/corpus/<target>/`) still mean what their names say:
//! `valid-*` decode, `hostile-*` are rejected. `PROTO_WRITE_FUZZ_CORPUS=1 cargo test -p proto
//! --test fuzz_corpus` rewrites them from the samples below.

mod common;

use std::path::PathBuf;

use common::*;
use proto::air_to_recorder::{AirReport, DropReason, Outcome};
use proto::gcs_to_uav::{Command, GcsCommand, Target};
use proto::plant_to_uav::StateSample;
use proto::uav_to_gcs::UavStatus;
use proto::uav_to_plant::{BridgeHello, VelocityCommand};
use proto::{Key, Message, Signer};

/// The key the `verify` fuzz target uses.
const FUZZ_KEY: [u8; 32] = [0x42; 32];

fn samples() -> Vec<(&'static str, u32, Message)> {
    let gcs = |command| {
        Message::Gcs(GcsCommand {
            target: Target::Ids(vec![113, 112]),
            command_seq: 3,
            command,
        })
    };
    vec![
        ("gcs-params", 1, gcs(Command::Params(mission()))),
        (
            "gcs-launch",
            1,
            Message::Gcs(GcsCommand {
                target: Target::All,
                command_seq: 4,
                command: Command::Launch,
            }),
        ),
        ("gcs-recover", 1, gcs(Command::Recover)),
        ("heartbeat-1", 113, Message::Heartbeat(heartbeat(113, 1))),
        ("heartbeat-8", 113, Message::Heartbeat(heartbeat(113, 8))),
        (
            "status",
            113,
            Message::Status(UavStatus {
                mode: proto::uav_to_uav::UavMode::Mission,
                mission_id: 1,
                last_command_seq: 3,
                patrol_cycles_done: 1,
                at_altitude: true,
                counters: Default::default(),
            }),
        ),
        (
            "state",
            113,
            Message::State(StateSample {
                t_s: 1.0,
                position: [1.0, 2.0, 60.0],
                velocity: [5.0, 0.0, 0.0],
            }),
        ),
        (
            "command",
            113,
            Message::VelocityCommand(VelocityCommand {
                t_s: 1.0,
                velocity: [5.0, 0.0, 0.0],
            }),
        ),
        ("hello", 113, Message::BridgeHello(BridgeHello {})),
        (
            "air-delivered",
            0,
            Message::Air(AirReport {
                t_s: 2.0,
                from: 113,
                to: 112,
                seq: 9,
                outcome: Outcome::Delivered { latency_ms: 5.0 },
            }),
        ),
        (
            "air-dropped",
            0,
            Message::Air(AirReport {
                t_s: 2.0,
                from: 113,
                to: 112,
                seq: 9,
                outcome: Outcome::Dropped(DropReason::Loss),
            }),
        ),
        (
            "decision",
            113,
            Message::Decision(proto::uav_to_recorder::DecisionTrace {
                t_s: 3.0,
                json: r#"{"chosen":[4.9,0.3],"admissible":true}"#.to_string(),
            }),
        ),
    ]
}

fn seeds() -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    for (name, sender, msg) in samples() {
        for (suffix, key) in [
            ("unsigned", None),
            ("signed", Some(Key::from_bytes(FUZZ_KEY))),
        ] {
            let bytes = Signer::new(sender, key).seal(1_000_000, &msg).unwrap();
            out.push((format!("valid-{name}-{suffix}"), bytes));
        }
    }
    let hb = Signer::new(113, None)
        .seal(1, &Message::Heartbeat(heartbeat(113, 2)))
        .unwrap();
    let mut huge_len = hb.clone();
    huge_len[27..31].copy_from_slice(&u32::MAX.to_le_bytes());
    let mut huge_vec = hb.clone();
    huge_vec[31..39].copy_from_slice(&(1u64 << 60).to_le_bytes());
    let mut trailing = hb.clone();
    trailing.push(0);
    let mut nan = hb.clone();
    nan[31 + 8 + 8..31 + 8 + 16].copy_from_slice(&f64::NAN.to_bits().to_le_bytes());
    let mut sender = hb.clone();
    sender[7] ^= 1;
    out.extend([
        ("hostile-huge-envelope-length".to_string(), huge_len),
        ("hostile-huge-vec-length".to_string(), huge_vec),
        ("hostile-trailing-byte".to_string(), trailing),
        ("hostile-nan".to_string(), nan),
        ("hostile-sender-mismatch".to_string(), sender),
        ("hostile-truncated".to_string(), hb[..hb.len() - 1].to_vec()),
        (
            "hostile-bad-magic".to_string(),
            b"GET / HTTP/1.1\r\n".to_vec(),
        ),
    ]);
    out
}

#[test]
fn committed_corpus_matches_its_names() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus");
    let seeds = seeds();
    if std::env::var_os("PROTO_WRITE_FUZZ_CORPUS").is_some() {
        for target in ["decode", "verify"] {
            std::fs::create_dir_all(root.join(target)).unwrap();
            for (name, bytes) in &seeds {
                std::fs::write(root.join(target).join(name), bytes).unwrap();
            }
        }
    }
    for (name, bytes) in &seeds {
        let ok = proto::decode(bytes).is_ok();
        assert_eq!(ok, name.starts_with("valid-"), "{name}");
        for target in ["decode", "verify"] {
            let path = root.join(target).join(name);
            let committed =
                std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            assert_eq!(
                &committed,
                bytes,
                "{} is out of date: rerun with PROTO_WRITE_FUZZ_CORPUS=1",
                path.display()
            );
        }
    }
}

/// Replays every committed corpus file (seeds and what the fuzzer found) through the same
/// properties as the `decode` fuzz target, without libFuzzer, so CI runs them on stable.
#[test]
fn committed_corpus_keeps_the_fuzz_properties() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus");
    let mut files = 0;
    for target in ["decode", "verify"] {
        for entry in std::fs::read_dir(root.join(target)).unwrap() {
            let bytes = std::fs::read(entry.unwrap().path()).unwrap();
            files += 1;
            if let Ok((h, msg)) = proto::decode(&bytes)
                && !h.signed
            {
                let again = proto::encode(h.sender, h.seq, h.timestamp_us, &msg, None).unwrap();
                assert_eq!(again, bytes);
            }
            let mut v = proto::Verifier::new(
                Some(Key::from_bytes(FUZZ_KEY)),
                proto::VerifyConfig {
                    window_us: u64::MAX,
                    ..Default::default()
                },
            );
            if let Ok((h, _)) = v.open(0, &bytes) {
                assert!(h.signed);
            }
        }
    }
    assert!(files >= 2 * seeds().len());
}
