//! `log.csv`: one row per log sample.
//!
//! Columns (stable; `docs/files.md` documents each): `t` and the state row
//! (`x, y, z, vx, vy, vz, qw, qx, qy, qz, wx, wy, wz, omega1..omega4`, the
//! core's [`State::COLUMNS`], written by [`State::to_row`]), then
//! `u1..u4, x_d, y_d, z_d, yaw_d` and every stage of the cascade:
//! `vx_d, vy_d, vz_d, ax_d, ay_d, az_d, thrust_d, roll_d, pitch_d,
//! qw_d, qx_d, qy_d, qz_d, wx_d, wy_d, wz_d, ex, ey, ez, tau_x, tau_y, tau_z,
//! omega1_d..omega4_d, saturated`; then, when the scenario has `[wind]`,
//! `wind_x, wind_y, wind_z` ([`WIND_COLUMNS`]); then, when sensors fly, the
//! estimated state the controller read: `x_est .. wz_est` (the rigid body's
//! state columns with [`ESTIMATE_SUFFIX`]); then, when the vehicle has a
//! battery, `battery_v, battery_soc, battery_current` ([`BATTERY_COLUMNS`]);
//! then the probes of a scheme (`block.port`, with
//! `.x .y .z` / `.1 .. .4` / `.w .x .y .z` per component). [`columns`] lists
//! them for a simulation. A value that does not exist at that
//! instant (the desired position while an attitude schedule flies) is an
//! empty field. Numbers are written in the shortest form that reads back to
//! the same `f64`, so the file is byte-identical run to run.

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, SyncSender, sync_channel};
use std::thread::JoinHandle;

use quatcopter_core::dynamics::{State, join_columns};
use quatcopter_core::sim::{Sample, Simulation};

use crate::error::FilesError;

/// The columns after the state (`t` and [`State::COLUMNS`] come first):
/// the voltages, the reference the controller read and every stage of the
/// cascade, in order.
pub const CONTROL_COLUMNS: [&str; 35] = [
    "u1",
    "u2",
    "u3",
    "u4", //
    "x_d",
    "y_d",
    "z_d",
    "yaw_d",
    "vx_d",
    "vy_d",
    "vz_d",
    "ax_d",
    "ay_d",
    "az_d", //
    "thrust_d",
    "roll_d",
    "pitch_d",
    "qw_d",
    "qx_d",
    "qy_d",
    "qz_d",
    "wx_d",
    "wy_d",
    "wz_d", //
    "ex",
    "ey",
    "ez",
    "tau_x",
    "tau_y",
    "tau_z", //
    "omega1_d",
    "omega2_d",
    "omega3_d",
    "omega4_d",
    "saturated",
];

/// The columns every log has, in order: [`State::TIMED_COLUMNS`] (`t`,
/// the state), then the [`CONTROL_COLUMNS`].
pub const COLUMNS: [&str; 53] = join_columns(State::TIMED_COLUMNS, CONTROL_COLUMNS);

/// The wind columns, present when the scenario has wind: the wind at the
/// vehicle held over the step, m/s, inertial.
pub const WIND_COLUMNS: [&str; 3] = ["wind_x", "wind_y", "wind_z"];

/// The suffix of the estimated state's columns, present when sensors fly:
/// the rigid body's columns of the state ([`State::BODY_COLUMNS`] of
/// [`State::COLUMNS`]: `x_est` .. `wz_est`, `docs/files.md`).
pub const ESTIMATE_SUFFIX: &str = "_est";

/// The battery columns, present when the vehicle has a battery: its
/// terminal voltage (V), state of charge (0 to 1) and current (A), held
/// over the step.
pub const BATTERY_COLUMNS: [&str; 3] = ["battery_v", "battery_soc", "battery_current"];

/// The columns of `simulation`'s log, in order: [`COLUMNS`], the
/// [`WIND_COLUMNS`] when it has wind, the estimate's (`x_est` ..
/// [`ESTIMATE_SUFFIX`]) when it has sensors, the [`BATTERY_COLUMNS`] when
/// it has a battery, its scheme's probes.
#[must_use]
pub fn columns(simulation: &Simulation) -> Vec<String> {
    let mut names: Vec<String> = COLUMNS.iter().map(|c| (*c).to_owned()).collect();
    if simulation.environment().wind().is_some() {
        names.extend(WIND_COLUMNS.iter().map(|c| (*c).to_owned()));
    }
    if simulation.sensing().is_some() {
        names.extend(
            State::COLUMNS[..State::BODY_COLUMNS]
                .iter()
                .map(|c| format!("{c}{ESTIMATE_SUFFIX}")),
        );
    }
    if simulation.vehicle().battery().is_some() {
        names.extend(BATTERY_COLUMNS.iter().map(|c| (*c).to_owned()));
    }
    names.extend(simulation.controller().probe_names().iter().cloned());
    names
}

/// Appends the values of one row to `out`, `None` for an empty field.
pub fn row(s: &Sample<'_>, out: &mut Vec<Option<f64>>) {
    let c = s.control;
    out.push(Some(s.time));
    out.extend(s.state.to_row().map(Some));
    out.extend(c.voltages.iter().map(|v| Some(*v)));
    let r = s.reference;
    let (pos, vel, yaw) = (r.position().copied(), r.velocity().copied(), r.yaw());
    push3(out, pos.as_ref());
    out.push(yaw);
    push3(out, vel.as_ref());
    push3(out, c.acceleration_d.as_ref());
    out.push(Some(c.thrust_d));
    out.push(c.euler_d.map(|e| e.roll));
    out.push(c.euler_d.map(|e| e.pitch));
    let qd = c.attitude_d.quaternion();
    out.extend([qd.w, qd.i, qd.j, qd.k].map(Some));
    out.extend(c.rates_d.iter().map(|v| Some(*v)));
    out.extend(c.attitude_error.iter().map(|v| Some(*v)));
    out.extend(c.torque_d.iter().map(|v| Some(*v)));
    out.extend(c.rotor_speeds_d.iter().map(|v| Some(*v)));
    out.push(Some(if c.saturated { 1.0 } else { 0.0 }));
    if let Some(w) = &s.wind_i {
        out.extend(w.iter().map(|v| Some(*v)));
    }
    if let Some(e) = s.estimate {
        out.extend(e.to_row()[..State::BODY_COLUMNS].iter().map(|v| Some(*v)));
    }
    if let Some(b) = &s.battery {
        out.extend([Some(b.voltage), Some(b.soc), Some(b.current)]);
    }
    out.extend(s.probes.iter().map(|v| Some(*v)));
}

fn push3(out: &mut Vec<Option<f64>>, v: Option<&quatcopter_core::nalgebra::Vector3<f64>>) {
    match v {
        Some(v) => out.extend(v.iter().map(|x| Some(*x))),
        None => out.extend([None; 3]),
    }
}

/// Rows a chunk holds before it is handed to the writer thread.
const CHUNK_ROWS: usize = 256;

/// A chunk of rows, `width` values each, `None` for an empty field.
type Chunk = Vec<Option<f64>>;

/// The header line of a log with these columns (CSV-quoted where needed).
fn header_line(header: &[String]) -> io::Result<Vec<u8>> {
    let mut csv = csv::Writer::from_writer(Vec::new());
    csv.write_record(header).map_err(io::Error::from)?;
    csv.into_inner().map_err(|e| e.into_error())
}

/// Streams log rows as CSV into any writer (a file, a socket, a `Vec<u8>`).
///
/// Logging stays off the simulation's hot path: [`LogWriter::write`] only
/// appends the row's values to a chunk; a writer thread formats full chunks
/// (shortest round-trip decimal, `ryu`) into a buffered writer and hands the
/// emptied chunks back for reuse, so a long run allocates nothing per row.
/// Rows reach the writer in order, so the bytes are the same run to run.
///
/// ```
/// use quatcopter_files::log::{LogWriter, columns};
///
/// let text = quatcopter_files::builtin::get("hover").unwrap();
/// let text = text.replace("duration = 30.0", "duration = 0.05");
/// let s = quatcopter_scenario::parse(&text, "hover").unwrap();
/// let mut log = LogWriter::new(Vec::new(), &columns(s.simulation())).unwrap();
/// s.simulation().run(s.initial(), &mut |sample: &quatcopter_core::sim::Sample<'_>| log.write(sample));
/// let (bytes, rows) = log.finish().unwrap();
/// let csv = String::from_utf8(bytes).unwrap();
/// assert_eq!(rows, 6); // t = 0, 0.01, ..., 0.05
/// assert_eq!(csv.lines().count(), 1 + 6);
/// assert!(csv.starts_with("t,x,y,z,"));
/// ```
pub struct LogWriter<W: Write + Send + 'static> {
    chunk: Chunk,
    width: usize,
    to_writer: Option<SyncSender<Chunk>>,
    spare: Receiver<Chunk>,
    thread: Option<JoinHandle<io::Result<W>>>,
    rows: u64,
}

impl<W: Write + Send + 'static> LogWriter<W> {
    /// A log with the `header` columns ([`columns`] of the simulation),
    /// written to `out` (buffered here: pass the bare writer).
    ///
    /// # Errors
    /// The writer thread could not be started.
    pub fn new(out: W, header: &[String]) -> io::Result<Self> {
        let width = header.len();
        let header = header_line(header)?;
        let (to_writer, chunks) = sync_channel::<Chunk>(4);
        let (give_back, spare) = sync_channel::<Chunk>(8);
        let thread = std::thread::Builder::new()
            .name("log.csv".to_owned())
            .spawn(move || {
                let mut out = BufWriter::with_capacity(1 << 16, out);
                out.write_all(&header)?;
                for mut chunk in chunks {
                    for row in chunk.chunks(width) {
                        write_row(&mut out, row)?;
                    }
                    chunk.clear();
                    let _ = give_back.try_send(chunk);
                }
                out.into_inner().map_err(io::IntoInnerError::into_error)
            })?;
        Ok(Self {
            chunk: Vec::with_capacity(CHUNK_ROWS * width),
            width,
            to_writer: Some(to_writer),
            spare,
            thread: Some(thread),
            rows: 0,
        })
    }

    /// Appends one sample (a write error is reported by `finish`).
    pub fn write(&mut self, s: &Sample<'_>) {
        row(s, &mut self.chunk);
        debug_assert_eq!(self.chunk.len() % self.width, 0, "a row of another width");
        self.rows += 1;
        if self.chunk.len() >= CHUNK_ROWS * self.width {
            self.hand_over();
        }
    }

    /// Rows written so far.
    #[must_use]
    pub fn rows(&self) -> u64 {
        self.rows
    }

    /// Sends the current chunk to the writer thread and takes a spare one.
    fn hand_over(&mut self) {
        let next = self
            .spare
            .try_recv()
            .unwrap_or_else(|_| Vec::with_capacity(CHUNK_ROWS * self.width));
        let full = std::mem::replace(&mut self.chunk, next);
        // A failed send means the writer stopped on an I/O error, which
        // `finish` reports; the rows after it are dropped.
        if let Some(tx) = &self.to_writer
            && tx.send(full).is_err()
        {
            self.to_writer = None;
        }
    }

    /// Waits for the writer thread: the writer back, or its I/O error.
    fn join(&mut self) -> io::Result<W> {
        if !self.chunk.is_empty() {
            self.hand_over();
        }
        self.to_writer = None;
        let Some(thread) = self.thread.take() else {
            return Err(io::Error::other("the log writer was already finished"));
        };
        thread
            .join()
            .unwrap_or_else(|_| Err(io::Error::other("the log writer thread panicked")))
    }

    /// Flushes every row; returns the writer and the row count.
    ///
    /// # Errors
    /// The first I/O error of the writer.
    pub fn finish(mut self) -> io::Result<(W, u64)> {
        let out = self.join()?;
        Ok((out, self.rows))
    }
}

/// A writer dropped without `finish` waits for its thread (and drops `W`).
impl<W: Write + Send + 'static> Drop for LogWriter<W> {
    fn drop(&mut self) {
        if self.thread.is_some() {
            let _ = self.join();
        }
    }
}

/// Streams rows into a temporary file in `dir` (`.log.csv.XXXXXX.partial`);
/// [`LogFile::finish`] renames it to `log.csv`. Dropped without `finish`,
/// or on an error, it removes the temporary file.
pub struct LogFile {
    writer: Option<LogWriter<File>>,
    tmp: Option<tempfile::TempPath>,
    dir: PathBuf,
}

impl LogFile {
    /// A log with the `header` columns in `dir` (which must exist).
    ///
    /// # Errors
    /// The file could not be created; the error names `dir/log.csv`.
    pub fn create(dir: &Path, header: &[String]) -> Result<Self, FilesError> {
        let (file, tmp) = crate::atomic::temporary(dir, "log.csv")?.into_parts();
        let writer =
            LogWriter::new(file, header).map_err(FilesError::write(dir.join("log.csv")))?;
        Ok(Self {
            writer: Some(writer),
            tmp: Some(tmp),
            dir: dir.to_path_buf(),
        })
    }

    /// Appends one sample (a write error is reported by `finish`).
    pub fn write(&mut self, s: &Sample<'_>) {
        if let Some(w) = &mut self.writer {
            w.write(s);
        }
    }

    /// Flushes and renames into place; returns the path and the row count.
    ///
    /// # Errors
    /// The first I/O error; the temporary file is removed.
    pub fn finish(mut self) -> Result<(PathBuf, u64), FilesError> {
        let path = self.dir.join("log.csv");
        let (Some(writer), Some(tmp)) = (self.writer.take(), self.tmp.take()) else {
            unreachable!("finish consumes the log");
        };
        let (_, rows) = writer.finish().map_err(FilesError::write(&path))?;
        tmp.persist(&path)
            .map_err(|e| FilesError::write(&path)(e.error))?;
        Ok((path, rows))
    }
}

/// Waits for the writer thread before the temporary file is removed.
impl Drop for LogFile {
    fn drop(&mut self) {
        drop(self.writer.take());
        drop(self.tmp.take());
    }
}

/// The log's columns held in memory, one `Vec<f64>` per column, with the
/// names and values `log.csv` has, bit for bit (an empty field is `NaN`,
/// as numpy and pandas read one).
///
/// ```
/// use quatcopter_files::log::{LogColumns, LogWriter, columns};
/// use quatcopter_core::sim::Sample;
///
/// let text = quatcopter_files::builtin::get("paper-circle").unwrap();
/// let text = text.replace("duration = 60.0", "duration = 0.2");
/// let s = quatcopter_scenario::parse(&text, "paper-circle").unwrap();
/// let names = columns(s.simulation());
/// let mut kept = LogColumns::new(names.clone());
/// let mut csv = LogWriter::new(Vec::new(), &names).unwrap();
/// s.simulation().run(s.initial(), &mut |x: &Sample<'_>| { kept.push(x); csv.write(x); });
/// let text = String::from_utf8(csv.finish().unwrap().0).unwrap();
/// let second_row: Vec<&str> = text.lines().nth(2).unwrap().split(',').collect();
/// let x = kept.column("x").unwrap();
/// assert_eq!(x.len(), 21);
/// assert_eq!(second_row[1].parse::<f64>().unwrap().to_bits(), x[1].to_bits());
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct LogColumns {
    names: Vec<String>,
    values: Vec<Vec<f64>>,
    row: Vec<Option<f64>>,
}

impl LogColumns {
    /// Empty columns named `names` ([`columns`] of the simulation).
    #[must_use]
    pub fn new(names: Vec<String>) -> Self {
        let values = vec![Vec::new(); names.len()];
        Self {
            names,
            values,
            row: Vec::new(),
        }
    }

    /// Appends one sample.
    pub fn push(&mut self, s: &Sample<'_>) {
        self.row.clear();
        row(s, &mut self.row);
        debug_assert_eq!(self.row.len(), self.names.len(), "a row of another width");
        for (col, v) in self.values.iter_mut().zip(&self.row) {
            col.push(v.unwrap_or(f64::NAN));
        }
    }

    /// The column names, in order.
    #[must_use]
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The values of column `name`, one per row.
    #[must_use]
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        let i = self.names.iter().position(|n| n == name)?;
        Some(&self.values[i])
    }

    /// Rows held.
    #[must_use]
    pub fn rows(&self) -> usize {
        self.values.first().map_or(0, Vec::len)
    }

    /// `(name, values)` of every column, in order.
    #[must_use]
    pub fn into_columns(self) -> Vec<(String, Vec<f64>)> {
        self.names.into_iter().zip(self.values).collect()
    }
}

/// One CSV row: numbers need no quoting, so they are written as they are.
fn write_row(out: &mut impl Write, row: &[Option<f64>]) -> io::Result<()> {
    let mut buf = ryu::Buffer::new();
    for (i, v) in row.iter().enumerate() {
        if i > 0 {
            out.write_all(b",")?;
        }
        let field: &str = match v {
            Some(x) if x.is_finite() => buf.format_finite(*x),
            Some(x) if x.is_nan() => "NaN",
            Some(x) if *x > 0.0 => "inf",
            Some(_) => "-inf",
            None => "",
        };
        out.write_all(field.as_bytes())?;
    }
    out.write_all(b"\n")
}
