//! `scenario::parse` never panics on any text; every error names the file and a line and
//! column inside it; what it accepts writes back (`to_toml`) to text that parses to the same
//! scenario. The same properties run on the committed corpus in `tests/fuzz_corpus.rs`.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        scenario::fuzzing::check_parse_properties(text);
    }
});
