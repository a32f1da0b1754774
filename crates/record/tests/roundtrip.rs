//! What is written is read back, and the summary agrees with the recorder's counts.

mod common;

use std::io::Cursor;

use common::{STATE_SCHEMA, State, small_config, state, write_message};
use record::{
    JSON_ENCODING, JsonSchema, RAW_ENCODING, RecordError, Recorder, RecorderConfig, read_all,
    schema_for, summary_counts, topic_counts, topics,
};

fn run(n: u64, config: RecorderConfig) -> (std::collections::BTreeMap<String, u64>, Vec<u8>) {
    let mut rec = Recorder::new(Cursor::new(Vec::new()), config).unwrap();
    for i in 0..n {
        write_message(&mut rec, i);
    }
    let counts = rec.counts().clone();
    (counts, rec.finish().unwrap().into_inner())
}

#[test]
fn messages_round_trip_with_encodings_and_schemas() {
    let (_, bytes) = run(30, small_config());
    let read = read_all(&bytes).unwrap();
    assert!(!read.truncated, "{:?}", read.stop_reason);
    assert_eq!(read.messages.len(), 30);
    let mut raw_seq = 0;
    for (i, m) in read.messages.iter().enumerate() {
        let i = i as u64;
        assert_eq!(m.log_time_ns, i * 100_000_000);
        if i.is_multiple_of(2) {
            assert_eq!(m.topic, topics::plant_state(100 + (i % 3) as u32));
            assert_eq!(m.encoding, JSON_ENCODING);
            assert_eq!(m.schema_name.as_deref(), Some("swarm.PlantState"));
            assert_eq!(m.json::<State>().unwrap(), state(i));
        } else {
            assert_eq!(m.topic, topics::NET_RAW);
            assert_eq!(m.encoding, RAW_ENCODING);
            assert_eq!(m.schema_name, None);
            assert_eq!(m.data, common::datagram(i), "raw bytes must be exact");
            assert_eq!(m.sequence, raw_seq, "sequence counts per channel");
            raw_seq += 1;
        }
    }
}

#[test]
fn summary_counts_equal_recorder_counts() {
    let (counts, bytes) = run(101, small_config());
    assert_eq!(counts.values().sum::<u64>(), 101);
    assert_eq!(summary_counts(&bytes).unwrap(), Some(counts.clone()));
    assert_eq!(topic_counts(&read_all(&bytes).unwrap().messages), counts);
    // Cut short: no summary, not an error.
    assert_eq!(summary_counts(&bytes[..bytes.len() - 1]).unwrap(), None);
}

#[test]
fn same_input_gives_the_same_bytes() {
    // `hil sim` compares two recordings byte for byte.
    let (_, a) = run(200, RecorderConfig::default());
    let (_, b) = run(200, RecorderConfig::default());
    assert_eq!(a, b);
}

#[test]
fn uncompressed_and_streaming_recordings_read_the_same() {
    let (_, zstd) = run(80, small_config());
    let plain_config = RecorderConfig {
        compression: false,
        ..small_config()
    };
    let (_, plain) = run(80, plain_config.clone());
    let mut streaming = Recorder::new_streaming(Vec::new(), plain_config).unwrap();
    for i in 0..80 {
        write_message(&mut streaming, i);
    }
    let streamed = streaming.finish().unwrap().into_inner();
    let expected = read_all(&zstd).unwrap();
    for other in [&plain, &streamed] {
        let read = read_all(other).unwrap();
        assert!(!read.truncated);
        assert_eq!(read.messages, expected.messages);
    }
    assert!(zstd.len() < plain.len(), "zstd should shrink the file");
}

#[test]
fn a_topic_keeps_its_schema() {
    let mut rec = Recorder::new(Cursor::new(Vec::new()), small_config()).unwrap();
    rec.write_json("/uav/1/cmd", "swarm.Cmd", &JsonSchema::ANY_OBJECT, 0, &1)
        .unwrap();
    let err = rec
        .write_json("/uav/1/cmd", "swarm.Other", &JsonSchema::ANY_OBJECT, 1, &2)
        .unwrap_err();
    assert!(matches!(err, RecordError::TopicConflict { .. }), "{err}");
    let err = rec.write_raw("/uav/1/cmd", 2, b"x").unwrap_err();
    assert!(matches!(err, RecordError::TopicConflict { .. }), "{err}");
    // The recorder is still usable, and the rejected writes were not counted.
    rec.write_json("/uav/1/cmd", "swarm.Cmd", &JsonSchema::ANY_OBJECT, 3, &3)
        .unwrap();
    assert_eq!(rec.counts().get("/uav/1/cmd"), Some(&2));
}

#[test]
fn unserializable_message_is_an_error_not_a_record() {
    let mut rec = Recorder::new(Cursor::new(Vec::new()), small_config()).unwrap();
    let mut bad = std::collections::BTreeMap::new();
    bad.insert(vec![1u8], 2u8); // JSON object keys must be strings
    let err = rec
        .write_json("/x", "x", &JsonSchema::ANY_OBJECT, 0, &bad)
        .unwrap_err();
    assert!(matches!(err, RecordError::Serialize { .. }), "{err}");
    assert!(rec.counts().is_empty());
    let bytes = rec.finish().unwrap().into_inner();
    assert!(read_all(&bytes).unwrap().messages.is_empty());
}

#[test]
fn schemas_are_stored_and_schemars_generates_them() {
    #[derive(serde::Serialize, schemars::JsonSchema)]
    struct Cmd {
        velocity: [f64; 3],
    }
    let schema = schema_for::<Cmd>();
    let value: serde_json::Value = serde_json::from_str(schema.as_str()).unwrap();
    assert_eq!(value["properties"]["velocity"]["type"], "array");

    let mut rec = Recorder::new(Cursor::new(Vec::new()), small_config()).unwrap();
    rec.write_json(
        "/uav/7/cmd",
        "swarm.Cmd",
        &schema,
        5,
        &Cmd { velocity: [1.0; 3] },
    )
    .unwrap();
    rec.write_json(
        "/plant/7/state",
        "swarm.PlantState",
        &STATE_SCHEMA,
        5,
        &state(7),
    )
    .unwrap();
    let bytes = rec.finish().unwrap().into_inner();
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    let mut stored: Vec<(String, String, Vec<u8>)> = summary
        .schemas
        .values()
        .map(|s| (s.name.clone(), s.encoding.clone(), s.data.to_vec()))
        .collect();
    stored.sort();
    assert_eq!(
        stored,
        vec![
            (
                "swarm.Cmd".to_owned(),
                "jsonschema".to_owned(),
                schema.as_str().as_bytes().to_vec()
            ),
            (
                "swarm.PlantState".to_owned(),
                "jsonschema".to_owned(),
                STATE_SCHEMA.as_str().as_bytes().to_vec()
            ),
        ]
    );
}

#[test]
fn files_are_created_and_read_back() {
    let dir = std::env::temp_dir().join(format!("record-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("run.mcap");
    let mut rec = record::create_file(&path, RecorderConfig::default()).unwrap();
    for i in 0..20 {
        write_message(&mut rec, i);
    }
    let counts = rec.counts().clone();
    rec.finish().unwrap();
    let read = record::read_file(&path).unwrap();
    assert!(!read.truncated);
    assert_eq!(topic_counts(&read.messages), counts);
    std::fs::write(dir.join("junk.mcap"), b"garbage!garbage!").unwrap();
    assert!(matches!(
        record::read_file(&dir.join("junk.mcap")),
        Err(record::ReadError::NotMcap)
    ));
    std::fs::remove_dir_all(&dir).unwrap();
}
