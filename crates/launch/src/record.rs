//! `hil record`'s options: parsed by the recorder process, written by `hil run`.

use std::net::SocketAddr;
use std::path::PathBuf;

/// Options of `hil record`.
#[derive(Clone, Debug, PartialEq, clap::Args, serde::Serialize)]
pub struct RecordArgs {
    /// Scenario (for the 3-D scene: obstacles and safe distance).
    pub scenario: String,
    /// The recorder's own address: TCP for the recorder links, UDP for plain datagrams.
    #[arg(long)]
    pub listen: SocketAddr,
    /// The GCS groups.
    #[command(flatten)]
    #[serde(flatten)]
    pub groups: crate::GroupArgs,
    /// The MCAP file to write.
    #[arg(long)]
    pub out: PathBuf,
    /// `--key FILE` or `--no-key`.
    #[command(flatten)]
    #[serde(flatten)]
    pub swarm_key: crate::KeyArgs,
    /// Write the per-topic counts as JSON here on exit.
    #[arg(long)]
    pub counters_out: Option<PathBuf>,
}
