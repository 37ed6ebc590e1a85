//! The error type of the estimation stage.

use sea_dynamics::ModelError;
use thiserror::Error;

/// What went wrong when building an estimator or feeding it a sample.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum EstimationError {
    /// A configuration value breaks a rule; `field` names it.
    #[error("invalid estimation config `{field}`: {rule}")]
    Config {
        /// The offending field, e.g. `positions.bandwidth`.
        field: &'static str,
        /// The rule it breaks.
        rule: &'static str,
    },
    /// A sample or the sample period is not finite (or the period is not positive). The
    /// estimator's state is left untouched.
    #[error("non-finite or invalid estimation input `{field}`")]
    BadInput {
        /// Which input.
        field: &'static str,
    },
    /// The configuration passes measured velocities through, but the sample carries none.
    #[error("velocities are to be passed through, but the sample has no measured `{field}`")]
    MissingVelocity {
        /// Which velocity (`velocity` or `actuator.velocity`).
        field: &'static str,
    },
    /// The model-driven link observer ([`super::ModelObserver`]) cannot run: `reason` says
    /// what it lacks (a link model, the force that drives the link).
    #[error(
        "the link's velocities come from its model (`velocities.kind = \"model\"`), but {reason}"
    )]
    LinkModelUnavailable {
        /// What is missing.
        reason: &'static str,
    },
    /// The link model refused the observer's state (e.g. a singular configuration).
    #[error("link model: {0}")]
    LinkModel(#[from] ModelError),
    /// The link model's inertia at the observer's state is not positive definite.
    #[error("link model: the inertia at the observed state is not positive definite")]
    LinkModelInertia,
    /// An estimate would not be finite (inputs of absurd size); the state is left untouched.
    #[error("estimate `{field}` is not finite")]
    NonFiniteOutput {
        /// Which estimate.
        field: &'static str,
    },
}

/// `Err(BadInput { field })` unless every entry of `v` is finite.
pub(crate) fn finite<const N: usize>(
    v: &nalgebra::SVector<f64, N>,
    field: &'static str,
) -> Result<(), EstimationError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(EstimationError::BadInput { field })
    }
}

/// `Err(BadInput { field: "dt" })` unless `dt` is finite and positive.
pub(crate) fn period(dt: f64) -> Result<(), EstimationError> {
    if dt.is_finite() && dt > 0.0 {
        Ok(())
    } else {
        Err(EstimationError::BadInput { field: "dt" })
    }
}

/// `LinkModelUnavailable { reason }`: why the model observer cannot run.
pub(crate) fn unavailable(reason: &'static str) -> EstimationError {
    EstimationError::LinkModelUnavailable { reason }
}

/// `x`, if it is finite and > 0; else `Err(Config { field, rule })`.
pub(crate) fn positive(
    x: f64,
    field: &'static str,
    rule: &'static str,
) -> Result<f64, EstimationError> {
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err(EstimationError::Config { field, rule })
    }
}
