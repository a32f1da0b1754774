//! `hil`: the swarm-hil command line (see `hil --help`).

fn main() -> std::process::ExitCode {
    hil::cli::main()
}
