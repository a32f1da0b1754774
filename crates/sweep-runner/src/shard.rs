//! Which runs a process takes: shard I of N owns the runs k with k mod N = I, so N processes on
//! N machines (a Kubernetes Indexed Job, a Slurm array) cover a campaign exactly once.

use std::str::FromStr;

use anyhow::{Context, Result, bail};

/// Shard `index` of `count`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// From 0.
    pub index: u64,
    /// At least 1.
    pub count: u64,
}

impl Shard {
    /// Every run.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Whether run `k` is this shard's.
    pub fn owns(&self, k: u64) -> bool {
        k % self.count == self.index
    }

    /// Shard i of `count`, i from the batch engine's environment.
    pub fn from_env(count: u64) -> Result<Self> {
        let var = |name: &str| std::env::var(name).ok();
        let index = if let Some(i) = var("JOB_COMPLETION_INDEX") {
            i.parse::<u64>()
                .with_context(|| format!("JOB_COMPLETION_INDEX={i}"))?
        } else if let Some(i) = var("SLURM_ARRAY_TASK_ID") {
            let id = i
                .parse::<u64>()
                .with_context(|| format!("SLURM_ARRAY_TASK_ID={i}"))?;
            let min = var("SLURM_ARRAY_TASK_MIN")
                .and_then(|m| m.parse::<u64>().ok())
                .unwrap_or(0);
            id.checked_sub(min)
                .context("SLURM_ARRAY_TASK_ID below SLURM_ARRAY_TASK_MIN")?
        } else {
            bail!(
                "--shards {count}: neither JOB_COMPLETION_INDEX nor SLURM_ARRAY_TASK_ID is set (use --shard I/N)"
            );
        };
        Shard::new(index, count)
    }

    fn new(index: u64, count: u64) -> Result<Self> {
        if count == 0 || index >= count {
            bail!(
                "shard {index}/{count}: the index must be below the count, and the count at least 1"
            );
        }
        Ok(Shard { index, count })
    }
}

impl FromStr for Shard {
    type Err = anyhow::Error;

    fn from_str(s: &str) -> Result<Self> {
        let (i, n) = s
            .split_once('/')
            .with_context(|| format!("--shard {s}: expected I/N, e.g. 0/4"))?;
        let parse = |x: &str| {
            x.trim()
                .parse::<u64>()
                .with_context(|| format!("--shard {s}: {x:?} is not a number"))
        };
        Shard::new(parse(i)?, parse(n)?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_cover_every_run_once() {
        let shards: Vec<Shard> = (0..3).map(|i| format!("{i}/3").parse().unwrap()).collect();
        for k in 0..100 {
            assert_eq!(shards.iter().filter(|s| s.owns(k)).count(), 1);
        }
        assert!("3/3".parse::<Shard>().is_err());
        assert!("1/0".parse::<Shard>().is_err());
        assert!("x".parse::<Shard>().is_err());
    }
}
