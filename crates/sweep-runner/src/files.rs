//! A campaign's output folder: `campaign.toml` and `sweep.json` (what was run), `runs.jsonl`
//! (one [`RunRecord`] a line, appended as runs finish and sorted by index at the end),
//! `timing.jsonl` (wall time per run, apart so that records are deterministic), the report.

use std::collections::BTreeMap;
use std::fs::{self, File, OpenOptions};
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use serde::{Deserialize, Serialize};
use sweep::{RunRecord, RunTiming};

/// `sweep.json`: what this folder holds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Meta {
    /// The campaign's name.
    pub campaign: String,
    /// Where its file was (a built-in's name otherwise): the origin of relative paths in it.
    pub origin: String,
    /// Runs in the campaign.
    pub runs: u64,
    /// This folder's shard `(index, count)`; `(0, 1)` for all runs.
    pub shard: (u64, u64),
}

/// The files of an output folder.
pub struct Folder {
    /// The folder.
    pub dir: PathBuf,
}

impl Folder {
    /// The folder `dir` (created if needed).
    pub fn create(dir: &Path) -> Result<Self> {
        fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        Ok(Self {
            dir: dir.to_path_buf(),
        })
    }

    /// An existing folder.
    pub fn open(dir: &Path) -> Result<Self> {
        if !dir.join("sweep.json").exists() {
            bail!("{}: not a campaign folder (no sweep.json)", dir.display());
        }
        Ok(Self {
            dir: dir.to_path_buf(),
        })
    }

    /// `runs.jsonl`.
    pub fn runs_path(&self) -> PathBuf {
        self.dir.join("runs.jsonl")
    }

    /// Writes `campaign.toml` and `sweep.json`.
    pub fn write_campaign(&self, text: &str, meta: &Meta) -> Result<()> {
        write(&self.dir.join("campaign.toml"), text.as_bytes())?;
        write(
            &self.dir.join("sweep.json"),
            &serde_json::to_vec_pretty(meta)?,
        )
    }

    /// `campaign.toml` and `sweep.json`.
    pub fn read_campaign(&self) -> Result<(String, Meta)> {
        let text = fs::read_to_string(self.dir.join("campaign.toml"))
            .with_context(|| format!("reading {}/campaign.toml", self.dir.display()))?;
        let meta = fs::read(self.dir.join("sweep.json"))
            .with_context(|| format!("reading {}/sweep.json", self.dir.display()))?;
        Ok((text, serde_json::from_slice(&meta)?))
    }

    /// Every complete record of `runs.jsonl`, by index (a line cut short by a crash or a kill
    /// is skipped and counted).
    pub fn read_records(&self) -> Result<(BTreeMap<u64, RunRecord>, usize)> {
        let path = self.runs_path();
        let mut records = BTreeMap::new();
        let mut skipped = 0;
        let Ok(file) = File::open(&path) else {
            return Ok((records, 0));
        };
        for line in BufReader::new(file).lines() {
            let line = line.with_context(|| format!("reading {}", path.display()))?;
            match serde_json::from_str::<RunRecord>(&line) {
                Ok(r) => {
                    records.insert(r.index, r);
                }
                Err(_) if line.trim().is_empty() => {}
                Err(_) => skipped += 1,
            }
        }
        Ok((records, skipped))
    }

    /// Appends one finished run.
    pub fn append(&self, record: &RunRecord, timing: &RunTiming) -> Result<()> {
        append_line(&self.runs_path(), &serde_json::to_string(record)?)?;
        append_line(
            &self.dir.join("timing.jsonl"),
            &serde_json::to_string(timing)?,
        )
    }

    /// Rewrites `runs.jsonl` sorted by index (atomically: a new file renamed over the old).
    pub fn write_sorted(&self, records: &BTreeMap<u64, RunRecord>) -> Result<()> {
        let mut text = String::new();
        for r in records.values() {
            text += &serde_json::to_string(r)?;
            text.push('\n');
        }
        write(&self.runs_path(), text.as_bytes())
    }
}

fn append_line(path: &Path, line: &str) -> Result<()> {
    let mut f = OpenOptions::new()
        .create(true)
        .append(true)
        .open(path)
        .with_context(|| format!("opening {}", path.display()))?;
    // One write per line, so a kill leaves at most the last line cut short.
    f.write_all(format!("{line}\n").as_bytes())
        .with_context(|| format!("writing {}", path.display()))
}

/// Writes `bytes` to `path` through a temporary file and a rename.
pub fn write(path: &Path, bytes: &[u8]) -> Result<()> {
    let tmp = path.with_extension("tmp");
    fs::write(&tmp, bytes).with_context(|| format!("writing {}", tmp.display()))?;
    fs::rename(&tmp, path).with_context(|| format!("renaming to {}", path.display()))
}
