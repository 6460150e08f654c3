//! Fixed-step classical Runge–Kutta (RK4), generic over the state.

use core::ops::{Add, Mul};

/// A state an explicit integrator can advance: `x + h·ẋ`.
pub trait OdeState: Sized {
    /// The time derivative, a vector space over `f64`.
    type Derivative: Copy + Add<Output = Self::Derivative> + Mul<f64, Output = Self::Derivative>;

    /// `x + h·d`, the plain Euler update of the stages and of the step.
    #[must_use]
    fn advanced(&self, d: &Self::Derivative, h: f64) -> Self;

    /// The step's result back on the state's manifold (a unit quaternion
    /// renormalised, say); the identity by default.
    ///
    /// [`rk4`] projects once, at the end of the step: the stages stay the
    /// plain `x + h·k` of the classical method, so a steady spin lags by
    /// exactly RK4's own phase error (`tests/suite/physics.rs`), and the
    /// three stages pay no projection.
    #[must_use]
    #[inline(always)]
    fn projected(self) -> Self {
        self
    }
}

/// One classical RK4 step of size `h` for `ẋ = f(x)`:
/// `x₁ = P(x + h/6 (k₁ + 2k₂ + 2k₃ + k₄))`, with the stages
/// `k₁ = f(x)`, `k₂ = f(x + h/2 k₁)`, `k₃ = f(x + h/2 k₂)`, `k₄ = f(x + h k₃)`
/// and `P` the projection [`OdeState::projected`] (once per step).
///
/// Inputs held over the step (zero-order hold) are captured by `f`. Local
/// error `O(h⁵)`, no allocation.
///
/// ```
/// # use quatcopter_core::dynamics::{OdeState, rk4_step};
/// #[derive(Clone, Copy)]
/// struct X(f64);
/// impl OdeState for X {
///     type Derivative = f64;
///     fn advanced(&self, d: &f64, h: f64) -> X { X(self.0 + d * h) }
/// }
/// // ẋ = −x from 1 for 1 s in 10 steps: e⁻¹ to RK4 accuracy.
/// let mut x = X(1.0);
/// for _ in 0..10 { x = rk4_step(&x, 0.1, |s: &X| -s.0); }
/// assert!((x.0 - (-1.0f64).exp()).abs() < 1e-6);
/// ```
#[must_use]
#[inline(always)]
pub fn rk4_step<S: OdeState>(x: &S, h: f64, f: impl FnMut(&S) -> S::Derivative) -> S {
    rk4(x, h, Closure(f))
}

/// [`rk4_step`] for any [`VectorField`] (the simulation loop's plant, whose
/// derivative is inlined into each stage).
#[must_use]
#[inline(always)]
pub fn rk4<S: OdeState>(x: &S, h: f64, mut f: impl VectorField<S>) -> S {
    let k1 = f.at(x);
    let k2 = f.at(&x.advanced(&k1, 0.5 * h));
    let k3 = f.at(&x.advanced(&k2, 0.5 * h));
    let k4 = f.at(&x.advanced(&k3, h));
    let k = (k1 + k4 + (k2 + k3) * 2.0) * (1.0 / 6.0);
    x.advanced(&k, h).projected()
}

/// `f` of `ẋ = f(x)`, for [`rk4`].
pub trait VectorField<S: OdeState> {
    /// `f(x)`.
    fn at(&mut self, x: &S) -> S::Derivative;
}

/// A closure as a [`VectorField`].
struct Closure<F>(F);

impl<S: OdeState, F: FnMut(&S) -> S::Derivative> VectorField<S> for Closure<F> {
    #[inline(always)]
    fn at(&mut self, x: &S) -> S::Derivative {
        (self.0)(x)
    }
}
