//! The motors: the paper's voltage-driven DC motor (eq. 6), or a motor
//! behind an ESC given by its measured command → thrust curve, with a rise
//! and a fall time constant.

use crate::params::{ParamError, non_negative, positive};

/// How a motor turns its command into rotor speed.
///
/// Both laws are a first-order lag towards a steady speed `Ω_ss(u)`,
/// `Ω̇ = (Ω_ss(u) − Ω) / τ`; they differ in `Ω_ss` and `τ`:
///
/// - [`MotorLaw::Dc`], the paper's eq. (6): `I_m Ω̇ = M_S (U − Ω/Ω_idle)`,
///   i.e. `Ω_ss = Ω_idle U` and `τ = t_c = I_m Ω_idle / M_S`, the same
///   either way the rotor speeds up or slows down;
/// - [`MotorLaw::Curve`]: the thrust a rotor gives in steady state at the
///   normalised command `u ∈ [0, 1]` is a polynomial measured on a thrust
///   stand or identified in flight, `T(u) = a₀ + a₁u + a₂u²` (N per
///   rotor, as Bitcraze measure the Crazyflie's and l2f gives its vehicles),
///   so with eq. (3)'s `T = kΩ²` the steady speed is
///   `Ω_ss(u) = √(T(u)/k)`; and an ESC drives the rotor up faster than the
///   air slows it down: `τ = τ_rise` while `Ω_ss > Ω`, `τ_fall` otherwise
///   (the Crazyflie's 0.055 s and 0.25 s).
///
/// With a battery, a motor sees the fraction `V/V_ref` of the voltage its
/// figures were taken at, and its steady speed scales by it
/// (`vehicle/battery.rs`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MotorLaw {
    /// The paper's DC motor, eq. (6).
    Dc {
        /// `Ω_idle`, rad/s: the unloaded speed at `U = 1`.
        idle_speed: f64,
        /// `t_c`, s.
        time_constant: f64,
    },
    /// A measured command → thrust curve behind an ESC.
    Curve(ThrustCurve),
}

/// A motor's steady thrust as a polynomial in its normalised command,
/// `T(u) = a₀ + a₁u + a₂u²` (N per rotor, `u ∈ [0, 1]`), with its rise
/// and fall time constants; the rotor's thrust coefficient `k` turns it
/// into a steady speed, `Ω_ss(u)² = T(u)/k = s₀ + s₁u + s₂u²`, `s = a/k`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThrustCurve {
    thrust: [f64; 3],
    k: f64,
    squares: [f64; 3],
    rise: f64,
    fall: f64,
}

impl ThrustCurve {
    /// The curve `T(u) = a₀ + a₁u + a₂u²` (`thrust = [a₀, a₁, a₂]`, N) of a
    /// rotor of thrust coefficient `k` (N/(rad/s)²), with the time
    /// constants `rise` and `fall` (s).
    ///
    /// # Errors
    /// `motor.thrust_curve` unless every coefficient is finite, `a₀ ≥ 0`
    /// (no rotor pulls down at idle), and `T` rises over `[0, 1]`
    /// (`T'(0) = a₁ ≥ 0`, `T'(1) = a₁ + 2a₂ ≥ 0`, `T(1) > T(0)`), so each
    /// thrust in `[T(0), T(1)]` has one command; `thrust_coefficient`,
    /// `motor.rise_time_constant`, `motor.fall_time_constant` unless finite
    /// and positive.
    pub fn new(thrust: [f64; 3], k: f64, rise: f64, fall: f64) -> Result<Self, ParamError> {
        const KEY: &str = "motor.thrust_curve";
        for a in thrust {
            if !a.is_finite() {
                return Err(ParamError::new(
                    KEY,
                    format!("every coefficient must be finite, got {thrust:?}"),
                ));
            }
        }
        let [a0, a1, a2] = thrust;
        non_negative(KEY, a0).map_err(|_| {
            ParamError::new(
                KEY,
                format!("a₀ = {a0} N: a rotor at idle cannot pull down"),
            )
        })?;
        if a1 < 0.0 || a1 + 2.0 * a2 < 0.0 || a1 + a2 <= 0.0 {
            return Err(ParamError::new(
                KEY,
                format!(
                    "T(u) = {a0} + {a1} u + {a2} u² must rise over u in [0, 1] (a₁ ≥ 0, a₁ + 2a₂ ≥ 0, a₁ + a₂ > 0), so that each thrust has one command"
                ),
            ));
        }
        positive("thrust_coefficient", k)?;
        positive("motor.rise_time_constant", rise)?;
        positive("motor.fall_time_constant", fall)?;
        Ok(Self {
            thrust,
            k,
            squares: [a0 / k, a1 / k, a2 / k],
            rise,
            fall,
        })
    }

    /// `[a₀, a₁, a₂]`, N.
    #[must_use]
    pub fn thrust(&self) -> [f64; 3] {
        self.thrust
    }

    /// The rotor's `k` it was made for, N/(rad/s)².
    #[must_use]
    pub fn thrust_coefficient(&self) -> f64 {
        self.k
    }

    /// `[s₀, s₁, s₂] = [a₀, a₁, a₂] / k`, (rad/s)².
    #[must_use]
    pub fn squares(&self) -> [f64; 3] {
        self.squares
    }

    /// `τ_rise`, s.
    #[must_use]
    pub fn rise(&self) -> f64 {
        self.rise
    }

    /// `τ_fall`, s.
    #[must_use]
    pub fn fall(&self) -> f64 {
        self.fall
    }
}

/// `Ω_ss(u) = √(s₀ + s₁u + s₂u²)`, rad/s (the curve's steady speed).
#[inline(always)]
pub(crate) fn curve_speed<T: crate::math::Real>(s: &nalgebra::Vector3<T>, u: T) -> T {
    (s.x + (s.y + s.z * u) * u).max(T::splat(0.0)).sqrt()
}

/// The command `u ∈ [0, 1]` whose steady speed is `speed` (rad/s) on the
/// curve `Ω_ss² = s₀ + s₁u + s₂u²`: the root of `s₂u² + s₁u − d = 0`,
/// `d = Ω² − s₀`, written `u = 2d / (s₁ + √(s₁² + 4s₂d))` (no cancellation,
/// and exact when `s₂ = 0`); 0 below the idle speed `√s₀`, 1 above full.
#[inline(always)]
pub(crate) fn curve_command<T: crate::math::Real>(s: &nalgebra::Vector3<T>, speed: T) -> T {
    let (zero, one) = (T::splat(0.0), T::splat(1.0));
    let w = speed.max(zero);
    let d = w * w - s.x;
    let root = (s.y * s.y + T::splat(4.0) * s.z * d).max(zero).sqrt();
    let u = (T::splat(2.0) * d) / (s.y + root);
    T::select(d.gt(zero), u, zero).clamp(zero, one)
}

/// A vehicle's motor (the four are identical): its [`MotorLaw`] and the
/// largest speed the controller may ask of it.
///
/// Both ways of giving the paper's motor (passport values, or idle speed
/// and time constant) end in the one form of eq. (6), `t_c Ω̇ = Ω_idle U − Ω`,
/// so they give the same run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motor {
    law: MotorLaw,
    max_speed: f64,
}

impl Motor {
    /// The paper's motor given by its idle speed `Ω_idle` [rad/s] and time
    /// constant `t_c` (s).
    ///
    /// # Errors
    /// A [`ParamError`] naming `motor.idle_speed` or `motor.time_constant`
    /// when one is not finite and positive.
    pub fn from_time_constant(idle_speed: f64, time_constant: f64) -> Result<Self, ParamError> {
        let idle_speed = positive("motor.idle_speed", idle_speed)?;
        let time_constant = positive("motor.time_constant", time_constant)?;
        Ok(Self {
            law: MotorLaw::Dc {
                idle_speed,
                time_constant,
            },
            max_speed: idle_speed,
        })
    }

    /// The paper's motor given by its passport values: rotor inertia `I_m`
    /// [kg·m²], starting (stall) torque `M_S` [N·m] and idle speed `Ω_idle`
    /// [rad/s]. The time constant is `t_c = I_m Ω_idle / M_S`.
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

    /// A motor behind an ESC, by its measured [`ThrustCurve`].
    ///
    /// ```
    /// # use quatcopter_core::vehicle::{Motor, ThrustCurve};
    /// // T(u) = 8 u² N on a rotor of k = 8e-6 N/(rad/s)²: 1000 rad/s at full command.
    /// let curve = ThrustCurve::new([0.0, 0.0, 8.0], 8e-6, 0.0125, 0.025).unwrap();
    /// let m = Motor::from_thrust_curve(curve);
    /// assert!((m.idle_speed() - 1000.0).abs() < 1e-9);
    /// assert!((m.steady_speed(0.5) - 500.0).abs() < 1e-9);
    /// assert!((m.command_for(500.0) - 0.5).abs() < 1e-12);
    /// assert_eq!(m.time_constant(), 0.0125); // the faster of the two
    /// ```
    #[must_use]
    pub fn from_thrust_curve(curve: ThrustCurve) -> Self {
        let mut m = Self {
            law: MotorLaw::Curve(curve),
            max_speed: 0.0,
        };
        m.max_speed = m.idle_speed();
        m
    }

    /// Caps the speed the controller may ask for (`Ω_max`, rad/s); by default
    /// it is the speed at full command ([`Motor::idle_speed`]).
    ///
    /// # Errors
    /// `motor.max_speed` when not finite and positive, or above the speed at
    /// full command (no command in `[0, 1]` reaches it).
    pub fn with_max_speed(mut self, max_speed: f64) -> Result<Self, ParamError> {
        positive("motor.max_speed", max_speed)?;
        let full = self.idle_speed();
        if max_speed > full {
            return Err(ParamError::new(
                "motor.max_speed",
                match self.law {
                    MotorLaw::Dc { .. } => format!(
                        "{max_speed} rad/s is above idle_speed {full} rad/s, which full voltage cannot exceed"
                    ),
                    MotorLaw::Curve(_) => format!(
                        "{max_speed} rad/s is above {full} rad/s, the speed at full command √(T(1)/k) of thrust_curve, which no command exceeds"
                    ),
                },
            ));
        }
        self.max_speed = max_speed;
        Ok(self)
    }

    /// How it turns its command into speed.
    #[must_use]
    pub fn law(&self) -> &MotorLaw {
        &self.law
    }

    /// The measured curve, for a motor that has one.
    #[must_use]
    pub fn thrust_curve(&self) -> Option<&ThrustCurve> {
        match &self.law {
            MotorLaw::Curve(c) => Some(c),
            MotorLaw::Dc { .. } => None,
        }
    }

    /// The steady speed at full command, rad/s: `Ω_idle` of eq. (6) (the
    /// unloaded speed at `U = 1`), or `√(T(1)/k)` of a curve.
    #[must_use]
    pub fn idle_speed(&self) -> f64 {
        self.steady_speed(1.0)
    }

    /// The shortest time constant, s: `t_c` of eq. (6), or the smaller of a
    /// curve's rise and fall (what a step must resolve).
    #[must_use]
    pub fn time_constant(&self) -> f64 {
        self.rise_time_constant().min(self.fall_time_constant())
    }

    /// `τ` while the rotor speeds up, s (`t_c` for eq. 6).
    #[must_use]
    pub fn rise_time_constant(&self) -> f64 {
        match self.law {
            MotorLaw::Dc { time_constant, .. } => time_constant,
            MotorLaw::Curve(c) => c.rise,
        }
    }

    /// `τ` while it slows down, s (`t_c` for eq. 6).
    #[must_use]
    pub fn fall_time_constant(&self) -> f64 {
        match self.law {
            MotorLaw::Dc { time_constant, .. } => time_constant,
            MotorLaw::Curve(c) => c.fall,
        }
    }

    /// `Ω_max`, rad/s: the largest speed the mixer asks for.
    #[must_use]
    pub fn max_speed(&self) -> f64 {
        self.max_speed
    }

    /// `Ω_ss(u)`, rad/s: the speed command `u` holds in steady state, at
    /// the motor's reference voltage.
    #[must_use]
    pub fn steady_speed(&self, command: f64) -> f64 {
        match &self.law {
            MotorLaw::Dc { idle_speed, .. } => idle_speed * command,
            MotorLaw::Curve(c) => curve_speed(&nalgebra::Vector3::from(c.squares), command),
        }
    }

    /// The command `u ∈ [0, 1]` that holds `speed` (rad/s) in steady state
    /// (clamped: 0 below the curve's idle, 1 beyond full command): the
    /// hover throttle at the hover speed.
    #[must_use]
    pub fn command_for(&self, speed: f64) -> f64 {
        match &self.law {
            MotorLaw::Dc { idle_speed, .. } => (speed / idle_speed).clamp(0.0, 1.0),
            MotorLaw::Curve(c) => curve_command(&nalgebra::Vector3::from(c.squares), speed),
        }
    }

    /// `Ω̇ = (Ω_ss(u) − Ω) / τ`, rad/s², for one motor at command `u` and
    /// speed `Ω` (eq. 6 for the DC motor; `τ` the rise or fall time
    /// constant for a curve).
    #[must_use]
    #[inline]
    pub fn acceleration(&self, command: f64, speed: f64) -> f64 {
        let target = self.steady_speed(command);
        let tau = if target > speed {
            self.rise_time_constant()
        } else {
            self.fall_time_constant()
        };
        (target - speed) / tau
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_curves_command_inverts_its_speed_over_the_whole_range() {
        // The Crazyflie 2.1 curve of l2f (N per rotor).
        let curve =
            ThrustCurve::new([0.003_525, 0.014_373, 0.092_230], 2.27e-8, 0.0555, 0.2494).unwrap();
        let m = Motor::from_thrust_curve(curve);
        for i in 0..=100 {
            let u = f64::from(i) / 100.0;
            let w = m.steady_speed(u);
            assert!((m.command_for(w) - u).abs() < 1e-12, "u = {u}");
            let t = 2.27e-8 * w * w;
            let expect = 0.003_525 + 0.014_373 * u + 0.092_230 * u * u;
            assert!((t - expect).abs() < 1e-15, "T({u}) = {t}, curve {expect}");
        }
        // Below the idle speed √(a₀/k) no command holds it: 0; beyond full, 1.
        assert_eq!(m.command_for(100.0), 0.0);
        assert_eq!(m.command_for(1e6), 1.0);
        assert_eq!(m.command_for(-5.0), 0.0);
    }

    #[test]
    fn a_falling_curve_is_refused() {
        let e = ThrustCurve::new([0.02, -0.01, 0.1], 1e-8, 0.05, 0.2).unwrap_err();
        assert_eq!(e.field, "motor.thrust_curve");
        assert!(ThrustCurve::new([-0.01, 0.0, 0.1], 1e-8, 0.05, 0.2).is_err());
        assert!(ThrustCurve::new([0.0, 0.0, 0.0], 1e-8, 0.05, 0.2).is_err());
        // Concave but rising on [0, 1] is fine.
        assert!(ThrustCurve::new([0.0, 0.2, -0.05], 1e-8, 0.05, 0.2).is_ok());
    }

    #[test]
    fn the_lag_rises_and_falls_with_its_own_time_constants() {
        let curve = ThrustCurve::new([0.0, 0.0, 8.0], 8e-6, 0.0125, 0.025).unwrap();
        let m = Motor::from_thrust_curve(curve);
        // Towards 500 rad/s from 400 (rising) and from 600 (falling).
        assert!((m.acceleration(0.5, 400.0) - 100.0 / 0.0125).abs() < 1e-6);
        assert!((m.acceleration(0.5, 600.0) + 100.0 / 0.025).abs() < 1e-6);
        let dc = Motor::from_time_constant(1000.0, 0.05).unwrap();
        assert_eq!(dc.acceleration(0.5, 400.0), (500.0 - 400.0) / 0.05);
        assert_eq!(dc.rise_time_constant(), dc.fall_time_constant());
    }
}
