//! A scenario's policy for a silent GCS reaches a payload the same way whether `hil run` passes
//! it on the command line or `hil sim` hands it to the core.

use launch::payload::GcsSilence;
use scenario::GcsSilencePolicy;

#[test]
fn the_command_line_gives_the_payload_the_policy_the_simulator_gives_it() {
    for policy in [
        GcsSilencePolicy::Continue,
        GcsSilencePolicy::Hold,
        GcsSilencePolicy::Recover,
    ] {
        let on_board = payload_core::GcsSilencePolicy::from(GcsSilence::from(policy));
        assert_eq!(on_board, models::gcs_silence(policy), "{policy:?}");
    }
}
