//! Gain matrices as users write them in config files: a scalar, a diagonal, or a full matrix.

use alloc::{format, vec::Vec};
use nalgebra::SMatrix;

use crate::ControlError;

/// A square gain matrix in a config: `30` (30·I), `[30, 40]` (diagonal) or `[[30, 0], [0, 40]]`
/// (full, row-major).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(untagged))]
pub enum MatrixSpec {
    /// `s · I`.
    Scalar(f64),
    /// `diag(d)`.
    Diagonal(Vec<f64>),
    /// Full matrix, row-major.
    Full(Vec<Vec<f64>>),
}

impl From<f64> for MatrixSpec {
    fn from(s: f64) -> Self {
        Self::Scalar(s)
    }
}

impl MatrixSpec {
    /// The matrix, checked to be `N × N`, finite, symmetric and positive-definite.
    pub fn spd<const N: usize>(&self, field: &str) -> Result<SMatrix<f64, N, N>, ControlError> {
        let m = self.matrix::<N>(field)?;
        let asym = (m - m.transpose()).amax();
        if asym > 1e-12 * m.amax().max(f64::MIN_POSITIVE) || m.cholesky().is_none() {
            return Err(ControlError::config(
                field,
                "must be symmetric positive-definite",
            ));
        }
        Ok(m)
    }

    /// The matrix, checked to be `N × N` and finite.
    pub fn matrix<const N: usize>(&self, field: &str) -> Result<SMatrix<f64, N, N>, ControlError> {
        let m: SMatrix<f64, N, N> = match self {
            Self::Scalar(s) => SMatrix::identity() * *s,
            Self::Diagonal(d) => {
                if d.len() != N {
                    return Err(ControlError::config(
                        field,
                        format!("diagonal needs {N} entries, got {}", d.len()),
                    ));
                }
                SMatrix::from_diagonal(&nalgebra::SVector::from_column_slice(d))
            }
            Self::Full(rows) => {
                if rows.len() != N || rows.iter().any(|r| r.len() != N) {
                    return Err(ControlError::config(
                        field,
                        format!("matrix must be {N}×{N}"),
                    ));
                }
                #[allow(
                    clippy::indexing_slicing,
                    reason = "N rows of N entries, checked above"
                )]
                SMatrix::from_fn(|i, j| rows[i][j])
            }
        };
        if m.iter().any(|v| !v.is_finite()) {
            return Err(ControlError::config(field, "must be finite"));
        }
        Ok(m)
    }
}

/// Checks that a scalar config value is finite and `> 0`.
pub(crate) fn positive(field: &str, v: f64) -> Result<f64, ControlError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(ControlError::config(
            field,
            format!("must be finite and > 0, got {v}"),
        ))
    }
}

/// Checks that a scalar config value is finite and `≥ 0`.
pub(crate) fn non_negative(field: &str, v: f64) -> Result<f64, ControlError> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(ControlError::config(
            field,
            format!("must be finite and >= 0, got {v}"),
        ))
    }
}
