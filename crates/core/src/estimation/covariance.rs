//! The EKF's 15 × 15 error covariance, stored by its 3 × 3 blocks.
//!
//! The error state is five 3-vectors (`δr, δv, δθ, δb_a, δb_g`), and the
//! prediction's transition `Φ` is block-sparse, so `P` is kept as the 15
//! blocks of its upper block triangle (`P_ji = P_ijᵀ`, symmetric by
//! construction) and `Φ P Φᵀ` is formed block by block: about 500
//! multiplications where the dense product takes 6 750.

use nalgebra::{Matrix3, SMatrix};

use crate::math::lanes::Lanes;
use crate::math::real::{Real, matrix, select};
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

    /// `P ← Φ P Φᵀ + diag(q)` in the lanes `m` (the others unchanged), in
    /// place, for the prediction's transition over an interval `dt` (rows
    /// and columns in the order `δr, δv, δθ, δb_a, δb_g`) and the noise
    /// `q[g]` added to the diagonal of group `g`:
    ///
    /// ```text
    /// Φ = [ I  I·dt  0   0   0 ]
    ///     [ 0  I     A   B   0 ]
    ///     [ 0  0     C   0   D ]
    ///     [ 0  0     0   I   0 ]
    ///     [ 0  0     0   0   I ]
    /// ```
    ///
    /// With `M = Φ P` by block rows (`M₀ⱼ = P₀ⱼ + dt P₁ⱼ`,
    /// `M₁ⱼ = P₁ⱼ + A P₂ⱼ + B P₃ⱼ`, `M₂ⱼ = C P₂ⱼ + D P₄ⱼ`, `M₃ⱼ = P₃ⱼ`,
    /// `M₄ⱼ = P₄ⱼ`), the upper blocks of `M Φᵀ` are `P'ᵢ₀ = Mᵢ₀ + dt Mᵢ₁`,
    /// `P'ᵢ₁ = Mᵢ₁ + Mᵢ₂ Aᵀ + Mᵢ₃ Bᵀ`, `P'ᵢ₂ = Mᵢ₂ Cᵀ + Mᵢ₄ Dᵀ`, `P'ᵢ₃ = Mᵢ₃`,
    /// `P'ᵢ₄ = Mᵢ₄`; the diagonal blocks are made symmetric. Every new block
    /// is a function of `M` alone, so `M` is formed first and the blocks
    /// are then overwritten where they stand (no copy of `P`).
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub fn propagate_in(
        &mut self,
        m: T::Mask,
        a: &Matrix3<T>,
        b: &Matrix3<T>,
        c: &Matrix3<T>,
        d: &Matrix3<T>,
        dt: T,
        q: [T; GROUPS],
    ) {
        // Named functions, not closures: the batch needs all of this inlined
        // (see `math::real::matrix`), and closures used many times are not.
        let (m00, m01, m02, m03, m04) = (
            self.m0(dt, 0),
            self.m0(dt, 1),
            self.m0(dt, 2),
            self.m0(dt, 3),
            self.m0(dt, 4),
        );
        let (m11, m12, m13, m14) = (
            self.m1(a, b, 1),
            self.m1(a, b, 2),
            self.m1(a, b, 3),
            self.m1(a, b, 4),
        );
        let (m22, m23, m24) = (self.m2(c, d, 2), self.m2(c, d, 3), self.m2(c, d, 4));
        self.put(m, 0, 0, sym(&plus(&m00, &scaled(&m01, dt))));
        self.put(
            m,
            0,
            1,
            plus(&plus(&m01, &mat3_mul_t(&m02, a)), &mat3_mul_t(&m03, b)),
        );
        self.put(
            m,
            1,
            1,
            sym(&plus(
                &plus(&m11, &mat3_mul_t(&m12, a)),
                &mat3_mul_t(&m13, b),
            )),
        );
        self.put(m, 0, 2, plus(&mat3_mul_t(&m02, c), &mat3_mul_t(&m04, d)));
        self.put(m, 1, 2, plus(&mat3_mul_t(&m12, c), &mat3_mul_t(&m14, d)));
        self.put(
            m,
            2,
            2,
            sym(&plus(&mat3_mul_t(&m22, c), &mat3_mul_t(&m24, d))),
        );
        self.put(m, 0, 3, m03);
        self.put(m, 1, 3, m13);
        self.put(m, 2, 3, m23);
        self.put(m, 0, 4, m04);
        self.put(m, 1, 4, m14);
        self.put(m, 2, 4, m24);
        // P₃₃, P₃₄, P₄₄ are unchanged (M₃ⱼ = P₃ⱼ, M₄ⱼ = P₄ⱼ).
        for (g, v) in q.iter().enumerate() {
            let block = &mut self.blocks[slot(g, g)];
            for i in 0..3 {
                let x = block[(i, i)];
                block[(i, i)] = T::select(m, x + *v, x);
            }
        }
    }

    /// `M₀ⱼ = P₀ⱼ + dt P₁ⱼ`.
    #[inline(always)]
    fn m0(&self, dt: T, j: usize) -> Matrix3<T> {
        plus(&self.block(0, j), &scaled(&self.block(1, j), dt))
    }

    /// `M₁ⱼ = P₁ⱼ + A P₂ⱼ + B P₃ⱼ`.
    #[inline(always)]
    fn m1(&self, a: &Matrix3<T>, b: &Matrix3<T>, j: usize) -> Matrix3<T> {
        let ap = mat3_mul(a, &self.block(2, j));
        plus(
            &plus(&self.block(1, j), &ap),
            &mat3_mul(b, &self.block(3, j)),
        )
    }

    /// `M₂ⱼ = C P₂ⱼ + D P₄ⱼ`.
    #[inline(always)]
    fn m2(&self, c: &Matrix3<T>, d: &Matrix3<T>, j: usize) -> Matrix3<T> {
        plus(
            &mat3_mul(c, &self.block(2, j)),
            &mat3_mul(d, &self.block(4, j)),
        )
    }

    /// Block `(i, j)`, `i ≤ j`, set to `x` in the lanes `m`.
    #[inline(always)]
    fn put(&mut self, m: T::Mask, i: usize, j: usize, x: Matrix3<T>) {
        let block = &mut self.blocks[slot(i, j)];
        *block = select(m, x, *block);
    }

    /// `P h` for a measurement row `h` with the entries `h[k]` at the
    /// indices `at[k]` (zero elsewhere).
    #[inline(always)]
    pub fn times_sparse<const K: usize>(&self, at: [usize; K], h: [T; K]) -> [T; 15] {
        let mut out = [T::splat(0.0); 15];
        for (r, x) in out.iter_mut().enumerate() {
            let mut s = self.get(r, at[0]) * h[0];
            for k in 1..K {
                s += self.get(r, at[k]) * h[k];
            }
            *x = s;
        }
        out
    }

    /// `P ← (P − k phᵀ + (P − k phᵀ)ᵀ)/2` in the lanes `m`, entry by entry,
    /// in place: the scalar update's covariance, kept symmetric.
    #[inline(always)]
    pub fn update_in(&mut self, m: T::Mask, k: &[T; 15], ph: &[T; 15]) {
        for i in 0..GROUPS {
            for j in i..GROUPS {
                let b = &mut self.blocks[slot(i, j)];
                for a in 0..3 {
                    for c in 0..3 {
                        let (r, col) = (3 * i + a, 3 * j + c);
                        let x = b[(a, c)];
                        let y = ((x - k[r] * ph[col]) + (x - k[col] * ph[r])) * T::splat(0.5);
                        b[(a, c)] = T::select(m, y, x);
                    }
                }
            }
        }
    }
}

/// `x + y`, entry by entry.
#[inline(always)]
fn plus<T: Real>(x: &Matrix3<T>, y: &Matrix3<T>) -> Matrix3<T> {
    matrix(|r, c| x[(r, c)] + y[(r, c)])
}

/// `x s`.
#[inline(always)]
fn scaled<T: Real>(x: &Matrix3<T>, s: T) -> Matrix3<T> {
    matrix(|r, c| x[(r, c)] * s)
}

/// `(x + xᵀ)/2`.
#[inline(always)]
fn sym<T: Real>(x: &Matrix3<T>) -> Matrix3<T> {
    matrix(|r, c| (x[(r, c)] + x[(c, r)]) * T::splat(0.5))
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
