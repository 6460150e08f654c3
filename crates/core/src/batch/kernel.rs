//! The CPU builds of the batch's step: the same code compiled three times,
//! for AVX-512, AVX2 and the baseline, one chosen at run time.
//!
//! The lane type's plain loops ([`V`](crate::math::V)) become one AVX-512
//! instruction (or two AVX2 ones) where the work is inlined into a function
//! compiled with that feature. Each build is two such functions: `steps`,
//! the flight ([`Steps`], whatever the [`Command`]: one copy of the flight
//! per build), and `sense`, the sensors and the EKF it calls. Kept apart,
//! each build's optimisation stays quick (one function holding both took
//! minutes to compile). All builds compute the same bits (no fused
//! multiply-add: the target features enable wider registers, not other
//! arithmetic).

use nalgebra::Vector4;

use super::block::{self, Block, Build, Command};
use crate::dynamics::{Exogenous, Plant, State};
use crate::math::lanes::{M, V};
use crate::sim::SensingRun;

/// A build of the batch's step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Kernel {
    /// 512-bit registers: one instruction per lane operation (x86-64 with
    /// AVX-512F).
    Avx512,
    /// 256-bit registers: two instructions per lane operation (x86-64 with
    /// AVX2).
    Avx2,
    /// The target's baseline (SSE2 on x86-64): four.
    Baseline,
}

impl Kernel {
    /// Every build, the widest first.
    pub const ALL: [Kernel; 3] = [Self::Avx512, Self::Avx2, Self::Baseline];

    /// The widest build this CPU runs.
    #[must_use]
    pub fn detect() -> Self {
        Self::ALL
            .into_iter()
            .find(|k| k.is_available())
            .unwrap_or(Self::Baseline)
    }

    /// Whether this CPU runs the build.
    #[must_use]
    pub fn is_available(self) -> bool {
        match self {
            Self::Baseline => true,
            #[cfg(target_arch = "x86_64")]
            Self::Avx512 => std::arch::is_x86_feature_detected!("avx512f"),
            #[cfg(target_arch = "x86_64")]
            Self::Avx2 => std::arch::is_x86_feature_detected!("avx2"),
            #[cfg(not(target_arch = "x86_64"))]
            _ => false,
        }
    }

    /// Its name in reports: `avx512f`, `avx2`, `baseline`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Avx512 => "avx512f",
            Self::Avx2 => "avx2",
            Self::Baseline => "baseline",
        }
    }
}

impl core::fmt::Display for Kernel {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

/// `steps` steps of each of `blocks`, blocks `first..` of their batch, on
/// `command` (one block at a time: its data stays in cache over the
/// steps).
pub(crate) struct Steps<'a> {
    pub blocks: &'a mut [Block],
    pub first: usize,
    pub dt: f64,
    pub steps: u64,
    pub command: Command<'a>,
}

impl Steps<'_> {
    /// The steps, inlined into the build `B`.
    #[inline(always)]
    fn work<B: Build>(&mut self) {
        for (j, b) in self.blocks.iter_mut().enumerate() {
            for _ in 0..self.steps {
                block::step::<B>(b, self.first + j, self.dt, self.command);
            }
        }
    }
}

/// A build: the module `$name` with its `steps` (the flight inlined, bar
/// the sensing) and `sense` (the sensors and the estimator inlined), both
/// compiled with the target features `$($feature)?`. One function holding
/// both made the optimisation of a build take minutes.
macro_rules! build {
    ($name:ident $(, $feature:literal)?) => {
        mod $name {
            use super::*;

            $(#[target_feature(enable = $feature)])?
            pub(super) fn steps(w: &mut Steps<'_>) {
                w.work::<This>();
            }

            $(#[target_feature(enable = $feature)])?
            #[inline(never)]
            #[allow(clippy::too_many_arguments)]
            fn sense(
                sensing: &mut SensingRun<V>,
                lanes: M,
                ticks: &[u64],
                state: &State<V>,
                effectiveness: Option<&Vector4<V>>,
                plant: &Plant<V>,
                exogenous: Option<(&Exogenous<V>, M)>,
            ) {
                sensing.update_in(lanes, ticks, state, effectiveness, plant, exogenous);
            }

            /// This build, for [`Steps::work`].
            struct This;

            impl Build for This {
                #[inline(always)]
                fn sense(
                    sensing: &mut SensingRun<V>,
                    lanes: M,
                    ticks: &[u64],
                    state: &State<V>,
                    effectiveness: Option<&Vector4<V>>,
                    plant: &Plant<V>,
                    exogenous: Option<(&Exogenous<V>, M)>,
                ) {
                    #[allow(unused_unsafe)]
                    // SAFETY: `This` is used only by `steps`, which runs
                    // only where the CPU has the build's features.
                    unsafe {
                        sense(sensing, lanes, ticks, state, effectiveness, plant, exogenous)
                    }
                }
            }
        }
    };
}

#[cfg(target_arch = "x86_64")]
build!(avx512, "avx512f");
#[cfg(target_arch = "x86_64")]
build!(avx2, "avx2");
build!(baseline);

/// Does `w` with the build `kernel`, or returns `false` (doing nothing)
/// when this CPU lacks it.
pub(crate) fn run_with(kernel: Kernel, w: &mut Steps<'_>) -> bool {
    if !kernel.is_available() {
        return false;
    }
    match kernel {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: the CPU has AVX-512F (`is_available` checked it).
        Kernel::Avx512 => unsafe { avx512::steps(w) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: the CPU has AVX2 (`is_available` checked it).
        Kernel::Avx2 => unsafe { avx2::steps(w) },
        _ => baseline::steps(w),
    }
    true
}

/// Does `w` with the widest build this CPU runs.
pub(crate) fn run(w: &mut Steps<'_>) {
    run_with(Kernel::detect(), w);
}
