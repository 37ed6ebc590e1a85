//! The one error type of the crate.

use thiserror::Error;

/// What went wrong when building or evaluating a model.
///
/// Every variant names the offending field or quantity, so that a user who passed a bad
/// parameter set, or drove the arm into a singularity, reads what to fix.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ModelError {
    /// A parameter that must be finite is NaN or infinite.
    #[error("`{field}` must be finite, got {value}")]
    NonFinite {
        /// The parameter's name.
        field: &'static str,
        /// The value given.
        value: f64,
    },
    /// A parameter that must be strictly positive is zero or negative.
    #[error("`{field}` must be > 0, got {value}")]
    NonPositive {
        /// The parameter's name.
        field: &'static str,
        /// The value given.
        value: f64,
    },
    /// A parameter that must be non-negative is negative.
    #[error("`{field}` must be >= 0, got {value}")]
    Negative {
        /// The parameter's name.
        field: &'static str,
        /// The value given.
        value: f64,
    },
    /// A matrix that must be symmetric positive-definite is not.
    #[error("`{field}` must be symmetric positive-definite")]
    NotPositiveDefinite {
        /// The matrix's name.
        field: &'static str,
    },
    /// A direction that must have unit length (or at least non-zero length) is degenerate.
    #[error("`{field}` must be a non-zero vector")]
    ZeroVector {
        /// The vector's name.
        field: &'static str,
    },
    /// An inverse-kinematics target lies outside the annulus the arm can reach.
    #[error(
        "target at distance {distance} m is out of reach: the arm reaches [{min_reach}, {max_reach}] m"
    )]
    Unreachable {
        /// Distance of the target from the base.
        distance: f64,
        /// Smallest reachable distance, |l1 − l2|.
        min_reach: f64,
        /// Largest reachable distance, l1 + l2.
        max_reach: f64,
    },
    /// The Jacobian is (nearly) singular, so task-space quantities are undefined.
    #[error(
        "Jacobian near-singular: singular-value bound 1/‖J⁻¹‖_F = {sigma_bound:.3e} < threshold {threshold:.3e}"
    )]
    Singular {
        /// The lower bound `1/‖J⁻¹‖_F` on the smallest singular value of J (0 if J is singular).
        sigma_bound: f64,
        /// The threshold below which the task-space view refuses to answer.
        threshold: f64,
    },
    /// A state or input handed to a model is not finite.
    #[error("non-finite value in `{field}`")]
    NonFiniteState {
        /// Which state or input.
        field: &'static str,
    },
}

/// Checks that `value` is finite, returning it.
pub(crate) fn finite(field: &'static str, value: f64) -> Result<f64, ModelError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ModelError::NonFinite { field, value })
    }
}

/// Checks that `value` is finite and strictly positive, returning it.
pub(crate) fn positive(field: &'static str, value: f64) -> Result<f64, ModelError> {
    if finite(field, value)? > 0.0 {
        Ok(value)
    } else {
        Err(ModelError::NonPositive { field, value })
    }
}

/// Checks that `value` is finite and non-negative, returning it.
pub(crate) fn non_negative(field: &'static str, value: f64) -> Result<f64, ModelError> {
    if finite(field, value)? >= 0.0 {
        Ok(value)
    } else {
        Err(ModelError::Negative { field, value })
    }
}
