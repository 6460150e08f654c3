//! The battery as SYS_STATUS and BATTERY_STATUS report it.
//!
//! The world models no battery yet, so [`Battery::of`] is a documented
//! constant: a full 4S LiPo pack (4 × 4.2 V = 16.8 V, 100 %, current
//! unknown). It is the one place both messages read it from: when the
//! world engine carries a battery (a later issue), `of` reads it from the
//! snapshot and both report the world's battery.

use crate::world::Snapshot;

/// Cells in series of the constant pack.
const CELLS: usize = 4;
/// A full LiPo cell, V.
const FULL_CELL: f64 = 4.2;

/// What the vehicle reports of its battery.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Battery {
    /// Each cell's voltage, V, in series.
    pub(crate) cells: Vec<f64>,
    /// Charge left, 0 … 1.
    pub(crate) remaining: f64,
    /// Current drawn, A (`None`: not measured).
    pub(crate) current: Option<f64>,
}

impl Battery {
    /// The battery of snapshot `_s` (a full 4S pack: the world has none).
    pub(crate) fn of(_s: &Snapshot) -> Self {
        Self {
            cells: vec![FULL_CELL; CELLS],
            remaining: 1.0,
            current: None,
        }
    }

    /// The pack's voltage, V.
    pub(crate) fn voltage(&self) -> f64 {
        self.cells.iter().sum()
    }

    /// The pack's voltage, mV (as SYS_STATUS carries it).
    pub(crate) fn millivolts(&self) -> u16 {
        (self.voltage() * 1e3)
            .round()
            .clamp(0.0, f64::from(u16::MAX - 1)) as u16
    }

    /// Each cell, mV (BATTERY_STATUS: unused cells `u16::MAX`).
    pub(crate) fn cell_millivolts(&self) -> [u16; 10] {
        let mut out = [u16::MAX; 10];
        for (o, v) in out.iter_mut().zip(&self.cells) {
            *o = (v * 1e3).round().clamp(0.0, f64::from(u16::MAX - 1)) as u16;
        }
        out
    }

    /// Charge left, % (0 … 100).
    pub(crate) fn percent(&self) -> i8 {
        (self.remaining * 100.0).round().clamp(0.0, 100.0) as i8
    }

    /// Current, cA (−1: not measured).
    pub(crate) fn centiamps(&self) -> i16 {
        self.current.map_or(-1, |a| {
            (a * 100.0).round().clamp(0.0, f64::from(i16::MAX)) as i16
        })
    }
}
