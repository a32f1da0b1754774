//! The built-in campaigns: TOML files embedded at build time, so `hil sweep show NAME` prints
//! the commented file a user copies and edits.

use std::path::Path;

use super::Campaign;

const BUILTINS: &[(&str, &str)] = &[
    (
        "random-encounters",
        include_str!("../../campaigns/random-encounters.toml"),
    ),
    (
        "crossing-grid",
        include_str!("../../campaigns/crossing-grid.toml"),
    ),
    (
        "payload-crashes",
        include_str!("../../campaigns/payload-crashes.toml"),
    ),
    (
        "two-payload-crashes",
        include_str!("../../campaigns/two-payload-crashes.toml"),
    ),
];

const NAMES: &[&str] = &[
    "random-encounters",
    "crossing-grid",
    "payload-crashes",
    "two-payload-crashes",
];

/// Names of the built-in campaigns.
pub fn builtin_names() -> &'static [&'static str] {
    NAMES
}

/// The TOML text of a built-in campaign.
pub fn builtin_source(name: &str) -> Option<&'static str> {
    BUILTINS.iter().find(|(n, _)| *n == name).map(|(_, s)| *s)
}

/// A built-in campaign, parsed. `None` for an unknown name (every built-in parses: tested).
pub fn builtin(name: &str) -> Option<Campaign> {
    let source = builtin_source(name)?;
    Campaign::parse(source, Path::new(&format!("builtin:{name}.toml"))).ok()
}
