//! Small checks on fixed-size matrices shared by the models.

use nalgebra::{SMatrix, SVector};

use crate::ModelError;

/// Relative tolerance on asymmetry, |A − Aᵀ| ≤ tol · max|A|, for matrices called symmetric.
const SYMMETRY_TOL: f64 = 1e-12;

/// Checks that every entry of the parameter `m` is finite ([`ModelError::NonFinite`] with the
/// first offending value otherwise: a parameter, unlike a state, is reported by value).
pub fn check_finite_param<const R: usize, const C: usize>(
    field: &'static str,
    m: &SMatrix<f64, R, C>,
) -> Result<(), ModelError> {
    match m.iter().find(|v| !v.is_finite()) {
        Some(&value) => Err(ModelError::NonFinite { field, value }),
        None => Ok(()),
    }
}

/// Checks that the parameter `m` is finite, symmetric and positive-definite (Cholesky
/// succeeds).
pub fn check_spd<const N: usize>(
    field: &'static str,
    m: &SMatrix<f64, N, N>,
) -> Result<(), ModelError> {
    check_finite_param(field, m)?;
    let scale = m.amax().max(f64::MIN_POSITIVE);
    if (m - m.transpose()).amax() > SYMMETRY_TOL * scale || m.cholesky().is_none() {
        return Err(ModelError::NotPositiveDefinite { field });
    }
    Ok(())
}

/// Checks that every entry of `v` is finite.
pub fn check_finite_vec<const N: usize>(
    field: &'static str,
    v: &SVector<f64, N>,
) -> Result<(), ModelError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(ModelError::NonFiniteState { field })
    }
}

/// Inverts a square matrix, returning it with a lower bound on its smallest singular value.
///
/// The bound is `s = 1 / ‖A⁻¹‖_F`; since `‖A⁻¹‖₂ ≤ ‖A⁻¹‖_F ≤ √N ‖A⁻¹‖₂`, it satisfies
/// `σ_min(A) / √N ≤ s ≤ σ_min(A)`. An exactly singular matrix gives `s = 0` and no inverse.
pub fn inverse_with_sigma_bound<const N: usize>(
    a: &SMatrix<f64, N, N>,
) -> (Option<SMatrix<f64, N, N>>, f64) {
    match a.try_inverse() {
        Some(inv) if inv.iter().all(|v| v.is_finite()) => {
            let s = 1.0 / inv.norm();
            (Some(inv), s)
        }
        _ => (None, 0.0),
    }
}
