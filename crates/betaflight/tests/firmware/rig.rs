//! The test rig: a configured Betaflight SITL flying the test vehicle
//! through the bridge, an MSP client beside it, and the "hands" on the
//! sticks.

use std::path::PathBuf;
use std::sync::{Mutex, MutexGuard};
use std::time::{Duration, Instant};

use nalgebra::Vector3;
use quatcopter_betaflight::betaflight::BetaflightSitl;
use quatcopter_betaflight::bridge::{Bridge, BridgeOptions, Pace};
use quatcopter_betaflight::esc::Esc;
use quatcopter_betaflight::messages::FcStatus;
use quatcopter_betaflight::msp_client::MspClient;
use quatcopter_betaflight::physics::{BatchPhysics, Physics};
use quatcopter_betaflight::rc::{RcChannels, Sticks};
use quatcopter_betaflight::setup::{Setup, configure};
use quatcopter_betaflight::sitl::{Sitl, SitlOptions};
use quatcopter_core::batch::VehicleSpec;
use quatcopter_core::dynamics::State;
use quatcopter_core::environment::geodetic::Origin;
use quatcopter_core::math::EulerZyx;

/// One firmware at a time: its ports are fixed.
static ONE: Mutex<()> = Mutex::new(());

/// Holds the machine's only SITL slot for a test.
pub fn exclusive() -> MutexGuard<'static, ()> {
    ONE.lock().unwrap_or_else(|e| e.into_inner())
}

/// The SITL executable (`BETAFLIGHT_SITL`, set by firmware-tests.sh).
pub fn firmware() -> PathBuf {
    match std::env::var_os("BETAFLIGHT_SITL") {
        Some(p) => PathBuf::from(p),
        None => panic!(
            "BETAFLIGHT_SITL is not set: run crates/betaflight/firmware-tests.sh, which installs the firmware under target/ and sets it"
        ),
    }
}

/// The pacing the tests fly at: `BETAFLIGHT_PACE` = a speed (`2`: twice
/// real time) or `answered` (the default: each tick waits for the
/// firmware's answer).
pub fn pace() -> Pace {
    match std::env::var("BETAFLIGHT_PACE").ok().as_deref() {
        None | Some("") | Some("answered") => Pace::Answered,
        Some(s) => Pace::Scaled {
            speed: s.parse().expect("BETAFLIGHT_PACE: a speed or `answered`"),
        },
    }
}

/// The physics and state-packet rate, Hz: `BETAFLIGHT_RATE`, 1000 by
/// default. 8000 is Betaflight's own (its virtual gyro's rate: one state
/// packet per gyro sample, its PID loop at the rate its filters and gains
/// assume) and takes eight times the wall time; at 1000 its loop runs once
/// per millisecond with gains and filters timed for 125 µs (docs/betaflight.md).
pub fn rate() -> f64 {
    std::env::var("BETAFLIGHT_RATE")
        .ok()
        .filter(|s| !s.is_empty())
        .map_or(1000.0, |s| s.parse().expect("BETAFLIGHT_RATE: Hz"))
}

/// The tune the tests fly the PX4 SIH quad with: Betaflight's default rate
/// gains are a 5-inch racer's; on this 1 kg, 0.025 kg·m² airframe with
/// 50 ms motors they hold a commanded bank within about ±5° of oscillation
/// (measured: a 9.6° spread for a 16.6° bank); doubling P and D on roll and
/// pitch holds it within 0.3°.
pub const TUNE: [&str; 4] = [
    "set p_roll = 90",
    "set d_roll = 60",
    "set p_pitch = 90",
    "set d_pitch = 60",
];

/// A milliseconds epoch for the firmware's RTC (2026-01-01).
const EPOCH_MS: u64 = 1_767_225_600_000;

/// A Betaflight SITL configured with `setup`, flying the test vehicle.
pub struct Rig {
    pub sitl: Sitl,
    pub bridge: Bridge<BetaflightSitl, BatchPhysics>,
    pub msp: MspClient,
    pub setup: Setup,
    /// Wall time when the firmware was started.
    pub wall0: Instant,
    /// Bridge time when the firmware's RTC was set, s.
    rtc_set_at: Option<f64>,
}

impl Rig {
    /// Starts, configures (CLI, save, restart) and connects.
    pub fn start(mut setup: Setup) -> Rig {
        setup.cli.extend(TUNE.iter().map(|l| l.to_string()));
        setup.cli.extend(
            std::env::var("BETAFLIGHT_CLI")
                .unwrap_or_default()
                .split(';')
                .map(str::trim)
                .filter(|l| !l.is_empty())
                .map(String::from),
        );
        let wall0 = Instant::now();
        let mut sitl = Sitl::start(&firmware(), SitlOptions::default()).expect("the SITL starts");
        // Generous: on a machine loaded by other builds the CLI has been
        // seen to take over 10 s to open after a first boot.
        configure(&mut sitl, &setup, Duration::from_secs(30)).expect("the setup is stored");
        let scenario =
            quatcopter_scenario::parse(include_str!("px4-sih-quad.toml"), "px4-sih-quad.toml")
                .expect("the test vehicle parses");
        let sim = scenario.simulation();
        let spec = VehicleSpec::from_simulation(sim, scenario.initial(), scenario.seed())
            .expect("the batch flies it");
        let _ = sim.clock().dt();
        let physics = BatchPhysics::new(1.0 / rate(), spec).expect("one vehicle");
        let home = Origin::PX4_SITL;
        let origin = Origin::new(home.latitude, home.longitude, home.altitude).unwrap();
        let link = BetaflightSitl::open(origin).expect("UDP 9002 is free");
        let bridge = Bridge::new(
            link,
            physics,
            Esc::DUTY_CYCLE,
            BridgeOptions {
                pace: pace(),
                answer_timeout: Duration::from_secs(10),
            },
        )
        .expect("valid options");
        let msp = MspClient::connect(sitl.uart1(), Duration::from_secs(5)).expect("MSP connects");
        Rig {
            sitl,
            bridge,
            msp,
            setup,
            wall0,
            rtc_set_at: None,
        }
    }

    pub fn state(&self) -> State {
        self.bridge.physics().state()
    }

    pub fn time(&self) -> f64 {
        self.bridge.time()
    }

    pub fn status(&mut self) -> FcStatus {
        match self.msp.status() {
            Ok(s) => s,
            Err(e) => panic!(
                "MSP_STATUS_EX at t = {:.3} s: {e}; firmware running: {}; its log ends:\n{}",
                self.time(),
                self.sitl.is_running(),
                self.sitl.log_tail(1500)
            ),
        }
    }

    /// Flies `seconds` of simulated time with `hands` on the sticks.
    pub fn fly(&mut self, seconds: f64, hands: &mut Hands) {
        let end = self.time() + seconds;
        while self.time() < end - 1e-9 {
            self.tick(hands);
        }
    }

    /// One tick with the hands' channels for the current state.
    pub fn tick(&mut self, hands: &mut Hands) {
        let s = self.state();
        self.bridge.set_rc(hands.channels(&s, &self.setup));
        self.bridge.step().expect("the bridge steps");
    }

    /// Flies until `done` holds (checked every `every` s), at most
    /// `max_s`; the simulated time it held at, or `None`.
    pub fn fly_until(
        &mut self,
        max_s: f64,
        every: f64,
        hands: &mut Hands,
        mut done: impl FnMut(&mut Rig) -> bool,
    ) -> Option<f64> {
        let end = self.time() + max_s;
        while self.time() < end {
            self.fly(every, hands);
            if done(self) {
                return Some(self.time());
            }
        }
        None
    }

    /// Sets the firmware's RTC to the bridge's time.
    pub fn mark_clock(&mut self) {
        let t = self.time();
        self.msp
            .set_clock_ms(EPOCH_MS + (t * 1000.0).round() as u64)
            .expect("MSP_SET_RTC");
        self.rtc_set_at = Some(t);
    }

    /// The firmware's clock minus the bridge's since [`Rig::mark_clock`],
    /// s, and the bridge time elapsed since, s.
    pub fn clock_drift(&mut self) -> (f64, f64) {
        let fw = self
            .msp
            .clock_ms()
            .expect("MSP_RTC")
            .expect("the RTC was set");
        let t = self.time();
        let since = t - self.rtc_set_at.expect("mark_clock first");
        ((fw as f64 - EPOCH_MS as f64) / 1000.0 - t, since)
    }

    /// Prints the synchronisation figures.
    pub fn report_sync(&mut self, label: &str) {
        let st = self.bridge.stats();
        let dt = self.bridge.physics().dt();
        let (drift, since) = self.clock_drift();
        println!(
            "[{label}] pace {:?}, {:.0} Hz: {} ticks, {:.1} s simulated in {:.1} s wall: real-time factor {:.2}; fresh answers {} ({:.1} %), stale {}; mean answer {:.2} ms; largest gap {:.1} ms; firmware clock minus ours after {:.1} s: {:+.3} s ({:+.2} %), the bridge's estimate {:+.3} s; states sent again {}",
            pace(),
            rate(),
            st.ticks,
            st.ticks as f64 * dt,
            st.wall_s,
            st.real_time_factor(dt),
            st.fresh,
            100.0 * st.fresh as f64 / st.ticks.max(1) as f64,
            st.stale,
            1e3 * st.mean_answer_s,
            1e3 * st.max_gap_s,
            since,
            drift,
            100.0 * drift / since.max(1e-9),
            self.bridge.firmware().clock_error(),
            self.bridge.firmware().resent(),
        );
    }
}

/// What the test's pilot does with the sticks.
#[derive(Debug, Clone, Copy)]
pub struct Hands {
    pub arm: bool,
    pub angle: bool,
    pub roll: f64,
    pub pitch: f64,
    pub yaw: f64,
    /// Manual throttle, when no altitude is held.
    pub throttle: f64,
    /// Altitude to hold with the throttle, m (a pilot's hand: PD on
    /// height and climb rate, corrected for tilt).
    pub hold: Option<f64>,
    /// The receiver has lost its link (no pulses).
    pub lost: bool,
    /// Roll and pitch against the horizontal velocity (a pilot stopping
    /// the drift before touching down), in place of `roll` and `pitch`.
    pub brake: bool,
}

impl Default for Hands {
    fn default() -> Self {
        Self {
            arm: false,
            angle: false,
            roll: 0.0,
            pitch: 0.0,
            yaw: 0.0,
            throttle: 0.0,
            hold: None,
            lost: false,
            brake: false,
        }
    }
}

/// Throttle stick at which the test vehicle hovers: motor input 0.7
/// (Ω = 700 rad/s). Betaflight reads the throttle as (µs − 1050) / 950
/// (`mincheck` 1050, `rc.c` 783–784) and outputs 0.055 + 0.945 of it (PWM,
/// `motor_idle` 5.5 %); the stick is (µs − 1000) / 1000.
pub const HOVER_STICK: f64 = (1050.0 + 950.0 * (0.7 - 0.055) / 0.945 - 1000.0) / 1000.0;

impl Hands {
    pub fn channels(&mut self, s: &State, setup: &Setup) -> RcChannels {
        if self.lost {
            return RcChannels::LOST;
        }
        let throttle = match self.hold {
            Some(z) => {
                let tilt = tilt(s).cos().max(0.5);
                let t = HOVER_STICK + 0.3 * (z - s.position_i.z) - 0.3 * s.velocity_i.z;
                (t / tilt).clamp(0.05, 0.95)
            }
            None => self.throttle,
        };
        let (roll, pitch) = if self.brake {
            // Velocity along the heading and to its left.
            let f = s.attitude_ib * Vector3::x();
            let h = Vector3::new(f.x, f.y, 0.0)
                .try_normalize(1e-9)
                .unwrap_or(Vector3::x());
            let left = Vector3::new(-h.y, h.x, 0.0);
            let (v_f, v_l) = (s.velocity_i.dot(&h), s.velocity_i.dot(&left));
            // Roll right accelerates to the right, pitch forward forward.
            ((0.2 * v_l).clamp(-0.5, 0.5), (-0.2 * v_f).clamp(-0.5, 0.5))
        } else {
            (self.roll, self.pitch)
        };
        let mut rc = RcChannels::from_sticks(&Sticks {
            roll,
            pitch,
            yaw: self.yaw,
            throttle,
        })
        .with_aux(usize::from(setup.arm_aux), self.arm);
        if let Some(a) = setup.angle_aux {
            rc = rc.with_aux(usize::from(a), self.angle);
        }
        rc
    }
}

/// Tilt of the body's z axis from vertical, rad.
pub fn tilt(s: &State) -> f64 {
    let z = s.attitude_ib * Vector3::z();
    z.z.clamp(-1.0, 1.0).acos()
}

/// Roll and pitch (ZYX, our FLU: right wing down and nose down positive),
/// deg.
pub fn roll_pitch_deg(s: &State) -> (f64, f64) {
    let e = EulerZyx::from_quaternion(&s.attitude_ib).unwrap_or(EulerZyx {
        roll: 0.0,
        pitch: 0.0,
        yaw: 0.0,
    });
    (e.roll.to_degrees(), e.pitch.to_degrees())
}
