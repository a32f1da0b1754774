//! A keyed `Verifier` never panics on any bytes; and when the fuzzer's bytes carry a correct
//! tag (fixed up here, since it cannot guess one), it accepts exactly what `decode` accepts.
#![no_main]

use hmac::{Hmac, KeyInit, Mac};
use libfuzzer_sys::fuzz_target;
use proto::{Key, Reject, TAG_LEN, Verifier, VerifyConfig};

const KEY: [u8; 32] = [0x42; 32];

fuzz_target!(|data: &[u8]| {
    let config = VerifyConfig {
        window_us: u64::MAX,
        ..Default::default()
    };
    let mut v = Verifier::new(Some(Key::from_bytes(KEY)), config);
    let raw = v.open(0, data);
    if let Ok((h, _)) = &raw {
        assert!(h.signed);
    }

    // Same bytes with the right tag in the last 16 bytes.
    if data.len() < TAG_LEN {
        return;
    }
    let mut fixed = data.to_vec();
    let split = fixed.len() - TAG_LEN;
    let mut mac = <Hmac<sha2::Sha256> as KeyInit>::new_from_slice(&KEY).expect("any key length");
    mac.update(&fixed[..split]);
    fixed[split..].copy_from_slice(&mac.finalize().into_bytes()[..TAG_LEN]);
    let mut v = Verifier::new(Some(Key::from_bytes(KEY)), config);
    let decoded = proto::decode(&fixed);
    match v.open(0, &fixed) {
        Ok((h, msg)) => assert_eq!(decoded, Ok((h, msg))),
        // An unsigned frame that the fix-up overwrote the end of.
        Err(Reject::Unsigned) => assert!(!decoded.is_ok_and(|(h, _)| h.signed)),
        // Anything else (a bad tag included) must be a datagram decode refuses too.
        Err(_) => assert!(decoded.is_err()),
    }
});
