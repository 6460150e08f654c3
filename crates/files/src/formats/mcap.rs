//! A run as an MCAP file for Foxglove (the `mcap` crate writes the
//! container: chunks, message indexes, the summary with its chunk indexes).
//!
//! Each vehicle has its namespace `NS` (today one, `vehicle`): topics
//! `/NS/…` and the body frame `NS/base_link`. The world frame is `world`,
//! quatcopter's inertial frame (ENU, z up); the body frame is FLU. Every log
//! row gives, at its time:
//!
//! - `/NS/transform` (`foxglove.FrameTransform`): `world` → `NS/base_link`;
//! - `/NS/pose` (`foxglove.PoseInFrame`): the true pose in `world`;
//! - `/NS/estimate/pose` (with `[sensors]`): the estimated pose;
//! - `/NS/log` (`quatcopter.Log`, JSON schema): every column of log.csv's
//!   row, by name, for plots (a scheme's probes `block.port.x` nested as
//!   `block → port → x`; an empty cell is left out).
//!
//! At the first row's time: `/NS/body` (`foxglove.SceneUpdate`): the vehicle
//! drawn in `NS/base_link` (arms, rotor discs, a forward arrow), locked to
//! that frame so it flies with the transforms; `/NS/path`: the flown path
//! and the desired one as lines in `world` (written when the run is
//! complete, stamped at its start, so Foxglove draws the whole path from the
//! first frame); `/scene`: the scenario's objects as the replay draws them.
//! The file's metadata `quatcopter` names the scenario, the version and the
//! seed, and `scenario.toml` is attached.
//!
//! (Over 500 lines: one writer, its scene drawing and its tests.)

use std::collections::BTreeMap;
use std::io::{self, Seek, Write};

use quatcopter_core::nalgebra::{UnitQuaternion, Vector3};
use quatcopter_scenario::{Scenario, SceneObject};

use super::foxglove::{
    self as fx, Arrow, Color, Cylinder, FrameTransform, Line, Pose, PoseInFrame, Primitive, Quat,
    SceneEntity, SceneUpdate, Text, Time, Xyz,
};
use super::px4::RunInfo;
use super::track::{TrackColumns, micros};

/// The world frame's id.
pub const WORLD: &str = "world";

fn to_io(e: ::mcap::McapError) -> io::Error {
    match e {
        ::mcap::McapError::Io(e) => e,
        other => io::Error::other(other.to_string()),
    }
}

/// The log's columns as a JSON object: flat names, or nested by their dots.
#[derive(Debug, Clone, PartialEq)]
enum Node {
    Leaf(usize),
    Branch(Vec<(String, Node)>),
}

impl Node {
    fn insert(&mut self, path: &[&str], column: usize) -> bool {
        let Node::Branch(children) = self else {
            return false;
        };
        let Some((first, rest)) = path.split_first() else {
            return false;
        };
        let key = serde_json::to_string(first).unwrap_or_default();
        match children.iter_mut().find(|(k, _)| *k == key) {
            Some((_, child)) => !rest.is_empty() && child.insert(rest, column),
            None if rest.is_empty() => {
                children.push((key, Node::Leaf(column)));
                true
            }
            None => {
                let mut child = Node::Branch(Vec::new());
                let ok = child.insert(rest, column);
                children.push((key, child));
                ok
            }
        }
    }

    fn tree(names: &[String]) -> Self {
        let mut root = Node::Branch(Vec::new());
        for (i, n) in names.iter().enumerate() {
            let parts: Vec<&str> = n.split('.').collect();
            // A name clashing with another's nesting stays whole.
            if parts.iter().any(|p| p.is_empty()) || !root.insert(&parts, i) {
                root.insert(&[n.as_str()], i);
            }
        }
        root
    }

    fn schema(&self) -> serde_json::Value {
        match self {
            Node::Leaf(_) => serde_json::json!({ "type": "number" }),
            Node::Branch(children) => {
                let mut props = serde_json::Map::new();
                for (k, c) in children {
                    let key: String = serde_json::from_str(k).unwrap_or_default();
                    props.insert(key, c.schema());
                }
                serde_json::json!({ "type": "object", "properties": props })
            }
        }
    }

    fn write(&self, row: &[f64], out: &mut String, buf: &mut ryu::Buffer) {
        match self {
            Node::Leaf(i) => out.push_str(buf.format_finite(row[*i])),
            Node::Branch(children) => {
                out.push('{');
                let mut first = true;
                for (k, c) in children {
                    if let Node::Leaf(i) = c
                        && !row[*i].is_finite()
                    {
                        continue;
                    }
                    if !first {
                        out.push(',');
                    }
                    first = false;
                    out.push_str(k);
                    out.push(':');
                    c.write(row, out, buf);
                }
                out.push('}');
            }
        }
    }
}

/// The schema of `/NS/log` for a log with these columns.
fn log_schema(tree: &Node) -> serde_json::Value {
    let mut s = tree.schema();
    s["title"] = "quatcopter.Log".into();
    s["description"] = "One row of the run's log.csv: each column by name (docs/files.md), in its unit; an empty cell is left out".into();
    s
}

struct Channels {
    transform: u16,
    pose: u16,
    estimate: Option<u16>,
    log: u16,
    body: u16,
    path: u16,
}

/// One vehicle's namespace, channels and what its path collects.
struct Lane {
    ns: String,
    frame: String,
    columns: TrackColumns,
    tree: Node,
    channels: Channels,
    flown: Vec<Xyz>,
    desired: Vec<Vec<Xyz>>,
    sequence: u32,
}

/// A run written as MCAP, row by row, into `W`.
pub struct McapLog<W: Write + Seek> {
    writer: ::mcap::Writer<W>,
    lanes: Vec<Lane>,
    scene: u16,
    start_ns: Option<u64>,
    geometry: (f64, f64, f64),
    objects: Vec<SceneObject>,
    json: String,
}

const GREY: Color = Color {
    r: 0.35,
    g: 0.35,
    b: 0.4,
    a: 1.0,
};
const FRONT: Color = Color {
    r: 0.9,
    g: 0.25,
    b: 0.2,
    a: 0.6,
};
const REAR: Color = Color {
    r: 0.2,
    g: 0.45,
    b: 0.9,
    a: 0.6,
};
const FLOWN: Color = Color {
    r: 0.1,
    g: 0.5,
    b: 1.0,
    a: 1.0,
};
const DESIRED: Color = Color {
    r: 1.0,
    g: 0.6,
    b: 0.1,
    a: 0.9,
};
const OBJECT: Color = Color {
    r: 0.55,
    g: 0.55,
    b: 0.5,
    a: 1.0,
};

impl<W: Write + Seek> McapLog<W> {
    /// Starts the file: its schemas, the channels of `tracks` (one per
    /// vehicle: its namespace and its columns in the rows [`McapLog::push`]
    /// gets, `names` their log.csv names), metadata and attachment.
    ///
    /// # Errors
    /// The writer's.
    pub fn new(
        out: W,
        info: &RunInfo<'_>,
        tracks: Vec<(String, TrackColumns)>,
        names: &[String],
    ) -> io::Result<Self> {
        let s: &Scenario = info.scenario;
        let mut writer = ::mcap::WriteOptions::new()
            .compression(None)
            .profile("")
            .library(format!("quatcopter {}", env!("CARGO_PKG_VERSION")))
            .create(out)
            .map_err(to_io)?;
        let schema = |w: &mut ::mcap::Writer<W>, name: &str, v: &serde_json::Value| {
            w.add_schema(name, fx::SCHEMA_ENCODING, v.to_string().as_bytes())
                .map_err(to_io)
        };
        let pose_schema = schema(
            &mut writer,
            "foxglove.PoseInFrame",
            &fx::pose_in_frame_schema(),
        )?;
        let tf_schema = schema(
            &mut writer,
            "foxglove.FrameTransform",
            &fx::frame_transform_schema(),
        )?;
        let scene_schema = schema(
            &mut writer,
            "foxglove.SceneUpdate",
            &fx::scene_update_schema(),
        )?;
        let tree = Node::tree(names);
        let log_schema_id = schema(&mut writer, "quatcopter.Log", &log_schema(&tree))?;
        let none = BTreeMap::new();
        let channel = |w: &mut ::mcap::Writer<W>, schema: u16, topic: &str| {
            w.add_channel(schema, topic, fx::MESSAGE_ENCODING, &none)
                .map_err(to_io)
        };
        let scene = channel(&mut writer, scene_schema, "/scene")?;
        let mut lanes = Vec::with_capacity(tracks.len());
        for (ns, columns) in tracks {
            let channels = Channels {
                transform: channel(&mut writer, tf_schema, &format!("/{ns}/transform"))?,
                pose: channel(&mut writer, pose_schema, &format!("/{ns}/pose"))?,
                estimate: if columns.has_estimate() {
                    Some(channel(
                        &mut writer,
                        pose_schema,
                        &format!("/{ns}/estimate/pose"),
                    )?)
                } else {
                    None
                },
                log: channel(&mut writer, log_schema_id, &format!("/{ns}/log"))?,
                body: channel(&mut writer, scene_schema, &format!("/{ns}/body"))?,
                path: channel(&mut writer, scene_schema, &format!("/{ns}/path"))?,
            };
            lanes.push(Lane {
                frame: format!("{ns}/base_link"),
                ns,
                columns,
                tree: tree.clone(),
                channels,
                flown: Vec::new(),
                desired: Vec::new(),
                sequence: 0,
            });
        }
        let mut meta = BTreeMap::new();
        meta.insert("simulator".to_owned(), "quatcopter".to_owned());
        meta.insert("version".to_owned(), info.version.to_owned());
        meta.insert("scenario".to_owned(), info.label.to_owned());
        meta.insert("seed".to_owned(), s.seed().to_string());
        meta.insert(
            "vehicles".to_owned(),
            lanes
                .iter()
                .map(|l| l.ns.as_str())
                .collect::<Vec<_>>()
                .join(","),
        );
        writer
            .write_metadata(&::mcap::records::Metadata {
                name: "quatcopter".to_owned(),
                metadata: meta,
            })
            .map_err(to_io)?;
        writer
            .attach(&::mcap::Attachment {
                log_time: 0,
                create_time: 0,
                name: "scenario.toml".to_owned(),
                media_type: "application/toml".to_owned(),
                data: std::borrow::Cow::Owned(s.to_toml().into_bytes()),
            })
            .map_err(to_io)?;
        let rotors = s.simulation().vehicle().rotors();
        let (lx, ly) = (rotors.lx(), rotors.ly());
        Ok(Self {
            writer,
            lanes,
            scene,
            start_ns: None,
            geometry: (lx, ly, 0.4 * lx.min(ly)),
            objects: s.objects().to_vec(),
            json: String::with_capacity(4096),
        })
    }

    fn message(&mut self, lane: Option<usize>, channel: u16, ns: u64) -> io::Result<()> {
        let sequence = match lane {
            Some(l) => {
                let lane = &mut self.lanes[l];
                lane.sequence = lane.sequence.wrapping_add(1);
                lane.sequence
            }
            None => 0,
        };
        self.writer
            .write_to_known_channel(
                &::mcap::records::MessageHeader {
                    channel_id: channel,
                    sequence,
                    log_time: ns,
                    publish_time: ns,
                },
                self.json.as_bytes(),
            )
            .map_err(to_io)
    }

    fn put<T: serde::Serialize>(
        &mut self,
        lane: Option<usize>,
        channel: u16,
        ns: u64,
        v: &T,
    ) -> io::Result<()> {
        self.json = serde_json::to_string(v).map_err(io::Error::other)?;
        self.message(lane, channel, ns)
    }

    /// Writes one log row of vehicle `vehicle`.
    ///
    /// # Errors
    /// The writer's.
    pub fn push(&mut self, vehicle: usize, row: &[f64]) -> io::Result<()> {
        let Some(lane) = self.lanes.get(vehicle) else {
            return Ok(());
        };
        let r = lane.columns.read(row);
        let ns = micros(r.time) * 1000;
        let t = Time::from_nanos(ns);
        if self.start_ns.is_none() {
            self.start_ns = Some(ns);
            self.draw_start(t, ns)?;
        }
        let lane = &self.lanes[vehicle];
        let (frame, ch) = (lane.frame.clone(), lane.channels.transform);
        let (pose_ch, est_ch, log_ch) = (
            lane.channels.pose,
            lane.channels.estimate,
            lane.channels.log,
        );
        let pose = pose_of(&r.state.position_i, &r.state.attitude_ib);
        self.put(
            Some(vehicle),
            ch,
            ns,
            &FrameTransform {
                timestamp: t,
                parent_frame_id: WORLD,
                child_frame_id: &frame,
                translation: pose.position,
                rotation: pose.orientation,
            },
        )?;
        self.put(
            Some(vehicle),
            pose_ch,
            ns,
            &PoseInFrame {
                timestamp: t,
                frame_id: WORLD,
                pose,
            },
        )?;
        if let (Some(ch), Some(e)) = (est_ch, r.estimate.as_ref()) {
            let pose = pose_of(&e.position_i, &e.attitude_ib);
            self.put(
                Some(vehicle),
                ch,
                ns,
                &PoseInFrame {
                    timestamp: t,
                    frame_id: WORLD,
                    pose,
                },
            )?;
        }
        let mut json = std::mem::take(&mut self.json);
        json.clear();
        let mut buf = ryu::Buffer::new();
        self.lanes[vehicle].tree.write(row, &mut json, &mut buf);
        self.json = json;
        self.message(Some(vehicle), log_ch, ns)?;
        let lane = &mut self.lanes[vehicle];
        lane.flown.push(pose.position);
        match r.position_d {
            Some(p) => {
                let p = Xyz::from(p);
                match lane.desired.last_mut() {
                    Some(run) if !run.is_empty() => run.push(p),
                    _ => lane.desired.push(vec![p]),
                }
            }
            None => {
                if lane.desired.last().is_some_and(|run| !run.is_empty()) {
                    lane.desired.push(Vec::new());
                }
            }
        }
        Ok(())
    }

    /// The vehicles' bodies and the scene, at the first row.
    fn draw_start(&mut self, t: Time, ns: u64) -> io::Result<()> {
        let (lx, ly, radius) = self.geometry;
        for l in 0..self.lanes.len() {
            let (frame, ch) = (self.lanes[l].frame.clone(), self.lanes[l].channels.body);
            let body = body_entity(t, &frame, lx, ly, radius);
            self.put(
                Some(l),
                ch,
                ns,
                &SceneUpdate {
                    deletions: Vec::new(),
                    entities: vec![body],
                },
            )?;
        }
        let mut entities = Vec::new();
        for (i, o) in self.objects.iter().enumerate() {
            let mut e = SceneEntity::new(t, WORLD, &format!("object{i}"), false);
            match o {
                SceneObject::CircleCenter { position } => {
                    // The replay's robot: 1 m tall, standing at its position.
                    let c = position + Vector3::new(0.0, 0.0, 0.5);
                    e.cylinders.push(Cylinder {
                        pose: Pose::at(c.into()),
                        size: Xyz {
                            x: 0.3,
                            y: 0.3,
                            z: 1.0,
                        },
                        bottom_scale: 1.0,
                        top_scale: 1.0,
                        color: OBJECT,
                    });
                }
                SceneObject::Marker { position, label } => {
                    e.spheres.push(Primitive {
                        pose: Pose::at((*position).into()),
                        size: Xyz {
                            x: 0.1,
                            y: 0.1,
                            z: 0.1,
                        },
                        color: DESIRED,
                    });
                    e.texts.push(Text {
                        pose: Pose::at((position + Vector3::new(0.0, 0.0, 0.15)).into()),
                        billboard: true,
                        font_size: 14.0,
                        scale_invariant: true,
                        color: OBJECT,
                        text: label.clone(),
                    });
                }
            }
            entities.push(e);
        }
        let scene = self.scene;
        self.put(
            None,
            scene,
            ns,
            &SceneUpdate {
                deletions: Vec::new(),
                entities,
            },
        )
    }

    /// Writes the paths, the summary and the footer; the writer back.
    ///
    /// # Errors
    /// The writer's.
    pub fn finish(mut self) -> io::Result<W> {
        let ns = self.start_ns.unwrap_or(0);
        let t = Time::from_nanos(ns);
        for l in 0..self.lanes.len() {
            let lane = &mut self.lanes[l];
            let flown = std::mem::take(&mut lane.flown);
            let desired = std::mem::take(&mut lane.desired);
            let ch = lane.channels.path;
            let line = |points: Vec<Xyz>, color, thickness| Line {
                kind: fx::LINE_STRIP,
                pose: Pose::at(Xyz::default()),
                thickness,
                scale_invariant: false,
                points,
                color,
                colors: Vec::new(),
                indices: Vec::new(),
            };
            let mut e = SceneEntity::new(t, WORLD, "flown", false);
            e.lines.push(line(flown, FLOWN, 0.02));
            let mut d = SceneEntity::new(t, WORLD, "desired", false);
            d.lines.extend(
                desired
                    .into_iter()
                    .filter(|p| !p.is_empty())
                    .map(|p| line(p, DESIRED, 0.01)),
            );
            self.put(
                Some(l),
                ch,
                ns,
                &SceneUpdate {
                    deletions: Vec::new(),
                    entities: vec![e, d],
                },
            )?;
        }
        self.writer.finish().map_err(to_io)?;
        Ok(self.writer.into_inner())
    }
}

fn pose_of(p: &Vector3<f64>, q: &UnitQuaternion<f64>) -> Pose {
    Pose {
        position: (*p).into(),
        orientation: Quat::from(*q),
    }
}

/// The vehicle in its body frame (FLU): rotor `i` at `positions_b()[i]`.
fn body_entity(t: Time, frame: &str, lx: f64, ly: f64, radius: f64) -> SceneEntity {
    let mut e = SceneEntity::new(t, frame, "body", true);
    let reach = (lx * lx + ly * ly).sqrt();
    for angle in [ly.atan2(lx), (-ly).atan2(lx)] {
        e.cubes.push(Primitive {
            pose: Pose {
                position: Xyz::default(),
                orientation: Quat::from(UnitQuaternion::from_euler_angles(0.0, 0.0, angle)),
            },
            size: Xyz {
                x: 2.0 * reach,
                y: 0.1 * radius,
                z: 0.05 * radius,
            },
            color: GREY,
        });
    }
    e.cubes.push(Primitive {
        pose: Pose::at(Xyz::default()),
        size: Xyz {
            x: radius,
            y: radius,
            z: 0.4 * radius,
        },
        color: GREY,
    });
    for (x, y) in [(lx, ly), (-lx, ly), (-lx, -ly), (lx, -ly)] {
        e.cylinders.push(Cylinder {
            pose: Pose::at(Xyz {
                x,
                y,
                z: 0.05 * radius,
            }),
            size: Xyz {
                x: 2.0 * radius,
                y: 2.0 * radius,
                z: 0.02 * radius,
            },
            bottom_scale: 1.0,
            top_scale: 1.0,
            color: if x > 0.0 { FRONT } else { REAR },
        });
    }
    e.arrows.push(Arrow {
        pose: Pose::at(Xyz::default()),
        shaft_length: reach,
        shaft_diameter: 0.1 * radius,
        head_length: 0.4 * radius,
        head_diameter: 0.3 * radius,
        color: FRONT,
    });
    e
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(n: &[&str]) -> Vec<String> {
        n.iter().map(|s| (*s).to_owned()).collect()
    }

    #[test]
    fn columns_nest_by_their_dots_and_empty_cells_are_left_out() {
        let tree = Node::tree(&names(&["t", "x", "pid.out.x", "pid.out.y", "pid.e"]));
        let mut s = String::new();
        let mut buf = ryu::Buffer::new();
        tree.write(&[0.5, f64::NAN, 1.0, -2.0, 3.0], &mut s, &mut buf);
        assert_eq!(s, r#"{"t":0.5,"pid":{"out":{"x":1.0,"y":-2.0},"e":3.0}}"#);
        let v: serde_json::Value = serde_json::from_str(&s).unwrap();
        assert_eq!(v["pid"]["out"]["y"], -2.0);
        let schema = log_schema(&tree);
        assert_eq!(
            schema["properties"]["pid"]["properties"]["out"]["properties"]["x"]["type"],
            "number"
        );
    }

    #[test]
    fn a_name_clashing_with_a_nesting_stays_whole() {
        let tree = Node::tree(&names(&["x", "x.y"]));
        let mut s = String::new();
        tree.write(&[1.0, 2.0], &mut s, &mut ryu::Buffer::new());
        assert_eq!(s, r#"{"x":1.0,"x.y":2.0}"#);
    }
}
