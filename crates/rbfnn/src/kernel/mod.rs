//! Run-time selection of the SIMD instruction set.
//!
//! With std, one binary runs on any x86-64 or aarch64 CPU: [`Kernel::detect`] picks the
//! widest instruction set the CPU has (AVX-512F, then AVX2+FMA, on x86-64; NEON on aarch64;
//! the scalar fallback elsewhere). Without std there is no run-time detection: an
//! instruction set is available when the build enables it (`-C target-feature=+avx2,+fma`,
//! a `target-cpu`, or a target whose baseline has it, such as NEON on aarch64), and the
//! portable scalar path always is; it computes the same bits as the std build's scalar
//! path. [`Kernel::new`] forces one, which is how the tests run every
//! path the machine has. All paths execute the same routines (written once, generic over the
//! instruction set), differing only in vector width and in whether `a·b + c` is fused, so they
//! agree to the bounds stated on [`crate::exp`] and
//! [`RbfNet::basis_into`](crate::RbfNet::basis_into).

#[cfg(target_arch = "x86_64")]
mod avx2;
#[cfg(target_arch = "x86_64")]
mod avx512;
#[cfg(feature = "batch")]
pub(crate) mod batch;
pub(crate) mod grid;
#[cfg(target_arch = "aarch64")]
mod neon;
pub(crate) mod ops;
pub(crate) mod scalar;
mod simd;

pub(crate) use simd::{ROUND_SHIFTER, Simd};

use crate::RbfError;

/// Runs `$body` with `$s` bound to the token of `$kernel`, inside a function compiled for
/// its instruction set ([`Simd::vectorize`]).
macro_rules! dispatch {
    ($kernel:expr, |$s:ident| $body:expr) => {{
        use $crate::kernel::{Simd as _, Token};
        match $kernel.token() {
            Token::Scalar($s) => $s.vectorize(
                #[inline(always)]
                || $body,
            ),
            #[cfg(target_arch = "x86_64")]
            Token::Avx2($s) => $s.vectorize(
                #[inline(always)]
                || $body,
            ),
            #[cfg(target_arch = "x86_64")]
            Token::Avx512($s) => $s.vectorize(
                #[inline(always)]
                || $body,
            ),
            #[cfg(target_arch = "aarch64")]
            Token::Neon($s) => $s.vectorize(
                #[inline(always)]
                || $body,
            ),
        }
    }};
}
pub(crate) use dispatch;

/// An instruction set the kernels are written for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Isa {
    /// Portable scalar code without FMA: the reference.
    Scalar,
    /// x86-64 AVX2 with FMA, 4 lanes.
    Avx2,
    /// x86-64 AVX-512F, 8 lanes.
    Avx512,
    /// aarch64 NEON, 2 lanes.
    Neon,
}

impl Isa {
    /// Every instruction set, widest first.
    pub const ALL: [Isa; 4] = [Isa::Avx512, Isa::Avx2, Isa::Neon, Isa::Scalar];

    /// Whether this CPU can run it (without std: whether the build enables it).
    #[must_use]
    pub fn is_available(self) -> bool {
        self.token().is_some()
    }

    /// The proof of support, if the CPU has this instruction set.
    fn token(self) -> Option<Token> {
        match self {
            Isa::Scalar => Some(Token::Scalar(scalar::Scalar)),
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2 => avx2::Avx2::try_new().map(Token::Avx2),
            #[cfg(target_arch = "x86_64")]
            Isa::Avx512 => avx512::Avx512::try_new().map(Token::Avx512),
            #[cfg(target_arch = "aarch64")]
            Isa::Neon => neon::Neon::try_new().map(Token::Neon),
            #[allow(unreachable_patterns, reason = "the ISAs of other architectures")]
            _ => None,
        }
    }
}

/// The token of a supported instruction set (see [`Simd`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub(crate) enum Token {
    /// Always available.
    Scalar(scalar::Scalar),
    #[cfg(target_arch = "x86_64")]
    /// AVX2 + FMA detected.
    Avx2(avx2::Avx2),
    #[cfg(target_arch = "x86_64")]
    /// AVX-512F detected.
    Avx512(avx512::Avx512),
    #[cfg(target_arch = "aarch64")]
    /// NEON detected.
    Neon(neon::Neon),
}

/// A validated choice of instruction set: holding a `Kernel` proves the CPU supports its
/// [`Isa`]. Cheap to copy; the selection is made once, not per call.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Kernel {
    token: Token,
}

impl Default for Kernel {
    fn default() -> Self {
        Self::detect()
    }
}

impl Kernel {
    /// The widest instruction set this CPU supports (without std: the widest the build
    /// enables; see the module documentation).
    #[must_use]
    pub fn detect() -> Self {
        Self::available().next().unwrap_or(Self {
            token: Token::Scalar(scalar::Scalar),
        })
    }

    /// Forces `isa`.
    ///
    /// # Errors
    /// [`RbfError::UnsupportedIsa`] if this CPU (or this target architecture) lacks it.
    pub fn new(isa: Isa) -> Result<Self, RbfError> {
        isa.token()
            .map(|token| Self { token })
            .ok_or(RbfError::UnsupportedIsa(isa))
    }

    /// Every kernel this CPU can run, widest first (the scalar one is always last).
    pub fn available() -> impl Iterator<Item = Kernel> {
        Isa::ALL
            .into_iter()
            .filter_map(Isa::token)
            .map(|token| Self { token })
    }

    /// The instruction set.
    #[must_use]
    pub fn isa(self) -> Isa {
        match self.token {
            Token::Scalar(_) => Isa::Scalar,
            #[cfg(target_arch = "x86_64")]
            Token::Avx2(_) => Isa::Avx2,
            #[cfg(target_arch = "x86_64")]
            Token::Avx512(_) => Isa::Avx512,
            #[cfg(target_arch = "aarch64")]
            Token::Neon(_) => Isa::Neon,
        }
    }

    /// The token, for [`dispatch!`].
    pub(crate) fn token(self) -> Token {
        self.token
    }

    /// Whether every value of `x` is finite: a vector scan (see [`ops::all_finite`]).
    pub(crate) fn all_finite(self, x: &[f64]) -> bool {
        dispatch!(self, |s| ops::all_finite(s, x))
    }

    /// `out[i] = exp(x[i])` with this kernel's vectorised `exp` (error bound: see
    /// [`crate::exp`]).
    ///
    /// # Errors
    /// [`RbfError::LengthMismatch`] if `out.len() != x.len()`.
    pub fn exp_into(self, x: &[f64], out: &mut [f64]) -> Result<(), RbfError> {
        crate::check_len("out", x.len(), out.len())?;
        dispatch!(self, |s| ops::exp_slice(s, x, out));
        Ok(())
    }
}
