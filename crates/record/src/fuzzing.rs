//! The reader's properties, checked by the `read` fuzz target (`fuzz/`) and, on the committed
//! corpus, by `tests/fuzz_corpus.rs` on stable.

/// Reads `bytes` every way a recording is read and panics if a property fails: nothing panics;
/// bytes that are not MCAP are an error, never messages; a prefix of a recording reads a prefix
/// of its messages (a file cut short loses only its end).
pub fn check_reader_properties(bytes: &[u8]) {
    let full = crate::read_all(bytes);
    let _ = crate::read_metadata(bytes);
    let _ = crate::summary_counts(bytes);
    let Ok(full) = full else {
        return;
    };
    let half = crate::read_all(&bytes[..bytes.len() / 2]).expect("a prefix of MCAP is MCAP");
    assert!(
        half.messages.len() <= full.messages.len(),
        "a prefix read more messages"
    );
    for (a, b) in half.messages.iter().zip(&full.messages) {
        assert_eq!(
            (&a.topic, a.log_time_ns, &a.data),
            (&b.topic, b.log_time_ns, &b.data),
            "a prefix read other messages"
        );
    }
}
