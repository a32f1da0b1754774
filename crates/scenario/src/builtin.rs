//! The built-in scenarios: TOML files embedded at build time, so `hil scenario show NAME` prints
//! exactly the commented file a user copies and edits.

use crate::model::Scenario;
use crate::parse::parse;

/// The scenario `hil run` flies when given none: the §5 eight-UAV crossing patrol.
pub const DEFAULT_SCENARIO: &str = "hils-crossing-patrol";

const BUILTINS: &[(&str, &str)] = &[
    (
        "hils-crossing-patrol",
        include_str!("../builtin/hils-crossing-patrol.toml"),
    ),
    ("paper-case1", include_str!("../builtin/paper-case1.toml")),
    ("paper-case2", include_str!("../builtin/paper-case2.toml")),
    ("paper-case3", include_str!("../builtin/paper-case3.toml")),
    ("paper-case4", include_str!("../builtin/paper-case4.toml")),
];

const NAMES: &[&str] = &[
    "hils-crossing-patrol",
    "paper-case1",
    "paper-case2",
    "paper-case3",
    "paper-case4",
];

/// Names of the built-in scenarios, the default first.
pub fn builtin_names() -> &'static [&'static str] {
    NAMES
}

/// The TOML text of a built-in scenario.
pub fn builtin_source(name: &str) -> Option<&'static str> {
    BUILTINS.iter().find(|(n, _)| *n == name).map(|(_, s)| *s)
}

/// A built-in scenario, parsed. `None` for an unknown name (every built-in parses: tested).
pub fn builtin(name: &str) -> Option<Scenario> {
    let source = builtin_source(name)?;
    parse(&format!("builtin:{name}.toml"), source).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_sources_agree() {
        assert_eq!(NAMES.len(), BUILTINS.len());
        for (n, (m, _)) in NAMES.iter().zip(BUILTINS) {
            assert_eq!(n, m);
        }
        assert_eq!(builtin_names()[0], DEFAULT_SCENARIO);
        assert!(builtin("no-such-scenario").is_none());
    }

    #[test]
    fn every_builtin_parses_and_is_named_after_its_key() {
        for name in builtin_names() {
            let s = parse(&format!("{name}.toml"), builtin_source(name).unwrap())
                .unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(s.name, *name);
            assert!(!s.description.is_empty(), "{name} has no description");
        }
    }
}
