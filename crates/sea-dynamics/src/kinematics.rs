//! The kinematics trait: forward map, Jacobian and its derivative, closed-form inverse.

use nalgebra::{SMatrix, SVector};

use crate::ModelError;

/// Forward kinematics of an arm with as many task coordinates as joints (a square Jacobian,
/// which the task-space view of the paper needs).
pub trait Kinematics<const N: usize> {
    /// End-effector position `x = f(q)`.
    fn forward(&self, q: &SVector<f64, N>) -> SVector<f64, N>;

    /// Jacobian `J(q) = ∂f/∂q`, so that `ẋ = J q̇`.
    fn jacobian(&self, q: &SVector<f64, N>) -> SMatrix<f64, N, N>;

    /// Time derivative `J̇(q, q̇)` of the Jacobian along the motion, so that `ẍ = J q̈ + J̇ q̇`.
    fn jacobian_dot(&self, q: &SVector<f64, N>, q_dot: &SVector<f64, N>) -> SMatrix<f64, N, N>;
}

/// Closed-form inverse kinematics, for arms that have one.
pub trait InverseKinematics<const N: usize>: Kinematics<N> {
    /// Which of the finitely many solutions to take (for a 2-link arm, the elbow branch).
    type Branch: Copy + core::fmt::Debug;

    /// Joint coordinates `q` on `branch` with `f(q) = x`, or [`ModelError::Unreachable`].
    fn inverse(
        &self,
        x: &SVector<f64, N>,
        branch: Self::Branch,
    ) -> Result<SVector<f64, N>, ModelError>;

    /// The branch that the configuration `q` lies on.
    fn branch_of(&self, q: &SVector<f64, N>) -> Self::Branch;
}
