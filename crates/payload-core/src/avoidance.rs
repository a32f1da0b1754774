//! The local avoidance behind one small trait, so that a mission can fly the paper's velocity
//! obstacles (`avoid`, VO or RVO) or ORCA (`orca`) with the same route layer, radio, plant and
//! judge: the scenario's `variant` chooses (`"vo"`, `"rvo"`, `"orca"`).

use avoid::{Agent, DVec3, Decision, DecisionInputs, Neighbour, ObstacleError, Obstacles, Params};

/// One decision of a local avoidance method: the command for the next period, and its trace.
pub trait Avoidance {
    /// Decides. Total: never panics, never returns NaN.
    fn decide(
        &mut self,
        params: &Params,
        own: &Agent,
        desired: DVec3,
        neighbours: &[Neighbour],
        obstacles: &Obstacles,
    ) -> Decision;
}

/// The paper's method (section 3.4), with buffers kept from one decision to the next.
#[derive(Debug, Default)]
pub struct VelocityObstacles {
    scratch: avoid::Scratch,
}

impl Avoidance for VelocityObstacles {
    fn decide(
        &mut self,
        params: &Params,
        own: &Agent,
        desired: DVec3,
        neighbours: &[Neighbour],
        obstacles: &Obstacles,
    ) -> Decision {
        avoid::decide_with(
            &mut self.scratch,
            params,
            own,
            desired,
            neighbours,
            obstacles,
        )
    }
}

/// ORCA, optimal reciprocal collision avoidance (see the `orca` crate).
#[derive(Debug, Default)]
pub struct Orca;

impl Avoidance for Orca {
    fn decide(
        &mut self,
        params: &Params,
        own: &Agent,
        desired: DVec3,
        neighbours: &[Neighbour],
        obstacles: &Obstacles,
    ) -> Decision {
        orca::decide(params, own, desired, neighbours, obstacles)
    }
}

/// Both methods, and the one the parameters ask for.
#[derive(Debug, Default)]
pub struct Methods {
    velocity_obstacles: VelocityObstacles,
    orca: Orca,
}

impl Methods {
    /// The method of `params.variant`.
    pub fn for_params(&mut self, params: &Params) -> &mut dyn Avoidance {
        match params.variant {
            avoid::Variant::Vo | avoid::Variant::Rvo => &mut self.velocity_obstacles,
            avoid::Variant::Orca => &mut self.orca,
        }
    }
}

/// Makes a recorded decision again with the method it was made with (replay's `--verify`).
pub fn decide_again(inputs: &DecisionInputs) -> Result<Decision, ObstacleError> {
    let obstacles = Obstacles::new(&inputs.obstacles, &inputs.params)?;
    Ok(Methods::default().for_params(&inputs.params).decide(
        &inputs.params,
        &inputs.own,
        inputs.desired,
        &inputs.neighbours,
        &obstacles,
    ))
}
