//! The shared airspace: what the vehicles of a world do to each other and
//! to the obstacles, after each step, and what their range sensors see.
//! One concern per file: `grid.rs` the broad phase, `solids.rs` the
//! obstacles as parry3d shapes, `downwash.rs` the wake law, `contact.rs`
//! the contact responses, `ranger.rs` the ray-cast sensors. The settings
//! are the scenario's (`docs/scenario.md`, "The shared airspace").
//!
//! Per tick the world calls `Airspace::before_step` (each vehicle's
//! downwash from the positions at the step's start, held over the step),
//! steps every vehicle, then `Airspace::after_step` (contacts, then the
//! rangers on their ticks). Deterministic: vehicles and pairs are taken in
//! index order.

pub mod contact;
pub mod downwash;
pub mod grid;
pub mod ranger;
pub mod solids;

use nalgebra::Vector3;
use quatcopter_core::dynamics::State;
use quatcopter_core::environment::Ground;
use quatcopter_scenario::Scenario;
use quatcopter_scenario::airspace::{ContactResponse, Downwash};
use serde::Serialize;

use crate::craft::Craft;
pub use contact::{Collision, Struck};
use grid::Grid;
pub use ranger::{RangeReadings, Rangers};
use solids::Body;

/// The shared airspace of a world's vehicles.
#[derive(Debug, Clone)]
pub struct Airspace {
    bodies: Vec<Body>,
    response: ContactResponse,
    crash_speed: f64,
    downwash: Option<Downwash>,
    /// Each vehicle's sphere, m.
    radii: Vec<f64>,
    /// Each vehicle's ground law, for the obstacles' tops.
    grounds: Vec<Ground>,
    rangers: Rangers,
    /// The collisions so far, in the order found.
    collisions: Vec<Collision>,
    /// The closest two vehicles' centres came, m (`None`: never within
    /// [`SEPARATION_REACH`] of each other's spheres, or one vehicle).
    closest: Option<Separation>,
    before: Vec<State>,
}

/// How close two vehicles came.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Separation {
    /// Between their centres, m.
    pub distance: f64,
    /// When, s.
    pub time: f64,
    /// Who.
    pub vehicles: [String; 2],
}

/// The fleet's minimum separation is tracked between vehicles whose
/// centres come within this many times the sum of their spheres' radii.
pub const SEPARATION_REACH: f64 = 4.0;

impl Airspace {
    /// The airspace of vehicles flying `scenarios` (the first gives the
    /// obstacles, the response and the downwash).
    #[must_use]
    pub fn new(scenarios: &[&Scenario]) -> Self {
        let head = scenarios[0].airspace();
        Self {
            bodies: head.obstacles.iter().cloned().map(Body::new).collect(),
            response: head.contact.response,
            crash_speed: head.contact.crash_speed,
            downwash: head.downwash,
            radii: scenarios
                .iter()
                .map(|s| s.airspace().contact.radius)
                .collect(),
            grounds: scenarios
                .iter()
                .map(|s| {
                    s.simulation()
                        .environment()
                        .ground()
                        .copied()
                        .unwrap_or_default()
                })
                .collect(),
            rangers: Rangers::new(scenarios),
            collisions: Vec::new(),
            closest: None,
            before: Vec::new(),
        }
    }

    /// The same airspace from its start (no collisions, the rangers'
    /// noise from its seed again).
    #[must_use]
    pub fn restarted(&self) -> Self {
        Self {
            rangers: self.rangers.restarted(),
            collisions: Vec::new(),
            closest: None,
            before: Vec::new(),
            ..self.clone()
        }
    }

    /// Whether it does nothing: one vehicle, no obstacle, no ranger.
    fn idle(&self) -> bool {
        self.radii.len() < 2 && self.bodies.is_empty() && self.rangers.is_empty()
    }

    /// The obstacles.
    pub fn obstacles(&self) -> impl Iterator<Item = &quatcopter_scenario::airspace::Obstacle> {
        self.bodies.iter().map(|b| &b.obstacle)
    }

    /// The collisions so far.
    #[must_use]
    pub fn collisions(&self) -> &[Collision] {
        &self.collisions
    }

    /// How close two vehicles came.
    #[must_use]
    pub fn closest(&self) -> Option<&Separation> {
        self.closest.as_ref()
    }

    /// The rangers' latest readings.
    #[must_use]
    pub fn rangers(&self) -> &Rangers {
        &self.rangers
    }

    /// Before a step at time `t`: each vehicle's downwash force, held over
    /// the step.
    pub(crate) fn before_step(&mut self, crafts: &mut [Craft]) {
        if self.idle() {
            return;
        }
        self.before.clear();
        self.before.extend(crafts.iter().map(|c| *c.state()));
        let Some(model) = self.downwash else {
            return;
        };
        let positions: Vec<Vector3<f64>> = self.before.iter().map(|s| s.position_i).collect();
        let grid = Grid::new(&positions, model.max_distance);
        for (i, c) in crafts.iter_mut().enumerate() {
            let p = &positions[i];
            let mut f = Vector3::zeros();
            for j in grid.near(p, model.max_distance) {
                // From every other vehicle, flying or stopped (the model
                // has no thrust input).
                if j != i {
                    f += downwash::force(&model, &positions[j], p);
                }
            }
            c.run_mut()
                .set_external_force((f != Vector3::zeros()).then_some(f));
        }
    }

    /// After a step ending at time `t` (s), tick `tick`: the contacts,
    /// then the rangers.
    pub(crate) fn after_step(&mut self, crafts: &mut [Craft], t: f64, tick: u64) {
        if self.idle() || self.before.len() != crafts.len() {
            return;
        }
        contact::resolve(self, crafts, t);
        let positions: Vec<Vector3<f64>> = crafts.iter().map(|c| c.state().position_i).collect();
        self.rangers
            .update(crafts, &positions, &self.radii, &self.bodies, t, tick);
    }
}
