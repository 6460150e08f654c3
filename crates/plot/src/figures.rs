//! The time-series figures: which series go into which panel.

use plotters::style::RGBColor;

use crate::Annotations;
use crate::log::Log;
use crate::series::{self, Segment, segments};
use crate::sheet::{HLine, Line, Panel, Sheet, VLine};
use crate::style;

const AXES: [&str; 3] = ["x", "y", "z"];

fn t_range(log: &Log) -> (f64, f64) {
    let t = log.time();
    (t[0], t[t.len() - 1])
}

fn col(log: &Log, name: &str) -> Vec<Segment> {
    series::column_segments(log, name).unwrap_or_default()
}

/// Pushes `name` (solid) and, if present, `name_d` (dashed) to `lines`.
fn with_desired(log: &Log, lines: &mut Vec<Line>, name: &str, label: &str, color: RGBColor) {
    if log.has(name) {
        lines.push(Line::new(label, color, false, col(log, name)));
    }
    let d = format!("{name}_d");
    if log.has(&d) {
        lines.push(Line::new(
            format!("{label} desired"),
            color,
            true,
            col(log, &d),
        ));
    }
}

fn empty_note(what: &str) -> String {
    format!("no {what} in this log")
}

pub(crate) fn title(log: &Log, what: &str) -> String {
    match run_name(log) {
        Some(run) => format!("{what} — {run}"),
        None => what.to_owned(),
    }
}

fn run_name(log: &Log) -> Option<String> {
    log.path()
        .parent()
        .and_then(|p| p.file_name())
        .map(|n| n.to_string_lossy().into_owned())
        .filter(|n| !n.is_empty())
}

pub(crate) fn position(log: &Log) -> Sheet {
    let panels = AXES
        .iter()
        .zip(style::XYZ)
        .map(|(&a, c)| {
            let mut lines = Vec::new();
            with_desired(log, &mut lines, a, a, c);
            Panel {
                y_label: format!("{a} (m)"),
                lines,
                empty_note: empty_note(a),
                ..Panel::default()
            }
        })
        .collect();
    Sheet {
        title: title(log, "Position: actual (solid) and desired (dashed)"),
        t_range: t_range(log),
        stop: None,
        panels,
    }
}

pub(crate) fn tracking_error(log: &Log, limits: &Annotations) -> Sheet {
    let t = log.time();
    let mut norm = Panel {
        y_label: "‖r − r_d‖ (m)".into(),
        empty_note: empty_note("desired position"),
        ..Panel::default()
    };
    let mut comps = Panel {
        y_label: "r − r_d (m)".into(),
        empty_note: empty_note("desired position"),
        ..Panel::default()
    };
    let mut what = "Tracking error".to_owned();
    if let Some(e) = series::tracking_error(log) {
        // The summary's figures (every control step), as summary.json has
        // them; without a summary, the log's rows (and the title says so).
        let headline = limits.headline.as_ref().and_then(|h| h.tracking);
        match (headline, series::rms_max(&e)) {
            (Some((rms, max)), _) => {
                what = format!("Tracking error (RMS {rms:.3} m, max {max:.3} m)");
            }
            (None, Some((rms, max))) => {
                what = format!("Tracking error (RMS {rms:.3} m, max {max:.3} m over the log rows)");
            }
            (None, None) => {}
        }
        norm.lines
            .push(Line::new("‖r − r_d‖", style::W, false, segments(t, &e)));
        for (a, c) in AXES.iter().zip(style::XYZ) {
            let (Some(v), Some(d)) = (log.column(a), log.column(&format!("{a}_d"))) else {
                continue;
            };
            let diff = series::difference(v, d);
            comps.lines.push(Line::new(
                format!("{a} − {a}_d"),
                c,
                false,
                segments(t, &diff),
            ));
        }
    }
    Sheet {
        title: title(log, &what),
        t_range: t_range(log),
        stop: None,
        panels: vec![norm, comps],
    }
}

pub(crate) fn attitude(log: &Log) -> Sheet {
    let t = log.time();
    let mut quat = Panel {
        y_label: "quaternion (–)".into(),
        empty_note: empty_note("attitude"),
        y_range: Some((-1.08, 1.08)),
        ..Panel::default()
    };
    for (name, c) in
        ["qw", "qx", "qy", "qz"]
            .into_iter()
            .zip([style::W, style::X, style::Y, style::Z])
    {
        with_desired(log, &mut quat.lines, name, name, c);
    }
    let flips: Vec<f64> = [["qw", "qx", "qy", "qz"], ["qw_d", "qx_d", "qy_d", "qz_d"]]
        .iter()
        .flat_map(|names| series::sign_flips(log, *names))
        .collect();
    if !flips.is_empty() {
        quat.vlines = flips
            .iter()
            .map(|&t| VLine {
                t,
                color: style::GREY,
            })
            .collect();
        quat.notes.push((
            style::GREY,
            format!("q ↔ −q (same attitude) ×{}", flips.len()),
        ));
    }
    let mut rot = Panel {
        y_label: "rotation ∫ω dt (rad)".into(),
        empty_note: empty_note("body rate (wx, wy, wz)"),
        ..Panel::default()
    };
    for (a, c) in AXES.iter().zip(style::XYZ) {
        let Some(w) = log.column(&format!("w{a}")) else {
            continue;
        };
        let cum = series::cumulative_rotation(t, w);
        let total = cum.last().copied().unwrap_or(0.0);
        let turns = total / std::f64::consts::TAU;
        let cells: Vec<Option<f64>> = cum.into_iter().map(Some).collect();
        rot.lines.push(Line::new(
            format!("about {a}: {total:.2} rad ({turns:.2} turn)"),
            c,
            false,
            segments(t, &cells),
        ));
    }
    Sheet {
        title: title(
            log,
            "Attitude: quaternion (body → inertial) and rotation about body axes",
        ),
        t_range: t_range(log),
        stop: None,
        panels: vec![quat, rot],
    }
}

pub(crate) fn rates(log: &Log) -> Sheet {
    let mut p = Panel {
        y_label: "body rate (rad/s)".into(),
        empty_note: empty_note("body rate"),
        ..Panel::default()
    };
    for (a, c) in AXES.iter().zip(style::XYZ) {
        let name = format!("w{a}");
        with_desired(log, &mut p.lines, &name, &format!("ω{a}"), c);
    }
    Sheet {
        title: title(log, "Body rates: actual (solid) and desired (dashed)"),
        t_range: t_range(log),
        stop: None,
        panels: vec![p],
    }
}

pub(crate) fn thrust_torque(log: &Log) -> Sheet {
    let mut thrust = Panel {
        y_label: "thrust (N)".into(),
        empty_note: empty_note("commanded thrust (thrust_d)"),
        ..Panel::default()
    };
    if log.has("thrust_d") {
        thrust
            .lines
            .push(Line::new("thrust_d", style::W, false, col(log, "thrust_d")));
    }
    let mut torque = Panel {
        y_label: "torque (N·m)".into(),
        empty_note: empty_note("commanded torque (tau_x..tau_z)"),
        ..Panel::default()
    };
    for (a, c) in AXES.iter().zip(style::XYZ) {
        let name = format!("tau_{a}");
        if log.has(&name) {
            torque
                .lines
                .push(Line::new(format!("τ{a}"), c, false, col(log, &name)));
        }
    }
    Sheet {
        title: title(log, "Commanded thrust and body torque"),
        t_range: t_range(log),
        stop: None,
        panels: vec![thrust, torque],
    }
}

/// Intervals where the `saturated` column is 1 (nonzero).
fn saturated_bands(log: &Log) -> Vec<(f64, f64)> {
    let Some(s) = log.column("saturated") else {
        return Vec::new();
    };
    let t = log.time();
    let mut out = Vec::new();
    let mut start: Option<f64> = None;
    for (i, v) in s.iter().enumerate() {
        let on = matches!(v, Some(x) if *x != 0.0);
        match (on, start) {
            (true, None) => start = Some(t[i]),
            (false, Some(a)) => {
                out.push((a, t[i]));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(a) = start {
        out.push((a, t[t.len() - 1]));
    }
    out
}

pub(crate) fn rotors(log: &Log, limits: &Annotations) -> Sheet {
    let bands = saturated_bands(log);
    let mut speed = Panel {
        y_label: "rotor speed (rad/s)".into(),
        empty_note: empty_note("rotor speed"),
        bands: Some(("mixer saturated".into(), bands.clone())),
        ..Panel::default()
    };
    for (i, c) in style::ROTOR.into_iter().enumerate() {
        let name = format!("omega{}", i + 1);
        with_desired(log, &mut speed.lines, &name, &format!("Ω{}", i + 1), c);
    }
    // The panel fits what was flown; the limit Ω_max is drawn when the
    // rotors come near it (within 20 %), else its label says it is above.
    if let Some(m) = limits.max_rotor_speed.filter(|m| m.is_finite()) {
        let flown = speed
            .lines
            .iter()
            .flat_map(|l| l.segments.iter().flatten())
            .fold(f64::NEG_INFINITY, |a, p| a.max(p.1));
        let near = flown >= 0.8 * m;
        speed.hlines.push(HLine {
            y: m,
            label: Some(if near {
                format!("max {m:.0} rad/s")
            } else {
                format!("max {m:.0} rad/s (above)")
            }),
            color: style::LIMIT,
            fit: near,
        });
    }
    let mut volt = Panel {
        y_label: "voltage U (normalised)".into(),
        empty_note: empty_note("motor voltage"),
        y_range: Some((-0.05, 1.05)),
        bands: Some(("mixer saturated".into(), bands)),
        ..Panel::default()
    };
    for (i, c) in style::ROTOR.into_iter().enumerate() {
        let name = format!("u{}", i + 1);
        if log.has(&name) {
            volt.lines
                .push(Line::new(format!("U{}", i + 1), c, false, col(log, &name)));
        }
    }
    volt.hlines.push(HLine {
        y: 1.0,
        label: Some("limits 0 and 1".into()),
        color: style::LIMIT,
        fit: true,
    });
    volt.hlines.push(HLine {
        y: 0.0,
        label: None,
        color: style::LIMIT,
        fit: true,
    });
    Sheet {
        title: title(
            log,
            "Rotors: speed (solid actual, dashed commanded) and motor voltage",
        ),
        t_range: t_range(log),
        stop: None,
        panels: vec![speed, volt],
    }
}

/// Wind columns, if the log has any.
pub(crate) fn has_wind(log: &Log) -> bool {
    AXES.iter().any(|a| log.has(&format!("wind_{a}")))
}

pub(crate) fn wind(log: &Log) -> Sheet {
    let mut p = Panel {
        y_label: "wind velocity (m/s)".into(),
        empty_note: empty_note("wind"),
        ..Panel::default()
    };
    for (a, c) in AXES.iter().zip(style::XYZ) {
        let name = format!("wind_{a}");
        if log.has(&name) {
            p.lines
                .push(Line::new(name.clone(), c, false, col(log, &name)));
        }
    }
    Sheet {
        title: title(log, "Wind (inertial frame)"),
        t_range: t_range(log),
        stop: None,
        panels: vec![p],
    }
}
