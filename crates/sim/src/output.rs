//! `hil sim`'s outputs: run.mcap and summary.json in the output folder.

use std::fs;
use std::path::Path;

use anyhow::{Context, Result};
use rand::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;
use scenario::Scenario;

use super::{SimOptions, simulate};
use recorder::mcap_sink::McapSink;
use verdict::summary::{Summary, add_recorded_counts, write_summary};

/// The swarm key a simulation signs with when none is given: derived from the seed, so the same
/// seed gives the same bytes (a real run always uses a secret key from `hil keygen`).
pub fn key_from_seed(seed: u64) -> proto::Key {
    let mut bytes = [0u8; 32];
    ChaCha8Rng::seed_from_u64(seed ^ 0x5357_484c_4b45_5953).fill_bytes(&mut bytes);
    proto::Key::from_bytes(bytes)
}

/// Simulates `scenario` and writes `run.mcap` and `summary.json` into `out`.
pub fn simulate_to_dir(scenario: &Scenario, options: &SimOptions, out: &Path) -> Result<Summary> {
    fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let mcap_path = out.join("run.mcap");
    let recorder = record::create_file(&mcap_path, record::RecorderConfig::default())
        .with_context(|| format!("creating {}", mcap_path.display()))?;
    let mut sink = McapSink::new(recorder, scenario);
    let mut summary = simulate(scenario, options, &mut sink)?;
    add_recorded_counts(&mut summary.messages, sink.counts());
    summary.topics = verdict::summary::recorded_topics(sink.counts());
    if sink.errors() > 0 {
        summary
            .notes
            .push(format!("{} recording writes failed", sink.errors()));
    }
    sink.finish().context("finishing run.mcap")?;
    write_summary(out, &summary)?;
    verdict::report::write_plots(out, scenario, &mcap_path);
    Ok(summary)
}

/// Simulates `scenario` without recording it (`hil sim --no-recording`): only `summary.json`
/// is written into `out`. The judge sees the same ground truth, so the verdict is the one a
/// recorded run gets; the summary's recorded counts and topics are empty.
pub fn simulate_verdict_to_dir(
    scenario: &Scenario,
    options: &SimOptions,
    out: &Path,
) -> Result<Summary> {
    fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let mut summary = simulate(scenario, options, &mut recorder::sink::NullSink)?;
    summary
        .notes
        .push("not recorded (--no-recording): no run.mcap, no plots".into());
    write_summary(out, &summary)?;
    Ok(summary)
}
