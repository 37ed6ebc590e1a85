//! The σ-modified adaptation law `ẇ_i = −Γ(φ s_i + σ w_i)` and its discretisation.

#[cfg(feature = "alloc")]
use alloc::vec::Vec;

use crate::RbfError;
use crate::math;

/// The adaptation gain Γ (positive definite, diagonal).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Gain {
    /// Γ = γ·I.
    Scalar(f64),
    /// Γ = diag(γ_0, …, γ_{L−1}), one entry per node (feature `alloc`).
    #[cfg(feature = "alloc")]
    Diagonal(Vec<f64>),
}

/// How one step of length `dt` is taken.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Discretisation {
    /// Forward Euler: `w ← (1 − Γσ dt)·w − Γ dt·φ s`.
    Euler,
    /// Exact for `φ s` held over the step (zero-order hold):
    /// `w ← e^{−Γσ dt}·w − ((1 − e^{−Γσ dt})/σ)·φ s` (and `Γ dt` in place of the second
    /// factor when σ = 0). Unconditionally stable in the σ term.
    ExactDecay,
}

/// The law (17) of the paper for one weight block: `ẇ_i = −Γ(φ(Z)·s_i + σ·w_i)`, where
/// `s_i` is the block's scalar signal for output `i` (e.g. `Ȧ_j η_i` for entry `(i, j)` of
/// M̂), σ ≥ 0 the σ-modification.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct AdaptLaw {
    /// Γ.
    pub gain: Gain,
    /// σ (≥ 0).
    pub sigma: f64,
    /// Time discretisation.
    pub scheme: Discretisation,
}

/// Per-node coefficients of one step: `w ← decay·w − step·φ s`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct StepCoefficients {
    /// Factor on the old weight.
    pub decay: f64,
    /// Factor on `φ s` (with the minus sign left to the caller).
    pub step: f64,
}

impl AdaptLaw {
    /// A validated law.
    ///
    /// # Errors
    /// [`RbfError::InvalidParameter`] if a gain is not positive and finite, or σ is negative
    /// or not finite.
    pub fn new(gain: Gain, sigma: f64, scheme: Discretisation) -> Result<Self, RbfError> {
        let law = Self {
            gain,
            sigma,
            scheme,
        };
        law.validate(None)?;
        Ok(law)
    }

    /// Checks the law, and the length of a diagonal gain against `nodes` if given.
    ///
    /// # Errors
    /// As [`AdaptLaw::new`], plus [`RbfError::LengthMismatch`] for a diagonal of the wrong
    /// length.
    #[cfg_attr(
        not(feature = "alloc"),
        allow(unused_variables, reason = "diagonal gains need alloc")
    )]
    pub fn validate(&self, nodes: Option<usize>) -> Result<(), RbfError> {
        if !(self.sigma >= 0.0 && self.sigma.is_finite()) {
            return Err(RbfError::InvalidParameter {
                what: "sigma",
                value: self.sigma,
                rule: ">= 0 and finite",
            });
        }
        let check = |g: f64| {
            if g > 0.0 && g.is_finite() {
                Ok(())
            } else {
                Err(RbfError::InvalidParameter {
                    what: "gain",
                    value: g,
                    rule: "> 0 and finite",
                })
            }
        };
        match &self.gain {
            Gain::Scalar(g) => check(*g),
            #[cfg(feature = "alloc")]
            Gain::Diagonal(g) => {
                if let Some(nodes) = nodes {
                    crate::check_len("gain diagonal", nodes, g.len())?;
                }
                g.iter().try_for_each(|&g| check(g))
            }
        }
    }

    /// Whether [`AdaptLaw::validate`] passes for `nodes` nodes (no error built).
    #[inline]
    #[cfg_attr(
        not(feature = "alloc"),
        allow(unused_variables, reason = "diagonal gains need alloc")
    )]
    pub(crate) fn is_valid(&self, nodes: usize) -> bool {
        match &self.gain {
            Gain::Scalar(g) => {
                self.sigma >= 0.0 && self.sigma.is_finite() && *g > 0.0 && g.is_finite()
            }
            #[cfg(feature = "alloc")]
            Gain::Diagonal(_) => self.validate(Some(nodes)).is_ok(),
        }
    }

    /// What one step over `dt` needs: for a scalar gain its two coefficients (for
    /// `ExactDecay` one libm call, made here once per step, not once per block or row).
    #[inline]
    pub(crate) fn step(&self, dt: f64) -> Step<'_> {
        match &self.gain {
            Gain::Scalar(gamma) => Step::Uniform(self.coefficients(*gamma, dt)),
            #[cfg(feature = "alloc")]
            Gain::Diagonal(gamma) => Step::PerNode {
                law: self,
                gamma,
                dt,
            },
        }
    }

    /// The step coefficients for gain `gamma` over `dt`.
    #[inline]
    pub(crate) fn coefficients(&self, gamma: f64, dt: f64) -> StepCoefficients {
        let rate = gamma * self.sigma * dt;
        match self.scheme {
            Discretisation::Euler => StepCoefficients {
                decay: 1.0 - rate,
                step: gamma * dt,
            },
            // One libm call per node, not two (a diagonal gain makes this call per node and
            // step). Small rates: `e^{−r} − 1` (`expm1`, no cancellation) gives the step, and
            // the decay is `1 + (e^{−r} − 1)` (within 1.5 ulp of `e^{−r}` for r < ln 2, where
            // `|e^{−r} − 1| < ½`). Larger rates: `e^{−r}` itself, and `1 − e^{−r} ≥ ½` has no
            // cancellation.
            Discretisation::ExactDecay if self.sigma > 0.0 && rate < core::f64::consts::LN_2 => {
                let decrement = math::exp_m1(-rate);
                StepCoefficients {
                    decay: 1.0 + decrement,
                    step: -decrement / self.sigma,
                }
            }
            Discretisation::ExactDecay if self.sigma > 0.0 => {
                let decay = math::exp(-rate);
                StepCoefficients {
                    decay,
                    step: (1.0 - decay) / self.sigma,
                }
            }
            Discretisation::ExactDecay => StepCoefficients {
                decay: 1.0,
                step: gamma * dt,
            },
        }
    }
}

/// One step of a law over `dt`, ready to apply to any number of blocks.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Step<'a> {
    /// Scalar gain: the same coefficients for every node.
    Uniform(StepCoefficients),
    /// Diagonal gain: coefficients per node, computed chunk by chunk as they are applied.
    #[cfg_attr(
        not(feature = "alloc"),
        expect(dead_code, reason = "diagonal gains need alloc")
    )]
    PerNode {
        law: &'a AdaptLaw,
        gamma: &'a [f64],
        dt: f64,
    },
}

/// Checks a time step.
pub(crate) fn check_dt(dt: f64) -> Result<(), RbfError> {
    if dt > 0.0 && dt.is_finite() {
        Ok(())
    } else {
        Err(RbfError::InvalidParameter {
            what: "dt",
            value: dt,
            rule: "> 0 and finite",
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Both branches of `ExactDecay` (around r = ln 2) against the closed forms: the decay
    /// within 1.5 ulp of `e^{−r}`, the step to rounding of `(1 − e^{−r})/σ` by `expm1`.
    #[test]
    fn exact_decay_coefficients_match_the_closed_forms_on_both_sides_of_ln2() {
        let sigma = 0.5;
        let law = AdaptLaw::new(Gain::Scalar(1.0), sigma, Discretisation::ExactDecay).unwrap();
        for rate in [1e-12, 1e-6, 2e-3, 0.3, 0.69, 0.7, 1.5, 40.0, 700.0] {
            let c = law.coefficients(1.0, rate / sigma);
            let (decay, step) = ((-rate).exp(), -(-rate).exp_m1() / sigma);
            assert!(
                (c.decay - decay).abs() <= 1.5 * f64::EPSILON * decay,
                "rate {rate}: {} vs {decay}",
                c.decay
            );
            assert!(
                (c.step - step).abs() <= 2.0 * f64::EPSILON * step,
                "rate {rate}: {} vs {step}",
                c.step
            );
        }
    }
}
