//! One run's row of `sweep.csv`, and the table.

use core::fmt::Write as _;

use quatcopter_core::sim::Outcome;

use crate::plan::{Draw, Plan};

/// What a run gives the table and the statistics.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Run index (0-based).
    pub run: u64,
    /// Its `sim.seed`.
    pub seed: u64,
    /// The value (or factor) drawn for each `--vary` spec.
    pub values: Vec<f64>,
    /// `ok`, `nonfinite`, `diverged`, `crashed`.
    pub status: &'static str,
    /// `‖r − r_d‖`, RMS, max and final, m (`None`: no desired position).
    pub rms_position_error: Option<f64>,
    /// m.
    pub max_position_error: Option<f64>,
    /// m.
    pub final_position_error: Option<f64>,
    /// rad.
    pub max_tilt: f64,
    /// m.
    pub min_altitude: f64,
    /// How far the run got, s.
    pub simulated_time: f64,
    /// With `[sensors]`: the estimate's RMS position error (m) and maximum
    /// attitude error (rad).
    pub estimate: Option<(f64, f64)>,
}

impl Row {
    pub(crate) fn new(draw: Draw, outcome: &Outcome) -> Self {
        let s = &outcome.summary;
        Self {
            run: draw.run,
            seed: draw.seed,
            values: draw.values,
            status: outcome.status.name(),
            rms_position_error: s.rms_position_error,
            max_position_error: s.max_position_error,
            final_position_error: s.final_position_error,
            max_tilt: s.max_tilt,
            min_altitude: s.min_altitude,
            simulated_time: s.simulated_time,
            estimate: s
                .estimation
                .map(|e| (e.rms_position_estimate_error, e.max_attitude_estimate_error)),
        }
    }

    /// Whether the run completed.
    #[must_use]
    pub fn ok(&self) -> bool {
        self.status == "ok"
    }
}

/// The header line of `sweep.csv` (with its newline).
#[must_use]
pub fn header(plan: &Plan) -> String {
    let mut out = String::from("run,seed");
    for v in plan.vary() {
        let _ = write!(out, ",{}", v.column());
    }
    out.push_str(
        ",status,rms_position_error,max_position_error,final_position_error,max_tilt,min_altitude,simulated_time",
    );
    // With sensors, the estimate's error too (absent otherwise: same bytes).
    if plan.sensing() {
        out.push_str(",rms_position_estimate_error,max_attitude_estimate_error");
    }
    out.push('\n');
    out
}

/// The line of `row` (with its newline). Numbers are the shortest text
/// that reads back to the same `f64`; a value that does not exist is empty.
#[must_use]
pub fn line(plan: &Plan, row: &Row) -> String {
    let num = |x: f64| ryu::Buffer::new().format(x).to_owned();
    let opt = |x: Option<f64>| x.map_or_else(String::new, num);
    let mut out = format!("{},{}", row.run, row.seed);
    for x in &row.values {
        let _ = write!(out, ",{}", num(*x));
    }
    let _ = write!(
        out,
        ",{},{},{},{},{},{},{}",
        row.status,
        opt(row.rms_position_error),
        opt(row.max_position_error),
        opt(row.final_position_error),
        num(row.max_tilt),
        num(row.min_altitude),
        num(row.simulated_time)
    );
    if plan.sensing() {
        let _ = write!(
            out,
            ",{},{}",
            opt(row.estimate.map(|e| e.0)),
            opt(row.estimate.map(|e| e.1))
        );
    }
    out.push('\n');
    out
}

/// `sweep.csv`: the header and one line per row, in the rows' order.
#[must_use]
pub fn csv(plan: &Plan, rows: &[Row]) -> String {
    let mut out = header(plan);
    for r in rows {
        out.push_str(&line(plan, r));
    }
    out
}
