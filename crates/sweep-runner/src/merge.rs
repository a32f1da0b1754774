//! The report of a folder, and `hil sweep merge`: the runs of several shards (or partial runs)
//! of one campaign in one folder with one report, the same as one local run would give.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Result, bail};
use sweep::RunRecord;
use sweep::campaign::Campaign;

use super::files::{Folder, Meta};

/// `report.json`, `report.md` and the plots of `records` into `folder`.
pub fn write_report(
    folder: &Folder,
    campaign: &Campaign,
    records: &BTreeMap<u64, RunRecord>,
) -> Result<()> {
    let list: Vec<RunRecord> = records.values().cloned().collect();
    let mut report = sweep::report::build(&campaign.name, &campaign.axes(), &list);
    // The records do not carry the safe distance: the campaign's first run says it.
    if let Ok((scenario, _)) = campaign.run(0) {
        report.safe_distance_m = Some(scenario.params.safe_distance_m);
        report.safe_distance_source = "the campaign's scenarios (params.safe_distance_m)".into();
    }
    super::files::write(
        &folder.dir.join("report.json"),
        &serde_json::to_vec_pretty(&report)?,
    )?;
    super::files::write(
        &folder.dir.join("report.md"),
        sweep::report::markdown(&report).as_bytes(),
    )?;
    let plots = folder.dir.join(sweep::report::PLOTS_DIR);
    std::fs::create_dir_all(&plots)?;
    if let Err(e) = sweep::report::write_plots(&report, &list, &plots) {
        eprintln!("hil sweep: plots not written: {e}");
    }
    Ok(())
}

/// Merges `dirs` into `out`.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<ExitCode> {
    let mut text: Option<(String, Meta)> = None;
    let mut all: BTreeMap<u64, RunRecord> = BTreeMap::new();
    let mut campaign = None;
    for dir in dirs {
        let folder = Folder::open(dir)?;
        let (t, meta) = folder.read_campaign()?;
        match &text {
            Some((t0, m0)) if *t0 != t || m0.campaign != meta.campaign || m0.runs != meta.runs => {
                bail!(
                    "{}: another campaign than {} (campaign.toml or its run count differ)",
                    dir.display(),
                    dirs[0].display()
                )
            }
            Some(_) => {}
            None => {
                campaign = Some(super::load_folder(&folder)?.0);
                text = Some((t, meta));
            }
        }
        let (records, skipped) = folder.read_records()?;
        if skipped > 0 {
            eprintln!(
                "hil sweep merge: {}: {skipped} cut-short line(s) left out",
                dir.display()
            );
        }
        for (k, r) in records {
            match all.get(&k) {
                Some(old) if *old != r => bail!(
                    "run {k} differs between the folders: not the same campaign, build or machine type"
                ),
                _ => {
                    all.insert(k, r);
                }
            }
        }
    }
    let (Some((text, mut meta)), Some(campaign)) = (text, campaign) else {
        bail!("nothing to merge");
    };
    meta.shard = (0, 1);
    let folder = Folder::create(out)?;
    folder.write_campaign(&text, &meta)?;
    folder.write_sorted(&all)?;
    write_report(&folder, &campaign, &all)?;
    let missing = meta.runs.saturating_sub(all.len() as u64);
    println!(
        "{}: {} of {} runs merged into {}{}",
        meta.campaign,
        all.len(),
        meta.runs,
        out.display(),
        if missing > 0 {
            format!(" ({missing} missing)")
        } else {
            String::new()
        }
    );
    Ok(if missing == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}
