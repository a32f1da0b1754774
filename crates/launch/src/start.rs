//! What every process does first: the scenario it was given (a built-in name or a TOML file),
//! its swarm key (`--key FILE` or an explicit `--no-key`) and the flag SIGINT/SIGTERM set. Every
//! process — `payload`, `gcs`, `hil plant`, `hil record`, `hil run` — starts the same way.

use std::net::{Ipv4Addr, SocketAddrV4};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use anyhow::{Context, Result, bail};

/// A scenario by built-in name, or from a TOML file.
pub fn load_scenario(name_or_path: &str) -> Result<scenario::Scenario> {
    if let Some(s) = scenario::builtin(name_or_path) {
        return Ok(s);
    }
    let path = Path::new(name_or_path);
    if !path.exists() {
        bail!(
            "{name_or_path}: no such file and no built-in scenario of that name (built in: {})",
            scenario::builtin_names().join(", ")
        );
    }
    scenario::load(path).map_err(|e| anyhow::anyhow!("{e}"))
}

/// `--key FILE` or `--no-key`: every process is given one of them.
#[derive(Clone, Debug, PartialEq, clap::Args, serde::Serialize)]
pub struct KeyArgs {
    /// Swarm key file (see `hil keygen` or `payload keygen`).
    #[arg(long, conflicts_with = "no_key")]
    pub key: Option<PathBuf>,
    /// Run without a key: nothing is signed or verified (a warning is logged), so anyone on
    /// the network can command the swarm.
    #[arg(long)]
    pub no_key: bool,
}

impl KeyArgs {
    /// The key in `path`.
    pub fn file(path: PathBuf) -> Self {
        Self {
            key: Some(path),
            no_key: false,
        }
    }

    /// The key, `None` for `--no-key`; neither given is an error.
    pub fn load(&self) -> Result<Option<proto::Key>> {
        match (&self.key, self.no_key) {
            (Some(path), _) => Ok(Some(net::read_key(path)?)),
            (None, true) => {
                tracing::warn!("running WITHOUT a swarm key: nothing is signed or verified");
                Ok(None)
            }
            (None, false) => bail!(
                "no swarm key: give --key FILE (see `hil keygen` or `payload keygen`) or --no-key"
            ),
        }
    }
}

/// The GCS groups a process joins, on one interface.
#[derive(Clone, Debug, PartialEq, clap::Args, serde::Serialize)]
pub struct GroupArgs {
    /// GCS → UAV multicast group.
    #[arg(long)]
    pub downlink: SocketAddrV4,
    /// UAV → GCS multicast group (status and heartbeats as sent).
    #[arg(long)]
    pub uplink: SocketAddrV4,
    /// Interface address of the groups.
    #[arg(long, default_value = "127.0.0.1")]
    pub interface: Ipv4Addr,
}

impl From<&net::RunLayout> for GroupArgs {
    fn from(layout: &net::RunLayout) -> Self {
        Self {
            downlink: layout.downlink,
            uplink: layout.uplink,
            interface: layout.interface,
        }
    }
}

/// A flag set by SIGINT or SIGTERM.
pub fn stop_flag() -> Result<Arc<AtomicBool>> {
    let stop = Arc::new(AtomicBool::new(false));
    for signal in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        signal_hook::flag::register(signal, Arc::clone(&stop)).context("signal handler")?;
    }
    Ok(stop)
}
