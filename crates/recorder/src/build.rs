//! Which build made a recording: written into every MCAP file, read back by `hil replay --verify`.

use std::collections::BTreeMap;

/// Name of the MCAP metadata record that says which build made a recording.
pub const BUILD_METADATA: &str = "swarm-hil.build";

/// This build: the version and the git revision it was built from.
pub fn build_metadata() -> BTreeMap<String, String> {
    [
        ("version", env!("CARGO_PKG_VERSION")),
        ("git_revision", env!("HIL_GIT_REVISION")),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v.to_string()))
    .collect()
}

/// A build's metadata for a person: `hil 0.1.0 (git 0123456789ab)`.
pub fn describe_build(m: &BTreeMap<String, String>) -> String {
    let get = |k: &str| m.get(k).map_or("?", String::as_str);
    format!("hil {} (git {})", get("version"), get("git_revision"))
}
