//! The link-dynamics trait: `M(q) q̈ + C(q, q̇) q̇ + G(q) = τ` in any coordinates.

use nalgebra::{SMatrix, SVector};

use crate::ModelError;

/// Inertia, Coriolis matrix and gravity of a mechanism at one state.
///
/// `coriolis` is the Christoffel-symbol form, so that `Ṁ − 2C` is skew-symmetric along any
/// motion (the property the Lyapunov proofs of the paper use, its (A2)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DynamicsTerms<const N: usize> {
    /// Inertia matrix `M(q)`, symmetric positive-definite.
    pub inertia: SMatrix<f64, N, N>,
    /// Coriolis and centrifugal matrix `C(q, q̇)`.
    pub coriolis: SMatrix<f64, N, N>,
    /// Generalised gravity force `G(q)`.
    pub gravity: SVector<f64, N>,
}

impl<const N: usize> DynamicsTerms<N> {
    /// The generalised force `M a + C q̇ + G` that realises acceleration `a` at velocity `q̇`
    /// (inverse dynamics, the left-hand side of the paper's (1)).
    pub fn inverse_dynamics(
        &self,
        q_dot: &SVector<f64, N>,
        a: &SVector<f64, N>,
    ) -> SVector<f64, N> {
        self.inertia * a + self.coriolis * q_dot + self.gravity
    }
}

/// Link dynamics `M(q) q̈ + C(q, q̇) q̇ + G(q) = τ` in the coordinates `q` of the implementor.
///
/// A joint-space arm answers for every state; a task-space view may refuse near a singularity,
/// hence the `Result`. Implement this trait for your own robot to drive the model-based laws of
/// `impedance-ctrl` with it.
pub trait LinkDynamics<const N: usize> {
    /// `M`, `C` and `G` at the state `(q, q̇)`.
    fn dynamics(
        &self,
        q: &SVector<f64, N>,
        q_dot: &SVector<f64, N>,
    ) -> Result<DynamicsTerms<N>, ModelError>;

    /// Potential energy `U(q)` with `G = ∂U/∂q` (used by energy checks).
    fn potential_energy(&self, q: &SVector<f64, N>) -> Result<f64, ModelError>;

    /// Kinetic energy `½ q̇ᵀ M(q) q̇`.
    fn kinetic_energy(
        &self,
        q: &SVector<f64, N>,
        q_dot: &SVector<f64, N>,
    ) -> Result<f64, ModelError> {
        let terms = self.dynamics(q, q_dot)?;
        Ok(0.5 * q_dot.dot(&(terms.inertia * q_dot)))
    }
}
