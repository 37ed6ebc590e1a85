//! The vector abstraction the generic routines of [`super::ops`] are written against.
//!
//! One implementation per instruction set ([`super::scalar`], [`super::avx2`],
//! [`super::avx512`], [`super::neon`]). An implementing type is a zero-sized *token*: holding
//! one proves that the CPU supports the instruction set, which is what makes the safe methods
//! sound. Every method is `#[inline(always)]`; the routines are entered through
//! [`Simd::vectorize`], a `#[target_feature]` function into which everything inlines, so the
//! whole routine is compiled for that instruction set (the scheme of the `pulp` crate).

/// A token for one instruction set, with its `f64` vector type and operations.
///
/// Arithmetic is IEEE-754 binary64, round to nearest, lane by lane, so `add`, `sub`, `mul`
/// give the same bits on every implementation. Only [`Simd::mul_add`] may differ: it is fused
/// (one rounding) where the hardware has FMA, and `a * b + c` (two roundings) in the scalar
/// fallback.
pub(crate) trait Simd: Copy {
    /// Number of `f64` lanes.
    const LANES: usize;
    /// The vector register type.
    type V: Copy;

    /// Runs `f` inside a function compiled with this token's target features.
    fn vectorize<R>(self, f: impl FnOnce() -> R) -> R;

    /// All lanes equal to `x`.
    fn splat(self, x: f64) -> Self::V;
    /// Loads `LANES` values from the front of `src`; lanes past a shorter `src` are zero
    /// (`short_load`: the routines pass at least `LANES` values, so that is one untaken
    /// branch, as a bounds check would be).
    fn load(self, src: &[f64]) -> Self::V;
    /// Stores `LANES` values to the front of `dst`; lanes past a shorter `dst` are dropped
    /// (`short_store`, untaken as in [`Simd::load`]).
    fn store(self, dst: &mut [f64], v: Self::V);

    /// `a + b`.
    fn add(self, a: Self::V, b: Self::V) -> Self::V;
    /// `a - b`.
    fn sub(self, a: Self::V, b: Self::V) -> Self::V;
    /// `a * b`.
    fn mul(self, a: Self::V, b: Self::V) -> Self::V;
    /// `a * b + c`, fused where the instruction set has FMA.
    fn mul_add(self, a: Self::V, b: Self::V, c: Self::V) -> Self::V;
    /// `x` clamped to `[lo, hi]`; a NaN lane stays NaN.
    fn clamp(self, x: Self::V, lo: f64, hi: f64) -> Self::V;
    /// `2^k` for integral `k` in `[-1022, 1023]` (exponent-field construction).
    fn pow2(self, k: Self::V) -> Self::V;
    /// Sum of the lanes.
    fn reduce_sum(self, v: Self::V) -> f64;

    /// `p · 2^k`, correctly rounded (one rounding, so subnormal results are exact to ½ ulp),
    /// for `p` in `[0.5, 2]` and integral `k` in `[-1080, 1030]`; overflow gives +∞.
    ///
    /// Default: `k` is split into two halves in the normal exponent range; the first product
    /// is exact, the second is the only rounding. AVX-512 overrides this with `vscalefpd`,
    /// which computes the same correctly rounded value in one instruction.
    #[inline(always)]
    fn ldexp(self, p: Self::V, k: Self::V) -> Self::V {
        let half = self.mul(k, self.splat(0.5));
        let k1 = self.round(half);
        let k2 = self.sub(k, k1);
        self.mul(self.mul(p, self.pow2(k1)), self.pow2(k2))
    }

    /// Round to nearest integer (ties to even) for `|x| < 2^51`, by the 1.5·2^52 shifter:
    /// only `add`/`sub`, so identical on every implementation.
    #[inline(always)]
    fn round(self, x: Self::V) -> Self::V {
        let shifter = self.splat(ROUND_SHIFTER);
        self.sub(self.add(x, shifter), shifter)
    }
}

/// The first `N` values of `src`, zero past its end: a [`Simd::load`] from fewer than `LANES`
/// values (never taken by the routines; out of line, like the panic of a bounds check).
#[cfg(any(target_arch = "x86_64", target_arch = "aarch64"))]
#[cold]
#[inline(never)]
pub(crate) fn short_load<const N: usize>(src: &[f64]) -> [f64; N] {
    let mut values = [0.0; N];
    for (v, &x) in values.iter_mut().zip(src) {
        *v = x;
    }
    values
}

/// `dst[i] = values[i]` for the `i < dst.len()`: a [`Simd::store`] to fewer than `LANES`
/// values (never taken by the routines, out of line as `short_load`).
#[cfg(any(target_arch = "x86_64", target_arch = "aarch64"))]
#[cold]
#[inline(never)]
pub(crate) fn short_store(dst: &mut [f64], values: &[f64]) {
    for (d, &v) in dst.iter_mut().zip(values) {
        *d = v;
    }
}

/// 1.5 · 2^52: adding it to |x| < 2^51 leaves round(x) in the low mantissa bits.
pub(crate) const ROUND_SHIFTER: f64 = 6_755_399_441_055_744.0;

/// `ROUND_SHIFTER + 1023`: its bit pattern plus an integer k ends in the biased exponent
/// `k + 1023`, which a left shift by 52 moves into the exponent field.
pub(crate) const POW2_SHIFTER: f64 = ROUND_SHIFTER + 1023.0;
