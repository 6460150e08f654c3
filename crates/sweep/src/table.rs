//! The table, `sweep.csv`: a header and one line per run's [`Row`].

use core::fmt::Write as _;

use crate::plan::Plan;
use crate::run::Row;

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
