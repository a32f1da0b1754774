//! The TOML file as written: tables that mirror the file one to one.
//!
//! Obstacles, faults and the topology are flat tables with a `kind` key in the file, but enums in
//! the model. They are read into these flat forms (so serde keeps the span of every value and
//! rejects unknown keys) and turned into the enums by `validate`, which can then say exactly which
//! key is missing or does not belong to the kind.

use serde::{Deserialize, Serialize};

use crate::forms;
use crate::model::{
    Fault, GcsTimeline, Network, Obstacle, Params, PlantOptions, Scenario, Topology, Uav,
};

/// The whole file.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct FileScenario {
    pub name: String,
    #[serde(default)]
    pub description: String,
    pub duration_s: f64,
    #[serde(default, with = "seed")]
    pub seed: u64,
    #[serde(default)]
    pub params: Params,
    #[serde(default)]
    pub network: FileNetwork,
    #[serde(default)]
    pub gcs: GcsTimeline,
    #[serde(default)]
    pub plant: PlantOptions,
    #[serde(default)]
    pub uav: Vec<Uav>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub obstacle: Vec<FileObstacle>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub fault: Vec<FileFault>,
}

/// `topology = "..."` keyword.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(crate) enum TopologyKind {
    #[default]
    Full,
    Range,
    Ring,
    Line,
    Tree,
    Explicit,
}

/// `[network]`: the topology's own keys (`range_m`, `fanout`, `edges`) sit next to it.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub(crate) struct FileNetwork {
    pub topology: TopologyKind,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub range_m: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fanout: Option<u32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub edges: Option<Vec<[u32; 2]>>,
    pub loss: f64,
    pub latency_ms: f64,
    pub jitter_ms: f64,
}

impl Default for FileNetwork {
    fn default() -> Self {
        Network::default().into()
    }
}

/// `kind` of an `[[obstacle]]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(crate) enum ObstacleKind {
    Circle,
    Polygon,
}

/// One `[[obstacle]]`.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct FileObstacle {
    pub kind: ObstacleKind,
    #[serde(
        default,
        deserialize_with = "forms::opt_point",
        skip_serializing_if = "Option::is_none"
    )]
    pub center: Option<[f64; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius_m: Option<f64>,
    #[serde(
        default,
        deserialize_with = "forms::opt_route",
        skip_serializing_if = "Option::is_none"
    )]
    pub vertices: Option<Vec<[f64; 2]>>,
}

/// `kind` of a `[[fault]]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(crate) enum FaultKind {
    Outage,
    Loss,
    Latency,
    PayloadCrash,
}

/// One `[[fault]]`.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct FileFault {
    pub kind: FaultKind,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub uav: Option<u32>,
    pub from_s: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub to_s: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub loss: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub extra_ms: Option<f64>,
}

impl From<Network> for FileNetwork {
    fn from(n: Network) -> Self {
        let mut f = FileNetwork {
            topology: TopologyKind::Full,
            range_m: None,
            fanout: None,
            edges: None,
            loss: n.loss,
            latency_ms: n.latency_ms,
            jitter_ms: n.jitter_ms,
        };
        f.topology = match n.topology {
            Topology::Full => TopologyKind::Full,
            Topology::Range { range_m } => {
                f.range_m = Some(range_m);
                TopologyKind::Range
            }
            Topology::Ring => TopologyKind::Ring,
            Topology::Line => TopologyKind::Line,
            Topology::Tree { fanout } => {
                f.fanout = Some(u32::try_from(fanout).unwrap_or(u32::MAX));
                TopologyKind::Tree
            }
            Topology::Explicit { edges } => {
                f.edges = Some(edges.iter().map(|&(a, b)| [a, b]).collect());
                TopologyKind::Explicit
            }
        };
        f
    }
}

impl From<&Obstacle> for FileObstacle {
    fn from(o: &Obstacle) -> Self {
        match o {
            Obstacle::Circle { center, radius_m } => FileObstacle {
                kind: ObstacleKind::Circle,
                center: Some(*center),
                radius_m: Some(*radius_m),
                vertices: None,
            },
            Obstacle::Polygon { vertices } => FileObstacle {
                kind: ObstacleKind::Polygon,
                center: None,
                radius_m: None,
                vertices: Some(vertices.clone()),
            },
        }
    }
}

impl From<&Fault> for FileFault {
    fn from(f: &Fault) -> Self {
        let blank = |kind, from_s, to_s| FileFault {
            kind,
            uav: None,
            from_s,
            to_s: Some(to_s),
            loss: None,
            extra_ms: None,
        };
        match *f {
            Fault::Outage { uav, from_s, to_s } => FileFault {
                uav: Some(uav),
                ..blank(FaultKind::Outage, from_s, to_s)
            },
            Fault::Loss { from_s, to_s, loss } => FileFault {
                loss: Some(loss),
                ..blank(FaultKind::Loss, from_s, to_s)
            },
            Fault::Latency {
                from_s,
                to_s,
                extra_ms,
            } => FileFault {
                extra_ms: Some(extra_ms),
                ..blank(FaultKind::Latency, from_s, to_s)
            },
            Fault::PayloadCrash { uav, at_s } => FileFault {
                uav: Some(uav),
                to_s: None,
                ..blank(FaultKind::PayloadCrash, at_s, at_s)
            },
        }
    }
}

impl From<&Scenario> for FileScenario {
    fn from(s: &Scenario) -> Self {
        FileScenario {
            name: s.name.clone(),
            description: s.description.clone(),
            duration_s: s.duration_s,
            seed: s.seed,
            params: s.params.clone(),
            network: s.network.clone().into(),
            gcs: s.gcs.clone(),
            plant: s.plant.clone(),
            uav: s.uavs.clone(),
            obstacle: s.obstacles.iter().map(FileObstacle::from).collect(),
            fault: s.faults.iter().map(FileFault::from).collect(),
        }
    }
}

/// TOML integers are i64: a seed is stored as the i64 with the same bits, so every u64 round-trips.
mod seed {
    use serde::{Deserialize, Deserializer, Serializer};

    pub(crate) fn serialize<S: Serializer>(v: &u64, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_i64(*v as i64)
    }

    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<u64, D::Error> {
        i64::deserialize(d).map(|v| v as u64)
    }
}
