//! `docs/summary.schema.json` is the JSON Schema of `summary.json`, generated from the types that
//! write it; this test fails when the two drift apart. Regenerate with
//! `UPDATE_SCHEMA=1 cargo test -p verdict --test summary_schema`.

use std::path::Path;

#[test]
fn the_committed_schema_matches_the_summary_type() {
    let schema = schemars::schema_for!(verdict::summary::Summary);
    let text = serde_json::to_string_pretty(&schema).unwrap() + "\n";
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/summary.schema.json");
    if std::env::var_os("UPDATE_SCHEMA").is_some() {
        std::fs::write(&path, &text).unwrap();
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == text,
        "{} is out of date: run UPDATE_SCHEMA=1 cargo test -p verdict --test summary_schema",
        path.display()
    );
}

#[test]
fn a_real_summary_validates_against_the_schema_fields() {
    // Every top-level field a sim writes is one the schema declares.
    let s = scenario::builtin("paper-case3").unwrap();
    let summary = sim::simulate(
        &s,
        &sim::SimOptions::default(),
        &mut recorder::sink::NullSink,
    )
    .unwrap();
    let value = serde_json::to_value(&summary).unwrap();
    let schema = serde_json::to_value(schemars::schema_for!(verdict::summary::Summary)).unwrap();
    let props = schema["properties"].as_object().unwrap();
    for key in value.as_object().unwrap().keys() {
        assert!(
            props.contains_key(key),
            "summary field {key} is not in the schema"
        );
    }
    for key in schema["required"].as_array().unwrap() {
        assert!(value.get(key.as_str().unwrap()).is_some(), "{key} missing");
    }
}
