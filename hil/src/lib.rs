//! swarm-hil's `hil` command: run the swarm as real processes (`hil run`), simulate it in one
//! process in virtual time (`hil sim`), the plant and recorder processes (`hil plant`,
//! `hil record`), scenario tools (`hil scenarios`, `hil scenario show`, `hil check`) and the
//! diagnosis of recorded runs (`hil replay`), and campaigns of generated scenarios (`hil sweep`).

pub mod analysis;
pub mod cli;
pub mod judging;
pub mod mcap_sink;
pub mod models;
pub mod plant;
pub mod recorder;
pub mod replay;
pub mod report;
pub mod run;
pub mod schemas;
pub mod sim;
pub mod sink;
pub mod summary;
pub mod sweep;

use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use anyhow::{Context, Result, bail};

/// A UAV counts as landed at its launch point within this horizontal distance (m).
pub const LANDING_TOLERANCE_M: f64 = 10.0;
/// A UAV at most this high is on the ground (m), as the payload's `ground_height_m`.
pub const GROUND_HEIGHT_M: f64 = 0.2;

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

/// The swarm key from `--key FILE` / `--no-key`: one of them must be given.
pub fn key_from_args(key: Option<&Path>, no_key: bool) -> Result<Option<proto::Key>> {
    match (key, no_key) {
        (Some(path), _) => Ok(Some(net::read_key(path)?)),
        (None, true) => {
            tracing::warn!("running WITHOUT a swarm key: nothing is signed or verified");
            Ok(None)
        }
        (None, false) => bail!("no swarm key: give --key FILE (see `hil keygen`) or --no-key"),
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

/// Name of the MCAP metadata record that says which build made a recording.
pub const BUILD_METADATA: &str = "swarm-hil.build";

/// This build: `hil`'s version and the git revision it was built from.
pub fn build_metadata() -> std::collections::BTreeMap<String, String> {
    [
        ("version", env!("CARGO_PKG_VERSION")),
        ("git_revision", env!("HIL_GIT_REVISION")),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v.to_string()))
    .collect()
}

/// A build's metadata for a person: `hil 0.1.0 (git 0123456789ab)`.
pub fn describe_build(m: &std::collections::BTreeMap<String, String>) -> String {
    let get = |k: &str| m.get(k).map_or("?", String::as_str);
    format!("hil {} (git {})", get("version"), get("git_revision"))
}
