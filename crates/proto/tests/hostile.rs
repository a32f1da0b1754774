//! Hand-crafted hostile datagrams: each is rejected with the expected typed error.

mod common;

use common::*;
use proto::uav_to_plant::VelocityCommand;
use proto::uav_to_uav::{ENTRY_WIRE_LEN, Heartbeat};
use proto::{DecodeError, HEADER_LEN, Invalid, Kind, MAX_DATAGRAM, Message, decode, encode};

fn command() -> Message {
    Message::VelocityCommand(VelocityCommand {
        t_s: 1.0,
        velocity: [1.0, 2.0, 3.0],
    })
}

/// A header with the given kind and body length field, followed by `body`.
fn raw(kind: u8, flags: u8, sender: u32, body_len: u32, body: &[u8]) -> Vec<u8> {
    let mut b = b"SWHL".to_vec();
    b.extend([1, kind, flags]);
    b.extend(sender.to_le_bytes());
    b.extend(7u64.to_le_bytes());
    b.extend(9u64.to_le_bytes());
    b.extend(body_len.to_le_bytes());
    b.extend(body);
    b
}

#[test]
fn header_is_31_bytes_and_matches_the_documented_layout() {
    let bytes = encode(113, 7, 9, &command(), None).unwrap();
    assert_eq!(HEADER_LEN, 31);
    assert_eq!(bytes.len(), HEADER_LEN + 8 + 24);
    assert_eq!(
        &bytes[..HEADER_LEN],
        &raw(Kind::VelocityCommand as u8, 0, 113, 32, &[])[..]
    );
}

#[test]
fn wrong_magic_and_version() {
    let mut bytes = encode(1, 0, 0, &command(), None).unwrap();
    bytes[0] = b'X';
    assert_eq!(decode(&bytes), Err(DecodeError::BadMagic));
    assert_eq!(decode(b"GET / HTTP/1.1"), Err(DecodeError::BadMagic));
    let mut bytes = encode(1, 0, 0, &command(), None).unwrap();
    bytes[4] = 2;
    assert_eq!(decode(&bytes), Err(DecodeError::BadVersion { found: 2 }));
}

#[test]
fn empty_and_short_inputs() {
    assert!(matches!(decode(&[]), Err(DecodeError::Truncated { .. })));
    assert!(matches!(decode(b"SWH"), Err(DecodeError::Truncated { .. })));
    assert!(matches!(
        decode(b"SWHL\x01\x05"),
        Err(DecodeError::Truncated { needed: 31, len: 6 })
    ));
}

#[test]
fn unknown_kind_and_flags() {
    assert_eq!(
        decode(&raw(0, 0, 1, 0, &[])),
        Err(DecodeError::UnknownKind(0))
    );
    assert_eq!(
        decode(&raw(200, 0, 1, 0, &[])),
        Err(DecodeError::UnknownKind(200))
    );
    assert_eq!(
        decode(&raw(Kind::BridgeHello as u8, 0x80, 1, 0, &[])),
        Err(DecodeError::UnknownFlags(0x80))
    );
    // The smallest valid datagram: a hello with an empty body.
    assert!(decode(&raw(Kind::BridgeHello as u8, 0, 1, 0, &[])).is_ok());
}

#[test]
fn huge_envelope_length_is_truncated_not_allocated() {
    let bytes = raw(Kind::Heartbeat as u8, 0, 1, u32::MAX, &[0; 16]);
    assert_eq!(
        decode(&bytes),
        Err(DecodeError::Truncated {
            needed: HEADER_LEN + u32::MAX as usize,
            len: bytes.len()
        })
    );
    // Signed flag with no room for the tag.
    let bytes = raw(Kind::BridgeHello as u8, 1, 1, 0, &[]);
    assert!(matches!(
        decode(&bytes),
        Err(DecodeError::Truncated { needed: 47, .. })
    ));
}

#[test]
fn huge_vec_length_prefix_inside_the_body() {
    // A heartbeat claiming 2^62 entries, then one entry's worth of bytes.
    let mut body = (1u64 << 62).to_le_bytes().to_vec();
    body.extend([0u8; ENTRY_WIRE_LEN]);
    let bytes = raw(Kind::Heartbeat as u8, 0, 1, body.len() as u32, &body);
    assert!(matches!(decode(&bytes), Err(DecodeError::Body { .. })));
    // A GCS target list: `Target::Ids` is enum tag 1 (a u32), then a u64 length.
    let mut body = 1u32.to_le_bytes().to_vec();
    body.extend(u64::MAX.to_le_bytes());
    let bytes = raw(Kind::Gcs as u8, 0, 1, body.len() as u32, &body);
    assert!(matches!(decode(&bytes), Err(DecodeError::Body { .. })));
}

#[test]
fn trailing_bytes_after_the_envelope_and_inside_the_body() {
    let mut bytes = encode(1, 0, 0, &command(), None).unwrap();
    bytes.push(0);
    assert_eq!(decode(&bytes), Err(DecodeError::TrailingBytes { extra: 1 }));
    // The body length field claims one byte more than the message uses.
    let mut bytes = encode(1, 0, 0, &command(), None).unwrap();
    bytes.push(0);
    bytes[27] += 1;
    assert_eq!(decode(&bytes), Err(DecodeError::TrailingBytes { extra: 1 }));
}

#[test]
fn nan_and_infinity_are_rejected_on_decode_and_encode() {
    let bytes = encode(1, 0, 0, &command(), None).unwrap();
    for (offset, bits) in [
        (HEADER_LEN + 8, f64::NAN.to_bits()),
        (HEADER_LEN, f64::INFINITY.to_bits()),
    ] {
        let mut b = bytes.clone();
        b[offset..offset + 8].copy_from_slice(&bits.to_le_bytes());
        assert!(
            matches!(
                decode(&b),
                Err(DecodeError::Invalid(Invalid::NonFinite { .. }))
            ),
            "{offset}"
        );
    }
    let nan = Message::VelocityCommand(VelocityCommand {
        t_s: f64::NAN,
        velocity: [0.0; 3],
    });
    assert!(matches!(
        encode(1, 0, 0, &nan, None),
        Err(proto::EncodeError::Invalid(Invalid::NonFinite { .. }))
    ));
    let mut hb = heartbeat(5, 3);
    hb.entries[2].cost = f32::NEG_INFINITY;
    assert!(encode(5, 0, 0, &Message::Heartbeat(hb), None).is_err());
}

#[test]
fn heartbeat_sender_and_duplicates() {
    // Craft with a matching sender, then patch the header's sender.
    let hb = Message::Heartbeat(heartbeat(113, 4));
    let mut bytes = encode(113, 0, 0, &hb, None).unwrap();
    bytes[7..11].copy_from_slice(&112u32.to_le_bytes());
    assert_eq!(
        decode(&bytes),
        Err(DecodeError::Invalid(Invalid::SenderMismatch {
            sender: 112,
            first_entry: 113
        }))
    );
    let mut dup = heartbeat(113, 4);
    dup.entries[3].id = dup.entries[1].id;
    let id = dup.entries[1].id;
    assert_eq!(
        encode(113, 0, 0, &Message::Heartbeat(dup.clone()), None),
        Err(proto::EncodeError::Invalid(Invalid::DuplicateId { id }))
    );
    // Forge the duplicate on the wire: copy entry 1's id over entry 3's.
    let mut bytes = encode(113, 0, 0, &hb, None).unwrap();
    let e = |i: usize| HEADER_LEN + 8 + i * ENTRY_WIRE_LEN;
    let id1: [u8; 4] = bytes[e(1)..e(1) + 4].try_into().unwrap();
    bytes[e(3)..e(3) + 4].copy_from_slice(&id1);
    assert_eq!(
        decode(&bytes),
        Err(DecodeError::Invalid(Invalid::DuplicateId { id }))
    );
    let empty = Message::Heartbeat(Heartbeat { entries: vec![] });
    assert_eq!(
        encode(1, 0, 0, &empty, None),
        Err(proto::EncodeError::Invalid(Invalid::EmptyHeartbeat))
    );
}

#[test]
fn bad_enum_tags_and_bools() {
    // UavMode tag 8 does not exist (entry 0's mode is at byte 64 of the entry).
    let mut bytes = encode(113, 0, 0, &Message::Heartbeat(heartbeat(113, 1)), None).unwrap();
    bytes[HEADER_LEN + 8 + 64] = 8;
    assert!(matches!(decode(&bytes), Err(DecodeError::Body { .. })));
    // A bool that is neither 0 nor 1 (UavStatus.at_altitude at body offset 16).
    let status = proto::uav_to_gcs::UavStatus {
        mode: proto::uav_to_uav::UavMode::Hold,
        mission_id: 1,
        last_command_seq: 2,
        patrol_cycles_done: 0,
        at_altitude: true,
        counters: Default::default(),
    };
    let mut bytes = encode(113, 0, 0, &Message::Status(status), None).unwrap();
    assert_eq!(bytes[HEADER_LEN + 16], 1);
    bytes[HEADER_LEN + 16] = 2;
    assert!(matches!(decode(&bytes), Err(DecodeError::Body { .. })));
}

#[test]
fn gcs_targets_and_obstacles_are_checked() {
    use proto::gcs_to_uav::{Command, GcsCommand, Obstacle, Target};
    let cmd = |target, command| {
        Message::Gcs(GcsCommand {
            target,
            command_seq: 1,
            command,
        })
    };
    assert!(encode(1, 0, 0, &cmd(Target::Ids(vec![]), Command::Land), None).is_err());
    assert!(
        encode(
            1,
            0,
            0,
            &cmd(Target::Ids(vec![3, 4, 3]), Command::Land),
            None
        )
        .is_err()
    );
    assert!(encode(1, 0, 0, &cmd(Target::Ids(vec![3, 4]), Command::Land), None).is_ok());
    let mut p = mission();
    p.obstacles.push(Obstacle::Polygon {
        vertices: vec![[0.0, 0.0], [1.0, 1.0]],
    });
    assert_eq!(
        encode(1, 0, 0, &cmd(Target::All, Command::Params(p)), None),
        Err(proto::EncodeError::Invalid(Invalid::DegeneratePolygon {
            vertices: 2
        }))
    );
    let mut p = mission();
    p.obstacles.push(Obstacle::Circle {
        center: [0.0, 0.0],
        radius_m: -1.0,
    });
    assert!(encode(1, 0, 0, &cmd(Target::All, Command::Params(p)), None).is_err());
    let mut p = mission();
    p.route.push([f64::NAN, 0.0]);
    assert!(encode(1, 0, 0, &cmd(Target::All, Command::Params(p)), None).is_err());
}

#[test]
fn too_big() {
    let bytes = vec![0u8; MAX_DATAGRAM + 1];
    assert_eq!(
        decode(&bytes),
        Err(DecodeError::TooBig {
            len: MAX_DATAGRAM + 1,
            max: MAX_DATAGRAM
        })
    );
    // An encoder refuses a mission that would not fit.
    let mut p = mission();
    p.route = vec![[1.0, 2.0]; MAX_DATAGRAM / 16];
    let msg = Message::Gcs(proto::gcs_to_uav::GcsCommand {
        target: proto::gcs_to_uav::Target::All,
        command_seq: 1,
        command: proto::gcs_to_uav::Command::Params(p),
    });
    assert!(matches!(
        encode(1, 0, 0, &msg, None),
        Err(proto::EncodeError::TooBig { .. })
    ));
}

#[test]
fn decision_text_must_be_utf8_and_its_length_honest() {
    use proto::uav_to_recorder::DecisionTrace;
    let msg = Message::Decision(DecisionTrace {
        t_s: 1.0,
        json: "{}".into(),
    });
    let bytes = encode(113, 0, 0, &msg, None).unwrap();
    assert_eq!(decode(&bytes).unwrap().1, msg);
    // t_s (8), string length (8), then the text.
    let mut bad = bytes.clone();
    bad[HEADER_LEN + 16] = 0xff;
    assert!(matches!(decode(&bad), Err(DecodeError::Body { .. })));
    let mut huge = bytes.clone();
    huge[HEADER_LEN + 8..HEADER_LEN + 16].copy_from_slice(&u64::MAX.to_le_bytes());
    assert!(matches!(decode(&huge), Err(DecodeError::Body { .. })));
}
