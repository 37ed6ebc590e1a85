//! Compensation from a known link model (the model-based laws, the paper's (14)), in full or
//! its gravity term alone (a PD-plus-gravity baseline).

use sea_dynamics::LinkDynamics;

use super::{CompensationInput, Estimate, LinkCompensation};
use crate::ControlError;

/// Which terms of the model the compensation uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
#[non_exhaustive]
pub enum ModelTerms {
    /// `h = M Ȧ + C A + G`: the model-based law of (14).
    #[default]
    Full,
    /// `h = G`: the gravity term alone. With it the consistent rigid law reads
    /// `τ = G + τ_f − K_1 (ė + D_d⁻¹(K_d e + τ_f))`, a PD law on the impedance error plus
    /// gravity: the baseline a learning law must beat without being handed `M` and `C`
    /// ([`docs/math.md`](crate::math) §4).
    Gravity,
}

/// `h = M(q) Ȧ + C(q, q̇) A + G(q)` from any [`LinkDynamics`] (the user's own robot included),
/// or its gravity term alone ([`ModelTerms`]).
#[derive(Debug, Clone, PartialEq)]
pub struct ModelCompensation<D> {
    model: D,
    terms: ModelTerms,
}

impl<D> ModelCompensation<D> {
    /// Compensation from `model`, every term.
    pub fn new(model: D) -> Self {
        Self {
            model,
            terms: ModelTerms::Full,
        }
    }

    /// The same model, using `terms` of it.
    pub fn with_terms(self, terms: ModelTerms) -> Self {
        Self { terms, ..self }
    }

    /// The model.
    pub fn model(&self) -> &D {
        &self.model
    }

    /// The terms used.
    pub fn terms(&self) -> ModelTerms {
        self.terms
    }
}

impl<D: LinkDynamics<N>, const N: usize> LinkCompensation<N> for ModelCompensation<D> {
    type Scratch = ();

    fn scratch(&self) {}

    /// The estimate, with the model's inertia for the law's Lyapunov function when every term
    /// is used (with gravity alone the law's `V` is not one).
    fn estimate(
        &self,
        input: &CompensationInput<N>,
        _scratch: &mut (),
    ) -> Result<Estimate<N>, ControlError> {
        let terms = self.model.dynamics(&input.q, &input.q_dot)?;
        Ok(match self.terms {
            ModelTerms::Full => Estimate {
                h: terms.inertia * input.a_dot + terms.coriolis * input.a + terms.gravity,
                inertia: Some(terms.inertia),
            },
            ModelTerms::Gravity => Estimate {
                h: terms.gravity,
                inertia: None,
            },
        })
    }

    /// The model, when every term is used; with gravity alone `None`: that baseline is not
    /// handed `M` and `C`, not even through an observer.
    fn link_model(&self) -> Option<&dyn LinkDynamics<N>> {
        match self.terms {
            ModelTerms::Full => Some(&self.model),
            ModelTerms::Gravity => None,
        }
    }
}
