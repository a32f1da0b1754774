//! What a run records and where: every message of a run as a [`sink::Recorded`] item, one
//! mapping of them to MCAP topics ([`mcap_sink`]) with their JSON Schemas ([`schemas`]) and the
//! build that made the file ([`build`]) — shared by `hil sim` and by the recorder process of a
//! real run, `hil record` ([`run`]), which takes the recorder links and the
//! groups and writes everything once.

pub mod build;
pub mod mcap_sink;
pub mod schemas;
pub mod sink;

mod dedup;
mod links;
mod process;
mod reject_sampler;

pub use process::run;
