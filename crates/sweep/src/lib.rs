//! Campaigns of swarm-hil: thousands of generated scenarios run with `hil sim` and judged by the
//! same judge, so a swarm engineer can see where a stack breaks.
//!
//! - [`campaign`]: the campaign file (random generator or grid over a base scenario), its
//!   validation with file:line:column errors, and run k's scenario — the same for every job,
//!   shard and machine.
//! - [`record`]: one line of `runs.jsonl` per run.
//! - [`report`]: rates with 95 % intervals, failure classes and what they have in common, the
//!   worst cases, plots and `report.md`.
//!
//! Pure: the runner (threads, files, progress) is `hil sweep`.

pub mod campaign;
pub mod record;
pub mod report;

pub use record::{FailureClass, RunRecord, RunTiming};
