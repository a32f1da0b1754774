//! One UAV's payload software: the sans-IO core that every driver (the `payload` binary on a
//! board or on the bench, and `hil sim`) steps.
//!
//! The core never opens a socket, reads a clock or sleeps (the `quinn-proto` style): the driver
//! hands it sim time and inputs — state samples from the plant, authenticated heartbeats from the
//! mesh, GCS commands — and pulls out what to send ([`Transmit`]) and what happened ([`Event`]).
//!
//! ```
//! use payload::{Payload, PayloadConfig, Transmit};
//! use proto::plant_to_uav::StateSample;
//!
//! let mut uav = Payload::new(PayloadConfig::new(113)).unwrap();
//! uav.handle_state(0.0, StateSample { t_s: 0.0, position: [-260.0, -80.0, 0.0], velocity: [0.0; 3] });
//! // On the ground with no mission, the first command is to stay put.
//! match uav.poll_transmit() {
//!     Some(Transmit::Command(c)) => assert_eq!(c.velocity, [0.0; 3]),
//!     other => panic!("expected a command, got {other:?}"),
//! }
//! ```
//!
//! Modes: ground → launch (climb vertically to the cruise altitude) → mission (goto or patrol)
//! → recover (return to the launch point at altitude) → land → landed; hold and failsafe suspend
//! and resume. Rates come from the mission (defaults: command 4 Hz, heartbeat 1 Hz; state samples
//! arrive at the plant's 10 Hz). Recover lands automatically on arrival at the launch point (like
//! PX4's return-to-launch); a `Land` command lands where the UAV is.

mod config;
mod core;
mod guidance;
mod mission;
mod navigator;
mod output;
mod progress;
mod roadmap;
mod route;

pub use crate::config::{GcsSilencePolicy, PayloadConfig};
pub use crate::core::{Payload, PayloadError};
pub use crate::guidance::Gains;
pub use crate::mission::{Mission, MissionError, Rates, obstacle_from_wire, variant_from_wire};
pub use crate::navigator::{Navigator, Planned, Replan, Steer};
pub use crate::output::{Event, Transmit};
pub use crate::progress::{PROGRESS_STEP_M, Progress, STUCK_AFTER_S};
pub use crate::roadmap::{Path, PathKind, ROUTE_CLEARANCE_M, Roadmap, path_length};
pub use crate::route::RouteFollower;
