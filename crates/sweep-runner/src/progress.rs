//! The terminal view of a campaign: a bar with the ETA and running counts of failures by class.

use std::collections::BTreeMap;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use sweep::RunRecord;

/// The bar and the counts.
pub struct Progress {
    bar: ProgressBar,
    runs: u64,
    failures: BTreeMap<String, u64>,
}

impl Progress {
    /// A bar for `todo` runs, the counts starting from the runs `done` already.
    pub fn new(todo: u64, done: &BTreeMap<u64, RunRecord>) -> Self {
        let bar = ProgressBar::with_draw_target(Some(todo), ProgressDrawTarget::stderr());
        if let Ok(style) = ProgressStyle::with_template(
            "{elapsed_precise} [{bar:30}] {pos}/{len} runs, ETA {eta}  {msg}",
        ) {
            bar.set_style(style.progress_chars("=> "));
        }
        let mut p = Self {
            bar,
            runs: 0,
            failures: BTreeMap::new(),
        };
        for r in done.values() {
            p.count(r);
        }
        p.bar.set_message(p.message());
        p
    }

    fn count(&mut self, r: &RunRecord) {
        self.runs += 1;
        for c in &r.failure_classes {
            *self.failures.entry(c.clone()).or_default() += 1;
        }
    }

    fn message(&self) -> String {
        if self.failures.is_empty() {
            return format!("{} runs, no failure", self.runs);
        }
        let by_class: Vec<String> = self
            .failures
            .iter()
            .map(|(c, n)| format!("{c} {n}"))
            .collect();
        format!("{} runs; failed: {}", self.runs, by_class.join(", "))
    }

    /// One more run finished.
    pub fn done(&mut self, r: &RunRecord) {
        self.count(r);
        self.bar.inc(1);
        self.bar.set_message(self.message());
    }

    /// The end (or a stop).
    pub fn finish(&self) {
        self.bar.abandon_with_message(self.message());
    }
}
