//! The battery as SYS_STATUS and BATTERY_STATUS report it: the one place
//! both messages read it from.
//!
//! A vehicle with `[vehicle.battery]` reports the world's battery (the
//! snapshot's [`BatteryView`]: the loaded pack's voltage split evenly over
//! its working cells, its current, its state of charge, the charge and
//! energy drawn). A vehicle without one (the paper's scenarios) reports a
//! documented constant: a full 4S LiPo pack (4 × 4.2 V = 16.8 V, 100 %,
//! current unknown), so a ground station that insists on a battery sees a
//! healthy one.

use crate::world::{BatteryView, Snapshot};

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
    /// Charge drawn, C, and energy drawn, J (`None`: not measured).
    pub(crate) drawn: Option<(f64, f64)>,
    /// Whether it is empty (the run stopped on it).
    pub(crate) empty: bool,
}

impl Battery {
    /// The battery of snapshot `s`: the world's, or a full 4S pack when
    /// the vehicle has none.
    pub(crate) fn of(s: &Snapshot) -> Self {
        match &s.vehicle.battery {
            Some(b) => Self::modelled(b),
            None => Self {
                cells: vec![FULL_CELL; CELLS],
                remaining: 1.0,
                current: None,
                drawn: None,
                empty: false,
            },
        }
    }

    /// The world's battery `b`.
    fn modelled(b: &BatteryView) -> Self {
        let n = b.cells.max(1) as usize;
        Self {
            cells: vec![b.voltage / n as f64; n],
            remaining: b.soc.clamp(0.0, 1.0),
            current: Some(b.current),
            drawn: Some((b.charge, b.energy)),
            empty: b.empty,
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

    /// Charge drawn, mAh (−1: not measured), as BATTERY_STATUS's
    /// `current_consumed`.
    pub(crate) fn consumed_mah(&self) -> i32 {
        self.drawn.map_or(-1, |(c, _)| {
            (c / 3.6).round().clamp(0.0, f64::from(i32::MAX)) as i32
        })
    }

    /// Energy drawn, hJ (−1: not measured), as BATTERY_STATUS's
    /// `energy_consumed`.
    pub(crate) fn consumed_hectojoules(&self) -> i32 {
        self.drawn.map_or(-1, |(_, e)| {
            (e / 100.0).round().clamp(0.0, f64::from(i32::MAX)) as i32
        })
    }
}
