//! Blocks with state: it advances once per control step of period `dt`.
//!
//! All work componentwise on up to four components (a scalar, a 3-vector or
//! a 4-vector); only the first `width` are used.

/// Simulink's Rate Limiter: the output moves towards the input by at most
/// `rising · dt` up and `falling · dt` down per step (`rising`, `falling`
/// in units per second, > 0). The first output is `initial`, if given,
/// limited towards the first input; without it, the first input itself.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RateLimiter {
    /// Largest rise per second.
    pub rising: f64,
    /// Largest fall per second (a positive number).
    pub falling: f64,
    /// Control period, s.
    pub dt: f64,
    /// The output before the first step, if given.
    pub initial: Option<[f64; 4]>,
    last: Option<[f64; 4]>,
}

impl RateLimiter {
    /// A limiter that has not stepped yet.
    #[must_use]
    pub fn new(rising: f64, falling: f64, dt: f64, initial: Option<[f64; 4]>) -> Self {
        Self {
            rising,
            falling,
            dt,
            initial,
            last: None,
        }
    }

    /// One step: `y_k = y_{k−1} + clamp(u_k − y_{k−1}, −falling·dt, rising·dt)`.
    pub fn step(&mut self, u: &[f64], y: &mut [f64]) {
        match self.last.or(self.initial) {
            None => y.copy_from_slice(u),
            Some(prev) => {
                for i in 0..u.len() {
                    let d = (u[i] - prev[i]).clamp(-self.falling * self.dt, self.rising * self.dt);
                    y[i] = prev[i] + d;
                }
            }
        }
        let mut last = [0.0; 4];
        last[..y.len()].copy_from_slice(y);
        self.last = Some(last);
    }
}

/// A first-order low-pass `τ ẏ = u − y`, discretised exactly for an input
/// held over the step: `y_k = y_{k−1} + α (u_k − y_{k−1})` with
/// `α = 1 − exp(−dt/τ)`. The first output is `initial` moved by that
/// rule, or the first input when no initial value is given (no start-up
/// transient).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LowPass {
    alpha: f64,
    initial: Option<[f64; 4]>,
    last: Option<[f64; 4]>,
}

impl LowPass {
    /// Time constant `τ` (s) (> 0), control period `dt` (s).
    #[must_use]
    pub fn new(time_constant: f64, dt: f64, initial: Option<[f64; 4]>) -> Self {
        Self {
            alpha: 1.0 - (-dt / time_constant).exp(),
            initial,
            last: None,
        }
    }

    /// One step.
    pub fn step(&mut self, u: &[f64], y: &mut [f64]) {
        match self.last.or(self.initial) {
            None => y.copy_from_slice(u),
            Some(prev) => {
                for i in 0..u.len() {
                    y[i] = prev[i] + self.alpha * (u[i] - prev[i]);
                }
            }
        }
        let mut last = [0.0; 4];
        last[..y.len()].copy_from_slice(y);
        self.last = Some(last);
    }
}

/// Simulink's Unit Delay, `y_k = u_{k−1}`, `y_0 = initial`: the block that
/// breaks a loop (its output does not depend on this step's input).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnitDelay {
    state: [f64; 4],
}

impl UnitDelay {
    /// A delay whose first output is `initial`.
    #[must_use]
    pub fn new(initial: [f64; 4]) -> Self {
        Self { state: initial }
    }

    /// The output of this step (the previous input).
    #[must_use]
    pub fn output(&self) -> &[f64; 4] {
        &self.state
    }

    /// Stores this step's input, the output of the next step.
    pub fn update(&mut self, u: &[f64]) {
        self.state[..u.len()].copy_from_slice(u);
    }
}

/// A discrete PID on the error `e` with output limits and anti-windup by
/// conditional integration (clamping):
///
/// `I_k = I_{k−1} + K_i e_k dt`, `D_k = K_d (e_k − e_{k−1}) / dt` (0 on
/// the first step), `y_k = clamp(K_p e_k + I_k + D_k, lower, upper)`.
///
/// When the unclamped output is beyond a limit and the error would drive it
/// further out, the integral is not advanced on that step, so it does not
/// wind up and the output leaves the limit as soon as the error turns.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pid {
    /// Proportional gain.
    pub kp: f64,
    /// Integral gain, 1/s.
    pub ki: f64,
    /// Derivative gain, s.
    pub kd: f64,
    /// Output limits (`−∞, ∞` for none).
    pub lower: f64,
    /// Upper output limit.
    pub upper: f64,
    /// Control period, s.
    pub dt: f64,
    integral: [f64; 4],
    previous: Option<[f64; 4]>,
}

impl Pid {
    /// A PID at rest (integral zero).
    #[must_use]
    pub fn new(kp: f64, ki: f64, kd: f64, lower: f64, upper: f64, dt: f64) -> Self {
        Self {
            kp,
            ki,
            kd,
            lower,
            upper,
            dt,
            integral: [0.0; 4],
            previous: None,
        }
    }

    /// The integral term `I` of each component.
    #[must_use]
    pub fn integral(&self) -> &[f64; 4] {
        &self.integral
    }

    /// One step on the error `e`.
    pub fn step(&mut self, e: &[f64], y: &mut [f64]) {
        for i in 0..e.len() {
            let p = self.kp * e[i];
            let d = match self.previous {
                Some(prev) => self.kd * (e[i] - prev[i]) / self.dt,
                None => 0.0,
            };
            let push = self.ki * e[i] * self.dt;
            let candidate = self.integral[i] + push;
            let raw = p + candidate + d;
            let clamped = raw.max(self.lower).min(self.upper);
            let winding = raw != clamped && (raw - clamped) * push > 0.0;
            if !winding {
                self.integral[i] = candidate;
            }
            y[i] = (p + self.integral[i] + d).max(self.lower).min(self.upper);
        }
        let mut prev = [0.0; 4];
        prev[..e.len()].copy_from_slice(e);
        self.previous = Some(prev);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rate_limiter_limits_both_ways_and_passes_the_first_input() {
        let mut r = RateLimiter::new(2.0, 1.0, 0.1, None);
        let mut y = [0.0];
        r.step(&[5.0], &mut y);
        assert_eq!(y, [5.0], "no initial value: the first input passes");
        r.step(&[10.0], &mut y);
        assert!((y[0] - 5.2).abs() < 1e-15, "rise limited to 2/s · 0.1 s");
        r.step(&[0.0], &mut y);
        assert!((y[0] - 5.1).abs() < 1e-15, "fall limited to 1/s · 0.1 s");
        r.step(&[5.12], &mut y);
        assert!((y[0] - 5.12).abs() < 1e-15, "a small step passes");
    }

    #[test]
    fn rate_limiter_starts_from_its_initial_value() {
        let mut r = RateLimiter::new(1.0, 1.0, 0.5, Some([0.0, 0.0, 0.0, 0.0]));
        let mut y = [0.0; 3];
        r.step(&[3.0, -3.0, 0.2], &mut y);
        assert_eq!(y, [0.5, -0.5, 0.2]);
    }

    #[test]
    fn low_pass_matches_the_exact_step_response() {
        let (tau, dt) = (0.2, 0.01);
        let mut f = LowPass::new(tau, dt, Some([0.0; 4]));
        let mut y = [0.0];
        for k in 1..=100 {
            f.step(&[1.0], &mut y);
            let exact = 1.0 - (-(k as f64) * dt / tau).exp();
            assert!(
                (y[0] - exact).abs() < 1e-12,
                "step {k}: {} vs {exact}",
                y[0]
            );
        }
    }

    #[test]
    fn low_pass_without_initial_value_starts_at_the_input() {
        let mut f = LowPass::new(1.0, 0.1, None);
        let mut y = [0.0; 3];
        f.step(&[1.0, 2.0, 3.0], &mut y);
        assert_eq!(y, [1.0, 2.0, 3.0]);
    }

    #[test]
    fn unit_delay_gives_its_initial_value_then_the_previous_input() {
        let mut d = UnitDelay::new([7.0, 8.0, 9.0, 0.0]);
        assert_eq!(&d.output()[..3], &[7.0, 8.0, 9.0]);
        d.update(&[1.0, 2.0, 3.0]);
        assert_eq!(&d.output()[..3], &[1.0, 2.0, 3.0]);
        d.update(&[4.0, 5.0, 6.0]);
        assert_eq!(&d.output()[..3], &[4.0, 5.0, 6.0]);
    }

    #[test]
    fn pid_terms_on_a_ramp_error() {
        let dt = 0.1;
        let mut pid = Pid::new(2.0, 0.5, 0.3, f64::NEG_INFINITY, f64::INFINITY, dt);
        let mut y = [0.0];
        pid.step(&[1.0], &mut y);
        // P 2, I 0.5·1·0.1, no D on the first step.
        assert!((y[0] - 2.05).abs() < 1e-15);
        pid.step(&[2.0], &mut y);
        // P 4, I 0.05 + 0.1, D 0.3·(2 − 1)/0.1.
        assert!((y[0] - (4.0 + 0.15 + 3.0)).abs() < 1e-12, "{}", y[0]);
    }

    #[test]
    fn pid_anti_windup_stops_the_integral_at_the_limit() {
        let dt = 0.01;
        let mut pid = Pid::new(1.0, 10.0, 0.0, -1.0, 1.0, dt);
        let mut y = [0.0];
        // A large error for 10 s: the output sits at the limit.
        for _ in 0..1000 {
            pid.step(&[5.0], &mut y);
            assert!(y[0] <= 1.0);
        }
        assert_eq!(y[0], 1.0);
        // P alone is 5 > 1 from the first step, so the integral never grew.
        assert_eq!(pid.integral()[0], 0.0);
        // The error turns: the output leaves the limit on that very step.
        pid.step(&[-0.5], &mut y);
        assert!((y[0] - (-0.5 - 0.05)).abs() < 1e-12, "{}", y[0]);
    }

    #[test]
    fn pid_integrates_up_to_the_limit_and_no_further() {
        let mut pid = Pid::new(0.0, 1.0, 0.0, -10.0, 10.0, 0.5);
        let mut y = [0.0];
        for _ in 0..4 {
            pid.step(&[1.0], &mut y);
        }
        assert!((y[0] - 2.0).abs() < 1e-15);
        // Integrating up to the limit, then holding it there.
        for _ in 0..100 {
            pid.step(&[1.0], &mut y);
        }
        assert_eq!(y[0], 10.0);
        assert_eq!(pid.integral()[0], 10.0);
    }
}
