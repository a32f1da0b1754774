//! The topics of a run: one table, [`Topic`], that the recording is written by and that the
//! summary, the judge and replay read it back by — names, the UAV a per-UAV topic is about
//! (in its variant), and which message kind of the summary it counts as.

use std::fmt::{self, Display};

use proto::Kind;

/// Every datagram, exact bytes ([`crate::RAW_ENCODING`]).
pub const NET_RAW: &str = "/net/raw";
/// Datagrams rejected by a receiver (bad tag, bad length ...), exact bytes.
pub const NET_REJECTED: &str = "/net/rejected";
/// Commands from the ground station.
pub const GCS_COMMAND: &str = "/gcs/command";
/// What the air emulator delivered and dropped.
pub const AIR_DELIVERY: &str = "/air/delivery";
/// Foxglove frame transforms.
pub const TF: &str = crate::foxglove::TF_TOPIC;
/// Foxglove scene updates.
pub const SCENE: &str = crate::foxglove::SCENE_TOPIC;
/// The scenario of the run, once at the start (replay needs nothing else).
pub const RUN_SCENARIO: &str = "/run/scenario";

/// A topic of a run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Topic {
    /// `/net/raw`: every datagram, exact bytes.
    NetRaw,
    /// `/net/rejected`: datagrams a receiver rejected, exact bytes.
    NetRejected,
    /// `/gcs/command`: the ground station's commands.
    GcsCommand,
    /// `/air/delivery`: what the air emulator delivered and dropped.
    AirDelivery,
    /// `/tf`: Foxglove frame transforms.
    Tf,
    /// `/scene`: Foxglove scene updates.
    Scene,
    /// `/run/scenario`: the scenario.
    RunScenario,
    /// `/plant/<id>/state`: the state the plant gave a UAV (GPS noise included, when the
    /// scenario has it): what the UAV believed.
    PlantState(u32),
    /// `/plant/<id>/truth`: the plant's true state of a UAV, what the judge measures.
    PlantTruth(u32),
    /// `/uav/<id>/cmd`: the velocity command a payload sent to the plant.
    UavCmd(u32),
    /// `/uav/<id>/heartbeat`: a UAV's heartbeat (Table 2 entries).
    UavHeartbeat(u32),
    /// `/uav/<id>/decision`: an avoidance decision and why.
    UavDecision(u32),
    /// `/uav/<id>/status`: a payload's status report.
    UavStatus(u32),
}

impl Topic {
    /// The topic of a name, `None` for a name no run writes.
    pub fn parse(name: &str) -> Option<Self> {
        let fixed = match name {
            NET_RAW => Some(Self::NetRaw),
            NET_REJECTED => Some(Self::NetRejected),
            GCS_COMMAND => Some(Self::GcsCommand),
            AIR_DELIVERY => Some(Self::AirDelivery),
            TF => Some(Self::Tf),
            SCENE => Some(Self::Scene),
            RUN_SCENARIO => Some(Self::RunScenario),
            _ => None,
        };
        if fixed.is_some() {
            return fixed;
        }
        let mut parts = name.strip_prefix('/')?.split('/');
        let (Some(owner), Some(id), Some(leaf), None) =
            (parts.next(), parts.next(), parts.next(), parts.next())
        else {
            return None;
        };
        // Only the canonical spelling (`/uav/7/…`, not `/uav/07/…`): a name maps to one topic.
        let id: u32 = id.parse().ok().filter(|n: &u32| n.to_string() == id)?;
        match (owner, leaf) {
            ("plant", "state") => Some(Self::PlantState(id)),
            ("plant", "truth") => Some(Self::PlantTruth(id)),
            ("uav", "cmd") => Some(Self::UavCmd(id)),
            ("uav", "heartbeat") => Some(Self::UavHeartbeat(id)),
            ("uav", "decision") => Some(Self::UavDecision(id)),
            ("uav", "status") => Some(Self::UavStatus(id)),
            _ => None,
        }
    }

    /// The message kind whose row of the summary's message counts this topic adds to (`None`:
    /// not counted there — raw bytes, rejects, Foxglove's views, the scenario, the truth).
    pub fn counted_as(self) -> Option<Kind> {
        match self {
            Self::GcsCommand => Some(Kind::Gcs),
            Self::AirDelivery => Some(Kind::Air),
            Self::PlantState(_) => Some(Kind::State),
            Self::UavCmd(_) => Some(Kind::VelocityCommand),
            Self::UavHeartbeat(_) => Some(Kind::Heartbeat),
            Self::UavStatus(_) => Some(Kind::Status),
            Self::UavDecision(_) => Some(Kind::Decision),
            Self::NetRaw
            | Self::NetRejected
            | Self::Tf
            | Self::Scene
            | Self::RunScenario
            | Self::PlantTruth(_) => None,
        }
    }
}

impl Display for Topic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NetRaw => f.write_str(NET_RAW),
            Self::NetRejected => f.write_str(NET_REJECTED),
            Self::GcsCommand => f.write_str(GCS_COMMAND),
            Self::AirDelivery => f.write_str(AIR_DELIVERY),
            Self::Tf => f.write_str(TF),
            Self::Scene => f.write_str(SCENE),
            Self::RunScenario => f.write_str(RUN_SCENARIO),
            Self::PlantState(id) => write!(f, "/plant/{id}/state"),
            Self::PlantTruth(id) => write!(f, "/plant/{id}/truth"),
            Self::UavCmd(id) => write!(f, "/uav/{id}/cmd"),
            Self::UavHeartbeat(id) => write!(f, "/uav/{id}/heartbeat"),
            Self::UavDecision(id) => write!(f, "/uav/{id}/decision"),
            Self::UavStatus(id) => write!(f, "/uav/{id}/status"),
        }
    }
}

/// `/plant/<id>/state` ([`Topic::PlantState`]).
pub fn plant_state(id: u32) -> String {
    Topic::PlantState(id).to_string()
}

/// `/plant/<id>/truth` ([`Topic::PlantTruth`]).
pub fn plant_truth(id: u32) -> String {
    Topic::PlantTruth(id).to_string()
}

/// `/uav/<id>/cmd` ([`Topic::UavCmd`]).
pub fn uav_cmd(id: u32) -> String {
    Topic::UavCmd(id).to_string()
}

/// `/uav/<id>/heartbeat` ([`Topic::UavHeartbeat`]).
pub fn uav_heartbeat(id: u32) -> String {
    Topic::UavHeartbeat(id).to_string()
}

/// `/uav/<id>/decision` ([`Topic::UavDecision`]).
pub fn uav_decision(id: u32) -> String {
    Topic::UavDecision(id).to_string()
}

/// `/uav/<id>/status` ([`Topic::UavStatus`]).
pub fn uav_status(id: u32) -> String {
    Topic::UavStatus(id).to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_topic_reads_back_from_its_name() {
        let all = [
            Topic::NetRaw,
            Topic::NetRejected,
            Topic::GcsCommand,
            Topic::AirDelivery,
            Topic::Tf,
            Topic::Scene,
            Topic::RunScenario,
            Topic::PlantState(0),
            Topic::PlantTruth(u32::MAX),
            Topic::UavCmd(102),
            Topic::UavHeartbeat(25_600),
            Topic::UavDecision(7),
            Topic::UavStatus(113),
        ];
        for topic in all {
            assert_eq!(Topic::parse(&topic.to_string()), Some(topic), "{topic}");
        }
    }

    #[test]
    fn names_no_run_writes_are_not_topics() {
        for name in [
            "",
            "/",
            "/uav",
            "/uav/7",
            "/uav/7/cmd/x",
            "/uav/07/cmd",
            "/uav/-1/cmd",
            "/uav/x/cmd",
            "/plant/7/cmd",
            "/uav/7/truth",
            "uav/7/cmd",
            "/net/raw/",
        ] {
            assert_eq!(Topic::parse(name), None, "{name:?}");
        }
    }

    #[test]
    fn the_summary_counts_messages_not_bytes_views_or_truth() {
        assert_eq!(Topic::UavCmd(1).counted_as(), Some(Kind::VelocityCommand));
        assert_eq!(Topic::GcsCommand.counted_as(), Some(Kind::Gcs));
        assert_eq!(Topic::PlantTruth(1).counted_as(), None);
        assert_eq!(Topic::NetRaw.counted_as(), None);
    }
}
