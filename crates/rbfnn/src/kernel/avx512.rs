//! x86-64 AVX-512F: eight lanes, and `vscalefpd` for the 2^k scaling of exp.

use core::arch::x86_64::*;

use super::simd::{POW2_SHIFTER, Simd, short_load, short_store};

/// Token proving AVX-512F is available.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) struct Avx512(());

impl Avx512 {
    /// The token, if this CPU has (without std: if the build enables) AVX-512F.
    pub(crate) fn try_new() -> Option<Self> {
        #[cfg(feature = "std")]
        {
            is_x86_feature_detected!("avx512f").then_some(Self(()))
        }
        // Without std, no run-time detection: the build's own target features.
        #[cfg(not(feature = "std"))]
        {
            cfg!(target_feature = "avx512f").then_some(Self(()))
        }
    }
}

impl Simd for Avx512 {
    const LANES: usize = 8;
    type V = __m512d;

    #[inline(always)]
    fn vectorize<R>(self, f: impl FnOnce() -> R) -> R {
        #[target_feature(enable = "avx512f")]
        fn run<R>(f: impl FnOnce() -> R) -> R {
            f()
        }
        // SAFETY: an `Avx512` token exists only when `try_new` detected AVX-512F.
        unsafe { run(f) }
    }
    #[inline(always)]
    fn splat(self, x: f64) -> __m512d {
        // SAFETY (this and every intrinsic below): the token proves AVX-512F; pointer
        // arguments point to arrays of 8 elements.
        unsafe { _mm512_set1_pd(x) }
    }
    #[inline(always)]
    fn load(self, src: &[f64]) -> __m512d {
        match src.first_chunk::<8>() {
            Some(src) => unsafe { _mm512_loadu_pd(src.as_ptr()) },
            None => unsafe { _mm512_loadu_pd(short_load::<8>(src).as_ptr()) },
        }
    }
    #[inline(always)]
    fn store(self, dst: &mut [f64], v: __m512d) {
        match dst.first_chunk_mut::<8>() {
            Some(dst) => unsafe { _mm512_storeu_pd(dst.as_mut_ptr(), v) },
            None => {
                let mut lanes = [0.0; 8];
                unsafe { _mm512_storeu_pd(lanes.as_mut_ptr(), v) };
                short_store(dst, &lanes);
            }
        }
    }
    #[inline(always)]
    fn add(self, a: __m512d, b: __m512d) -> __m512d {
        unsafe { _mm512_add_pd(a, b) }
    }
    #[inline(always)]
    fn sub(self, a: __m512d, b: __m512d) -> __m512d {
        unsafe { _mm512_sub_pd(a, b) }
    }
    #[inline(always)]
    fn mul(self, a: __m512d, b: __m512d) -> __m512d {
        unsafe { _mm512_mul_pd(a, b) }
    }
    #[inline(always)]
    fn mul_add(self, a: __m512d, b: __m512d, c: __m512d) -> __m512d {
        unsafe { _mm512_fmadd_pd(a, b, c) }
    }
    #[inline(always)]
    fn clamp(self, x: __m512d, lo: f64, hi: f64) -> __m512d {
        // `max_pd(a, b)`/`min_pd(a, b)` return `b` when either is NaN: NaN in `x` survives.
        unsafe { _mm512_min_pd(_mm512_set1_pd(hi), _mm512_max_pd(_mm512_set1_pd(lo), x)) }
    }
    #[inline(always)]
    fn pow2(self, k: __m512d) -> __m512d {
        unsafe {
            let biased = _mm512_castpd_si512(_mm512_add_pd(k, _mm512_set1_pd(POW2_SHIFTER)));
            _mm512_castsi512_pd(_mm512_slli_epi64::<52>(biased))
        }
    }
    #[inline(always)]
    fn reduce_sum(self, v: __m512d) -> f64 {
        unsafe { _mm512_reduce_add_pd(v) }
    }
    /// `vscalefpd`: p · 2^⌊k⌋ with a single rounding (subnormals included, MXCSR default).
    #[inline(always)]
    fn ldexp(self, p: __m512d, k: __m512d) -> __m512d {
        unsafe { _mm512_scalef_pd(p, k) }
    }
}
