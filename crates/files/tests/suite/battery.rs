//! The battery in a run: a long Crazyflie hover flies until its pack is
//! empty and stops as `battery_empty` at the time the documented model
//! gives by hand (docs/vehicles.md, "The Crazyflie's hover, by hand"); the
//! log and the summary report it; a sagging pack slows the paper's
//! voltage-driven motors and the cascade holds the hover against it.

use quatcopter_core::sim::Status;
use quatcopter_files::fly_in_memory;
use quatcopter_scenario::parse;

const HOVER: &str = r#"[sim]
dt = 0.001
duration = 420.0
log_rate = 10

[vehicle]
preset = "crazyflie-2.1"

[vehicle.battery]

[trajectory]
kind = "hover"
position = [0.0, 0.0, 1.0]
"#;

/// The Crazyflie's hover time by hand: a constant load `P` (the shaft power
/// `4bΩ³` at the hover speed over the efficiency, plus the avionics) drawn
/// from a cell of the documented curve through `r`, integrated from full
/// until the loaded voltage reaches the empty voltage.
fn hover_time_by_hand() -> f64 {
    let (m, g, k, b): (f64, f64, f64, f64) = (0.0306, 9.81, 2.2183e-8, 1.0348e-10);
    let (eta, avionics, r, q, empty): (f64, f64, f64, f64, f64) =
        (0.355, 0.96, 0.163, 250.0 * 3.6, 3.0);
    let curve: [f64; 11] = [
        3.00, 3.78, 3.83, 3.87, 3.89, 3.92, 3.96, 4.00, 4.04, 4.10, 4.20,
    ];
    let w = (m * g / (4.0 * k)).sqrt();
    let p = 4.0 * b * w * w * w / eta + avionics;
    let ocv = |s: f64| {
        let x = s.clamp(0.0, 1.0) * 10.0;
        let i = (x.floor() as usize).min(9);
        curve[i] + (curve[i + 1] - curve[i]) * (x - i as f64)
    };
    // ds/dt = −I(s)/Q with I = 2P/(E + √(E² − 4rP)), by small steps in s.
    let (mut s, mut t) = (1.0_f64, 0.0);
    let ds = 1e-6;
    loop {
        let e = ocv(s);
        let i = 2.0 * p / (e + (e * e - 4.0 * r * p).sqrt());
        if e - r * i < empty {
            return t;
        }
        t += q * ds / i;
        s -= ds;
    }
}

#[test]
fn a_long_hover_stops_when_the_battery_is_empty_at_the_hand_calculated_time() {
    let s = parse(HOVER, "hover.toml").unwrap();
    let f = fly_in_memory(&s, "hover");
    let want = hover_time_by_hand();
    let Status::BatteryEmpty { time, voltage, soc } = f.outcome.status else {
        panic!("{:?}", f.outcome.status);
    };
    println!("battery empty at {time} s ({voltage} V, {soc}), by hand {want} s");
    assert!((360.0..380.0).contains(&want), "{want}");
    assert!(
        (time - want).abs() < 0.01 * want,
        "empty at {time} s, by hand {want} s"
    );
    assert!(voltage < 3.0 && soc > 0.0 && soc < 0.1);
    assert_eq!(f.summary.status, "battery_empty");
    assert!(
        f.summary
            .stop_reason
            .as_deref()
            .unwrap()
            .contains("battery")
    );
    // Until the end the cascade held the hover (its commands divide the
    // sagging voltage out): within 2 cm of the point for the first 350 s.
    let z = f.columns.column("z").unwrap();
    let t = f.columns.column("t").unwrap();
    for (zi, ti) in z.iter().zip(t) {
        if *ti > 1.0 && *ti < 350.0 {
            assert!((zi - 1.0).abs() < 0.02, "z = {zi} at t = {ti}");
        }
    }
    // The log's battery columns, and the summary's totals.
    let v = f.columns.column("battery_v").unwrap();
    let soc_log = f.columns.column("battery_soc").unwrap();
    let current = f.columns.column("battery_current").unwrap();
    // A full cell (4.20 V) sags to 3.852 V under the hover's 2.13 A.
    assert!(
        (v[0] - 3.852).abs() < 1e-3 && *v.last().unwrap() < 3.0,
        "{} .. {}",
        v[0],
        v.last().unwrap()
    );
    assert!(soc_log.windows(2).all(|w| w[1] <= w[0]));
    assert!(
        current.iter().all(|i| (1.8..2.9).contains(i)),
        "hover current"
    );
    let b = f.outcome.summary.battery.unwrap();
    let drawn = (1.0 - b.battery_final_soc) * 250.0;
    assert!((b.battery_charge_used_mah - drawn).abs() < 1e-9 * 250.0);
    // Energy: about the hover power times the time (the voltage sags, the
    // power holds).
    let hover_power = 8.2153;
    assert!((b.battery_energy_used_wh * 3600.0 / time - hover_power).abs() < 0.05 * hover_power);
    // The pack is at its end: nothing left at the mean current.
    assert!(b.battery_flight_time_left.unwrap() < 5.0);
}

#[test]
fn a_sagging_pack_slows_the_papers_motors_and_the_cascade_holds_the_hover() {
    // The paper's vehicle on a 4S pack rated at 14.8 V: fresh, it gives its
    // motors more than their reference voltage, then less.
    let text = HOVER
        .replace("crazyflie-2.1", "px4-sih-quadx")
        .replace("duration = 420.0", "duration = 60.0")
        .replace(
            "[vehicle.battery]\n",
            "[vehicle.battery]\ncells = 4\ncapacity_mah = 500.0\ncell_resistance = 0.05\nmotor_efficiency = 0.7\n",
        );
    let s = parse(&text, "px4.toml").unwrap();
    let f = fly_in_memory(&s, "px4");
    assert!(f.outcome.status.is_ok(), "{:?}", f.outcome.status);
    let hover = s.simulation().vehicle().hover_speed(9.81);
    let col = |n: &str| f.columns.column(n).unwrap().to_vec();
    let (v, u1, w1, z) = (col("battery_v"), col("u1"), col("omega1"), col("z"));
    let last = v.len() - 1;
    assert!(
        v[0] - v[last] > 0.5,
        "the pack sags: {} V to {} V",
        v[0],
        v[last]
    );
    // The rotors hold the hover speed, so the commands rise as the voltage
    // falls: U V / V_ref is the hover's U = Ω_h / Ω_idle.
    for i in [10, last / 2, last] {
        assert!((w1[i] - hover).abs() < 1e-3 * hover, "Ω = {}", w1[i]);
        let seen = u1[i] * v[i] / 14.8;
        assert!((seen - hover / 1000.0).abs() < 2e-3, "U V/V_ref = {seen}");
        assert!((z[i] - 1.0).abs() < 1e-3, "z = {}", z[i]);
    }
    assert!(u1[last] > u1[10] + 0.02, "the cascade fights the sag");
}
