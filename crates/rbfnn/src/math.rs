//! The `f64` functions the crate calls outside its own `exp` ([`crate::exp`]), in one place:
//! std's methods in a std build, the [`libm`](https://docs.rs/libm) crate's functions
//! without std (feature `libm`) or when asked for explicitly (feature `libm-force`, which
//! makes a std build give the numbers of a `no_std` one bit for bit).
//!
//! Only [`crate::Discretisation::ExactDecay`]'s step coefficients (`exp`, `expm1`) and
//! [`crate::WeightBlock::norm`] (`sqrt`, correctly rounded in both) use them; the basis uses
//! the crate's own `exp` in every build.

/// One wrapper per function: std's method or `libm`'s function.
macro_rules! shim {
    ($($(#[$doc:meta])* fn $name:ident = $std:ident / $libm:ident;)+) => {$(
        $(#[$doc])*
        #[inline]
        pub(crate) fn $name(x: f64) -> f64 {
            #[cfg(all(feature = "std", not(feature = "libm-force")))]
            {
                f64::$std(x)
            }
            #[cfg(any(not(feature = "std"), feature = "libm-force"))]
            {
                libm::$libm(x)
            }
        }
    )+};
}

shim! {
    /// `eˣ`.
    fn exp = exp / exp;
    /// `eˣ − 1`, accurate near 0.
    fn exp_m1 = exp_m1 / expm1;
    /// `√x`.
    fn sqrt = sqrt / sqrt;
}
