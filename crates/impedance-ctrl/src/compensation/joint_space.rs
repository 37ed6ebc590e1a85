//! A compensation in the arm's joint coordinates for a law in task coordinates
//! ([`docs/math.md`](crate::math) §4, *Coordinates of the network*).
//!
//! The task-space terms `M_x = J⁻ᵀ M J⁻¹` and `G_x = J⁻ᵀ G` grow without bound near a
//! singularity and vary fast around it, while the joint-space `M(q)`, `C(q, q̇)`, `G(q)` of a
//! revolute arm are smooth, few-harmonic functions of the angles. Wrapping the paper's network
//! in [`JointSpace`] lets it learn the second; only kinematics is needed (no masses), which the
//! controller of a task-space law knows already to measure `x` and `ẋ`.

use nalgebra::{SMatrix, SVector};
use sea_dynamics::{InverseKinematics, TaskSpace};

use super::{Adaptation, CompensationInput, Estimate, Learning, LinkCompensation};
use crate::ControlError;

/// A joint-space compensation `L` serving a law in task coordinates.
///
/// At the task signals `(x, ẋ, A, Ȧ)` it evaluates `L` at the joint signals
/// `(q, q̇, q̇_r, q̈_r)`: `q` by inverse kinematics on the view's branch, `q̇ = J⁻¹ ẋ`,
/// `q̇_r = J⁻¹ A`, `q̈_r = J⁻¹(Ȧ − J̇ q̇_r)`; and it returns `h = J⁻ᵀ h_q` with
/// `h_q = M q̈_r + C q̇_r + G` the joint-space estimate. For the true joint-space terms this is
/// exactly `M_x Ȧ + C_x A + G_x` ([`docs/math.md`](crate::math) §1 *Check*). An adaptation signal `s` is
/// passed on as `J⁻¹ s`: the Lyapunov cross term `zᵀ(ĥ − h) = (J⁻¹ z)ᵀ(ĥ_q − h_q)` is then
/// cancelled as in task space. A learning `L` (an [`super::NnCompensation`]) scales the joint
/// signals (rad, rad/s, rad/s²) with its own input scaling.
#[derive(Debug, Clone)]
pub struct JointSpace<K: InverseKinematics<N>, L, const N: usize> {
    kinematics: TaskSpace<K, N>,
    inner: L,
}

impl<K: InverseKinematics<N>, L, const N: usize> JointSpace<K, L, N> {
    /// `inner`, a compensation in the joint coordinates of `kinematics`, for a task-space law.
    pub fn new(kinematics: TaskSpace<K, N>, inner: L) -> Self {
        Self { kinematics, inner }
    }

    /// The joint-space compensation (e.g. the network's weights).
    pub fn inner(&self) -> &L {
        &self.inner
    }

    /// Mutable access to the joint-space compensation (e.g. to load weights).
    pub fn inner_mut(&mut self) -> &mut L {
        &mut self.inner
    }

    /// The joint signals `(q, q̇, q̇_r, q̈_r)` of the task signals `input`, and `J⁻¹`.
    fn joint_input(
        &self,
        input: &CompensationInput<N>,
    ) -> Result<(CompensationInput<N>, SMatrix<f64, N, N>), ControlError> {
        let (q, q_dot) = self.kinematics.joint_state(&input.q, &input.q_dot)?;
        let j_inv = self.kinematics.jacobian_inverse(&q)?;
        let jdot = self.kinematics.arm().jacobian_dot(&q, &q_dot);
        let qd_r: SVector<f64, N> = j_inv * input.a;
        let qdd_r = j_inv * (input.a_dot - jdot * qd_r);
        let joint = CompensationInput {
            q,
            q_dot,
            a: qd_r,
            a_dot: qdd_r,
        };
        Ok((joint, j_inv))
    }
}

/// The scratch of a [`JointSpace`]: the inner compensation's, and `J⁻¹` at the last estimate
/// (the adaptation signal is mapped by it).
#[derive(Debug, Clone)]
pub struct JointSpaceScratch<S, const N: usize> {
    inner: S,
    j_inv: SMatrix<f64, N, N>,
}

impl<S, const N: usize> JointSpaceScratch<S, N> {
    /// The inner compensation's scratch.
    pub fn inner(&self) -> &S {
        &self.inner
    }
}

/// The task estimate `h = J⁻ᵀ h_q` (and inertia `J⁻ᵀ M J⁻¹`) of the joint-space `estimate`,
/// `J⁻¹` kept in `scratch` for the adaptation.
fn task_estimate<S, const N: usize>(
    scratch: &mut JointSpaceScratch<S, N>,
    j_inv: SMatrix<f64, N, N>,
    estimate: &Estimate<N>,
) -> Estimate<N> {
    scratch.j_inv = j_inv;
    let j_inv_t = j_inv.transpose();
    Estimate {
        h: j_inv_t * estimate.h,
        inertia: estimate.inertia.map(|m| j_inv_t * m * j_inv),
    }
}

impl<K, L, const N: usize> LinkCompensation<N> for JointSpace<K, L, N>
where
    K: InverseKinematics<N> + Clone,
    L: LinkCompensation<N>,
{
    type Scratch = JointSpaceScratch<L::Scratch, N>;

    fn scratch(&self) -> Self::Scratch {
        JointSpaceScratch {
            inner: self.inner.scratch(),
            j_inv: SMatrix::identity(),
        }
    }

    /// `h = J⁻ᵀ h_q` from the joint-space estimate `h_q`. With a known joint inertia `M`, the
    /// task inertia is `J⁻ᵀ M J⁻¹`.
    fn estimate(
        &self,
        input: &CompensationInput<N>,
        scratch: &mut Self::Scratch,
    ) -> Result<Estimate<N>, ControlError> {
        let (joint, j_inv) = self.joint_input(input)?;
        let estimate = self.inner.estimate(&joint, &mut scratch.inner)?;
        Ok(task_estimate(scratch, j_inv, &estimate))
    }

    /// As [`JointSpace::estimate`], the inner compensation staging its adaptation driven by
    /// `J⁻¹ s` (what [`JointSpace::adapt`] asks of it).
    fn estimate_staged(
        &self,
        input: &CompensationInput<N>,
        adaptation: &Adaptation<N>,
        scratch: &mut Self::Scratch,
    ) -> Result<Estimate<N>, ControlError> {
        let (joint, j_inv) = self.joint_input(input)?;
        let joint_adaptation = Adaptation {
            signal: j_inv * adaptation.signal,
            ..*adaptation
        };
        let estimate = self
            .inner
            .estimate_staged(&joint, &joint_adaptation, &mut scratch.inner)?;
        Ok(task_estimate(scratch, j_inv, &estimate))
    }

    /// The adaptation of `L` driven by `J⁻¹ s`.
    fn adapt(
        &mut self,
        adaptation: &Adaptation<N>,
        scratch: &mut Self::Scratch,
    ) -> Result<(), ControlError> {
        let joint = Adaptation {
            signal: scratch.j_inv * adaptation.signal,
            ..*adaptation
        };
        self.inner.adapt(&joint, &mut scratch.inner)
    }

    fn learning(&self) -> Option<&dyn Learning> {
        self.inner.learning()
    }

    fn learning_mut(&mut self) -> Option<&mut dyn Learning> {
        self.inner.learning_mut()
    }
}
