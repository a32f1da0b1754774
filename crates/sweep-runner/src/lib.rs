//! `hil sweep`: Monte Carlo and parameter campaigns. A campaign file (or a built-in) generates
//! run k's scenario, the same whatever `--jobs`, shard or machine; every run is `hil sim` of it,
//! judged by the same judge; one JSON line per run, then `report.json`, `report.md` and plots.
//!
//! ```text
//! hil sweep random-encounters --out out/sweep          # every core, progress with ETA
//! hil sweep random-encounters --out out/sweep --resume # after a Ctrl-C: the rest
//! hil sweep random-encounters --shards 4 --out s/$JOB_COMPLETION_INDEX   # one shard
//! hil sweep merge s/0 s/1 s/2 s/3 --out out/merged     # one report
//! hil sweep show out/sweep 17 > run-17.toml            # run 17's scenario, for hil sim / run
//! ```

mod files;
mod merge;
mod progress;
mod record;
mod runner;
mod shard;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use sweep::campaign::{self, Campaign};

use files::{Folder, Meta};

pub use record::{from_summary, straight_line_time_s};
pub use shard::Shard;

/// `hil sweep`'s arguments.
#[derive(Debug, clap::Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct SweepArgs {
    #[command(subcommand)]
    command: Option<SweepCommand>,
    #[command(flatten)]
    run: RunArgs,
}

/// Running a campaign.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// A built-in campaign name (see `hil sweep list`) or a campaign TOML file.
    #[arg(required = true)]
    pub campaign: Option<String>,
    /// Output folder: runs.jsonl, report.json, report.md, plots. `{shard}` in it becomes the
    /// shard's index (one folder per shard on a shared volume).
    #[arg(long, default_value = "out/sweep")]
    pub out: PathBuf,
    /// Runs at once (default: the number of cores).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Only the runs k with k mod N = I (`I/N`, I from 0).
    #[arg(long, conflicts_with = "shards")]
    pub shard: Option<Shard>,
    /// N shards, this one's index from the batch engine: `JOB_COMPLETION_INDEX` (a Kubernetes
    /// Indexed Job) or `SLURM_ARRAY_TASK_ID` (a Slurm array, less `SLURM_ARRAY_TASK_MIN`).
    #[arg(long)]
    pub shards: Option<u64>,
    /// Only the first N runs of the campaign (a quick look; the same runs as in a full sweep).
    #[arg(long)]
    pub runs: Option<u64>,
    /// Continue in a folder that holds some runs already (after a Ctrl-C or a kill).
    #[arg(long)]
    pub resume: bool,
}

#[derive(Debug, clap::Subcommand)]
enum SweepCommand {
    /// List the built-in campaigns.
    List,
    /// Print a built-in campaign as TOML; or, with a campaign folder and an index, run k's
    /// scenario (for `hil sim`, `hil run`, `hil replay`).
    Show {
        /// A built-in campaign name, or a campaign output folder.
        what: String,
        /// Run index (with a folder).
        k: Option<u64>,
    },
    /// Merge the folders of several shards (or partial runs) into one report.
    Merge {
        /// The folders.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// Where the merged runs and report go.
        #[arg(long)]
        out: PathBuf,
    },
}

/// Runs `hil sweep`.
pub fn main(args: SweepArgs) -> Result<ExitCode> {
    match args.command {
        Some(SweepCommand::List) => {
            for name in campaign::builtin_names() {
                let c = campaign::builtin(name).context("built-in campaign")?;
                println!("{name:<24} {} runs: {}", c.runs(), c.description);
            }
            Ok(ExitCode::SUCCESS)
        }
        Some(SweepCommand::Show { what, k }) => show(&what, k),
        Some(SweepCommand::Merge { dirs, out }) => merge::merge(&dirs, &out),
        None => run_campaign(&args.run),
    }
}

/// A campaign by built-in name or file: the campaign, its text and its origin.
fn load(name_or_path: &str) -> Result<(Campaign, String, String)> {
    if let (Some(c), Some(text)) = (
        campaign::builtin(name_or_path),
        campaign::builtin_source(name_or_path),
    ) {
        return Ok((c, text.to_string(), name_or_path.to_string()));
    }
    let path = Path::new(name_or_path);
    if !path.exists() {
        bail!(
            "{name_or_path}: no such file and no built-in campaign of that name (built in: {})",
            campaign::builtin_names().join(", ")
        );
    }
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let origin = std::fs::canonicalize(path)?;
    let c = Campaign::parse(&text, &origin).map_err(|e| anyhow::anyhow!("{e}"))?;
    Ok((c, text, origin.display().to_string()))
}

/// The campaign a folder was made with.
fn load_folder(folder: &Folder) -> Result<(Campaign, String, Meta)> {
    let (text, meta) = folder.read_campaign()?;
    let c = match campaign::builtin(&meta.origin) {
        Some(c) if campaign::builtin_source(&meta.origin) == Some(text.as_str()) => c,
        _ => Campaign::parse(&text, Path::new(&meta.origin)).map_err(|e| anyhow::anyhow!("{e}"))?,
    };
    Ok((c, text, meta))
}

fn show(what: &str, k: Option<u64>) -> Result<ExitCode> {
    match k {
        None => match campaign::builtin_source(what) {
            Some(text) => {
                print!("{text}");
                Ok(ExitCode::SUCCESS)
            }
            None => bail!(
                "no built-in campaign {what:?} (built in: {}); give a campaign folder and a run index to see a run",
                campaign::builtin_names().join(", ")
            ),
        },
        Some(k) => {
            let folder = Folder::open(Path::new(what))?;
            let (c, _, _) = load_folder(&folder)?;
            if k >= c.runs() {
                bail!(
                    "run {k}: the campaign has {} runs (0..{})",
                    c.runs(),
                    c.runs()
                );
            }
            let (scenario, _) = c.run(k).map_err(|e| anyhow::anyhow!("run {k}: {e}"))?;
            print!("{}", scenario.to_toml());
            Ok(ExitCode::SUCCESS)
        }
    }
}

fn run_campaign(args: &RunArgs) -> Result<ExitCode> {
    let name = args.campaign.as_deref().context("which campaign?")?;
    let (campaign, text, origin) = load(name)?;
    let shard = match (args.shard, args.shards) {
        (Some(s), _) => s,
        (None, Some(n)) => Shard::from_env(n)?,
        (None, None) => Shard::ALL,
    };
    let total = args
        .runs
        .map_or(campaign.runs(), |n| n.min(campaign.runs()));
    let out = PathBuf::from(
        args.out
            .to_string_lossy()
            .replace("{shard}", &shard.index.to_string()),
    );
    let folder = Folder::create(&out)?;
    let meta = Meta {
        campaign: campaign.name.clone(),
        origin,
        runs: total,
        shard: (shard.index, shard.count),
    };
    let (mut done, skipped) = folder.read_records()?;
    if !done.is_empty() && !args.resume {
        bail!(
            "{} holds {} runs already: add --resume to continue them, or choose another --out",
            out.display(),
            done.len()
        );
    }
    if args.resume && !done.is_empty() {
        let (old_text, old_meta) = folder.read_campaign()?;
        if old_text != text || old_meta != meta {
            bail!(
                "{} was made with another campaign or shard: --resume needs the same",
                out.display()
            );
        }
    }
    if skipped > 0 {
        eprintln!("hil sweep: {skipped} cut-short line(s) of runs.jsonl will be run again");
    }
    folder.write_campaign(&text, &meta)?;
    let todo: Vec<u64> = (0..total)
        .filter(|k| shard.owns(*k) && !done.contains_key(k))
        .collect();
    let jobs = args
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let stop = launch::stop_flag()?;
    let mut bar = progress::Progress::new(todo.len() as u64, &done);
    let started = std::time::Instant::now();
    runner::run(&campaign, &todo, jobs, &folder, &stop, |r| bar.done(r))?;
    bar.finish();
    let wall = started.elapsed().as_secs_f64();
    let (records, _) = folder.read_records()?;
    folder.write_sorted(&records)?;
    done = records;
    let expected = (0..total).filter(|k| shard.owns(*k)).count();
    merge::write_report(&folder, &campaign, &done)?;
    let ran: Vec<&sweep::RunRecord> = done.values().collect();
    let uav_h: f64 = ran.iter().map(|r| r.uav_hours).sum();
    println!(
        "{}: {} of {expected} runs in {} ({} jobs, {wall:.1} s this time; {:.2} runs/s, {:.1} simulated UAV-hours)",
        campaign.name,
        done.len(),
        out.display(),
        jobs,
        todo.len() as f64 / wall.max(1e-9),
        uav_h
    );
    println!("report: {}", out.join("report.md").display());
    if done.len() < expected {
        println!(
            "stopped before the end: continue with `hil sweep {name} --out {} --resume`",
            out.display()
        );
        return Ok(ExitCode::FAILURE);
    }
    Ok(ExitCode::SUCCESS)
}
