//! The basis of a batch of points into faer matrices (feature `batch`).

use alloc::vec;

use faer::{Mat, MatMut, MatRef};
#[cfg(feature = "parallel")]
use rayon::prelude::*;

use super::RbfNet;
use crate::kernel::batch::{self, Columns, TILE, Tile};
use crate::kernel::dispatch;
use crate::{RbfError, Storage};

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

/// `Sync` storage: the tiles may run on several threads.
impl<const D: usize, S: Storage + Sync> RbfNet<D, S> {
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

    /// The batch into contiguous columns, one rayon task per tile of points (feature
    /// `parallel`; else tile after tile on the calling thread).
    fn batch_columns(&self, points: MatRef<'_, f64>, out: Columns<'_>) {
        let levels = self.grid.as_ref().map_or(0, |g| g.level_values().len());
        #[cfg(feature = "parallel")]
        out.par_row_chunks_mut(TILE).enumerate().for_each_init(
            || vec![[0.0; TILE]; levels],
            |e, (t, rows)| self.batch_tile(points, t, e, rows),
        );
        #[cfg(not(feature = "parallel"))]
        {
            let mut e = vec![[0.0; TILE]; levels];
            let mut rest = out;
            let mut t = 0;
            while rest.nrows() > 0 {
                let n = rest.nrows().min(TILE);
                let (rows, after) = rest.split_at_row_mut(n);
                self.batch_tile(points, t, &mut e, rows);
                rest = after;
                t += 1;
            }
        }
    }

    /// Tile `t` of the points (`rows`: its rows of the output), `e` the grid path's scratch.
    fn batch_tile(
        &self,
        points: MatRef<'_, f64>,
        t: usize,
        e: &mut [[f64; TILE]],
        rows: Columns<'_>,
    ) {
        let (coords, stride) = self.centres.padded();
        let tile = Tile::<D>::new(rows.nrows(), |i, a| points[(t * TILE + i, a)]);
        dispatch!(self.kernel, |s| match &self.grid {
            Some(plan) => batch::grid(s, plan, &tile, e, rows),
            None => batch::direct(s, coords, stride, self.neg_q.as_ref(), &tile, rows),
        });
    }
}
