//! The per-source rate limit of a socket that hears the payloads (the plant's air, the GCS's
//! uplink), from what a payload is specified to send: a heartbeat every `1 / heartbeat_hz` sim
//! seconds (and a status with it on the uplink), never in bursts. Four times that at the run's
//! speed, and never under [`MIN_PER_S`] a second, with five seconds' worth at once, leaves room
//! for a payload or a receiver thread catching up after a stall, while a flood from one socket
//! is cut to it before it is verified or queued.

/// The floor of a payload's limit, datagrams per wall second.
pub const MIN_PER_S: f64 = 50.0;

/// Room over the specified rate.
const ROOM: f64 = 4.0;

/// Seconds of the limit a source may send at once.
const BURST_S: f64 = 5.0;

/// The limit for one payload sending `per_heartbeat` datagrams per heartbeat to this socket.
pub fn payload_source_limit(
    scenario: &scenario::Scenario,
    speed: f64,
    per_heartbeat: f64,
) -> net::SourceLimit {
    let specified = scenario.params.heartbeat_hz * per_heartbeat * speed;
    let per_s = (ROOM * specified).max(MIN_PER_S);
    // A burst of five seconds' worth: a receiver thread that was not run for a while (a loaded
    // machine) reads a backlog from the socket at once, and none of it is a flood.
    net::SourceLimit {
        per_s,
        burst: BURST_S * per_s,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_limit_follows_the_heartbeat_rate_and_the_speed_with_a_floor() {
        let mut s = scenario::builtin(scenario::DEFAULT_SCENARIO).unwrap();
        s.params.heartbeat_hz = 5.0;
        assert_eq!(payload_source_limit(&s, 20.0, 2.0).per_s, 800.0);
        assert_eq!(payload_source_limit(&s, 20.0, 2.0).burst, 4_000.0);
        assert_eq!(payload_source_limit(&s, 1.0, 1.0).per_s, MIN_PER_S);
    }
}
