//! The log reader `quatcopter plot` uses, on any bytes: a log or an error
//! naming the line, never a panic; the series the figures are drawn from
//! are computed from any log that reads.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use quatcopter_plot::Log;
use quatcopter_plot::series;

fuzz_target!(|data: &[u8]| {
    let Ok(log) = Log::from_reader(data, Path::new("fuzz/log.csv")) else {
        return;
    };
    let _ = series::tracking_error(&log);
    let _ = series::active_window(&log);
    for name in ["x", "wx", "omega1", "saturated"] {
        if let Some(c) = log.column(name) {
            let _ = series::cumulative_rotation(log.time(), c);
            let _ = series::rms_max(c);
            let segs = series::segments(log.time(), c);
            for s in &segs {
                let _ = series::decimate(s, 16);
            }
        }
    }
    let _ = series::snapshot_indices(log.time(), series::active_window(&log), 8);
});
