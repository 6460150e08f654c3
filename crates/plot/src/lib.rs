//! # quatcopter-plot
//!
//! Turns a run folder's `log.csv` into figures, each as a PNG (1200×800 px)
//! and an SVG of the same layout:
//!
//! | name | what |
//! |---|---|
//! | `position` | x, y, z (solid) and x_d, y_d, z_d (dashed) vs t, three panels |
//! | `tracking_error` | ‖r − r_d‖ and its components vs t (gaps where r_d is empty) |
//! | `attitude` | quaternion (and desired) vs t; rotation about each body axis, ∫ω dt |
//! | `rates` | body rates ωx, ωy, ωz (and desired, dashed) vs t |
//! | `thrust_torque` | commanded thrust (N) and torque τx, τy, τz (N·m) vs t |
//! | `rotors` | rotor speeds (and commanded, dashed) with the max-speed line; voltages with [0, 1] |
//! | `path3d` | 3-D flown and desired path with 8 numbered X-frame snapshots |
//! | `wind` | wind_x, wind_y, wind_z vs t — only when the log has wind columns |
//!
//! Colours are consistent: x red, y green, z blue; actual solid, desired
//! dashed. Columns the crate does not know are ignored. Only `t, x, y, z,
//! qw, qx, qy, qz` are required; a panel whose columns are missing says so.
//! PNG text uses the embedded Noto Sans (no system fonts); SVG text names
//! `sans-serif`. Output is deterministic: the same log gives the same bytes.
//!
//! ```no_run
//! use std::path::Path;
//! use quatcopter_plot::{Annotations, plot_all, read_log};
//!
//! let log = read_log(Path::new("runs/paper-loop/log.csv"))?;
//! let limits = Annotations { max_rotor_speed: Some(800.0), ..Annotations::default() };
//! let figures = plot_all(&log, Path::new("runs/paper-loop/plots"), &limits)?;
//! for f in &figures {
//!     println!("{}: {}", f.name, f.png.display());
//! }
//! # Ok::<(), quatcopter_plot::PlotError>(())
//! ```

mod error;
mod figures;
mod log;
mod path3d;
mod pngtext;
pub mod series;
mod sheet;
mod style;

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

pub use crate::error::PlotError;
pub use crate::log::{Log, REQUIRED_COLUMNS, read_log};
pub use crate::path3d::SNAPSHOTS;

/// What the run's `summary.json` says, for the titles: the same numbers.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Headline {
    /// `ok`, `nonfinite`, `diverged` or `crashed`.
    pub status: String,
    /// For a run that stopped early: when (s) and why.
    pub stop: Option<(f64, String)>,
    /// RMS and largest ‖r − r_d‖ over the control steps with a desired
    /// position, m.
    pub tracking: Option<(f64, f64)>,
}

/// What a figure marks besides the log: reference lines, snapshot times
/// and the run's headline figures.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Annotations {
    /// Maximum rotor speed Ω_max (rad/s), drawn as a dashed line on the
    /// rotor-speed panel. Voltages always show their [0, 1] limits.
    pub max_rotor_speed: Option<f64>,
    /// Times (s) of the numbered vehicle snapshots in `path3d` (e.g. the
    /// paper's numbered positions); `None`: [`SNAPSHOTS`] spread over the
    /// part of the run in which the vehicle moves.
    pub snapshot_times: Option<Vec<f64>>,
    /// The run's summary (`None`: titles computed from the log's rows, and
    /// said to be).
    pub headline: Option<Headline>,
}

/// One written figure.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Figure {
    /// Its name, also the files' stem (`position`, `rotors`, ...).
    pub name: &'static str,
    /// `out_dir/<name>.png`.
    pub png: PathBuf,
    /// `out_dir/<name>.svg`.
    pub svg: PathBuf,
}

/// The figures [`plot_all`] always writes, in order (`wind` follows when
/// the log has wind columns).
pub const FIGURES: [&str; 7] = [
    "position",
    "tracking_error",
    "attitude",
    "rates",
    "thrust_torque",
    "rotors",
    "path3d",
];

#[derive(Clone, Copy)]
enum Kind {
    Sheet(fn(&Log, &Annotations) -> sheet::Sheet),
    Path3d,
}

fn kinds(log: &Log) -> Vec<(&'static str, Kind)> {
    let mut v: Vec<(&'static str, Kind)> = vec![
        ("position", Kind::Sheet(|l, _| figures::position(l))),
        ("tracking_error", Kind::Sheet(figures::tracking_error)),
        ("attitude", Kind::Sheet(|l, _| figures::attitude(l))),
        ("rates", Kind::Sheet(|l, _| figures::rates(l))),
        (
            "thrust_torque",
            Kind::Sheet(|l, _| figures::thrust_torque(l)),
        ),
        ("rotors", Kind::Sheet(figures::rotors)),
        ("path3d", Kind::Path3d),
    ];
    if figures::has_wind(log) {
        v.push(("wind", Kind::Sheet(|l, _| figures::wind(l))));
    }
    v
}

/// Writes every figure of `log` into `out_dir` (created if needed) as
/// `<name>.png` and `<name>.svg`, and returns them in order.
pub fn plot_all(log: &Log, out_dir: &Path, limits: &Annotations) -> Result<Vec<Figure>, PlotError> {
    style::init_font();
    std::fs::create_dir_all(out_dir).map_err(|source| PlotError::Io {
        path: out_dir.to_path_buf(),
        source,
    })?;
    let mut out = Vec::new();
    for (name, kind) in kinds(log) {
        let png = out_dir.join(format!("{name}.png"));
        let svg = out_dir.join(format!("{name}.svg"));
        let sheet = match kind {
            Kind::Sheet(f) => Some(mark_stop(f(log, limits), limits)),
            Kind::Path3d => None,
        };
        let draw_err = |path: &Path, e: &dyn std::fmt::Display| PlotError::Draw {
            path: path.to_path_buf(),
            figure: name,
            message: e.to_string(),
        };
        let (w, h) = style::SIZE;
        let mut rgb = vec![0u8; w as usize * h as usize * 3];
        {
            let backend = BitMapBackend::with_buffer(&mut rgb, style::SIZE);
            let root = pngtext::PngBackend::new(backend).into_drawing_area();
            draw(&root, log, limits, sheet.as_ref()).map_err(|e| draw_err(&png, &e))?;
            root.present().map_err(|e| draw_err(&png, &e))?;
        }
        write_png(&png, &rgb, style::SIZE).map_err(|e| match e {
            png::EncodingError::IoError(source) => PlotError::Io {
                path: png.clone(),
                source,
            },
            other => draw_err(&png, &other),
        })?;
        let mut text = String::new();
        {
            let root = SVGBackend::with_string(&mut text, style::SIZE).into_drawing_area();
            draw(&root, log, limits, sheet.as_ref()).map_err(|e| draw_err(&svg, &e))?;
            root.present().map_err(|e| draw_err(&svg, &e))?;
        }
        std::fs::write(&svg, text).map_err(|source| PlotError::Io {
            path: svg.clone(),
            source,
        })?;
        out.push(Figure { name, png, svg });
    }
    Ok(out)
}

/// A run that stopped early says so in every title, with a red line at the
/// time it stopped.
fn mark_stop(mut sheet: sheet::Sheet, limits: &Annotations) -> sheet::Sheet {
    if let Some(h) = &limits.headline
        && let Some((t, _)) = &h.stop
    {
        sheet.title = format!(
            "{} — {} at t = {t:.2} s",
            sheet.title,
            h.status.to_uppercase()
        );
        sheet.stop = Some(*t);
    }
    sheet
}

/// The note path3d's title carries for a run that stopped early.
fn stop_note(limits: &Annotations) -> String {
    match limits
        .headline
        .as_ref()
        .and_then(|h| Some((h, h.stop.as_ref()?)))
    {
        Some((h, (t, _))) => format!(" — {} at t = {t:.2} s", h.status.to_uppercase()),
        None => String::new(),
    }
}

/// Encodes an RGB8 buffer as PNG (deterministic: same pixels, same bytes).
fn write_png(path: &Path, rgb: &[u8], (w, h): (u32, u32)) -> Result<(), png::EncodingError> {
    let file = std::io::BufWriter::new(std::fs::File::create(path)?);
    let mut enc = png::Encoder::new(file, w, h);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    let mut writer = enc.write_header()?;
    writer.write_image_data(rgb)?;
    writer.finish()
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    log: &Log,
    limits: &Annotations,
    sheet: Option<&sheet::Sheet>,
) -> sheet::DrawResult
where
    DB::ErrorType: 'static,
{
    match sheet {
        Some(s) => sheet::draw_sheet(root, s),
        None => path3d::draw(
            root,
            log,
            limits.snapshot_times.as_deref(),
            &stop_note(limits),
        ),
    }
}
