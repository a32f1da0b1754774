//! swarm-hil's `hil` command: a thin command line over the crates that do each job — `hil run`
//! ([`supervisor`]), `hil sim` ([`sim`]), the plant and recorder processes ([`plant`],
//! [`recorder`]), `hil replay` ([`replay`]), `hil sweep` ([`sweep_runner`]) — the scenario
//! tools (`hil scenarios`, `hil scenario show`, `hil check`) and `hil keygen`.

pub mod cli;
