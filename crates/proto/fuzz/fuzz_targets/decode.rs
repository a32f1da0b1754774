//! `decode` never panics; what it accepts re-encodes to the same bytes (unsigned) and a
//! keyless `Verifier` accepts it once and calls the second copy a replay.
#![no_main]

use libfuzzer_sys::fuzz_target;
use proto::{Reject, Verifier, VerifyConfig};

fuzz_target!(|data: &[u8]| {
    let decoded = proto::decode(data);
    if let Ok((h, msg)) = &decoded {
        assert_eq!(msg.kind(), h.kind);
        if !h.signed {
            let again = proto::encode(h.sender, h.seq, h.timestamp_us, msg, None)
                .expect("a decoded message encodes");
            assert_eq!(again, data, "encoding is canonical");
        }
    }
    let mut v = Verifier::new(
        None,
        VerifyConfig {
            window_us: u64::MAX,
            ..Default::default()
        },
    );
    let opened = v.open(0, data);
    assert_eq!(opened.is_ok(), decoded.is_ok());
    if opened.is_ok() {
        assert_eq!(v.open(0, data), Err(Reject::Replay));
    }
});
