//! Foxglove 3-D panel messages: `foxglove.FrameTransforms` on `/tf`, `foxglove.SceneUpdate` on
//! `/scene`, JSON-encoded with the official field names.
//!
//! The schemas in `schemas/` carry the field names, types and required lists of the official
//! JSON Schemas (foxglove-sdk `schemas/jsonschema/`); `SceneUpdate.json` leaves out the item
//! schemas of the primitives we never emit. Foxglove picks the panel by schema name.

use serde_json::{Value, json};

use crate::JsonSchema;

/// Topic of the frame transforms.
pub const TF_TOPIC: &str = "/tf";
/// Topic of the scene updates.
pub const SCENE_TOPIC: &str = "/scene";
/// The fixed frame: ENU metres, the scenario's origin.
pub const WORLD_FRAME: &str = "world";
/// Schema name Foxglove recognises for frame transforms.
pub const FRAME_TRANSFORMS_NAME: &str = "foxglove.FrameTransforms";
/// Schema name Foxglove recognises for scene updates.
pub const SCENE_UPDATE_NAME: &str = "foxglove.SceneUpdate";
/// JSON Schema of `foxglove.FrameTransforms`.
pub const FRAME_TRANSFORMS_SCHEMA: JsonSchema =
    JsonSchema::from_static(include_str!("../schemas/FrameTransforms.json"));
/// JSON Schema of `foxglove.SceneUpdate` (the fields we emit).
pub const SCENE_UPDATE_SCHEMA: JsonSchema =
    JsonSchema::from_static(include_str!("../schemas/SceneUpdate.json"));

/// Height drawn for circular obstacles (a vertical cylinder from the ground), metres.
pub const OBSTACLE_HEIGHT_M: f64 = 120.0;
/// Thickness of the safe-distance disc drawn around each UAV, metres.
const SAFE_DISC_THICKNESS_M: f64 = 0.5;
/// Diameter of the sphere marking a UAV, metres.
const UAV_MARKER_M: f64 = 2.0;

/// A static obstacle (the scenario's and the wire's type): a circle is drawn as a vertical
/// cylinder of [`OBSTACLE_HEIGHT_M`], a polygon as a closed line loop on the ground.
pub use proto::gcs_to_uav::Obstacle;

/// Foxglove `time` from nanoseconds.
pub fn time(t_ns: u64) -> Value {
    json!({ "sec": t_ns / 1_000_000_000, "nsec": t_ns % 1_000_000_000 })
}

fn vec3(p: [f64; 3]) -> Value {
    json!({ "x": p[0], "y": p[1], "z": p[2] })
}

fn pose(p: [f64; 3]) -> Value {
    json!({ "position": vec3(p), "orientation": { "x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0 } })
}

fn color(r: f64, g: f64, b: f64, a: f64) -> Value {
    json!({ "r": r, "g": g, "b": b, "a": a })
}

/// A `foxglove.FrameTransforms`: each `(frame_id, position)` becomes a child of
/// [`WORLD_FRAME`] at that position, identity rotation.
pub fn frame_transforms(t_ns: u64, frames: &[(String, [f64; 3])]) -> Value {
    let transforms: Vec<Value> = frames
        .iter()
        .map(|(frame_id, p)| {
            json!({
                "timestamp": time(t_ns),
                "parent_frame_id": WORLD_FRAME,
                "child_frame_id": frame_id,
                "translation": vec3(*p),
                "rotation": { "x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0 },
            })
        })
        .collect();
    json!({ "transforms": transforms })
}

/// An entity with every primitive list present (the official schema requires them all).
fn entity(t_ns: u64, id: String) -> serde_json::Map<String, Value> {
    let mut e = serde_json::Map::new();
    e.insert("timestamp".into(), time(t_ns));
    e.insert("frame_id".into(), WORLD_FRAME.into());
    e.insert("id".into(), id.into());
    e.insert("lifetime".into(), json!({ "sec": 0, "nsec": 0 }));
    e.insert("frame_locked".into(), false.into());
    for list in [
        "metadata",
        "arrows",
        "cubes",
        "spheres",
        "cylinders",
        "lines",
        "triangles",
        "texts",
        "models",
    ] {
        e.insert(list.into(), Value::Array(Vec::new()));
    }
    e
}

fn push(e: &mut serde_json::Map<String, Value>, list: &str, item: Value) {
    if let Some(Value::Array(items)) = e.get_mut(list) {
        items.push(item);
    }
}

/// A `foxglove.SceneUpdate` replacing entity `uav/<id>` for each UAV (a marker sphere, its
/// safe-distance disc of radius `safe_radius` and an id label) and `obstacle/<i>` for each
/// obstacle. Entities keep their ids from call to call, so each update replaces the last.
pub fn scene_update<I: std::fmt::Display>(
    t_ns: u64,
    uavs: &[(I, [f64; 3], f64)],
    obstacles: &[Obstacle],
) -> Value {
    let mut entities = Vec::with_capacity(uavs.len() + obstacles.len());
    for (id, p, safe_radius) in uavs {
        let mut e = entity(t_ns, format!("uav/{id}"));
        let d = UAV_MARKER_M;
        push(
            &mut e,
            "spheres",
            json!({ "pose": pose(*p), "size": vec3([d, d, d]), "color": color(0.1, 0.4, 1.0, 1.0) }),
        );
        let r2 = 2.0 * safe_radius;
        push(
            &mut e,
            "cylinders",
            json!({
                "pose": pose(*p),
                "size": vec3([r2, r2, SAFE_DISC_THICKNESS_M]),
                "bottom_scale": 1.0,
                "top_scale": 1.0,
                "color": color(0.1, 0.8, 0.2, 0.25),
            }),
        );
        push(
            &mut e,
            "texts",
            json!({
                "pose": pose([p[0], p[1], p[2] + 3.0]),
                "billboard": true,
                "font_size": 14.0,
                "scale_invariant": true,
                "color": color(1.0, 1.0, 1.0, 1.0),
                "text": id.to_string(),
            }),
        );
        entities.push(Value::Object(e));
    }
    for (i, obstacle) in obstacles.iter().enumerate() {
        let mut e = entity(t_ns, format!("obstacle/{i}"));
        let grey = color(0.6, 0.6, 0.6, 0.8);
        match obstacle {
            Obstacle::Circle { center, radius_m } => push(
                &mut e,
                "cylinders",
                json!({
                    "pose": pose([center[0], center[1], OBSTACLE_HEIGHT_M / 2.0]),
                    "size": vec3([2.0 * radius_m, 2.0 * radius_m, OBSTACLE_HEIGHT_M]),
                    "bottom_scale": 1.0,
                    "top_scale": 1.0,
                    "color": grey,
                }),
            ),
            Obstacle::Polygon { vertices } => {
                let points: Vec<Value> = vertices
                    .iter()
                    .map(|v| json!({ "x": v[0], "y": v[1], "z": 0.0 }))
                    .collect();
                push(
                    &mut e,
                    "lines",
                    json!({
                        "type": 1, // LINE_LOOP
                        "pose": pose([0.0, 0.0, 0.0]),
                        "thickness": 0.5,
                        "scale_invariant": false,
                        "points": points,
                        "color": grey,
                        "colors": [],
                        "indices": [],
                    }),
                );
            }
        }
        entities.push(Value::Object(e));
    }
    json!({ "deletions": [], "entities": entities })
}
