//! `log.csv`: one row per log sample, columns named as `DESIGN.md` fixes them.
//!
//! Columns (stable; `docs/files.md` documents each):
//! `t, x, y, z, vx, vy, vz, qw, qx, qy, qz, wx, wy, wz, omega1..omega4,
//! u1..u4, x_d, y_d, z_d, yaw_d`, then every stage of the cascade:
//! `vx_d, vy_d, vz_d, ax_d, ay_d, az_d, thrust_d, roll_d, pitch_d,
//! qw_d, qx_d, qy_d, qz_d, wx_d, wy_d, wz_d, ex, ey, ez, tau_x, tau_y, tau_z,
//! omega1_d..omega4_d, saturated`, and, when the scenario has `[wind]`,
//! `wind_x, wind_y, wind_z` ([`WIND_COLUMNS`]). A value that does not exist at that
//! instant (the desired position while an attitude schedule flies) is an
//! empty field. Numbers are written in the shortest form that reads back to
//! the same `f64`, so the file is byte-identical run to run.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use quatcopter_core::sim::Sample;
use quatcopter_core::trajectory::Reference;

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

/// The wind columns, last, present when the scenario has wind: the wind at
/// the vehicle held over the step, m/s, inertial.
pub const WIND_COLUMNS: [&str; 3] = ["wind_x", "wind_y", "wind_z"];

/// The values of one row, `None` for an empty field.
pub fn row(s: &Sample<'_>, out: &mut Vec<Option<f64>>) {
    out.clear();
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
    let (pos, vel, yaw) = match s.reference {
        Reference::Path(p) => (Some(p.position), Some(p.velocity), Some(p.yaw)),
        Reference::Attitude(a) => (None, None, a.euler.map(|e| e.yaw)),
    };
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
    debug_assert_eq!(out.len(), COLUMNS.len());
    if let Some(w) = &s.wind_i {
        out.extend(w.iter().map(|v| Some(*v)));
    }
}

fn push3(out: &mut Vec<Option<f64>>, v: Option<&quatcopter_core::nalgebra::Vector3<f64>>) {
    match v {
        Some(v) => out.extend(v.iter().map(|x| Some(*x))),
        None => out.extend([None; 3]),
    }
}

/// Streams rows into `dir/.log.csv.partial`; [`LogWriter::finish`] renames it
/// to `log.csv`.
pub struct LogWriter {
    writer: csv::Writer<BufWriter<File>>,
    tmp: PathBuf,
    path: PathBuf,
    values: Vec<Option<f64>>,
    error: Option<CliError>,
    rows: u64,
}

impl LogWriter {
    /// `wind`: whether the run has wind (and its rows the wind columns).
    pub fn create(dir: &Path, wind: bool) -> Result<Self, CliError> {
        let tmp = super::partial_path(dir, "log.csv");
        let file = File::create(&tmp).map_err(CliError::write(&tmp))?;
        let mut writer = csv::Writer::from_writer(BufWriter::with_capacity(1 << 16, file));
        let header = COLUMNS
            .iter()
            .chain(if wind { &WIND_COLUMNS[..] } else { &[] });
        writer
            .write_record(header)
            .map_err(|e| CliError::write(&tmp)(e.into()))?;
        Ok(Self {
            writer,
            tmp,
            path: dir.join("log.csv"),
            values: Vec::with_capacity(64),
            error: None,
            rows: 0,
        })
    }

    /// Appends one sample (errors are kept and reported by `finish`).
    pub fn write(&mut self, s: &Sample<'_>) {
        if self.error.is_some() {
            return;
        }
        row(s, &mut self.values);
        let mut buf = ryu::Buffer::new();
        let mut result = Ok(());
        for v in &self.values {
            let field: &str = match v {
                Some(x) if x.is_finite() => buf.format_finite(*x),
                Some(x) if x.is_nan() => "NaN",
                Some(x) if *x > 0.0 => "inf",
                Some(_) => "-inf",
                None => "",
            };
            result = self.writer.write_field(field);
            if result.is_err() {
                break;
            }
        }
        let result = result.and_then(|()| self.writer.write_record(None::<&[u8]>));
        match result {
            Ok(()) => self.rows += 1,
            Err(e) => self.error = Some(CliError::write(&self.tmp)(e.into())),
        }
    }

    /// Flushes and renames into place; returns the path and the row count.
    pub fn finish(self) -> Result<(PathBuf, u64), CliError> {
        if let Some(e) = self.error {
            let _ = std::fs::remove_file(&self.tmp);
            return Err(e);
        }
        let mut inner = self
            .writer
            .into_inner()
            .map_err(|e| CliError::write(&self.tmp)(e.into_error()))?;
        inner.flush().map_err(CliError::write(&self.tmp))?;
        drop(inner);
        std::fs::rename(&self.tmp, &self.path).map_err(CliError::write(&self.path))?;
        Ok((self.path, self.rows))
    }
}
