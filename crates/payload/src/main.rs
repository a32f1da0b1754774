//! `payload`: one UAV's payload software, as it runs on a companion board or on the bench PC.

mod cli;
mod driver;
mod plant_link;
mod radio;

fn main() -> std::process::ExitCode {
    let args = <cli::Args as clap::Parser>::parse();
    match cli::run(args) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("payload: error: {e:#}");
            std::process::ExitCode::FAILURE
        }
    }
}
