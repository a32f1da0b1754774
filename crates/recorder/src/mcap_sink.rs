//! The MCAP recording of a run: every [`Recorded`] item on its topic (the table in `record::topics`),
//! the exact datagram bytes on `/net/raw`, and Foxglove's `/tf` (10 Hz) and `/scene` (1 Hz).

use std::collections::BTreeMap;
use std::io::{Seek, Write};

use record::foxglove::Obstacle;
use record::{Recorder, topics};
use serde::Serialize;

use crate::schemas;
use crate::sink::{Recorded, Sink};

/// Records into an MCAP file.
pub struct McapSink<W: Write + Seek> {
    recorder: Recorder<W>,
    positions: BTreeMap<u32, [f64; 3]>,
    obstacles: Vec<Obstacle>,
    safe_radius_m: f64,
    last_tf_ns: Option<u64>,
    last_scene_ns: Option<u64>,
    errors: u64,
}

/// A rejected datagram as recorded on `/net/rejected`.
#[derive(Serialize)]
struct RejectedRecord<'a> {
    receiver: Option<u32>,
    reason: &'a str,
    len: usize,
    /// Datagrams this record stands for (1, or a flood's surplus of one second and reason).
    count: u64,
}

/// The run's scenario, as TOML, at log time 0.
#[derive(Serialize, serde::Deserialize)]
pub struct ScenarioRecord<'a> {
    /// Scenario name.
    pub name: &'a str,
    /// The whole scenario file.
    pub toml: String,
}

const TF_PERIOD_NS: u64 = 100_000_000;
const SCENE_PERIOD_NS: u64 = 1_000_000_000;

impl<W: Write + Seek> McapSink<W> {
    /// A sink writing to `recorder`; the scene shows `obstacles` and each UAV's safe-distance
    /// circle (radius = half the pair safe distance, so two circles touch at the safe distance).
    pub fn new(recorder: Recorder<W>, scenario: &scenario::Scenario) -> Self {
        let obstacles = scenario.obstacles.clone();
        let mut sink = Self {
            recorder,
            positions: BTreeMap::new(),
            obstacles,
            safe_radius_m: scenario.params.safe_distance_m / 2.0,
            last_tf_ns: None,
            last_scene_ns: None,
            errors: 0,
        };
        // Which build made it: decisions made again by another build may differ.
        if sink
            .recorder
            .write_metadata(crate::build::BUILD_METADATA, crate::build::build_metadata())
            .is_err()
        {
            sink.errors += 1;
        }
        // The scenario goes into the recording, so `hil replay` needs nothing but the file.
        let meta = ScenarioRecord {
            name: &scenario.name,
            toml: scenario.to_toml(),
        };
        sink.json(
            topics::RUN_SCENARIO,
            schemas::SCENARIO.0,
            &schemas::SCENARIO.1,
            0,
            &meta,
        );
        sink
    }

    /// Messages written per topic.
    pub fn counts(&self) -> &BTreeMap<String, u64> {
        self.recorder.counts()
    }

    /// Writes that failed (the run goes on; the summary says so).
    pub fn errors(&self) -> u64 {
        self.errors
    }

    /// Ends the current chunk, so a crash after this loses nothing before it.
    pub fn flush(&mut self) {
        if let Err(e) = self.recorder.flush_chunk() {
            self.fail(&e);
        }
    }

    /// Writes the summary section and returns the writer.
    pub fn finish(self) -> Result<W, record::RecordError> {
        self.recorder.finish()
    }

    fn fail(&mut self, e: &record::RecordError) {
        if self.errors == 0 {
            tracing::error!(error = %e, "recording failed (further errors are only counted)");
        }
        self.errors += 1;
    }

    fn json<T: Serialize + ?Sized>(
        &mut self,
        topic: &str,
        name: &str,
        schema: &record::JsonSchema,
        t_ns: u64,
        msg: &T,
    ) {
        if let Err(e) = self.recorder.write_json(topic, name, schema, t_ns, msg) {
            self.fail(&e);
        }
    }

    fn raw(&mut self, t_ns: u64, bytes: &[u8]) {
        if let Err(e) = self.recorder.write_raw(topics::NET_RAW, t_ns, bytes) {
            self.fail(&e);
        }
    }

    /// The 3-D view: frames at 10 Hz, scene at 1 Hz, from the latest positions.
    fn scene(&mut self, t_ns: u64) {
        if self.last_tf_ns.is_none_or(|l| t_ns >= l + TF_PERIOD_NS) {
            self.last_tf_ns = Some(t_ns);
            let frames: Vec<(String, [f64; 3])> = self
                .positions
                .iter()
                .map(|(id, p)| (format!("uav{id}"), *p))
                .collect();
            if let Err(e) = self.recorder.write_frame_transforms(t_ns, &frames) {
                self.fail(&e);
            }
        }
        if self
            .last_scene_ns
            .is_none_or(|l| t_ns >= l + SCENE_PERIOD_NS)
        {
            self.last_scene_ns = Some(t_ns);
            let uavs: Vec<(u32, [f64; 3], f64)> = self
                .positions
                .iter()
                .map(|(id, p)| (*id, *p, self.safe_radius_m))
                .collect();
            if let Err(e) = self
                .recorder
                .write_scene_update(t_ns, &uavs, &self.obstacles)
            {
                self.fail(&e);
            }
        }
    }
}

impl<W: Write + Seek> Sink for McapSink<W> {
    fn record(&mut self, t_s: f64, item: Recorded<'_>) {
        let t_ns = (t_s.max(0.0) * 1e9).round() as u64;
        match item {
            Recorded::State { id, sample } => {
                // A new sampling instant: draw the previous one's positions first.
                self.scene(t_ns);
                self.positions.insert(id, sample.position);
                self.json(
                    &topics::plant_state(id),
                    schemas::STATE.0,
                    &schemas::STATE.1,
                    t_ns,
                    sample,
                );
            }
            Recorded::Truth { id, sample } => self.json(
                &topics::plant_truth(id),
                schemas::TRUTH.0,
                &schemas::TRUTH.1,
                t_ns,
                sample,
            ),
            Recorded::Command { id, command } => self.json(
                &topics::uav_cmd(id),
                schemas::COMMAND.0,
                &schemas::COMMAND.1,
                t_ns,
                command,
            ),
            Recorded::Heartbeat {
                id,
                heartbeat,
                bytes,
            } => {
                self.json(
                    &topics::uav_heartbeat(id),
                    schemas::HEARTBEAT.0,
                    &schemas::HEARTBEAT.1,
                    t_ns,
                    heartbeat,
                );
                self.raw(t_ns, bytes);
            }
            Recorded::Status { id, status, bytes } => {
                self.json(
                    &topics::uav_status(id),
                    schemas::STATUS.0,
                    &schemas::STATUS.1,
                    t_ns,
                    status,
                );
                self.raw(t_ns, bytes);
            }
            Recorded::Gcs { command, bytes } => {
                self.json(
                    topics::GCS_COMMAND,
                    schemas::GCS.0,
                    &schemas::GCS.1,
                    t_ns,
                    command,
                );
                self.raw(t_ns, bytes);
            }
            Recorded::Air(report) => self.json(
                topics::AIR_DELIVERY,
                schemas::AIR.0,
                &schemas::AIR.1,
                t_ns,
                report,
            ),
            Recorded::Decision { id, record } => self.json(
                &topics::uav_decision(id),
                schemas::DECISION.0,
                &schemas::DECISION.1,
                t_ns,
                record,
            ),
            Recorded::Rejected {
                receiver,
                reason,
                bytes,
                count,
            } => {
                let r = RejectedRecord {
                    receiver,
                    reason: &reason,
                    len: bytes.len(),
                    count,
                };
                self.json(
                    topics::NET_REJECTED,
                    schemas::REJECTED.0,
                    &schemas::REJECTED.1,
                    t_ns,
                    &r,
                );
                self.raw(t_ns, bytes);
            }
        }
    }
}
