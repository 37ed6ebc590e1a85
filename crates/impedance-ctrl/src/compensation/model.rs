//! Compensation from a known link model (the model-based laws, the paper's (14)).

use sea_dynamics::LinkDynamics;

use super::{Adaptation, CompensationInput, Estimate, LinkCompensation};
use crate::ControlError;

/// `h = M(q) Ȧ + C(q, q̇) A + G(q)` from any [`LinkDynamics`] (the user's own robot included).
#[derive(Debug, Clone, PartialEq)]
pub struct ModelCompensation<D> {
    model: D,
}

impl<D> ModelCompensation<D> {
    /// Compensation from `model`.
    pub fn new(model: D) -> Self {
        Self { model }
    }

    /// The model.
    pub fn model(&self) -> &D {
        &self.model
    }
}

impl<D: LinkDynamics<N>, const N: usize> LinkCompensation<N> for ModelCompensation<D> {
    fn evaluate(
        &mut self,
        input: &CompensationInput<N>,
        _adapt: Option<&Adaptation<N>>,
    ) -> Result<Estimate<N>, ControlError> {
        let terms = self.model.dynamics(&input.q, &input.qd)?;
        Ok(Estimate {
            h: terms.inertia * input.a_dot + terms.coriolis * input.a + terms.gravity,
            inertia: Some(terms.inertia),
        })
    }

    fn weight_norms(&self) -> Option<[f64; 3]> {
        None
    }
}
