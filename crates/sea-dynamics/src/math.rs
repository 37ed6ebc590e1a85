//! The `f64` functions the models call, in one place: std's methods in a std build, the
//! [`libm`](https://docs.rs/libm) crate's functions without std (feature `libm`) or when asked
//! for explicitly (feature `libm-force`, which makes a std build give the same numbers bit for
//! bit as a `no_std` one).
//!
//! std's `sin`, `cos`, `acos` and `atan2` are the platform's C library (glibc on Linux) and
//! `libm`'s are a port of musl's: both are faithfully rounded (error < 1 ulp) but they are not
//! the same functions, so the two builds agree to a few ulps, not bit for bit (the crate
//! README's *Without std* section gives the measured differences).

/// One wrapper per function: std's method or `libm`'s function of the same name.
macro_rules! shim {
    ($($(#[$doc:meta])* fn $name:ident($($arg:ident),+);)+) => {$(
        $(#[$doc])*
        #[inline]
        pub(crate) fn $name($($arg: f64),+) -> f64 {
            #[cfg(all(feature = "std", not(feature = "libm-force")))]
            {
                f64::$name($($arg),+)
            }
            #[cfg(any(not(feature = "std"), feature = "libm-force"))]
            {
                libm::$name($($arg),+)
            }
        }
    )+};
}

shim! {
    /// `sin x`.
    fn sin(x);
    /// `cos x`.
    fn cos(x);
    /// `acos x`, in `[0, π]`.
    fn acos(x);
    /// The angle of the point `(x, y)`, in `(−π, π]`.
    fn atan2(y, x);
}

/// `(sin x, cos x)`, each exactly as [`sin`] and [`cos`] give it.
#[inline]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    (sin(x), cos(x))
}
