//! The integrators' error types: a bad configuration, and a failed integration.

use thiserror::Error;

/// An integrator configuration that breaks a rule (checked at construction).
#[derive(Debug, Clone, Copy, PartialEq, Error)]
#[error("`{field}` must be {rule}, got {value}")]
pub struct ConfigError {
    /// The setting's name (`dt`, `rtol`, `atol`, `h_min`, ...).
    pub field: &'static str,
    /// The rule it breaks, e.g. "finite and > 0".
    pub rule: &'static str,
    /// The value given.
    pub value: f64,
}

/// Checks `value` against `ok`, naming `field` and `rule` on failure.
pub(crate) fn check(
    field: &'static str,
    rule: &'static str,
    value: f64,
    ok: impl FnOnce(f64) -> bool,
) -> Result<f64, ConfigError> {
    if value.is_finite() && ok(value) {
        Ok(value)
    } else {
        Err(ConfigError { field, rule, value })
    }
}

/// Why an integration stopped. `E` is the right-hand side's own error, passed through.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum IntegrateError<E> {
    /// The right-hand side `f(t, y)` failed.
    #[error("right-hand side failed at t = {t}: {source}")]
    Rhs {
        /// Time of the failing evaluation.
        t: f64,
        /// The right-hand side's error.
        #[source]
        source: E,
    },
    /// A state, derivative or guard value is NaN or infinite.
    #[error("non-finite {what} at t = {t}")]
    NonFinite {
        /// Which quantity: `"state"`, `"derivative"` or `"guard"`.
        what: &'static str,
        /// Time at which it appeared.
        t: f64,
    },
    /// The adaptive step size fell below `h_min`: the problem is too stiff or singular there
    /// for the tolerances asked.
    #[error("step size collapsed to {h:e} s (< h_min = {h_min:e} s) at t = {t}")]
    StepUnderflow {
        /// Time at which the step collapsed.
        t: f64,
        /// The step size the controller asked for.
        h: f64,
        /// The configured lower bound.
        h_min: f64,
    },
    /// The interval to integrate is not finite or runs backwards.
    #[error(
        "cannot integrate from t = {from} to t = {to}: times must be finite and non-decreasing"
    )]
    BadInterval {
        /// Start time.
        from: f64,
        /// End time.
        to: f64,
    },
}

/// Evaluates `f(t, y)`, tagging a failure with `t` and rejecting a non-finite derivative.
pub(crate) fn eval<S, E, F>(f: &mut F, t: f64, y: &S) -> Result<S, IntegrateError<E>>
where
    S: sea_dynamics::OdeState,
    F: FnMut(f64, &S) -> Result<S, E>,
{
    let d = f(t, y).map_err(|source| IntegrateError::Rhs { t, source })?;
    if d.is_finite() {
        Ok(d)
    } else {
        Err(IntegrateError::NonFinite {
            what: "derivative",
            t,
        })
    }
}

/// Checks that `[from, to]` is a finite, non-decreasing interval.
pub(crate) fn check_interval<E>(from: f64, to: f64) -> Result<(), IntegrateError<E>> {
    if from.is_finite() && to.is_finite() && to >= from {
        Ok(())
    } else {
        Err(IntegrateError::BadInterval { from, to })
    }
}
