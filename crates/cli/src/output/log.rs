//! `log.csv`: one row per log sample, columns named as `DESIGN.md` fixes them.
//!
//! Columns (stable; `docs/files.md` documents each):
//! `t, x, y, z, vx, vy, vz, qw, qx, qy, qz, wx, wy, wz, omega1..omega4,
//! u1..u4, x_d, y_d, z_d, yaw_d`, then every stage of the cascade:
//! `vx_d, vy_d, vz_d, ax_d, ay_d, az_d, thrust_d, roll_d, pitch_d,
//! qw_d, qx_d, qy_d, qz_d, wx_d, wy_d, wz_d, ex, ey, ez, tau_x, tau_y, tau_z,
//! omega1_d..omega4_d, saturated`; then, when the scenario has `[wind]`,
//! `wind_x, wind_y, wind_z` ([`WIND_COLUMNS`]); then, when sensors fly, the
//! estimated state the controller read: `x_est .. wz_est`
//! ([`ESTIMATE_COLUMNS`]); then the probes of a scheme (`block.port`, with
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

use quatcopter_core::sim::{Sample, Simulation};

use crate::error::CliError;

/// The column names, in order.
pub const COLUMNS: [&str; 53] = [
    "t",
    "x",
    "y",
    "z",
    "vx",
    "vy",
    "vz",
    "qw",
    "qx",
    "qy",
    "qz",
    "wx",
    "wy",
    "wz", //
    "omega1",
    "omega2",
    "omega3",
    "omega4",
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

/// The wind columns, present when the scenario has wind: the wind at the
/// vehicle held over the step, m/s, inertial.
pub const WIND_COLUMNS: [&str; 3] = ["wind_x", "wind_y", "wind_z"];

/// The columns of the estimated state, present when sensors fly
/// (`docs/files.md`).
pub const ESTIMATE_COLUMNS: [&str; 13] = [
    "x_est", "y_est", "z_est", "vx_est", "vy_est", "vz_est", "qw_est", "qx_est", "qy_est",
    "qz_est", "wx_est", "wy_est", "wz_est",
];

/// The columns of `simulation`'s log, in order: [`COLUMNS`], the
/// [`WIND_COLUMNS`] when it has wind, the [`ESTIMATE_COLUMNS`] when it has
/// sensors, its scheme's probes.
#[must_use]
pub fn columns(simulation: &Simulation) -> Vec<String> {
    let mut names: Vec<String> = COLUMNS.iter().map(|c| (*c).to_owned()).collect();
    if simulation.environment().wind().is_some() {
        names.extend(WIND_COLUMNS.iter().map(|c| (*c).to_owned()));
    }
    if simulation.sensing().is_some() {
        names.extend(ESTIMATE_COLUMNS.iter().map(|c| (*c).to_owned()));
    }
    names.extend(simulation.controller().probe_names().iter().cloned());
    names
}

/// Appends the values of one row to `out`, `None` for an empty field.
pub fn row(s: &Sample<'_>, out: &mut Vec<Option<f64>>) {
    let st = s.state;
    let c = s.control;
    let q = st.attitude_ib.quaternion();
    out.push(Some(s.time));
    out.extend(st.position_i.iter().map(|v| Some(*v)));
    out.extend(st.velocity_i.iter().map(|v| Some(*v)));
    out.extend([q.w, q.i, q.j, q.k].map(Some));
    out.extend(st.rates_b.iter().map(|v| Some(*v)));
    out.extend(st.rotor_speeds.iter().map(|v| Some(*v)));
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
        let q = e.attitude_ib.quaternion();
        out.extend(e.position_i.iter().map(|v| Some(*v)));
        out.extend(e.velocity_i.iter().map(|v| Some(*v)));
        out.extend([q.w, q.i, q.j, q.k].map(Some));
        out.extend(e.rates_b.iter().map(|v| Some(*v)));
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

/// Streams rows into `dir/.log.csv.partial`; [`LogWriter::finish`] renames it
/// to `log.csv`.
///
/// Logging stays off the simulation's hot path: [`LogWriter::write`] only
/// appends the row's values to a chunk; a writer thread formats full chunks
/// (shortest round-trip decimal, `ryu`) into a buffered file and hands the
/// emptied chunks back for reuse, so a long run allocates nothing per row.
/// Rows reach the file in order, so the bytes are the same run to run.
pub struct LogWriter {
    chunk: Chunk,
    width: usize,
    to_writer: Option<SyncSender<Chunk>>,
    spare: Receiver<Chunk>,
    thread: Option<JoinHandle<io::Result<()>>>,
    tmp: PathBuf,
    path: PathBuf,
    rows: u64,
}

impl LogWriter {
    /// A log with the `header` columns ([`columns`] of the simulation).
    pub fn create(dir: &Path, header: &[String]) -> Result<Self, CliError> {
        let tmp = super::partial_path(dir, "log.csv");
        let file = File::create(&tmp).map_err(CliError::write(&tmp))?;
        let width = header.len();
        let mut header_csv = csv::Writer::from_writer(Vec::new());
        header_csv
            .write_record(header)
            .map_err(|e| CliError::write(&tmp)(e.into()))?;
        let header = header_csv
            .into_inner()
            .map_err(|e| CliError::write(&tmp)(e.into_error()))?;
        let (to_writer, chunks) = sync_channel::<Chunk>(4);
        let (give_back, spare) = sync_channel::<Chunk>(8);
        let thread = std::thread::Builder::new()
            .name("log.csv".to_owned())
            .spawn(move || {
                let mut out = BufWriter::with_capacity(1 << 16, file);
                out.write_all(&header)?;
                for mut chunk in chunks {
                    for row in chunk.chunks(width) {
                        write_row(&mut out, row)?;
                    }
                    chunk.clear();
                    let _ = give_back.try_send(chunk);
                }
                out.flush()
            })
            .map_err(CliError::write(&tmp))?;
        Ok(Self {
            chunk: Vec::with_capacity(CHUNK_ROWS * width),
            width,
            to_writer: Some(to_writer),
            spare,
            thread: Some(thread),
            tmp,
            path: dir.join("log.csv"),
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

    /// Waits for the writer thread; its I/O error, if any.
    fn join(&mut self) -> Result<(), CliError> {
        if !self.chunk.is_empty() {
            self.hand_over();
        }
        self.to_writer = None;
        let Some(thread) = self.thread.take() else {
            return Ok(());
        };
        match thread.join() {
            Ok(result) => result.map_err(CliError::write(&self.tmp)),
            Err(_) => Err(CliError::write(&self.tmp)(io::Error::other(
                "the log writer thread panicked",
            ))),
        }
    }

    /// Flushes and renames into place; returns the path and the row count.
    pub fn finish(mut self) -> Result<(PathBuf, u64), CliError> {
        if let Err(e) = self.join() {
            let _ = std::fs::remove_file(&self.tmp);
            return Err(e);
        }
        std::fs::rename(&self.tmp, &self.path).map_err(CliError::write(&self.path))?;
        Ok((self.path.clone(), self.rows))
    }
}

/// A writer dropped without `finish` (an error elsewhere) leaves no partial file.
impl Drop for LogWriter {
    fn drop(&mut self) {
        if self.thread.is_some() {
            let _ = self.join();
            let _ = std::fs::remove_file(&self.tmp);
        }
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
