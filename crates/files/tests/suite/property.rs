//! Any scenario that validates either completes with a finite log or stops
//! as `nonfinite`, `diverged` or `crashed`: it never panics, and a run that
//! ends `ok` has no non-finite number in any of its files.

use std::path::PathBuf;

use proptest::prelude::*;
use quatcopter_files::{FlyOptions, fly};

/// Built-ins covering each part of the plant and controller: the preset
/// cascade on a hover, the circle and the loop, waypoints, wind and gusts,
/// the ground, sensors and the EKF, a block-diagram scheme.
const BASES: [&str; 8] = [
    "hover",
    "paper-circle",
    "paper-loop",
    "waypoints",
    "gust-rejection",
    "takeoff-circle-land",
    "paper-circle-noisy",
    "paper-circle-scheme",
];

/// A factor drawn log-uniformly from 10^lo to 10^hi.
fn factor(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo..hi).prop_map(|e: f64| 10f64.powf(e))
}

#[derive(Debug, Clone)]
struct Edit {
    base: usize,
    dt: f64,
    duration: f64,
    mass: f64,
    inertia: f64,
    thrust: f64,
    time_constant: f64,
    position_gains: (f64, f64),
    attitude_gains: (f64, f64),
    offset: [f64; 3],
    velocity: [f64; 3],
    rates: [f64; 3],
}

fn edits() -> impl Strategy<Value = Edit> {
    (
        (
            0..BASES.len(),
            prop::sample::select(vec![0.001, 0.002, 0.005, 0.01]),
        ),
        prop::sample::select(vec![0.2, 0.5, 1.0, 3.0]),
        (
            factor(-1.0, 1.0),
            factor(-1.0, 1.0),
            factor(-1.0, 1.0),
            factor(-2.0, 1.0),
        ),
        (
            factor(-3.0, 3.0),
            factor(-3.0, 3.0),
            factor(-3.0, 3.0),
            factor(-3.0, 3.0),
        ),
        prop::array::uniform3(-3.0..3.0),
        prop::array::uniform3(-3.0..3.0),
        prop::array::uniform3(-3.0..3.0),
    )
        .prop_map(
            |(
                (base, dt),
                duration,
                (mass, inertia, thrust, tc),
                (pk, pv, ak, av),
                offset,
                velocity,
                rates,
            )| Edit {
                base,
                dt,
                duration,
                mass,
                inertia,
                thrust,
                time_constant: tc,
                position_gains: (pk, pv),
                attitude_gains: (ak, av),
                offset,
                velocity,
                rates,
            },
        )
}

fn scale(table: &mut toml::Table, key: &str, by: f64) {
    match table.get_mut(key) {
        Some(toml::Value::Float(v)) => *v *= by,
        Some(toml::Value::Integer(v)) => {
            *table.get_mut(key).unwrap() = toml::Value::Float(*v as f64 * by)
        }
        Some(toml::Value::Array(a)) => {
            for v in a {
                if let toml::Value::Float(x) = v {
                    *x *= by;
                }
            }
        }
        _ => {}
    }
}

fn sub<'a>(t: &'a mut toml::Table, key: &str) -> &'a mut toml::Table {
    t.entry(key.to_owned())
        .or_insert_with(|| toml::Value::Table(toml::Table::new()))
        .as_table_mut()
        .expect("a table")
}

fn array(v: [f64; 3]) -> toml::Value {
    toml::Value::Array(v.iter().map(|x| toml::Value::Float(*x)).collect())
}

/// The base scenario with the edit applied (TOML text).
fn edited(e: &Edit) -> String {
    let text = quatcopter_files::builtin::get(BASES[e.base]).unwrap();
    let mut t: toml::Table = text.parse().unwrap();
    let sim = sub(&mut t, "sim");
    sim.insert("dt".into(), toml::Value::Float(e.dt));
    sim.insert("duration".into(), toml::Value::Float(e.duration));
    let vehicle = sub(&mut t, "vehicle");
    scale(vehicle, "mass", e.mass);
    scale(vehicle, "inertia", e.inertia);
    scale(vehicle, "thrust_coefficient", e.thrust);
    scale(sub(vehicle, "motor"), "time_constant", e.time_constant);
    let controller = sub(&mut t, "controller");
    if controller.contains_key("position_gains") {
        let g = sub(controller, "position_gains");
        scale(g, "kp", e.position_gains.0);
        scale(g, "kv", e.position_gains.1);
    }
    if controller.contains_key("attitude_gains") {
        let g = sub(controller, "attitude_gains");
        scale(g, "kp", e.attitude_gains.0);
        scale(g, "kv", e.attitude_gains.1);
    }
    let initial = sub(&mut t, "initial");
    let p = match initial.get("position").and_then(|v| v.as_array()) {
        Some(a) => {
            let at = |i: usize| a[i].as_float().unwrap_or(0.0);
            [
                at(0) + e.offset[0],
                at(1) + e.offset[1],
                at(2) + e.offset[2],
            ]
        }
        None => e.offset,
    };
    initial.insert("position".into(), array(p));
    initial.insert("velocity".into(), array(e.velocity));
    initial.insert("angular_velocity".into(), array(e.rates));
    toml::to_string(&t).unwrap()
}

fn scratch(tag: u64) -> PathBuf {
    std::env::temp_dir().join(format!("quatcopter-property-{}-{tag}", std::process::id()))
}

fn finite_cells(csv: &str) -> Result<(), String> {
    for (i, line) in csv.lines().enumerate().skip(1) {
        for field in line.split(',').filter(|f| !f.is_empty()) {
            let v: f64 = field
                .parse()
                .map_err(|_| format!("line {}: {field}", i + 1))?;
            if !v.is_finite() {
                return Err(format!("line {}: {field}", i + 1));
            }
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, max_global_rejects: 4096, ..ProptestConfig::default() })]

    #[test]
    fn a_valid_scenario_ends_finite_or_says_why(e in edits(), tag in any::<u64>()) {
        let text = edited(&e);
        let parsed = quatcopter_scenario::parse(&text, "edited.toml");
        prop_assume!(parsed.is_ok());
        let s = parsed.unwrap();
        let dir = scratch(tag);
        let flight = fly(&s, "edited.toml", "edited", &dir, &FlyOptions::default(), &mut |_| {});
        let flight = match flight {
            Ok(f) => f,
            Err(err) => {
                let _ = std::fs::remove_dir_all(&dir);
                return Err(TestCaseError::fail(format!("{err}\n{text}")));
            }
        };
        let log = std::fs::read_to_string(dir.join("log.csv")).unwrap();
        let summary = std::fs::read_to_string(dir.join("summary.json")).unwrap();
        let _ = std::fs::remove_dir_all(&dir);
        let sm = &flight.outcome.summary;
        let status = flight.outcome.status.name();
        prop_assert_eq!(status, flight.summary.status);
        if flight.outcome.status.is_ok() {
            // Status ok: every number of every file is finite.
            prop_assert!(finite_cells(&log).is_ok(), "ok with {:?}\n{}", finite_cells(&log), text);
            let numbers = [sm.max_tilt, sm.final_tilt, sm.min_altitude, sm.max_speed, sm.final_speed,
                sm.max_rotor_speed, sm.saturated_fraction, sm.simulated_time,
                sm.total_rotation.x, sm.total_rotation.y, sm.total_rotation.z];
            prop_assert!(numbers.iter().all(|v| v.is_finite()), "ok with {:?}\n{}", numbers, text);
            for v in [sm.rms_position_error, sm.max_position_error, sm.final_position_error, sm.touchdown_speed, sm.touchdown_time].into_iter().flatten() {
                prop_assert!(v.is_finite(), "ok with a non-finite statistic\n{}", text);
            }
            prop_assert!(!summary.contains("NaN") && !summary.contains("inf"));
        } else {
            prop_assert!(flight.summary.stop_reason.is_some());
            prop_assert!(summary.contains(status));
        }
    }
}
