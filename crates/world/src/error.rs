//! Typed errors, one enum per operation.

use thiserror::Error;

/// Why [`crate::Plant::new`] rejected a [`crate::PlantConfig`].
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PlantConfigError {
    /// The sample period must be finite and strictly positive.
    #[error("sample_period_s must be finite and > 0, got {0}")]
    SamplePeriod(f64),
    /// The acceleration limit, when set, must be finite and strictly positive.
    #[error("accel_limit_mps2 must be finite and > 0, got {0}")]
    AccelLimit(f64),
    /// The lag time constant, when set, must be finite and strictly positive.
    #[error("lag_time_constant_s must be finite and > 0, got {0}")]
    LagTimeConstant(f64),
    /// Every wind component must be finite.
    #[error("wind_mps must be finite, got {0:?}")]
    Wind([f64; 3]),
    /// The gust standard deviation must be finite and not negative.
    #[error("gust_sigma_mps must be finite and >= 0, got {0}")]
    GustSigma(f64),
    /// The gust correlation time must be finite and not negative.
    #[error("gust_time_constant_s must be finite and >= 0, got {0}")]
    GustTimeConstant(f64),
    /// The GPS noise standard deviation must be finite and not negative.
    #[error("gps_noise_sigma_m must be finite and >= 0, got {0}")]
    GpsNoiseSigma(f64),
}

/// Why [`crate::Plant::add_uav`] refused a UAV.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum AddUavError {
    /// A UAV with this id is already in the plant.
    #[error("UAV {0} is already in the plant")]
    DuplicateId(u32),
    /// The start position has a NaN or infinite component.
    #[error("start position of UAV {id} is not finite: {position:?}")]
    NonFinitePosition {
        /// The UAV.
        id: u32,
        /// The rejected position.
        position: [f64; 3],
    },
}

/// Why [`crate::Plant::set_command`] refused a command (the previous command stays).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum CommandError {
    /// No UAV with this id is in the plant.
    #[error("UAV {0} is not in the plant")]
    UnknownUav(u32),
    /// The velocity command has a NaN or infinite component.
    #[error("velocity command for UAV {id} is not finite: {velocity:?}")]
    NonFiniteCommand {
        /// The UAV.
        id: u32,
        /// The rejected command.
        velocity: [f64; 3],
    },
}

/// Why [`crate::Air::new`] rejected an [`crate::AirConfig`].
#[derive(Debug, Clone, PartialEq, Error)]
pub enum AirConfigError {
    /// The same UAV id appears twice in `ids_in_order`.
    #[error("UAV {0} appears twice in the id list")]
    DuplicateId(u32),
    /// A probability is NaN or outside [0, 1]; `field` names it.
    #[error("{field} must be a probability in [0, 1], got {value}")]
    Probability {
        /// Which field (`loss` or `faults[i].loss`).
        field: String,
        /// The rejected value.
        value: f64,
    },
    /// A duration or distance is NaN, infinite or negative; `field` names it.
    #[error("{field} must be finite and >= 0, got {value}")]
    NonNegative {
        /// Which field (`latency_ms`, `jitter_ms`, `faults[i].extra_latency_ms`).
        field: String,
        /// The rejected value.
        value: f64,
    },
    /// The radio range must be finite and strictly positive.
    #[error("range_m must be finite and > 0, got {0}")]
    Range(f64),
    /// A tree needs at least one child per node.
    #[error("tree fanout must be >= 1")]
    TreeFanout,
    /// An explicit edge names a UAV that is not in `ids_in_order`.
    #[error("edge ({a}, {b}) names UAV {unknown}, which is not in the id list")]
    EdgeUnknownUav {
        /// First end of the edge.
        a: u32,
        /// Second end of the edge.
        b: u32,
        /// The end that is not known.
        unknown: u32,
    },
    /// An explicit edge joins a UAV to itself.
    #[error("edge ({0}, {0}) joins a UAV to itself")]
    SelfLoop(u32),
    /// An outage names a UAV that is not in `ids_in_order`.
    #[error("outage {index} names UAV {uav}, which is not in the id list")]
    OutageUnknownUav {
        /// Index in `outages`.
        index: usize,
        /// The unknown UAV.
        uav: u32,
    },
    /// A time window is not finite or ends before it starts; `field` names it.
    #[error("{field}: window [{from_s}, {to_s}) must be finite with from_s <= to_s")]
    Window {
        /// Which window (`outages[i]` or `faults[i]`).
        field: String,
        /// Start of the window.
        from_s: f64,
        /// End of the window.
        to_s: f64,
    },
}
