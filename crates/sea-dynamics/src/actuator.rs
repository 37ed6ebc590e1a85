//! The series elastic actuator (SEA): `M_p ϑ̈ + K_p (ϑ − q) = τ` (the paper's (1), A12).
//!
//! The same type serves as the paper's task-level SEA (ϑ a point in task space, joined to the
//! end effector by a spring) and as one SEA per joint (ϑ the motor angles, `K_p` the joint
//! spring stiffnesses). The rigid actuator ("without SEA") has no state of its own: the command
//! acts on the link directly, which is [`crate::RigidPlant`].

use nalgebra::{SMatrix, SVector};
#[cfg(feature = "serde")]
use serde::{Deserialize, Serialize};

use crate::ModelError;
use crate::linalg::check_spd;

/// Parameters of an SEA: actuator inertia `M_p` and spring stiffness `K_p`, both SPD.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(Serialize, Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(try_from = "SeaParams<N>", into = "SeaParams<N>")
)]
pub struct Sea<const N: usize> {
    inertia: SMatrix<f64, N, N>,
    stiffness: SMatrix<f64, N, N>,
    inertia_inv: SMatrix<f64, N, N>,
}

/// The serialised form of [`Sea`]: the two matrices, validated on the way in.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(Serialize, Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct SeaParams<const N: usize> {
    /// Actuator inertia `M_p`.
    pub inertia: SMatrix<f64, N, N>,
    /// Spring stiffness `K_p`.
    pub stiffness: SMatrix<f64, N, N>,
}

impl<const N: usize> TryFrom<SeaParams<N>> for Sea<N> {
    type Error = ModelError;
    fn try_from(p: SeaParams<N>) -> Result<Self, ModelError> {
        Sea::new(p.inertia, p.stiffness)
    }
}

impl<const N: usize> From<Sea<N>> for SeaParams<N> {
    fn from(s: Sea<N>) -> Self {
        Self {
            inertia: s.inertia,
            stiffness: s.stiffness,
        }
    }
}

impl<const N: usize> Sea<N> {
    /// An SEA with inertia `M_p` and stiffness `K_p`; both must be symmetric positive-definite.
    pub fn new(
        inertia: SMatrix<f64, N, N>,
        stiffness: SMatrix<f64, N, N>,
    ) -> Result<Self, ModelError> {
        check_spd("sea.inertia", &inertia)?;
        check_spd("sea.stiffness", &stiffness)?;
        let inertia_inv = inertia
            .try_inverse()
            .ok_or(ModelError::NotPositiveDefinite {
                field: "sea.inertia",
            })?;
        Ok(Self {
            inertia,
            stiffness,
            inertia_inv,
        })
    }

    /// An SEA with `M_p = m I` and `K_p = k I`.
    pub fn isotropic(inertia: f64, stiffness: f64) -> Result<Self, ModelError> {
        Self::new(
            SMatrix::identity() * crate::error::positive("sea.inertia", inertia)?,
            SMatrix::identity() * crate::error::positive("sea.stiffness", stiffness)?,
        )
    }

    /// Actuator inertia `M_p`.
    pub fn inertia(&self) -> &SMatrix<f64, N, N> {
        &self.inertia
    }

    /// Spring stiffness `K_p`.
    pub fn stiffness(&self) -> &SMatrix<f64, N, N> {
        &self.stiffness
    }

    /// Spring force on the link, `K_p (ϑ − q)`.
    pub fn spring_force(&self, theta: &SVector<f64, N>, q: &SVector<f64, N>) -> SVector<f64, N> {
        self.stiffness * (theta - q)
    }

    /// Actuator acceleration `ϑ̈ = M_p⁻¹ (τ − K_p (ϑ − q))`.
    pub fn acceleration(
        &self,
        theta: &SVector<f64, N>,
        q: &SVector<f64, N>,
        tau: &SVector<f64, N>,
    ) -> SVector<f64, N> {
        self.inertia_inv * (tau - self.spring_force(theta, q))
    }

    /// Energy stored in the actuator: `½ ϑ̇ᵀ M_p ϑ̇ + ½ (ϑ − q)ᵀ K_p (ϑ − q)`.
    pub fn energy(
        &self,
        theta: &SVector<f64, N>,
        theta_dot: &SVector<f64, N>,
        q: &SVector<f64, N>,
    ) -> f64 {
        let stretch = theta - q;
        0.5 * theta_dot.dot(&(self.inertia * theta_dot))
            + 0.5 * stretch.dot(&(self.stiffness * stretch))
    }
}

impl Sea<2> {
    /// The paper's SEA (Appendix C): `M_p = I`, `K_p = 60 I`.
    #[allow(
        clippy::expect_used,
        reason = "constants that pass the validation: every test that builds it checks so"
    )]
    pub fn paper() -> Self {
        Self::isotropic(1.0, 60.0).expect("the paper's SEA is valid")
    }
}
