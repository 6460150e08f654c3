//! The EKF's 15 × 15 error covariance, stored by its 3 × 3 blocks.
//!
//! The error state is five 3-vectors (`δr, δv, δθ, δb_a, δb_g`), and the
//! prediction's transition `Φ` is block-sparse, so `P` is kept as the 15
//! blocks of its upper block triangle (`P_ji = P_ijᵀ`, symmetric by
//! construction) and `Φ P Φᵀ` is formed block by block: about 500
//! multiplications where the dense product takes 6 750.

use nalgebra::{Matrix3, SMatrix};

use crate::math::lanes::Lanes;
use crate::math::real::{Real, select};
use crate::math::vector::{mat3_mul, mat3_mul_t, mat3_t};

/// Error-state groups.
pub(crate) const GROUPS: usize = 5;

/// The index of block `(i, j)`, `i ≤ j`, in the upper block triangle.
const fn slot(i: usize, j: usize) -> usize {
    i * GROUPS - i * (i + 1) / 2 + j
}

/// A symmetric 15 × 15 matrix by its upper 3 × 3 blocks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Covariance<T: Real> {
    blocks: [Matrix3<T>; 15],
}

impl<T: Real> Covariance<T> {
    /// The diagonal matrix with `diag[g]` on the three entries of group `g`.
    pub fn diagonal(diag: [T; GROUPS]) -> Self {
        let zero = T::splat(0.0);
        let mut blocks = [Matrix3::from_element(zero); 15];
        for (g, d) in diag.iter().enumerate() {
            blocks[slot(g, g)] = Matrix3::from_diagonal_element(*d);
        }
        Self { blocks }
    }

    /// Block `(i, j)` (the transpose of `(j, i)` below the diagonal).
    #[inline(always)]
    pub fn block(&self, i: usize, j: usize) -> Matrix3<T> {
        if i <= j {
            self.blocks[slot(i, j)]
        } else {
            mat3_t(&self.blocks[slot(j, i)])
        }
    }

    /// Entry `(r, c)`.
    #[inline(always)]
    pub fn get(&self, r: usize, c: usize) -> T {
        let (r, c) = if r / 3 <= c / 3 { (r, c) } else { (c, r) };
        self.blocks[slot(r / 3, c / 3)][(r % 3, c % 3)]
    }

    /// `Φ P Φᵀ` for the prediction's transition (rows and columns in the
    /// order `δr, δv, δθ, δb_a, δb_g`):
    ///
    /// ```text
    /// Φ = [ I  I·dt  0   0   0    ]
    ///     [ 0  I     A   B   0    ]
    ///     [ 0  0     C   0  −I·dt ]
    ///     [ 0  0     0   I   0    ]
    ///     [ 0  0     0   0   I    ]
    /// ```
    ///
    /// With `M = Φ P` by block rows (`M₀ⱼ = P₀ⱼ + dt P₁ⱼ`,
    /// `M₁ⱼ = P₁ⱼ + A P₂ⱼ + B P₃ⱼ`, `M₂ⱼ = C P₂ⱼ − dt P₄ⱼ`, `M₃ⱼ = P₃ⱼ`,
    /// `M₄ⱼ = P₄ⱼ`), the upper blocks of `M Φᵀ` are `P'ᵢ₀ = Mᵢ₀ + dt Mᵢ₁`,
    /// `P'ᵢ₁ = Mᵢ₁ + Mᵢ₂ Aᵀ + Mᵢ₃ Bᵀ`, `P'ᵢ₂ = Mᵢ₂ Cᵀ − dt Mᵢ₄`, `P'ᵢ₃ = Mᵢ₃`,
    /// `P'ᵢ₄ = Mᵢ₄`; the diagonal blocks are made symmetric.
    #[inline(always)]
    pub fn propagated(&self, a: &Matrix3<T>, b: &Matrix3<T>, c: &Matrix3<T>, dt: T) -> Self {
        let p = |i, j| self.block(i, j);
        let m0: [Matrix3<T>; 5] = core::array::from_fn(|j| p(0, j) + p(1, j) * dt);
        let m1 = |j| p(1, j) + mat3_mul(a, &p(2, j)) + mat3_mul(b, &p(3, j));
        let (m11, m12, m13, m14) = (m1(1), m1(2), m1(3), m1(4));
        let m2 = |j| mat3_mul(c, &p(2, j)) - p(4, j) * dt;
        let (m22, m23, m24) = (m2(2), m2(3), m2(4));
        let sym = |x: Matrix3<T>| (x + mat3_t(&x)) * T::splat(0.5);
        let mut blocks = self.blocks;
        blocks[slot(0, 0)] = sym(m0[0] + m0[1] * dt);
        blocks[slot(0, 1)] = m0[1] + mat3_mul_t(&m0[2], a) + mat3_mul_t(&m0[3], b);
        blocks[slot(1, 1)] = sym(m11 + mat3_mul_t(&m12, a) + mat3_mul_t(&m13, b));
        blocks[slot(0, 2)] = mat3_mul_t(&m0[2], c) - m0[4] * dt;
        blocks[slot(1, 2)] = mat3_mul_t(&m12, c) - m14 * dt;
        blocks[slot(2, 2)] = sym(mat3_mul_t(&m22, c) - m24 * dt);
        blocks[slot(0, 3)] = m0[3];
        blocks[slot(1, 3)] = m13;
        blocks[slot(2, 3)] = m23;
        blocks[slot(0, 4)] = m0[4];
        blocks[slot(1, 4)] = m14;
        blocks[slot(2, 4)] = m24;
        // P₃₃, P₃₄, P₄₄ are unchanged (M₃ⱼ = P₃ⱼ, M₄ⱼ = P₄ⱼ).
        Self { blocks }
    }

    /// Adds `q[g]` to the diagonal of group `g`.
    #[inline(always)]
    pub fn add_diagonal(&mut self, q: [T; GROUPS]) {
        for (g, v) in q.iter().enumerate() {
            let b = &mut self.blocks[slot(g, g)];
            for i in 0..3 {
                b[(i, i)] += *v;
            }
        }
    }

    /// `P h` for a measurement row `h` with the entries `h[k]` at the
    /// indices `at[k]` (zero elsewhere).
    #[inline(always)]
    pub fn times_sparse<const K: usize>(&self, at: [usize; K], h: [T; K]) -> [T; 15] {
        core::array::from_fn(|r| {
            let mut s = self.get(r, at[0]) * h[0];
            for k in 1..K {
                s += self.get(r, at[k]) * h[k];
            }
            s
        })
    }

    /// `(P − k phᵀ + (P − k phᵀ)ᵀ)/2`, entry by entry: the scalar update's
    /// covariance, kept symmetric.
    #[inline(always)]
    pub fn updated(&self, k: &[T; 15], ph: &[T; 15]) -> Self {
        let mut blocks = self.blocks;
        for i in 0..GROUPS {
            for j in i..GROUPS {
                let b = &mut blocks[slot(i, j)];
                for a in 0..3 {
                    for c in 0..3 {
                        let (r, col) = (3 * i + a, 3 * j + c);
                        let x = b[(a, c)];
                        b[(a, c)] = ((x - k[r] * ph[col]) + (x - k[col] * ph[r])) * T::splat(0.5);
                    }
                }
            }
        }
        Self { blocks }
    }

    /// `a` in the lanes `m` sets, `b` in the others.
    #[inline(always)]
    pub fn select(m: T::Mask, a: &Self, b: &Self) -> Self {
        Self {
            blocks: core::array::from_fn(|k| select(m, a.blocks[k], b.blocks[k])),
        }
    }
}

impl Covariance<f64> {
    /// The dense matrix.
    #[must_use]
    #[allow(clippy::wrong_self_convention)] // 1.8 kB: by reference
    pub fn to_matrix(&self) -> SMatrix<f64, 15, 15> {
        SMatrix::from_fn(|r, c| self.get(r, c))
    }
}

impl Lanes for Covariance<f64> {
    type Packed = Covariance<crate::math::lanes::V>;
    fn pack(l: [&Self; crate::math::lanes::LANES]) -> Self::Packed {
        Covariance {
            blocks: core::array::from_fn(|k| Lanes::pack(l.map(|x| &x.blocks[k]))),
        }
    }
    fn unpack(p: &Self::Packed, i: usize) -> Self {
        Covariance {
            blocks: core::array::from_fn(|k| <Matrix3<f64> as Lanes>::unpack(&p.blocks[k], i)),
        }
    }
    fn repack(p: &mut Self::Packed, i: usize, v: &Self) {
        for k in 0..15 {
            Lanes::repack(&mut p.blocks[k], i, &v.blocks[k]);
        }
    }
}
