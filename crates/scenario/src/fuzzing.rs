//! The parser's properties, checked by the `parse` fuzz target (`fuzz/`) and, on the committed
//! corpus, by `tests/fuzz_corpus.rs` on stable.

/// Parses `text` and panics if a property fails: every error names the file and a line and
/// column inside the text; an accepted scenario writes back to text that parses to it again.
pub fn check_parse_properties(text: &str) {
    const FILE: &str = "fuzz.toml";
    match crate::parse(FILE, text) {
        Ok(scenario) => {
            let again = crate::parse("written.toml", &scenario.to_toml()).unwrap_or_else(|e| {
                panic!("an accepted scenario writes text that does not parse: {e}")
            });
            assert_eq!(again, scenario, "to_toml then parse changed the scenario");
        }
        Err(errors) => {
            assert!(errors.iter().next().is_some(), "an error without a problem");
            let lines = text.split('\n').count();
            for e in errors.iter() {
                assert_eq!(e.file, FILE, "{e}");
                assert!(
                    (1..=lines).contains(&e.line) && e.column >= 1,
                    "{e}: line {} column {} outside the text's {lines} lines",
                    e.line,
                    e.column
                );
                assert!(e.to_string().starts_with(FILE), "{e}");
            }
        }
    }
}
