//! Schema names and JSON Schemas of the recorded topics (generated from the message types, so
//! Foxglove knows every field for its plots).

use std::sync::LazyLock;

use record::{JsonSchema, schema_for};

/// A topic's schema: its name and its JSON Schema.
pub type TopicSchema = (&'static str, LazyLock<JsonSchema>);

/// `/plant/<id>/state`.
pub static STATE: TopicSchema = (
    "swarm_hil.StateSample",
    LazyLock::new(schema_for::<proto::plant_to_uav::StateSample>),
);
/// `/plant/<id>/truth`.
pub static TRUTH: TopicSchema = (
    "swarm_hil.TruthSample",
    LazyLock::new(schema_for::<proto::plant_to_recorder::TruthSample>),
);
/// `/uav/<id>/cmd`.
pub static COMMAND: TopicSchema = (
    "swarm_hil.VelocityCommand",
    LazyLock::new(schema_for::<proto::uav_to_plant::VelocityCommand>),
);
/// `/uav/<id>/heartbeat`.
pub static HEARTBEAT: TopicSchema = (
    "swarm_hil.Heartbeat",
    LazyLock::new(schema_for::<proto::uav_to_uav::Heartbeat>),
);
/// `/uav/<id>/status`.
pub static STATUS: TopicSchema = (
    "swarm_hil.UavStatus",
    LazyLock::new(schema_for::<proto::uav_to_gcs::UavStatus>),
);
/// `/gcs/command`.
pub static GCS: TopicSchema = (
    "swarm_hil.GcsCommand",
    LazyLock::new(schema_for::<proto::gcs_to_uav::GcsCommand>),
);
/// `/air/delivery`.
pub static AIR: TopicSchema = (
    "swarm_hil.AirReport",
    LazyLock::new(schema_for::<proto::air_to_recorder::AirReport>),
);
/// `/uav/<id>/decision`: the avoidance trace (its vectors are glam types without a schema).
pub static DECISION: TopicSchema = (
    "swarm_hil.Decision",
    LazyLock::new(|| JsonSchema::ANY_OBJECT),
);
/// `/net/rejected`.
pub static REJECTED: TopicSchema = (
    "swarm_hil.Rejected",
    LazyLock::new(|| {
        JsonSchema::from_static(
            r#"{"type":"object","properties":{"receiver":{"type":["integer","null"]},"reason":{"type":"string"},"len":{"type":"integer"},"count":{"type":"integer","description":"datagrams this record stands for: 1, or a flood's surplus of one second and reason"}}}"#,
        )
    }),
);
/// `/run/scenario`.
pub static SCENARIO: TopicSchema = (
    "swarm_hil.Scenario",
    LazyLock::new(|| {
        JsonSchema::from_static(
            r#"{"type":"object","properties":{"name":{"type":"string"},"toml":{"type":"string"}}}"#,
        )
    }),
);
