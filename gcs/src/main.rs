//! `gcs`: the swarm-hil ground control station — the UDP driver around `gcs-core`'s timeline.

mod cli;
mod driver;

fn main() -> std::process::ExitCode {
    cli::main()
}
