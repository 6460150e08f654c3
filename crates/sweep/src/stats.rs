//! `sweep.json`: the study in aggregate.

use std::collections::BTreeMap;

use serde::Serialize;

use crate::backend::Backend;
use crate::run::Row;
use crate::vary::Vary;

/// A metric over the completed runs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Aggregate {
    /// How many runs have the value.
    pub runs: usize,
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation (0 for one run).
    pub std: f64,
    /// Smallest.
    pub min: f64,
    /// 5th percentile.
    pub p05: f64,
    /// Median.
    pub p50: f64,
    /// 95th percentile.
    pub p95: f64,
    /// Largest.
    pub max: f64,
}

impl Aggregate {
    /// The aggregate of `v`; `None` when it is empty.
    ///
    /// ```
    /// let a = quatcopter_sweep::Aggregate::of(vec![4.0, 1.0, 3.0, 2.0, 5.0]).unwrap();
    /// assert_eq!((a.min, a.p50, a.max, a.mean), (1.0, 3.0, 5.0, 3.0));
    /// assert!((a.p95 - 4.8).abs() < 1e-12 && (a.std - 2.5_f64.sqrt()).abs() < 1e-12);
    /// assert!(quatcopter_sweep::Aggregate::of(Vec::new()).is_none());
    /// ```
    #[must_use]
    #[allow(clippy::cast_precision_loss)]
    pub fn of(mut v: Vec<f64>) -> Option<Self> {
        if v.is_empty() {
            return None;
        }
        v.sort_by(f64::total_cmp);
        let n = v.len() as f64;
        let mean = v.iter().sum::<f64>() / n;
        let var = if v.len() > 1 {
            v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)
        } else {
            0.0
        };
        Some(Self {
            runs: v.len(),
            mean,
            std: var.sqrt(),
            min: v[0],
            p05: percentile(&v, 0.05),
            p50: percentile(&v, 0.50),
            p95: percentile(&v, 0.95),
            max: v[v.len() - 1],
        })
    }
}

/// The `p`-quantile of sorted `v` (not empty), linear between ranks.
#[allow(
    clippy::cast_precision_loss,
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss
)]
fn percentile(v: &[f64], p: f64) -> f64 {
    let rank = p * (v.len() - 1) as f64;
    let lo = rank.floor() as usize;
    let hi = (lo + 1).min(v.len() - 1);
    v[lo] + (v[hi] - v[lo]) * (rank - lo as f64)
}

/// The metrics `sweep.json` aggregates.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Metrics {
    /// m.
    pub rms_position_error: Option<Aggregate>,
    /// m.
    pub max_position_error: Option<Aggregate>,
    /// rad.
    pub max_tilt: Option<Aggregate>,
    /// m, with sensors only.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rms_position_estimate_error: Option<Aggregate>,
    /// rad, with sensors only.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_attitude_estimate_error: Option<Aggregate>,
}

/// The runs that did not complete.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Failures {
    /// How many.
    pub total: usize,
    /// By status name.
    pub by_status: BTreeMap<&'static str, usize>,
    /// Their run indices.
    pub runs: Vec<u64>,
}

/// `sweep.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Stats {
    /// The scenario's name.
    pub scenario: String,
    /// Runs in the table.
    pub runs: usize,
    /// The scenario's `sim.seed` (run `i` uses `base_seed + i`).
    pub base_seed: u64,
    /// The specs.
    pub vary: Vec<Vary>,
    /// Runs that completed.
    pub completed: usize,
    /// Runs that did not.
    pub failures: Failures,
    /// Over the runs that completed.
    pub metrics: Metrics,
    /// `"batch"` or `"simulation"`: which backend flew the runs.
    pub engine: &'static str,
    /// Wall time of the runs, s.
    pub wall_time: f64,
    /// Threads that flew them.
    pub threads: usize,
    /// The version that flew them.
    pub quatcopter_version: &'static str,
}

impl Stats {
    /// The aggregate of `rows` (a whole sweep, in run order).
    #[must_use]
    pub fn of(
        scenario: &str,
        plan: &crate::Plan,
        rows: &[Row],
        backend: Backend,
        wall_time: f64,
        threads: usize,
    ) -> Self {
        let ok: Vec<&Row> = rows.iter().filter(|r| r.ok()).collect();
        let mut by_status = BTreeMap::new();
        let mut failed = Vec::new();
        for r in rows.iter().filter(|r| !r.ok()) {
            *by_status.entry(r.status).or_insert(0) += 1;
            failed.push(r.run);
        }
        let metric =
            |f: fn(&Row) -> Option<f64>| Aggregate::of(ok.iter().filter_map(|r| f(r)).collect());
        Self {
            scenario: scenario.to_owned(),
            runs: rows.len(),
            base_seed: plan.base().seed(),
            vary: plan.vary().to_vec(),
            completed: ok.len(),
            failures: Failures {
                total: failed.len(),
                by_status,
                runs: failed,
            },
            metrics: Metrics {
                rms_position_error: metric(|r| r.rms_position_error),
                max_position_error: metric(|r| r.max_position_error),
                max_tilt: metric(|r| Some(r.max_tilt)),
                rms_position_estimate_error: metric(|r| r.estimate.map(|e| e.0)),
                max_attitude_estimate_error: metric(|r| r.estimate.map(|e| e.1)),
            },
            engine: backend.name(),
            wall_time,
            threads,
            quatcopter_version: env!("CARGO_PKG_VERSION"),
        }
    }
}
