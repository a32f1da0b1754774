//! Pass on the right (COLREGS, Figures 7 and 8): the regions S1, S2, S3 of a neighbour's cone.
//! The rule itself is described in the crate docs ("Pass on the right").

use glam::DVec2;

use crate::cone::EPS;
use serde::{Deserialize, Serialize};

/// Where the chosen velocity lies relative to a neighbour's cone (Figure 7).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    /// Region S2: passes the neighbour keeping it on the left (the COLREGS side).
    Right,
    /// Region S1: passes the neighbour keeping it on the right (only when the rule does not
    /// apply, or in a fallback).
    Left,
    /// Region S3: not closing in on the neighbour.
    Behind,
    /// Inside the collision cone (only in a fallback).
    Inside,
    /// The neighbour is within the planning radius: a keep-apart constraint, no cone.
    Apart,
}

/// Classifies `w = v - apex` against the cone around `axis` with edges `right`, `left`.
/// Uses the boundary tolerance of `Shape::forbids`, so that a velocity computed exactly on a
/// tangent (an admissible candidate) is reported on that side, not `Inside`.
pub(crate) fn classify(w: DVec2, axis: DVec2, right: DVec2, left: DVec2) -> Side {
    if w.dot(axis) <= EPS {
        Side::Behind
    } else if right.perp_dot(w) <= EPS {
        Side::Right
    } else if w.perp_dot(left) <= EPS {
        Side::Left
    } else {
        Side::Inside
    }
}
