//! What the world's tests share: a world of a scenario, ticks and
//! seconds flown, a command that must be done.

#![allow(dead_code)]

use quatcopter_world::{Command, World};

pub const HOVER: &str = include_str!("../../../../../scenarios/hover.toml");
pub const CIRCLE_SCHEME: &str = include_str!("../../../../../scenarios/paper-circle-scheme.toml");
pub const LOOP: &str = include_str!("../../../../../scenarios/paper-loop.toml");

pub fn session(text: &str) -> World {
    World::new(
        "test",
        quatcopter_scenario::parse(text, "test.toml").unwrap(),
    )
}

pub fn ticks(s: &mut World, n: u64) {
    for _ in 0..n {
        assert!(s.tick(), "the run ended: {:?}", s.run().status());
    }
}

pub fn seconds(s: &World, t: f64) -> u64 {
    (t / s.scenario().simulation().clock().dt()).round() as u64
}

pub fn fly(s: &mut World, t: f64) {
    let n = seconds(s, t);
    ticks(s, n);
}

pub fn ok(s: &mut World, c: Command) {
    s.apply(c).unwrap();
}

pub fn position(s: &World) -> nalgebra::Vector3<f64> {
    s.run().state().position_i
}
