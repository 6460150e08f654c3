//! # quatcopter-replay
//!
//! Turns a flown run into **one self-contained `replay.html`**: a 3-D scene
//! (metric ground grid, X-frame vehicle with spinning rotor discs, body
//! axes, flown and desired paths, scene objects, wind arrow, numbered ghost
//! snapshots), playback controls and a state readout. The page needs no
//! network: the renderer (`web/replay.js`, canvas 2-D with a perspective
//! camera), its stylesheet and the template are the crate's own files,
//! embedded at build time with `include_str!`, and the log is embedded as
//! base64 binary columns (see [`encode`] for the layout and precision).
//!
//! Conventions follow the project's design notes: inertial frame z up,
//! quaternion `(qw, qx, qy, qz)` (Hamilton) rotating body vectors into the
//! inertial frame, rotor 1 at `(+lx, +ly)`, 2 at `(-lx, +ly)`,
//! 3 at `(-lx, -ly)`, 4 at `(+lx, -ly)`; rotors 1 and 3 spin
//! counter-clockwise seen from above (+z), 2 and 4 clockwise.
//!
//! ```
//! use quatcopter_replay::{render_html, Replay, SceneObject, VehicleGeometry};
//!
//! let n = 11;
//! let time: Vec<f64> = (0..n).map(|i| i as f64 * 0.1).collect();
//! let replay = Replay {
//!     title: "hover".into(),
//!     position: vec![[0.0, 0.0, 1.0]; n],
//!     attitude: vec![[1.0, 0.0, 0.0, 0.0]; n],
//!     rotor_speeds: vec![[452.0; 4]; n],
//!     desired_position: vec![Some([0.0, 0.0, 1.0]); n],
//!     wind: None,
//!     vehicle: VehicleGeometry { arm: [0.15, 0.15], rotor_radius: 0.1 },
//!     objects: vec![SceneObject::Robot { position: [1.0, 0.0, 0.0], height: 0.5 }],
//!     ghost_times: vec![0.0, 0.5, 1.0],
//!     time,
//! };
//! let html = render_html(&replay).unwrap();
//! assert!(html.starts_with("<!DOCTYPE html>"));
//! ```

pub mod encode;

use serde::{Deserialize, Serialize};

/// The page template (`web/replay.html`), with placeholders for the title,
/// stylesheet, script and data.
const TEMPLATE_HTML: &str = include_str!("../web/replay.html");
/// The stylesheet (`web/replay.css`).
const REPLAY_CSS: &str = include_str!("../web/replay.css");
/// The replay page's data, controls and readout (`web/replay.js`).
const REPLAY_JS: &str = include_str!("../web/replay.js");
/// The 3-D renderer (`web/renderer.js`), shared with the live page of
/// `quatcopter serve`: it defines `window.QuatcopterRenderer`.
pub const RENDERER_JS: &str = include_str!("../web/renderer.js");

const PH_TITLE: &str = "@@QUATCOPTER_TITLE@@";
const PH_CSS: &str = "/*@@QUATCOPTER_CSS@@*/";
const PH_JS: &str = "/*@@QUATCOPTER_JS@@*/";
const PH_DATA: &str = "@@QUATCOPTER_DATA@@";

/// Identifies the embedded data layout; bumped on incompatible changes.
pub const DATA_FORMAT: &str = "quatcopter-replay/1";

/// Geometry of the drawn vehicle (the X-frame).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct VehicleGeometry {
    /// Rotor centre offsets `[lx, ly]` from the centre of mass, m (both > 0).
    /// Rotor 1 sits at `(+lx, +ly)`, 2 at `(-lx, +ly)`, 3 at `(-lx, -ly)`,
    /// 4 at `(+lx, -ly)` in the body frame.
    pub arm: [f64; 2],
    /// Radius of each rotor disc, m (> 0).
    pub rotor_radius: f64,
}

impl Default for VehicleGeometry {
    /// The paper preset: `arm = [0.15, 0.15]`, `rotor_radius = 0.1`.
    fn default() -> Self {
        Self {
            arm: [0.15, 0.15],
            rotor_radius: 0.1,
        }
    }
}

/// A static object drawn in the scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum SceneObject {
    /// A simple robot stand-in (a cylinder with a head), e.g. the object the
    /// paper's circle flies around. `position` is the centre of its base,
    /// inertial, m; `height` is its height, m (> 0).
    Robot {
        /// Centre of the base, inertial frame, m.
        position: [f64; 3],
        /// Height, m.
        height: f64,
    },
    /// A labelled point (drawn as a thin pole with a flag and the label).
    Marker {
        /// Marked point, inertial frame, m.
        position: [f64; 3],
        /// Text drawn next to it.
        label: String,
    },
}

/// One flown run, as the replay page needs it.
///
/// All per-frame vectors have one entry per log sample and must have the
/// same length as [`Replay::time`]; see [`Replay::validate`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Replay {
    /// Shown as the page title and heading.
    pub title: String,
    /// Sample times, s, strictly increasing.
    pub time: Vec<f64>,
    /// Vehicle position in the inertial frame, m (log columns `x, y, z`).
    pub position: Vec<[f64; 3]>,
    /// Attitude quaternion `[qw, qx, qy, qz]`, body → inertial (log columns
    /// `qw, qx, qy, qz`). Need not be exactly unit (the page normalises) but
    /// must not be zero.
    pub attitude: Vec<[f64; 4]>,
    /// Rotor speeds Ω1..Ω4, rad/s (log columns `omega1..omega4`).
    pub rotor_speeds: Vec<[f64; 4]>,
    /// Desired position, inertial, m (log columns `x_d, y_d, z_d`); `None`
    /// where the sample has none (an attitude schedule flies): the page
    /// then draws no desired path there and its readout says so.
    pub desired_position: Vec<Option<[f64; 3]>>,
    /// Wind velocity at the vehicle, inertial, m/s, if the run has wind.
    pub wind: Option<Vec<[f64; 3]>>,
    /// Vehicle geometry used for drawing.
    pub vehicle: VehicleGeometry,
    /// Static scene objects.
    pub objects: Vec<SceneObject>,
    /// Times, s, at which semi-transparent numbered "ghost" copies of the
    /// vehicle are drawn (numbered 1.. in increasing time order). Each must
    /// lie within `[time[0], time[last]]`.
    pub ghost_times: Vec<f64>,
}

/// Why a [`Replay`] cannot be rendered.
///
/// Rows are 0-based sample indices (row 0 is the first data row of
/// `log.csv`, i.e. its line 2). Column names are those of `log.csv`
/// (`t, x, y, z, qw, qx, qy, qz, omega1..omega4, x_d, y_d, z_d`), plus
/// `wind_x, wind_y, wind_z` for the wind.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ReplayError {
    /// There are no samples.
    #[error("replay has no samples (column `t` is empty)")]
    Empty,
    /// A per-frame column has a different length than `t`.
    #[error("column `{column}` has {found} rows, but `t` has {expected}")]
    LengthMismatch {
        /// Column group name (`position`, `attitude`, ...).
        column: &'static str,
        /// Length of `t`.
        expected: usize,
        /// Length of the offending column.
        found: usize,
    },
    /// A value is NaN or infinite.
    #[error("non-finite value {value} in column `{column}` at row {row}")]
    NonFinite {
        /// Column name, as in `log.csv`.
        column: String,
        /// 0-based sample index.
        row: usize,
        /// The offending value.
        value: f64,
    },
    /// A value is finite but too large to embed as float32.
    #[error("value {value} in column `{column}` at row {row} is out of range (|v| > 3.4e38)")]
    OutOfRange {
        /// Column name, as in `log.csv`.
        column: String,
        /// 0-based sample index.
        row: usize,
        /// The offending value.
        value: f64,
    },
    /// Time does not strictly increase.
    #[error("column `t` does not increase at row {row}: {value} after {previous}")]
    TimeNotIncreasing {
        /// 0-based sample index of the offending sample.
        row: usize,
        /// `t[row - 1]`.
        previous: f64,
        /// `t[row]`.
        value: f64,
    },
    /// An attitude quaternion is zero (cannot be normalised).
    #[error("attitude quaternion at row {row} is zero")]
    ZeroQuaternion {
        /// 0-based sample index.
        row: usize,
    },
    /// A vehicle geometry value is not finite and positive.
    #[error("vehicle geometry `{field}` must be finite and > 0, got {value}")]
    InvalidGeometry {
        /// `arm.lx`, `arm.ly` or `rotor_radius`.
        field: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A scene object has a non-finite or invalid field.
    #[error("scene object {index}: {reason}")]
    InvalidObject {
        /// Index into [`Replay::objects`].
        index: usize,
        /// What is wrong.
        reason: String,
    },
    /// A ghost time is non-finite or outside the logged time range.
    #[error("ghost time {index} ({value}) is not within the logged time range [{start}, {end}]")]
    GhostTimeOutOfRange {
        /// Index into [`Replay::ghost_times`].
        index: usize,
        /// The offending value.
        value: f64,
        /// `time[0]`.
        start: f64,
        /// `time[last]`.
        end: f64,
    },
    /// Building the embedded metadata failed (should not happen).
    #[error("could not serialise replay metadata: {0}")]
    Serialize(String),
}

/// Checks one value for finiteness and float32 range.
fn check_value(column: &str, row: usize, value: f64) -> Result<(), ReplayError> {
    if !value.is_finite() {
        return Err(ReplayError::NonFinite {
            column: column.to_string(),
            row,
            value,
        });
    }
    if value.abs() > f64::from(f32::MAX) {
        return Err(ReplayError::OutOfRange {
            column: column.to_string(),
            row,
            value,
        });
    }
    Ok(())
}

/// Checks a column group's length and every value in it.
fn check_rows<const N: usize>(
    group: &'static str,
    names: [&str; N],
    rows: &[[f64; N]],
    expected: usize,
) -> Result<(), ReplayError> {
    if rows.len() != expected {
        return Err(ReplayError::LengthMismatch {
            column: group,
            expected,
            found: rows.len(),
        });
    }
    for (row, values) in rows.iter().enumerate() {
        for (name, &value) in names.iter().zip(values) {
            check_value(name, row, value)?;
        }
    }
    Ok(())
}

impl Replay {
    /// Checks that the replay can be rendered: at least one sample; every
    /// per-frame column as long as `time`; every value finite (and within
    /// float32 range); time strictly increasing; no zero quaternion; a
    /// positive finite vehicle geometry; finite scene objects with positive
    /// robot heights; ghost times within the logged range.
    ///
    /// The first problem found is returned, naming the column and row.
    pub fn validate(&self) -> Result<(), ReplayError> {
        let n = self.time.len();
        if n == 0 {
            return Err(ReplayError::Empty);
        }
        check_rows(
            "time",
            ["t"],
            &self.time.iter().map(|&t| [t]).collect::<Vec<_>>(),
            n,
        )?;
        for row in 1..n {
            if self.time[row] <= self.time[row - 1] {
                return Err(ReplayError::TimeNotIncreasing {
                    row,
                    previous: self.time[row - 1],
                    value: self.time[row],
                });
            }
        }
        check_rows("position", ["x", "y", "z"], &self.position, n)?;
        check_rows("attitude", ["qw", "qx", "qy", "qz"], &self.attitude, n)?;
        if let Some(row) = self
            .attitude
            .iter()
            .position(|q| q.iter().all(|&c| c == 0.0))
        {
            return Err(ReplayError::ZeroQuaternion { row });
        }
        check_rows(
            "rotor_speeds",
            ["omega1", "omega2", "omega3", "omega4"],
            &self.rotor_speeds,
            n,
        )?;
        if self.desired_position.len() != n {
            return Err(ReplayError::LengthMismatch {
                column: "desired_position",
                expected: n,
                found: self.desired_position.len(),
            });
        }
        for (row, d) in self.desired_position.iter().enumerate() {
            if let Some(values) = d {
                for (name, &value) in ["x_d", "y_d", "z_d"].iter().zip(values) {
                    check_value(name, row, value)?;
                }
            }
        }
        if let Some(wind) = &self.wind {
            check_rows("wind", ["wind_x", "wind_y", "wind_z"], wind, n)?;
        }
        self.validate_scene()
    }

    /// Validates geometry, objects and ghost times.
    fn validate_scene(&self) -> Result<(), ReplayError> {
        let geometry = [
            ("arm.lx", self.vehicle.arm[0]),
            ("arm.ly", self.vehicle.arm[1]),
            ("rotor_radius", self.vehicle.rotor_radius),
        ];
        for (field, value) in geometry {
            if !(value.is_finite() && value > 0.0) {
                return Err(ReplayError::InvalidGeometry { field, value });
            }
        }
        for (index, object) in self.objects.iter().enumerate() {
            let invalid = |reason: String| ReplayError::InvalidObject { index, reason };
            let position = match object {
                SceneObject::Robot { position, height } => {
                    if !(height.is_finite() && *height > 0.0) {
                        return Err(invalid(format!(
                            "robot height must be finite and > 0, got {height}"
                        )));
                    }
                    position
                }
                SceneObject::Marker { position, .. } => position,
            };
            if let Some(v) = position.iter().find(|v| !v.is_finite()) {
                return Err(invalid(format!("position has non-finite value {v}")));
            }
        }
        let start = self.time[0];
        let end = self.time[self.time.len() - 1];
        for (index, &value) in self.ghost_times.iter().enumerate() {
            if !(value.is_finite() && value >= start && value <= end) {
                return Err(ReplayError::GhostTimeOutOfRange {
                    index,
                    value,
                    start,
                    end,
                });
            }
        }
        Ok(())
    }

    /// `count` ghost times spread evenly over the run, from the first sample
    /// to one step before the end (like the paper's numbered positions).
    /// Returns an empty vector when the replay has no samples.
    pub fn evenly_spaced_ghost_times(&self, count: usize) -> Vec<f64> {
        let (Some(&start), Some(&end)) = (self.time.first(), self.time.last()) else {
            return Vec::new();
        };
        (0..count)
            .map(|i| start + (end - start) * i as f64 / count as f64)
            .collect()
    }
}

/// Embedded data: binary columns plus small metadata (see [`encode`]).
#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
struct Payload<'a> {
    format: &'static str,
    title: &'a str,
    frame_count: usize,
    encoding: &'static str,
    columns: Columns,
    vehicle: &'a VehicleGeometry,
    objects: &'a [SceneObject],
    ghost_times: Vec<f64>,
}

/// Base64 columns; `wind` is `null` when the run has no wind data.
#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
struct Columns {
    t: String,
    position: String,
    attitude: String,
    rotor_speeds: String,
    desired_position: String,
    wind: Option<String>,
}

/// Escapes text for HTML element content and attribute values.
fn escape_html(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            _ => out.push(c),
        }
    }
    out
}

/// Serialises the payload as JSON that is safe inside a `<script>` element
/// (`<`, `>` and `&` only occur inside JSON strings, where the `\u` escapes
/// mean the same).
fn payload_json(replay: &Replay) -> Result<String, ReplayError> {
    let mut ghost_times = replay.ghost_times.clone();
    ghost_times.sort_by(f64::total_cmp);
    let payload = Payload {
        format: DATA_FORMAT,
        title: &replay.title,
        frame_count: replay.time.len(),
        encoding: "base64 little-endian; t float64, other columns float32 interleaved per frame",
        columns: Columns {
            t: encode::encode_f64(replay.time.iter().copied()),
            position: encode::encode_rows_f32(&replay.position),
            attitude: encode::encode_rows_f32(&replay.attitude),
            rotor_speeds: encode::encode_rows_f32(&replay.rotor_speeds),
            desired_position: encode::encode_rows_f32(
                &replay
                    .desired_position
                    .iter()
                    .map(|d| d.unwrap_or([f64::NAN; 3]))
                    .collect::<Vec<_>>(),
            ),
            wind: replay.wind.as_deref().map(encode::encode_rows_f32),
        },
        vehicle: &replay.vehicle,
        objects: &replay.objects,
        ghost_times,
    };
    let json =
        serde_json::to_string(&payload).map_err(|e| ReplayError::Serialize(e.to_string()))?;
    Ok(json
        .replace('<', "\\u003c")
        .replace('>', "\\u003e")
        .replace('&', "\\u0026")
        .replace('\u{2028}', "\\u2028")
        .replace('\u{2029}', "\\u2029"))
}

/// Renders the replay as one self-contained HTML page (no network access,
/// opens from disk). The output is deterministic: the same replay gives the
/// same bytes.
///
/// The page exposes `window.quatcopterReplay` for automated tests (`ready`,
/// `duration`, `frameCount`, `setTime(t)`, `getTime()`, `play()`, `pause()`,
/// `isPlaying()`, `vehiclePosition()`, `errors`) and a time slider
/// `<input type=range id="time">` in seconds.
///
/// # Errors
/// Whatever [`Replay::validate`] reports.
pub fn render_html(replay: &Replay) -> Result<String, ReplayError> {
    replay.validate()?;
    let data = payload_json(replay)?;
    let title = escape_html(if replay.title.is_empty() {
        "quatcopter replay"
    } else {
        &replay.title
    });
    // Substitute the small placeholders first and the large, user-derived
    // parts last, so that no user text is ever scanned for placeholders.
    let (head, rest) = TEMPLATE_HTML
        .split_once(PH_DATA)
        .expect("template has a data placeholder");
    let head = head.replace(PH_TITLE, &title).replace(PH_CSS, REPLAY_CSS);
    let (before_js, after_js) = rest
        .split_once(PH_JS)
        .expect("template has a script placeholder after the data");
    let mut html =
        String::with_capacity(head.len() + data.len() + RENDERER_JS.len() + REPLAY_JS.len() + 1024);
    html.push_str(&head);
    html.push_str(&data);
    html.push_str(before_js);
    html.push_str(RENDERER_JS);
    html.push('\n');
    html.push_str(REPLAY_JS);
    html.push_str(after_js);
    Ok(html)
}

#[cfg(test)]
mod tests;
