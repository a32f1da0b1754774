//! The scenario's scripted payload crashes, carried out on real processes: once the swarm's
//! sim time (as the uplink shows it) reaches a crash, the UAV's payload process is SIGKILLed,
//! like a board that loses power. The supervisor then sees it die as it would any crash; the
//! judge knows the crash was scripted.

use std::collections::BTreeMap;

use super::children::{Proc, Role};

/// The crashes still to come: UAV id → sim time.
pub struct ScriptedCrashes {
    pending: BTreeMap<u32, f64>,
}

impl ScriptedCrashes {
    /// The crashes `scenario` scripts.
    pub fn new(scenario: &scenario::Scenario) -> Self {
        Self {
            pending: models::payload_crashes(scenario),
        }
    }

    /// Kills the payloads whose crash is due at sim time `t_s`; returns a note for each.
    pub fn carry_out(&mut self, t_s: f64, procs: &mut [Proc]) -> Vec<String> {
        let due: Vec<u32> = self
            .pending
            .iter()
            .filter(|(_, at)| t_s >= **at)
            .map(|(id, _)| *id)
            .collect();
        let mut notes = Vec::new();
        for id in due {
            let at = self.pending.remove(&id).unwrap_or(t_s);
            if let Some(p) = procs.iter_mut().find(|p| p.role == Role::Payload(id)) {
                p.kill();
                notes.push(format!(
                    "payload of UAV {id} (pid {}) SIGKILLed at t = {t_s:.1} s: the scenario's payload crash at {at} s",
                    p.pid()
                ));
            }
        }
        notes
    }
}
