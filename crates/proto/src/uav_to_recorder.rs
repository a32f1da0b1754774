//! UAV → recorder: a trace of one avoidance decision, for replay diagnostics.

use serde::{Deserialize, Serialize};

/// One avoidance decision of a payload, as JSON written by the `avoid` crate's types.
///
/// The JSON is opaque here (the wire stays independent of `avoid`); it is bounded by the
/// datagram size and checked to be UTF-8, not parsed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DecisionTrace {
    /// Sim time of the decision, seconds.
    pub t_s: f64,
    /// The decision as JSON.
    pub json: String,
}
