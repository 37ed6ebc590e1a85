//! Portable fallback: one lane, no FMA. The reference every vector path is tested against.

use super::simd::{POW2_SHIFTER, Simd};

/// Token of the scalar fallback; always available.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) struct Scalar;

impl Simd for Scalar {
    const LANES: usize = 1;
    type V = f64;

    #[inline(always)]
    fn vectorize<R>(self, f: impl FnOnce() -> R) -> R {
        f()
    }
    #[inline(always)]
    fn splat(self, x: f64) -> f64 {
        x
    }
    #[inline(always)]
    fn load(self, src: &[f64]) -> f64 {
        src.first().copied().unwrap_or(0.0)
    }
    #[inline(always)]
    fn store(self, dst: &mut [f64], v: f64) {
        if let Some(d) = dst.first_mut() {
            *d = v;
        }
    }
    #[inline(always)]
    fn add(self, a: f64, b: f64) -> f64 {
        a + b
    }
    #[inline(always)]
    fn sub(self, a: f64, b: f64) -> f64 {
        a - b
    }
    #[inline(always)]
    fn mul(self, a: f64, b: f64) -> f64 {
        a * b
    }
    /// Unfused on purpose: `f64::mul_add` is a libm call on targets without FMA.
    #[inline(always)]
    fn mul_add(self, a: f64, b: f64, c: f64) -> f64 {
        a * b + c
    }
    #[inline(always)]
    fn clamp(self, x: f64, lo: f64, hi: f64) -> f64 {
        // Comparisons with NaN are false, so NaN passes through.
        if x < lo {
            lo
        } else if x > hi {
            hi
        } else {
            x
        }
    }
    #[inline(always)]
    fn pow2(self, k: f64) -> f64 {
        f64::from_bits((k + POW2_SHIFTER).to_bits() << 52)
    }
    #[inline(always)]
    fn reduce_sum(self, v: f64) -> f64 {
        v
    }
}
