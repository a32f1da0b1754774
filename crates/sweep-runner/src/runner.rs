//! Runs a campaign's runs on every core: each run is `hil sim` of run k's scenario (the same code
//! path and the same judge as a single `hil sim`), without a recording. Workers take the next
//! index from a shared counter and hand their record to the writer, which appends it at once, so
//! a Ctrl-C or a kill keeps every finished run.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc::channel;
use std::time::Instant;

use anyhow::Result;
use sweep::campaign::Campaign;
use sweep::{RunRecord, RunTiming};

use super::files::Folder;
use recorder::sink::NullSink;
use sim::{SimOptions, key_from_seed, simulate};

/// Runs `todo` (run indices of `campaign`) with `jobs` workers; `on_done` sees every record as
/// it is written. Stops taking new runs once `stop` is set, and abandons the runs under way.
pub fn run(
    campaign: &Campaign,
    todo: &[u64],
    jobs: usize,
    folder: &Folder,
    stop: &Arc<AtomicBool>,
    mut on_done: impl FnMut(&RunRecord),
) -> Result<()> {
    let next = AtomicUsize::new(0);
    let (tx, rx) = channel::<(RunRecord, RunTiming)>();
    std::thread::scope(|scope| -> Result<()> {
        for _ in 0..jobs.max(1) {
            let tx = tx.clone();
            let next = &next;
            scope.spawn(move || {
                while !stop.load(Ordering::Relaxed) {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(&k) = todo.get(i) else { break };
                    if let Some(done) = one_run(campaign, k, stop)
                        && tx.send(done).is_err()
                    {
                        break;
                    }
                }
            });
        }
        drop(tx);
        for (record, timing) in rx {
            folder.append(&record, &timing)?;
            on_done(&record);
        }
        Ok(())
    })
}

/// Run `k`; `None` when it was abandoned for a stop.
fn one_run(campaign: &Campaign, k: u64, stop: &Arc<AtomicBool>) -> Option<(RunRecord, RunTiming)> {
    let started = Instant::now();
    let record = match campaign.run(k) {
        Err(e) => super::record::crashed(
            k,
            format!("{}-{k}", campaign.name),
            0,
            Default::default(),
            format!("generating the scenario: {e}"),
        ),
        Ok((scenario, params)) => {
            let options = SimOptions {
                seed: Some(scenario.seed),
                key: Some(key_from_seed(scenario.seed)),
                cancel: Some(Arc::clone(stop)),
            };
            match simulate(&scenario, &options, &mut NullSink) {
                Ok(summary) => super::record::from_summary(k, &scenario, params, &summary),
                Err(_) if stop.load(Ordering::Relaxed) => return None,
                Err(e) => super::record::crashed(
                    k,
                    scenario.name.clone(),
                    scenario.seed,
                    params,
                    format!("{e:#}"),
                ),
            }
        }
    };
    let timing = RunTiming {
        index: k,
        wall_s: started.elapsed().as_secs_f64(),
    };
    Some((record, timing))
}
