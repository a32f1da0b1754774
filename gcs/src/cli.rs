//! Entry point of the `gcs` binary: exit 0 when every UAV landed, 1 otherwise.

use std::process::ExitCode;

use anyhow::{Result, bail};
use clap::Parser;

use crate::driver::{Args, run};

/// Runs the GCS with the process's arguments.
pub fn main() -> ExitCode {
    let args = Args::parse();
    tracing_subscriber::fmt()
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_default_env()
                .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("warn")),
        )
        .with_writer(std::io::stderr)
        .init();
    match start(args) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(e) => {
            eprintln!("gcs: error: {e:#}");
            ExitCode::from(2)
        }
    }
}

fn start(args: Args) -> Result<bool> {
    let scenario = match scenario::builtin(&args.scenario) {
        Some(s) => s,
        None => scenario::load(std::path::Path::new(&args.scenario))
            .map_err(|e| anyhow::anyhow!("{e}"))?,
    };
    let key = match (&args.key, args.no_key) {
        (Some(path), _) => Some(net::read_key(path)?),
        (None, true) => {
            tracing::warn!("GCS WITHOUT a swarm key: commands are unsigned");
            None
        }
        (None, false) => bail!("no swarm key: give --key FILE (see `hil keygen`) or --no-key"),
    };
    let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    for signal in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        signal_hook::flag::register(signal, std::sync::Arc::clone(&stop))?;
    }
    run(args, scenario, key, stop)
}
