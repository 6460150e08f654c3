//! Contacts after a step: a vehicle coming down onto an obstacle's top
//! lands by the ground's law at the top's height; a vehicle's sphere
//! touching an obstacle or another vehicle's sphere is a collision, whose
//! response is `contact.response` (`"stop"`: status `collided`;
//! `"inelastic"`: the approach velocity along the normal cancelled, shared
//! by momentum between two vehicles, the spheres put back to touching, and
//! `collided` above `contact.crash_speed`).

use nalgebra::Vector3;
use quatcopter_core::dynamics::State;
use quatcopter_core::sim::Status;
use quatcopter_scenario::airspace::ContactResponse;
use serde::Serialize;

use super::grid::Grid;
use super::{Airspace, SEPARATION_REACH, Separation};
use crate::craft::Craft;

/// What a vehicle struck.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
#[serde(tag = "kind", content = "name", rename_all = "snake_case")]
pub enum Struck {
    /// Another vehicle, by name.
    Vehicle(String),
    /// An obstacle, by name.
    Obstacle(String),
}

/// A collision: who struck what, when, how fast.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Collision {
    /// s (the end of the step it was found after).
    pub time: f64,
    /// The vehicle.
    pub vehicle: String,
    /// What it struck.
    pub struck: Struck,
    /// The approach speed along the contact normal, m/s.
    pub speed: f64,
}

/// Shifts a state's height by `dz`.
fn lifted(s: &State, dz: f64) -> State {
    let mut s = *s;
    s.position_i.z += dz;
    s
}

fn flying(c: &Craft) -> bool {
    !c.run().has_ended() && c.run().status().is_ok()
}

pub(super) fn resolve(air: &mut Airspace, crafts: &mut [Craft], t: f64) {
    // Vehicles against obstacles.
    for (i, craft) in crafts.iter_mut().enumerate() {
        if !flying(craft) {
            continue;
        }
        let r = air.radii[i];
        for b in &air.bodies {
            let after = *craft.state();
            let p = after.position_i;
            let centre = b.obstacle.centre(t);
            if (p - centre).norm() > b.obstacle.solid.bounding_radius() + r {
                continue;
            }
            let before = &air.before[i];
            if let Some(top) = b.over_top(&p, t)
                && before.position_i.z >= top
            {
                // The top is ground: the ground's law at its height.
                let mut a = lifted(&after, -top);
                let ground = &air.grounds[i];
                if let Some(touch) = ground.constrain(&lifted(before, -top), &mut a) {
                    let run = craft.run_mut();
                    run.project(lifted(&a, top));
                    if ground.crashed(&touch) {
                        run.stop(Status::Crashed {
                            time: t,
                            speed: touch.touchdown_speed,
                            tilt: touch.tilt,
                        });
                    }
                }
                continue;
            }
            let near = b.nearest(&p, t);
            let offset = p - near.point;
            let gap = offset.norm();
            if !near.inside && gap >= r {
                continue;
            }
            let n = if gap > 0.0 {
                if near.inside {
                    -offset / gap
                } else {
                    offset / gap
                }
            } else {
                Vector3::z()
            };
            let depth = if near.inside { r + gap } else { r - gap };
            let v_obstacle = Vector3::from(b.obstacle.velocity);
            let approach = -(after.velocity_i - v_obstacle).dot(&n);
            let crash = match air.response {
                ContactResponse::Stop => true,
                ContactResponse::Inelastic => approach > air.crash_speed,
            };
            if crash {
                craft.run_mut().stop(Status::Collided { time: t });
                air.collisions.push(Collision {
                    time: t,
                    vehicle: craft.name().to_owned(),
                    struck: Struck::Obstacle(b.obstacle.name.clone()),
                    speed: approach.max(0.0),
                });
                break;
            }
            let mut s = after;
            s.position_i += depth * n;
            if approach > 0.0 {
                s.velocity_i += approach * n;
            }
            craft.run_mut().project(s);
        }
    }
    // Vehicles against each other.
    if crafts.len() < 2 {
        return;
    }
    let positions: Vec<Vector3<f64>> = crafts.iter().map(|c| c.state().position_i).collect();
    let widest = air.radii.iter().copied().fold(0.0, f64::max);
    let reach = SEPARATION_REACH * 2.0 * widest;
    let grid = Grid::new(&positions, reach);
    for (i, j) in grid.pairs(&positions, reach) {
        let d = positions[j] - positions[i];
        let gap = d.norm();
        if air.closest.as_ref().is_none_or(|c| gap < c.distance) {
            air.closest = Some(Separation {
                distance: gap,
                time: t,
                vehicles: [crafts[i].name().to_owned(), crafts[j].name().to_owned()],
            });
        }
        let touch = air.radii[i] + air.radii[j];
        if gap >= touch || !(flying(&crafts[i]) || flying(&crafts[j])) {
            continue;
        }
        let n = if gap > 0.0 { d / gap } else { Vector3::x() };
        let (vi, vj) = (crafts[i].state().velocity_i, crafts[j].state().velocity_i);
        let approach = (vi - vj).dot(&n);
        let crash = match air.response {
            ContactResponse::Stop => true,
            ContactResponse::Inelastic => approach > air.crash_speed,
        };
        if crash {
            for (k, other) in [(i, j), (j, i)] {
                if flying(&crafts[k]) {
                    crafts[k].run_mut().stop(Status::Collided { time: t });
                }
                let name = crafts[other].name().to_owned();
                air.collisions.push(Collision {
                    time: t,
                    vehicle: crafts[k].name().to_owned(),
                    struck: Struck::Vehicle(name),
                    speed: approach.max(0.0),
                });
            }
            continue;
        }
        // Inelastic along n: a common normal velocity that keeps momentum,
        // the overlap undone in inverse proportion to the masses.
        let (mi, mj) = (mass(&crafts[i]), mass(&crafts[j]));
        let (wi, wj) = (mj / (mi + mj), mi / (mi + mj));
        let depth = touch - gap;
        let mut si = *crafts[i].state();
        let mut sj = *crafts[j].state();
        si.position_i -= depth * wi * n;
        sj.position_i += depth * wj * n;
        if approach > 0.0 {
            si.velocity_i -= approach * wi * n;
            sj.velocity_i += approach * wj * n;
        }
        crafts[i].run_mut().project(si);
        crafts[j].run_mut().project(sj);
    }
}

fn mass(c: &Craft) -> f64 {
    c.run().simulation().vehicle().mass()
}
