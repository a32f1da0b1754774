//! `gcs`: the swarm-hil ground control station.

fn main() -> std::process::ExitCode {
    gcs::cli::main()
}
