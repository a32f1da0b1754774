//! Everything one [`decide`](crate::decide) call was given, as plain serde data, so a recorded
//! decision can be made again and compared (replay's `--verify`): the same inputs and the same
//! build give the same decision, bit for bit (JSON writes every `f64` so it reads back exact).

use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::{Agent, Decision, Neighbour, ObstacleError, ObstacleShape, Obstacles, Params};

/// The inputs of one decision.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DecisionInputs {
    /// The parameters in force.
    pub params: Params,
    /// The own state as the UAV knew it.
    pub own: Agent,
    /// The desired velocity.
    pub desired: DVec3,
    /// The neighbours as fused from heartbeats, with their ages.
    pub neighbours: Vec<Neighbour>,
    /// The static obstacles as given to [`Obstacles::new`] (before preprocessing).
    pub obstacles: Vec<ObstacleShape>,
}

impl DecisionInputs {
    /// Makes the decision again with this crate's method (a decision of
    /// [`Variant::Orca`](crate::Variant::Orca) is the payload core's to make again:
    /// `payload_core::decide_again` takes every variant).
    pub fn decide(&self) -> Result<Decision, ObstacleError> {
        let obstacles = Obstacles::new(&self.obstacles, &self.params)?;
        Ok(crate::decide(
            &self.params,
            &self.own,
            self.desired,
            &self.neighbours,
            &obstacles,
        ))
    }
}

/// A decision as recorded: the trace, and the inputs it was made from when the recorder has
/// them (recordings made before inputs were recorded have none).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DecisionRecord {
    /// The decision.
    #[serde(flatten)]
    pub decision: Decision,
    /// What it was made from.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inputs: Option<DecisionInputs>,
    /// The route layer's state behind the desired velocity, when the UAV follows a route
    /// (its mission or the way back to its launch point).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub route: Option<RouteState>,
}

/// What the layer above the avoidance (the payload's route layer) was doing when it asked for
/// the desired velocity: recorded beside each decision, so a replay can tell a UAV that is
/// stuck, or standing aside for a neighbour, from one that is merely slow. Not an input of
/// [`decide`](crate::decide).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RouteState {
    /// The waypoint the desired velocity points at `[x, y]`.
    pub waypoint: [f64; 2],
    /// Route length left to the goal (m).
    pub remaining_m: f64,
    /// Seconds since the remaining length last shrank.
    pub stalled_s: f64,
    /// No progress to the goal for a while, and none since (the heartbeat says so too).
    pub stuck: bool,
    /// Holding at its goal, it stands aside for this neighbour.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub making_way_for: Option<u32>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;

    #[test]
    fn recorded_inputs_make_the_same_decision_after_a_json_round_trip() {
        let params = Params::default().validated().unwrap();
        let inputs = DecisionInputs {
            params: params.clone(),
            own: Agent {
                id: 1,
                position: DVec3::new(0.1, -0.3, 50.0),
                velocity: DVec3::new(4.9, 0.7, 0.0),
                priority: 1,
                radius_m: 7.5,
            },
            desired: DVec3::new(5.0, 0.0, 0.0),
            neighbours: vec![Neighbour {
                id: 2,
                position: DVec3::new(61.3, 2.2, 50.0),
                velocity: DVec3::new(-4.7, -0.1, 0.0),
                priority: 1,
                age_s: 0.37,
                radius_m: 7.5,
            }],
            obstacles: vec![ObstacleShape::Circle {
                center: DVec2::new(40.0, -45.0),
                radius_m: 20.0 / 3.0,
            }],
        };
        let decision = inputs.decide().unwrap();
        let record = DecisionRecord {
            decision: decision.clone(),
            inputs: Some(inputs),
            route: Some(RouteState {
                waypoint: [120.0, -3.5],
                remaining_m: 130.25,
                stalled_s: 0.75,
                stuck: false,
                making_way_for: None,
            }),
        };
        let json = serde_json::to_string(&record).unwrap();
        let back: DecisionRecord = serde_json::from_str(&json).unwrap();
        assert_eq!(back, record);
        let again = back.inputs.as_ref().unwrap().decide().unwrap();
        assert_eq!(again, decision, "the same decision, bit for bit");
        // A trace without inputs (an older recording) still reads.
        let old = serde_json::to_string(&decision).unwrap();
        let back: DecisionRecord = serde_json::from_str(&old).unwrap();
        assert_eq!(
            (back.decision, back.inputs, back.route),
            (decision, None, None)
        );
    }
}
