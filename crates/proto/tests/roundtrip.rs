//! Every message survives encode → decode and encode → sign → verify unchanged, and the
//! encoding is canonical (re-encoding the decoded message gives the same bytes).

mod common;

use common::*;
use proptest::prelude::*;
use proto::{Key, Signer, Verifier, VerifyConfig, decode, decode_header, encode};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn unsigned_round_trip((sender, msg) in any_message(), seq in any::<u64>(), ts in any::<u64>()) {
        let bytes = encode(sender, seq, ts, &msg, None).unwrap();
        let (h, got) = decode(&bytes).unwrap();
        prop_assert_eq!((h.kind, h.sender, h.seq, h.timestamp_us, h.signed), (msg.kind(), sender, seq, ts, false));
        prop_assert_eq!(&got, &msg);
        // The header alone reads the same, without the body.
        prop_assert_eq!(decode_header(&bytes).unwrap(), h);
        prop_assert_eq!(encode(sender, seq, ts, &got, None).unwrap(), bytes);
    }

    #[test]
    fn signed_round_trip((sender, msg) in any_message(), key in any::<[u8; 32]>(), now in 0..u64::MAX / 2) {
        let key = Key::from_bytes(key);
        let mut signer = Signer::new(sender, Some(key.clone()));
        let mut verifier = Verifier::new(Some(key), VerifyConfig::default());
        let bytes = signer.seal(now, &msg).unwrap();
        let (h, got) = verifier.open(now, &bytes).unwrap();
        prop_assert!(h.signed);
        prop_assert_eq!(h.sender, sender);
        prop_assert_eq!(got, msg);
        prop_assert_eq!(verifier.counters().total(), 0);
    }

    /// Cutting any valid datagram short is rejected, never a panic.
    #[test]
    fn every_truncation_is_rejected((sender, msg) in any_message(), signed in any::<bool>()) {
        let key = Key::from_bytes([9; 32]);
        let bytes = encode(sender, 1, 1, &msg, signed.then_some(&key)).unwrap();
        for cut in 0..bytes.len() {
            prop_assert!(decode(&bytes[..cut]).is_err(), "prefix of {} bytes decoded", cut);
        }
    }
}
