//! A battery pack feeding the motors: state of charge, an open-circuit
//! voltage curve, internal resistance, so the voltage sags under load.
//!
//! The model (a Thevenin cell without its RC branch, as PX4's battery
//! estimate and most multirotor simulators take it), for `n` cells in
//! series of capacity `Q` (C), state of charge `s ∈ [0, 1]`:
//!
//! - open-circuit voltage `E(s) = n · e(s)`, `e` the cell's curve, linear
//!   between its values at `s = 0, 0.1, …, 1`;
//! - internal resistance `R = n · r` (`r` per cell);
//! - the load is a power `P` (W): the motors' shaft power over their
//!   efficiency `η`, `Σᵢ Qᵢ Ωᵢ / η` with `Qᵢ = b Ωᵢ²` the rotor's drag
//!   torque of eq. (3), plus the avionics' constant `P_av`;
//! - the current that delivers `P` through `R`: `P = V I`, `V = E − R I`, so
//!   `I = (E − √(E² − 4RP)) / (2R)`, written `I = 2P / (E + √(E² − 4RP))`
//!   (exact at `R = 0`: `I = P/E`); when `E² < 4RP` no current delivers `P`
//!   (the pack collapses);
//! - `ṡ = −I / Q`.
//!
//! The run samples it once per physics step, at the step's start, and holds
//! the voltage and current over the step, as it holds the motor commands:
//! `s ← s − I Δt / Q`, the energy `+= V I Δt`, the charge `+= I Δt`. A
//! motor rated at the reference voltage `V_ref` sees `V / V_ref` of it
//! ([`crate::vehicle::MotorLaw`]).

use crate::params::{ParamError, non_negative, positive};

/// The open-circuit voltage of one LiPo cell at `s = 0, 0.1, …, 1`, V: the
/// Crazyflie firmware's table for its 250 mAh cell (`bat671723HS25C` in
/// `src/hal/src/pm_stm32f4.c`, 0 % to 90 %) and a full charge of 4.20 V.
pub const LIPO_CELL_CURVE: [f64; 11] = [
    3.00, 3.78, 3.83, 3.87, 3.89, 3.92, 3.96, 4.00, 4.04, 4.10, 4.20,
];

/// A LiPo cell's nominal voltage, V (what a pack's "4S 14.8 V" counts).
pub const LIPO_NOMINAL_VOLTAGE: f64 = 3.7;

/// A battery pack's parameters, validated once ([`Battery::new`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Battery {
    cells: u32,
    capacity: f64,
    cell_resistance: f64,
    curve: [f64; 11],
    reference_voltage: f64,
    initial_soc: f64,
    empty_voltage: f64,
    motor_efficiency: f64,
    avionics_power: f64,
}

/// What a [`Battery`] is made of (the scenario's `[vehicle.battery]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BatterySpec {
    /// Cells in series.
    pub cells: u32,
    /// Capacity, mAh.
    pub capacity_mah: f64,
    /// Internal resistance of one cell, Ω.
    pub cell_resistance: f64,
    /// A cell's open-circuit voltage at `s = 0, 0.1, …, 1`, V.
    pub curve: [f64; 11],
    /// The pack voltage the motor's figures hold at, V.
    pub reference_voltage: f64,
    /// State of charge at `t = 0`, in `(0, 1]`.
    pub initial_soc: f64,
    /// A loaded cell below this is empty, V.
    pub empty_voltage: f64,
    /// Shaft power over electrical power of motor and ESC, in `(0, 1]`.
    pub motor_efficiency: f64,
    /// The avionics' constant draw, W.
    pub avionics_power: f64,
}

impl Battery {
    /// The pack of `spec`.
    ///
    /// ```
    /// # use quatcopter_core::vehicle::{Battery, BatterySpec, LIPO_CELL_CURVE};
    /// let b = Battery::new(BatterySpec {
    ///     cells: 4, capacity_mah: 5000.0, cell_resistance: 0.005,
    ///     curve: LIPO_CELL_CURVE, reference_voltage: 14.8, initial_soc: 1.0,
    ///     empty_voltage: 3.5, motor_efficiency: 0.75, avionics_power: 5.0,
    /// }).unwrap();
    /// assert_eq!(b.open_circuit_voltage(1.0, 4), 16.8);
    /// assert!((b.open_circuit_voltage(0.55, 4) - 4.0 * 3.94).abs() < 1e-12);
    /// // 300 W through 20 mΩ from 16.8 V: I = 2P / (E + √(E² − 4RP)).
    /// let (v, i) = b.draw(300.0, 1.0, 4).unwrap();
    /// assert!((v * i - 300.0).abs() < 1e-9 && (16.8 - 0.02 * i - v).abs() < 1e-12);
    /// ```
    ///
    /// # Errors
    /// A [`ParamError`] naming the `battery.*` key out of range: `cells` at
    /// least 1, the capacity, resistance ≥ 0, reference voltage, efficiency
    /// in `(0, 1]`, the initial state of charge in `(0, 1]`, the avionics'
    /// power ≥ 0, the curve positive and not falling with charge, the empty
    /// voltage below the full cell's.
    pub fn new(spec: BatterySpec) -> Result<Self, ParamError> {
        if spec.cells == 0 {
            return Err(ParamError::new("battery.cells", "must be at least 1"));
        }
        positive("battery.capacity_mah", spec.capacity_mah)?;
        non_negative("battery.cell_resistance", spec.cell_resistance)?;
        for (i, v) in spec.curve.iter().enumerate() {
            positive("battery.ocv_curve", *v)?;
            if i > 0 && *v < spec.curve[i - 1] {
                return Err(ParamError::new(
                    "battery.ocv_curve",
                    format!(
                        "a cell's voltage cannot fall as it charges: {} V at {} % after {} V at {} %",
                        v,
                        10 * i,
                        spec.curve[i - 1],
                        10 * (i - 1)
                    ),
                ));
            }
        }
        positive("battery.reference_voltage", spec.reference_voltage)?;
        let unit = |key: &'static str, x: f64| {
            positive(key, x)?;
            if x > 1.0 {
                return Err(ParamError::new(key, format!("must be in (0, 1], got {x}")));
            }
            Ok(x)
        };
        unit("battery.initial_soc", spec.initial_soc)?;
        unit("battery.motor_efficiency", spec.motor_efficiency)?;
        positive("battery.empty_voltage", spec.empty_voltage)?;
        if spec.empty_voltage >= spec.curve[10] {
            return Err(ParamError::new(
                "battery.empty_voltage",
                format!(
                    "{} V per cell is not below the full cell's {} V: the pack would be empty at once",
                    spec.empty_voltage, spec.curve[10]
                ),
            ));
        }
        non_negative("battery.avionics_power", spec.avionics_power)?;
        Ok(Self {
            cells: spec.cells,
            capacity: spec.capacity_mah * 3.6,
            cell_resistance: spec.cell_resistance,
            curve: spec.curve,
            reference_voltage: spec.reference_voltage,
            initial_soc: spec.initial_soc,
            empty_voltage: spec.empty_voltage,
            motor_efficiency: spec.motor_efficiency,
            avionics_power: spec.avionics_power,
        })
    }

    /// What it was made of.
    #[must_use]
    pub fn spec(&self) -> BatterySpec {
        BatterySpec {
            cells: self.cells,
            capacity_mah: self.capacity / 3.6,
            cell_resistance: self.cell_resistance,
            curve: self.curve,
            reference_voltage: self.reference_voltage,
            initial_soc: self.initial_soc,
            empty_voltage: self.empty_voltage,
            motor_efficiency: self.motor_efficiency,
            avionics_power: self.avionics_power,
        }
    }

    /// Cells in series.
    #[must_use]
    pub fn cells(&self) -> u32 {
        self.cells
    }

    /// `Q`, C.
    #[must_use]
    pub fn capacity(&self) -> f64 {
        self.capacity
    }

    /// `V_ref`, V.
    #[must_use]
    pub fn reference_voltage(&self) -> f64 {
        self.reference_voltage
    }

    /// State of charge at `t = 0`.
    #[must_use]
    pub fn initial_soc(&self) -> f64 {
        self.initial_soc
    }

    /// `η`.
    #[must_use]
    pub fn motor_efficiency(&self) -> f64 {
        self.motor_efficiency
    }

    /// `P_av`, W.
    #[must_use]
    pub fn avionics_power(&self) -> f64 {
        self.avionics_power
    }

    /// The empty voltage of `cells` loaded cells, V.
    #[must_use]
    pub fn empty_voltage(&self, cells: u32) -> f64 {
        f64::from(cells) * self.empty_voltage
    }

    /// `E(s) = n e(s)` of `cells` working cells, V (`s` clamped to `[0, 1]`).
    #[must_use]
    pub fn open_circuit_voltage(&self, soc: f64, cells: u32) -> f64 {
        let x = (soc.clamp(0.0, 1.0)) * 10.0;
        let i = (x.floor() as usize).min(9);
        let f = x - i as f64;
        let e = self.curve[i] + (self.curve[i + 1] - self.curve[i]) * f;
        f64::from(cells) * e
    }

    /// `R = n r` of `cells` working cells, Ω.
    #[must_use]
    pub fn resistance(&self, cells: u32) -> f64 {
        f64::from(cells) * self.cell_resistance
    }

    /// The state of charge at which `cells` working cells delivering
    /// `current` (A) reach their empty voltage: the lowest `s` with
    /// `E(s) − R I ≥ n V_empty` (0 if even an empty pack holds it, 1 if a
    /// full one does not).
    #[must_use]
    pub fn empty_soc(&self, current: f64, cells: u32) -> f64 {
        let n = f64::from(cells);
        // Per cell: e(s) ≥ V_empty + r I.
        let need = self.empty_voltage + self.cell_resistance * current;
        if n == 0.0 || need > self.curve[10] {
            return 1.0;
        }
        if need <= self.curve[0] {
            return 0.0;
        }
        let i = (0..10).find(|&i| self.curve[i + 1] >= need).unwrap_or(9);
        let (a, b) = (self.curve[i], self.curve[i + 1]);
        let f = if b > a { (need - a) / (b - a) } else { 0.0 };
        (i as f64 + f) / 10.0
    }

    /// `P = P_shaft / η + P_av`, W, for the motors' shaft power `P_shaft`.
    #[must_use]
    pub fn electrical_power(&self, shaft_power: f64) -> f64 {
        shaft_power / self.motor_efficiency + self.avionics_power
    }

    /// The terminal voltage and current `(V, I)` delivering `power` (W) at
    /// state of charge `soc` from `cells` working cells, or `None` when the
    /// pack cannot deliver it (`E² < 4RP`).
    #[must_use]
    pub fn draw(&self, power: f64, soc: f64, cells: u32) -> Option<(f64, f64)> {
        let e = self.open_circuit_voltage(soc, cells);
        let r = self.resistance(cells);
        let discriminant = e * e - 4.0 * r * power;
        if discriminant.is_nan() || discriminant < 0.0 || cells == 0 {
            return None;
        }
        let current = 2.0 * power / (e + discriminant.sqrt());
        Some((e - r * current, current))
    }
}

/// A battery while it flies: its state and its totals.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BatteryState {
    /// State of charge, `[0, 1]` (below 0 only once empty).
    pub soc: f64,
    /// Cells still working.
    pub cells: u32,
    /// Terminal voltage over the step, V.
    pub voltage: f64,
    /// Current over the step, A.
    pub current: f64,
    /// `∫ V I dt`, J.
    pub energy: f64,
    /// `∫ I dt`, C.
    pub charge: f64,
    /// Whether it is empty (charge gone, voltage below empty, or collapsed).
    pub empty: bool,
}

impl BatteryState {
    /// A fresh pack at its initial charge, unloaded.
    #[must_use]
    pub fn new(battery: &Battery) -> Self {
        let soc = battery.initial_soc;
        Self {
            soc,
            cells: battery.cells,
            voltage: battery.open_circuit_voltage(soc, battery.cells),
            current: 0.0,
            energy: 0.0,
            charge: 0.0,
            empty: false,
        }
    }

    /// Loads the pack with `power` (W) for the step that starts now: its
    /// voltage and current, and whether it is empty (a collapse keeps the
    /// last voltage and draws nothing).
    pub fn load(&mut self, battery: &Battery, power: f64) {
        match battery.draw(power, self.soc, self.cells) {
            Some((v, i)) => {
                self.voltage = v;
                self.current = i;
                self.empty = self.soc <= 0.0 || v < battery.empty_voltage(self.cells);
            }
            None => {
                self.current = 0.0;
                self.empty = true;
            }
        }
    }

    /// The step of `dt` (s) taken with the load of [`BatteryState::load`].
    pub fn advance(&mut self, battery: &Battery, dt: f64) {
        let q = self.current * dt;
        self.soc -= q / battery.capacity;
        self.charge += q;
        self.energy += self.voltage * q;
    }

    /// The voltage over the reference voltage: what a motor rated at it
    /// gets of its figures.
    #[must_use]
    pub fn ratio(&self, battery: &Battery) -> f64 {
        self.voltage / battery.reference_voltage
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pack(r: f64, curve: [f64; 11]) -> Battery {
        Battery::new(BatterySpec {
            cells: 3,
            capacity_mah: 1000.0,
            cell_resistance: r,
            curve,
            reference_voltage: 11.1,
            initial_soc: 1.0,
            empty_voltage: 3.0,
            motor_efficiency: 0.8,
            avionics_power: 0.0,
        })
        .unwrap()
    }

    #[test]
    fn a_constant_power_from_an_ideal_linear_pack_follows_its_closed_form() {
        // e(s) = 3.2 + s (V per cell), R = 0: I = P/E, Q dE = −3 P dt / E per
        // unit s, so E(t)² = E(0)² − 2 · 3 · P t / Q (3 cells, de/ds = 1 V).
        let curve: [f64; 11] = core::array::from_fn(|i| 3.2 + i as f64 / 10.0);
        let b = pack(0.0, curve);
        let mut s = BatteryState::new(&b);
        let (p, dt) = (50.0, 0.001);
        let steps = 100_000; // 100 s
        for _ in 0..steps {
            s.load(&b, p);
            s.advance(&b, dt);
        }
        let t = steps as f64 * dt;
        let e0 = 3.0 * 4.2;
        let expect = (e0 * e0 - 2.0 * 3.0 * p * t / b.capacity()).sqrt();
        let e = b.open_circuit_voltage(s.soc, 3);
        assert!(
            (e - expect).abs() < 1e-5,
            "E = {e} V, closed form {expect} V"
        );
        // Every step delivers P: the energy is P t (rounding only).
        assert!((s.energy - p * t).abs() < 1e-9 * p * t);
    }

    #[test]
    fn a_flat_pack_gives_energy_equal_to_its_charge_times_its_voltage() {
        let b = pack(0.0, [3.7; 11]);
        let mut s = BatteryState::new(&b);
        for k in 0..10_000 {
            s.load(&b, 20.0 + (k % 7) as f64);
            s.advance(&b, 0.001);
        }
        assert!((s.energy - s.charge * 11.1).abs() < 1e-12 * s.energy);
        assert!((s.soc - (1.0 - s.charge / b.capacity())).abs() < 1e-12);
    }

    #[test]
    fn the_voltage_sags_by_the_current_through_the_resistance() {
        let b = pack(0.01, LIPO_CELL_CURVE);
        let (v, i) = b.draw(100.0, 0.5, 3).unwrap();
        let e = 3.0 * 3.92;
        assert!((v - (e - 0.03 * i)).abs() < 1e-12 && (v * i - 100.0).abs() < 1e-9);
        // Beyond E² / 4R no current delivers the power.
        assert!(b.draw(e * e / 0.12 * 1.0001, 0.5, 3).is_none());
        let mut s = BatteryState::new(&b);
        s.load(&b, 1e6);
        assert!(s.empty);
    }
}
