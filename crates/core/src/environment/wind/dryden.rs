//! Continuous Dryden turbulence (MIL-F-8785C, low altitude), sampled exactly.
//!
//! # The model
//! MIL-F-8785C (sec. 3.7.2) defines the turbulence velocities `u, v, w` by
//! their spatial one-sided spectra (Ω in rad/m, `∫₀^∞ Φ dΩ = σ²`):
//!
//! - `Φ_u(Ω) = σ_u² (2 L_u/π) / (1 + (L_u Ω)²)`
//! - `Φ_v(Ω) = σ_v² (L_v/π) (1 + 3 (L_v Ω)²) / (1 + (L_v Ω)²)²`, `Φ_w` alike
//!   with `L_w, σ_w`.
//!
//! With the low-altitude forms (h in feet, 10 ft ≤ h ≤ 1000 ft):
//! `L_w = h`, `L_u = L_v = h / (0.177 + 0.000823 h)^1.2`,
//! `σ_w = 0.1 W20`, `σ_u/σ_w = σ_v/σ_w = 1 / (0.177 + 0.000823 h)^0.4`, with
//! `W20` the wind speed at 20 ft (6 m). Scale lengths are converted to metres
//! (1 ft = 0.3048 m); the intensities are ratios of `W20`, so any speed unit
//! carries through. The same forms are on MATLAB's "Dryden Wind Turbulence
//! Model (Continuous)" page (its MIL-F-8785C option). Altitudes outside
//! 10–1000 ft are clamped into it.
//!
//! # Frozen turbulence and the frame
//! Taylor's hypothesis: the field is frozen and carried past the vehicle at
//! the advection speed `V` [m/s], so `ω = V Ω` and, in time (one-sided, per
//! rad/s), `Φ_u(ω) = σ_u² (2T_u/π) / (1 + (T_u ω)²)` with `T = L/V`, and
//! likewise for `v, w`. `V` is a parameter (the scenario uses the mean wind
//! speed, with a floor of 1 m/s for calm air: Taylor's hypothesis says
//! nothing at `V → 0`, and the floor keeps the time scales finite). `u` is
//! along the horizontal `direction` χ (the mean wind's), `v` horizontal,
//! 90° to its left, `w` up: `wind_i = (u cosχ − v sinχ, u sinχ + v cosχ, w)`.
//!
//! # Shaping filters, sampled exactly
//! - `u`: `T ẋ = −x + √(2T) η` (η unit white noise) has unit variance and
//!   the `u` spectrum shape; sampled at `h`:
//!   `x_{k+1} = a x_k + √(1 − a²) n_k`, `a = e^{−h/T}` (exact).
//! - `v, w`: `H(s) = (1 + √3 T s) / (1 + T s)²` as two lags,
//!   `T ż₁ = −z₁ + √T η`, `T ż₂ = −z₂ + z₁`, output
//!   `y = √3 z₁ + (1 − √3) z₂ = z₂ + √3 T ż₂`, whose stationary variance is
//!   exactly 1 (stationary covariance `P = [[1/2, 1/4], [1/4, 1/4]]`). The
//!   step is the exact one: `z_{k+1} = e^{Ah} z_k + n_k`,
//!   `e^{Ah} = e^{−h/T} [[1, 0], [h/T, 1]]`, `n_k ~ N(0, Q)` with
//!   `Q = ∫₀^h e^{Aτ} B Bᵀ e^{Aᵀτ} dτ` in closed form (below).
//!
//! Each component is `σ` times its unit-variance filter output. The filter
//! states start in their stationary distribution, so the statistics hold
//! from `t = 0`. When the altitude follows the vehicle, `T` and `σ` are
//! recomputed each step; the states keep unit variance through the change.
//!
//! # Noise
//! One `ChaCha8Rng` seeded with `sim.seed` on stream [`DRYDEN_STREAM`]; per
//! step it draws five standard normals, in the order `u`, `v₁`, `v₂`, `w₁`,
//! `w₂` (after the initial draw of the stationary states in the same order).

use core::f64::consts::PI;

use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

use crate::params::{ParamError, positive};

/// The random stream of the Dryden turbulence: ASCII "wind".
pub const DRYDEN_STREAM: u64 = 0x7769_6e64;

/// Feet in metres.
const FOOT: f64 = 0.3048;

/// Where the scale lengths and intensities are evaluated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DrydenAltitude {
    /// A fixed altitude, m.
    Fixed(f64),
    /// The vehicle's altitude at each step.
    Vehicle,
}

/// Dryden turbulence parameters, resolved.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrydenConfig {
    wind_speed_6m: f64,
    altitude: DrydenAltitude,
    direction: f64,
    advection_speed: f64,
    seed: u64,
}

impl DrydenConfig {
    /// `W20` [m/s, ≥ 0], the altitude rule, the direction χ of the `u` axis
    /// [rad from +x, counter-clockwise], the advection speed `V` [m/s, > 0]
    /// and the seed (`sim.seed`).
    ///
    /// # Errors
    /// `wind_speed_6m`, `altitude`, `direction` or `airspeed` out of range.
    pub fn new(
        wind_speed_6m: f64,
        altitude: DrydenAltitude,
        direction: f64,
        advection_speed: f64,
        seed: u64,
    ) -> Result<Self, ParamError> {
        if !(wind_speed_6m.is_finite() && wind_speed_6m >= 0.0) {
            return Err(ParamError::new(
                "wind_speed_6m",
                format!("must be a finite speed >= 0 m/s, got {wind_speed_6m}"),
            ));
        }
        if let DrydenAltitude::Fixed(h) = altitude {
            positive("altitude", h)?;
        }
        if !direction.is_finite() {
            return Err(ParamError::new("direction", "must be finite"));
        }
        positive("airspeed", advection_speed)?;
        Ok(Self {
            wind_speed_6m,
            altitude,
            direction,
            advection_speed,
            seed,
        })
    }

    /// `W20`, m/s.
    #[must_use]
    pub fn wind_speed_6m(&self) -> f64 {
        self.wind_speed_6m
    }
    /// The advection speed `V`, m/s.
    #[must_use]
    pub fn advection_speed(&self) -> f64 {
        self.advection_speed
    }
    /// χ, rad.
    #[must_use]
    pub fn direction(&self) -> f64 {
        self.direction
    }
    /// The altitude rule.
    #[must_use]
    pub fn altitude(&self) -> DrydenAltitude {
        self.altitude
    }

    /// The seed of its noise stream.
    #[must_use]
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The same turbulence drawn from `seed`.
    #[must_use]
    pub fn with_seed(self, seed: u64) -> Self {
        Self { seed, ..self }
    }
}

/// Intensities [m/s] and scale lengths (m) at one altitude.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrydenScales {
    /// `σ_u, σ_v, σ_w`, m/s.
    pub sigma: Vector3<f64>,
    /// `L_u, L_v, L_w`, m.
    pub length: Vector3<f64>,
}

impl DrydenScales {
    /// MIL-F-8785C low altitude at `altitude` (m) (clamped to 10–1000 ft)
    /// for `W20` = `wind_speed_6m` [m/s].
    #[must_use]
    pub fn low_altitude(altitude: f64, wind_speed_6m: f64) -> Self {
        Self::at_feet(feet(altitude), wind_speed_6m)
    }

    /// At `h` ft (already clamped to 10–1000 ft).
    fn at_feet(h: f64, wind_speed_6m: f64) -> Self {
        let base = 0.177 + 0.000823 * h;
        let l_u = h / base.powf(1.2) * FOOT;
        let sigma_w = 0.1 * wind_speed_6m;
        let sigma_u = sigma_w / base.powf(0.4);
        Self {
            sigma: Vector3::new(sigma_u, sigma_u, sigma_w),
            length: Vector3::new(l_u, l_u, h * FOOT),
        }
    }

    /// The one-sided temporal spectrum of component `axis` (0 = u, 1 = v,
    /// 2 = w) at `omega` [rad/s] for advection speed `v` [m/s]:
    /// (m/s)² per rad/s, `∫₀^∞ Φ dω = σ²`.
    #[must_use]
    pub fn spectrum(&self, axis: usize, omega: f64, v: f64) -> f64 {
        let t = self.length[axis] / v;
        let s2 = self.sigma[axis] * self.sigma[axis];
        let x = (t * omega) * (t * omega);
        if axis == 0 {
            s2 * 2.0 * t / PI / (1.0 + x)
        } else {
            s2 * t / PI * (1.0 + 3.0 * x) / ((1.0 + x) * (1.0 + x))
        }
    }
}

/// `altitude` (m) in feet, clamped to the 10–1000 ft of the low-altitude
/// forms: the scales depend on the altitude through this alone.
fn feet(altitude: f64) -> f64 {
    (altitude / FOOT).clamp(10.0, 1000.0)
}

/// One step of the two-lag filter: transition and noise factor.
#[derive(Debug, Clone, Copy, PartialEq)]
struct SecondOrder {
    decay: f64,
    coupling: f64,
    /// Lower Cholesky factor of `Q`: `[l11, l21, l22]`.
    chol: [f64; 3],
}

impl SecondOrder {
    fn new(t: f64, h: f64) -> Self {
        let beta = 2.0 / t;
        let (i0, i1, i2) = (moment(0, h, beta), moment(1, h, beta), moment(2, h, beta));
        // Q = (g/T)² [[I0, I1/T], [I1/T, I2/T²]] with g² = T.
        let q11 = i0 / t;
        let q21 = i1 / (t * t);
        let q22 = i2 / (t * t * t);
        let l11 = q11.sqrt();
        let l21 = q21 / l11;
        let l22 = (q22 - l21 * l21).max(0.0).sqrt();
        Self {
            decay: (-h / t).exp(),
            coupling: h / t,
            chol: [l11, l21, l22],
        }
    }
}

/// `∫₀^h τⁿ e^{−βτ} dτ`, by its series for small `βh` (where the closed
/// forms cancel) and in closed form otherwise.
fn moment(n: i32, h: f64, beta: f64) -> f64 {
    let x = beta * h;
    if x < 0.5 {
        // h^{n+1} Σ_k (−x)^k / (k! (n + k + 1))
        let mut term = 1.0;
        let mut sum = 0.0;
        for k in 0..30 {
            sum += term / f64::from(n + k + 1);
            term *= -x / f64::from(k + 1);
        }
        h.powi(n + 1) * sum
    } else {
        let e = (-x).exp();
        match n {
            0 => -(-x).exp_m1() / beta,
            1 => (1.0 - e * (1.0 + x)) / (beta * beta),
            _ => (2.0 - e * (x * x + 2.0 * x + 2.0)) / (beta * beta * beta),
        }
    }
}

/// Filter coefficients for one step size and altitude.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Coefficients {
    scales: DrydenScales,
    u_decay: f64,
    u_noise: f64,
    v: SecondOrder,
    w: SecondOrder,
}

impl Coefficients {
    fn new(scales: DrydenScales, speed: f64, h: f64) -> Self {
        let t = scales.length / speed;
        let a = (-h / t.x).exp();
        Self {
            scales,
            u_decay: a,
            u_noise: (-(-2.0 * h / t.x).exp_m1()).sqrt(),
            v: SecondOrder::new(t.y, h),
            w: SecondOrder::new(t.z, h),
        }
    }
}

/// The turbulence generator: filter states and the noise stream.
#[derive(Debug, Clone)]
pub struct Dryden {
    config: DrydenConfig,
    rng: ChaCha8Rng,
    /// Unit-variance `u` state.
    u: f64,
    /// `[z₁, z₂]` of `v` and of `w`.
    v: [f64; 2],
    w: [f64; 2],
    /// Coefficients and the altitude (ft, clamped: what they depend on)
    /// and step they were computed for.
    coefficients: Option<(f64, f64, Coefficients)>,
    heading: (f64, f64),
}

const SQRT3: f64 = 1.732_050_807_568_877_2;

impl Dryden {
    /// A generator in its stationary state.
    #[must_use]
    pub fn new(config: &DrydenConfig) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
        rng.set_stream(DRYDEN_STREAM);
        let mut n = || -> f64 { rng.sample(StandardNormal) };
        // P = [[1/2, 1/4], [1/4, 1/4]] = L Lᵀ, L = [[√½, 0], [√⅛, √⅛]].
        let (a, b) = (0.5f64.sqrt(), 0.125f64.sqrt());
        let u = n();
        let mut pair = || {
            let (n1, n2) = (n(), n());
            [a * n1, b * n1 + b * n2]
        };
        let v = pair();
        let w = pair();
        Self {
            config: *config,
            rng,
            u,
            v,
            w,
            coefficients: None,
            heading: config.direction.sin_cos(),
        }
    }

    /// The altitude the scales are taken at, ft (clamped), for a vehicle
    /// at `altitude` (m).
    fn feet_for(&self, altitude: f64) -> f64 {
        feet(match self.config.altitude {
            DrydenAltitude::Fixed(a) => a,
            DrydenAltitude::Vehicle => altitude,
        })
    }

    fn coefficients(&mut self, altitude: f64, h: f64) -> Coefficients {
        let ft = self.feet_for(altitude);
        match self.coefficients {
            Some((a, step, c)) if a == ft && step == h => c,
            _ => {
                let scales = DrydenScales::at_feet(ft, self.config.wind_speed_6m);
                let c = Coefficients::new(scales, self.config.advection_speed, h);
                self.coefficients = Some((ft, h, c));
                c
            }
        }
    }

    /// The scales at `altitude` (m) under this generator's altitude rule
    /// (those of the last step when the clamped altitude is the same).
    #[must_use]
    pub fn scales(&self, altitude: f64) -> DrydenScales {
        let ft = self.feet_for(altitude);
        match &self.coefficients {
            Some((a, _, c)) if *a == ft => c.scales,
            _ => DrydenScales::at_feet(ft, self.config.wind_speed_6m),
        }
    }

    /// The turbulence velocity now, at the vehicle's `altitude` (m): m/s,
    /// inertial.
    #[must_use]
    #[inline]
    pub fn velocity(&self, altitude: f64) -> Vector3<f64> {
        let sigma = self.scales(altitude).sigma;
        let u = sigma.x * self.u;
        let v = sigma.y * (SQRT3 * self.v[0] + (1.0 - SQRT3) * self.v[1]);
        let w = sigma.z * (SQRT3 * self.w[0] + (1.0 - SQRT3) * self.w[1]);
        let (s, c) = self.heading;
        Vector3::new(u * c - v * s, u * s + v * c, w)
    }

    /// Advances the filters by `h` (s) (exact discretisation), with the scales
    /// taken at `altitude` (m).
    pub fn advance(&mut self, h: f64, altitude: f64) {
        let c = self.coefficients(altitude, h);
        let mut n = || -> f64 { self.rng.sample(StandardNormal) };
        let nu = n();
        let (v1, v2, w1, w2) = (n(), n(), n(), n());
        self.u = c.u_decay * self.u + c.u_noise * nu;
        self.v = step2(&c.v, self.v, v1, v2);
        self.w = step2(&c.w, self.w, w1, w2);
    }
}

fn step2(f: &SecondOrder, z: [f64; 2], n1: f64, n2: f64) -> [f64; 2] {
    let [l11, l21, l22] = f.chol;
    [
        f.decay * z[0] + l11 * n1,
        f.decay * (f.coupling * z[0] + z[1]) + l21 * n1 + l22 * n2,
    ]
}
