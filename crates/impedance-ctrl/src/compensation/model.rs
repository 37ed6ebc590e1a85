//! Compensation from a known link model (the model-based laws, the paper's (14)).

use sea_dynamics::LinkDynamics;

use super::{CompensationInput, Estimate, LinkCompensation};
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
    type Scratch = ();

    fn scratch(&self) {}

    fn estimate(
        &self,
        input: &CompensationInput<N>,
        _scratch: &mut (),
    ) -> Result<Estimate<N>, ControlError> {
        let terms = self.model.dynamics(&input.q, &input.q_dot)?;
        Ok(Estimate {
            h: terms.inertia * input.a_dot + terms.coriolis * input.a + terms.gravity,
            inertia: Some(terms.inertia),
        })
    }
}
