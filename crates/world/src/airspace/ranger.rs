//! Ray-cast range sensors (`[ranger]`): one ray per direction from the
//! vehicle's centre, turned by its attitude, reading the distance to the
//! first obstacle, other vehicle's sphere or the ground plane z = 0 within
//! `max_range`, plus Gaussian noise of σ `noise`, at `rate`; nothing within
//! range reads `None` (a VL53L1x out of range). Each vehicle's noise is
//! its own stream, seeded from its scenario's seed and its index.

use nalgebra::Vector3;
use quatcopter_scenario::Scenario;
use quatcopter_scenario::airspace::{Ranger, RangerDirection};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

use super::grid::Grid;
use super::solids::{Body, ray_to_sphere};
use crate::craft::Craft;

/// One vehicle's rangers and their latest readings.
#[derive(Debug, Clone)]
pub struct RangeReadings {
    /// Its settings.
    pub ranger: Ranger,
    /// Per direction (in `ranger.directions`' order): m, `None` out of
    /// range or before the first reading.
    pub ranges: Vec<Option<f64>>,
    every: u64,
    seed: u64,
    rng: ChaCha8Rng,
}

/// Every vehicle's rangers (`None` for a vehicle without).
#[derive(Debug, Clone, Default)]
pub struct Rangers {
    vehicles: Vec<Option<RangeReadings>>,
}

/// The noise stream of vehicle `index` flying with `seed`.
fn stream(seed: u64, index: usize) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(0x7261_6e67_0000_0000 | index as u64);
    rng
}

impl Rangers {
    pub(super) fn new(scenarios: &[&Scenario]) -> Self {
        Self {
            vehicles: scenarios
                .iter()
                .enumerate()
                .map(|(i, s)| {
                    s.airspace().ranger.clone().map(|ranger| {
                        let dt = s.simulation().clock().dt();
                        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
                        let every = (1.0 / (ranger.rate * dt)).round().max(1.0) as u64;
                        RangeReadings {
                            ranges: vec![None; ranger.directions.len()],
                            ranger,
                            every,
                            seed: s.seed(),
                            rng: stream(s.seed(), i),
                        }
                    })
                })
                .collect(),
        }
    }

    pub(super) fn restarted(&self) -> Self {
        Self {
            vehicles: self
                .vehicles
                .iter()
                .enumerate()
                .map(|(i, v)| {
                    v.as_ref().map(|r| RangeReadings {
                        ranges: vec![None; r.ranges.len()],
                        rng: stream(r.seed, i),
                        ..r.clone()
                    })
                })
                .collect(),
        }
    }

    pub(super) fn is_empty(&self) -> bool {
        self.vehicles.iter().all(Option::is_none)
    }

    /// Vehicle `i`'s rangers, when it has them.
    #[must_use]
    pub fn of(&self, i: usize) -> Option<&RangeReadings> {
        self.vehicles.get(i).and_then(Option::as_ref)
    }

    /// Reads every vehicle's rangers whose tick it is (tick `tick`, the
    /// state at time `t`).
    pub(super) fn update(
        &mut self,
        crafts: &[Craft],
        positions: &[Vector3<f64>],
        radii: &[f64],
        bodies: &[Body],
        t: f64,
        tick: u64,
    ) {
        if self.is_empty() {
            return;
        }
        let reach = self
            .vehicles
            .iter()
            .flatten()
            .map(|r| r.ranger.max_range)
            .fold(0.0, f64::max)
            + radii.iter().copied().fold(0.0, f64::max);
        let grid = Grid::new(positions, reach);
        for (i, slot) in self.vehicles.iter_mut().enumerate() {
            let Some(r) = slot else { continue };
            if !tick.is_multiple_of(r.every) {
                continue;
            }
            let q = &crafts[i].state().attitude_ib;
            let p = &positions[i];
            for (k, d) in r.ranger.directions.iter().enumerate() {
                let dir = q * Vector3::from(RangerDirection::body(d));
                let max = r.ranger.max_range;
                let others = grid
                    .near(p, reach)
                    .filter(|&j| j != i)
                    .map(|j| (positions[j], radii[j]));
                let hit = cast(p, &dir, max, bodies, others, t);
                r.ranges[k] = hit.map(|x| {
                    if r.ranger.noise > 0.0 {
                        let n = Normal::new(0.0, r.ranger.noise).expect("σ > 0, checked");
                        (x + n.sample(&mut r.rng)).max(0.0)
                    } else {
                        x
                    }
                });
            }
        }
    }
}

/// The first hit of the unit ray from `origin` along `dir` within `max`
/// (m): the ground plane z = 0, the obstacles at time `t`, the spheres
/// `others` (centre, radius).
#[must_use]
pub fn cast(
    origin: &Vector3<f64>,
    dir: &Vector3<f64>,
    max: f64,
    bodies: &[Body],
    others: impl Iterator<Item = (Vector3<f64>, f64)>,
    t: f64,
) -> Option<f64> {
    let mut best = (dir.z < 0.0 && origin.z >= 0.0)
        .then(|| origin.z / -dir.z)
        .filter(|&d| d <= max);
    let mut take = |d: Option<f64>| {
        if let Some(d) = d
            && best.is_none_or(|b| d < b)
        {
            best = Some(d);
        }
    };
    for b in bodies {
        take(b.ray(origin, dir, max, t));
    }
    for (c, r) in others {
        take(ray_to_sphere(origin, dir, &c, r, max));
    }
    best
}
