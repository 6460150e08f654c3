//! `[vehicle.battery]`: the pack that feeds the motors (off when absent).

use quatcopter_core::vehicle::{
    Battery as CoreBattery, BatterySpec, LIPO_CELL_CURVE, LIPO_NOMINAL_VOLTAGE,
};
use serde::{Deserialize, Serialize};

use crate::context::Ctx;
use crate::error::ScenarioError;

/// The empty voltage of a loaded cell by default, V: the Crazyflie
/// firmware's `PM_BAT_CRITICAL_LOW_VOLTAGE` (and its curve's 0 %).
pub const DEFAULT_EMPTY_VOLTAGE: f64 = 3.0;

/// `[vehicle.battery]` as the file gives it.
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawBattery {
    /// Cells in series.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cells: Option<u32>,
    /// mAh.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub capacity_mah: Option<f64>,
    /// Ω per cell.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cell_resistance: Option<f64>,
    /// V per cell at 0, 10, …, 100 % charge.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ocv_curve: Option<[f64; 11]>,
    /// V, the pack voltage the motor's figures hold at.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference_voltage: Option<f64>,
    /// State of charge at `t = 0`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial_soc: Option<f64>,
    /// V per loaded cell.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub empty_voltage: Option<f64>,
    /// Shaft power over electrical power.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motor_efficiency: Option<f64>,
    /// W.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub avionics_power: Option<f64>,
}

impl RawBattery {
    /// `self` over `base` (a preset's pack), key by key.
    #[must_use]
    pub(crate) fn over(&self, base: &RawBattery) -> RawBattery {
        RawBattery {
            cells: self.cells.or(base.cells),
            capacity_mah: self.capacity_mah.or(base.capacity_mah),
            cell_resistance: self.cell_resistance.or(base.cell_resistance),
            ocv_curve: self.ocv_curve.or(base.ocv_curve),
            reference_voltage: self.reference_voltage.or(base.reference_voltage),
            initial_soc: self.initial_soc.or(base.initial_soc),
            empty_voltage: self.empty_voltage.or(base.empty_voltage),
            motor_efficiency: self.motor_efficiency.or(base.motor_efficiency),
            avionics_power: self.avionics_power.or(base.avionics_power),
        }
    }
}

/// `[vehicle.battery]`, resolved.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Battery {
    /// Cells in series.
    pub cells: u32,
    /// mAh.
    pub capacity_mah: f64,
    /// Ω per cell.
    pub cell_resistance: f64,
    /// V per cell at 0, 10, …, 100 %.
    pub ocv_curve: [f64; 11],
    /// V.
    pub reference_voltage: f64,
    /// In `(0, 1]`.
    pub initial_soc: f64,
    /// V per loaded cell.
    pub empty_voltage: f64,
    /// In `(0, 1]`.
    pub motor_efficiency: f64,
    /// W.
    pub avionics_power: f64,
}

const KEY: &str = "vehicle.battery";

/// The pack `b`, resolved and built.
pub(crate) fn resolve(
    b: &RawBattery,
    cx: &Ctx<'_>,
) -> Result<(Battery, CoreBattery), ScenarioError> {
    let need = |key: &str, x: Option<f64>, what: &str| {
        x.ok_or_else(|| cx.error(KEY, format!("missing key `{key}` ({what})")))
    };
    let Some(cells) = b.cells else {
        return Err(cx.error(KEY, "missing key `cells` (a whole number: cells in series)"));
    };
    let capacity_mah = need("capacity_mah", b.capacity_mah, "mAh")?;
    let cell_resistance = need("cell_resistance", b.cell_resistance, "Ω per cell")?;
    let motor_efficiency = need(
        "motor_efficiency",
        b.motor_efficiency,
        "shaft power over electrical power, in (0, 1]",
    )?;
    let resolved = Battery {
        cells,
        capacity_mah,
        cell_resistance,
        ocv_curve: b.ocv_curve.unwrap_or(LIPO_CELL_CURVE),
        reference_voltage: b
            .reference_voltage
            .unwrap_or(f64::from(cells) * LIPO_NOMINAL_VOLTAGE),
        initial_soc: b.initial_soc.unwrap_or(1.0),
        empty_voltage: b.empty_voltage.unwrap_or(DEFAULT_EMPTY_VOLTAGE),
        motor_efficiency,
        avionics_power: b.avionics_power.unwrap_or(0.0),
    };
    cx.each(
        "vehicle.battery.ocv_curve",
        resolved.ocv_curve,
        Ctx::positive,
    )?;
    let core = CoreBattery::new(BatterySpec {
        cells: resolved.cells,
        capacity_mah: resolved.capacity_mah,
        cell_resistance: resolved.cell_resistance,
        curve: resolved.ocv_curve,
        reference_voltage: resolved.reference_voltage,
        initial_soc: resolved.initial_soc,
        empty_voltage: resolved.empty_voltage,
        motor_efficiency: resolved.motor_efficiency,
        avionics_power: resolved.avionics_power,
    })
    .map_err(|e| cx.param("vehicle", e))?;
    Ok((resolved, core))
}
