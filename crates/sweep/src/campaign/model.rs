//! What a campaign file says, once read: ranges, choices and the two kinds of campaign.

use rand::Rng;

/// `[lo, hi]` drawn uniformly per run, or a fixed value (`lo == hi`). Both ends inclusive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range<T> {
    /// Lower end.
    pub lo: T,
    /// Upper end (>= `lo`).
    pub hi: T,
}

impl<T: Copy> Range<T> {
    /// The fixed value `x`.
    pub fn fixed(x: T) -> Self {
        Range { lo: x, hi: x }
    }
}

impl Range<f64> {
    /// A uniform draw in [lo, hi] (`lo` when fixed, without using the stream).
    pub fn draw(&self, rng: &mut impl Rng) -> f64 {
        if self.lo == self.hi {
            self.lo
        } else {
            rng.random_range(self.lo..=self.hi)
        }
    }
}

impl Range<i64> {
    /// A uniform draw among the integers lo..=hi.
    pub fn draw(&self, rng: &mut impl Rng) -> i64 {
        if self.lo == self.hi {
            self.lo
        } else {
            rng.random_range(self.lo..=self.hi)
        }
    }
}

/// Where the UAVs start and go (see `campaigns/random-encounters.toml`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Layout {
    /// On a circle of diameter `area_m`, each to the opposite point (the paper's Case 4).
    Antipodal,
    /// Starts and goals anywhere in the square, on a jittered grid that keeps the spacing.
    RandomSquare,
    /// Two groups on perpendicular lanes that cross in the middle (the paper's §5).
    CrossingGroups,
    /// Parallel lanes flown in alternating directions, so neighbours pass head-on.
    PatrolLanes,
}

impl Layout {
    /// Every layout, in the order of the file format's documentation.
    pub const ALL: [Layout; 4] = [
        Layout::Antipodal,
        Layout::RandomSquare,
        Layout::CrossingGroups,
        Layout::PatrolLanes,
    ];

    /// Its name in campaign files and run params.
    pub fn name(self) -> &'static str {
        match self {
            Layout::Antipodal => "antipodal",
            Layout::RandomSquare => "random_square",
            Layout::CrossingGroups => "crossing_groups",
            Layout::PatrolLanes => "patrol_lanes",
        }
    }

    /// The layout called `name`.
    pub fn from_name(name: &str) -> Option<Layout> {
        Layout::ALL.into_iter().find(|l| l.name() == name)
    }
}

/// The shape of a generated obstacle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ObstacleShape {
    /// A disc of diameter `size_m`.
    Circle,
    /// A convex polygon (3 to 7 vertices) inscribed in a circle of diameter `size_m`.
    Convex,
    /// A star-shaped, non-convex polygon inside a circle of diameter `size_m`.
    Nonconvex,
}

impl ObstacleShape {
    /// Every shape.
    pub const ALL: [ObstacleShape; 3] = [
        ObstacleShape::Circle,
        ObstacleShape::Convex,
        ObstacleShape::Nonconvex,
    ];

    /// Its name in campaign files.
    pub fn name(self) -> &'static str {
        match self {
            ObstacleShape::Circle => "circle",
            ObstacleShape::Convex => "convex",
            ObstacleShape::Nonconvex => "nonconvex",
        }
    }

    /// The shape called `name`.
    pub fn from_name(name: &str) -> Option<ObstacleShape> {
        ObstacleShape::ALL.into_iter().find(|s| s.name() == name)
    }
}

/// How long a generated scenario runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Duration {
    /// `duration_s`: this long, whatever the flights.
    Fixed(f64),
    /// `duration_factor` × the longest straight-line flight at V_M, plus climb, landing and one
    /// minute, at most `max_duration_s`.
    Factor {
        /// The factor (>= 1).
        factor: f64,
        /// Upper bound, seconds.
        max_s: f64,
    },
}

/// `[uavs]`.
#[derive(Debug, Clone, PartialEq)]
pub struct UavSpec {
    /// Number of UAVs.
    pub count: Range<i64>,
    /// Layouts, one chosen uniformly per run.
    pub layout: Vec<Layout>,
    /// Side of the square area (centred on the origin), m. A run draws it at least as large as
    /// its layout needs for `min_spacing_m`.
    pub area_m: Range<f64>,
    /// Minimum distance between two starts, and between two goals, m.
    pub min_spacing_m: f64,
    /// Share of the UAVs that patrol (start → goal → start, `patrol_cycles` times) instead of
    /// flying to their goal.
    pub patrol_share: f64,
    /// Patrol cycles before the GCS recovers the swarm.
    pub patrol_cycles: u32,
    /// Priority of each UAV, drawn per UAV (1..=3).
    pub priorities: Range<i64>,
    /// Avoidance variants, one chosen per run.
    pub variant: Vec<scenario::Variant>,
    /// Cruise altitude, m.
    pub cruise_altitude_m: Range<f64>,
}

/// `[obstacles]`.
#[derive(Debug, Clone, PartialEq)]
pub struct ObstacleSpec {
    /// Number of obstacles.
    pub count: Range<i64>,
    /// Shapes, one chosen per obstacle.
    pub kinds: Vec<ObstacleShape>,
    /// Diameter of the obstacle (of its circumscribed circle for polygons), m.
    pub size_m: Range<f64>,
}

/// `[network]`.
#[derive(Debug, Clone, PartialEq)]
pub struct NetworkSpec {
    /// Heartbeat rate, Hz.
    pub heartbeat_hz: Range<f64>,
    /// Loss probability of a delivery.
    pub loss: Range<f64>,
    /// One-way latency, ms.
    pub latency_ms: Range<f64>,
    /// Jitter, ms.
    pub jitter_ms: Range<f64>,
    /// Topologies ("full", "range"), one chosen per run.
    pub topology: Vec<String>,
    /// Radio range of the "range" topology, m.
    pub range_m: Range<f64>,
    /// Radio outages per run, each of one random UAV.
    pub outage_count: Range<i64>,
    /// Length of one outage, s.
    pub outage_length_s: Range<f64>,
}

/// `[plant]`.
#[derive(Debug, Clone, PartialEq)]
pub struct PlantSpec {
    /// Share of runs with the realism on (acceleration limit, lag, GPS noise).
    pub realism_share: f64,
    /// Plant acceleration limit when realism is on, m/s².
    pub accel_limit_mps2: Range<f64>,
    /// Velocity lag when realism is on, s.
    pub lag_s: Range<f64>,
    /// GPS noise σ when realism is on, m.
    pub gps_noise_m: Range<f64>,
    /// Share of runs with wind.
    pub wind_share: f64,
    /// Wind speed when there is wind (horizontal, uniform direction), m/s.
    pub wind_mps: Range<f64>,
    /// Gust σ when there is wind, m/s.
    pub gust_mps: Range<f64>,
}

/// A random campaign: a generator with ranges.
#[derive(Debug, Clone, PartialEq)]
pub struct RandomSpec {
    /// How long each scenario runs.
    pub duration: Duration,
    /// `[uavs]`.
    pub uavs: UavSpec,
    /// `[obstacles]`.
    pub obstacles: ObstacleSpec,
    /// `[network]`.
    pub network: NetworkSpec,
    /// `[plant]`.
    pub plant: PlantSpec,
    /// `[params]`: the scenario parameters every run starts from (the generator then sets
    /// `variant`, `cruise_altitude_m` and `heartbeat_hz`).
    pub params: scenario::Params,
}

/// One axis of a grid campaign.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// The dotted scenario path (`network.loss`, `plant.wind_mps`, `uav[0].priority`).
    pub name: String,
    /// Its values, in file order.
    pub values: Vec<toml::Value>,
    /// Where the axis is written, for errors of a run.
    pub(crate) line: usize,
    pub(crate) column: usize,
}

/// A grid campaign: the cartesian product of axes over a base scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct GridSpec {
    /// `base` as written (a built-in scenario name or a path relative to the campaign file).
    pub base_name: String,
    /// The base scenario.
    pub base: scenario::Scenario,
    /// Runs per cell, each with its own seed.
    pub seeds_per_cell: u64,
    /// The axes, in declared order (the first varies slowest).
    pub axes: Vec<Axis>,
}

impl GridSpec {
    /// Number of cells (1 without axes).
    pub fn cells(&self) -> u64 {
        self.axes.iter().map(|a| a.values.len() as u64).product()
    }
}

/// Random generator or grid.
#[derive(Debug, Clone, PartialEq)]
pub enum CampaignKind {
    /// `kind = "random"`.
    Random(RandomSpec),
    /// `kind = "grid"`.
    Grid(GridSpec),
}
