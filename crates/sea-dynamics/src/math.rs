//! The `f64` functions the models (and `impedance-ctrl`'s laws) call, in one place: std's
//! methods in a std build, the [`libm`](https://docs.rs/libm) crate's functions without std
//! (feature `libm`) or when asked for explicitly (feature `libm-force`, which makes a std build
//! give the same numbers bit for bit as a `no_std` one). Public so that a crate built on these
//! models switches with them: one feature choice gives every crate of the stack the same
//! functions.
//!
//! std's `sin`, `cos`, `acos` and `atan2` are the platform's C library (glibc on Linux) and
//! `libm`'s are a port of musl's: both are faithfully rounded (error < 1 ulp) but they are not
//! the same functions, so the two builds agree to a few ulps, not bit for bit (the crate
//! README's *Without std* section gives the measured differences).

/// One wrapper per function: std's method `f64::name` or `libm`'s function `libm_name`.
macro_rules! shim {
    ($($(#[$doc:meta])* fn $name:ident($($arg:ident),+) = $libm:ident;)+) => {$(
        $(#[$doc])*
        #[inline]
        #[must_use]
        pub fn $name($($arg: f64),+) -> f64 {
            #[cfg(all(feature = "std", not(feature = "libm-force")))]
            {
                f64::$name($($arg),+)
            }
            #[cfg(any(not(feature = "std"), feature = "libm-force"))]
            {
                libm::$libm($($arg),+)
            }
        }
    )+};
}

shim! {
    /// `sin x`.
    fn sin(x) = sin;
    /// `cos x`.
    fn cos(x) = cos;
    /// `acos x`, in `[0, π]`.
    fn acos(x) = acos;
    /// The angle of the point `(x, y)`, in `(−π, π]`.
    fn atan2(y, x) = atan2;
    /// `√x` (correctly rounded in both).
    fn sqrt(x) = sqrt;
    /// `eˣ`.
    fn exp(x) = exp;
    /// `eˣ − 1`, accurate near 0.
    fn exp_m1(x) = expm1;
    /// `log₂ x`.
    fn log2(x) = log2;
    /// `tanh x`.
    fn tanh(x) = tanh;
    /// The least integer `≥ x` (exact in both).
    fn ceil(x) = ceil;
    /// The nearest integer, halves away from zero (exact in both).
    fn round(x) = round;
}

/// `(sin x, cos x)`, each exactly as [`sin`] and [`cos`] give it.
#[inline]
#[must_use]
pub fn sin_cos(x: f64) -> (f64, f64) {
    (sin(x), cos(x))
}
