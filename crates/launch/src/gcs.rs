//! The `gcs` binary's options: parsed by the GCS, written by `hil run`.

use std::net::SocketAddr;
use std::path::PathBuf;

/// The `gcs` exit code when its timeline ended (done, out of time, or stopped) without every
/// UAV landed: a finished GCS, unlike a crash, is not restarted. 0 is every UAV landed; 2 an
/// error before or while running.
pub const GCS_FINISHED_NOT_ALL_LANDED: i32 = 1;

/// Options of the `gcs` binary.
#[derive(Clone, Debug, PartialEq, clap::Args, serde::Serialize)]
pub struct GcsArgs {
    /// Scenario: a built-in name or a TOML file.
    pub scenario: String,
    /// The GCS groups.
    #[command(flatten)]
    #[serde(flatten)]
    pub groups: crate::GroupArgs,
    /// `--key FILE` or `--no-key`.
    #[command(flatten)]
    #[serde(flatten)]
    pub swarm_key: crate::KeyArgs,
    /// Sim-time speed of the run.
    #[arg(long, default_value_t = 1.0)]
    pub speed: f64,
    /// Give up when sim time passes this (default: the scenario's duration).
    #[arg(long)]
    pub duration_s: Option<f64>,
    /// The recorder: every command also goes over its lossless link.
    #[arg(long)]
    pub recorder: Option<SocketAddr>,
    /// Write the final counters and statuses as JSON here on exit.
    #[arg(long)]
    pub counters_out: Option<PathBuf>,
    /// Take over a swarm already flying (this GCS replaces one that died): listen until every
    /// UAV's status is heard, then go on with the mission where the statuses say it is.
    #[arg(long)]
    pub resume: bool,
}
