//! `plot_all` finishes on any finite log, however extreme its values (it
//! hung inside plotters' tick search on values near f64::MAX).

use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::Duration;

use quatcopter_plot::{Annotations, FIGURES, plot_all, read_log};

const HEADER: &str = "t,x,y,z,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz,omega1,omega2,omega3,omega4,u1,u2,u3,u4,x_d,y_d,z_d,thrust_d,tau_x,tau_y,tau_z,saturated";

fn temp_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "quatcopter-plot-extreme-{tag}-{}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A log of `rows` rows, every value but `t` and the quaternion from `value(row, column)`.
fn log_with(
    dir: &Path,
    rows: usize,
    t: impl Fn(usize) -> f64,
    value: impl Fn(usize, usize) -> f64,
) -> PathBuf {
    let width = HEADER.split(',').count();
    let mut text = format!("{HEADER}\n");
    for i in 0..rows {
        let cells: Vec<String> = (0..width)
            .map(|c| match c {
                0 => format!("{:e}", t(i)),
                7 => "1".into(),
                8..=10 => "0".into(),
                _ => format!("{:e}", value(i, c)),
            })
            .collect();
        text.push_str(&cells.join(","));
        text.push('\n');
    }
    let path = dir.join("log.csv");
    std::fs::write(&path, text).unwrap();
    path
}

/// Plots `log` with a time limit: a hang fails the test instead of the suite.
fn plots_within(log: PathBuf, out: PathBuf, limits: Annotations, what: &str) {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let log = read_log(&log).unwrap();
        let _ = tx.send(plot_all(&log, &out, &limits).map(|f| f.len()));
    });
    match rx.recv_timeout(Duration::from_secs(120)) {
        Ok(Ok(n)) => assert!(n >= FIGURES.len(), "{what}: {n} figures"),
        Ok(Err(e)) => panic!("{what}: {e}"),
        Err(_) => panic!("{what}: plot_all still drawing after 120 s"),
    }
}

#[test]
fn extreme_values_are_drawn_not_hung_on() {
    type Value = Box<dyn Fn(usize, usize) -> f64>;
    let cases: Vec<(&str, Value)> = vec![
        // A hover at 1.7e308 m: every value the same huge number.
        ("hover at 1.7e308", Box::new(|_, _| 1.7e308)),
        // f64::MAX itself, and its negation, in one column: the span overflows.
        (
            "from -MAX to MAX",
            Box::new(|i, _| if i % 2 == 0 { f64::MAX } else { -f64::MAX }),
        ),
        // Huge and tiny values side by side.
        (
            "1e-300 and 1e300",
            Box::new(|i, c| if (i + c) % 2 == 0 { 1e-300 } else { 1e300 }),
        ),
        // The smallest subnormals.
        ("subnormal", Box::new(|i, _| f64::from_bits(1 + i as u64))),
        // A huge constant plus a tiny wiggle (below its precision).
        ("1e16 + wiggle", Box::new(|i, _| 1e16 + (i % 3) as f64)),
    ];
    for (k, (what, value)) in cases.into_iter().enumerate() {
        let dir = temp_dir(&format!("case{k}"));
        let log = log_with(&dir, 50, |i| i as f64 * 0.01, value);
        let limits = Annotations {
            max_rotor_speed: Some(800.0),
            snapshot_times: None,
            ..Annotations::default()
        };
        plots_within(log, dir.join("plots"), limits, what);
        for name in FIGURES {
            let svg =
                std::fs::read_to_string(dir.join("plots").join(format!("{name}.svg"))).unwrap();
            assert!(svg.contains("</svg>"), "{what}: {name}.svg");
        }
        let _ = std::fs::remove_dir_all(dir);
    }
}

#[test]
fn extreme_times_are_drawn_not_hung_on() {
    for (k, (what, t)) in [
        (
            "t up to 1e300",
            Box::new(|i: usize| i as f64 * 1e298) as Box<dyn Fn(usize) -> f64>,
        ),
        (
            "t near MAX",
            Box::new(|i: usize| f64::MAX / 64.0 * (i + 1) as f64 / 64.0),
        ),
        ("t steps of 1e-300", Box::new(|i: usize| i as f64 * 1e-300)),
    ]
    .into_iter()
    .enumerate()
    {
        let dir = temp_dir(&format!("time{k}"));
        let log = log_with(&dir, 50, t, |i, c| (i * c) as f64);
        plots_within(log, dir.join("plots"), Annotations::default(), what);
        let _ = std::fs::remove_dir_all(dir);
    }
}
