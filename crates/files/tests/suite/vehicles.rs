//! Every preset vehicle flies the built-in `hover`, `paper-circle` and
//! `waypoints` cleanly with the cascade: the bounds of `docs/vehicles.md`'s
//! "Cascade gains per preset" table on the RMS position error and the share
//! of saturated control steps.

use quatcopter_files::{builtin, fly_in_memory};
use quatcopter_scenario::vehicle::PRESETS;

/// `(scenario, RMS position error bound m, saturated share bound)`.
const BOUNDS: [(&str, f64, f64); 3] = [
    ("hover", 0.359, 0.0),
    ("paper-circle", 0.170, 0.0),
    ("waypoints", 0.0133, 0.0),
];

/// The scenario `name` flown on `preset`: `(status, rms, max error, saturated)`.
fn fly(name: &str, preset: &str) -> (String, f64, f64, f64) {
    let text = builtin::get(name).unwrap();
    let s = quatcopter_scenario::parse(text, name)
        .unwrap()
        .with(&[("vehicle.preset", preset.into())])
        .unwrap_or_else(|e| panic!("{name} on {preset}: {e}"));
    let f = fly_in_memory(&s, name);
    let sm = &f.outcome.summary;
    (
        f.outcome.status.name().to_owned(),
        sm.rms_position_error.unwrap(),
        sm.max_position_error.unwrap(),
        sm.saturated_fraction,
    )
}

fn preset_flies(preset: &str) {
    for (name, rms_bound, saturated_bound) in BOUNDS {
        let (status, rms, max, saturated) = fly(name, preset);
        println!(
            "{preset:>20} {name:>13}: {status} rms {rms:.6} m, max {max:.6} m, saturated {saturated:.4}"
        );
        assert_eq!(status, "ok", "{name} on {preset}");
        assert!(
            rms <= rms_bound,
            "{name} on {preset}: RMS {rms} m above {rms_bound} m"
        );
        assert!(
            saturated <= saturated_bound,
            "{name} on {preset}: {saturated} of the control steps saturated, above {saturated_bound}"
        );
    }
}

#[test]
fn px4_sih_quadx_flies_the_three() {
    preset_flies("px4-sih-quadx");
}

#[test]
fn crazyflie_2_1_flies_the_three() {
    preset_flies("crazyflie-2.1");
}

#[test]
fn crazyflie_brushless_flies_the_three() {
    preset_flies("crazyflie-brushless");
}

#[test]
fn x500_flies_the_three() {
    preset_flies("x500");
}

#[test]
fn hummingbird_flies_the_three() {
    preset_flies("hummingbird");
}

#[test]
fn fpv_5in_flies_the_three() {
    preset_flies("fpv-5in");
}

#[test]
fn every_preset_has_its_test() {
    let names: Vec<&str> = PRESETS.iter().map(|p| p.name).collect();
    assert_eq!(
        names,
        [
            "px4-sih-quadx",
            "crazyflie-2.1",
            "crazyflie-brushless",
            "x500",
            "hummingbird",
            "fpv-5in"
        ]
    );
}
