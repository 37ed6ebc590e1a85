//! Vectorised `exp` for the Gaussian basis.
//!
//! # Algorithm
//!
//! 1. Clamp `x` to `[X_MIN, X_MAX] = [−746, 710]` (NaN passes through). Below
//!    `ln(2⁻¹⁰⁷⁵) ≈ −745.133` every result rounds to `+0`; above `ln(f64::MAX) ≈ 709.78`
//!    every result is `+∞`; the clamp keeps both limits and lets `−∞ ↦ 0`.
//! 2. `k = round(x·log₂e)`, `r = x − k·ln2` by Cody–Waite with `ln2 = LN2_HI + LN2_LO`
//!    (`LN2_HI` has 32 significant bits, so `k·LN2_HI` and `x − k·LN2_HI` are exact);
//!    `|r| ≤ ½ln2 + 2⁻⁴⁰`.
//! 3. `p = 1 + r + Σ_{n=2}^{11} c_n rⁿ`, where `Σ c_n r^{n−2}` is a degree-9 Chebyshev fit
//!    of `(eʳ − 1 − r)/r²` on `|r| ≤ ½ln2 + 2⁻⁴⁰` (`tools/exp_coefficients.py`): with the
//!    coefficients rounded to `f64`, `|p/eʳ − 1| ≤ 1.6·10⁻¹⁷` (0.07 ulp of 1) there,
//!    evaluated in 60-digit arithmetic. The terms n ≥ 3 go by Estrin's scheme, the last three
//!    by Horner. (The Taylor polynomial needs degree 13 for the same accuracy: three vector
//!    operations more per exp.)
//! 4. `exp(x) = p·2ᵏ`, with one correctly rounded scaling, so results in the subnormal range
//!    (`x < −708.4`) are rounded once, to the nearest subnormal.
//!
//! # Error bound
//!
//! For every finite `x ≤ 0`, and every instruction set: `|exp(x) − eˣ| ≤ 1 ulp` of the
//! result, measured against `f64::exp` over `[−745.2, 0]`, subnormals included (the test
//! `tests/exp.rs` samples the range densely and asserts the bound; the README reports the
//! measured maximum). Two paths (FMA and no FMA) can therefore differ by at most 2 ulp; on the
//! same path every lane is identical. The basis only ever needs `x ≤ 0`; `0 < x ≤ 709.78`
//! is computed by the same formula and `x > 709.78` gives `+∞`.

use crate::kernel::ROUND_SHIFTER;
use crate::kernel::Simd;
use crate::kernel::scalar::Scalar;

/// Arguments below this give `+0` (the true value is below half the smallest subnormal).
pub(crate) const X_MIN: f64 = -746.0;
/// Arguments above this give `+∞`.
pub(crate) const X_MAX: f64 = 710.0;
/// High part of ln 2: 32 significant bits (fdlibm's `ln2HI`).
const LN2_HI: f64 = f64::from_bits(0x3fe6_2e42_fee0_0000);
/// `ln 2 − LN2_HI` to double precision (fdlibm's `ln2LO`).
const LN2_LO: f64 = f64::from_bits(0x3dea_39ef_3579_3c76);

/// `c_n`, n = 0..=11, of `p(r) = Σ c_n rⁿ ≈ eʳ` (module docs, step 3): `c₀ = c₁ = 1`, the
/// rest from `tools/exp_coefficients.py`, bit for bit (each within 0.3 % of `1/n!`).
const COEFFICIENTS: [f64; 12] = [
    1.0,
    1.0,
    f64::from_bits(0x3fe0_0000_0000_0001), // ≈ 0.5000000000000001
    f64::from_bits(0x3fc5_5555_5555_5556), // ≈ 0.16666666666666669
    f64::from_bits(0x3fa5_5555_5555_3d68), // ≈ 0.041666666666624164
    f64::from_bits(0x3f81_1111_1111_09b5), // ≈ 0.008333333333330065
    f64::from_bits(0x3f56_c16c_1788_9ef1), // ≈ 0.0013888888917196719
    f64::from_bits(0x3f2a_01a0_1a7c_2efe), // ≈ 0.00019841269863040545
    f64::from_bits(0x3efa_019b_9149_a41c), // ≈ 2.4801521322368692e-05
    f64::from_bits(0x3ec7_1de0_db2f_6b19), // ≈ 2.7557268480310024e-06
    f64::from_bits(0x3e92_8917_c89a_43e5), // ≈ 2.7620075879983695e-07
    f64::from_bits(0x3e5a_f389_ecfc_4be9), // ≈ 2.510037583256149e-08
];

/// `exp` of every lane of `x` (see the module documentation for the algorithm and bound).
#[inline(always)]
pub(crate) fn exp_v<S: Simd>(s: S, x: S::V) -> S::V {
    let x = s.clamp(x, X_MIN, X_MAX);
    // `x·log₂e + 1.5·2⁵²` rounds to an integer, which subtracting the shifter leaves exact:
    // `round(x·log₂e)` in two operations (one rounding where `mul_add` is fused, which
    // only makes `k` the nearest integer to the exact product; without FMA the product is
    // rounded first, as before).
    let shifter = s.splat(ROUND_SHIFTER);
    let k = s.sub(
        s.mul_add(x, s.splat(core::f64::consts::LOG2_E), shifter),
        shifter,
    );
    let r = s.mul_add(k, s.splat(-LN2_HI), x);
    let r = s.mul_add(k, s.splat(-LN2_LO), r);
    s.ldexp(polynomial(s, r), k)
}

/// `Σ_{n=0}^{11} c_n rⁿ`: the tail `u = Σ_{n≥3} c_n r^{n−3}` by Estrin's scheme (three
/// levels of `mul_add` instead of a chain of eight, so one vector's latency does not limit
/// throughput), then `((u·r + c₂)·r + c₁)·r + c₀` by Horner, which keeps the rounding of the
/// large low-order terms, and so the accuracy, of a full Horner evaluation (u's error is
/// scaled by `|r|³ ≤ 0.042`). 13 vector operations.
#[inline(always)]
fn polynomial<S: Simd>(s: S, r: S::V) -> S::V {
    let [c0, c1, c2, c3, c4, c5, c6, c7, c8, c9, c10, c11] = COEFFICIENTS;
    let c = |x: f64| s.splat(x);
    let pair = |lo: f64, hi: f64| s.mul_add(c(hi), r, c(lo));
    let r2 = s.mul(r, r);
    let r4 = s.mul(r2, r2);
    let s0 = s.mul_add(pair(c5, c6), r2, pair(c3, c4));
    let s1 = s.mul_add(pair(c9, c10), r2, pair(c7, c8));
    let u = s.mul_add(s.mul_add(c(c11), r4, s1), r4, s0);
    let u = s.mul_add(u, r, c(c2));
    let u = s.mul_add(u, r, c(c1));
    s.mul_add(u, r, c(c0))
}

/// `eˣ` by the crate's own algorithm on the scalar path (no FMA): the reference the vector
/// paths are compared with, within 1 ulp of `f64::exp` for `x ≤ 0` (see the module docs).
///
/// ```
/// let x = -3.25_f64;
/// let ulps = (rbfnn::exp::exp(x).to_bits() as i64 - x.exp().to_bits() as i64).abs();
/// assert!(ulps <= 1);
/// assert_eq!(rbfnn::exp::exp(-746.0), 0.0);
/// ```
#[must_use]
pub fn exp(x: f64) -> f64 {
    exp_v(Scalar, x)
}
