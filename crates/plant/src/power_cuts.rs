//! The scenario's scripted payload crashes, at the plant: from the crash's sim time the payload
//! is cut off from its UAV and from the air, as a board that loses power is.
//!
//! `hil run`'s supervisor SIGKILLs the payload process once the uplink shows the crash is due,
//! which is wall-clock work: on a loaded machine at `--speed 20` it noticed a crash scripted at
//! 93.0 s only at 94.3 s, and a neighbour's pass that `hil sim` flies clear then came to 13.1 m.
//! The plant owns sim time, so it carries out the crash at the first step at or after its time,
//! whatever the load: it drops the payload's commands (the flight controller's failsafe takes
//! over, with no wall-clock grace: the death is known, not guessed), stops sending it states,
//! and the air neither forwards its heartbeats nor delivers any to it. The supervisor's kill
//! then ends a process that can no longer act, exactly as `hil sim` cuts a crashed node.

use std::collections::BTreeMap;

/// UAV id → sim time from which its payload is dead.
#[derive(Clone, Debug, Default)]
pub struct PowerCuts {
    at_s: BTreeMap<u32, f64>,
}

impl PowerCuts {
    /// The crashes a scenario scripts (`models::payload_crashes`).
    pub fn new(at_s: BTreeMap<u32, f64>) -> Self {
        Self { at_s }
    }

    /// True once UAV `id`'s payload is dead at sim time `t_s`.
    pub fn dead(&self, id: u32, t_s: f64) -> bool {
        self.at_s.get(&id).is_some_and(|&at| t_s >= at)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_payload_is_dead_from_its_crash_on_and_the_others_never() {
        let cuts = PowerCuts::new(BTreeMap::from([(103, 93.0)]));
        assert!(!cuts.dead(103, 92.9));
        assert!(cuts.dead(103, 93.0));
        assert!(cuts.dead(103, 400.0));
        assert!(!cuts.dead(107, 400.0));
    }
}
