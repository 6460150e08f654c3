//! The bounded recording and the world on its engine's thread: lockstep
//! steps answered with the tick reached, commands behind a step applied
//! after it, every command answered.

use crate::common::*;
use quatcopter_world::{Command, Engine, Options, Pacing, Reply, World};

#[test]
fn recording_stays_bounded_and_spans_the_session() {
    let scenario = quatcopter_scenario::parse(HOVER, "hover.toml").unwrap();
    let mut s = World::with_capacity("hover", scenario, 100);
    // 60 s at 100 log samples per second: 6001 samples seen.
    for _ in 0..60_000 {
        s.tick();
    }
    let Reply::Recording(r) = s.apply(Command::Recording).unwrap() else {
        panic!()
    };
    assert!(r.samples.len() <= 100);
    assert!(r.samples.len() > 50);
    assert_eq!(r.stride, 64);
    assert_eq!(r.samples[0].time, 0.0);
    for w in r.samples.windows(2) {
        assert!((w[1].time - w[0].time - 0.64).abs() < 1e-9);
    }
    assert!(r.samples.last().unwrap().time > 59.0 - 0.64);
}

#[test]
fn engine_in_lockstep_steps_on_request_and_answers_every_command() {
    let scenario = quatcopter_scenario::parse(HOVER, "hover.toml").unwrap();
    let engine = Engine::spawn(
        World::new("hover", scenario),
        Options {
            pacing: Pacing::Lockstep,
            ..Options::default()
        },
    )
    .unwrap();
    let live = engine.handle();
    for k in 1..=3u64 {
        let Reply::Stepped { tick, time } = live.request(Command::Step { ticks: 250 }).unwrap()
        else {
            panic!()
        };
        assert_eq!(tick, 250 * k);
        assert!((time - 0.25 * k as f64).abs() < 1e-12);
    }
    let snap = live.wait_newer(0, std::time::Duration::from_secs(1));
    assert_eq!(snap.tick, 750);
    assert!(!snap.running);
    let e = live.request(Command::Play).unwrap_err();
    assert!(e.message.contains("lockstep"), "{e}");
    let e = live.request(Command::Step { ticks: 0 }).unwrap_err();
    assert_eq!(e.field, "ticks");
    let e = live.request(Command::Speed { speed: 0.01 }).unwrap_err();
    assert!(e.message.contains("[0.1, 10]"), "{e}");
    live.request(Command::Fastest).unwrap();
    live.request(Command::Play).unwrap();
    let later = live.wait_newer(snap.version, std::time::Duration::from_secs(5));
    let t = later.time;
    std::thread::sleep(std::time::Duration::from_millis(200));
    live.request(Command::Pause).unwrap();
    let paused = live.wait_newer(later.version, std::time::Duration::from_secs(5));
    assert!(paused.time > t);
    assert!(!paused.running);
    engine.shutdown();
    let e = live.request(Command::Hold).unwrap_err();
    assert!(e.message.contains("stopped"), "{e}");
}

#[test]
fn engine_in_lockstep_applies_a_command_sent_behind_a_step_after_it() {
    // Sent without waiting: a long step, a push, a short step. The push
    // comes into effect at the tick the first step ends — however long
    // that step takes on the wall clock — so the flight is the one of a
    // session stepped by hand in the same order, bit for bit.
    let push = || Command::Push {
        kind: quatcopter_world::PushKind::Force,
        frame: quatcopter_world::PushFrame::Inertial,
        value: [2.0, 0.0, 0.0],
        duration: 0.5,
    };
    let engine = Engine::spawn(
        session(HOVER),
        Options {
            pacing: Pacing::Lockstep,
            ..Options::default()
        },
    )
    .unwrap();
    let live = engine.handle();
    let (tx, rx) = std::sync::mpsc::channel();
    for (label, c) in [
        ("step", Command::Step { ticks: 100_000 }),
        ("push", push()),
        ("step", Command::Step { ticks: 2_000 }),
    ] {
        let tx = tx.clone();
        live.submit(c, Box::new(move |r| tx.send((label, r)).unwrap()));
    }
    let answers: Vec<_> = (0..3)
        .map(|_| rx.recv_timeout(std::time::Duration::from_secs(60)).unwrap())
        .collect();
    let order: Vec<_> = answers.iter().map(|(l, _)| *l).collect();
    assert_eq!(order, ["step", "push", "step"]);
    assert!(matches!(
        answers[2].1,
        Ok(Reply::Stepped { tick: 102_000, .. })
    ));
    let got = live.latest();
    assert_eq!(got.tick, 102_000);

    let mut by_hand = session(HOVER);
    ticks(&mut by_hand, 100_000);
    ok(&mut by_hand, push());
    ticks(&mut by_hand, 2_000);
    let want = by_hand.run().state();
    assert_eq!(got.vehicle.position_i, <[f64; 3]>::from(want.position_i));
    assert_eq!(got.vehicle.velocity_i, <[f64; 3]>::from(want.velocity_i));
    // And the push did move it east.
    let mut unpushed = session(HOVER);
    ticks(&mut unpushed, 102_000);
    let dx = want.position_i.x - unpushed.run().state().position_i.x;
    assert!(dx > 0.01, "{dx}");
}
