//! The shared airspace against known answers: a head-on pair collides at
//! the analytic time, a vehicle dropped on a box lands on it as on the
//! ground, the downwash force matches its formula, a ranger reads an
//! obstacle at a known distance and sees a vehicle crossing its ray.

use nalgebra::Vector3;
use quatcopter_core::sim::Status;
use quatcopter_scenario::airspace::Downwash;
use quatcopter_world::World;
use quatcopter_world::airspace::{Struck, downwash};

/// A 1 kg quad (the paper's), `extra` appended: the fleet, obstacles.
fn world(extra: &str) -> World {
    let text = format!(
        r#"[sim]
dt = 0.001
duration = 10.0
seed = 3

[vehicle]
mass = 1.0
inertia = [0.025, 0.025, 0.030]
arm = [0.17, 0.17]
thrust_coefficient = 5.0e-6
drag_coefficient = 1.0e-7

[vehicle.motor]
idle_speed = 1000.0
time_constant = 0.05

[trajectory]
kind = "hover"
position = [0.0, 0.0, 2.0]
{extra}"#
    );
    let scenario =
        quatcopter_scenario::parse(&text, "airspace.toml").unwrap_or_else(|e| panic!("{e}"));
    World::new("airspace", scenario)
}

/// A vehicle flown from outside, motors off and still, at `p` moving at `v`.
fn falling(name: &str, p: [f64; 3], v: [f64; 3]) -> String {
    format!(
        "[[vehicles]]\nname = \"{name}\"\npilot = \"outside\"\n\
         initial = {{ position = {p:?}, velocity = {v:?}, rotor_speeds = [0.0, 0.0, 0.0, 0.0] }}\n"
    )
}

#[test]
fn a_head_on_pair_collides_at_the_analytic_time_within_one_step() {
    // 4 m apart closing at 2 m/s; spheres of the default radius
    // 1.5·√(0.17² + 0.17²): they touch when the gap is 2r.
    let mut w = world(&format!(
        "{}{}",
        falling("a", [-2.0, 0.0, 5.0], [1.0, 0.0, 0.0]),
        falling("b", [2.0, 0.0, 5.0], [-1.0, 0.0, 0.0])
    ));
    let r = 1.5 * 0.17f64.hypot(0.17);
    let analytic = (4.0 - 2.0 * r) / 2.0;
    for _ in 0..3000 {
        if !w.tick() {
            break;
        }
    }
    let c = w.airspace().collisions();
    assert_eq!(c.len(), 2, "{c:?}");
    assert_eq!(
        (c[0].vehicle.as_str(), &c[0].struck),
        ("a", &Struck::Vehicle("b".into()))
    );
    assert_eq!(
        (c[1].vehicle.as_str(), &c[1].struck),
        ("b", &Struck::Vehicle("a".into()))
    );
    let dt = w.dt();
    println!(
        "collided at {} s, analytic {analytic} s, dt {dt} s",
        c[0].time
    );
    assert!(
        c[0].time >= analytic && c[0].time - analytic <= dt,
        "{} vs {analytic}",
        c[0].time
    );
    assert!((c[0].speed - 2.0).abs() < 1e-9, "{}", c[0].speed);
    for v in w.vehicles() {
        assert_eq!(v.run().status(), Status::Collided { time: c[0].time });
    }
    assert!((w.airspace().closest().unwrap().distance - 2.0 * r).abs() < 2.0 * dt * 2.0);
}

#[test]
fn a_vehicle_dropped_on_a_box_lands_on_it_as_on_the_ground() {
    // The box's top at 1 m; `on_box` drops 0.3 m onto it, `on_ground`
    // 0.3 m onto the plane z = 0, 5 m away: the same fall, 1 m higher.
    let mut w = world(&format!(
        "[ground]\n[[obstacles]]\nname = \"crate\"\nshape = \"box\"\nsize = [2.0, 2.0, 1.0]\nposition = [0.0, 0.0, 0.5]\n{}{}",
        falling("on_box", [0.0, 0.0, 1.3], [0.2, 0.0, 0.0]),
        falling("on_ground", [5.0, 0.0, 0.3], [0.2, 0.0, 0.0])
    ));
    let mut worst: f64 = 0.0;
    let mut touched = None;
    for k in 0..2000 {
        assert!(w.tick());
        let (a, b) = (w.state(0), w.state(1));
        worst = worst
            .max((a.position_i.z - 1.0 - b.position_i.z).abs())
            .max((a.velocity_i - b.velocity_i).norm())
            .max((a.position_i.x - (b.position_i.x - 5.0)).abs());
        if touched.is_none() && a.position_i.z == 1.0 {
            touched = Some(k);
        }
    }
    let a = w.state(0);
    println!(
        "on the box at z = {} m, v = {:?}; largest difference from the ground's fall {worst:e}",
        a.position_i.z, a.velocity_i
    );
    assert!(worst < 1e-12, "{worst}");
    assert_eq!(a.position_i.z, 1.0);
    assert_eq!(a.velocity_i, Vector3::zeros(), "friction holds it");
    // √(2 · 0.3 / g) = 0.247 s to touch down.
    let t = touched.unwrap() as f64 * w.dt();
    assert!((t - (0.6f64 / 9.81).sqrt()).abs() < 2e-3, "{t}");
    assert!(w.airspace().collisions().is_empty());
    assert!(w.vehicles().iter().all(|v| v.run().status().is_ok()));
}

#[test]
fn the_downwash_on_a_vehicle_under_another_matches_the_formula_at_three_separations() {
    let model = Downwash {
        coefficients: Downwash::CRAZYFLIE_COEFFICIENTS,
        prop_radius: Downwash::CRAZYFLIE_PROP_RADIUS,
        max_distance: 10.0,
    };
    for (dz, dxy) in [(0.3, 0.0), (1.0, 0.05), (2.0, 0.2)] {
        // Both fall freely; only the lower one feels a wake.
        let mut w = world(&format!(
            "[downwash]\n[contact]\nradius = 0.1\n{}{}",
            falling("below", [0.0, 0.0, 5.0], [0.0; 3]),
            falling("above", [dxy, 0.0, 5.0 + dz], [0.0; 3])
        ));
        assert!(w.tick());
        let dt = w.dt();
        let measured = 1.0 * (w.state(0).velocity_i.z - w.state(1).velocity_i.z) / dt;
        let [k1, k2, k3] = Downwash::CRAZYFLIE_COEFFICIENTS;
        let r = Downwash::CRAZYFLIE_PROP_RADIUS;
        let beta: f64 = k2 * dz + k3;
        let formula = -k1 * (r / (4.0 * dz)).powi(2) * (-0.5 * (dxy / beta).powi(2)).exp();
        println!("δz {dz} m, δxy {dxy} m: measured {measured:.6} N, formula {formula:.6} N");
        assert!(
            (measured - formula).abs() < 1e-9 * formula.abs(),
            "{measured} vs {formula}"
        );
        let f = downwash::force(
            &model,
            &Vector3::new(dxy, 0.0, 5.0 + dz),
            &Vector3::new(0.0, 0.0, 5.0),
        );
        assert!((f.z - formula).abs() < 1e-12 * formula.abs());
    }
}

/// Hovering at (0, 0, 2) (the cascade holds it there exactly).
const HOVERING: &str = "[[vehicles]]\nname = \"seer\"\ninitial = { position = [0.0, 0.0, 2.0] }\n";

#[test]
fn a_ray_to_an_obstacle_at_a_known_distance_reads_it_to_the_noise() {
    // A wall whose face is 3 m ahead; the ground 2 m below.
    let sigma = 0.01;
    let mut w = world(&format!(
        "[ranger]\ndirections = [\"front\", \"down\", \"left\"]\nnoise = {sigma}\n\
         [[obstacles]]\nname = \"wall\"\nshape = \"box\"\nsize = [1.0, 4.0, 4.0]\nposition = [3.5, 0.0, 2.0]\n{HOVERING}"
    ));
    let (mut front, mut down) = (Vec::new(), Vec::new());
    for k in 1..=1000 {
        assert!(w.tick());
        if k % 10 == 0 {
            let r = w.airspace().rangers().of(0).unwrap();
            front.push(r.ranges[0].unwrap());
            down.push(r.ranges[1].unwrap());
            assert_eq!(r.ranges[2], None, "nothing to the left within 4 m");
        }
    }
    let stats = |x: &[f64]| {
        let n = x.len() as f64;
        let mean = x.iter().sum::<f64>() / n;
        let sd = (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
        (mean, sd)
    };
    for (name, xs, truth) in [("front", &front, 3.0), ("down", &down, 2.0)] {
        let (mean, sd) = stats(xs);
        println!(
            "{name}: {} readings, mean {mean:.5} m (true {truth} m), σ {sd:.5} m (set {sigma} m)",
            xs.len()
        );
        assert_eq!(xs.len(), 100);
        assert!((mean - truth).abs() < 4.0 * sigma / 10.0, "{mean}");
        assert!((sd / sigma - 1.0).abs() < 0.25, "{sd}");
    }
}

#[test]
fn a_range_reading_through_a_moving_vehicle_sees_it() {
    // Both fall together (same height, level); `crosser` passes 3 m ahead
    // of `seer` across its front ray at 2 m/s, on the ray at t = 1.5 s.
    let mut w = world(&format!(
        "[ranger]\ndirections = [\"front\"]\n{}{}",
        falling("seer", [0.0, 0.0, 50.0], [0.0; 3]),
        falling("crosser", [3.0, -3.0, 50.0], [0.0, 2.0, 0.0])
    ));
    let r = 1.5 * 0.17f64.hypot(0.17);
    let mut seen = 0;
    for k in 1..=3000u64 {
        assert!(w.tick());
        if k % 10 != 0 {
            continue;
        }
        let t = k as f64 * w.dt();
        let y = -3.0 + 2.0 * t;
        let expected = (y.abs() < r).then(|| 3.0 - (r * r - y * y).sqrt());
        let got = w.airspace().rangers().of(0).unwrap().ranges[0];
        match (got, expected) {
            (Some(g), Some(e)) => {
                assert!((g - e).abs() < 1e-9, "t {t}: {g} vs {e}");
                seen += 1;
            }
            (None, None) => {}
            other => panic!("t {t}: {other:?}"),
        }
    }
    println!(
        "the crosser seen in {seen} readings, at least 3 − r = {:.4} m",
        3.0 - r
    );
    // 2r / (2 m/s) at 100 Hz: about 36 readings.
    assert!((34..=38).contains(&seen), "{seen}");
}
