//! The decision and its trace, for the flight controller and for a person replaying a run.

use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::colregs::Side;
use crate::params::Variant;

/// What kind of decision was taken.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DecisionMode {
    /// The desired velocity, clamped to the reachable set (speed, and acceleration over one
    /// period), is admissible: nothing made the UAV deviate.
    Free,
    /// The desired velocity lies in a velocity obstacle; the cheapest admissible velocity was
    /// chosen (Steps 3–6).
    Avoiding,
    /// A neighbour or obstacle is closer than the safe distance; the UAV moves apart (Step 2).
    Separating,
    /// No reachable velocity is admissible; see [`Decision::fallback`].
    NoAdmissibleVelocity,
}

/// The defined fallback used when no admissible velocity exists.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum Fallback {
    /// Every S2/S3 candidate was forbidden; the cheapest candidate outside all cones was taken
    /// although it passes some neighbour on the left.
    SideRuleRelaxed,
    /// Admissible velocities exist, but none within the acceleration limit of one period: the
    /// admissible velocity nearest to the reachable set was commanded (safety before comfort).
    AccelerationLimitExceeded {
        /// How far (m/s) the command lies beyond the reachable set.
        excess_mps: f64,
    },
    /// Every candidate enters some cone; the reachable velocity whose earliest loss of the
    /// safe distance (assuming everybody keeps its velocity) comes last was taken: the best
    /// candidate (the cheaper on ties), refined by a local search. Safety first: if any
    /// candidate (stopping is one) keeps clear of every obstacle's cone, only those count;
    /// else, if any can still brake before an obstacle's safe width (a stop at the
    /// acceleration limit begun one command period later), only those. Neighbours already
    /// within the planning radius come first: a velocity short of a keep-apart constraint's
    /// opening speed ranks below every one that meets them all, the smaller shortfall better.
    LongestTimeToCollision {
        /// That earliest time, `None` if the chosen velocity never loses the safe distance
        /// (it only violates a margin or a cone); 0 when it is short of a keep-apart speed.
        time_to_collision_s: Option<f64>,
    },
    /// The own position was not finite, or the own radius not finite or negative: the UAV is
    /// told to hold (zero velocity). (Unusable parameters are replaced by their defaults.)
    InvalidOwnState,
}

/// What produced a constraint.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum Source {
    /// A neighbouring UAV.
    Neighbour {
        /// Its id.
        id: u32,
        /// Its priority (1 low … 3 high).
        priority: u8,
        /// Share of the avoidance taken by the own UAV towards it: 1 = classic VO (cone at
        /// `v_B`), 0.5 = reciprocal (cone at `(v_A + v_B) / 2`).
        effort: f64,
    },
    /// A static obstacle.
    Obstacle {
        /// Its index in the list given to `Obstacles::new`.
        index: u32,
        /// The convex piece of a polygon, `None` for a circle.
        piece: Option<u32>,
    },
}

/// The kind of velocity obstacle.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ConstraintKind {
    /// Collision cone of a moving neighbour (3.3.1).
    Cone,
    /// Cone plus region S1: the pass-on-the-right rule applied (Figure 7).
    ConeRightOnly,
    /// Cone plus region S2: the UAVs were already passing each other on the left (outside the
    /// cone), and keep doing so rather than cross the cone.
    ConeLeftKept,
    /// Within the planning radius (margin band): open, faster the deeper in the band (0 at its
    /// outer edge, the separation speed at the safe distance).
    NoCloser,
    /// Closer than the safe distance: move apart (Step 2).
    MoveApart,
    /// Truncated cone of a static circle (3.3.2, Figure 9).
    Circle,
    /// Cone of a convex polygon piece (3.3.3, Figure 12), truncated at τ.
    Polygon,
}

/// One velocity obstacle that constrained the choice: it contained the desired velocity, or the
/// chosen velocity lies on its boundary, or (in a fallback) the chosen velocity violates it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Constraint {
    /// Neighbour or obstacle.
    pub source: Source,
    /// Kind of velocity obstacle.
    pub kind: ConstraintKind,
    /// Horizontal distance: between centres for a neighbour (after extrapolation), from the own
    /// position to the original obstacle boundary for an obstacle.
    pub distance_m: f64,
    /// When the safe distance would be lost at the desired velocity (everybody keeping its
    /// velocity); `None`: never.
    pub time_to_collision_desired_s: Option<f64>,
    /// The same at the chosen velocity.
    pub time_to_collision_chosen_s: Option<f64>,
    /// Where the chosen velocity passes a neighbour (Figure 7); `None` for obstacles.
    pub side: Option<Side>,
    /// The desired velocity lay inside this obstacle.
    pub blocked_desired: bool,
    /// The chosen velocity lies on this obstacle's boundary (it limits the choice).
    pub binding: bool,
    /// The chosen velocity violates it (only in a fallback).
    pub violated: bool,
}

impl Decision {
    /// Where every decision starts: the desired velocity (non-finite components replaced by
    /// 0), chosen freely, nothing counted yet.
    pub fn free(desired: DVec3, variant: Variant) -> Self {
        let finite = |x: f64| if x.is_finite() { x } else { 0.0 };
        let desired = DVec3::new(finite(desired.x), finite(desired.y), finite(desired.z));
        Decision {
            mode: DecisionMode::Free,
            desired,
            chosen: desired,
            cost: 0.0,
            candidates_tried: 0,
            constraints: Vec::new(),
            fallback: None,
            neighbours_in_range: 0,
            neighbours_ignored: 0,
            intruders: 0,
            obstacles_in_range: 0,
            variant,
        }
    }
}

/// The result of one [`crate::decide`] call: the command and why it was chosen.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Decision {
    /// Kind of decision.
    pub mode: DecisionMode,
    /// Desired velocity as given (non-finite components replaced by 0).
    pub desired: DVec3,
    /// The velocity command. `z` is the desired `z`: the vertical is decoupled (3.3).
    pub chosen: DVec3,
    /// Deviation `|chosen - desired|` in the horizontal plane (m/s), the cost of Steps 5–6.
    pub cost: f64,
    /// Number of candidate velocities tested.
    pub candidates_tried: u32,
    /// The velocity obstacles that constrained the choice, nearest first.
    pub constraints: Vec<Constraint>,
    /// Set when no admissible velocity existed.
    pub fallback: Option<Fallback>,
    /// Neighbours that passed the 3-D gate of Step 1.
    pub neighbours_in_range: u32,
    /// Neighbours dropped for non-finite data, a negative radius, or carrying the own id.
    pub neighbours_ignored: u32,
    /// Neighbours and obstacles closer than the safe distance (Step 2).
    pub intruders: u32,
    /// Obstacles (circles, polygon pieces) within `obstacle_range_m` (Step 4).
    pub obstacles_in_range: u32,
    /// Apex variant used for equal-priority neighbours.
    pub variant: Variant,
}
