//! Scenario files for swarm-hil: the TOML schema, its validation with file:line:column errors,
//! and the built-in scenarios (the paper's Cases 1–4 and the §5 HIL crossing patrol).
//!
//! A scenario says who flies where (UAVs, routes, obstacles), with which parameters, over which
//! radio (topology, loss, latency, scheduled faults), and what the GCS commands when. Unknown
//! keys are errors, and every error names the file, line, column and field:
//!
//! ```text
//! crossing.toml:12:9: uav[3].route: invalid type: string "east", expected an array of [x, y] points
//! crossing.toml:20:9: uav[4].start: UAV 111 starts 10.0 m from UAV 110 (uav[2]), closer than safe_distance_m = 15
//! ```
//!
//! ```
//! let s = scenario::builtin(scenario::DEFAULT_SCENARIO).unwrap();
//! assert_eq!(s.uavs.len(), 8);
//! assert_eq!(scenario::parse("copy.toml", &s.to_toml()).unwrap(), s);
//!
//! let err = scenario::parse("bad.toml", "name = \"x\"\nduration_s = 10\nspeed = 3\n").unwrap_err();
//! assert_eq!(err.0[0].line, 3);
//! assert!(err.to_string().starts_with("bad.toml:3:1: speed: unknown field `speed`"));
//! ```

mod builtin;
mod error;
mod file;
mod forms;
pub mod fuzzing;
pub mod geometry;
mod model;
mod parse;
mod spans;
mod validate;

pub use builtin::{DEFAULT_SCENARIO, builtin, builtin_names, builtin_source};
pub use error::{ErrorKind, LoadError, ScenarioError, ScenarioErrors};
pub use model::{
    Fault, GcsSilencePolicy, GcsTimeline, Land, Network, Obstacle, Params, PlantOptions, RouteMode,
    Scenario, StartMission, Topology, Uav, Variant,
};
pub use parse::{load, parse};
