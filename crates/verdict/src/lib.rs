//! The verdict of a run: the judge fed alike from a live `hil sim` ([`judging::JudgeSink`]) and
//! from a recording ([`analysis`], for `hil run` and `hil replay`), `summary.json`
//! ([`summary::Summary`]) and the plots ([`report`]).

pub mod analysis;
pub mod judging;
pub mod report;
pub mod summary;
