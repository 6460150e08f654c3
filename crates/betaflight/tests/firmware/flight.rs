//! Flights: arming, angle mode, acro, failsafe.

use quatcopter_betaflight::arming::{ArmingDisabled, BoxId};
use quatcopter_betaflight::physics::Physics;
use quatcopter_betaflight::rates::{ActualRates, deflection};
use quatcopter_betaflight::rc::RcChannels;
use quatcopter_betaflight::setup::Setup;

use crate::rig::{Hands, Rig, exclusive, roll_pitch_deg, tilt};

/// MSP_RAW_IMU's gyro is in sensor counts (`gyroRateDps` divides by the
/// scale, `gyro_init.c` 747–750): 32768 / 2000 per deg/s
/// (`GYRO_SCALE_2000DPS`); the SITL writes 16.4 per deg/s (`sitl.c` 119),
/// so Betaflight reads rates 0.1 % high.
const GYRO_COUNTS_PER_DPS: f64 = 32768.0 / 2000.0;

/// Flies with the sticks at rest until Betaflight would arm (no
/// arming-disable flag); the bridge time it took.
fn until_ready(rig: &mut Rig, hands: &mut Hands) -> f64 {
    rig.fly_until(60.0, 0.1, hands, |r| r.status().arming_disabled.is_empty())
        .unwrap_or_else(|| panic!("still not ready to arm: {}", rig.status().arming_disabled))
}

/// Arms with the switch (throttle low), taking off in ANGLE mode to
/// `height` m and settling there; returns the bridge time armed.
fn arm_and_climb(rig: &mut Rig, hands: &mut Hands, height: f64) -> f64 {
    hands.throttle = 0.0;
    hands.arm = true;
    let armed = rig
        .fly_until(1.0, 0.02, hands, |r| r.status().armed())
        .unwrap_or_else(|| {
            let st = rig.status();
            panic!(
                "not armed within 1 s: arming disabled by {}, modes {:?}, Betaflight's channels {:?}",
                st.arming_disabled,
                st.active_modes,
                rig.msp.rc().ok()
            )
        });
    hands.angle = true;
    hands.hold = Some(height);
    let up = rig.fly_until(10.0, 0.05, hands, |r| {
        let s = r.state();
        (s.position_i.z - height).abs() < 0.15 && s.velocity_i.z.abs() < 0.2
    });
    if up.is_none() {
        let st = rig.status();
        panic!(
            "did not reach {height} m: at {:.2} m; physics {:?}; commands {:?}; MSP motors {:?}; armed {} ({})",
            rig.state().position_i.z,
            rig.bridge.physics().status(),
            rig.bridge.commands(),
            rig.msp.motors().ok(),
            st.armed(),
            st.arming_disabled
        );
    }
    rig.fly(0.5, hands);
    armed
}

/// Mean and spread (max − min) of the roll and pitch over `seconds`.
fn hold_angles(rig: &mut Rig, hands: &mut Hands, seconds: f64) -> ((f64, f64), (f64, f64)) {
    let (mut n, mut sr, mut sp) = (0.0, 0.0, 0.0);
    let (mut rmin, mut rmax, mut pmin, mut pmax) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    let end = rig.time() + seconds;
    while rig.time() < end {
        rig.tick(hands);
        let (r, p) = roll_pitch_deg(&rig.state());
        n += 1.0;
        sr += r;
        sp += p;
        rmin = rmin.min(r);
        rmax = rmax.max(r);
        pmin = pmin.min(p);
        pmax = pmax.max(p);
    }
    ((sr / n, rmax - rmin), (sp / n, pmax - pmin))
}

#[test]
#[ignore = "needs the Betaflight SITL: crates/betaflight/firmware-tests.sh"]
fn arms_on_the_switch_flies_angle_mode_lands_and_disarms() {
    let _one = exclusive();
    let mut rig = Rig::start(Setup {
        blackbox: true,
        ..Setup::default()
    });
    let boot_wall = rig.wall0.elapsed().as_secs_f64();
    let mut hands = Hands::default();

    // Ready: gyro calibrated, no flag. Then the firmware's clock is marked.
    let ready = until_ready(&mut rig, &mut hands);
    rig.mark_clock();

    // Switch on with the throttle high: refused, THROTTLE read back.
    hands.throttle = 0.5;
    hands.arm = true;
    rig.fly(0.3, &mut hands);
    let st = rig.status();
    assert!(!st.armed(), "armed with the throttle high");
    assert!(
        st.arming_disabled.contains(ArmingDisabled::Throttle),
        "{}",
        st.arming_disabled
    );
    println!(
        "[angle] throttle high, switch on: not armed, arming disabled by {}",
        st.arming_disabled
    );
    // Switch off, throttle low: the flags clear.
    hands.arm = false;
    hands.throttle = 0.0;
    let cleared = rig.fly_until(1.0, 0.05, &mut hands, |r| {
        r.status().arming_disabled.is_empty()
    });
    assert!(
        cleared.is_some(),
        "flags did not clear: {}",
        rig.status().arming_disabled
    );

    // Arm, take off in ANGLE mode to 2 m.
    let armed = arm_and_climb(&mut rig, &mut hands, 2.0);
    let wall_armed = rig.wall0.elapsed().as_secs_f64();
    assert!(rig.status().is_on(BoxId::Angle));
    println!(
        "[angle] firmware up {boot_wall:.1} s wall after start (configured, saved, restarted); ready to arm at t = {ready:.2} s; armed at t = {armed:.2} s ({wall_armed:.1} s wall from start)"
    );
    let (r0, p0) = roll_pitch_deg(&rig.state());
    assert!(
        r0.abs() < 1.0 && p0.abs() < 1.0,
        "hover not level: {r0:.2}, {p0:.2}"
    );

    // Hold bank angles for roll and pitch sticks; compare with what angle
    // mode commands (angle_limit 60, the default ACTUAL rates).
    let rates = ActualRates::DEFAULT;
    for (stick_roll, stick_pitch) in [(0.5, 0.0), (-0.3, 0.0), (0.0, 0.5)] {
        hands.roll = stick_roll;
        hands.pitch = stick_pitch;
        rig.fly(1.0, &mut hands);
        let ((roll, roll_spread), (pitch, pitch_spread)) = hold_angles(&mut rig, &mut hands, 0.5);
        let ch = rig.bridge.rc().channels();
        let want_roll = rates.angle_target(deflection(ch[0], 0), 60.0);
        let want_pitch = rates.angle_target(deflection(ch[1], 0), 60.0);
        let att = rig.msp.attitude().expect("MSP_ATTITUDE");
        let (r_now, p_now) = roll_pitch_deg(&rig.state());
        println!(
            "[angle] sticks roll {stick_roll:+.2} pitch {stick_pitch:+.2} ({} / {} µs): roll {roll:+.2}° (spread {roll_spread:.2}°) for {want_roll:+.2}° commanded, pitch {pitch:+.2}° (spread {pitch_spread:.2}°) for {want_pitch:+.2}°; firmware's own attitude {:+.1}°, {:+.1}° (ours now {r_now:+.2}°, {p_now:+.2}°)",
            ch[0], ch[1], att.roll_deg, att.pitch_deg
        );
        assert!(
            (roll - want_roll).abs() < 1.0,
            "roll {roll:.2} for {want_roll:.2}"
        );
        assert!(
            (pitch - want_pitch).abs() < 1.0,
            "pitch {pitch:.2} for {want_pitch:.2}"
        );
        assert!((att.roll_deg - r_now).abs() < 0.3 && (att.pitch_deg - p_now).abs() < 0.3);
        // Level again.
        hands.roll = 0.0;
        hands.pitch = 0.0;
        rig.fly(1.0, &mut hands);
        let (r, p) = roll_pitch_deg(&rig.state());
        assert!(
            r.abs() < 1.0 && p.abs() < 1.0,
            "not level again: {r:.2}, {p:.2}"
        );
    }

    // Land: stop the drift, then the height held lowered at 0.5 m/s to
    // below the ground, still braking; throttle low and disarm.
    hands.brake = true;
    rig.fly_until(10.0, 0.05, &mut hands, |r| {
        let v = r.state().velocity_i;
        v.x.hypot(v.y) < 0.2
    })
    .expect("the drift stops");
    let mut target = rig.state().position_i.z;
    let mut down = None;
    while rig.time() < armed + 60.0 {
        target = (target - 0.5 * 0.05).max(-0.3);
        hands.hold = Some(target);
        rig.fly(0.05, &mut hands);
        let s = rig.state();
        if s.position_i.z < 0.02 && s.velocity_i.z.abs() < 0.05 {
            down = Some(rig.time());
            break;
        }
    }
    let s = rig.state();
    assert!(
        down.is_some(),
        "did not land: z {:.2} m, v {:?}, {:?}",
        s.position_i.z,
        s.velocity_i,
        rig.bridge.physics().status()
    );
    let landing_speed = rig.bridge.physics().status();
    assert!(
        matches!(landing_speed, quatcopter_core::sim::Status::Completed),
        "touched down too hard: {landing_speed:?}"
    );
    hands.brake = false;
    hands.hold = None;
    hands.throttle = 0.0;
    hands.arm = false;
    rig.fly(0.3, &mut hands);
    let st = rig.status();
    assert!(!st.armed());
    let motors = rig.msp.motors().expect("MSP_MOTOR");
    assert!(motors[..4].iter().all(|m| *m <= 1000), "{motors:?}");
    assert!(rig.bridge.commands().iter().all(|m| *m == 0.0));
    println!(
        "[angle] landed at t = {:.2} s ({landing_speed:?}), disarmed, motors {:?}",
        down.unwrap(),
        &motors[..4]
    );
    // Betaflight's own blackbox log of the flight, from its virtual flash.
    let logs = rig.sitl.blackbox_logs();
    let keep = std::env::temp_dir().join(format!("quatcopter-bf-test-{}", std::process::id()));
    std::fs::create_dir_all(&keep).unwrap();
    let kept = rig.sitl.keep_blackbox(&keep).expect("copied");
    let size = kept
        .first()
        .and_then(|p| std::fs::metadata(p).ok())
        .map_or(0, |m| m.len());
    let header = kept
        .first()
        .and_then(|p| std::fs::read(p).ok())
        .unwrap_or_default();
    println!(
        "[angle] blackbox (blackbox_device = VIRTUAL): {} log(s) {logs:?}, {size} bytes kept, a Betaflight log: {}",
        logs.len(),
        header.starts_with(b"H Product:Blackbox")
    );
    std::fs::remove_dir_all(&keep).unwrap();
    rig.report_sync("angle");
}

#[test]
#[ignore = "needs the Betaflight SITL: crates/betaflight/firmware-tests.sh"]
fn acro_full_roll_from_a_stick_burst() {
    let _one = exclusive();
    let mut rig = Rig::start(Setup::default());
    let mut hands = Hands::default();
    until_ready(&mut rig, &mut hands);
    rig.mark_clock();
    arm_and_climb(&mut rig, &mut hands, 6.0);
    let z0 = rig.state().position_i.z;

    // Acro: ANGLE off, the throttle held where it is, full right roll
    // until the roll is nearly round, then the stick centred.
    hands.angle = false;
    let hover = crate::rig::HOVER_STICK;
    hands.hold = None;
    hands.throttle = hover;
    let dt = rig.bridge.physics().dt();
    let (mut rolled, mut peak_rate, mut z_min) = (0.0f64, 0.0f64, z0);
    let t0 = rig.time();
    hands.roll = 1.0;
    let mut burst = None;
    let mut imu_rate = None;
    while rig.time() - t0 < 3.0 {
        rig.tick(&mut hands);
        let s = rig.state();
        rolled += s.rates_b.x * dt;
        peak_rate = peak_rate.max(s.rates_b.x);
        z_min = z_min.min(s.position_i.z);
        if burst.is_none() && rolled.to_degrees() > 180.0 && imu_rate.is_none() {
            imu_rate = Some((
                rig.msp.raw_imu().expect("MSP_RAW_IMU").gyro,
                s.rates_b.x.to_degrees(),
            ));
        }
        // Centre the stick ahead of 360°: the roll stops about 0.1 s of
        // its rate after the stick (measured: centred at 330° it stopped at
        // 417°).
        if burst.is_none() && (rolled + 0.1 * s.rates_b.x).to_degrees() >= 360.0 {
            burst = Some(rig.time() - t0);
            hands.roll = 0.0;
        }
        if burst.is_some() && s.rates_b.x.abs() < 0.05 {
            break;
        }
    }
    let burst = burst.expect("rolled 330° within 3 s");
    let rolled_deg = rolled.to_degrees();
    let (r, p) = roll_pitch_deg(&rig.state());
    println!(
        "[acro] full right stick for {burst:.2} s: rolled {rolled_deg:.1}° about body x, peak rate {:.0} deg/s (stick commands {:.0}); stopped at roll {r:+.1}°, pitch {p:+.1}°; lost {:.2} m of height; firmware gyro (FLU, raw counts) {:?} = {:.0} deg/s at {:.0} deg/s ours",
        peak_rate.to_degrees(),
        ActualRates::DEFAULT.rate(1.0),
        z0 - z_min,
        imu_rate.map(|x| x.0),
        imu_rate.map_or(0.0, |x| f64::from(x.0[0]) / GYRO_COUNTS_PER_DPS),
        imu_rate.map_or(0.0, |x| x.1),
    );
    assert!(
        (330.0..400.0).contains(&rolled_deg),
        "rolled {rolled_deg:.1}°"
    );
    assert!(p.abs() < 10.0, "the roll stayed about body x: pitch {p:.1}");
    // The firmware's gyro reads our rate, in FLU (positive roll rate).
    let (gx, ours) = imu_rate.expect("sampled");
    let fw = f64::from(gx[0]) / GYRO_COUNTS_PER_DPS;
    assert!(
        (fw - ours).abs() < 0.01 * ours,
        "firmware {fw:.0} deg/s, ours {ours:.0}"
    );

    // Back to ANGLE: level, and the height held again.
    hands.angle = true;
    hands.hold = Some(z_min.max(3.0));
    rig.fly(3.0, &mut hands);
    let s = rig.state();
    let (r, p) = roll_pitch_deg(&s);
    println!(
        "[acro] 3 s back in ANGLE: roll {r:+.2}°, pitch {p:+.2}°, height {:.2} m",
        s.position_i.z
    );
    // Measured: within 1.3° of level 2 s after the roll.
    assert!(r.abs() < 2.0 && p.abs() < 2.0 && s.position_i.z > 1.0);
    rig.report_sync("acro");
}

#[test]
#[ignore = "needs the Betaflight SITL: crates/betaflight/firmware-tests.sh"]
fn rc_lost_mid_flight_betaflight_s_failsafe_brings_it_down() {
    let _one = exclusive();
    let mut rig = Rig::start(Setup::default());
    let mut hands = Hands::default();
    until_ready(&mut rig, &mut hands);
    rig.mark_clock();
    arm_and_climb(&mut rig, &mut hands, 2.0);

    // The receiver loses its link: no pulses.
    hands.lost = true;
    let lost_at = rig.time();
    let mut failsafe_at = None;
    let mut disarmed_at = None;
    let mut flags = String::new();
    let end = lost_at + 5.0;
    while rig.time() < end {
        rig.fly(0.05, &mut hands);
        let st = rig.status();
        if failsafe_at.is_none()
            && (st.is_on(BoxId::Failsafe) || st.arming_disabled.contains(ArmingDisabled::Failsafe))
        {
            failsafe_at = Some(rig.time());
        }
        if disarmed_at.is_none() && !st.armed() {
            disarmed_at = Some(rig.time());
            flags = st.arming_disabled.to_string();
        }
        let s = rig.state();
        if disarmed_at.is_some() && s.position_i.z < 0.02 && s.velocity_i.norm() < 0.05 {
            break;
        }
    }
    let s = rig.state();
    let status = rig.bridge.physics().status();
    let rc = rig.msp.rc().expect("MSP_RC");
    println!(
        "[failsafe] link lost at t = {lost_at:.2} s: failsafe at +{:.2} s, disarmed at +{:.2} s (arming disabled by {flags}); on the ground at +{:.2} s, z = {:.3} m ({status:?}); Betaflight's channels now {:?}",
        failsafe_at.map_or(f64::NAN, |t| t - lost_at),
        disarmed_at.map_or(f64::NAN, |t| t - lost_at),
        rig.time() - lost_at,
        s.position_i.z,
        &rc[..5],
    );
    assert!(failsafe_at.is_some() && disarmed_at.is_some());
    assert!(s.position_i.z < 0.05, "still up: {:.2} m", s.position_i.z);
    assert_eq!(
        rig.bridge.commands().iter().copied().fold(0.0, f64::max),
        0.0
    );
    assert!(tilt(&s) < 1.6);
    let _ = RcChannels::LOST;
    rig.report_sync("failsafe");
}
