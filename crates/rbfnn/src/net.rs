//! The Gaussian RBF network: centres, widths and basis evaluation.

#[cfg(feature = "batch")]
mod batch;

use crate::centres::provided;
use crate::kernel::grid::{self, GridPlan};
use crate::kernel::{Kernel, Simd, dispatch, ops};
#[cfg(feature = "alloc")]
use crate::{AlignedVec, BasisBuffer};
use crate::{Centres, RbfError, Storage, Widths};

/// The separable path keeps `Σ_a levels_a` values on the stack, at most this many (e.g. 8
/// axes of 8 levels: 16.7 M nodes); larger grids use the direct path.
pub const MAX_GRID_LEVELS: usize = 64;
const _: () = assert!(MAX_GRID_LEVELS.is_multiple_of(ops::MAX_LANES));

/// A Gaussian RBF network over `ℝ^D`: `φ_k(Z) = exp(−‖Z − c_k‖² / b_k²)`, `k < L`.
///
/// Immutable once built (the *model*); evaluation writes into caller buffers. Serialises as
/// its centres and widths; the instruction set is chosen again on loading. Its values live
/// in `S` ([`Storage`]: with `alloc`, a heap [`AlignedVec`] by default): the centres', and
/// `−1/b_k²` ([`padded_nodes`](crate::padded_nodes)`(L)` values).
///
/// # Evaluation paths
/// * **Direct**: per node, `x_k = −‖Z − c_k‖²·(1/b_k²)` then the vectorised `exp`
///   ([`crate::exp`]), 8 nodes per AVX-512 vector.
/// * **Separable grid** (automatic when the centres are a tensor grid with
///   [`Widths::Uniform`] and `Σ_a levels_a ≤` [`MAX_GRID_LEVELS`]): `φ_k = Π_a e_{a,j_a}`
///   with `e_{a,j} = exp(−(Z_a − level_a[j])²/b²)`: `Σ_a levels_a` exps (17 for the paper's
///   grid instead of 256) and about `2L` products (doubling the products axis by axis;
///   see `kernel::grid::grid_basis`).
#[derive(Debug, Clone)]
pub struct RbfNet<
    const D: usize,
    #[cfg(feature = "alloc")] S: Storage = AlignedVec,
    #[cfg(not(feature = "alloc"))] S: Storage,
> {
    centres: Centres<D, S>,
    widths: Widths,
    /// `−1/b_k²`, padded with zeros (and aligned like the centres, on the heap).
    neg_q: S,
    grid: Option<GridPlan<D>>,
    kernel: Kernel,
}

#[cfg(feature = "alloc")]
impl<const D: usize> RbfNet<D> {
    /// A network with the given centres and widths, on the widest instruction set of this CPU.
    ///
    /// # Errors
    /// [`RbfError::InvalidWidth`] if a width is not positive and finite or so small that
    /// `1/b²` overflows; [`RbfError::LengthMismatch`] if per-node widths do not match the
    /// centres; [`RbfError::OutOfMemory`] if `−1/b²` cannot be allocated.
    pub fn new(centres: Centres<D>, widths: Widths) -> Result<Self, RbfError> {
        widths.validate(centres.len())?;
        let neg_q = AlignedVec::try_zeros(crate::padded_nodes(centres.len()), "widths")?;
        Self::new_in(centres, widths, neg_q)
    }

    /// A zeroed buffer for `φ` (L values, 64-byte aligned: the fastest `out` of
    /// [`RbfNet::basis_into`] and `phi` of [`RbfNet::predict_adapt`]).
    #[must_use]
    pub fn basis_buffer(&self) -> BasisBuffer {
        BasisBuffer::zeros(self.nodes())
    }
}

impl<const D: usize, S: Storage> RbfNet<D, S> {
    /// [`RbfNet::new`] with `−1/b²` in `neg_q` ([`padded_nodes`](crate::padded_nodes)`(L)`
    /// values, overwritten): no allocation.
    ///
    /// # Errors
    /// As [`RbfNet::new`], and [`RbfError::LengthMismatch`] for `neg_q` of the wrong length.
    pub fn new_in(centres: Centres<D, S>, widths: Widths, neg_q: S) -> Result<Self, RbfError> {
        widths.validate(centres.len())?;
        let mut neg_q = provided("width storage", neg_q)(crate::padded_nodes(centres.len()))?;
        let (values, padding) = neg_q.as_mut().split_at_mut(centres.len());
        for (k, q) in values.iter_mut().enumerate() {
            let b = widths.get(k).unwrap_or(f64::NAN);
            *q = -1.0 / (b * b);
            if !q.is_finite() {
                return Err(RbfError::InvalidWidth { node: k, value: b });
            }
        }
        padding.fill(0.0);
        let grid = match &widths {
            Widths::Uniform(b) => GridPlan::new(&centres, *b),
            #[cfg(feature = "alloc")]
            Widths::PerNode(_) => None,
        };
        Ok(Self {
            centres,
            widths,
            neg_q,
            grid,
            kernel: Kernel::detect(),
        })
    }

    /// The same network on another instruction set (see [`Kernel::new`]).
    #[must_use]
    pub fn with_kernel(mut self, kernel: Kernel) -> Self {
        self.kernel = kernel;
        self
    }

    /// The instruction set in use.
    #[must_use]
    pub fn kernel(&self) -> Kernel {
        self.kernel
    }

    /// Number of nodes L.
    #[must_use]
    pub fn nodes(&self) -> usize {
        self.centres.len()
    }

    /// The centres.
    #[must_use]
    pub fn centres(&self) -> &Centres<D, S> {
        &self.centres
    }

    /// The widths.
    #[must_use]
    pub fn widths(&self) -> &Widths {
        &self.widths
    }

    /// Whether [`RbfNet::basis_into`] takes the separable grid path.
    #[must_use]
    pub fn uses_grid_path(&self) -> bool {
        self.grid.is_some()
    }

    /// `out[k] = φ_k(z) = exp(−‖z − c_k‖² / b_k²)`: the control-loop path, allocation-free.
    ///
    /// # Accuracy
    /// Relative to the exact Gaussian of the same `z`, `c_k`, `b_k`, every path is within
    /// `(1 + (D + 2)·|x_k|)` ulp, `x_k = −‖z − c_k‖²/b_k²` (the exp bound of [`crate::exp`]
    /// plus the rounding of the argument, which exp amplifies by `|x_k|`); subnormal results
    /// are within that bound or 1 subnormal ulp. The separable grid path adds at most
    /// `(2D − 1)` ulp (D factors, D − 1 products). The tests assert these bounds on every
    /// path the machine has.
    ///
    /// # Errors
    /// [`RbfError::LengthMismatch`] if `out.len() != nodes()`, [`RbfError::NonFinite`] if a
    /// coordinate of `z` is not finite. `out` is unchanged on error.
    pub fn basis_into(&self, z: &[f64; D], out: &mut [f64]) -> Result<(), RbfError> {
        self.check_point(z, out)?;
        dispatch!(self.kernel, |s| self.basis_with(s, z, out));
        Ok(())
    }

    /// [`RbfNet::basis_into`] by the direct path even on a grid (for comparison and
    /// benchmarks).
    ///
    /// # Errors
    /// As [`RbfNet::basis_into`].
    pub fn basis_direct_into(&self, z: &[f64; D], out: &mut [f64]) -> Result<(), RbfError> {
        self.check_point(z, out)?;
        dispatch!(self.kernel, |s| self.direct_with(s, z, out));
        Ok(())
    }

    fn check_point(&self, z: &[f64; D], out: &[f64]) -> Result<(), RbfError> {
        crate::check_len("out", self.nodes(), out.len())?;
        crate::check_finite("z", z)
    }

    /// The basis by the network's path (separable grid or direct) with the vector
    /// operations of `s`; for callers already inside [`dispatch!`] (the fused step).
    #[inline(always)]
    pub(crate) fn basis_with<V: Simd>(&self, s: V, z: &[f64; D], out: &mut [f64]) {
        match &self.grid {
            Some(plan) => grid::grid_basis(s, plan, z, out),
            None => self.direct_with(s, z, out),
        }
    }

    #[inline(always)]
    fn direct_with<V: Simd>(&self, s: V, z: &[f64; D], out: &mut [f64]) {
        let (coords, stride) = self.centres.padded();
        ops::basis(s, coords, stride, self.neg_q.as_ref(), z, out);
    }
}

#[cfg(feature = "serde")]
mod serde_impl {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    use super::RbfNet;
    use crate::{Centres, Storage, Widths};

    /// Serialised form of [`RbfNet`].
    #[derive(Serialize)]
    #[serde(bound = "")]
    struct NetRef<'a, const D: usize, S: Storage> {
        centres: &'a Centres<D, S>,
        widths: &'a Widths,
    }

    /// Deserialised form of [`RbfNet`].
    #[derive(Deserialize)]
    struct NetRepr<const D: usize> {
        centres: Centres<D>,
        widths: Widths,
    }

    impl<const D: usize, S: Storage> Serialize for RbfNet<D, S> {
        fn serialize<Z: Serializer>(&self, serializer: Z) -> Result<Z::Ok, Z::Error> {
            NetRef {
                centres: &self.centres,
                widths: &self.widths,
            }
            .serialize(serializer)
        }
    }

    impl<'de, const D: usize> Deserialize<'de> for RbfNet<D> {
        fn deserialize<Z: Deserializer<'de>>(deserializer: Z) -> Result<Self, Z::Error> {
            let repr = NetRepr::<D>::deserialize(deserializer)?;
            RbfNet::new(repr.centres, repr.widths).map_err(serde::de::Error::custom)
        }
    }
}
