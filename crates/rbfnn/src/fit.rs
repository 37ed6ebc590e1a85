//! Least-squares (ridge) fitting of a weight block to samples.

use alloc::vec::Vec;
use faer::linalg::solvers::{Solve, SolveLstsq};

use faer::{Mat, MatRef, Side};

use crate::{RbfError, RbfNet, WeightBlock, check_len};

/// How the ridge problem is solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Solver {
    /// Cholesky of the normal equations `(ΦᵀΦ + λI) W = ΦᵀY`: fastest; squares the condition
    /// number, so it needs λ > 0 for a badly conditioned basis.
    #[default]
    Cholesky,
    /// Householder QR of `[Φ; √λ·I]` against `[Y; 0]`: the backward-stable choice.
    Qr,
}

/// Error of a block's estimates against samples, over all outputs and samples.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ErrorStats {
    /// `max |ŷ − y|`.
    pub max_abs: f64,
    /// `(mean (ŷ − y)²)^½`.
    pub rms: f64,
    /// Number of samples (rows).
    pub samples: usize,
}

impl WeightBlock {
    /// Sets the weights to the ridge least-squares fit
    /// `W = argmin ‖Φ W − Y‖²_F + λ‖W‖²_F` with `Φ = net.basis_batch(inputs)` (samples ×
    /// nodes) and `Y = targets` (samples × outputs), and returns the training error.
    ///
    /// # Errors
    /// [`RbfError::LengthMismatch`] for mismatched rows, outputs or nodes;
    /// [`RbfError::NonFinite`] for non-finite samples; [`RbfError::InvalidParameter`] for
    /// λ < 0 or non-finite; [`RbfError::Singular`] if the problem has no unique solution
    /// (Cholesky: not positive definite; QR with λ = 0: fewer samples than nodes). The
    /// weights are unchanged on error.
    pub fn fit_ridge<const D: usize>(
        &mut self,
        net: &RbfNet<D>,
        inputs: MatRef<'_, f64>,
        targets: MatRef<'_, f64>,
        ridge: f64,
        solver: Solver,
    ) -> Result<ErrorStats, RbfError> {
        if !(ridge >= 0.0 && ridge.is_finite()) {
            return Err(RbfError::InvalidParameter {
                what: "ridge",
                value: ridge,
                rule: ">= 0 and finite",
            });
        }
        let phi = self.check_samples(net, inputs, targets)?;
        let nodes = self.nodes();
        let w = match solver {
            Solver::Cholesky => {
                let mut gram = phi.transpose() * &phi;
                for k in 0..nodes {
                    gram[(k, k)] += ridge;
                }
                let llt = gram.llt(Side::Lower).map_err(|_| RbfError::Singular)?;
                llt.solve(phi.transpose() * targets)
            }
            Solver::Qr => {
                let rows = phi.nrows();
                if ridge == 0.0 && rows < nodes {
                    return Err(RbfError::Singular);
                }
                let extra = if ridge > 0.0 { nodes } else { 0 };
                let a = Mat::from_fn(rows + extra, nodes, |i, k| {
                    if i < rows {
                        phi[(i, k)]
                    } else if i - rows == k {
                        ridge.sqrt()
                    } else {
                        0.0
                    }
                });
                let b = Mat::from_fn(rows + extra, self.outputs(), |i, j| {
                    if i < rows { targets[(i, j)] } else { 0.0 }
                });
                a.qr().solve_lstsq(&b)
            }
        };
        let weights: Vec<f64> = (0..self.outputs())
            .flat_map(|j| (0..nodes).map(move |k| (k, j)))
            .map(|ij| w[ij])
            .collect();
        check_finite_fit(&weights)?;
        *self =
            WeightBlock::from_weights(self.outputs(), nodes, weights)?.with_kernel(self.kernel());
        Ok(errors(&phi, self, targets))
    }

    /// The error of this block's estimates against held-out samples.
    ///
    /// # Errors
    /// As [`WeightBlock::fit_ridge`] for the shapes and values of the samples.
    pub fn evaluate<const D: usize>(
        &self,
        net: &RbfNet<D>,
        inputs: MatRef<'_, f64>,
        targets: MatRef<'_, f64>,
    ) -> Result<ErrorStats, RbfError> {
        let phi = self.check_samples(net, inputs, targets)?;
        Ok(errors(&phi, self, targets))
    }

    /// Checks shapes and values; returns the basis matrix of the inputs.
    fn check_samples<const D: usize>(
        &self,
        net: &RbfNet<D>,
        inputs: MatRef<'_, f64>,
        targets: MatRef<'_, f64>,
    ) -> Result<Mat<f64>, RbfError> {
        check_len("block nodes", net.nodes(), self.nodes())?;
        check_len("target rows", inputs.nrows(), targets.nrows())?;
        check_len("target columns", self.outputs(), targets.ncols())?;
        for i in 0..targets.nrows() {
            for j in 0..targets.ncols() {
                if !targets[(i, j)].is_finite() {
                    return Err(RbfError::NonFinite {
                        what: "targets",
                        index: i * targets.ncols() + j,
                    });
                }
            }
        }
        net.basis_batch(inputs)
    }
}

/// Rejects a solution that overflowed (a numerically singular system).
fn check_finite_fit(weights: &[f64]) -> Result<(), RbfError> {
    if weights.iter().all(|w| w.is_finite()) {
        Ok(())
    } else {
        Err(RbfError::Singular)
    }
}

/// Max and RMS of `Φ·Wᵀ − Y`.
fn errors(phi: &Mat<f64>, block: &WeightBlock, targets: MatRef<'_, f64>) -> ErrorStats {
    let (rows, outputs) = (targets.nrows(), targets.ncols());
    let weights = block.to_vec();
    let w = MatRef::from_row_major_slice(&weights, outputs, block.nodes());
    let predicted = phi * w.transpose();
    let (mut max_abs, mut sum_sq) = (0.0_f64, 0.0);
    for j in 0..outputs {
        for i in 0..rows {
            let e = predicted[(i, j)] - targets[(i, j)];
            max_abs = max_abs.max(e.abs());
            sum_sq += e * e;
        }
    }
    let count = (rows * outputs).max(1) as f64;
    ErrorStats {
        max_abs,
        rms: (sum_sq / count).sqrt(),
        samples: rows,
    }
}
