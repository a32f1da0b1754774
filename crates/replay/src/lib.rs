//! `hil replay RUN.mcap`: who came too close, when, how close, and why — from the recording
//! alone (the scenario is in it, on `/run/scenario`).
//!
//! ```text
//! $ hil sim paper-case3 --out out/c3 && hil replay out/c3/run.mcap --pair 0-1
//! run: paper-case3 — 148.9 s recorded, safe distance 15.0 m
//! min separation: 18.0 m between 0 and 1 at 79.4 s
//! violations: 0 (separation), 0 (obstacle)
//! (only pair 0-1)
//! no separation violation; closest approaches (1):
//!
//! closest approach 0-1: 18.0 m at 79.4 s
//!   - dropped link: 2 of 10 heartbeats from 1 to 0 dropped in 69.4–79.4 s (8 delivered), ...
//! ```
//!
//! The causes are looked up in the recording alone: [`timeline`] indexes it, [`evidence`] holds
//! one check per cause, [`diagnose`] runs them for each encounter, [`print`] writes the text;
//! [`unfinished`] says why missions did not finish (who was stuck, where, held by what).
//!
//! With `--verify`, every recorded decision is also made again from its recorded inputs and
//! compared ([`verify`]).
//!
//! Obstacle violations are listed after the pairs' ([`obstacles`]: whether the avoidance had
//! the obstacle among its constraints, chose a velocity inside its cone, or the UAV flew off its
//! commands).
//!
//! Exit status: 0 no violation, 1 violations (separation or obstacle), 2 the recording could not
//! be read, 3 (with `--verify`) recorded decisions did not come out the same.

pub mod diagnose;
pub mod evidence;
pub mod obstacles;
pub mod print;
pub mod timeline;
pub mod unfinished;
pub mod verify;

#[cfg(test)]
mod obstacle_tests;
#[cfg(test)]
mod tests;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result, anyhow, bail};

pub use diagnose::{Diagnosis, Encounter, EncounterKind, Options, diagnose};

use record::topics::RUN_SCENARIO;

/// `hil replay`'s arguments.
#[derive(Debug, clap::Args)]
pub struct ReplayArgs {
    /// The recording (`run.mcap` of `hil run` or `hil sim`).
    pub recording: PathBuf,
    /// Also write the plots and diagnosis.json into this folder.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Only this pair, e.g. `0-1`.
    #[arg(long, value_parser = parse_pair)]
    pub pair: Option<(u32, u32)>,
    /// Print the diagnosis as JSON instead of text.
    #[arg(long)]
    pub json: bool,
    /// How far back before a violation dropped heartbeats and decisions are looked at (s).
    #[arg(long, default_value_t = 10.0)]
    pub window_s: f64,
    /// Also make every recorded decision again from its recorded inputs with this build's
    /// avoidance and compare them bit for bit (exit 3 when any differs).
    #[arg(long)]
    pub verify: bool,
}

/// `A-B` as an ordered pair (smaller id first).
fn parse_pair(s: &str) -> Result<(u32, u32), String> {
    let (a, b) = s
        .split_once('-')
        .ok_or_else(|| format!("{s:?}: expected two UAV ids as A-B, e.g. 0-1"))?;
    let id = |x: &str| {
        x.trim()
            .parse::<u32>()
            .map_err(|e| format!("{x:?} in {s:?}: {e}"))
    };
    let (a, b) = (id(a)?, id(b)?);
    if a == b {
        return Err(format!("{s:?}: a pair needs two different UAVs"));
    }
    Ok((a.min(b), a.max(b)))
}

/// Runs `hil replay`: 0 no violation, 1 violations (separation or obstacle), 2 error (reported
/// on stderr), 3 decisions not reproduced (`--verify`).
pub fn run(args: ReplayArgs) -> ExitCode {
    match try_run(&args) {
        Ok((_, Some(v))) if !v.reproduced() => ExitCode::from(3),
        Ok((d, _)) if d.clean() => ExitCode::SUCCESS,
        Ok(_) => ExitCode::from(1),
        Err(e) => {
            eprintln!("hil replay: error: {e:#}");
            ExitCode::from(2)
        }
    }
}

fn try_run(args: &ReplayArgs) -> Result<(Diagnosis, Option<verify::VerifyReport>)> {
    if !(args.window_s.is_finite() && args.window_s > 0.0) {
        bail!(
            "--window-s must be a positive number of seconds, not {}",
            args.window_s
        );
    }
    let (diagnosis, scenario, verified) = diagnose_file(
        &args.recording,
        &Options {
            pair: args.pair,
            window_s: args.window_s,
            ..Options::default()
        },
        args.verify,
    )?;
    if let Some(out) = &args.out {
        std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
        verdict::report::write_plots(out, &scenario, &args.recording);
        let path = out.join("diagnosis.json");
        let json = serde_json::to_string_pretty(&diagnosis).context("encoding the diagnosis")?;
        std::fs::write(&path, json + "\n")
            .with_context(|| format!("writing {}", path.display()))?;
    }
    if args.json {
        let mut doc = serde_json::to_value(&diagnosis).context("encoding the diagnosis")?;
        if let Some(v) = &verified {
            doc["verify"] = serde_json::to_value(v).context("encoding the verification")?;
        }
        println!("{}", serde_json::to_string_pretty(&doc)?);
    } else {
        print!("{}", print::render(&diagnosis));
        if let Some(v) = &verified {
            print!("\n{}", v.render());
        }
        if let Some(out) = &args.out {
            println!("\nwrote {}", out.display());
        }
    }
    Ok((diagnosis, verified))
}

/// Reads the recording at `path` and diagnoses it; also returns the scenario it carries, and,
/// with `verify`, what making its decisions again found.
pub fn diagnose_file(
    path: &Path,
    options: &Options,
    verify: bool,
) -> Result<(Diagnosis, scenario::Scenario, Option<verify::VerifyReport>)> {
    // Read once: the messages and, for `verify`, the metadata come from the same bytes.
    let unreadable =
        |e: &dyn std::fmt::Display| anyhow!("{}: not a readable recording: {e}", path.display());
    let bytes = std::fs::read(path).map_err(|e| unreadable(&e))?;
    let read = record::read_all(&bytes).map_err(|e| unreadable(&e))?;
    let scenario = scenario_of(&read.messages)
        .with_context(|| format!("{}: no usable scenario in the recording", path.display()))?;
    let mut messages = read.messages;
    // A live recorder interleaves processes; the analysis wants log-time order.
    messages.sort_by_key(|m| m.log_time_ns);
    let truncation = read
        .truncated
        .then(|| read.stop_reason.unwrap_or_else(|| "cut short".into()));
    let verified = verify.then(|| verify::verify(&messages, &record::read_metadata(&bytes)));
    Ok((
        diagnose(&messages, &scenario, truncation, options),
        scenario,
        verified,
    ))
}

/// The scenario recorded on `/run/scenario`.
pub fn scenario_of(messages: &[record::RecordedMessage]) -> Result<scenario::Scenario> {
    let m = messages
        .iter()
        .find(|m| m.topic == RUN_SCENARIO)
        .ok_or_else(|| {
            anyhow!("no {RUN_SCENARIO} message (the recording is empty or was not written by hil)")
        })?;
    // Owned strings: a borrowed `ScenarioRecord` cannot hold a name with JSON escapes.
    #[derive(serde::Deserialize)]
    struct Owned {
        name: String,
        toml: String,
    }
    let rec: Owned = serde_json::from_slice(&m.data).context("decoding the scenario record")?;
    scenario::parse(&rec.name, &rec.toml)
        .map_err(|e| anyhow!("the recorded scenario does not parse: {e}"))
}

#[cfg(test)]
mod args_tests {
    use super::*;

    #[test]
    fn pairs_parse_in_either_order_and_bad_ones_are_refused() {
        assert_eq!(parse_pair("3-1"), Ok((1, 3)));
        assert_eq!(parse_pair("102-25600"), Ok((102, 25600)));
        assert!(parse_pair("1").is_err());
        assert!(parse_pair("1-x").is_err());
        assert!(parse_pair("2-2").is_err());
    }
}
