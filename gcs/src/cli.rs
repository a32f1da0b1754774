//! Entry point of the `gcs` binary: exit 0 when every UAV landed, 1
//! ([`launch::GCS_FINISHED_NOT_ALL_LANDED`]) when its timeline ended otherwise, 2 on an error.

use std::process::ExitCode;

use anyhow::Result;
use clap::Parser;
use launch::GcsArgs;

use crate::driver::run;

/// The ground control station of a swarm-hil run: broadcasts launch, patrol, recover and land
/// over the GCS group and follows the UAVs' statuses.
#[derive(Debug, Parser)]
#[command(name = "gcs", version)]
struct Cli {
    #[command(flatten)]
    args: GcsArgs,
}

/// Runs the GCS with the process's arguments.
pub fn main() -> ExitCode {
    let args = Cli::parse().args;
    tracing_subscriber::fmt()
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_default_env()
                .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("warn")),
        )
        .with_writer(std::io::stderr)
        .init();
    match start(args) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(launch::GCS_FINISHED_NOT_ALL_LANDED as u8),
        Err(e) => {
            eprintln!("gcs: error: {e:#}");
            ExitCode::from(2)
        }
    }
}

fn start(args: GcsArgs) -> Result<bool> {
    let scenario = launch::load_scenario(&args.scenario)?;
    let key = args.swarm_key.load()?;
    let stop = launch::stop_flag()?;
    run(args, scenario, key, stop)
}
