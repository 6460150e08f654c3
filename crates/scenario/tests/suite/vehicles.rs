//! The preset vehicles: each parses, its derived figures are the ones
//! `docs/vehicles.md` derives by hand from its sources, and a scenario
//! naming one (with keys that override it, or contradict it) is read as
//! `docs/scenario.md` says.

use crate::common::{check, line_of};
use quatcopter_scenario::vehicle::{DEFAULT_PRESET, PRESETS, preset};
use quatcopter_scenario::{EXAMPLE, parse};

const G: f64 = 9.81;

fn page() -> String {
    std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../docs/vehicles.md"
    ))
    .unwrap()
}

/// `(preset, hover rotor speed, thrust-to-weight, hover command)` of the
/// page's "Derived figures" table.
fn derived() -> Vec<(String, f64, f64, f64)> {
    let page = page();
    let rows: Vec<Vec<String>> = page
        .lines()
        .skip_while(|l| !l.starts_with("| preset | hover rotor speed"))
        .skip(2)
        .take_while(|l| l.starts_with('|'))
        .map(|l| {
            l.trim()
                .trim_matches('|')
                .split('|')
                .map(|c| c.trim().trim_matches('`').to_owned())
                .collect()
        })
        .collect();
    rows.iter()
        .map(|r| {
            let n = |i: usize| r[i].parse::<f64>().unwrap_or_else(|_| panic!("{r:?}"));
            (r[0].clone(), n(1), n(2), n(3))
        })
        .collect()
}

fn close(code: f64, page: f64, what: &str) {
    // The page writes 6 significant digits.
    assert!(
        (code - page).abs() <= 1e-5 * page.abs(),
        "{what}: the code computes {code}, docs/vehicles.md says {page}"
    );
}

/// One preset's derived figures against the page's.
fn figures_of(name: &str) {
    let rows = derived();
    let (_, hover, ratio, command) = rows
        .iter()
        .find(|(n, ..)| n == name)
        .unwrap_or_else(|| panic!("{name} is not in docs/vehicles.md's table"));
    let v = preset(name).unwrap().vehicle(G).unwrap();
    close(
        v.hover_speed(G),
        *hover,
        &format!("{name} hover rotor speed"),
    );
    close(
        v.thrust_to_weight(G),
        *ratio,
        &format!("{name} thrust-to-weight"),
    );
    close(
        v.hover_command(G),
        *command,
        &format!("{name} hover command"),
    );
    // The hover command holds the hover speed: its steady thrust carries
    // the weight (the curve's, or eq. 6's Ω_idle U).
    let w = v.motor().steady_speed(*command);
    close(
        w,
        *hover,
        &format!("{name} steady speed of the hover command"),
    );
}

#[test]
fn px4_sih_quadx_figures() {
    figures_of("px4-sih-quadx");
}

#[test]
fn crazyflie_2_1_figures() {
    figures_of("crazyflie-2.1");
    // By hand from the sources (docs/vehicles.md): T(1)/T_h and the root of
    // T(u) = m g / 4 of l2f's curve, and k from Bitcraze's table.
    let a = [0.003_525_26, 0.014_373_13, 0.092_230_48];
    let th = 0.0306 * G / 4.0;
    let u = (-a[1] + (a[1] * a[1] + 4.0 * a[2] * (th - a[0])).sqrt()) / (2.0 * a[2]);
    let v = preset("crazyflie-2.1").unwrap().vehicle(G).unwrap();
    close(v.hover_command(G), u, "the root of l2f's curve");
    close(v.thrust_to_weight(G), (a[0] + a[1] + a[2]) / th, "T(1)/T_h");
    let m = v.mass();
    assert!((0.027..=0.032).contains(&m), "brushed, 27-32 g: {m} kg");
    let b = v.battery().expect("the Crazyflie's 250 mAh cell");
    assert_eq!((b.cells(), b.capacity()), (1, 900.0));
}

#[test]
fn crazyflie_brushless_figures() {
    figures_of("crazyflie-brushless");
}

#[test]
fn x500_figures() {
    figures_of("x500");
    let v = preset("x500").unwrap().vehicle(G).unwrap();
    assert_eq!(v.mass(), 2.0);
    // PX4's Gazebo motor: speed = 1000 u, up 0.0125 s, down 0.025 s.
    assert!((v.motor().steady_speed(0.6) - 600.0).abs() < 1e-9);
    assert_eq!(v.motor().rise_time_constant(), 0.0125);
    assert_eq!(v.motor().fall_time_constant(), 0.025);
}

#[test]
fn hummingbird_figures() {
    figures_of("hummingbird");
}

#[test]
fn fpv_5in_figures() {
    figures_of("fpv-5in");
    let v = preset("fpv-5in").unwrap().vehicle(G).unwrap();
    assert!(v.thrust_to_weight(G) >= 4.0, "a racer");
}

#[test]
fn every_preset_is_in_the_table_and_parses_as_a_scenario() {
    let rows = derived();
    assert_eq!(rows.len(), PRESETS.len());
    for p in PRESETS {
        assert!(rows.iter().any(|(n, ..)| n == p.name), "{}", p.name);
        assert!(
            !p.description().is_empty() && !p.source().is_empty(),
            "{}",
            p.name
        );
        // The file is a scenario's [vehicle] tables: pasted in, it flies.
        let text = format!(
            "[sim]\ndt = 0.001\nduration = 1.0\n\n{}\n[trajectory]\nkind = \"hover\"\nposition = [0.0, 0.0, 1.0]\n",
            p.text
        );
        let s = parse(&text, "pasted.toml").unwrap_or_else(|e| panic!("{}: {e}", p.name));
        let named = parse(
            &format!(
                "[sim]\ndt = 0.001\nduration = 1.0\n\n[vehicle]\npreset = \"{}\"\n\n[vehicle.battery]\n\n[trajectory]\nkind = \"hover\"\nposition = [0.0, 0.0, 1.0]\n",
                p.name
            ),
            "named.toml",
        );
        match p.vehicle(G).unwrap().battery() {
            // Pasted whole, the battery flies; by name it flies when asked.
            Some(_) => {
                assert_eq!(
                    s.simulation().vehicle(),
                    named.unwrap().simulation().vehicle(),
                    "{}",
                    p.name
                );
            }
            // A preset without a pack needs its figures.
            None => {
                let e = named.unwrap_err();
                assert_eq!(e.key.as_deref(), Some("vehicle.battery"), "{e}");
                assert!(e.message.contains("missing key `cells`"), "{e}");
            }
        }
    }
}

const PRESET: &str = r#"[sim]
dt = 0.001
duration = 1.0

[vehicle]
preset = "crazyflie-2.1"
mass = 0.032

[vehicle.motor]
rise_time_constant = 0.06

[trajectory]
kind = "hover"
position = [0.0, 0.0, 1.0]
"#;

#[test]
fn a_preset_with_keys_that_override_it() {
    let s = parse(PRESET, "cf.toml").unwrap();
    let v = s.simulation().vehicle();
    let cf = preset("crazyflie-2.1").unwrap().vehicle(G).unwrap();
    assert_eq!(v.mass(), 0.032);
    assert_eq!(v.inertia(), cf.inertia());
    assert_eq!(v.motor().rise_time_constant(), 0.06);
    assert_eq!(
        v.motor().fall_time_constant(),
        cf.motor().fall_time_constant()
    );
    assert!(v.battery().is_none(), "the preset's pack flies when asked");
    // It starts at its own hover speed.
    assert_eq!(s.initial().rotor_speeds[0], v.hover_speed(G));
    // The resolved scenario names the preset and every figure; read back it
    // is the same vehicle.
    let text = s.to_toml();
    assert!(text.contains("preset = \"crazyflie-2.1\""), "{text}");
    let again = parse(&text, "again.toml").unwrap();
    assert_eq!(again.simulation().vehicle(), v);
    // Without [vehicle] it is the default preset, the built-ins' vehicle.
    let default = EXAMPLE.replace(
        "[vehicle]\nmass = 1.0\ninertia = [0.025, 0.025, 0.030]\narm = [0.17, 0.17]\nthrust_coefficient = 5.0e-6\ndrag_coefficient = 1.0e-7\n\n[vehicle.motor]\nidle_speed = 1000.0\ntime_constant = 0.05\n",
        "",
    );
    assert!(!default.contains("[vehicle"));
    let d = parse(&default, "default.toml").unwrap();
    let e = parse(EXAMPLE, "example.toml").unwrap();
    assert_eq!(d.simulation().vehicle(), e.simulation().vehicle());
    assert_eq!(d.resolved().vehicle.preset.as_deref(), Some(DEFAULT_PRESET));
}

#[test]
fn a_bad_preset_name_lists_the_presets() {
    let bad = PRESET.replace("crazyflie-2.1\"", "crazyflie\"");
    let e = parse(&bad, "bad.toml").unwrap_err();
    check(
        &e,
        "vehicle.preset",
        line_of(&bad, "preset ="),
        "no preset vehicle named \"crazyflie\"",
    );
    for p in PRESETS {
        assert!(e.message.contains(&format!("\"{}\"", p.name)), "{e}");
    }
}

#[test]
fn a_preset_and_a_contradicting_key_is_refused_at_its_place() {
    // max_speed above the speed the preset's curve reaches at full command.
    let bad = PRESET.replace(
        "rise_time_constant = 0.06",
        "rise_time_constant = 0.06\nmax_speed = 3000.0",
    );
    let e = parse(&bad, "bad.toml").unwrap_err();
    check(
        &e,
        "vehicle.motor.max_speed",
        line_of(&bad, "max_speed"),
        "above",
    );
    // A DC motor's key on the preset's curve motor.
    let bad = PRESET.replace("rise_time_constant = 0.06", "idle_speed = 2000.0");
    let e = parse(&bad, "bad.toml").unwrap_err();
    check(
        &e,
        "vehicle.motor.idle_speed",
        line_of(&bad, "idle_speed"),
        "model = \"dc\"",
    );
    // On the paper's DC motor: a max_speed above its idle_speed.
    let bad = PRESET
        .replace("crazyflie-2.1", "px4-sih-quadx")
        .replace("mass = 0.032\n", "")
        .replace("rise_time_constant = 0.06", "max_speed = 1200.0");
    let e = parse(&bad, "bad.toml").unwrap_err();
    check(
        &e,
        "vehicle.motor.max_speed",
        line_of(&bad, "max_speed"),
        "above idle_speed 1000",
    );
    // RotorPy's Crazyflie inertia is no rigid body.
    let bad = PRESET.replace("mass = 0.032", "inertia = [1.43e-5, 1.43e-5, 2.89e-5]");
    let e = parse(&bad, "bad.toml").unwrap_err();
    check(
        &e,
        "vehicle.inertia",
        line_of(&bad, "inertia"),
        "triangle inequality",
    );
    // Another model replaces the preset's motor whole: it needs its keys.
    let bad = PRESET.replace("rise_time_constant = 0.06", "model = \"dc\"");
    let e = parse(&bad, "bad.toml").unwrap_err();
    check(
        &e,
        "vehicle.motor",
        line_of(&bad, "[vehicle.motor]"),
        "idle_speed",
    );
}

#[test]
fn a_vehicle_of_its_own_needs_every_key_and_is_told_of_the_presets() {
    let e = parse(&EXAMPLE.replace("mass = 1.0\n", ""), "bad.toml").unwrap_err();
    assert_eq!(e.key.as_deref(), Some("vehicle"));
    assert!(e.message.contains("missing key `mass`"), "{e}");
    assert!(e.message.contains("\"crazyflie-2.1\""), "{e}");
}

#[test]
fn setting_a_preset_starts_the_vehicle_from_it() {
    // The built-ins give every key of their vehicle: naming a preset in a
    // change replaces it (what Python's overrides and --vary do).
    let s = parse(EXAMPLE, "example.toml").unwrap();
    let cf = s
        .with(&[("vehicle.preset", "crazyflie-2.1".into())])
        .unwrap();
    let want = preset("crazyflie-2.1").unwrap().vehicle(G).unwrap();
    let mut got = cf.simulation().vehicle().clone();
    assert!(got.battery().is_none());
    if let Some(b) = want.battery() {
        got = got.with_battery(*b);
    }
    assert_eq!(&got, &want);
    // A figure of the preset, changed afterwards, is an override.
    let heavier = cf.with(&[("vehicle.mass", 0.034.into())]).unwrap();
    assert_eq!(heavier.simulation().vehicle().mass(), 0.034);
    assert_eq!(
        heavier.resolved().vehicle.preset.as_deref(),
        Some("crazyflie-2.1")
    );
    assert_eq!(heavier.get("vehicle.mass").unwrap().as_float(), Some(0.034));
    let e = s.with(&[("vehicle.preset", "nope".into())]).unwrap_err();
    assert_eq!(e.key.as_deref(), Some("vehicle.preset"));
    assert!(e.message.contains("\"x500\""), "{e}");
}

#[test]
fn a_battery_and_faults_are_read_and_checked() {
    let text = format!(
        "{PRESET}\n[vehicle.battery]\ninitial_soc = 0.8\n\n[[fault]]\nkind = \"thrust_loss\"\nmotor = 2\nfraction = 0.25\nat = 0.5\n\n[[fault]]\nkind = \"battery_cell\"\nat = 0.9\n"
    )
    .replace("[vehicle.motor]\nrise_time_constant = 0.06\n", "");
    let s = parse(&text, "f.toml").unwrap();
    let b = s.simulation().vehicle().battery().unwrap();
    assert_eq!(b.initial_soc(), 0.8);
    assert_eq!(s.simulation().faults().len(), 2);
    // A fault's key of another kind, a motor out of range, a cell without a pack.
    let bad = text.replace("fraction = 0.25", "fraction = 0.25\nsensor = \"gyro\"");
    let e = parse(&bad, "bad.toml").unwrap_err();
    check(
        &e,
        "fault[0].sensor",
        line_of(&bad, "sensor ="),
        "kind = \"thrust_loss\"",
    );
    let bad = text.replace("motor = 2", "motor = 5");
    let e = parse(&bad, "bad.toml").unwrap_err();
    check(
        &e,
        "fault[0].motor",
        line_of(&bad, "motor = 5"),
        "motors 1 to 4",
    );
    let bad = text.replace("[vehicle.battery]\ninitial_soc = 0.8\n", "");
    let e = parse(&bad, "bad.toml").unwrap_err();
    check(
        &e,
        "fault[1].kind",
        line_of(&bad, "kind = \"battery_cell\""),
        "no battery",
    );
    let bad = text.replace(
        "kind = \"battery_cell\"",
        "kind = \"sensor_freeze\"\nsensor = \"position\"",
    );
    let e = parse(&bad, "bad.toml").unwrap_err();
    check(
        &e,
        "fault[1].sensor",
        line_of(&bad, "sensor = \"position\""),
        "[sensors]",
    );
    let bad = text.replace("initial_soc = 0.8", "initial_soc = 1.5");
    let e = parse(&bad, "bad.toml").unwrap_err();
    check(
        &e,
        "vehicle.battery.initial_soc",
        line_of(&bad, "initial_soc"),
        "(0, 1]",
    );
}
