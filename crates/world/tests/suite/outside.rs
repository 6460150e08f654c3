//! A pilot outside the world ([`OutsidePilot`], a firmware in the loop's
//! shape) flies a vehicle tick by tick: called before every tick, on the
//! engine's thread as in a front end's own loop (the same flight, bit for
//! bit), offered commands first, shown in the snapshots, and its failure
//! stops the clock with the reason in the snapshot.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use quatcopter_world::{
    Command, Engine, Options, OutsidePilot, OutsideView, Pacer, Pacing, PilotError, Reply, World,
    fly_tick,
};

const HOVER: &str = include_str!("../../../../scenarios/hover.toml");

fn world() -> World {
    World::new(
        "hover",
        quatcopter_scenario::parse(HOVER, "hover.toml").unwrap(),
    )
    .flown_from_outside()
}

/// Flies a proportional-derivative height hold on the true state (a
/// stand-in for a firmware's loop: it reads the tick's state and sets the
/// next inputs), takes RC channels, and fails at `fail_at` ticks.
struct Holder {
    calls: Arc<AtomicU64>,
    waits: Waits,
    rc: Vec<u16>,
    fail_at: Option<u64>,
}

impl OutsidePilot for Holder {
    fn before_tick(&mut self, world: &mut World, until: Option<Instant>) -> Result<(), PilotError> {
        let n = self.calls.fetch_add(1, Ordering::SeqCst);
        self.waits.lock().unwrap().push(until);
        if self.fail_at == Some(n) {
            return Err("the firmware exited (status 1)".into());
        }
        let s = world.state(0);
        let u = (0.7 + 0.05 * (2.5 - s.position_i.z) - 0.1 * s.velocity_i.z).clamp(0.0, 1.0);
        world.set_motor_inputs(0, [u; 4])?;
        Ok(())
    }

    fn command(
        &mut self,
        _vehicle: usize,
        command: &Command,
    ) -> Option<Result<Reply, quatcopter_world::CommandError>> {
        match command {
            Command::RcChannels { channels } => {
                self.rc.clone_from(channels);
                Some(Ok(Reply::Ok))
            }
            _ => None,
        }
    }

    fn view(&self) -> Option<OutsideView> {
        Some(OutsideView {
            pilot: "holder".into(),
            rc: self.rc.clone(),
            ..OutsideView::default()
        })
    }
}

/// The deadlines each call was given.
type Waits = Arc<Mutex<Vec<Option<Instant>>>>;

fn holder(fail_at: Option<u64>) -> (Holder, Arc<AtomicU64>, Waits) {
    let calls = Arc::new(AtomicU64::new(0));
    let waits = Arc::new(Mutex::new(Vec::new()));
    let h = Holder {
        calls: Arc::clone(&calls),
        waits: Arc::clone(&waits),
        rc: Vec::new(),
        fail_at,
    };
    (h, calls, waits)
}

#[test]
fn the_engine_calls_the_pilot_before_every_tick_and_flies_as_an_own_loop_does() {
    // A front end's own loop, as fast as possible.
    let (mut h, calls, waits) = holder(None);
    let mut w = world();
    let mut pacer = Pacer::new(Pacing::Fastest).unwrap();
    for _ in 0..1500 {
        assert!(fly_tick(&mut w, &mut h, &mut pacer).unwrap());
    }
    assert_eq!(calls.load(Ordering::SeqCst), 1500);
    assert!(
        waits.lock().unwrap().iter().all(Option::is_none),
        "fastest: no deadline"
    );
    let own = *w.state(0);
    // The height hold works: toward 2.5 m from 2 m.
    assert!(own.position_i.z > 2.1, "{}", own.position_i.z);

    // The engine, lockstep: the same flight bit for bit.
    let (h, calls, _) = holder(None);
    let engine = Engine::spawn_piloted(
        world(),
        Options {
            pacing: Pacing::Lockstep,
            ..Options::default()
        },
        Box::new(h),
    )
    .unwrap();
    let live = engine.handle();
    live.request(Command::Step { ticks: 1500 }).unwrap();
    assert_eq!(calls.load(Ordering::SeqCst), 1500);
    // The step's answer comes once the snapshot showing it is out.
    let s = live.latest();
    assert_eq!(s.tick, 1500);
    assert_eq!(s.vehicle.position_i, <[f64; 3]>::from(own.position_i));
    let q = own.attitude_ib;
    assert_eq!(s.vehicle.attitude_ib, [q.w, q.i, q.j, q.k]);

    // Its commands go to it first; the world's to the world.
    live.request(Command::RcChannels {
        channels: vec![1500, 1500, 1000, 1500, 1900],
    })
    .unwrap();
    let v = live.wait_newer(0, Duration::from_secs(1));
    let seen = live.wait_newer(v.version, Duration::from_secs(1));
    assert_eq!(
        seen.outside.as_ref().unwrap().rc,
        [1500, 1500, 1000, 1500, 1900]
    );
    assert_eq!(seen.outside.as_ref().unwrap().pilot, "holder");
    let e = live.request(Command::Arm).unwrap_err();
    assert!(e.message.contains("flown from outside"), "{e}");
}

#[test]
fn without_a_pilot_rc_channels_are_refused_naming_why() {
    let mut w = world();
    let e = w
        .apply(Command::RcChannels {
            channels: vec![1500; 8],
        })
        .unwrap_err();
    assert_eq!(e.command, "rc_channels");
    assert!(e.message.contains("no flight firmware"), "{e}");
}

#[test]
fn in_real_time_the_pilot_gets_each_ticks_deadline_and_its_failure_stops_the_clock() {
    let (h, calls, waits) = holder(Some(300));
    let engine = Engine::spawn_piloted(
        world(),
        Options {
            pacing: Pacing::RealTime { speed: 2.0 },
            ..Options::default()
        },
        Box::new(h),
    )
    .unwrap();
    let live = engine.handle();
    let t0 = Instant::now();
    let mut s = live.latest();
    while s.outside.as_ref().is_none_or(|o| o.error.is_none()) {
        assert!(
            t0.elapsed() < Duration::from_secs(20),
            "the pilot never failed"
        );
        s = live.wait_newer(s.version, Duration::from_millis(200));
    }
    // 300 ticks flown, then the failure: the clock stands.
    assert_eq!(calls.load(Ordering::SeqCst), 301);
    assert_eq!(s.tick, 300);
    assert!(!s.running);
    assert!(
        s.outside
            .as_ref()
            .unwrap()
            .error
            .as_deref()
            .unwrap()
            .contains("exited")
    );
    std::thread::sleep(Duration::from_millis(100));
    assert_eq!(live.latest().tick, 300);
    // Each tick's deadline is dt / speed after the previous one's (the
    // anchor apart): real time tick by tick.
    let w = waits.lock().unwrap();
    let gaps: Vec<f64> = w
        .windows(2)
        .skip(1)
        .filter_map(|p| Some(p[1]?.duration_since(p[0]?).as_secs_f64()))
        .collect();
    let near = gaps.iter().filter(|g| (*g - 0.0005).abs() < 1e-6).count();
    assert!(
        near * 10 >= gaps.len() * 9,
        "{near} of {} gaps at 0.5 ms",
        gaps.len()
    );
}
