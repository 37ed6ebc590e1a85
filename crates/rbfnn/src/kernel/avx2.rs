//! x86-64 AVX2 + FMA: four lanes.

use core::arch::x86_64::*;

use super::simd::{POW2_SHIFTER, Simd, short_load, short_store};

/// Token proving AVX2 and FMA are available.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) struct Avx2(());

impl Avx2 {
    /// The token, if this CPU has (without std: if the build enables) AVX2 and FMA.
    pub(crate) fn try_new() -> Option<Self> {
        #[cfg(feature = "std")]
        {
            (is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma"))
                .then_some(Self(()))
        }
        // Without std, no run-time detection: the build's own target features.
        #[cfg(not(feature = "std"))]
        {
            (cfg!(target_feature = "avx2") && cfg!(target_feature = "fma")).then_some(Self(()))
        }
    }
}

impl Simd for Avx2 {
    const LANES: usize = 4;
    type V = __m256d;

    #[inline(always)]
    fn vectorize<R>(self, f: impl FnOnce() -> R) -> R {
        #[target_feature(enable = "avx2,fma")]
        fn run<R>(f: impl FnOnce() -> R) -> R {
            f()
        }
        // SAFETY: an `Avx2` token exists only when `try_new` detected AVX2 and FMA.
        unsafe { run(f) }
    }
    #[inline(always)]
    fn splat(self, x: f64) -> __m256d {
        // SAFETY (this and every intrinsic below): the token proves AVX2 + FMA; pointer
        // arguments point to arrays of 4 elements.
        unsafe { _mm256_set1_pd(x) }
    }
    #[inline(always)]
    fn load(self, src: &[f64]) -> __m256d {
        match src.first_chunk::<4>() {
            Some(src) => unsafe { _mm256_loadu_pd(src.as_ptr()) },
            None => unsafe { _mm256_loadu_pd(short_load::<4>(src).as_ptr()) },
        }
    }
    #[inline(always)]
    fn store(self, dst: &mut [f64], v: __m256d) {
        match dst.first_chunk_mut::<4>() {
            Some(dst) => unsafe { _mm256_storeu_pd(dst.as_mut_ptr(), v) },
            None => {
                let mut lanes = [0.0; 4];
                unsafe { _mm256_storeu_pd(lanes.as_mut_ptr(), v) };
                short_store(dst, &lanes);
            }
        }
    }
    #[inline(always)]
    fn add(self, a: __m256d, b: __m256d) -> __m256d {
        unsafe { _mm256_add_pd(a, b) }
    }
    #[inline(always)]
    fn sub(self, a: __m256d, b: __m256d) -> __m256d {
        unsafe { _mm256_sub_pd(a, b) }
    }
    #[inline(always)]
    fn mul(self, a: __m256d, b: __m256d) -> __m256d {
        unsafe { _mm256_mul_pd(a, b) }
    }
    #[inline(always)]
    fn mul_add(self, a: __m256d, b: __m256d, c: __m256d) -> __m256d {
        unsafe { _mm256_fmadd_pd(a, b, c) }
    }
    #[inline(always)]
    fn clamp(self, x: __m256d, lo: f64, hi: f64) -> __m256d {
        // `max_pd(a, b)`/`min_pd(a, b)` return `b` when either is NaN: NaN in `x` survives.
        unsafe { _mm256_min_pd(_mm256_set1_pd(hi), _mm256_max_pd(_mm256_set1_pd(lo), x)) }
    }
    #[inline(always)]
    fn pow2(self, k: __m256d) -> __m256d {
        unsafe {
            let biased = _mm256_castpd_si256(_mm256_add_pd(k, _mm256_set1_pd(POW2_SHIFTER)));
            _mm256_castsi256_pd(_mm256_slli_epi64::<52>(biased))
        }
    }
    #[inline(always)]
    fn reduce_sum(self, v: __m256d) -> f64 {
        unsafe {
            let pair = _mm_add_pd(_mm256_castpd256_pd128(v), _mm256_extractf128_pd::<1>(v));
            _mm_cvtsd_f64(_mm_add_sd(pair, _mm_unpackhi_pd(pair, pair)))
        }
    }
}
