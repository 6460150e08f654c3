//! Reads synthetic logs, checks the series the figures are made from, and
//! checks every figure file that `plot_all` writes.

use std::f64::consts::TAU;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use quatcopter_plot::series::{
    active_window, column_segments, cumulative_rotation, decimate, segments, snapshot_indices,
    tracking_error,
};
use quatcopter_plot::{Annotations, FIGURES, PlotError, plot_all, read_log};

const COLUMNS: &str = "t,x,y,z,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz,omega1,omega2,omega3,omega4,u1,u2,u3,u4,x_d,y_d,z_d,yaw_d,vx_d,vy_d,vz_d,ax_d,ay_d,az_d,thrust_d,roll_d,pitch_d,qw_d,qx_d,qy_d,qz_d,wx_d,wy_d,wz_d,ex,ey,ez,tau_x,tau_y,tau_z,omega1_d,omega2_d,omega3_d,omega4_d,saturated";

/// A fresh, unique directory under the system temp dir.
fn temp_dir(tag: &str) -> PathBuf {
    static N: AtomicUsize = AtomicUsize::new(0);
    let dir = std::env::temp_dir().join(format!(
        "quatcopter-plot-{tag}-{}-{}",
        std::process::id(),
        N.fetch_add(1, Ordering::Relaxed)
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Writes a log whose row `i` is `row(i)` (one string per column, "" = empty).
fn write_log(dir: &Path, header: &str, rows: impl Iterator<Item = Vec<String>>) -> PathBuf {
    let mut text = String::from(header);
    text.push('\n');
    for r in rows {
        text.push_str(&r.join(","));
        text.push('\n');
    }
    let path = dir.join("log.csv");
    std::fs::write(&path, text).unwrap();
    path
}

fn num(v: f64) -> String {
    format!("{v}")
}

/// One row of a log flying a circle of radius `r`, period `period`, at
/// altitude 2 m, yawing with the path; the desired position is empty
/// before `desired_from`.
fn circle_row(t: f64, r: f64, period: f64, desired_from: f64) -> Vec<String> {
    let w = TAU / period;
    let a = w * t;
    let (x, y, z) = (
        r * a.cos() + 0.05 * (3.0 * a).sin(),
        r * a.sin(),
        2.0 + 0.02 * a.sin(),
    );
    let yaw = a;
    let q = [(yaw / 2.0).cos(), 0.0, 0.0, (yaw / 2.0).sin()];
    let omega = 700.0 + 5.0 * (5.0 * a).sin();
    let mut v: Vec<f64> = vec![t, x, y, z, -r * w * a.sin(), r * w * a.cos(), 0.0];
    v.extend(q);
    v.extend([0.01 * (2.0 * a).sin(), -0.01, w]);
    v.extend([omega, omega + 3.0, omega - 2.0, omega + 1.0]);
    v.extend([0.70, 0.71, 0.69, 0.70]);
    let desired = t >= desired_from;
    let mut cells: Vec<String> = v.into_iter().map(num).collect();
    for d in [r * a.cos(), r * a.sin(), 2.0] {
        cells.push(if desired { num(d) } else { String::new() });
    }
    cells.push(num(yaw));
    for _ in 0..6 {
        cells.push(num(0.0));
    }
    cells.push(num(9.81)); // thrust_d
    cells.extend([0.0, 0.0].map(num)); // roll_d, pitch_d
    cells.extend(q.map(num)); // q_d
    cells.extend([0.0, 0.0, w].map(num)); // w_d
    cells.extend([0.001, -0.001, 0.0].map(num)); // e
    cells.extend([0.01 * a.sin(), -0.01 * a.cos(), 0.001].map(num)); // tau
    cells.extend([omega; 4].map(num)); // omega_d
    cells.push(num(if (10.0..11.0).contains(&t) { 1.0 } else { 0.0 }));
    assert_eq!(cells.len(), COLUMNS.split(',').count());
    cells
}

fn circle_log(dir: &Path, duration: f64, rate: f64, desired_from: f64) -> PathBuf {
    let n = (duration * rate).round() as usize;
    write_log(
        dir,
        COLUMNS,
        (0..=n).map(|i| circle_row(i as f64 / rate, 3.0, duration, desired_from)),
    )
}

fn png_size(bytes: &[u8]) -> (u32, u32) {
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
    assert_eq!(&bytes[12..16], b"IHDR", "first chunk is IHDR");
    let be = |o: usize| u32::from_be_bytes([bytes[o], bytes[o + 1], bytes[o + 2], bytes[o + 3]]);
    (be(16), be(20))
}

#[test]
fn series_come_from_the_log() {
    let dir = temp_dir("series");
    let path = circle_log(&dir, 4.0, 10.0, 1.0);
    let log = read_log(&path).unwrap();
    assert_eq!(log.len(), 41);
    assert_eq!(log.time()[10], 1.0);
    // Columns by name, with their values.
    let x = column_segments(&log, "x").unwrap();
    assert_eq!(x.len(), 1);
    assert_eq!(x[0].len(), 41);
    let expect = circle_row(2.0, 3.0, 4.0, 1.0);
    assert_eq!(x[0][20], (2.0, expect[1].parse().unwrap()));
    assert!(column_segments(&log, "no_such_column").is_none());
    // Desired position is empty before t = 1: one gap, then defined.
    let xd = column_segments(&log, "x_d").unwrap();
    assert_eq!(xd.len(), 1);
    assert_eq!(xd[0][0].0, 1.0);
    let e = tracking_error(&log).unwrap();
    assert!(e[..10].iter().all(Option::is_none));
    assert!(
        e[10..]
            .iter()
            .all(|v| matches!(v, Some(v) if *v >= 0.0 && *v < 0.2))
    );
    // ‖r − r_d‖ checked against the cells.
    let cell = |c: usize| -> f64 { expect[c].parse().unwrap() };
    let want = ((cell(1) - cell(22)).powi(2)
        + (cell(2) - cell(23)).powi(2)
        + (cell(3) - cell(24)).powi(2))
    .sqrt();
    assert!((e[20].unwrap() - want).abs() < 1e-12);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn cumulative_rotation_is_the_trapezoid_integral() {
    // Constant 2 rad/s over 3 s: 6 rad.
    let t: Vec<f64> = (0..=300).map(|i| i as f64 * 0.01).collect();
    let w = vec![Some(2.0); t.len()];
    let r = cumulative_rotation(&t, &w);
    assert_eq!(r[0], 0.0);
    assert!((r[300] - 6.0).abs() < 1e-9, "{}", r[300]);
    // A ramp w = t is integrated exactly by the trapezoid rule: t²/2.
    let w: Vec<Option<f64>> = t.iter().map(|&x| Some(x)).collect();
    let r = cumulative_rotation(&t, &w);
    assert!((r[300] - 4.5).abs() < 1e-9);
    // Undefined intervals add nothing.
    let w = vec![Some(1.0), None, Some(1.0), Some(1.0)];
    let r = cumulative_rotation(&[0.0, 1.0, 2.0, 3.0], &w);
    assert_eq!(r, vec![0.0, 0.0, 0.0, 1.0]);
}

#[test]
fn gaps_decimation_and_snapshots() {
    let t = [0.0, 1.0, 2.0, 3.0, 4.0];
    let v = [Some(1.0), None, Some(2.0), Some(f64::NAN), Some(3.0)];
    let s = segments(&t, &v);
    assert_eq!(
        s,
        vec![vec![(0.0, 1.0)], vec![(2.0, 2.0)], vec![(4.0, 3.0)]]
    );

    // A spike survives min/max decimation; the ends are kept.
    let seg: Vec<(f64, f64)> = (0..10_000)
        .map(|i| (i as f64, if i == 5_000 { 100.0 } else { 0.0 }))
        .collect();
    let d = decimate(&seg, 100);
    assert!(d.len() <= 202, "{}", d.len());
    assert!(d.contains(&(5_000.0, 100.0)));
    assert_eq!(d[0], seg[0]);
    assert_eq!(d[d.len() - 1], seg[seg.len() - 1]);
    assert!(d.windows(2).all(|w| w[0].0 < w[1].0));

    let t: Vec<f64> = (0..=700).map(|i| i as f64 * 0.1).collect();
    let idx = snapshot_indices(&t, (0.0, 70.0), 8);
    assert_eq!(idx, vec![0, 100, 200, 300, 400, 500, 600, 700]);
}

#[test]
fn snapshots_skip_a_long_final_hover() {
    // Moves for 10 s, then hovers still for 50 s.
    let dir = temp_dir("hover");
    let rows = (0..=600).map(|i| {
        let t = i as f64 * 0.1;
        let mut r = circle_row(t.min(10.0), 3.0, 10.0, 0.0);
        r[0] = num(t);
        if t > 10.0 {
            for c in [4, 5, 6, 11, 12, 13] {
                r[c] = num(0.0);
            }
        }
        r
    });
    let log = read_log(&write_log(&dir, COLUMNS, rows)).unwrap();
    let (a, b) = active_window(&log);
    assert_eq!(a, 0.0);
    assert!(b > 10.0 && b < 14.0, "{b}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn every_figure_is_written_valid_and_deterministic() {
    let dir = temp_dir("figures");
    let path = circle_log(&dir, 10.0, 50.0, 2.0);
    let log = read_log(&path).unwrap();
    let out = dir.join("plots");
    let limits = Annotations {
        max_rotor_speed: Some(800.0),
        ..Annotations::default()
    };
    let figs = plot_all(&log, &out, &limits).unwrap();
    let names: Vec<&str> = figs.iter().map(|f| f.name).collect();
    assert_eq!(names, FIGURES.to_vec());
    let mut first = Vec::new();
    for f in &figs {
        assert_eq!(f.png, out.join(format!("{}.png", f.name)));
        assert_eq!(f.svg, out.join(format!("{}.svg", f.name)));
        let png = std::fs::read(&f.png).unwrap();
        assert_eq!(png_size(&png), (1200, 800), "{}", f.name);
        assert!(
            png.len() > 10_000 && png.len() < 5_000_000,
            "{}: {} bytes",
            f.name,
            png.len()
        );
        let svg = std::fs::read_to_string(&f.svg).unwrap();
        assert!(
            svg.starts_with("<svg") || svg.starts_with("<?xml"),
            "{}",
            f.name
        );
        assert!(svg.trim_end().ends_with("</svg>"), "{}", f.name);
        assert!(
            svg.len() > 1_000 && svg.len() < 5_000_000,
            "{}: {} bytes",
            f.name,
            svg.len()
        );
        assert!(svg.contains("<text"), "{}: SVG has text", f.name);
        first.push((png, svg));
    }
    // Same log, same bytes.
    let out2 = dir.join("plots2");
    let figs2 = plot_all(&log, &out2, &limits).unwrap();
    for (f, (png, svg)) in figs2.iter().zip(&first) {
        assert_eq!(
            &std::fs::read(&f.png).unwrap(),
            png,
            "{} PNG differs",
            f.name
        );
        assert_eq!(
            &std::fs::read_to_string(&f.svg).unwrap(),
            svg,
            "{} SVG differs",
            f.name
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn extra_columns_are_ignored_and_wind_is_drawn() {
    let dir = temp_dir("wind");
    let header = format!("{COLUMNS},probe_a,wind_x,wind_y,wind_z");
    let rows = (0..=200).map(|i| {
        let t = i as f64 * 0.05;
        let mut r = circle_row(t, 3.0, 10.0, 0.0);
        r.extend([num(42.0), num(1.0 + 0.1 * t.sin()), num(-0.5), num(0.0)]);
        r
    });
    let log = read_log(&write_log(&dir, &header, rows)).unwrap();
    assert!(log.has("probe_a"));
    let figs = plot_all(&log, &dir.join("plots"), &Annotations::default()).unwrap();
    assert_eq!(figs.len(), FIGURES.len() + 1);
    assert_eq!(figs.last().unwrap().name, "wind");
    assert!(figs.iter().all(|f| f.png.is_file() && f.svg.is_file()));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_minimal_log_still_gives_every_figure() {
    // Only the required columns: panels say what is missing.
    let dir = temp_dir("minimal");
    let rows = (0..=20).map(|i| {
        let t = i as f64 * 0.1;
        [t, t, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0].map(num).to_vec()
    });
    let log = read_log(&write_log(&dir, "t,x,y,z,qw,qx,qy,qz", rows)).unwrap();
    let figs = plot_all(&log, &dir.join("plots"), &Annotations::default()).unwrap();
    assert_eq!(figs.len(), FIGURES.len());
    let svg = std::fs::read_to_string(&figs[1].svg).unwrap();
    assert!(svg.contains("no desired position in this log"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn errors_name_the_file_line_and_column() {
    let dir = temp_dir("errors");
    // Missing required column.
    let header = COLUMNS.replace(",qz,", ",qz_renamed,");
    let path = write_log(
        &dir,
        &header,
        (0..3).map(|i| circle_row(i as f64, 3.0, 10.0, 0.0)),
    );
    let err = read_log(&path).unwrap_err();
    assert!(
        matches!(&err, PlotError::MissingColumn { column, .. } if column == "qz"),
        "{err:?}"
    );
    let msg = err.to_string();
    assert!(msg.contains("`qz`") && msg.contains("log.csv"), "{msg}");

    // Bad number: line 3 (header is line 1), column y.
    let path = write_log(
        &dir,
        COLUMNS,
        (0..3).map(|i| {
            let mut r = circle_row(i as f64, 3.0, 10.0, 0.0);
            if i == 1 {
                r[2] = "1.2.3".into();
            }
            r
        }),
    );
    let err = read_log(&path).unwrap_err();
    let msg = err.to_string();
    assert!(
        matches!(&err, PlotError::BadNumber { line: 3, column, value, .. } if column == "y" && value == "1.2.3"),
        "{err:?}"
    );
    assert!(msg.contains("log.csv:3") && msg.contains("`y`"), "{msg}");

    // A row with too few fields.
    let mut text = format!("{COLUMNS}\n{}\n", circle_row(0.0, 3.0, 10.0, 0.0).join(","));
    let _ = writeln!(text, "0.1,1,2");
    let path = dir.join("ragged.csv");
    std::fs::write(&path, text).unwrap();
    let err = read_log(&path).unwrap_err();
    assert!(matches!(&err, PlotError::Csv { line: 3, .. }), "{err:?}");

    // Empty t.
    let path = write_log(
        &dir,
        COLUMNS,
        (0..3).map(|i| {
            let mut r = circle_row(i as f64, 3.0, 10.0, 0.0);
            if i == 2 {
                r[0] = String::new();
            }
            r
        }),
    );
    let err = read_log(&path).unwrap_err();
    assert!(
        matches!(&err, PlotError::MissingValue { line: 4, column, .. } if column == "t"),
        "{err:?}"
    );

    // Header only; no file at all.
    let path = write_log(&dir, COLUMNS, std::iter::empty());
    assert!(matches!(read_log(&path), Err(PlotError::NoRows { .. })));
    let missing = dir.join("nope.csv");
    let err = read_log(&missing).unwrap_err();
    assert!(matches!(&err, PlotError::Io { path, .. } if path == &missing));
    assert!(err.to_string().contains("nope.csv"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_sixty_second_circle_plots_with_given_snapshot_times() {
    let dir = temp_dir("circle60");
    let path = circle_log(&dir, 60.0, 100.0, 0.0);
    let start = Instant::now();
    let log = read_log(&path).unwrap();
    assert_eq!(log.len(), 6001);
    let figs = plot_all(
        &log,
        &dir.join("plots"),
        &Annotations {
            max_rotor_speed: Some(800.0),
            snapshot_times: Some(vec![0.0, 1.0, 2.0]),
            ..Annotations::default()
        },
    )
    .unwrap();
    let elapsed = start.elapsed().as_secs_f64();
    eprintln!("read + plot of a 6001-row log: {elapsed:.2} s");
    assert_eq!(figs.len(), FIGURES.len());
    std::fs::remove_dir_all(&dir).unwrap();
}
