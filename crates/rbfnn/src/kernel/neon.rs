//! aarch64 NEON (Advanced SIMD, part of the base ISA): two lanes.

use core::arch::aarch64::*;

use super::simd::{POW2_SHIFTER, Simd, short_load, short_store};

/// Token proving NEON is available.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) struct Neon(());

impl Neon {
    /// The token, if this CPU has (without std: if the build enables) NEON (every aarch64 CPU running std does).
    pub(crate) fn try_new() -> Option<Self> {
        #[cfg(feature = "std")]
        {
            std::arch::is_aarch64_feature_detected!("neon").then_some(Self(()))
        }
        // Without std, no run-time detection: the build's own target features.
        #[cfg(not(feature = "std"))]
        {
            cfg!(target_feature = "neon").then_some(Self(()))
        }
    }
}

impl Simd for Neon {
    const LANES: usize = 2;
    type V = float64x2_t;

    #[inline(always)]
    fn vectorize<R>(self, f: impl FnOnce() -> R) -> R {
        #[target_feature(enable = "neon")]
        fn run<R>(f: impl FnOnce() -> R) -> R {
            f()
        }
        // SAFETY: a `Neon` token exists only when `try_new` detected NEON.
        unsafe { run(f) }
    }
    #[inline(always)]
    fn splat(self, x: f64) -> float64x2_t {
        // SAFETY (this and every intrinsic below): the token proves NEON; pointer arguments
        // point to arrays of 2 elements.
        unsafe { vdupq_n_f64(x) }
    }
    #[inline(always)]
    fn load(self, src: &[f64]) -> float64x2_t {
        match src.first_chunk::<2>() {
            Some(src) => unsafe { vld1q_f64(src.as_ptr()) },
            None => unsafe { vld1q_f64(short_load::<2>(src).as_ptr()) },
        }
    }
    #[inline(always)]
    fn store(self, dst: &mut [f64], v: float64x2_t) {
        match dst.first_chunk_mut::<2>() {
            Some(dst) => unsafe { vst1q_f64(dst.as_mut_ptr(), v) },
            None => {
                let mut lanes = [0.0; 2];
                unsafe { vst1q_f64(lanes.as_mut_ptr(), v) };
                short_store(dst, &lanes);
            }
        }
    }
    #[inline(always)]
    fn add(self, a: float64x2_t, b: float64x2_t) -> float64x2_t {
        unsafe { vaddq_f64(a, b) }
    }
    #[inline(always)]
    fn sub(self, a: float64x2_t, b: float64x2_t) -> float64x2_t {
        unsafe { vsubq_f64(a, b) }
    }
    #[inline(always)]
    fn mul(self, a: float64x2_t, b: float64x2_t) -> float64x2_t {
        unsafe { vmulq_f64(a, b) }
    }
    #[inline(always)]
    fn mul_add(self, a: float64x2_t, b: float64x2_t, c: float64x2_t) -> float64x2_t {
        // vfmaq_f64(c, a, b) = c + a * b, fused.
        unsafe { vfmaq_f64(c, a, b) }
    }
    #[inline(always)]
    fn clamp(self, x: float64x2_t, lo: f64, hi: f64) -> float64x2_t {
        // FMAX/FMIN propagate NaN.
        unsafe { vminq_f64(vmaxq_f64(x, vdupq_n_f64(lo)), vdupq_n_f64(hi)) }
    }
    #[inline(always)]
    fn pow2(self, k: float64x2_t) -> float64x2_t {
        unsafe {
            let biased = vreinterpretq_u64_f64(vaddq_f64(k, vdupq_n_f64(POW2_SHIFTER)));
            vreinterpretq_f64_u64(vshlq_n_u64::<52>(biased))
        }
    }
    #[inline(always)]
    fn reduce_sum(self, v: float64x2_t) -> f64 {
        unsafe { vaddvq_f64(v) }
    }
}
