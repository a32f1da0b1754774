//! Schema names and JSON Schemas of the recorded topics.

use record::JsonSchema;

/// A topic's schema: its name and its JSON Schema.
pub type TopicSchema = (&'static str, JsonSchema);

/// `/plant/<id>/state`.
pub const STATE: TopicSchema = ("swarm_hil.StateSample", JsonSchema::ANY_OBJECT);
/// `/uav/<id>/cmd`.
pub const COMMAND: TopicSchema = ("swarm_hil.VelocityCommand", JsonSchema::ANY_OBJECT);
/// `/uav/<id>/heartbeat`.
pub const HEARTBEAT: TopicSchema = ("swarm_hil.Heartbeat", JsonSchema::ANY_OBJECT);
/// `/uav/<id>/status`.
pub const STATUS: TopicSchema = ("swarm_hil.UavStatus", JsonSchema::ANY_OBJECT);
/// `/gcs/command`.
pub const GCS: TopicSchema = ("swarm_hil.GcsCommand", JsonSchema::ANY_OBJECT);
/// `/air/delivery`.
pub const AIR: TopicSchema = ("swarm_hil.AirReport", JsonSchema::ANY_OBJECT);
/// `/uav/<id>/decision`.
pub const DECISION: TopicSchema = ("swarm_hil.Decision", JsonSchema::ANY_OBJECT);
/// `/net/rejected`.
pub const REJECTED: TopicSchema = ("swarm_hil.Rejected", JsonSchema::ANY_OBJECT);
/// `/run/scenario`.
pub const SCENARIO: TopicSchema = ("swarm_hil.Scenario", JsonSchema::ANY_OBJECT);
