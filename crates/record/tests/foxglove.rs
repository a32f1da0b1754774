//! The 3-D panel messages match Foxglove's JSON Schemas field for field.

use std::io::Cursor;

use record::foxglove::{self, Obstacle};
use record::{Recorder, RecorderConfig, read_all};
use serde_json::Value;

/// A small JSON Schema checker: `type`, `properties`, `required`, `items`, `oneOf`+`const`,
/// `minimum`/`maximum`. Also rejects properties the schema does not list, which is what
/// catches a misspelt field name (Foxglove would silently ignore it).
fn check(schema: &Value, value: &Value, path: &str, errors: &mut Vec<String>) {
    if let Some(options) = schema.get("oneOf").and_then(Value::as_array) {
        if !options.iter().any(|o| o.get("const") == Some(value)) {
            errors.push(format!("{path}: {value} is none of the oneOf constants"));
        }
        return;
    }
    let ty = schema.get("type").and_then(Value::as_str);
    let type_ok = match ty {
        Some("object") => value.is_object(),
        Some("array") => value.is_array(),
        Some("string") => value.is_string(),
        Some("number") => value.is_number(),
        Some("integer") => value.is_u64() || value.is_i64(),
        Some("boolean") => value.is_boolean(),
        _ => true,
    };
    if !type_ok {
        errors.push(format!("{path}: expected {ty:?}, got {value}"));
        return;
    }
    let bound = |key: &str| schema.get(key).and_then(Value::as_f64);
    if let Some(v) = value.as_f64() {
        if bound("minimum").is_some_and(|min| v < min) {
            errors.push(format!("{path}: {v} below the minimum"));
        }
        if bound("maximum").is_some_and(|max| v > max) {
            errors.push(format!("{path}: {v} above the maximum"));
        }
    }
    if let Some(obj) = value.as_object() {
        let props = schema.get("properties").and_then(Value::as_object);
        for req in schema
            .get("required")
            .and_then(Value::as_array)
            .into_iter()
            .flatten()
        {
            let key = req.as_str().unwrap_or_default();
            if !obj.contains_key(key) {
                errors.push(format!("{path}: missing required `{key}`"));
            }
        }
        for (k, v) in obj {
            match props.and_then(|p| p.get(k)) {
                Some(sub) => check(sub, v, &format!("{path}.{k}"), errors),
                None => errors.push(format!("{path}: unknown field `{k}`")),
            }
        }
    }
    if let (Some(items), Some(arr)) = (schema.get("items"), value.as_array()) {
        for (i, v) in arr.iter().enumerate() {
            check(items, v, &format!("{path}[{i}]"), errors);
        }
    }
}

fn validate(schema_text: &str, value: &Value) {
    let schema: Value = serde_json::from_str(schema_text).unwrap();
    let mut errors = Vec::new();
    check(&schema, value, "$", &mut errors);
    assert!(errors.is_empty(), "{errors:#?}");
}

#[test]
fn frame_transforms_match_the_schema() {
    let msg = foxglove::frame_transforms(
        12_500_000_000,
        &[
            ("uav/113".to_owned(), [1.0, 2.0, 60.0]),
            ("uav/25600".to_owned(), [0.0; 3]),
        ],
    );
    validate(foxglove::FRAME_TRANSFORMS_SCHEMA.as_str(), &msg);
    let t = &msg["transforms"][0];
    assert_eq!(t["timestamp"]["sec"], 12);
    assert_eq!(t["timestamp"]["nsec"], 500_000_000);
    assert_eq!(t["parent_frame_id"], "world");
    assert_eq!(t["child_frame_id"], "uav/113");
    assert_eq!(t["translation"]["z"], 60.0);
    assert_eq!(t["rotation"]["w"], 1.0);
}

#[test]
fn scene_update_matches_the_schema() {
    let obstacles = [
        Obstacle::Circle {
            center: [10.0, -5.0],
            radius_m: 8.0,
        },
        Obstacle::Polygon {
            vertices: vec![[0.0, 0.0], [10.0, 0.0], [10.0, 10.0]],
        },
    ];
    let msg = foxglove::scene_update(
        3_000_000_001,
        &[
            (113u32, [1.0, 2.0, 60.0], 15.0),
            (102, [4.0, 5.0, 60.0], 15.0),
        ],
        &obstacles,
    );
    validate(foxglove::SCENE_UPDATE_SCHEMA.as_str(), &msg);
    let entities = msg["entities"].as_array().unwrap();
    assert_eq!(entities.len(), 4);
    assert_eq!(entities[0]["id"], "uav/113");
    assert_eq!(entities[0]["timestamp"]["nsec"], 1);
    let disc = &entities[0]["cylinders"][0];
    assert_eq!(
        disc["size"]["x"], 30.0,
        "safe-distance disc has diameter 2 r"
    );
    assert_eq!(disc["pose"]["position"]["y"], 2.0);
    assert_eq!(entities[2]["cylinders"][0]["size"]["y"], 16.0);
    assert_eq!(entities[3]["lines"][0]["type"], 1);
    assert_eq!(
        entities[3]["lines"][0]["points"].as_array().unwrap().len(),
        3
    );
}

#[test]
fn the_checker_catches_a_misspelt_field() {
    let mut msg = foxglove::frame_transforms(0, &[("a".to_owned(), [0.0; 3])]);
    msg["transforms"][0]["timestamp"] = serde_json::json!({ "sec": 0, "nanosec": 0 });
    let schema: Value = serde_json::from_str(foxglove::FRAME_TRANSFORMS_SCHEMA.as_str()).unwrap();
    let mut errors = Vec::new();
    check(&schema, &msg, "$", &mut errors);
    assert_eq!(
        errors,
        ["$.transforms[0].timestamp: unknown field `nanosec`"]
    );
}

#[test]
fn recorder_writes_tf_and_scene_with_foxglove_schema_names() {
    let mut rec = Recorder::new(Cursor::new(Vec::new()), RecorderConfig::default()).unwrap();
    rec.write_frame_transforms(1, &[("uav/1".to_owned(), [0.0; 3])])
        .unwrap();
    rec.write_scene_update(1, &[(1u32, [0.0; 3], 15.0)], &[])
        .unwrap();
    let read = read_all(&rec.finish().unwrap().into_inner()).unwrap();
    let kinds: Vec<(&str, Option<&str>, &str)> = read
        .messages
        .iter()
        .map(|m| {
            (
                m.topic.as_str(),
                m.schema_name.as_deref(),
                m.encoding.as_str(),
            )
        })
        .collect();
    assert_eq!(
        kinds,
        [
            ("/tf", Some("foxglove.FrameTransforms"), "json"),
            ("/scene", Some("foxglove.SceneUpdate"), "json"),
        ]
    );
}
