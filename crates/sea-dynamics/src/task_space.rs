//! The task-space view of a square, non-singular arm (the paper's `M_c, C_c, G_c`).
//!
//! With `ẋ = J q̇` and `ẍ = J q̈ + J̇ q̇`, the joint-space dynamics `M q̈ + C q̇ + G = Jᵀ F` become
//! `M_x ẍ + C_x ẋ + G_x = F` with
//!
//! ```text
//! M_x = J⁻ᵀ M J⁻¹,   C_x = J⁻ᵀ (C − M J⁻¹ J̇) J⁻¹,   G_x = J⁻ᵀ G,
//! ```
//!
//! and `Ṁ_x − 2 C_x` stays skew-symmetric ([`docs/math.md` §1][math]).
//!
//! [math]: https://docs.rs/impedance-ctrl/latest/impedance_ctrl/math/index.html#1-the-plant

use nalgebra::{SMatrix, SVector};

use crate::linalg::inverse_with_sigma_bound;
use crate::{DynamicsTerms, InverseKinematics, LinkDynamics, ModelError};

/// Default threshold on the singular-value bound `1/‖J⁻¹‖_F` below which task-space
/// quantities are refused (m/rad for a revolute arm).
///
/// For the paper's arm `σ_min(J)` is about `l1 l2 |sin q2| / (l1 + l2)`; 1e-3 m/rad corresponds
/// to `|sin q2| ≈ 1.5e-3`, where `M_x` already has a condition number of order 10⁶.
pub const DEFAULT_SINGULARITY_THRESHOLD: f64 = 1e-3;

/// Everything the task-space view computes at one joint state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TaskState<const N: usize> {
    /// End-effector position `x = f(q)`.
    pub x: SVector<f64, N>,
    /// End-effector velocity `ẋ = J q̇`.
    pub x_dot: SVector<f64, N>,
    /// Jacobian `J`.
    pub jacobian: SMatrix<f64, N, N>,
    /// `J̇ q̇`, the velocity-product part of `ẍ`.
    pub jdot_q_dot: SVector<f64, N>,
    /// Task-space `M_x`, `C_x`, `G_x`.
    pub terms: DynamicsTerms<N>,
}

/// Task-space dynamics of an arm `A` whose Jacobian is square.
///
/// Used two ways: [`TaskSpace::at_joint`] evaluates at a measured joint state (what a simulator
/// or a controller with joint encoders does); the [`LinkDynamics`] impl takes task coordinates
/// `(x, ẋ)` and recovers the joints by inverse kinematics on a fixed elbow branch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TaskSpace<A: InverseKinematics<N>, const N: usize> {
    arm: A,
    branch: A::Branch,
    threshold: f64,
}

impl<A: InverseKinematics<N>, const N: usize> TaskSpace<A, N> {
    /// The task-space view of `arm`, inverting kinematics on `branch`, refusing configurations
    /// whose singular-value bound falls below [`DEFAULT_SINGULARITY_THRESHOLD`].
    pub fn new(arm: A, branch: A::Branch) -> Self {
        Self {
            arm,
            branch,
            threshold: DEFAULT_SINGULARITY_THRESHOLD,
        }
    }

    /// The same view with another singularity threshold (finite, > 0).
    pub fn with_threshold(mut self, threshold: f64) -> Result<Self, ModelError> {
        self.threshold = crate::error::positive("singularity threshold", threshold)?;
        Ok(self)
    }

    /// The joint-space arm.
    pub fn arm(&self) -> &A {
        &self.arm
    }

    /// The elbow branch used for inverse kinematics.
    pub fn branch(&self) -> A::Branch {
        self.branch
    }

    /// `J⁻¹` at `q`, or [`ModelError::Singular`] when `1/‖J⁻¹‖_F` is below the threshold.
    pub fn jacobian_inverse(&self, q: &SVector<f64, N>) -> Result<SMatrix<f64, N, N>, ModelError> {
        let (inv, sigma_bound) = inverse_with_sigma_bound(&self.arm.jacobian(q));
        match inv {
            Some(inv) if sigma_bound >= self.threshold => Ok(inv),
            _ => Err(ModelError::Singular {
                sigma_bound,
                threshold: self.threshold,
            }),
        }
    }

    /// Joint state `(q, q̇)` of the task state `(x, ẋ)` on the view's branch.
    pub fn joint_state(
        &self,
        x: &SVector<f64, N>,
        x_dot: &SVector<f64, N>,
    ) -> Result<(SVector<f64, N>, SVector<f64, N>), ModelError> {
        crate::linalg::check_finite_vec("x_dot", x_dot)?;
        let q = self.arm.inverse(x, self.branch)?;
        let q_dot = self.jacobian_inverse(&q)? * x_dot;
        Ok((q, q_dot))
    }
}

impl<A, const N: usize> TaskSpace<A, N>
where
    A: LinkDynamics<N> + InverseKinematics<N>,
{
    /// Task-space state and dynamics at the joint state `(q, q̇)`.
    pub fn at_joint(
        &self,
        q: &SVector<f64, N>,
        q_dot: &SVector<f64, N>,
    ) -> Result<TaskState<N>, ModelError> {
        let joint = self.arm.dynamics(q, q_dot)?;
        let jacobian = self.arm.jacobian(q);
        let j_inv = self.jacobian_inverse(q)?;
        let j_inv_t = j_inv.transpose();
        let jdot = self.arm.jacobian_dot(q, q_dot);
        Ok(TaskState {
            x: self.arm.forward(q),
            x_dot: jacobian * q_dot,
            jacobian,
            jdot_q_dot: jdot * q_dot,
            terms: DynamicsTerms {
                inertia: j_inv_t * joint.inertia * j_inv,
                coriolis: j_inv_t * (joint.coriolis - joint.inertia * j_inv * jdot) * j_inv,
                gravity: j_inv_t * joint.gravity,
            },
        })
    }
}

impl<A, const N: usize> LinkDynamics<N> for TaskSpace<A, N>
where
    A: LinkDynamics<N> + InverseKinematics<N>,
{
    /// `M_x, C_x, G_x` at the task state `(x, ẋ)` (inverse kinematics on the view's branch).
    fn dynamics(
        &self,
        x: &SVector<f64, N>,
        x_dot: &SVector<f64, N>,
    ) -> Result<DynamicsTerms<N>, ModelError> {
        let (q, q_dot) = self.joint_state(x, x_dot)?;
        Ok(self.at_joint(&q, &q_dot)?.terms)
    }

    /// The arm's potential energy at the joint configuration of `x`.
    fn potential_energy(&self, x: &SVector<f64, N>) -> Result<f64, ModelError> {
        self.arm
            .potential_energy(&self.arm.inverse(x, self.branch)?)
    }
}
