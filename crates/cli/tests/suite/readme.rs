//! Every figure the README quotes from a run, recomputed.
//!
//! The convention: each [`Claim`] is a piece of README text with `{}` where
//! its figures stand, and a function that computes those figures from the
//! code, formatted as the README writes them. The test fails when the README
//! no longer says what the code computes. To quote a new figure, add a claim;
//! to change one, change the README and let the test show the new value.
//!
//! [`STALE`] lists the claims the README gets wrong today, with what the
//! code computes: the test checks that they are still as listed, so that
//! fixing the README (to the computed figure) moves the claim back to
//! [`CLAIMS`]. Whitespace (line breaks) is compared as single spaces.

use quatcopter_core::sim::{Outcome, Sample, Status};

/// A README fragment and the figures that fill its `{}`.
struct Claim {
    text: &'static str,
    figures: fn() -> Vec<String>,
}

/// A run of built-in `name` with `edit` applied to its text: its outcome and
/// `(t, ‖r − r_d‖, tilt)` per log row.
fn fly(name: &str, edit: impl Fn(&str) -> String) -> (Outcome, Vec<(f64, Option<f64>, f64)>) {
    let text = edit(quatcopter_files::builtin::get(name).unwrap());
    let s = quatcopter_scenario::parse(&text, name).unwrap();
    let mut rows = Vec::new();
    let out = s.simulation().run(s.initial(), &mut |x: &Sample<'_>| {
        let e = x
            .reference
            .position()
            .map(|d| (x.state.position_i - d).norm());
        let up = x.state.attitude_ib * quatcopter_core::nalgebra::Vector3::z();
        rows.push((x.time, e, up.z.clamp(-1.0, 1.0).acos()));
    });
    (out, rows)
}

fn same(t: &str) -> String {
    t.to_owned()
}

fn paper_mode(t: &str) -> String {
    t.replace(
        "attitude_error = \"geodesic\"",
        "attitude_error = \"paper\"",
    )
}

fn max_error(rows: &[(f64, Option<f64>, f64)], keep: impl Fn(f64) -> bool) -> f64 {
    rows.iter()
        .filter(|r| keep(r.0))
        .filter_map(|r| r.1)
        .fold(0.0, f64::max)
}

fn first_tilt_past_10_degrees(rows: &[(f64, Option<f64>, f64)]) -> f64 {
    rows.iter()
        .find(|r| r.2 > 10f64.to_radians())
        .map_or(f64::NAN, |r| r.0)
}

fn diverged_at(out: &Outcome) -> f64 {
    match out.status {
        Status::Diverged { time, .. } => time,
        other => panic!("not diverged: {other:?}"),
    }
}

const CLAIMS: &[Claim] = &[
    Claim {
        text: "∫ω_z dt = {} rad",
        figures: || {
            vec![format!(
                "{:.3}",
                fly("paper-circle", same).0.summary.total_rotation.z
            )]
        },
    },
    Claim {
        text: "RMS position error {} m, max {} m after the first tenth of the run",
        figures: || {
            let (out, rows) = fly("paper-circle", same);
            vec![
                format!("{:.3}", out.summary.rms_position_error.unwrap()),
                format!("{:.3}", max_error(&rows, |t| t >= 6.0)),
            ]
        },
    },
    Claim {
        text: "= 0.054 R = {} m, which the run matches",
        figures: || {
            let w = std::f64::consts::TAU / 60.0;
            let lag = w * w / ((0.2 - w * w).powi(2) + (0.75 * w).powi(2)).sqrt();
            vec![format!("{:.3}", 3.0 * lag)]
        },
    },
    // After the first tenth of the run, as the sentence on the geodesic law.
    Claim {
        text: "(max error {} m up to t = 30 s)",
        figures: || {
            vec![format!(
                "{:.3}",
                max_error(&fly("paper-circle", paper_mode).1, |t| (6.0..=30.0)
                    .contains(&t))
            )]
        },
    },
    Claim {
        text: "gust (at most {} m off, back within a millimetre by t = 10 s)",
        figures: || {
            let (out, rows) = fly("gust-rejection", same);
            let back = max_error(&rows, |t| t >= 10.0);
            assert!(back < 1e-3, "{back} m off after t = 10 s");
            vec![format!("{:.2}", out.summary.max_position_error.unwrap())]
        },
    },
    Claim {
        text: "lands at {} m/s",
        figures: || {
            vec![format!(
                "{:.2}",
                fly("takeoff-circle-land", same)
                    .0
                    .summary
                    .touchdown_speed
                    .unwrap()
            )]
        },
    },
    Claim {
        text: "(σ_u = 3 m/s; RMS error {} m with the paper's gains)",
        figures: || {
            vec![format!(
                "{:.1}",
                fly("paper-circle-turbulence", same)
                    .0
                    .summary
                    .rms_position_error
                    .unwrap()
            )]
        },
    },
    Claim {
        text: "| `paper-circle` (true state) | {} m | {} m | – |",
        figures: || {
            let s = fly("paper-circle", same).0.summary;
            vec![
                format!("{:.3}", s.rms_position_error.unwrap()),
                format!("{:.3}", s.max_position_error.unwrap()),
            ]
        },
    },
    Claim {
        text: "| `paper-circle-noisy` (sensors + EKF) | {} m | {} m | {} m, attitude {} rad |",
        figures: || {
            let s = fly("paper-circle-noisy", same).0.summary;
            let e = s.estimation.unwrap();
            vec![
                format!("{:.3}", s.rms_position_error.unwrap()),
                format!("{:.3}", s.max_position_error.unwrap()),
                format!("{:.3}", e.rms_position_estimate_error),
                format!("{:.4}", e.rms_attitude_estimate_error),
            ]
        },
    },
    Claim {
        text: "| `paper-circle-turbulence` (Dryden, W20 = 15.4 m/s, 3 m/s mean wind, drag; true state) | {} m | {} m | – |",
        figures: || {
            let s = fly("paper-circle-turbulence", same).0.summary;
            vec![
                format!("{:.3}", s.rms_position_error.unwrap()),
                format!("{:.2}", s.max_position_error.unwrap()),
            ]
        },
    },
    Claim {
        text: "| `paper-circle-turbulence-noisy` (the same wind, sensors + EKF) | {} m | {} m | {} m, attitude {} rad |",
        figures: || {
            let s = fly("paper-circle-turbulence-noisy", same).0.summary;
            let e = s.estimation.unwrap();
            vec![
                format!("{:.3}", s.rms_position_error.unwrap()),
                format!("{:.2}", s.max_position_error.unwrap()),
                format!("{:.3}", e.rms_position_estimate_error),
                format!("{:.4}", e.rms_attitude_estimate_error),
            ]
        },
    },
    Claim {
        text: "(past 10° at t = {} s, ψ_d = {} rad), the vehicle tumbles, and the run stops as `diverged` at t = {} s",
        figures: || {
            let (out, rows) = fly("paper-circle", paper_mode);
            let t = first_tilt_past_10_degrees(&rows);
            vec![
                format!("{t:.1}"),
                format!("{:.2}", std::f64::consts::TAU * t / 60.0),
                format!("{:.1}", diverged_at(&out)),
            ]
        },
    },
    Claim {
        text: "∫ω_x dt = {} rad (one full turn), through 90° and inverted (max tilt {}°) with nothing non-finite, lowest altitude {} m (start 10 m)",
        figures: || {
            let s = fly("paper-loop", same).0.summary;
            assert!(s.total_rotation.y.abs() < 1e-3 && s.total_rotation.z.abs() < 1e-3);
            vec![
                format!("{:.3}", s.total_rotation.x),
                format!("{:.1}", s.max_tilt.to_degrees()),
                format!("{:.2}", s.min_altitude),
            ]
        },
    },
    Claim {
        text: "the recovery starts {} m from its desired position, stays within 0.1 m of it from {} s later on and ends {} m from it",
        figures: || {
            let text = quatcopter_files::builtin::get("paper-loop").unwrap();
            let s = quatcopter_scenario::parse(text, "paper-loop").unwrap();
            let flight = quatcopter_files::fly_in_memory(&s, "paper-loop");
            let phases = &flight.summary.phases;
            let names: Vec<_> = phases.iter().map(|p| p.name).collect();
            assert_eq!(names, ["approach", "turn", "recovery"]);
            assert!(phases[..2].iter().all(|p| p.rms_position_error.is_none()));
            let r = &phases[2];
            vec![
                format!("{:.2}", r.initial_position_error.unwrap()),
                format!("{:.1}", r.settle_time.unwrap()),
                format!("{:.4}", r.final_position_error.unwrap()),
            ]
        },
    },
];

/// Claims the README gets wrong today: `(claim, the README's figures)`.
const STALE: &[(Claim, &[&str])] = &[];

fn readme() -> String {
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../README.md")).unwrap();
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

fn fill(text: &str, figures: &[String]) -> String {
    let mut out = String::new();
    let mut parts = text.split("{}");
    out.push_str(parts.next().unwrap_or(""));
    for (part, f) in parts.zip(figures) {
        out.push_str(f);
        out.push_str(part);
    }
    assert_eq!(text.matches("{}").count(), figures.len(), "{text}");
    out
}

#[test]
fn every_figure_the_readme_quotes_is_what_the_code_computes() {
    let readme = readme();
    let wrong: Vec<String> = CLAIMS
        .iter()
        .map(|c| fill(c.text, &(c.figures)()))
        .filter(|want| !readme.contains(want.as_str()))
        .collect();
    assert!(
        wrong.is_empty(),
        "the README should say:\n{}",
        wrong.join("\n")
    );
}

#[test]
fn the_stale_claims_are_as_listed() {
    let readme = readme();
    for (c, said) in STALE {
        let said: Vec<String> = said.iter().map(|s| (*s).to_owned()).collect();
        let computed = (c.figures)();
        assert!(
            readme.contains(&fill(c.text, &said)),
            "the README changed: if it now says {:?}, move the claim to CLAIMS",
            fill(c.text, &computed)
        );
        assert_ne!(said, computed, "no longer stale: move it to CLAIMS");
    }
}

/// The README's robustness sweep, run as the README writes it: the
/// statistics it prints are the ones the README quotes (the wall time and
/// the output folder aside). A thousand flights take about 12 s on two
/// cores, so `cargo test` leaves this out and `.ci/run` runs it:
/// `cargo test --release --test suite -- --ignored readme_sweep`.
#[test]
#[ignore = "1000 flights: .ci/run runs it with --ignored"]
fn readme_sweep_prints_the_quoted_statistics() {
    let raw =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../README.md")).unwrap();
    let command = "cargo run --release -- sweep paper-circle-turbulence-noisy --runs 1000 \\\n  \
                   --vary vehicle.mass=0.8..1.2 --vary 'vehicle.inertia*=0.8..1.2'\n```\n\n```text\n";
    let at = raw
        .find(command)
        .expect("the README shows the sweep command");
    let block = &raw[at + command.len()..];
    let quoted: Vec<&str> = block[..block.find("```").unwrap()].lines().collect();

    let out = crate::common::scratch("readme", "sweep");
    let run = crate::common::quatcopter(&[
        "sweep",
        "paper-circle-turbulence-noisy",
        "--runs",
        "1000",
        "--vary",
        "vehicle.mass=0.8..1.2",
        "--vary",
        "vehicle.inertia*=0.8..1.2",
        "--out",
        out.to_str().unwrap(),
    ]);
    crate::common::assert_ok(&run);
    let _ = std::fs::remove_dir_all(&out);
    let printed = String::from_utf8(run.stdout).unwrap();
    let printed: Vec<&str> = printed.lines().collect();
    assert_eq!(
        printed.len(),
        quoted.len(),
        "printed:\n{}",
        printed.join("\n")
    );
    // The first line without its wall time, the statistics as they are, the
    // last line up to its folder.
    let untimed = |l: &str| {
        let (name, rest) = l.split_once(" runs in ").unwrap();
        format!("{name} … {}", rest.split_once(" threads").unwrap().1)
    };
    assert_eq!(untimed(printed[0]), untimed(quoted[0]));
    let n = quoted.len();
    assert_eq!(
        printed[1..n - 1],
        quoted[1..n - 1],
        "the README should quote:\n{}",
        printed.join("\n")
    );
    let folder = |l: &str| l.split_once(" in ").unwrap().0.to_owned();
    assert_eq!(folder(printed[n - 1]), folder(quoted[n - 1]));
}
