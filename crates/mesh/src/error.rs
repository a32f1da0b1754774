//! Errors of the fusion's operations (one enum per fallible operation).

use thiserror::Error;

/// Why [`FusionConfig`](crate::FusionConfig) was refused by [`Fusion::new`](crate::Fusion::new).
#[derive(Clone, Copy, Debug, PartialEq, Error)]
pub enum ConfigError {
    /// The heartbeat interval is not a finite number of seconds above zero.
    #[error("heartbeat interval must be finite and > 0 s, got {0}")]
    BadInterval(f64),
    /// The maximum entry age is not a finite number of seconds above zero.
    #[error("maximum entry age must be finite and > 0 s, got {0}")]
    BadMaxAge(f64),
    /// The maximum entry age is shorter than one heartbeat interval, so every
    /// neighbour would be dropped between two of its heartbeats.
    #[error(
        "maximum entry age {max_age_s} s is shorter than the heartbeat interval {interval_s} s"
    )]
    MaxAgeBelowInterval {
        /// The configured maximum age, s.
        max_age_s: f64,
        /// The configured heartbeat interval, s.
        interval_s: f64,
    },
}
