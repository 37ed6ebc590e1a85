//! The Gaussian RBF network: centres, widths and basis evaluation.

use faer::{Mat, MatMut, MatRef};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::aligned::{AlignedVec, BasisBuffer};
use crate::kernel::batch::{self, Columns, TILE, Tile};
use crate::kernel::grid::{self, GridPlan};
use crate::kernel::{Kernel, Simd, dispatch, ops};
use crate::{Centres, RbfError, Widths};

/// The separable path keeps `Σ_a levels_a` values on the stack, at most this many (e.g. 8
/// axes of 8 levels: 16.7 M nodes); larger grids use the direct path.
pub const MAX_GRID_LEVELS: usize = 64;
const _: () = assert!(MAX_GRID_LEVELS.is_multiple_of(ops::MAX_LANES));

/// A `rows × cols` matrix of zeros, or [`RbfError::OutOfMemory`] (`try_reserve`: the
/// sizes come from user input).
fn zeros(rows: usize, cols: usize) -> Result<Mat<f64>, RbfError> {
    let mut m = Mat::new();
    m.try_reserve(rows, cols)
        .map_err(|_| RbfError::OutOfMemory {
            what: "basis matrix",
            bytes: rows as u128 * cols as u128 * 8,
        })?;
    m.resize_with(rows, cols, |_, _| 0.0);
    Ok(m)
}

/// A Gaussian RBF network over `ℝ^D`: `φ_k(Z) = exp(−‖Z − c_k‖² / b_k²)`, `k < L`.
///
/// Immutable once built (the *model*); evaluation writes into caller buffers. Serialises as
/// its centres and widths; the instruction set is chosen again on loading.
///
/// # Evaluation paths
/// * **Direct**: per node, `x_k = −‖Z − c_k‖²·(1/b_k²)` then the vectorised `exp`
///   ([`crate::exp`]), 8 nodes per AVX-512 vector.
/// * **Separable grid** (automatic when the centres are a tensor grid with
///   [`Widths::Uniform`] and `Σ_a levels_a ≤` [`MAX_GRID_LEVELS`]): `φ_k = Π_a e_{a,j_a}`
///   with `e_{a,j} = exp(−(Z_a − level_a[j])²/b²)`: `Σ_a levels_a` exps (17 for the paper's
///   grid instead of 256) and about `2L` products (doubling the products axis by axis;
///   see `kernel::grid::grid_basis`).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(try_from = "NetRepr<D>", into = "NetRepr<D>")]
pub struct RbfNet<const D: usize> {
    centres: Centres<D>,
    widths: Widths,
    /// `−1/b_k²`, padded with zeros and aligned like the centres.
    neg_q: AlignedVec,
    grid: Option<GridPlan<D>>,
    kernel: Kernel,
}

impl<const D: usize> RbfNet<D> {
    /// A network with the given centres and widths, on the widest instruction set of this CPU.
    ///
    /// # Errors
    /// [`RbfError::InvalidWidth`] if a width is not positive and finite or so small that
    /// `1/b²` overflows; [`RbfError::LengthMismatch`] if per-node widths do not match the
    /// centres; [`RbfError::OutOfMemory`] if `−1/b²` cannot be allocated.
    pub fn new(centres: Centres<D>, widths: Widths) -> Result<Self, RbfError> {
        widths.validate(centres.len())?;
        let (_, stride) = centres.padded();
        let mut neg_q = AlignedVec::try_zeros(stride, "widths")?;
        for (k, q) in neg_q.as_mut_slice()[..centres.len()].iter_mut().enumerate() {
            let b = widths.get(k).unwrap_or(f64::NAN);
            *q = -1.0 / (b * b);
            if !q.is_finite() {
                return Err(RbfError::InvalidWidth { node: k, value: b });
            }
        }
        let grid = match (&widths, centres.grid_levels()) {
            (Widths::Uniform(b), Some(levels)) => GridPlan::new(levels, *b),
            _ => None,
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

    /// A zeroed buffer for `φ` (L values, 64-byte aligned: the fastest `out` of
    /// [`RbfNet::basis_into`] and `phi` of [`RbfNet::predict_adapt`]).
    #[must_use]
    pub fn basis_buffer(&self) -> BasisBuffer {
        BasisBuffer::zeros(self.nodes())
    }

    /// The centres.
    #[must_use]
    pub fn centres(&self) -> &Centres<D> {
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

    /// The basis matrix `Φ[i, k] = φ_k(points[i, ·])` (points × nodes) of a batch of points
    /// (one per row, `D` columns): [`RbfNet::basis_batch_into`] into a new matrix.
    ///
    /// # Errors
    /// As [`RbfNet::basis_batch_into`], and [`RbfError::OutOfMemory`] if the matrix cannot
    /// be allocated.
    pub fn basis_batch(&self, points: MatRef<'_, f64>) -> Result<Mat<f64>, RbfError> {
        self.check_points(points)?;
        let mut phi = zeros(points.nrows(), self.nodes())?;
        self.basis_batch_into(points, phi.as_mut())?;
        Ok(phi)
    }

    /// `out[(i, k)] = φ_k(points[i, ·])` for a batch of points (one per row, `D` columns) and
    /// every node: the basis matrix, points × nodes, written in place (every entry once, no
    /// scratch matrix), split over the rayon thread pool in tiles of 64 points.
    ///
    /// Vectorised across points: for one node, consecutive points are one vector, so the
    /// values go to `out`'s columns as contiguous stores (fastest with contiguous columns,
    /// as in any `Mat`; another layout, e.g. a transposed view, is filled through a
    /// column-major copy).
    ///
    /// # Accuracy
    /// Each entry is computed by the operations of the single-point path for its point: on
    /// the direct path the same bits as [`RbfNet::basis_direct_into`] on the same kernel; on
    /// the separable grid path the same factors, multiplied in axis order, so within the
    /// bound of [`RbfNet::basis_into`] (its products are grouped differently).
    ///
    /// # Errors
    /// [`RbfError::LengthMismatch`] if `points.ncols() != D` or `out` is not
    /// `points.nrows() × nodes()`, [`RbfError::NonFinite`] for a non-finite coordinate
    /// (index `row·D + col`). `out` is unchanged on error.
    pub fn basis_batch_into(
        &self,
        points: MatRef<'_, f64>,
        out: MatMut<'_, f64>,
    ) -> Result<(), RbfError> {
        self.check_points(points)?;
        crate::check_len("out rows", points.nrows(), out.nrows())?;
        crate::check_len("out columns", self.nodes(), out.ncols())?;
        if out.row_stride() == 1 {
            if let Some(columns) = out.try_as_col_major_mut() {
                self.batch_columns(points, columns);
            }
        } else {
            let mut copy = zeros(points.nrows(), self.nodes())?;
            if let Some(columns) = copy.as_mut().try_as_col_major_mut() {
                self.batch_columns(points, columns);
            }
            let mut out = out;
            out.copy_from(&copy);
        }
        Ok(())
    }

    /// `points`: `D` columns of finite values.
    fn check_points(&self, points: MatRef<'_, f64>) -> Result<(), RbfError> {
        crate::check_len("points columns", D, points.ncols())?;
        for i in 0..points.nrows() {
            for a in 0..D {
                if !points[(i, a)].is_finite() {
                    return Err(RbfError::NonFinite {
                        what: "points",
                        index: i * D + a,
                    });
                }
            }
        }
        Ok(())
    }

    /// The batch into contiguous columns, one rayon task per tile of points.
    fn batch_columns(&self, points: MatRef<'_, f64>, out: Columns<'_>) {
        let (coords, stride) = self.centres.padded();
        let levels = self.grid.as_ref().map_or(0, |g| g.level_values().len());
        out.par_row_chunks_mut(TILE).enumerate().for_each_init(
            || vec![[0.0; TILE]; levels],
            |e, (t, rows)| {
                let tile = Tile::<D>::new(rows.nrows(), |i, a| points[(t * TILE + i, a)]);
                dispatch!(self.kernel, |s| match &self.grid {
                    Some(plan) => batch::grid(s, plan, &tile, e, rows),
                    None => batch::direct(s, coords, stride, self.neg_q.as_slice(), &tile, rows),
                });
            },
        );
    }

    fn check_point(&self, z: &[f64; D], out: &[f64]) -> Result<(), RbfError> {
        crate::check_len("out", self.nodes(), out.len())?;
        crate::check_finite("z", z)
    }

    /// The basis by the network's path (separable grid or direct) with the vector
    /// operations of `s`; for callers already inside [`dispatch!`] (the fused step).
    #[inline(always)]
    pub(crate) fn basis_with<S: Simd>(&self, s: S, z: &[f64; D], out: &mut [f64]) {
        match &self.grid {
            Some(plan) => grid::grid_basis(s, plan, z, out),
            None => self.direct_with(s, z, out),
        }
    }

    #[inline(always)]
    fn direct_with<S: Simd>(&self, s: S, z: &[f64; D], out: &mut [f64]) {
        let (coords, stride) = self.centres.padded();
        ops::basis(s, coords, stride, self.neg_q.as_slice(), z, out);
    }
}

/// Serialised form of [`RbfNet`].
#[derive(Serialize, Deserialize)]
struct NetRepr<const D: usize> {
    centres: Centres<D>,
    widths: Widths,
}

impl<const D: usize> From<RbfNet<D>> for NetRepr<D> {
    fn from(net: RbfNet<D>) -> Self {
        Self {
            centres: net.centres,
            widths: net.widths,
        }
    }
}

impl<const D: usize> TryFrom<NetRepr<D>> for RbfNet<D> {
    type Error = RbfError;

    fn try_from(repr: NetRepr<D>) -> Result<Self, RbfError> {
        RbfNet::new(repr.centres, repr.widths)
    }
}
