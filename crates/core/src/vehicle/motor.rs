//! The DC motor of the paper's eq. (6).

use crate::params::{ParamError, positive};

/// A voltage-driven DC motor with its rotor (paper eq. 6):
///
/// `I_m Ω̇ = M_S (U − Ω/Ω_idle)`, with the normalised voltage `U ∈ [0, 1]`
/// (1 = the voltage at which the unloaded motor spins at `Ω_idle`).
///
/// With `I_m = M_S t_c / Ω_idle` this is the first-order lag
/// `t_c Ω̇ = Ω_idle U − Ω`. Both ways of giving a motor (passport values, or
/// idle speed and time constant) end in this one form, so they give the same
/// run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motor {
    idle_speed: f64,
    time_constant: f64,
    max_speed: f64,
}

impl Motor {
    /// A motor given by its idle speed `Ω_idle` [rad/s] and time constant
    /// `t_c` (s).
    ///
    /// # Errors
    /// A [`ParamError`] naming `motor.idle_speed` or `motor.time_constant`
    /// when one is not finite and positive.
    pub fn from_time_constant(idle_speed: f64, time_constant: f64) -> Result<Self, ParamError> {
        let idle_speed = positive("motor.idle_speed", idle_speed)?;
        let time_constant = positive("motor.time_constant", time_constant)?;
        Ok(Self {
            idle_speed,
            time_constant,
            max_speed: idle_speed,
        })
    }

    /// A motor given by its passport values: rotor inertia `I_m` [kg·m²],
    /// starting (stall) torque `M_S` [N·m] and idle speed `Ω_idle` [rad/s].
    /// The time constant is `t_c = I_m Ω_idle / M_S`.
    ///
    /// ```
    /// # use quatcopter_core::vehicle::Motor;
    /// let m = Motor::from_passport(2.0e-5, 0.4, 1000.0).unwrap();
    /// assert!((m.time_constant() - 0.05).abs() < 1e-15);
    /// ```
    ///
    /// # Errors
    /// A [`ParamError`] naming the field that is not finite and positive.
    pub fn from_passport(
        inertia: f64,
        starting_torque: f64,
        idle_speed: f64,
    ) -> Result<Self, ParamError> {
        let inertia = positive("motor.inertia", inertia)?;
        let starting_torque = positive("motor.starting_torque", starting_torque)?;
        let idle_speed = positive("motor.idle_speed", idle_speed)?;
        Self::from_time_constant(idle_speed, inertia * idle_speed / starting_torque)
    }

    /// Caps the speed the controller may ask for (`Ω_max`, rad/s); by default
    /// it is `Ω_idle`, the speed at full voltage.
    ///
    /// # Errors
    /// `motor.max_speed` when not finite and positive, or above `Ω_idle`
    /// (no voltage in `[0, 1]` reaches it).
    pub fn with_max_speed(mut self, max_speed: f64) -> Result<Self, ParamError> {
        positive("motor.max_speed", max_speed)?;
        if max_speed > self.idle_speed {
            return Err(ParamError::new(
                "motor.max_speed",
                format!(
                    "{max_speed} rad/s is above idle_speed {} rad/s, which full voltage cannot exceed",
                    self.idle_speed
                ),
            ));
        }
        self.max_speed = max_speed;
        Ok(self)
    }

    /// `Ω_idle`, rad/s: the unloaded speed at `U = 1`.
    #[must_use]
    pub fn idle_speed(&self) -> f64 {
        self.idle_speed
    }

    /// `t_c`, s.
    #[must_use]
    pub fn time_constant(&self) -> f64 {
        self.time_constant
    }

    /// `Ω_max`, rad/s: the largest speed the mixer asks for.
    #[must_use]
    pub fn max_speed(&self) -> f64 {
        self.max_speed
    }

    /// `Ω̇ = (Ω_idle U − Ω) / t_c`, rad/s², for one motor (eq. 6).
    #[must_use]
    #[inline]
    pub fn acceleration(&self, voltage: f64, speed: f64) -> f64 {
        (self.idle_speed * voltage - speed) / self.time_constant
    }
}
