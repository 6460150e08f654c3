//! Foxglove's well-known schemas, JSON-schema encoded, and the messages of
//! them a run writes: `foxglove.PoseInFrame`, `foxglove.FrameTransform` and
//! `foxglove.SceneUpdate` (its `SceneEntity` and primitives).
//!
//! The schemas carry Foxglove's titles (`foxglove.Pose`, …), which is how
//! Foxglove recognises them, and the fields of Foxglove's published
//! definitions (the `foxglove-sdk` repository's `schemas/`), every one
//! required, as there. Times are `{sec, nsec}` objects. Frames are
//! quatcopter's own (ENU world, FLU body): Foxglove's 3-D panel is z up.
//!
//! (Over 500 lines: each schema beside the message struct of the same
//! fields, so a field changes in both at once; a third is doc comments.)

use serde::Serialize;
use serde_json::{Value, json};

/// The message encoding of every channel.
pub const MESSAGE_ENCODING: &str = "json";
/// The schema encoding of every schema.
pub const SCHEMA_ENCODING: &str = "jsonschema";

fn number() -> Value {
    json!({ "type": "number" })
}

fn boolean() -> Value {
    json!({ "type": "boolean" })
}

fn string() -> Value {
    json!({ "type": "string" })
}

fn array(items: Value) -> Value {
    json!({ "type": "array", "items": items })
}

/// An object schema whose every property is required.
fn object(title: &str, properties: &[(&str, Value)]) -> Value {
    let mut props = serde_json::Map::new();
    for (k, v) in properties {
        props.insert((*k).to_owned(), v.clone());
    }
    let required: Vec<&str> = properties.iter().map(|(k, _)| *k).collect();
    json!({ "title": title, "type": "object", "properties": props, "required": required })
}

fn time(title: &str) -> Value {
    json!({
        "title": title,
        "type": "object",
        "properties": {
            "sec": { "type": "integer", "minimum": 0 },
            "nsec": { "type": "integer", "minimum": 0, "maximum": 999_999_999 }
        },
        "required": ["sec", "nsec"]
    })
}

fn xyz(title: &str) -> Value {
    object(title, &[("x", number()), ("y", number()), ("z", number())])
}

fn quaternion() -> Value {
    object(
        "foxglove.Quaternion",
        &[
            ("x", number()),
            ("y", number()),
            ("z", number()),
            ("w", number()),
        ],
    )
}

fn pose() -> Value {
    object(
        "foxglove.Pose",
        &[
            ("position", xyz("foxglove.Vector3")),
            ("orientation", quaternion()),
        ],
    )
}

fn color() -> Value {
    object(
        "foxglove.Color",
        &[
            ("r", number()),
            ("g", number()),
            ("b", number()),
            ("a", number()),
        ],
    )
}

fn enumeration(title: &str, values: &[(&str, u32)]) -> Value {
    let one_of: Vec<Value> = values
        .iter()
        .map(|(name, v)| json!({ "title": name, "const": v }))
        .collect();
    json!({ "title": title, "oneOf": one_of })
}

fn primitive(title: &str, fields: &[(&str, Value)]) -> Value {
    object(title, fields)
}

/// `foxglove.PoseInFrame`'s schema.
#[must_use]
pub fn pose_in_frame_schema() -> Value {
    object(
        "foxglove.PoseInFrame",
        &[
            ("timestamp", time("time")),
            ("frame_id", string()),
            ("pose", pose()),
        ],
    )
}

/// `foxglove.FrameTransform`'s schema.
#[must_use]
pub fn frame_transform_schema() -> Value {
    object(
        "foxglove.FrameTransform",
        &[
            ("timestamp", time("time")),
            ("parent_frame_id", string()),
            ("child_frame_id", string()),
            ("translation", xyz("foxglove.Vector3")),
            ("rotation", quaternion()),
        ],
    )
}

/// `foxglove.SceneUpdate`'s schema.
#[must_use]
pub fn scene_update_schema() -> Value {
    let point = xyz("foxglove.Point3");
    let indices = array(json!({ "type": "integer", "minimum": 0 }));
    let entity = object(
        "foxglove.SceneEntity",
        &[
            ("timestamp", time("time")),
            ("frame_id", string()),
            ("id", string()),
            ("lifetime", time("duration")),
            ("frame_locked", boolean()),
            (
                "metadata",
                array(object(
                    "foxglove.KeyValuePair",
                    &[("key", string()), ("value", string())],
                )),
            ),
            (
                "arrows",
                array(primitive(
                    "foxglove.ArrowPrimitive",
                    &[
                        ("pose", pose()),
                        ("shaft_length", number()),
                        ("shaft_diameter", number()),
                        ("head_length", number()),
                        ("head_diameter", number()),
                        ("color", color()),
                    ],
                )),
            ),
            (
                "cubes",
                array(primitive(
                    "foxglove.CubePrimitive",
                    &[
                        ("pose", pose()),
                        ("size", xyz("foxglove.Vector3")),
                        ("color", color()),
                    ],
                )),
            ),
            (
                "spheres",
                array(primitive(
                    "foxglove.SpherePrimitive",
                    &[
                        ("pose", pose()),
                        ("size", xyz("foxglove.Vector3")),
                        ("color", color()),
                    ],
                )),
            ),
            (
                "cylinders",
                array(primitive(
                    "foxglove.CylinderPrimitive",
                    &[
                        ("pose", pose()),
                        ("size", xyz("foxglove.Vector3")),
                        ("bottom_scale", number()),
                        ("top_scale", number()),
                        ("color", color()),
                    ],
                )),
            ),
            (
                "lines",
                array(primitive(
                    "foxglove.LinePrimitive",
                    &[
                        (
                            "type",
                            enumeration(
                                "foxglove.LineType",
                                &[("LINE_STRIP", 0), ("LINE_LOOP", 1), ("LINE_LIST", 2)],
                            ),
                        ),
                        ("pose", pose()),
                        ("thickness", number()),
                        ("scale_invariant", boolean()),
                        ("points", array(point.clone())),
                        ("color", color()),
                        ("colors", array(color())),
                        ("indices", indices.clone()),
                    ],
                )),
            ),
            (
                "triangles",
                array(primitive(
                    "foxglove.TriangleListPrimitive",
                    &[
                        ("pose", pose()),
                        ("points", array(point)),
                        ("color", color()),
                        ("colors", array(color())),
                        ("indices", indices),
                    ],
                )),
            ),
            (
                "texts",
                array(primitive(
                    "foxglove.TextPrimitive",
                    &[
                        ("pose", pose()),
                        ("billboard", boolean()),
                        ("font_size", number()),
                        ("scale_invariant", boolean()),
                        ("color", color()),
                        ("text", string()),
                    ],
                )),
            ),
            (
                "models",
                array(primitive(
                    "foxglove.ModelPrimitive",
                    &[
                        ("pose", pose()),
                        ("scale", xyz("foxglove.Vector3")),
                        ("color", color()),
                        ("override_color", boolean()),
                        ("url", string()),
                        ("media_type", string()),
                        (
                            "data",
                            json!({ "type": "string", "contentEncoding": "base64" }),
                        ),
                    ],
                )),
            ),
        ],
    );
    let deletion = object(
        "foxglove.SceneEntityDeletion",
        &[
            ("timestamp", time("time")),
            (
                "type",
                enumeration(
                    "foxglove.SceneEntityDeletionType",
                    &[("MATCHING_ID", 0), ("ALL", 1)],
                ),
            ),
            ("id", string()),
        ],
    );
    object(
        "foxglove.SceneUpdate",
        &[("deletions", array(deletion)), ("entities", array(entity))],
    )
}

/// A time or duration, `{sec, nsec}`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
pub struct Time {
    /// Whole seconds.
    pub sec: u64,
    /// Nanoseconds, 0 to 999 999 999.
    pub nsec: u32,
}

impl Time {
    /// `ns` nanoseconds.
    #[must_use]
    pub fn from_nanos(ns: u64) -> Self {
        Self {
            sec: ns / 1_000_000_000,
            nsec: (ns % 1_000_000_000) as u32,
        }
    }
}

/// A vector or point, `{x, y, z}`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
pub struct Xyz {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
}

impl From<quatcopter_core::nalgebra::Vector3<f64>> for Xyz {
    fn from(v: quatcopter_core::nalgebra::Vector3<f64>) -> Self {
        Self {
            x: v.x,
            y: v.y,
            z: v.z,
        }
    }
}

/// A quaternion, `{x, y, z, w}`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Quat {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
    /// w.
    pub w: f64,
}

impl Quat {
    /// No rotation.
    pub const IDENTITY: Self = Self {
        x: 0.0,
        y: 0.0,
        z: 0.0,
        w: 1.0,
    };
}

impl From<quatcopter_core::nalgebra::UnitQuaternion<f64>> for Quat {
    fn from(q: quatcopter_core::nalgebra::UnitQuaternion<f64>) -> Self {
        Self {
            x: q.i,
            y: q.j,
            z: q.k,
            w: q.w,
        }
    }
}

/// `foxglove.Pose`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Pose {
    /// Position.
    pub position: Xyz,
    /// Orientation.
    pub orientation: Quat,
}

impl Pose {
    /// At `position`, not turned.
    #[must_use]
    pub fn at(position: Xyz) -> Self {
        Self {
            position,
            orientation: Quat::IDENTITY,
        }
    }
}

/// `foxglove.Color`, components 0 to 1.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Color {
    /// Red.
    pub r: f64,
    /// Green.
    pub g: f64,
    /// Blue.
    pub b: f64,
    /// Alpha.
    pub a: f64,
}

/// `foxglove.PoseInFrame`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PoseInFrame<'a> {
    /// When.
    pub timestamp: Time,
    /// The frame the pose is given in.
    pub frame_id: &'a str,
    /// The pose.
    pub pose: Pose,
}

/// `foxglove.FrameTransform`: the child frame's pose in the parent frame.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrameTransform<'a> {
    /// When.
    pub timestamp: Time,
    /// The parent frame.
    pub parent_frame_id: &'a str,
    /// The child frame.
    pub child_frame_id: &'a str,
    /// The child's origin in the parent frame.
    pub translation: Xyz,
    /// The child's orientation in the parent frame.
    pub rotation: Quat,
}

/// `foxglove.SceneUpdate` (no deletions: entities are added or replaced).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SceneUpdate {
    /// Always empty.
    pub deletions: Vec<Value>,
    /// The entities.
    pub entities: Vec<SceneEntity>,
}

/// `foxglove.SceneEntity`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SceneEntity {
    /// When.
    pub timestamp: Time,
    /// The frame its primitives are in.
    pub frame_id: String,
    /// Replaces an earlier entity of the same id on the same topic.
    pub id: String,
    /// 0: until replaced.
    pub lifetime: Time,
    /// Follows `frame_id` as it moves (true), or stays where it was drawn.
    pub frame_locked: bool,
    /// Key–value pairs shown with it.
    pub metadata: Vec<KeyValue>,
    /// Arrows.
    pub arrows: Vec<Arrow>,
    /// Boxes.
    pub cubes: Vec<Primitive>,
    /// Spheres.
    pub spheres: Vec<Primitive>,
    /// Cylinders.
    pub cylinders: Vec<Cylinder>,
    /// Lines.
    pub lines: Vec<Line>,
    /// Triangles (none written).
    pub triangles: Vec<Value>,
    /// Texts.
    pub texts: Vec<Text>,
    /// Models (none written).
    pub models: Vec<Value>,
}

impl SceneEntity {
    /// An empty entity `id` in `frame_id` at `timestamp`.
    #[must_use]
    pub fn new(timestamp: Time, frame_id: &str, id: &str, frame_locked: bool) -> Self {
        Self {
            timestamp,
            frame_id: frame_id.to_owned(),
            id: id.to_owned(),
            lifetime: Time::default(),
            frame_locked,
            metadata: Vec::new(),
            arrows: Vec::new(),
            cubes: Vec::new(),
            spheres: Vec::new(),
            cylinders: Vec::new(),
            lines: Vec::new(),
            triangles: Vec::new(),
            texts: Vec::new(),
            models: Vec::new(),
        }
    }
}

/// `foxglove.KeyValuePair`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct KeyValue {
    /// Key.
    pub key: String,
    /// Value.
    pub value: String,
}

/// `foxglove.ArrowPrimitive`: from its pose's position along its +x.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Arrow {
    /// Tail and direction.
    pub pose: Pose,
    /// m.
    pub shaft_length: f64,
    /// m.
    pub shaft_diameter: f64,
    /// m.
    pub head_length: f64,
    /// m.
    pub head_diameter: f64,
    /// Colour.
    pub color: Color,
}

/// `foxglove.CubePrimitive` or `foxglove.SpherePrimitive`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Primitive {
    /// Centre and orientation.
    pub pose: Pose,
    /// Extent along each axis, m.
    pub size: Xyz,
    /// Colour.
    pub color: Color,
}

/// `foxglove.CylinderPrimitive` (flat faces across its z).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Cylinder {
    /// Centre and orientation.
    pub pose: Pose,
    /// Bounding box, m.
    pub size: Xyz,
    /// Bottom face's share of the box's diameter.
    pub bottom_scale: f64,
    /// Top face's share.
    pub top_scale: f64,
    /// Colour.
    pub color: Color,
}

/// `foxglove.LinePrimitive`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Line {
    /// 0 line strip, 1 loop, 2 list.
    #[serde(rename = "type")]
    pub kind: u32,
    /// Origin of the points.
    pub pose: Pose,
    /// m (or pixels when `scale_invariant`).
    pub thickness: f64,
    /// Whether `thickness` is in pixels.
    pub scale_invariant: bool,
    /// The points.
    pub points: Vec<Xyz>,
    /// One colour for the line.
    pub color: Color,
    /// Per-point colours (none).
    pub colors: Vec<Color>,
    /// Indices into `points` (none: in order).
    pub indices: Vec<u32>,
}

/// `LinePrimitive.type`: connected segments.
pub const LINE_STRIP: u32 = 0;

/// `foxglove.TextPrimitive`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Text {
    /// Where.
    pub pose: Pose,
    /// Always faces the camera.
    pub billboard: bool,
    /// Height of a line, pixels when `scale_invariant`.
    pub font_size: f64,
    /// Whether `font_size` is in pixels.
    pub scale_invariant: bool,
    /// Colour.
    pub color: Color,
    /// The text.
    pub text: String,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Whether `v` has exactly the properties `schema` lists (all of them
    /// required), recursively, with numbers where it says number.
    fn conforms(v: &Value, schema: &Value) -> Result<(), String> {
        if let Some(props) = schema.get("properties").and_then(Value::as_object) {
            let obj = v.as_object().ok_or(format!("{v} is not an object"))?;
            for (k, s) in props {
                let field = obj.get(k).ok_or(format!("missing `{k}`"))?;
                conforms(field, s).map_err(|e| format!("{k}: {e}"))?;
            }
            if let Some(extra) = obj.keys().find(|k| !props.contains_key(*k)) {
                return Err(format!("`{extra}` is not in the schema"));
            }
            return Ok(());
        }
        match schema.get("type").and_then(Value::as_str) {
            Some("array") => v
                .as_array()
                .ok_or("not an array".to_owned())?
                .iter()
                .try_for_each(|x| conforms(x, &schema["items"])),
            Some("number") => v.as_f64().map(|_| ()).ok_or("not a number".into()),
            Some("integer") => v.as_u64().map(|_| ()).ok_or("not an integer".into()),
            Some("boolean") => v.as_bool().map(|_| ()).ok_or("not a bool".into()),
            Some("string") => v.as_str().map(|_| ()).ok_or("not a string".into()),
            _ => Ok(()),
        }
    }

    #[test]
    fn messages_have_exactly_their_schemas_fields() {
        let t = Time::from_nanos(1_500_000_000);
        assert_eq!(
            t,
            Time {
                sec: 1,
                nsec: 500_000_000
            }
        );
        let pose = Pose::at(Xyz {
            x: 1.0,
            y: 2.0,
            z: 3.0,
        });
        let p = PoseInFrame {
            timestamp: t,
            frame_id: "world",
            pose,
        };
        conforms(&serde_json::to_value(&p).unwrap(), &pose_in_frame_schema()).unwrap();
        let f = FrameTransform {
            timestamp: t,
            parent_frame_id: "world",
            child_frame_id: "vehicle/base_link",
            translation: pose.position,
            rotation: Quat::IDENTITY,
        };
        conforms(
            &serde_json::to_value(&f).unwrap(),
            &frame_transform_schema(),
        )
        .unwrap();
        let grey = Color {
            r: 0.5,
            g: 0.5,
            b: 0.5,
            a: 1.0,
        };
        let mut e = SceneEntity::new(t, "world", "e", false);
        e.lines.push(Line {
            kind: LINE_STRIP,
            pose,
            thickness: 0.02,
            scale_invariant: false,
            points: vec![pose.position],
            color: grey,
            colors: Vec::new(),
            indices: Vec::new(),
        });
        e.cylinders.push(Cylinder {
            pose,
            size: pose.position,
            bottom_scale: 1.0,
            top_scale: 1.0,
            color: grey,
        });
        e.texts.push(Text {
            pose,
            billboard: true,
            font_size: 12.0,
            scale_invariant: true,
            color: grey,
            text: "x".into(),
        });
        e.arrows.push(Arrow {
            pose,
            shaft_length: 0.1,
            shaft_diameter: 0.01,
            head_length: 0.03,
            head_diameter: 0.03,
            color: grey,
        });
        e.cubes.push(Primitive {
            pose,
            size: pose.position,
            color: grey,
        });
        e.metadata.push(KeyValue {
            key: "k".into(),
            value: "v".into(),
        });
        let u = SceneUpdate {
            deletions: Vec::new(),
            entities: vec![e],
        };
        conforms(&serde_json::to_value(&u).unwrap(), &scene_update_schema()).unwrap();
        let bad = json!({ "timestamp": {"sec": 0, "nsec": 0}, "frame_id": "w" });
        assert!(conforms(&bad, &pose_in_frame_schema()).is_err());
    }
}
