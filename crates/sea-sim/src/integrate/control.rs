//! Step-size control for the embedded pair: the scaled error norm and the PI controller.
//!
//! Both follow Hairer's `DOPRI5` code (Hairer–Nørsett–Wanner, *Solving ODEs I*, §II.4 (4.11)
//! for the norm, and §IV.2 / Gustafsson's PI controller for the step update) except that the
//! norm is the maximum norm rather than the root mean square.

use sea_dynamics::OdeState;

use super::error::{ConfigError, check};

/// Parameters of the PI step-size controller.
///
/// After a step with scaled error `err`, the next step is `h_new = h / fac` with
/// `fac = clamp(err^(1/5 − 0.75 β) / err_prev^β / safety, 1/fac_max, 1/fac_min)`, where `err_prev`
/// is the error of the last accepted step (at least 1e-4). A rejected step shrinks by
/// `min(1/fac_min, err^(1/5 − 0.75 β) / safety)`, and the step after a rejection may not grow.
/// `β = 0` is the standard (I-only) controller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepControl {
    /// Safety factor in `(0, 1)`; Hairer's 0.9.
    pub safety: f64,
    /// Smallest factor a step may shrink by, in `(0, 1)`; Hairer's 0.2.
    pub fac_min: f64,
    /// Largest factor a step may grow by, `> 1`; Hairer's 10.
    pub fac_max: f64,
    /// PI gain `β` in `[0, 0.2]`; Hairer's 0.04 for DOPRI5.
    pub beta: f64,
}

impl Default for StepControl {
    fn default() -> Self {
        Self {
            safety: 0.9,
            fac_min: 0.2,
            fac_max: 10.0,
            beta: 0.04,
        }
    }
}

impl StepControl {
    /// Checks every parameter against its documented range.
    pub fn validate(self) -> Result<Self, ConfigError> {
        check("safety", "in (0, 1)", self.safety, |v| v > 0.0 && v < 1.0)?;
        check("fac_min", "in (0, 1)", self.fac_min, |v| v > 0.0 && v < 1.0)?;
        check("fac_max", "finite and > 1", self.fac_max, |v| v > 1.0)?;
        check("beta", "in [0, 0.2]", self.beta, |v| {
            (0.0..=0.2).contains(&v)
        })?;
        Ok(self)
    }
}

/// The controller's memory between steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Controller {
    params: StepControl,
    err_prev: f64,
    rejected_last: bool,
}

impl Controller {
    pub(crate) fn new(params: StepControl) -> Self {
        Self {
            params,
            err_prev: 1e-4,
            rejected_last: false,
        }
    }

    fn expo(&self) -> f64 {
        0.2 - 0.75 * self.params.beta
    }

    /// The next step after an accepted step of size `h` with scaled error `err ≤ 1`.
    pub(crate) fn accept(&mut self, h: f64, err: f64) -> f64 {
        let p = &self.params;
        let fac = (err.powf(self.expo()) / self.err_prev.powf(p.beta) / p.safety)
            .clamp(1.0 / p.fac_max, 1.0 / p.fac_min);
        self.err_prev = err.max(1e-4);
        let h_new = h / fac;
        let h_new = if self.rejected_last {
            h_new.min(h)
        } else {
            h_new
        };
        self.rejected_last = false;
        h_new
    }

    /// The retry step after a rejected step of size `h` with scaled error `err > 1` (an
    /// overflowed trial has `err = ∞` and takes the largest shrink).
    pub(crate) fn reject(&mut self, h: f64, err: f64) -> f64 {
        let p = &self.params;
        self.rejected_last = true;
        h / (err.powf(self.expo()) / p.safety).min(1.0 / p.fac_min)
    }
}

/// `max_i |y₁ᵢ − ŷ₁ᵢ| / (atol + rtol · max(|y₀ᵢ|, |y₁ᵢ|))`: below 1 the step is accepted.
/// Infinite when the trial overflowed (any non-finite ratio counts as `∞`).
pub(crate) fn error_norm<S: OdeState>(y0: &S, y1: &S, y1_hat: &S, rtol: f64, atol: f64) -> f64 {
    y0.components()
        .zip(y1.components())
        .zip(y1_hat.components())
        .map(|((a, b), c)| {
            let d = (b - c).abs() / (atol + rtol * a.abs().max(b.abs()));
            if d.is_finite() { d } else { f64::INFINITY }
        })
        .fold(0.0, f64::max)
}
