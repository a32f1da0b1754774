//! Hostile text never panics, and every error it produces points inside the text.

use proptest::prelude::*;

fn check(text: &str) {
    if let Err(errs) = scenario::parse("fuzz.toml", text) {
        assert!(!errs.is_empty());
        let lines = text.split('\n').count();
        for e in &errs {
            assert!(
                e.line >= 1 && e.line <= lines,
                "{e} (text has {lines} lines)"
            );
            assert!(e.column >= 1, "{e}");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn mutated_builtins_never_panic(
        which in 0usize..5,
        cuts in proptest::collection::vec((0.0f64..1.0, 0usize..40, "[\\[\\]=\"., 0-9a-zé\n#{}-]{0,6}"), 1..4),
    ) {
        let name = scenario::builtin_names()[which];
        let mut text = scenario::builtin_source(name).unwrap().to_owned();
        for (at, len, insert) in cuts {
            let mut start = ((text.len() as f64) * at) as usize;
            while !text.is_char_boundary(start) { start -= 1; }
            let mut end = (start + len).min(text.len());
            while !text.is_char_boundary(end) { end += 1; }
            text.replace_range(start..end, &insert);
        }
        check(&text);
    }

    #[test]
    fn arbitrary_text_never_panics(text in "\\PC{0,200}") {
        check(&text);
    }
}
