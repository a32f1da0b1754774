//! One UAV's payload software: the sans-IO core that every driver (the `payload` binary on a
//! board or on the bench, and `hil sim`) steps.
//!
//! The core never opens a socket, reads a clock or sleeps (the `quinn-proto` style): the driver
//! hands it sim time and inputs — state samples from the plant, authenticated heartbeats from the
//! mesh, GCS commands — and pulls out what to send ([`Transmit`]) and what happened ([`Event`]).
//!
//! ```
//! use payload_core::{Payload, PayloadConfig, Transmit};
//! use proto::plant_to_uav::StateSample;
//!
//! let mut uav = Payload::new(PayloadConfig::new(113)).unwrap();
//! uav.handle_state(0.0, StateSample { t_s: 0.0, position: [-260.0, -80.0, 0.0], velocity: [0.0; 3] });
//! // On the ground with no mission, the first command is to stay put.
//! match uav.poll_transmit() {
//!     Some(Transmit::VelocityCommand(c)) => assert_eq!(c.velocity, [0.0; 3]),
//!     other => panic!("expected a command, got {other:?}"),
//! }
//! ```
//!
//! Modes: ground → launch (climb vertically to the cruise altitude) → mission (goto or patrol)
//! → recover (return to the launch point at altitude) → land → landed; hold and failsafe suspend
//! and resume. Rates come from the mission (defaults: command 4 Hz, heartbeat 1 Hz; state samples
//! arrive at the plant's 10 Hz). Recover lands automatically on arrival at the launch point (like
//! PX4's return-to-launch); a `Land` command lands where the UAV is.
//!
//! # The route layer
//!
//! The velocity obstacle (`avoid`) is the local layer: it keeps the UAV clear of neighbours and
//! obstacles for the next seconds, but by itself it stops in front of a broad wall and never
//! leaves a concave pocket. Above it, in Mission and Recover, a route layer chooses the point
//! the desired velocity aims at (like the roadmaps of RVO2's examples):
//!
//! * **Roadmap** ([`Roadmap`]): the mission's obstacles as convex regions — the avoidance's
//!   expanded convex pieces (width R + margin, so non-convex polygons are covered piece by
//!   piece) and circles as circumscribed 16-gons of radius r + R + margin — each pushed out
//!   by [`ROUTE_CLEARANCE_M`] more, so that two UAVs meeting head-on on a route leave room to
//!   both pass on the right. The nodes are the regions' corners outside every other region;
//!   edges join corners that see each other (a segment that crosses no region's interior).
//! * **Plan**: straight to the goal when the line is clear, else Dijkstra's shortest path on
//!   the visibility graph with start and goal joined to the corners they see. Built once per
//!   mission, lazily on the first route that needs it. Planned again on a new goal (the next
//!   waypoint, or the launch point to recover to), when no waypoint of the route is in sight
//!   any more (a dodge took the UAV round a corner), and when stuck.
//! * **Start or goal inside a region**: a leg that starts (or ends) inside a region is allowed
//!   as long as it never gets deeper in it than its end, i.e. it leaves by the way out. A goal
//!   deeper than the clearance band (within R of an obstacle: the avoidance would never let
//!   the UAV arrive) is replaced by its nearest free point, and the route ends with the goal
//!   itself, so the UAV gets as close as the VO allows. If nothing connects, the route is the
//!   straight line and the VO alone keeps the UAV safe ([`PathKind::Unreachable`]).
//! * **Following** ([`Navigator`]): each command aims at the farthest waypoint of the route in
//!   sight (line-of-sight pulling), at full speed until the remaining route length is short
//!   ([`along`]); the VO then turns that into the command as before.
//! * **Stuck** ([`Progress`]): no shrinking of the remaining route length by
//!   [`PROGRESS_STEP_M`] for [`STUCK_AFTER_S`] is being stuck; a plan for lost sight measures
//!   the new route afresh but keeps the clock (a UAV that flip-flops between two routes without
//!   getting closer is stuck all the same). The UAV then plans again without
//!   the corner it was heading for (the other way round), or, on a straight leg (blocked by
//!   neighbours), side-steps 30 m ahead at 60° to the right (then alternately left). Both are
//!   reported: [`Event::Stuck`], [`Event::Route`], and the route layer's waypoint and
//!   seconds without progress ride with every [`Event::Decision`] (`route`).
//!
//! # Making way
//!
//! A UAV that has finished its `goto` and holds at its goal steps aside ([`MakeWay`]) when a
//! neighbour still in its mission, near its own waypoint and not arrived, may need the spot:
//! heartbeats carry each UAV's distance to its waypoint and `status::ARRIVED`. Reported as
//! [`Event::MakingWay`].
//!
//! # The position filter
//!
//! Every loop flies by [`PositionFilter`]'s estimate, not the raw GPS fix: the position
//! predicted with the reported velocity, pulled towards each fix by [`FIX_GAIN`] (about a
//! quarter of the fix's noise is left). Heartbeats carry the same estimate.
//!
//! # The velocity loop
//!
//! The plant adds the wind to the command, so a velocity the avoidance chose over the ground is
//! not what the autopilot should be told. [`VelocityLoop`] estimates the horizontal wind from
//! the measured ground velocity and a first-order model of the response to the last command
//! (time constants [`WIND_TIME_CONSTANT_S`], [`RESPONSE_TIME_CONSTANT_S`]), sends the chosen
//! ground velocity less the wind, and gives the avoidance the ground velocity it asked for last
//! as the centre of its acceleration limit (the limit belongs to the command, not to the
//! measurement). The VO thus plans over the ground within the speed limit, and the airframe is
//! assumed to fly that plus the wind.
//!
//! Landing: the UAV descends only within the arrival radius of its pad; pushed off it by a
//! dodge it holds its height and re-centres first, so it touches down within the arrival radius
//! (the judge's `landed_off_pad` tolerance is 10 m). Once landed it keeps pressing gently on
//! the ground: a noisy height can report touchdown a few centimetres early, and the judge
//! counts a UAV hovering above 0.2 m as not on the ground.

mod avoidance;
mod config;
mod core;
mod guidance;
mod lost;
mod make_way;
mod mission;
mod navigator;
mod output;
mod position_filter;
mod progress;
mod roadmap;
mod route;
mod velocity_loop;

pub use crate::avoidance::{Avoidance, Methods, Orca, VelocityObstacles, decide_again};
pub use crate::config::{GROUND_HEIGHT_M, GcsSilencePolicy, PayloadConfig};
pub use crate::core::{DEFAULT_RATES, Payload, PayloadError};
pub use crate::guidance::{Gains, along};
pub use crate::lost::{FleetModel, Hazard, LostNeighbours};
pub use crate::make_way::{
    MakeWay, NEAR_WAYPOINT_FACTOR, STEP_ASIDE_FACTOR, STUCK_NEAR_FACTOR, YIELD_S, Yield,
};
pub use crate::mission::{Mission, MissionError, Rates, obstacle_from_wire, variant_from_wire};
pub use crate::navigator::{Navigator, Planned, Replan, Steer};
pub use crate::output::{Event, Transmit};
pub use crate::position_filter::{FIX_GAIN, PositionFilter};
pub use crate::progress::{PROGRESS_STEP_M, Progress, STUCK_AFTER_S};
pub use crate::roadmap::{Path, PathKind, ROUTE_CLEARANCE_M, Roadmap, path_length};
pub use crate::route::RouteFollower;
pub use crate::velocity_loop::{RESPONSE_TIME_CONSTANT_S, VelocityLoop, WIND_TIME_CONSTANT_S};
