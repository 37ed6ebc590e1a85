//! Gaussian radial-basis-function networks for adaptive control.
//!
//! `φ_k(Z) = exp(−‖Z − c_k‖² / b_k²)`, `k < L`, `Z ∈ ℝ^D`, and estimates `ŷ_i = w_iᵀ φ(Z)`
//! whose weights adapt by `ẇ_i = −Γ(φ(Z) s_i + σ w_i)` (Ge–Lee layout, σ-modification).
//!
//! * [`Centres`] (structure of arrays; [`Centres::grid`], [`Centres::from_points`],
//!   [`Centres::latin_hypercube`]) and [`Widths`] make an [`RbfNet`];
//! * [`RbfNet::basis_into`] evaluates one point allocation-free; `RbfNet::basis_batch_into`
//!   (feature `batch`) a batch into the caller's `faer` matrix, vectorised across points and
//!   in parallel (feature `parallel`; `RbfNet::basis_batch` allocates the matrix);
//! * [`WeightBlock`] holds one weight vector per output; [`WeightBlock::predict_adapt`]
//!   predicts and takes one [`AdaptLaw`] step in one pass; [`RbfNet::predict_adapt`] shares
//!   one basis evaluation among several blocks (the NN law's hot path);
//!   [`WeightBlock::predict_adapt_into`] and [`RbfNet::predict_adapt_into`] ([`StagedStep`])
//!   take the same step out of place, into a shadow block that a caller swaps in once the
//!   rest of its step has succeeded;
//! * `WeightBlock::fit_ridge` (feature `fit`) fits weights by ridge least squares.
//!
//! The SIMD kernel ([`Kernel`]) picks AVX-512F, AVX2+FMA, NEON or scalar code at run time
//! (with std); its `exp` ([`exp`]) is within 1 ulp of `f64::exp`. See the README for the
//! layout, error bounds and measured speed.
//!
//! # Features
//!
//! | feature | default | what it gives |
//! |---|---|---|
//! | `std` | yes | run-time CPU detection ([`Kernel::detect`]); std's `f64` functions; implies `alloc` |
//! | `alloc` | with `std` | heap [`Storage`] ([`AlignedVec`], the default): the allocating builders ([`Centres::grid`], [`RbfNet::new`], [`WeightBlock::zeros`], …), [`BasisBuffer`], [`Widths::PerNode`], [`Gain::Diagonal`] |
//! | `libm` | no | the `f64` functions from the `libm` crate when `std` is off: the crate is then `#![no_std]` |
//! | `libm-force` | no | `libm`'s functions even with `std`, so that a std build gives the `no_std` build's numbers bit for bit |
//! | `serde` | yes | `Serialize`/`Deserialize`, validated on loading (needs `alloc`) |
//! | `batch` | with `parallel`, `fit` | the batch basis into `faer` matrices (needs `std`) |
//! | `parallel` | yes | the batch over rayon's thread pool |
//! | `fit` | yes | ridge least-squares fitting through `faer` |
//!
//! Without std, depend on it with `default-features = false, features = ["libm"]`: the
//! single-point basis, the fused step, [`WeightBlock`], [`AdaptLaw`] (scalar gain) and the
//! grid builders work on the caller's buffers ([`Centres::grid_in`], [`RbfNet::new_in`],
//! [`WeightBlock::from_storage`]; lengths [`centres_len`], [`padded_nodes`]), nothing
//! allocates, and the portable scalar kernel (or an instruction set the build enables)
//! computes the std build's scalar bits.
//!
//! ```
//! use rbfnn::{AdaptLaw, Centres, Discretisation, Gain, GridAxis, RbfNet, WeightBlock, Widths};
//!
//! // The paper's network: a 2-level grid on 8 axes plus a constant bias axis, its one level
//! // at the box's midpoint 0 (as `impedance-ctrl` places it): 256 nodes.
//! let mut axes = [GridAxis::new(-1.0, 1.0, 2); 9];
//! axes[8] = GridAxis::new(-1.0, 1.0, 1);
//! let net = RbfNet::new(Centres::grid(axes)?, Widths::Uniform(2.0))?;
//! assert_eq!(net.nodes(), 256);
//!
//! let mut phi = vec![0.0; net.nodes()];
//! net.basis_into(&[0.1, -0.2, 0.3, 0.0, 0.5, -0.5, 0.2, 0.1, 1.0], &mut phi)?;
//!
//! // Ĝ: two outputs; one adaptation step with Γ = 100·I, σ = 0.02, dt = 1 ms.
//! let law = AdaptLaw::new(Gain::Scalar(100.0), 0.02, Discretisation::Euler)?;
//! let mut g_hat = WeightBlock::zeros(2, net.nodes());
//! let mut estimate = [0.0; 2];
//! g_hat.predict_adapt(&phi, &[0.3, -0.1], &law, 1e-3, &mut estimate)?;
//! assert_eq!(estimate, [0.0, 0.0]); // predictions use the weights before the step
//! assert!(g_hat.norm() > 0.0);
//! # Ok::<(), rbfnn::RbfError>(())
//! ```
//!
//! The library cannot panic on its own account: it denies `unwrap`, `expect`, `panic!`,
//! `unreachable!` and unchecked indexing (clippy's restriction lints); the few places that
//! keep an index say at the site why it holds.

#![cfg_attr(not(feature = "std"), no_std)]
#![cfg_attr(
    not(test),
    deny(
        clippy::unwrap_used,
        clippy::expect_used,
        clippy::panic,
        clippy::unreachable,
        clippy::indexing_slicing
    )
)]

#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!("rbfnn needs its `std` feature (the default) or, without std, its `libm` feature");

#[cfg(feature = "alloc")]
extern crate alloc;
// The unit tests run on the host, with std, whatever the features.
#[cfg(all(test, not(feature = "std")))]
extern crate std;

mod adapt;
#[cfg(feature = "alloc")]
mod aligned;
mod centres;
mod error;
pub mod exp;
#[cfg(feature = "fit")]
mod fit;
mod fused;
mod grid;
pub mod kernel;
#[cfg(feature = "alloc")]
mod lhs;
mod math;
mod net;
mod storage;
mod weights;
mod widths;

pub use adapt::{AdaptLaw, Discretisation, Gain};
#[cfg(feature = "alloc")]
pub use aligned::{AlignedVec, BasisBuffer};
pub use centres::{Centres, MAX_NODES};
pub use error::RbfError;
#[cfg(feature = "fit")]
pub use fit::{ErrorStats, Solver};
pub use fused::{BlockStep, StagedStep};
pub use grid::GridAxis;
pub use kernel::{Isa, Kernel};
pub use net::{MAX_GRID_LEVELS, RbfNet};
pub use storage::{Storage, centres_len, padded_nodes};
pub use weights::WeightBlock;
pub use widths::Widths;

/// `Err(LengthMismatch)` unless `got == expected`.
pub(crate) fn check_len(what: &'static str, expected: usize, got: usize) -> Result<(), RbfError> {
    if got == expected {
        Ok(())
    } else {
        Err(RbfError::LengthMismatch {
            what,
            expected,
            got,
        })
    }
}

/// `Err(NonFinite)` naming the first non-finite value, if any. The common all-finite case is
/// a branch-free (vectorisable) scan.
pub(crate) fn check_finite(what: &'static str, values: &[f64]) -> Result<(), RbfError> {
    if values.iter().fold(true, |ok, v| ok & v.is_finite()) {
        return Ok(());
    }
    let index = values.iter().position(|v| !v.is_finite()).unwrap_or(0);
    Err(RbfError::NonFinite { what, index })
}

/// The README's example, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
