//! Campaign files: a random generator with ranges, or a grid over a base scenario, and run k's
//! scenario — a pure function of the campaign and k, the same for every job, shard and machine.
//!
//! The format is documented by the built-in campaigns, `campaigns/random-encounters.toml` and
//! `campaigns/crossing-grid.toml` (`hil sweep show NAME` prints them). Errors name the file,
//! line, column and field, like scenario errors:
//!
//! ```text
//! my.toml:7:9: uavs.count: empty range: lo = 32 is greater than hi = 8
//! ```
//!
//! ```
//! let c = sweep::campaign::builtin("random-encounters").unwrap();
//! let (s, params) = c.run(7).unwrap();
//! assert_eq!(s.name, "random-encounters-7");
//! assert_eq!(params["uavs"], s.uavs.len());
//! assert_eq!(c.run(7).unwrap().0.to_toml(), s.to_toml());
//! ```

mod builtin;
mod error;
mod grid;
mod layout;
mod model;
mod obstacles;
mod parse;
mod random;
mod read;
mod seed;

use std::collections::BTreeMap;
use std::path::Path;

pub use builtin::{builtin, builtin_names, builtin_source};
pub use error::{CampaignError, CampaignErrors};
pub use model::{
    Axis, CampaignKind, Duration, GridSpec, Layout, NetworkSpec, ObstacleShape, ObstacleSpec,
    PlantSpec, RandomSpec, Range, UavSpec,
};
pub use seed::run_seed;

/// A campaign, read and checked.
#[derive(Debug, Clone, PartialEq)]
pub struct Campaign {
    /// Short name; run k's scenario is `<name>-<k>`.
    pub name: String,
    /// One or two sentences for humans.
    pub description: String,
    /// Number of runs (a grid: cells × seeds_per_cell).
    pub runs: u64,
    /// Campaign seed; run k's seed is [`run_seed`]`(seed, k)`.
    pub seed: u64,
    /// Random generator or grid.
    pub kind: CampaignKind,
    origin: String,
    source: String,
}

impl Campaign {
    /// Parses and checks a campaign. `origin` names the file in errors (`file:line:column:
    /// field: message`) and anchors a grid's relative `base` path.
    pub fn parse(text: &str, origin: &Path) -> Result<Campaign, CampaignErrors> {
        parse::parse(text, origin)
    }

    /// Reads and parses a campaign file.
    pub fn load(path: &Path) -> Result<Campaign, CampaignErrors> {
        let text = std::fs::read_to_string(path).map_err(|e| CampaignError {
            file: path.display().to_string(),
            line: 0,
            column: 0,
            field: String::new(),
            message: format!("cannot read campaign file: {e}"),
        })?;
        Self::parse(&text, path)
    }

    /// Number of runs.
    pub fn runs(&self) -> u64 {
        self.runs
    }

    /// Run k: its scenario (validated by the scenario crate) and the value of every axis, by
    /// [`Campaign::axes`] name (what `RunRecord::params` holds). Depends on the campaign and k
    /// only.
    pub fn run(
        &self,
        k: u64,
    ) -> Result<(scenario::Scenario, BTreeMap<String, serde_json::Value>), CampaignError> {
        if k >= self.runs {
            return Err(self.error(format!(
                "run {k} does not exist: the campaign has {} runs",
                self.runs
            )));
        }
        match &self.kind {
            CampaignKind::Random(spec) => {
                let (s, params) = random::generate(spec, &self.name, self.seed, k);
                // What `hil check` does: the text must read back as a valid scenario.
                let s = scenario::parse(&format!("{}.toml", s.name), &s.to_toml())
                    .map_err(|e| self.error(format!("run {k} is not a valid scenario: {e}")))?;
                Ok((s, params))
            }
            CampaignKind::Grid(g) => grid::run(g, &self.name, &self.origin, self.seed, k),
        }
    }

    /// The names of the params of every run, in a stable order: a random campaign's
    /// generated quantities (`layout`, `uavs`, `area_m`, …, `network.loss`, …, `realism`,
    /// `wind_mps`, `gust_mps`), or a grid's axis paths in declared order.
    ///
    /// Values that do not apply to a run (the acceleration limit with realism off) are null.
    pub fn axes(&self) -> Vec<String> {
        match &self.kind {
            CampaignKind::Random(_) => random::AXES.iter().map(|a| a.to_string()).collect(),
            CampaignKind::Grid(g) => g.axes.iter().map(|a| a.name.clone()).collect(),
        }
    }

    /// The campaign file as it was read (comments included), for `hil sweep show`.
    pub fn to_toml(&self) -> String {
        self.source.clone()
    }

    fn error(&self, message: String) -> CampaignError {
        CampaignError {
            file: self.origin.clone(),
            line: 0,
            column: 0,
            field: String::new(),
            message,
        }
    }
}
