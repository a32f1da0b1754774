//! The two plots of a swarm-hil run, like Figures 23 and 24 of the paper, as PNG and SVG.
//!
//! - [`flight_paths`]: the horizontal paths of every UAV (one colour each, legend with the ids),
//!   stars at the launch points, circles at the waypoints, obstacles filled light grey, equal axis
//!   scaling (Figure 23). Any number of UAVs, one included; a single point or a straight line still
//!   gets an area of at least [`MIN_EXTENT_M`] across. Obstacle violations
//!   ([`ObstacleViolationMark`]) are red marks labelled "<id>: <clearance> m" (a red X, or a filled
//!   red disc where the UAV was inside); [`FlightPlot::obstacle_clearance_m`] adds a dashed
//!   clearance outline around circle obstacles.
//! - [`separation`]: the horizontal distance of every pair over time with the safe distance as a red
//!   dashed line; the closest pair and every pair that went below the safe distance are drawn thick
//!   and labelled (Figure 24).
//! - [`downsample`]: min-max bucketing that never loses a close approach, used to keep SVGs small.
//!
//! Text uses DejaVu Sans, shipped in `fonts/` and compiled in, so neither fontconfig nor freetype is
//! needed. Non-finite points are skipped; nothing here panics on bad input.
//!
//! ```no_run
//! use plots::{FlightPlot, Obstacle, ObstacleViolationMark, Track, flight_paths};
//! use std::path::Path;
//!
//! let tracks = [Track {
//!     id: 113,
//!     points: vec![[-200.0, 0.0], [200.0, 0.0]],
//!     launch: [-260.0, 0.0],
//!     waypoints: vec![[-200.0, 0.0], [200.0, 0.0]],
//! }];
//! let obstacles = [Obstacle::Circle { center: [0.0, 30.0], radius_m: 20.0 }];
//! // UAV 113 passes 10 m from the circle where 15 m are required.
//! let violations = [ObstacleViolationMark {
//!     id: 113,
//!     at: [0.0, 0.0],
//!     clearance_m: 10.0,
//!     inside: false,
//! }];
//! let plot = FlightPlot {
//!     title: "crossing patrol",
//!     tracks: &tracks,
//!     obstacles: &obstacles,
//!     obstacle_violations: &violations,
//!     obstacle_clearance_m: Some(15.0),
//! };
//! flight_paths(&plot, Path::new("out/paths.png"), Path::new("out/paths.svg"))?;
//! # Ok::<(), plots::PlotError>(())
//! ```

mod downsample;
mod flight;
mod render;
mod separation;

pub use downsample::downsample;
pub use flight::{flight_paths, render_flight_paths};
pub use separation::{render_separation, separation};

use std::path::{Path, PathBuf};

/// Pixel size of the PNGs (and the SVG canvas).
pub const SIZE: (u32, u32) = (1200, 900);

/// The flight-path plot spans at least this many metres along each axis, so a single point, a
/// hover or a straight line along one axis still gets a readable, equally scaled area.
pub const MIN_EXTENT_M: f64 = 40.0;

/// Separation curves are clipped at this height unless [`SeparationPlot::y_max_m`] says otherwise,
/// so the close approaches, not the far-apart phases, fill the plot.
pub const DEFAULT_SEPARATION_CLIP_M: f64 = 150.0;

/// Each separation curve is reduced to at most this many points (with [`downsample`]) before it is
/// drawn: about one minimum and one maximum per pixel column.
pub const MAX_POINTS_PER_SERIES: usize = 2000;

/// The horizontal path of one UAV.
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    /// UAV id, shown in the legend.
    pub id: u32,
    /// Positions `[x east, y north]` in metres, in time order.
    pub points: Vec<[f64; 2]>,
    /// Launch (and landing) point, drawn as a star.
    pub launch: [f64; 2],
    /// Target waypoints, drawn as circles.
    pub waypoints: Vec<[f64; 2]>,
}

/// A static obstacle in the horizontal plane (ENU metres): the scenario's and the wire's type,
/// drawn as it is.
pub use proto::gcs_to_uav::Obstacle;

/// The horizontal distance of one pair of UAVs over time.
#[derive(Debug, Clone, PartialEq)]
pub struct SeparationSeries {
    /// The two UAV ids.
    pub pair: (u32, u32),
    /// `(t in s, horizontal distance in m)`, in time order.
    pub points: Vec<(f64, f64)>,
}

/// Where a UAV came closer to an obstacle than the required clearance (or went inside it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObstacleViolationMark {
    /// UAV id, shown in the label.
    pub id: u32,
    /// Where it happened, `[x east, y north]` in metres (typically the closest approach).
    pub at: [f64; 2],
    /// Distance to the obstacle's edge in metres there (negative inside), shown in the label.
    pub clearance_m: f64,
    /// Whether the UAV was inside the obstacle: drawn as a filled red disc instead of a red X.
    pub inside: bool,
}

/// Input of [`flight_paths`] (Figure 23).
#[derive(Debug, Clone, Copy)]
pub struct FlightPlot<'a> {
    /// Title above the plot.
    pub title: &'a str,
    /// One track per UAV (any number, one included).
    pub tracks: &'a [Track],
    /// Static obstacles, filled light grey.
    pub obstacles: &'a [Obstacle],
    /// Obstacle violations, marked in red and labelled "<id>: <clearance> m" (one mark per
    /// violation is meant, e.g. at its closest approach; marks at non-finite points are skipped).
    pub obstacle_violations: &'a [ObstacleViolationMark],
    /// Required clearance around obstacles: when set (finite and positive), every circle obstacle
    /// gets a thin dashed grey outline at that distance. Polygons get none.
    pub obstacle_clearance_m: Option<f64>,
}

/// Input of [`separation`] (Figure 24).
#[derive(Debug, Clone, Copy)]
pub struct SeparationPlot<'a> {
    /// Title above the plot.
    pub title: &'a str,
    /// One series per pair.
    pub series: &'a [SeparationSeries],
    /// The safe distance (r_A + r_B), drawn as a red dashed line; pairs below it are highlighted.
    pub safe_distance_m: f64,
    /// Top of the y axis; `None` clips at [`DEFAULT_SEPARATION_CLIP_M`] (or just above the data).
    pub y_max_m: Option<f64>,
}

/// A plot rendered in memory: the PNG file bytes and the SVG document.
#[derive(Debug, Clone)]
pub struct Rendered {
    /// A complete PNG file of [`SIZE`] pixels (8-bit RGB).
    pub png: Vec<u8>,
    /// A complete SVG document.
    pub svg: String,
}

/// Why a plot could not be made.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// Writing an output file failed.
    #[error("cannot write {path}: {source}")]
    Io {
        /// The file that could not be written.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The drawing backend (plotters) failed.
    #[error("drawing failed: {0}")]
    Drawing(String),
    /// The PNG encoder failed.
    #[error("PNG encoding failed: {0}")]
    Encode(String),
    /// The embedded font could not be loaded (a broken build, not bad input).
    #[error("the embedded font could not be registered")]
    Font,
    /// There is nothing to draw: no track, obstacle or violation at all ([`flight_paths`]), or no
    /// finite sample in any series ([`separation`]).
    #[error("nothing to plot: {0}")]
    Empty(&'static str),
}

impl Rendered {
    /// Writes the PNG and the SVG to the given paths (the directories must exist).
    pub fn write(&self, png: &Path, svg: &Path) -> Result<(), PlotError> {
        write_file(png, &self.png)?;
        write_file(svg, self.svg.as_bytes())
    }
}

fn write_file(path: &Path, bytes: &[u8]) -> Result<(), PlotError> {
    std::fs::write(path, bytes).map_err(|source| PlotError::Io {
        path: path.to_path_buf(),
        source,
    })
}
