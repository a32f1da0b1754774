//! The MCAP reader `hil replay` and `hil run`'s verdict use never panics on any bytes (see
//! `record::fuzzing`); the committed corpus runs through the same checks in
//! `tests/fuzz_corpus.rs`.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    record::fuzzing::check_reader_properties(data);
});
